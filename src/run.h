/*
 * run.h - the state of one gdr_triangulate() call, shared by the pipeline
 * (gdr.c) and the translation of the result into caller arrays (export.c).
 */
#ifndef GDR_RUN_H
#define GDR_RUN_H

#include "gdr.h"

#include "cdt.h"
#include "error.h"
#include "insert.h"
#include "mesh.h"
#include "warn.h"

/*
 * Constraint numbers in the store's tseg[]: 0..nsegments-1 are the input's
 * segments (with -p); nsegments itself is the boundary constraint: the
 * convex hull with -c, the boundary of the previous mesh with -r.  While a
 * previous mesh is rebuilt (-r), its edges are constraints numbered above
 * that, cleared once it stands.  With -r, treg[] holds the previous mesh's
 * triangle number + 1.
 */
struct run {
    const struct gdr_options *opts;
    const struct gdr_input *in;
    struct mesh mesh;
    struct insert_scratch scratch;
    struct cdt cdt;            /* used for PSLGs only */
    int exponent;              /* internal coordinates are input * 2^-exponent */
    int *alias;                /* input vertex -> internal vertex (twins merged) */
    long duplicates;
    int last_overlap[2];       /* to report each overlapping pair once */
    struct warn warn;          /* the run's warnings, by kind */
    double seconds_carve;      /* carving and regions, for the stats */
    unsigned char *vtype;      /* per internal vertex: enum gdr_point_type, as
                                  refinement left it (NULL without it) */
    double *vattr;             /* with input attributes and refinement: the
                                  attributes of every internal vertex,
                                  nattributes each (NULL otherwise) */
};

/* Fill `out` from the finished triangulation in r->mesh. */
enum gdr_status export_mesh(struct run *r, struct gdr_mesh *out,
                            struct gdr_error *err);


#endif
