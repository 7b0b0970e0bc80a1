/*
 * place.h - placement strategies: where a Steiner point goes.
 *
 * Generalized Delaunay Refinement (Chernikov & Chrisochoides) proves that
 * any point of a bad triangle's selection circle, and any point of an
 * encroached segment's selection interval, keeps the guarantees of Delaunay
 * refinement.  A strategy proposes such a point; the refinement core
 * (refine.c) checks the proposal -- inside the region when the theory
 * applies, inside the domain, visible from the triangle -- and falls back to
 * a legal point when it is not, so no strategy can break the mesh.
 *
 * Strategies are rows of place_table, chosen once by letter (-M<letter>;
 * the letters, names and kinds are those of strategy_list.h).
 * A program's own strategy (struct gdr_strategy, gdr.h) goes through the
 * same checks in refine.c, in world coordinates.
 */
#ifndef GDR_PLACE_H
#define GDR_PLACE_H

#include <stdint.h>

struct gdr_view;
struct selection;

/* What a strategy sees of a bad triangle (coordinates are the core's
 * internal, rescaled ones). */
struct place_triangle {
    const double *corner[3];   /* counter-clockwise */
    int shortest;              /* the shortest edge is opposite this corner */
    double centre[2];          /* circumcentre c */
    double radius;             /* circumradius r */
    double region_radius;      /* the paper's circle: |p - c| <= r (1 - delta2) */
    double theta;              /* the angle bound, in radians (0 without) */
    double offcentre_cot;      /* cot(theta / 2), for off-centres */
    int in_theory;             /* the selection region is enforced */
    const struct selection *sel; /* the selection region (selection.h) */
    struct gdr_view *view;     /* the neighbourhood (strategy.h), for rows
                                  with needs_view; NULL otherwise */
};

/* An encroached subsegment a-b: the strategy returns a parameter t along
 * a->b; the selection interval is |t - 1/2| <= half_width. */
struct place_segment {
    const double *a, *b;
    double half_width;         /* (1 - delta1) / 2 */
};

struct place_state {
    uint64_t rng;              /* for the random strategy: splitmix64 state */
};

typedef void (*place_triangle_fn)(struct place_state *st,
                                  const struct place_triangle *t, double out[2]);
typedef double (*place_segment_fn)(struct place_state *st,
                                   const struct place_segment *s);

struct place_strategy {
    char letter;               /* its -M letter; names and kinds: strategy_list.h */
    place_triangle_fn triangle;
    place_segment_fn segment;
    int needs_view;            /* the core fills place_triangle.view */
};

/* The built-in strategies, terminated by a row with letter 0. */
extern const struct place_strategy place_table[];

/* The row for `letter`, or NULL. */
const struct place_strategy *place_find(char letter);

/* A uniform double in [0, 1) from st (deterministic, no libm). */
double place_uniform(struct place_state *st);

/* Ungor's off-centre of t (the -Mo point), also a candidate of others. */
void place_offcentre(const struct place_triangle *t, double out[2]);

/* The off-centre moved into t's selection region when the proof applies
 * (the -Mo point). */
void place_offcentre_in_region(const struct place_triangle *t, double out[2]);

/* -Mg: the optimisation-based strategy (place_opt.c). */
void place_opt_triangle(struct place_state *st, const struct place_triangle *t, double out[2]);

#endif
