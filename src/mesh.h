/*
 * mesh.h - the triangle store and its navigation primitives.
 *
 * A mesh is two flat arrays, one for vertices and one for triangles; every
 * reference is an index, so the whole structure can be grown with realloc,
 * copied, and written out without pointer chasing.
 *
 * Vertices.  Vertex v has coordinates xy[2v], xy[2v+1].  Internally vertices
 * are numbered in insertion order (a space-filling-curve order, which keeps
 * neighbouring vertices close in memory); `orig[v]` gives the caller's number.
 *
 * Triangles.  Triangle t has corners tv[3t+0..2] in counter-clockwise order.
 * Edge i of t is the edge opposite corner i, running from corner i+1 to corner
 * i+2 (indices mod 3):
 *
 *                    tv[3t+2]
 *                      /\
 *           edge 1   /    \   edge 0
 *                  /   t    \
 *        tv[3t+0] ----------- tv[3t+1]
 *                    edge 2
 *
 * A half-edge (a "slot") is the integer 3t+i.  tn[3t+i] is the slot of the
 * same edge seen from the neighbouring triangle, so the neighbour is
 * tn[3t+i] / 3 and its corner opposite the shared edge is tn[3t+i] % 3.  This
 * encoding maps straight onto Triangle's .neigh file (neighbour i is opposite
 * corner i).
 *
 * Ghost triangles.  The outside of the triangulation is covered by ghost
 * triangles, one per convex-hull edge, whose third corner is the vertex at
 * infinity, MESH_INFINITE.  Invariant: a ghost keeps MESH_INFINITE in corner
 * 2, so its hull edge is (tv[3g], tv[3g+1]) with the outside to the left of
 * it, and the real triangle behind it is reached through slot 3g+2.  With
 * ghosts every edge has exactly two triangles, so insertion and point
 * location need no boundary special cases, and tn[] is never "none" inside
 * the store.
 *
 * Segments and regions (only for PSLG input; NULL otherwise).  tseg[3t+i] is
 * the number of the input segment that edge i of t is part of, or MESH_NONE;
 * both sides of an edge carry the same value.  treg[t] is the region of t:
 * 0 for the domain before regions are assigned, a region number from 1, or
 * MESH_OUTSIDE for the exterior and holes.  Carved triangles stay in the
 * store as MESH_OUTSIDE, so the surface stays closed and point location
 * needs no special case; the domain is everything else.
 *
 * Vertex hints (PSLGs and refinement; NULL otherwise).  vtri[v] is a
 * triangle that had v as a corner when it was last made: insertion, flips
 * and segment recovery keep it so, and a user checks it (mesh_vertex_hint)
 * before trusting it.  It lets segment recovery start at a segment's end
 * instead of walking there from wherever the last change was.
 *
 * Dead triangles.  A deleted triangle has tv[3t] == MESH_DEAD and is chained
 * through tn[3t] into a free list that allocation reuses first, so there is
 * no malloc per triangle.
 *
 * Invariants between calls: every live slot s satisfies tn[tn[s]] == s; every
 * live real triangle has positive orientation; the live triangles, ghosts
 * included, form a closed surface (a sphere).
 */
#ifndef GDR_MESH_H
#define GDR_MESH_H

#include <stddef.h>
#include <stdint.h>

#define MESH_INFINITE (-1)  /* the vertex at infinity, corner 2 of ghosts */
#define MESH_DEAD (-2)      /* tv[3t] of a triangle on the free list */
#define MESH_NONE (-1)      /* "no triangle" / "no slot" outside tn[] */
#define MESH_OUTSIDE (-1)   /* treg[] of exterior and hole triangles */

struct mesh {
    int nverts, cap_verts;
    double *xy;      /* 2 per vertex */
    int *orig;       /* caller's vertex number, per internal vertex */

