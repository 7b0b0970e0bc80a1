/* A deliberately bad plug-in (tests/test_strategy.py): NaN for triangles
 * and segments.  gdr must fall back, count it, and still mesh. */
#include "gdr.h"

GDR_PLUGIN_ABI_EXPORT;

#include <math.h>

static int tri(void *user, const struct gdr_bad_triangle *t, const struct gdr_view *v,
               double out[2])
{
    (void)user, (void)t, (void)v;
    out[0] = NAN, out[1] = 0;
    return 0;
}

static int seg(void *user, const struct gdr_bad_segment *s, const struct gdr_view *v, double *t)
{
    (void)user, (void)s, (void)v;
    *t = NAN;
    return 0;
}

static const struct gdr_strategy strategy = {"bad-nan", tri, seg, NULL};

const struct gdr_strategy *gdr_plugin_strategy(const char *argument)
{
    (void)argument;
    return &strategy;
}
