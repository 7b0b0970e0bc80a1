/*
 * myplace.c - a placement strategy as a plug-in: gdr loads it at run time,
 * no rebuild of gdr needed.
 *
 *     cc -shared -fPIC -Iinclude -o myplace.so examples/myplace.c
 *     gdr -pq25 -M@./myplace.so:0.5 examples/brain.poly
 *
 * For each bad triangle it proposes the point a fraction f of the way from
 * the circumcentre to the off-centre (f from the argument, 0.5 if none:
 * f = 0 is -Mc, f = 1 is -Mo).  It asks the view what the point would do,
 * and declines (the core then uses the circumcentre) when the point is not
 * usable or would destroy no bad triangle.  Segments: midpoints (NULL).
 * The core checks every proposal, so a plug-in cannot break a mesh.
 */
#include "gdr.h"

#include <stdlib.h>

/* the plug-in ABI this was built for: gdr refuses a mismatch */
GDR_PLUGIN_ABI_EXPORT;

struct myplace {
    struct gdr_strategy s;
    double f;
};

static int myplace_triangle(void *user, const struct gdr_bad_triangle *t,
                            const struct gdr_view *v, double out[2])
{
    const struct myplace *mp = user;
    out[0] = t->centre[0] + mp->f * (t->offcentre[0] - t->centre[0]);
    out[1] = t->centre[1] + mp->f * (t->offcentre[1] - t->centre[1]);
    int bad = 0;
    if (gdr_view_cavity(v, out, &bad) < 0 || bad == 0)
        return 1; /* decline */
    return 0;
}

/* One instance per argument would need memory we could not free; this
 * small plug-in keeps one static instance (gdr never runs two at once in
 * one process unless the caller does, and then the argument is the same). */
static struct myplace instance = {{"myplace", myplace_triangle, NULL, &instance}, 0.5};

const struct gdr_strategy *gdr_plugin_strategy(const char *argument)
{
    if (argument && *argument) {
        char *end;
        double f = strtod(argument, &end);
        if (*end != '\0' || !(f >= 0 && f <= 1))
            return NULL; /* gdr reports the refusal */
        instance.f = f;
    }
    return &instance.s;
}
