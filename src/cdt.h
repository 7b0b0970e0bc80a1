/*
 * cdt.h - constrained Delaunay triangulation: segment recovery, hole and
 * exterior carving, regions.
 */
#ifndef GDR_CDT_H
#define GDR_CDT_H

#include "insert.h"
#include "mesh.h"

/* What segment recovery reports, in internal numbers (the caller
 * translates them into the input's). */
enum cdt_event {
    CDT_CROSSING,   /* segments `seg` and `other` cross: vertex `v` inserted */
    CDT_OVERLAP,    /* segment `seg` runs along segment `other` */
    CDT_THROUGH,    /* segment `seg` passes through vertex `v`: split there */
};
typedef void (*cdt_event_fn)(void *context, enum cdt_event what, int seg,
                             int other, int v);

/* A vertex created where two segments cross, or (split) a midpoint -s
 * inserted: on the edge a-b at parameter t from a.  The caller
 * interpolates attributes. */
struct cdt_steiner {
    int v, a, b;
    double t;
    int split;
};

struct cdt {
    struct mesh *m;
    struct insert_scratch *s;
    cdt_event_fn report;
    void *context;
    /* Steiner vertices created so far (segment intersections, -s midpoints). */
    struct cdt_steiner *steiner;
    int nsteiner, steiner_cap;
    int nsplits;                    /* of them, -s midpoints */
    int *pieces, pieces_cap;        /* -s: the pieces still to force in */
    /* scratch: the two chains, the replaced triangles, and the edge map */
    int *chain[2], chain_cap[2];
    int *cavity, cavity_cap;
    int *loose, nloose, loose_cap;  /* vertices cut off as spikes */
    unsigned long long *map_keys;
    int *map_vals, map_cap;
    int *map_used, map_nused;       /* the entries filled, to clear them */
    /* after CDT_FAILED: the crossing that could not be placed (fail_other
     * MESH_NONE if the failure was elsewhere), for the message */
    int fail_other;
    double fail_xy[2];
};

void cdt_init(struct cdt *c, struct mesh *m, struct insert_scratch *s,
              cdt_event_fn report, void *context);
void cdt_free(struct cdt *c);

enum { CDT_OK = 0, CDT_NOMEM = -1, CDT_FAILED = -2,
       CDT_NOT_IN_DOMAIN = -3, CDT_ON_SEGMENT = -4 };

/* Make the segment between vertices a and b (a != b) a union of mesh edges,
 * marked with number seg, keeping the triangulation constrained Delaunay. */
int cdt_insert_segment(struct cdt *c, int a, int b, int seg);
/* The same by splitting (-s, Ruppert's original recovery): while a piece of
 * the segment is not an edge, insert its midpoint as a Delaunay vertex and
 * go on with the two halves.  A piece that meets another segment or passes
 * through a vertex, where the midpoints would close in on that point for
 * ever, is recovered as by cdt_insert_segment. */
int cdt_split_segment(struct cdt *c, int a, int b, int seg);

/*
 * Carving and regions.  Triangles are flooded across edges that are not
 * segments.  cdt_carve_exterior marks everything reachable from the outside
 * of the convex hull as MESH_OUTSIDE.  cdt_flood marks the triangles
 * reachable from the one containing point p with `region` (MESH_OUTSIDE for
 * a hole) and returns how many it changed, or CDT_NOT_IN_DOMAIN when p is
 * outside the triangulation or already in a carved triangle, or
 * CDT_ON_SEGMENT when p lies on a segment (nothing is changed then), or
 * CDT_NOMEM.
 */
int cdt_carve_exterior(struct cdt *c);
int cdt_flood(struct cdt *c, const double *p, int region);
/* The same with t, the triangle locate() gives for p, found beforehand. */
int cdt_flood_at(struct cdt *c, int t, const double *p, int region);

#endif
