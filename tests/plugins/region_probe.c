/* A plug-in that tests gdr_view_in_region (tests/test_selection_regions.py):
 * for each bad triangle it checks that the circumcentre and the paper's
 * circle are in the region and that nothing beyond region_reach is, then
 * proposes, of a grid of points over the disk of radius region_reach, the
 * one in the region farthest from the circumcentre -- a point only the
 * extended region allows, when there is one.  Any inconsistency makes it
 * propose NaN (a fallback, which the test counts). */
#include "gdr.h"

GDR_PLUGIN_ABI_EXPORT;

#include <math.h>

static int tri(void *user, const struct gdr_bad_triangle *t, const struct gdr_view *v,
               double out[2])
{
    (void)user;
    const double *c = t->centre;
    double R = t->region_reach, rc = t->region_radius;
    int ok = gdr_view_in_region(v, c) == 1 && R >= rc;
    double best = -1;
    out[0] = c[0], out[1] = c[1];
    for (int i = 0; i < 16; i++) {
        double a = 6.283185307179586 * i / 16, ca = cos(a), sa = sin(a);
        double rim[2] = {c[0] + 0.999 * rc * ca, c[1] + 0.999 * rc * sa};
        double far[2] = {c[0] + 1.001 * R * ca, c[1] + 1.001 * R * sa};
        if (t->in_theory)
            ok &= gdr_view_in_region(v, rim) == 1;
        ok &= gdr_view_in_region(v, far) == 0 || !t->in_theory;
        for (int k = 1; k <= 20; k++) {
            double p[2] = {c[0] + R * k / 20.0 * ca, c[1] + R * k / 20.0 * sa};
            double d = hypot(p[0] - c[0], p[1] - c[1]);
            if (gdr_view_in_region(v, p) == 1 && d > best)
                best = d, out[0] = p[0], out[1] = p[1];
        }
    }
    if (!ok)
        out[0] = out[1] = NAN;
    return 0;
}

static const struct gdr_strategy strategy = {"region-probe", tri, NULL, NULL};

const struct gdr_strategy *gdr_plugin_strategy(const char *argument)
{
    (void)argument;
    return &strategy;
}
