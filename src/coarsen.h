/*
 * coarsen.h - removing the Steiner points a finished quality mesh does not
 * need.
 *
 * Delaunay refinement inserts points one at a time, each for the triangle
 * or subsegment that was bad at that moment.  Points made later around it
 * can leave an earlier one redundant: without it the mesh would still meet
 * every bound.  coarsen_mesh() visits the vertices refinement made, newest
 * first, and removes each one whose removal leaves a constrained Delaunay
 * triangulation in which every new triangle is good (and, when asked, no
 * new apex encroaches upon a subsegment).  A vertex on a segment is removed with its
 * two subsegments merged back into one.  Since every triangle it makes is
 * checked by refinement's own tests, the bounds still hold everywhere, and
 * the pass only ever lowers the vertex count, so it ends.
 */
#ifndef GDR_COARSEN_H
#define GDR_COARSEN_H

#include "mesh.h"

struct coarsen_rules {
    int first;              /* vertices first..nverts-1 may be removed */
    const void *ctx;        /* for the tests below */
    /* Would triangle a, b, c (counter-clockwise) of region reg be bad in
     * the finished mesh? */
    int (*bad)(const void *ctx, const double *a, const double *b, const double *c, int reg);
    /* Does x encroach upon the subsegment a-b?  With it, no new apex may
     * encroach upon a subsegment beside it (NULL: no such check). */
    int (*encroaches)(const void *ctx, const double *a, const double *b, const double *x);
    /* The area bound of region reg, 0 if none (NULL: none anywhere); only
     * to refuse early what bad() would refuse anyway. */
    double (*area_bound)(const void *ctx, int reg);
    /* per-vertex arrays to keep in step when vertices are dropped (or
     * NULL): one byte per vertex, and nattr doubles per vertex */
    unsigned char *vtype;
    double *vattr;
    int nattr;
    long removed_by_type[8]; /* out: the removed vertices by vtype (& 7) */
};

/* Remove what can be removed and renumber the vertices that remain
 * (creation order is kept).  Returns the number removed, *on_segments of
 * them on segments; -1 when out of memory (the mesh is still valid). */
long coarsen_mesh(struct mesh *m, struct coarsen_rules *c, long *on_segments);

#endif
