/* A deliberately bad plug-in (tests/test_strategy.py): points a thousand
 * circumradii away, and segment parameters far off the segment. */
#include "gdr.h"

GDR_PLUGIN_ABI_EXPORT;

static int tri(void *user, const struct gdr_bad_triangle *t, const struct gdr_view *v,
               double out[2])
{
    (void)user, (void)v;
    out[0] = t->centre[0] + 1000 * t->radius;
    out[1] = t->centre[1] - 1000 * t->radius;
    return 0;
}

static int seg(void *user, const struct gdr_bad_segment *s, const struct gdr_view *v, double *t)
{
    (void)user, (void)s, (void)v;
    *t = 7.5;
    return 0;
}

static const struct gdr_strategy strategy = {"bad-far", tri, seg, NULL};

const struct gdr_strategy *gdr_plugin_strategy(const char *argument)
{
    (void)argument;
    return &strategy;
}
