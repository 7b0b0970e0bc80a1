/*
 * refine_arms.h - small input angles in refinement (refine_arms.c): the
 * directions of the input's subsegments at each corner, the class of the
 * angles they make, and the arms of the small ones.
 */
#ifndef GDR_REFINE_ARMS_H
#define GDR_REFINE_ARMS_H

#include "gdr.h"
#include "mesh.h"
#include "warn.h"

/* The class of the smallest input angle a subsegment makes at a corner. */
enum { CLASS_NONE = 0, CLASS_RIGHT = 1 /* [60, 90) */, CLASS_SMALL = 2 /* < 60 */ };

struct refine_arms {
    const struct mesh *m;
    int nverts0;            /* vertices present before refinement */
    /* initial corners: directions of the subsegments at each vertex */
    int *dir_start;
    double *dir;
    unsigned char *dir_class;
    int *dir_owner;         /* the vertex a direction starts at */
    int *dir_twin;          /* the same subsegment's direction at its other end */
    int *on;                /* two per vertex: for a created segment point, the
                               directions at the two ends of the initial
                               subsegment it lies on; -1 otherwise (the
                               caller grows it with the vertices) */
};

/* Directions and classes at every vertex of m now; `on` for vcap vertices.
 * 0, or -1 out of memory (arms_free frees what was made). */
int arms_setup(struct refine_arms *A, const struct mesh *m, int vcap);
void arms_free(struct refine_arms *A);
/* The input-angle class of the subsegment from corner x towards y. */
int arms_corner_class(const struct refine_arms *A, int x, int y);
/* The initial subsegment that subsegment a-b is part of, by its directions
 * at its two ends (-1, -1 if none). */
void arms_initial_subsegment(const struct refine_arms *A, int a, int b, int *k0, int *k1);
/* Does vertex w lie on another arm of a small angle that subsegment a-b
 * lies on an arm of?  Then w does not encroach upon it. */
int arms_against_arm(const struct refine_arms *A, int a, int b, int w);
/* Does w lie on a feature that meets the initial subsegment of a-b (one of
 * its ends, or a segment from one of them)?  A Type-A point counts as
 * meeting it. */
int arms_meets(const struct refine_arms *A, int a, int b, int w);
/* Do p and q lie on two different arms of a small angle at x (or one is x;
 * the arms' far ends count)?  For the exit-status check of refine.c. */
int arms_apart_at(const struct refine_arms *A, int p, int q, int x);
/* The apex of the small input angle whose rule protects triangle t, or -1. */
int arms_protected_triangle(const struct refine_arms *A, int t);
/* Tell the run's warnings (warn.h) where the small input angle at apex keeps triangles below
 * the bound, in the caller's coordinates (2^exponent) and numbering. */
void arms_report_small_angle(const struct refine_arms *A, int apex, int exponent,
                             int first_index, struct warn *w);

#endif
