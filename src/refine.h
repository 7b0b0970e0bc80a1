/*
 * refine.h - quality refinement by Generalized Delaunay Refinement.
 */
#ifndef GDR_REFINE_H
#define GDR_REFINE_H

#include "place.h"
#include "run.h"
#include "warn.h"

/* A cap that does not apply (refine_params.max_steiner, .max_triangles). */
#define REFINE_UNLIMITED GDR_UNLIMITED

/*
 * Everything refinement reads, built once by the pipeline (gdr.c) from the
 * options and validated there; refine.c never sees struct gdr_options.
 * Lengths and areas are in the core's internal (rescaled) coordinates.
 */
struct refine_params {
    /* the angle bound theta; all 0 (offcentre_cot INFINITY) without one */
    double theta;              /* radians */
    double theta_degrees;      /* the same as the user gave it (-q) */
    double rho;                /* rho-bar = 1 / (2 sin theta) */
    double sin2_theta;         /* sin^2 theta: a triangle is skinny below it */
    double offcentre_cot;      /* cot(theta / 2), for off-centres */
    /* the selection regions (Section 3 of the paper) */
    enum gdr_region region;    /* the Type-A region (selection.h) */
    double delta2;             /* selection circle: radius r (1 - delta2) */
    double delta1;             /* selection interval: half-width (1 - delta1) / 2 */
    int theory;                /* theta <= 20.7 degrees: the proof applies and
                                  proposals are confined to their regions */
    int lens;                  /* encroachment by diametral lenses */
    int lazy;                  /* a vertex apart from a subsegment may leave
                                  it whole (not with -D: the manual's
                                  SELECTION REGIONS) */
    int no_steiner;            /* -Y: 1 none on the boundary, 2 none on any segment */
    int coarsen;               /* remove the Steiner points the finished mesh
                                  does not need (coarsen.h) */
    int poly;                  /* -p: the input's segments are constraints the
                                  mesh must follow (not a point set's hull) */
    /* area bounds, scaled */
    double area_bound;         /* global, 0 if none */
    double *region_area;       /* per treg value (index), 0 if none; owned
                                  here (refine_params_free) */
    int nregion_area;          /* entries of region_area (0: none) */
    /* caps, REFINE_UNLIMITED when none */
    long max_steiner;          /* -S */
    long max_triangles;        /* --max-triangles: live triangles */
    /* where Steiner points go: a built-in row, or the program's strategy */
    const struct place_strategy *strategy;
    const struct gdr_strategy *custom; /* NULL for a built-in row */
    struct gdr_strategy zone;  /* -Mz's strategy, when custom points here */
    uint64_t rng_seed;         /* the random strategy's initial state */
    /* the caller's callbacks (NULL when not given) */
    struct warn *warn;         /* the run's warnings (warn.h) */
    void (*progress)(void *context, const char *phase, long triangles,
                     double worst_angle);
    void *progress_context;
    int (*user_test)(void *context, const double *a, const double *b,
                     const double *c, double area); /* -u */
    void *user_test_context;
};

void refine_params_free(struct refine_params *p);

/* Refine r->mesh (a constrained Delaunay triangulation whose domain is
 * bounded by constraints) until no triangle is bad by p's angle and area
 * bounds, or a cap stops it (stats->stopped).  Counts go into *stats. */
enum gdr_status refine_mesh(struct run *r, const struct refine_params *p,
                            struct gdr_stats *stats, struct gdr_error *err);

#endif
