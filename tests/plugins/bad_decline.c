/* A deliberately lazy plug-in (tests/test_strategy.py): declines every
 * triangle and segment, so gdr uses centres and counts the fallbacks. */
#include "gdr.h"

GDR_PLUGIN_ABI_EXPORT;

static int tri(void *user, const struct gdr_bad_triangle *t, const struct gdr_view *v,
               double out[2])
{
    (void)user, (void)t, (void)v, (void)out;
    return 1;
}

static int seg(void *user, const struct gdr_bad_segment *s, const struct gdr_view *v, double *t)
{
    (void)user, (void)s, (void)v, (void)t;
    return -1;
}

static const struct gdr_strategy strategy = {"bad-decline", tri, seg, NULL};

const struct gdr_strategy *gdr_plugin_strategy(const char *argument)
{
    (void)argument;
    return &strategy;
}
