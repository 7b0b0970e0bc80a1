/* A deliberately bad plug-in (tests/test_strategy.py): the reflection of
 * the triangle's far corner through its shortest edge (outside the
 * triangle, often outside the domain and the selection disk), or, for
 * the second of every three calls, a corner itself (an existing vertex). */
#include "gdr.h"

GDR_PLUGIN_ABI_EXPORT;

struct state { int calls; };
static struct state st; /* one process, one run at a time: test-only */

static int tri(void *user, const struct gdr_bad_triangle *t, const struct gdr_view *v,
               double out[2])
{
    (void)user, (void)v;
    const double *a = t->corner[t->shortest], *p = t->corner[(t->shortest + 1) % 3],
                 *q = t->corner[(t->shortest + 2) % 3];
    if (st.calls++ % 3 == 1) {
        out[0] = p[0], out[1] = p[1];
        return 0;
    }
    /* reflect a through the line p-q */
    double dx = q[0] - p[0], dy = q[1] - p[1], l2 = dx * dx + dy * dy;
    double u = ((a[0] - p[0]) * dx + (a[1] - p[1]) * dy) / l2;
    double fx = p[0] + u * dx, fy = p[1] + u * dy;
    out[0] = 2 * fx - a[0] + 3 * (fx - a[0]);
    out[1] = 2 * fy - a[1] + 3 * (fy - a[1]);
    return 0;
}

static const struct gdr_strategy strategy = {"bad-outside", tri, NULL, NULL};

const struct gdr_strategy *gdr_plugin_strategy(const char *argument)
{
    (void)argument;
    return &strategy;
}