    int ntris, cap_tris;  /* slots used (live, ghost and dead) and capacity */
    int *tv;         /* 3 per triangle: corners, counter-clockwise */
    int *tn;         /* 3 per triangle: neighbouring slot across each edge */
    int *tseg;       /* 3 per triangle: input segment of each edge, or NULL */
    int *treg;       /* 1 per triangle: region, or NULL */
    int free_list;   /* first dead triangle, or MESH_NONE */
    int nlive;       /* live triangles, ghosts included */
    int last;        /* a live triangle near the last insertion (walk start) */
    int *vtri;       /* per vertex: a recent triangle with it, or NULL */
};

/* Allocation.  These return 0 on success, -1 when out of memory. */
int mesh_init(struct mesh *m, int vertex_capacity, int triangle_capacity);
/* Start keeping segments and regions (for PSLGs): every existing edge is
 * no segment, every existing triangle in region 0. */
int mesh_enable_segments(struct mesh *m);
/* Start keeping vertex hints (vtri), from a scan of the triangles. */
int mesh_enable_vertex_hints(struct mesh *m);
void mesh_free(struct mesh *m);
int mesh_reserve_vertices(struct mesh *m, int n);
int mesh_reserve_triangles(struct mesh *m, int n);
int mesh_add_vertex(struct mesh *m, double x, double y, int orig);
/* A fresh triangle slot (from the free list first); needs a prior
 * mesh_reserve_triangles so it cannot fail. */
int mesh_new_triangle(struct mesh *m);
void mesh_kill_triangle(struct mesh *m, int t);

static inline int mesh_next(int i) { return i == 2 ? 0 : i + 1; }
static inline int mesh_prev(int i) { return i == 0 ? 2 : i - 1; }
static inline int slot_tri(int s) { return s / 3; }
static inline int slot_corner(int s) { return s % 3; }

static inline int mesh_is_ghost(const struct mesh *m, int t)
{
    return m->tv[3 * t + 2] == MESH_INFINITE;
}

static inline int mesh_is_dead(const struct mesh *m, int t)
{
    return m->tv[3 * t] == MESH_DEAD;
}

/* Is t a live real triangle of the domain (not carved away; a store
 * without regions, treg NULL, is all domain)? */
static inline int mesh_in_domain(const struct mesh *m, int t)
{
    return !mesh_is_dead(m, t) && !mesh_is_ghost(m, t) &&
           (!m->treg || m->treg[t] != MESH_OUTSIDE);
}

/* Glue two slots together as the two sides of one edge. */
static inline void mesh_link(struct mesh *m, int s1, int s2)
{
    m->tn[s1] = s2;
    m->tn[s2] = s1;
}

static inline int mesh_segment(const struct mesh *m, int s)
{
    return m->tseg ? m->tseg[s] : MESH_NONE;
}

/* Mark or unmark both sides of the edge at slot s as part of segment seg. */
static inline void mesh_set_segment(struct mesh *m, int s, int seg)
{
    m->tseg[s] = seg;
    m->tseg[m->tn[s]] = seg;
}

static inline const double *mesh_point(const struct mesh *m, int v)
{
    return m->xy + 2 * (size_t)v;
}

/* Record t as the triangle of corner v (not the vertex at infinity). */
static inline void mesh_set_hint(struct mesh *m, int v, int t)
{
    if (m->vtri && v >= 0)
        m->vtri[v] = t;
}

/* A live triangle with corner v from the hints, and v's corner index in
 * it; MESH_NONE when the hint is missing or stale. */
static inline int mesh_vertex_hint(const struct mesh *m, int v, int *corner)
{
    int t = m->vtri ? m->vtri[v] : MESH_NONE;
    if (t < 0 || t >= m->ntris || mesh_is_dead(m, t))
        return MESH_NONE;
    for (int i = 0; i < 3; i++)
        if (m->tv[3 * t + i] == v) {
            *corner = i;
            return t;
        }
    return MESH_NONE;
}

#endif
