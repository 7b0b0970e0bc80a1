/*
 * selection.h - where a Type-A Steiner point may go: the selection region
 * of a bad triangle, and the default selection parameters.
 *
 * Notation as in Chernikov and Chrisochoides: a skinny triangle t has
 * circumcentre c, circumradius r, shortest edge l, and p^ is the newer end
 * of that edge (Definition 2.4; either end when both are input vertices).
 * rho is the bound on r / l (rho = 1 / (2 sin theta)), C1 = rho delta2 and
 * B1 = (2 - delta2) / delta2 are the paper's constants.
 *
 *   the paper's circle:   |p - c| <= r (1 - delta2)                    (Def. 3.1)
 *   the extended region:  E(t) = { p : |p - c| < r,
 *                                      r - |p - c| >= C1 l,
 *                                      |p - p^| <= B1 (r - |p - c|) }
 *
 * The proofs use the circle only through two inequalities, R(p) >= C1 R(p^)
 * (Theorem 4.4, case 1) and |p - p^| <= B1 R(p) (Lemma 6.3, (6.4)), and both
 * follow for every point of E(t) from Lemma 4.1's empty donut,
 * R(p) >= r - |p - c|.  E(t) contains the circle, is convex (a disk meets
 * the sublevel set of the convex |p - p^| + B1 |p - c|), and contains c.
 * The manual (man/gdr.1, SELECTION REGIONS) has the proof in full.
 *
 * Tests are in floating point with a safety margin: a point that passes
 * selection_contains() satisfies the exact conditions, up to the rounding of
 * c and r themselves (which every Delaunay refiner shares).
 */
#ifndef GDR_SELECTION_H
#define GDR_SELECTION_H

#include "gdr.h"

/* The off-centre (place.c) lies this fraction of the way from the shortest
 * edge's midpoint to the exact off-centre, so that rounding cannot leave
 * its new triangle just below the bound. */
#define SELECTION_OFFCENTRE_FACTOR 0.95

struct selection {
    enum gdr_region kind;       /* the region used for this triangle: the
                                   circle for triangles that are bad only
                                   by area (r < rho l), where E(t) is not
                                   defined */
    int confined;               /* the proof applies: proposals must be in it */
    double c[2];                /* circumcentre */
    double r;                   /* circumradius */
    double circle;              /* the paper's radius r (1 - delta2) */
    double reach;               /* E(t) lies in |p - c| <= reach = r - C1 l */
    double b1;                  /* B1 */
    double parent[2][2];        /* p^ (two candidates when both ends are
                                   input vertices: either is a parent) */
    int nparents;
};

/* The selection region of the triangle with circumcentre c, circumradius
 * r, shortest edge from a to b, of which the newer end is a (a_newer), b
 * (b_newer), or either (both set: input vertices). */
void selection_init(struct selection *s, enum gdr_region kind, int confined,
                    const double c[2], double r, const double *a, const double *b,
                    int a_newer, int b_newer, double rho, double delta2);

/* Is p in the region?  Without the proof (s->confined 0): in the open
 * circumdisk. */
int selection_contains(const struct selection *s, const double p[2]);

/* Is p in the paper's circle (for counting the points only E(t) allows)? */
int selection_in_circle(const struct selection *s, const double p[2]);

/* Move p, on the segment from it to c, to the region's farthest point from
 * c (the region is convex and holds c).  Returns 1 if p moved. */
int selection_pull(const struct selection *s, double p[2]);

/* Swing o round p^ onto the segment from p^ to c (a part of E(t) however
 * thin E(t) is: above about 20.5 degrees it is a sliver round that segment):
 * 1 with the point in out if it is in the region, else 0. */
int selection_swing(const struct selection *s, const double o[2], double out[2]);

/* The radius of a disk round c that holds the whole region. */
double selection_radius(const struct selection *s);

/* The largest delta2 for which E(t) contains the off-centre of every
 * skinny triangle at the bound theta (radians):
 * 2 / (1 + sqrt(1 + (tan(theta/2) / SELECTION_OFFCENTRE_FACTOR)^2)). */
double selection_offcentre_delta2(double theta);

/* The default selection parameters for the bound theta (radians) inside the
 * proof (rho >= sqrt 2); see selection.c for the choice. */
void selection_defaults(double theta, double *delta2, double *delta1);

#endif
