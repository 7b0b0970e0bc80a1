/* A plug-in that exercises the whole view (tests/test_strategy.py): it
 * reads every neighbouring triangle, checks they are counter-clockwise and
 * that the bad triangle is among them flagged bad, asks for the cavity of
 * many points, and then proposes the off-centre.  Any inconsistency makes
 * it propose NaN, which the test sees as fallbacks with -Mo's counts. */
#include "gdr.h"

GDR_PLUGIN_ABI_EXPORT;

#include <math.h>

static int tri(void *user, const struct gdr_bad_triangle *t, const struct gdr_view *v,
               double out[2])
{
    (void)user;
    int n = gdr_view_count(v), found = 0, ok = n > 0;
    for (int k = 0; k < n; k++) {
        double c[3][2];
        int bad = gdr_view_triangle(v, k, c);
        double o = (c[1][0] - c[0][0]) * (c[2][1] - c[0][1]) - (c[1][1] - c[0][1]) * (c[2][0] - c[0][0]);
        ok &= o > 0 && (bad == 0 || bad == 1);
        int same = 0;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                same += c[i][0] == t->corner[j][0] && c[i][1] == t->corner[j][1];
        if (same == 3)
            found = 1, ok &= bad == 1;
    }
    int nb = -1;
    if (!found)
        ok = 0;
    /* a usable circumcentre destroys at least the bad triangle itself */
    if (gdr_view_cavity(v, t->centre, &nb) >= 1 && nb < 1)
        ok = 0;
    if (gdr_view_cavity(v, t->corner[0], &nb) != -1) /* an existing vertex */
        ok = 0;
    ok &= gdr_view_cavity(v, t->centre, NULL) == gdr_view_cavity(v, t->centre, NULL);
    if (!ok) {
        out[0] = out[1] = NAN;
        return 0;
    }
    out[0] = t->offcentre[0], out[1] = t->offcentre[1];
    return 0;
}

static const struct gdr_strategy strategy = {"view-probe", tri, NULL, NULL};

const struct gdr_strategy *gdr_plugin_strategy(const char *argument)
{
    (void)argument;
    return &strategy;
}
