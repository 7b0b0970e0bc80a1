/*
 * strategy.h - the bridge between the refinement core and placement
 * strategies: the read-only neighbourhood view (struct gdr_view), the
 * straight walk that decides visibility, and a cavity evaluation that
 * never changes the mesh.
 *
 * refine.c owns the view (one per run, so threads never share one) and
 * fills it before each call of a strategy; strategy.c implements the public
 * gdr_view_* functions on it (in the caller's world coordinates) and the
 * internal strategy_cavity() the built-in -Mg uses directly (internal
 * coordinates, no conversions).
 */
#ifndef GDR_STRATEGY_H
#define GDR_STRATEGY_H

#include "gdr.h"
#include "insert.h"
#include "mesh.h"

/* Badness of a triangle with corners a, b, c (counter-clockwise, internal
 * coordinates) in region reg by the run's bounds: 0 good, else >= 1. */
typedef int (*strategy_bad_fn)(const void *ctx, const double *a, const double *b,
                               const double *c, int reg);

struct gdr_view {
    struct mesh *m;             /* never modified through the view */
    struct insert_scratch s;    /* the view's own search arrays */
    int exponent;               /* world = internal * 2^exponent (no shift) */
    int t;                      /* the bad triangle, or the domain triangle
                                   beside the encroached segment */
    int *near, nnear, near_cap; /* domain triangles sharing a vertex with it */
    strategy_bad_fn bad;
    const void *ctx;
    double tiny2;               /* closer than this to a vertex: refused */
    double enc_cos2;            /* encroachment: geom_sees_obtuse's cos2 */
    const struct selection *sel; /* the bad triangle's selection region while
                                   a strategy is asked about it, else NULL */
};

/* What inserting p (internal coordinates) would do. */
struct strategy_eval {
    int ncav;                   /* triangles destroyed */
    int nbad;                   /* ... of which bad */
    int newbad;                 /* new triangles (p, a, b) that are bad */
    int encroached;             /* cavity-boundary segments p encroaches upon */
    double worst_sin2;          /* smallest sin^2 of an angle among new ones */
    double nearest2;            /* squared distance to the nearest vertex it
                                   would join (its insertion radius) */
};

void strategy_view_init(struct gdr_view *v, struct mesh *m, int exponent,
                        strategy_bad_fn bad, const void *ctx, double tiny2, double enc_cos2);
void strategy_view_free(struct gdr_view *v);
/* Aim the view at triangle t (sets the neighbourhood); -1 out of memory. */
int strategy_view_at(struct gdr_view *v, int t);
/* Aim it at the segment edge at slot sl (its domain side); -1 out of memory. */
int strategy_view_at_segment(struct gdr_view *v, int sl);

/* Walk in a straight line from the inside of triangle t to p.  Returns the
 * triangle whose closure holds p, or MESH_NONE with *blocked set to the
 * slot of the first segment on the way (MESH_NONE if none: a lost walk). */
int strategy_walk(const struct mesh *m, int t, const double *p, int *blocked);

/* Evaluate p (internal coordinates): 0 and *e filled, or -1 when p is
 * outside the domain, not visible from v->t, or too close to a vertex.
 * The mesh is left exactly as it was. */
int strategy_cavity(struct gdr_view *v, const double *p, struct strategy_eval *e);

#endif
