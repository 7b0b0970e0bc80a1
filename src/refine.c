/*
 * refine.c - the Generalized Delaunay Refinement loop (Chernikov and
 * Chrisochoides, Fig. 3.2), made practical.
 *
 * The loop keeps two queues.  Encroached subsegments are always handled
 * first: a subsegment is encroached when an apex of a domain triangle next
 * to it lies inside its diametral circle (or, with the lens rule, sees it
 * at more than 120 degrees), or when a candidate Steiner point would.  Bad
 * triangles -- smallest angle below the bound, or area above it -- wait in
 * a bucket queue: those with the shortest shortest edge first (in steps of
 * a quarter octave), and among those the worst angle first (four steps);
 * too-big ones last.  Worst angle first alone (the order until 0.1) made
 * meshes that lost their grading above about 30 degrees: lake.poly -q33
 * 456 triangles against 388 now, brain.poly -q34 4772 against 1902,
 * clusters.node -q34 10^8 (the triangle limit) against 5432; Triangle
 * 1.6 makes 398, 1876 and 5701.  Small triangles first keep the fine
 * parts fixed before their off-centres are taken as the size to match in
 * the coarse ones (tools/strategy_table.py, the hook's scorecard).
 *
 * For a bad triangle the strategy (place.c) proposes a point; the core
 * checks that it lies in the selection circle (centre c, radius r(1-d2))
 * when the theory applies, and projects it there otherwise (a fallback).
 * The point is then located by a straight walk from the triangle: a
 * segment crossed on the way is encroached (the part of the circumdisk
 * beyond a chord lies in the chord's diametral circle), and so is any
 * segment on the boundary of the point's cavity whose diametral circle
 * holds the point.  Such a candidate is rejected (counted), the segments
 * are split first, and the triangle goes back to the queue.  Otherwise the
 * point is inserted: a Type-A point.
 *
 * A subsegment is split by the input angles it makes at its ends: below 60
 * degrees, on a concentric shell (a power-of-two distance from the apex;
 * Ruppert, Shewchuk); in [60, 90), at the midpoint (Type-C); otherwise at
 * the strategy's point of the selection interval (Type-B).
 *
 * Small input angles.  A skinny triangle whose shortest edge joins two
 * points that lie on segments meeting at the same apex at less than 60
 * degrees (or the apex itself) is left alone and counted: such triangles
 * are forced by the input, and splitting them would recur forever.  For
 * the same reason a vertex on one arm of a small angle does not encroach
 * upon a subsegment of another arm of it: in a thin wedge the two arms
 * would split each other all along it (a Steiner candidate near the arm
 * still does, so triangles that need the split get it).
 *
 * Termination.  For theta <= 20.7 degrees the paper's proof applies.
 * Above it, a guard stops the loop when a point would be inserted 2^30
 * times closer to a vertex than the shortest input edge and the smallest
 * area bound allow, or when the Steiner points exceed a budget of
 * GUARD_FACTOR times the count of a uniform mesh at that finest scale
 * (see refine_mesh); -S caps it as the user says, and --max-triangles caps
 * the live triangles (memory), whatever the bounds ask for.  The mesh is
 * still valid and is written; stats.stopped tells why it may miss the
 * bound.
 *
 * Attributes.  With input vertex attributes, every created vertex gets
 * them interpolated linearly as it is made (run.h vattr): from the ends of
 * the subsegment it splits, or barycentrically in the triangle it goes
 * into, as Triangle does; the parents are always older vertices.
 */
#include "refine.h"

#include "alloc.h"
#include "insert.h"
#include "place.h"
#include "predicates.h"
#include "strategy.h"
#include "zone.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

/* angle-bad buckets: NLENGTH shortest-edge classes x NANGLE angle classes */
#define NLENGTH 1024
#define NANGLE 4
#define NBUCKETS (NLENGTH * NANGLE)
/* classes of the smallest angle, for the progress display only */
#define NPROGRESS 64
#define GUARD_FACTOR 64.0

enum { CLASS_NONE = 0, CLASS_RIGHT = 1 /* [60, 90) */, CLASS_SMALL = 2 /* < 60 */ };
enum { VT_INPUT = 0, VT_A = 1, VT_B = 2, VT_C = 3, VT_SHELL = 4 };

struct bad { int t, v[3], angle; /* progress class, or -1 */ };
struct enc { int a, b, forced; };

struct bucket {
    struct bad *e;
    int head, len, cap;
};

struct refine {
    struct run *r;
    struct mesh *m;
    struct insert_scratch *s;
    const struct place_strategy *strategy;
    const struct gdr_strategy *custom; /* the program's or a plug-in's, or NULL */
    struct place_state place;
    struct gdr_view view;   /* what strategies see (strategy.h) */
    double sin2_bound;      /* sin^2 of the angle bound; 0 without -q */
    double theta;           /* the bound in radians */
    double offcot;          /* cot(theta / 2) */
    double delta1, delta2;
    int theory;             /* the bound is within the proof: check regions */
    int lens;               /* diametral lenses instead of circles */
    double area_bound;      /* scaled global bound, 0 if none */
    double *region_area;    /* scaled bound per treg value (index), 0 if none */
    int nregion_area;
    int use_tri_areas;      /* -r with .area: per previous triangle */
    struct bucket *q;       /* NBUCKETS + 1; the last one: only too big */
    uint64_t full[(NBUCKETS + 64) / 64]; /* which buckets hold entries */
    int from;               /* no bit in full[] before this word */
    long waiting[NPROGRESS]; /* angle-bad entries queued, by angle class */
    struct enc *enc;
    int nenc, enc_cap;
    /* per internal vertex */
    unsigned char *vtype;
    int *on;                /* two per vertex: for a created segment point, the
                               directions at the two ends of the initial
                               subsegment it lies on; -1 otherwise */
    int vcap;
    /* initial corners: directions of the subsegments at each vertex */
    int nverts0;
    int *dir_start;
    double *dir;
    unsigned char *dir_class;
    int *dir_owner;         /* the vertex a direction starts at */
    int *dir_twin;          /* the same subsegment's direction at its other end */
    long steiner, cap;
    struct gdr_stats *stats;
    char *reported;         /* small-angle apexes already reported */
    double tiny2;           /* the runaway guard: squared insertion radius */
    int guarded;            /* the guard fired */
    int limited;            /* the triangle limit (--max-triangles) was reached */
    int precision;          /* the guard fired at the limit of double precision */
    double precision_at[2]; /*     where (internal coordinates) */
};


/* ---- small helpers ---------------------------------------------------- */

static int grow(void **p, int *cap, int need, size_t elem)
{
    if (need <= *cap)
        return 0;
    int n = *cap ? *cap : 64;
    while (n < need)
        n *= 2;
    void *q = gdr_realloc(*p, (size_t)n * elem);
    if (!q)
        return -1;
    *p = q;
    *cap = n;
    return 0;
}

static int in_domain(const struct mesh *m, int t)
{
    return !mesh_is_dead(m, t) && !mesh_is_ghost(m, t) && m->treg[t] != MESH_OUTSIDE;
}

static double dist2(const double *a, const double *b)
{
    double dx = a[0] - b[0], dy = a[1] - b[1];
    return dx * dx + dy * dy;
}

/* The squared insertion radius of p: its distance to the nearest vertex of
 * the cavity found last (the vertices it is about to be joined to). */
static double insertion_radius2(const struct refine *R, const double *p)
{
    double best = INFINITY;
    for (int k = 0; k < R->s->nbnd; k++) {
        int v = R->s->boundary[4 * k];
        if (v == MESH_INFINITE)
            continue;
        double d = dist2(p, mesh_point(R->m, v));
        if (d < best)
            best = d;
    }
    return best;
}

/* The guard at the limit of double precision: a point closer than 1/16 of
 * a unit in the last place of its own coordinates to a vertex cannot make
 * better triangles there (its coordinates are mostly rounding), whatever
 * the bound; refinement that gets there would only go on shrinking. */
static int below_precision(struct refine *R, const double *p, double d2)
{
    double big = fmax(fabs(p[0]), fabs(p[1]));
    if (big == 0 || !(d2 < ldexp(1.0, 2 * (ilogb(big) - 52 - 4))))
        return 0;
    R->guarded = R->precision = 1;
    R->precision_at[0] = p[0], R->precision_at[1] = p[1];
    return 1;
}

/* Circumcentre of a, b, c, computed relative to a for accuracy. */
static void circumcentre(const double *a, const double *b, const double *c, double out[2])
{
    double bx = b[0] - a[0], by = b[1] - a[1], cx = c[0] - a[0], cy = c[1] - a[1];
    double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
    double d = 2 * (bx * cy - by * cx);
    out[0] = a[0] + (cy * b2 - by * c2) / d;
    out[1] = a[1] + (bx * c2 - cx * b2) / d;
}

/* Is point p in the closure of live real triangle t? */
static int holds(const struct mesh *m, int t, const double *p)
{
    if (mesh_is_dead(m, t) || mesh_is_ghost(m, t))
        return 0;
    for (int i = 0; i < 3; i++)
        if (pred_orient2d(mesh_point(m, m->tv[3 * t + mesh_next(i)]),
                          mesh_point(m, m->tv[3 * t + mesh_prev(i)]), p) < 0)
            return 0;
    return 1;
}

/* ---- vertex bookkeeping ------------------------------------------------- */

static int add_vertex(struct refine *R, const double *p, int type, int on0, int on1)
{
    struct mesh *m = R->m;
    double x = p[0], y = p[1];
    /* keep computed points inside the predicates' exact range */
    if (!pred_coordinate_safe(x))
        x = 0;
    if (!pred_coordinate_safe(y))
        y = 0;
    int v = mesh_add_vertex(m, x, y, -1);
    if (v < 0)
        return -1;
    if (v >= R->vcap) {
        int cap = R->vcap * 2 > v + 1 ? R->vcap * 2 : v + 1;
        unsigned char *vt = gdr_realloc(R->vtype, (size_t)cap);
        if (!vt)
            return -1;
        R->vtype = vt;
        int *on = gdr_realloc(R->on, (size_t)cap * 2 * sizeof(int));
        if (!on)
            return -1;
        R->on = on;
        if (R->r->vattr) {
            size_t na = (size_t)R->r->in->nattributes;
            double *va = gdr_realloc(R->r->vattr, (size_t)cap * na * sizeof(double));
            if (!va)
                return -1;
            R->r->vattr = va;
        }
        R->vcap = cap;
    }
    R->vtype[v] = (unsigned char)type;
    R->on[2 * v] = on0;
    R->on[2 * v + 1] = on1;
    return v;
}

/*
 * Attributes of created vertices, as Triangle gives them: linear
 * interpolation, from the two ends of the subsegment a point splits, or
 * barycentric in the triangle a point is inserted into.  The parents are
 * older vertices, so their attributes are final.  Only with attributes.
 */
static void attributes_on_segment(struct refine *R, int v, int a, int b, double t)
{
    double *va = R->r->vattr;
    if (!va)
        return;
    size_t na = (size_t)R->r->in->nattributes;
    const double *pa = va + (size_t)a * na, *pb = va + (size_t)b * na;
    for (size_t q = 0; q < na; q++)
        va[(size_t)v * na + q] = (1 - t) * pa[q] + t * pb[q];
}

static void attributes_in_triangle(struct refine *R, int v, int t)
{
    double *va = R->r->vattr;
    if (!va)
        return;
    const struct mesh *m = R->m;
    size_t na = (size_t)R->r->in->nattributes;
    int c0 = m->tv[3 * t], c1 = m->tv[3 * t + 1], c2 = m->tv[3 * t + 2];
    const double *a = mesh_point(m, c0), *b = mesh_point(m, c1), *c = mesh_point(m, c2),
                 *p = mesh_point(m, v);
    /* barycentric weights of b and c; relative to a, for accuracy */
    double bx = b[0] - a[0], by = b[1] - a[1], cx = c[0] - a[0], cy = c[1] - a[1];
    double px = p[0] - a[0], py = p[1] - a[1];
    double det = bx * cy - by * cx;
    double wb = (px * cy - py * cx) / det, wc = (bx * py - by * px) / det;
    const double *f0 = va + (size_t)c0 * na, *f1 = va + (size_t)c1 * na,
                 *f2 = va + (size_t)c2 * na;
    for (size_t q = 0; q < na; q++)
        va[(size_t)v * na + q] = f0[q] + wb * (f1[q] - f0[q]) + wc * (f2[q] - f0[q]);
}

/* The input-angle class of the subsegment from corner x towards y. */
static int corner_dir(const struct refine *R, int x, int y)
{
    if (x >= R->nverts0)
        return -1;
    const double *px = mesh_point(R->m, x), *py = mesh_point(R->m, y);
    double dx = py[0] - px[0], dy = py[1] - px[1], len = sqrt(dx * dx + dy * dy);
    int best = -1;
    double bestdot = -2;
    for (int k = R->dir_start[x]; k < R->dir_start[x + 1]; k++) {
        double d = (R->dir[2 * k] * dx + R->dir[2 * k + 1] * dy) / len;
        if (d > bestdot)
            bestdot = d, best = k;
    }
    return best;
}

/* The input-angle class of the subsegment from corner x towards y. */
static int corner_class(const struct refine *R, int x, int y)
{
    int k = corner_dir(R, x, y);
    return k < 0 ? CLASS_NONE : R->dir_class[k];
}

/* Directions of all subsegments at every vertex present before refinement,
 * and for each the class of the smallest angle it makes with another. */
static int setup_corners(struct refine *R)
{
    struct mesh *m = R->m;
    int n = m->nverts;
    R->nverts0 = n;
    R->dir_start = gdr_calloc((size_t)n + 2, sizeof(int));
    if (!R->dir_start)
        return -1;
    for (int t = 0; t < m->ntris; t++) {
        if (mesh_is_dead(m, t) || mesh_is_ghost(m, t))
            continue;
        for (int i = 0; i < 3; i++)
            if (m->tseg[3 * t + i] != MESH_NONE) {
                /* count each edge once per end: from the lower triangle */
                int nt = slot_tri(m->tn[3 * t + i]);
                if (!mesh_is_ghost(m, nt) && nt < t)
                    continue;
                R->dir_start[m->tv[3 * t + mesh_next(i)] + 1]++;
                R->dir_start[m->tv[3 * t + mesh_prev(i)] + 1]++;
            }
    }
    for (int v = 0; v < n; v++)
        R->dir_start[v + 1] += R->dir_start[v];
    int total = R->dir_start[n];
    R->dir = gdr_malloc_array((size_t)total + 1, 2 * sizeof(double));
    R->dir_class = gdr_calloc((size_t)total + 1, 1);
    R->dir_owner = gdr_malloc_array((size_t)total + 1, sizeof(int));
    R->dir_twin = gdr_malloc_array((size_t)total + 1, sizeof(int));
    int *fill = gdr_malloc_array((size_t)n + 1, sizeof(int));
    if (!R->dir || !R->dir_class || !R->dir_owner || !R->dir_twin || !fill) {
        gdr_free(fill);
        return -1;
    }
    memcpy(fill, R->dir_start, (size_t)n * sizeof(int));
    for (int t = 0; t < m->ntris; t++) {
        if (mesh_is_dead(m, t) || mesh_is_ghost(m, t))
            continue;
        for (int i = 0; i < 3; i++) {
            if (m->tseg[3 * t + i] == MESH_NONE)
                continue;
            int nt = slot_tri(m->tn[3 * t + i]);
            if (!mesh_is_ghost(m, nt) && nt < t)
                continue;
            int a = m->tv[3 * t + mesh_next(i)], b = m->tv[3 * t + mesh_prev(i)];
            const double *pa = mesh_point(m, a), *pb = mesh_point(m, b);
            double dx = pb[0] - pa[0], dy = pb[1] - pa[1], len = sqrt(dx * dx + dy * dy);
            int ka = fill[a]++, kb = fill[b]++;
            R->dir[2 * ka] = dx / len, R->dir[2 * ka + 1] = dy / len;
            R->dir[2 * kb] = -dx / len, R->dir[2 * kb + 1] = -dy / len;
            R->dir_owner[ka] = a, R->dir_owner[kb] = b;
            R->dir_twin[ka] = kb, R->dir_twin[kb] = ka;
        }
    }
    gdr_free(fill);
    /* cos 60 = 0.5, cos 90 = 0 */
    for (int v = 0; v < n; v++)
        for (int k = R->dir_start[v]; k < R->dir_start[v + 1]; k++) {
            double best = -1;
            for (int j = R->dir_start[v]; j < R->dir_start[v + 1]; j++)
                if (j != k) {
                    double c = R->dir[2 * k] * R->dir[2 * j] + R->dir[2 * k + 1] * R->dir[2 * j + 1];
                    if (c > best)
                        best = c;
                }
            R->dir_class[k] = best > 0.5 ? CLASS_SMALL : best > 0 ? CLASS_RIGHT : CLASS_NONE;
        }
    R->vcap = n + 64;
    R->vtype = gdr_malloc_array((size_t)R->vcap, 1);
    R->on = gdr_malloc_array((size_t)R->vcap, 2 * sizeof(int));
    if (!R->vtype || !R->on)
        return -1;
    for (int v = 0; v < n; v++) {
        R->vtype[v] = VT_INPUT;
        R->on[2 * v] = R->on[2 * v + 1] = -1;
    }
    return 0;
}

/* ---- the arms of small input angles -------------------------------------
 *
 * An arm of a small-angle apex X is one of X's initial subsegments in a
 * small angle (a direction index k at X with class CLASS_SMALL).  Its
 * points are the points created on it (R->on names the initial
 * subsegment, so a point between two small angles belongs to both) and,
 * where the caller says so, the vertex at its far end.  Two points on
 * different arms of one small angle are the input's doing: a triangle
 * whose shortest edge joins two created ones is left alone
 * (protected_triangle), and neither kind makes a subsegment of the other
 * arm encroached (check_subsegment). */

/* The initial subsegment that subsegment a-b is part of, by its directions
 * at its two ends (-1, -1 if none): a created end's, or a-b's own. */
static void initial_subsegment(const struct refine *R, int a, int b, int *k0, int *k1)
{
    *k0 = *k1 = -1;
    if (a >= R->nverts0)
        *k0 = R->on[2 * a], *k1 = R->on[2 * a + 1];
    else if (b >= R->nverts0)
        *k0 = R->on[2 * b], *k1 = R->on[2 * b + 1];
    else
        for (int k = R->dir_start[a]; k < R->dir_start[a + 1]; k++)
            if (R->dir_owner[R->dir_twin[k]] == b)
                *k0 = k, *k1 = R->dir_twin[k];
}

/* The arm of X that vertex v lies on: a direction index at X, -2 for X
 * itself, -1 if none.  The far end counts only with far_ends. */
static int arm_of(const struct refine *R, int v, int x, int far_ends)
{
    if (v == x)
        return -2;
    if (v >= R->nverts0) {
        for (int j = 0; j < 2; j++) {
            int k = R->on[2 * v + j];
            if (k >= 0 && R->dir_owner[k] == x && R->dir_class[k] == CLASS_SMALL)
                return k;
        }
        return -1;
    }
    if (!far_ends || x >= R->nverts0)
        return -1;
    for (int k = R->dir_start[x]; k < R->dir_start[x + 1]; k++)
        if (R->dir_class[k] == CLASS_SMALL && R->dir_owner[R->dir_twin[k]] == v)
            return k;
    return -1;
}

/* Do arms j and k (or X itself, -2) of apex X differ and make a small
 * angle? */
static int arms_apart(const struct refine *R, int j, int k)
{
    if (j == -1 || k == -1 || j == k)
        return 0;
    if (j == -2 || k == -2)
        return 1;
    return R->dir[2 * j] * R->dir[2 * k] + R->dir[2 * j + 1] * R->dir[2 * k + 1] > 0.5;
}

/* The small-angle apex that makes p-q an edge across one of its angles:
 * p and q created points on two different arms of it, or one of them the
 * apex and the other a created point on its arm; -1 if none.  Not the
 * far ends: created points lie on concentric shells, while the ends of
 * two arms may be at any distances (a 15-degree wedge with arms 4 and 1
 * long must still be split). */
static int across_small_angle(const struct refine *R, int p, int q)
{
    for (int i = 0; i < 2; i++) {
        int v = i ? q : p;
        if (v < R->nverts0)
            continue;
        for (int j = 0; j < 2; j++) {
            int k = R->on[2 * v + j];
            if (k < 0 || R->dir_class[k] != CLASS_SMALL)
                continue;
            int x = R->dir_owner[k];
            if (arms_apart(R, arm_of(R, p, x, 0), arm_of(R, q, x, 0)))
                return x;
        }
    }
    return -1;
}

/* Does the subsegment a-b lie on an arm of a small angle that vertex w lies
 * on another arm of (w created, or the arm's far end)?  Then w does not
 * encroach upon it: on concentric shells the arms' points never encroach
 * upon each other's pieces in exact arithmetic, and rounded ones, or the
 * far ends of long thin wedges, would split the arms against each other
 * without end (a 1e-6-degree hull sliver took 10^8 triangles).  Triangles
 * that still need the split ask for it with their Steiner candidates. */
static int arm_against_arm(const struct refine *R, int a, int b, int w)
{
    int k0, k1;
    initial_subsegment(R, a, b, &k0, &k1);
    for (int j = 0; j < 2; j++) {
        int k = j ? k1 : k0;
        if (k < 0 || R->dir_class[k] != CLASS_SMALL)
            continue;
        int rw = arm_of(R, w, R->dir_owner[k], 1);
        if (rw >= 0 && arms_apart(R, k, rw))
            return 1;
    }
    return 0;
}

/* With input attributes: those of every vertex present before refinement
 * (input vertices, then segment crossings in creation order, interpolated
 * as export.c does without refinement). */
static int setup_attributes(struct refine *R)
{
    const struct gdr_input *in = R->r->in;
    const struct mesh *m = R->m;
    if (in->nattributes <= 0 || !in->attributes)
        return 0;
    size_t na = (size_t)in->nattributes;
    double *va = gdr_malloc_array((size_t)R->vcap, na * sizeof(double));
    if (!va)
        return -1;
    R->r->vattr = va;
    for (int v = 0; v < R->nverts0; v++) {
        if (m->orig[v] >= 0)
            memcpy(va + (size_t)v * na, in->attributes + (size_t)m->orig[v] * na,
                   na * sizeof(double));
        else
            memset(va + (size_t)v * na, 0, na * sizeof(double));
    }
    const struct cdt *c = &R->r->cdt;
    for (int k = 0; k < c->nsteiner; k++)
        attributes_on_segment(R, c->steiner[k].v, c->steiner[k].a, c->steiner[k].b,
                              c->steiner[k].t);
    return 0;
}

/* ---- the bad-triangle queue -------------------------------------------- */

/* Is triangle t above its area bound (global, regional or per previous
 * triangle), or does the user's test (-u) say it is too big? */
/* The area bound that applies in region reg (scaled), 0 if none. */
static double area_bound_at(const struct refine *R, int reg)
{
    double bound = R->area_bound;
    if (reg > 0 && reg < R->nregion_area && R->region_area[reg] > 0 &&
        (bound <= 0 || R->region_area[reg] < bound))
        bound = R->region_area[reg];
    return bound;
}

static int too_big_pts(const struct refine *R, const double *a, const double *b,
                       const double *c, int reg)
{
    double area2 = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    double bound = area_bound_at(R, reg);
    if (bound > 0 && 0.5 * area2 > bound)
        return 1;
    const struct gdr_options *o = R->r->opts;
    if (o->user_test && o->user_test_fn) {
        /* the user sees the caller's coordinates, not the rescaled ones */
        int e = R->r->exponent;
        double ua[2] = {ldexp(a[0], e), ldexp(a[1], e)}, ub[2] = {ldexp(b[0], e), ldexp(b[1], e)},
               uc[2] = {ldexp(c[0], e), ldexp(c[1], e)};
        if (o->user_test_fn(o->user_test_context, ua, ub, uc, ldexp(0.5 * area2, 2 * e)))
            return 1;
    }
    return 0;
}

static int too_big(const struct refine *R, int t)
{
    const struct mesh *m = R->m;
    return too_big_pts(R, mesh_point(m, m->tv[3 * t]), mesh_point(m, m->tv[3 * t + 1]),
                       mesh_point(m, m->tv[3 * t + 2]), m->treg[t]);
}


static int clamp(int k, int n)
{
    return k < 0 ? 0 : k >= n ? n - 1 : k;
}

/* 0: good; otherwise 1 + the bucket it belongs in (the top comment).  With
 * angle, the progress class of an angle-bad triangle, else -1. */
static int badness_pts(const struct refine *R, const double *a, const double *b,
                       const double *c, int reg, int *angle)
{
    double l0 = dist2(b, c), l1 = dist2(c, a), l2 = dist2(a, b);
    double lmin = l0 < l1 ? (l0 < l2 ? l0 : l2) : (l1 < l2 ? l1 : l2);
    double area2 = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    if (angle)
        *angle = -1;
    if (R->sin2_bound > 0) {
        /* sin^2 of the smallest angle = (2A)^2 lmin / (l0 l1 l2) */
        double sin2 = area2 * area2 * lmin / (l0 * l1 * l2);
        if (sin2 < R->sin2_bound) {
            double f = sin2 / R->sin2_bound;
            /* lmin = m 2^e, m in [0.5, 1): a quarter octave of the length
             * is half a step of e */
            int e;
            double mant = frexp(lmin, &e);
            int len = clamp(2 * e + (mant >= 0.70710678118654752) + NLENGTH / 2, NLENGTH);
            if (angle)
                *angle = clamp((int)(f * NPROGRESS), NPROGRESS);
            return 1 + len * NANGLE + clamp((int)(f * NANGLE), NANGLE);
        }
    }
    return too_big_pts(R, a, b, c, reg) ? 1 + NBUCKETS : 0;
}

static int badness(const struct refine *R, int t, int *angle)
{
    const struct mesh *m = R->m;
    return badness_pts(R, mesh_point(m, m->tv[3 * t]), mesh_point(m, m->tv[3 * t + 1]),
                       mesh_point(m, m->tv[3 * t + 2]), m->treg[t], angle);
}

/* For the view (strategy.h). */
static int view_bad(const void *ctx, const double *a, const double *b, const double *c, int reg)
{
    return badness_pts(ctx, a, b, c, reg, NULL);
}

static int push_bad(struct refine *R, int t)
{
    int angle, k = badness(R, t, &angle);
    if (!k)
        return 0;
    struct bucket *b = &R->q[k - 1];
    if (b->head > 0 && b->head == b->len)
        b->head = b->len = 0;
    R->full[(k - 1) / 64] |= (uint64_t)1 << ((k - 1) % 64);
    if ((k - 1) / 64 < R->from)
        R->from = (k - 1) / 64;
    if (grow((void **)&b->e, &b->cap, b->len + 1, sizeof *b->e))
        return -1;
    b->e[b->len++] = (struct bad){t, {R->m->tv[3 * t], R->m->tv[3 * t + 1], R->m->tv[3 * t + 2]},
                                  angle};
    if (angle >= 0)
        R->waiting[angle]++;
    return 0;
}

static int pop_bad(struct refine *R, struct bad *out)
{
    /* the first bucket with entries, by its bit: a scan over thousands of
     * empty buckets after every insertion cost a third more time */
    for (int w = R->from; w < (NBUCKETS + 64) / 64; w = ++R->from)
        while (R->full[w]) {
            int k = 64 * w + __builtin_ctzll(R->full[w]);
            struct bucket *b = &R->q[k];
            if (b->head < b->len) {
                *out = b->e[b->head++];
                if (out->angle >= 0)
                    R->waiting[out->angle]--;
                return 1;
            }
            R->full[w] &= ~((uint64_t)1 << (k % 64));
        }
    return 0;
}

static int still_there(const struct mesh *m, const struct bad *e)
{
    return !mesh_is_dead(m, e->t) && m->tv[3 * e->t] == e->v[0] &&
           m->tv[3 * e->t + 1] == e->v[1] && m->tv[3 * e->t + 2] == e->v[2];
}

/* ---- encroachment ------------------------------------------------------- */

/* Is point x inside the diametral circle (or lens) of a-b? */
static int encroaches(const struct refine *R, const double *a, const double *b,
                      const double *x)
{
    double ax = a[0] - x[0], ay = a[1] - x[1], bx = b[0] - x[0], by = b[1] - x[1];
    double dot = ax * bx + ay * by;
    if (dot >= 0)
        return 0;
    if (!R->lens)
        return 1;
    /* angle at x above 120 degrees: cos < -1/2 */
    return dot * dot > 0.25 * (ax * ax + ay * ay) * (bx * bx + by * by);
}

static int push_enc(struct refine *R, int a, int b, int forced)
{
    if (grow((void **)&R->enc, &R->enc_cap, R->nenc + 1, sizeof *R->enc))
        return -1;
    R->enc[R->nenc++] = (struct enc){a, b, forced};
    return 0;
}

/* Queue the subsegment at slot sl if a domain apex next to it encroaches. */
static int check_subsegment(struct refine *R, int sl)
{
    struct mesh *m = R->m;
    if (m->tseg[sl] == MESH_NONE)
        return 0;
    int t = slot_tri(sl), i = slot_corner(sl);
    int a = m->tv[3 * t + mesh_next(i)], b = m->tv[3 * t + mesh_prev(i)];
    const double *pa = mesh_point(m, a), *pb = mesh_point(m, b);
    int o = m->tn[sl];
    int sides[2][2] = {{t, i}, {slot_tri(o), slot_corner(o)}};
    for (int k = 0; k < 2; k++) {
        int tt = sides[k][0];
        if (!in_domain(m, tt))
            continue;
        int w = m->tv[3 * tt + sides[k][1]];
        if (encroaches(R, pa, pb, mesh_point(m, w)) && !arm_against_arm(R, a, b, w))
            return push_enc(R, a, b, 0);
    }
    return 0;
}

/* After an insertion: queue the new bad triangles and encroached
 * subsegments among the created triangles. */
static int after_insert(struct refine *R)
{
    struct insert_scratch *s = R->s;
    for (int k = 0; k < s->ncreated; k++) {
        int t = s->cavity[k];
        if (!in_domain(R->m, t))
            continue;
        if (push_bad(R, t))
            return -1;
        for (int i = 0; i < 3; i++)
            if (check_subsegment(R, 3 * t + i))
                return -1;
    }
    return 0;
}

/* ---- splitting a subsegment -------------------------------------------- */

/* Ask the program's strategy about the encroached subsegment a-b at slot
 * sl, in world coordinates: 1 with *tau set, 0 if it declined.  No segment function: midpoints. */
static int custom_segment(struct refine *R, int sl, const struct place_segment *ps, double *tau)
{
    if (!R->custom->segment) {
        *tau = 0.5;
        return 1;
    }
    if (strategy_view_at_segment(&R->view, sl))
        return 0;
    int e = R->r->exponent;
    const struct gdr_input *in = R->r->in;
    int seg = R->m->tseg[sl];
    struct gdr_bad_segment bs;
    bs.a[0] = ldexp(ps->a[0], e), bs.a[1] = ldexp(ps->a[1], e);
    bs.b[0] = ldexp(ps->b[0], e), bs.b[1] = ldexp(ps->b[1], e);
    bs.half_width = ps->half_width;
    bs.marker = seg >= 0 && seg < in->nsegments ? (in->segment_markers ? in->segment_markers[seg] : 0)
                                                 : 1;
    double t = NAN;
    if (R->custom->segment(R->custom->user, &bs, &R->view, &t) != 0)
        return 0;
    *tau = t;
    return 1;
}

enum { SPLIT_DONE = 0, SPLIT_SKIPPED = 1, SPLIT_NOMEM = -1 };

static int split_subsegment(struct refine *R, int a, int b)
{
    struct mesh *m = R->m;
    const struct gdr_options *opts = R->r->opts;
    int sl = insert_find_edge(m, R->s, a, b);
    if (sl == MESH_NONE || m->tseg[sl] == MESH_NONE)
        return SPLIT_SKIPPED; /* already split */
    /* -YY: no Steiner point on any segment; -Y: none on the boundary */
    int o = m->tn[sl];
    int boundary = !in_domain(m, slot_tri(sl)) || !in_domain(m, slot_tri(o));
    if (opts->no_steiner_boundary >= 2 || (opts->no_steiner_boundary == 1 && boundary)) {
        R->stats->unsplittable++;
        return SPLIT_SKIPPED;
    }
    int ca = corner_class(R, a, b), cb = corner_class(R, b, a);
    /* copies: add_vertex below may move the vertex array (a retried split
     * would read freed memory through pointers into it) */
    const double pa[2] = {mesh_point(m, a)[0], mesh_point(m, a)[1]};
    const double pb[2] = {mesh_point(m, b)[0], mesh_point(m, b)[1]};
    double tau = 0.5;
    int type;
    if (ca == CLASS_SMALL || cb == CLASS_SMALL) {
        /* concentric shells round the apex: a power of two near |s|/2 */
        int from_a = ca == CLASS_SMALL;
        double len = sqrt(dist2(pa, pb));
        int e;
        double f = frexp(0.5 * len, &e); /* 0.5 len = f 2^e, f in [0.5, 1) */
        double d = ldexp(1.0, f < 0.70710678118654752 ? e - 1 : e);
        tau = from_a ? d / len : 1 - d / len;
        if (ca == CLASS_SMALL && cb == CLASS_SMALL)
            tau = 0.5;
        type = VT_SHELL;
    } else if (ca == CLASS_RIGHT || cb == CLASS_RIGHT) {
        type = VT_C;
    } else {
        struct place_segment ps = {pa, pb, 0.5 * (1 - R->delta1)};
        int proposed = 1;
        if (R->custom)
            proposed = custom_segment(R, sl, &ps, &tau);
        else
            tau = R->strategy->segment(&R->place, &ps);
        if (!proposed || !(fabs(tau - 0.5) <= ps.half_width)) { /* also catches NaN */
            R->stats->fallbacks++;
            tau = 0.5;
        }
        type = VT_B;
    }
    /* the arms the point belongs to: those of the initial subsegment */
    int on0, on1;
    initial_subsegment(R, a, b, &on0, &on1);
    /*
     * A point placed on a segment is rounded: it lies on the edge or just
     * beside it, and next to a flat triangle between two nearly collinear
     * pieces of one segment the cavity method can fail.  Lawson insertion
     * (insert_flips) only needs the point inside one of the edge's two
     * triangles.  If it is in neither, nearby parameters are tried (counted
     * as a fallback), each of which rounds differently.
     */
    static const double nudge[] = {0, 0.01, -0.01, 0.02, -0.02, 0.05, -0.05, 0.1, -0.1};
    double p[2];
    int r = INSERT_FAILED, v = -1;
    for (size_t k = 0; k < sizeof nudge / sizeof nudge[0] && r == INSERT_FAILED; k++) {
        double t = tau + nudge[k];
        if (!(t > 0.2 && t < 0.8))
            continue;
        p[0] = pa[0] + t * (pb[0] - pa[0]);
        p[1] = pa[1] + t * (pb[1] - pa[1]);
        if ((p[0] == pa[0] && p[1] == pa[1]) || (p[0] == pb[0] && p[1] == pb[1]))
            break; /* too short for double precision */
        int t0 = holds(m, slot_tri(sl), p) ? slot_tri(sl)
                 : holds(m, slot_tri(m->tn[sl]), p) ? slot_tri(m->tn[sl]) : MESH_NONE;
        /* On an oblique hull edge the rounded point may fall just outside,
         * on the ghost's side, and may do so for every nearby parameter:
         * the neighbouring doubles include one on the inner side. */
        for (int d = 0; t0 == MESH_NONE && d < 8; d++) {
            static const int step[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1},
                                           {1, 1}, {1, -1}, {-1, 1}, {-1, -1}};
            double q[2] = {step[d][0] ? nextafter(p[0], step[d][0] * INFINITY) : p[0],
                           step[d][1] ? nextafter(p[1], step[d][1] * INFINITY) : p[1]};
            if (holds(m, slot_tri(sl), q))
                t0 = slot_tri(sl);
            else if (holds(m, slot_tri(m->tn[sl]), q))
                t0 = slot_tri(m->tn[sl]);
            if (t0 != MESH_NONE)
                p[0] = q[0], p[1] = q[1];
        }
        if (t0 == MESH_NONE)
            continue;
        double d2 = dist2(p, pa) < dist2(p, pb) ? dist2(p, pa) : dist2(p, pb);
        if (d2 < R->tiny2 || below_precision(R, p, d2)) {
            R->guarded = 1;
            return SPLIT_SKIPPED;
        }
        if ((v = add_vertex(R, p, type, on0, on1)) < 0)
            return SPLIT_NOMEM;
        attributes_on_segment(R, v, a, b, t);
        r = insert_flips(m, v, t0, sl, R->s);
        if (r != INSERT_OK)
            m->nverts--; /* take the vertex back */
        else if (k > 0)
            R->stats->fallbacks++;
    }
    if (r == INSERT_NOMEM)
        return SPLIT_NOMEM;
    if (r != INSERT_OK) {
        R->stats->unsplittable++;
        return SPLIT_SKIPPED;
    }
    R->steiner++;
    if (type == VT_B)
        R->stats->type_b++;
    else if (type == VT_C)
        R->stats->type_c++;
    else
        R->stats->type_shell++;
    return after_insert(R) ? SPLIT_NOMEM : SPLIT_DONE;
}

/* Would one more insertion (two more triangles, ghosts and the exterior
 * counted) pass --max-triangles?  A hard cap on memory, whatever the
 * bounds ask for. */
static int at_triangle_limit(struct refine *R)
{
    long limit = R->r->opts->max_triangles;
    if (limit > 0 && (long)R->m->nlive + 2 > limit)
        R->limited = 1;
    return R->limited;
}

static int drain_segments(struct refine *R)
{
    while (R->nenc > 0) {
        if (R->steiner >= R->cap || at_triangle_limit(R))
            return 0;
        struct enc e = R->enc[--R->nenc];
        int r = split_subsegment(R, e.a, e.b);
        if (r == SPLIT_NOMEM)
            return -1;
    }
    return 0;
}

/* ---- a bad triangle ------------------------------------------------------ */

/* The apex of the small input angle whose rule protects triangle t, or -1. */
static int protected_triangle(const struct refine *R, int t)
{
    const struct mesh *m = R->m;
    const int *tv = m->tv + 3 * t;
    double l[3];
    for (int i = 0; i < 3; i++)
        l[i] = dist2(mesh_point(m, tv[mesh_next(i)]), mesh_point(m, tv[mesh_prev(i)]));
    int k = l[0] <= l[1] ? (l[0] <= l[2] ? 0 : 2) : (l[1] <= l[2] ? 1 : 2);
    /* the apex itself and a point of its arms, or points of two different
     * arms of it -- not two points of one arm */
    return across_small_angle(R, tv[mesh_next(k)], tv[mesh_prev(k)]);
}

enum { TRI_DONE = 0, TRI_REQUEUE = 1, TRI_DROPPED = 2, TRI_NOMEM = -1 };

/* Ask the program's strategy about triangle t, in world coordinates.
 * Returns 1 with its proposal in p (internal coordinates), 0 if it
 * declined. */
static int custom_triangle(struct refine *R, int t, const struct place_triangle *pt, double p[2])
{
    int e = R->r->exponent;
    struct gdr_bad_triangle bt;
    for (int i = 0; i < 3; i++)
        bt.corner[i][0] = ldexp(pt->corner[i][0], e), bt.corner[i][1] = ldexp(pt->corner[i][1], e);
    bt.shortest = pt->shortest;
    bt.centre[0] = ldexp(pt->centre[0], e), bt.centre[1] = ldexp(pt->centre[1], e);
    bt.radius = ldexp(pt->radius, e);
    bt.region_radius = ldexp(pt->region, e);
    double off[2];
    place_offcentre(pt, off);
    bt.offcentre[0] = ldexp(off[0], e), bt.offcentre[1] = ldexp(off[1], e);
    bt.min_angle = R->sin2_bound > 0 ? R->r->opts->min_angle : 0;
    double bound = area_bound_at(R, R->m->treg[t]);
    bt.max_area = bound > 0 ? ldexp(bound, 2 * e) : 0;
    bt.in_theory = R->theory;
    double out[2] = {NAN, NAN};
    if (R->custom->triangle(R->custom->user, &bt, &R->view, out) != 0)
        return 0;
    p[0] = ldexp(out[0], -e), p[1] = ldexp(out[1], -e);
    return 1;
}

static int refine_triangle(struct refine *R, int t)
{
    struct mesh *m = R->m;
    const int *tv = m->tv + 3 * t;
    const double *c0 = mesh_point(m, tv[0]), *c1 = mesh_point(m, tv[1]), *c2 = mesh_point(m, tv[2]);
    struct place_triangle pt;
    pt.corner[0] = c0, pt.corner[1] = c1, pt.corner[2] = c2;
    double l[3] = {dist2(c1, c2), dist2(c2, c0), dist2(c0, c1)};
    pt.shortest = l[0] <= l[1] ? (l[0] <= l[2] ? 0 : 2) : (l[1] <= l[2] ? 1 : 2);
    circumcentre(c0, c1, c2, pt.centre);
    pt.radius = sqrt(dist2(pt.centre, c0));
    pt.region = pt.radius * (1 - R->delta2);
    pt.min_angle = R->theta;
    pt.offcentre = R->offcot;
    pt.theory = R->theory;
    pt.view = NULL;
    /* Strategies that look around (and the program's own) may propose a
     * point the insertion then refuses: those retry with the centre. */
    int own = R->custom || R->strategy->needs_view;
    if (own) {
        if (strategy_view_at(&R->view, t))
            return TRI_NOMEM;
        pt.view = &R->view;
    }

    double p[2];
    int proposed = 1;
    if (R->custom)
        proposed = custom_triangle(R, t, &pt, p);
    else
        R->strategy->triangle(&R->place, &pt, p);
    double dx = p[0] - pt.centre[0], dy = p[1] - pt.centre[1], d = sqrt(dx * dx + dy * dy);
    if (!proposed || !(d == d) || !isfinite(p[0]) || !isfinite(p[1])) {
        R->stats->fallbacks++;
        p[0] = pt.centre[0], p[1] = pt.centre[1];
    } else if (R->theory && d > pt.region) {
        /* outside the selection circle: the nearest point of it */
        R->stats->fallbacks++;
        double k = d > 0 ? pt.region / d : 0;
        p[0] = pt.centre[0] + dx * k, p[1] = pt.centre[1] + dy * k;
    } else if (!R->theory && !(d < pt.radius)) {
        /* no proof to confine it, but it must be in the circumdisk: a point
         * beyond it could lie anywhere, splitting far segments */
        R->stats->fallbacks++;
        p[0] = pt.centre[0], p[1] = pt.centre[1];
    }

retry:;
    int at_centre = p[0] == pt.centre[0] && p[1] == pt.centre[1];
    int blocked = MESH_NONE;
    int where = strategy_walk(m, t, p, &blocked);
    if (where == MESH_NONE) {
        if (blocked == MESH_NONE)
            return TRI_DROPPED;
        int bt = slot_tri(blocked), bi = slot_corner(blocked);
        R->stats->rejected++;
        if (push_enc(R, m->tv[3 * bt + mesh_next(bi)], m->tv[3 * bt + mesh_prev(bi)], 1))
            return TRI_NOMEM;
        return TRI_REQUEUE;
    }
    int r = insert_cavity(m, p, where, MESH_NONE, R->s);
    if (r == INSERT_NOMEM)
        return TRI_NOMEM;
    if (own && !at_centre && (r == INSERT_DUPLICATE || insertion_radius2(R, p) < R->tiny2)) {
        /* on or next to a vertex: the centre instead */
        R->stats->fallbacks++;
        p[0] = pt.centre[0], p[1] = pt.centre[1];
        goto retry;
    }
    if (r == INSERT_DUPLICATE)
        return TRI_DROPPED;
    /* Segments on the cavity boundary that the point would encroach upon. */
    int found = 0;
    for (int k = 0; k < R->s->nbnd; k++) {
        int out = R->s->boundary[4 * k + 2];
        if (m->tseg[out] == MESH_NONE)
            continue;
        int a = R->s->boundary[4 * k], b = R->s->boundary[4 * k + 1];
        if (a == MESH_INFINITE || b == MESH_INFINITE)
            continue;
        if (encroaches(R, mesh_point(m, a), mesh_point(m, b), p) ||
            pred_orient2d(mesh_point(m, a), mesh_point(m, b), p) <= 0) {
            if (push_enc(R, a, b, 1))
                return TRI_NOMEM;
            found++;
        }
    }
    if (found) {
        R->stats->rejected++;
        return TRI_REQUEUE;
    }
    if (r != INSERT_OK && r != INSERT_FAILED)
        return TRI_DROPPED;
    double ir2 = insertion_radius2(R, p);
    if (ir2 < R->tiny2 || below_precision(R, p, ir2)) {
        R->guarded = 1;
        return TRI_DROPPED;
    }
    int v = add_vertex(R, p, VT_A, -1, -1);
    if (v < 0)
        return TRI_NOMEM;
    attributes_in_triangle(R, v, where);
    /* The cavity is not star-shaped only through rounding near segments:
     * then the point goes in by flips. */
    r = r == INSERT_OK ? insert_commit(m, v, R->s) : insert_flips(m, v, where, MESH_NONE, R->s);
    if (r == INSERT_NOMEM)
        return TRI_NOMEM;
    if (r != INSERT_OK) {
        m->nverts--;
        return TRI_DROPPED;
    }
    R->steiner++;
    R->stats->type_a++;
    return after_insert(R) ? TRI_NOMEM : TRI_DONE;
}

/* Tell the user where a small input angle keeps triangles below the bound:
 * the apex (in the caller's coordinates and numbering) and the angle. */
static void report_small_angle(struct refine *R, int apex)
{
    const struct gdr_options *o = R->r->opts;
    if (!o->message)
        return;
    /* atan2, not acos: a cosine rounds to 1 below about 1e-8 radians */
    double best = 4;
    for (int k = R->dir_start[apex]; k < R->dir_start[apex + 1]; k++)
        for (int j = R->dir_start[apex]; j < R->dir_start[apex + 1]; j++)
            if (j != k) {
                const double *u = R->dir + 2 * k, *w = R->dir + 2 * j;
                double a = atan2(fabs(u[0] * w[1] - u[1] * w[0]), u[0] * w[0] + u[1] * w[1]);
                if (a < best)
                    best = a;
            }
    double deg = best * (180 / 3.14159265358979323846);
    const double *p = mesh_point(R->m, apex);
    int e = R->r->exponent, orig = R->m->orig[apex];
    char msg[256], where[64];
    if (orig >= 0)
        snprintf(where, sizeof where, "vertex %d", orig + R->r->in->first_index);
    else
        snprintf(where, sizeof where, "the crossing of two segments");
    snprintf(msg, sizeof msg,
             "an input angle of %.3g degrees at %s (%.17g, %.17g) is below 60 "
             "degrees: the triangles it forces there are left below the angle bound",
             deg, where, ldexp(p[0], e), ldexp(p[1], e));
    o->message(o->message_context, msg);
}

/* ---- the loop ------------------------------------------------------------ */

/* Tell the caller's progress display how far refinement has got: the
 * triangle count and the smallest angle among the triangles waiting in the
 * queue (by its class), or the bound itself when only too-big triangles
 * wait: every other triangle already meets it. */
static void report_progress(const struct refine *R)
{
    const struct gdr_options *o = R->r->opts;
    double worst = 0;
    int k = 0;
    while (k < NPROGRESS && R->waiting[k] == 0)
        k++;
    if (k < NPROGRESS && R->sin2_bound > 0) {
        double s2 = (k + 0.5) / NPROGRESS * R->sin2_bound;
        worst = asin(sqrt(s2)) * (180 / 3.14159265358979323846);
    } else if (R->sin2_bound > 0) {
        worst = R->theta * (180 / 3.14159265358979323846); /* only area work left */
    }
    o->progress(o->progress_context, "refining", (long)R->m->nlive, worst);
}

static void refine_free(struct refine *R)
{
    for (int k = 0; R->q && k <= NBUCKETS; k++)
        gdr_free(R->q[k].e);
    gdr_free(R->q);
    gdr_free(R->enc);
    gdr_free(R->vtype); /* NULL once handed to the run */
    gdr_free(R->on);
    gdr_free(R->dir_start);
    gdr_free(R->dir);
    gdr_free(R->dir_class);
    gdr_free(R->dir_owner);
    gdr_free(R->dir_twin);
    gdr_free(R->region_area);
    gdr_free(R->reported);
    strategy_view_free(&R->view);
}

enum gdr_status refine_mesh(struct run *r, struct gdr_stats *stats, struct gdr_error *err)
{
    const struct gdr_options *opts = r->opts;
    const struct gdr_input *in = r->in;
    struct refine R;
    memset(&R, 0, sizeof R);
    R.r = r;
    R.m = &r->mesh;
    R.s = &r->scratch;
    R.stats = stats;
    R.custom = opts->custom_strategy;
    struct gdr_strategy zone; /* -Mz: the boundary-zone strategy (zone.c) */
    if (!R.custom && opts->strategy == 'z') {
        if (zone_strategy(opts->zone, &zone) != 0)
            return run_fail(err, GDR_ERR_USAGE, "%s", ZONE_NEEDED);
        R.custom = &zone;
    }
    R.strategy = place_find(opts->strategy && opts->strategy != '@' && opts->strategy != 'z'
                            ? opts->strategy : 'o');
    if (!R.strategy)
        return run_fail(err, GDR_ERR_USAGE, "unknown placement strategy -M%c", opts->strategy);
    R.place.rng = 0x5DEECE66Dull ^ (uint64_t)opts->seed;
    R.lens = opts->conforming_delaunay ? 0 : r->lens;
    R.offcot = INFINITY; /* no angle bound: off-centres are circumcentres */
    if (opts->quality && opts->min_angle > 0) {
        R.theta = opts->min_angle * (3.14159265358979323846 / 180);
        double s = sin(R.theta);
        R.sin2_bound = s * s;
        R.offcot = cos(R.theta / 2) / sin(R.theta / 2);
    }
    /* Selection parameters (validated by gdr_triangulate). */
    R.delta2 = r->delta2;
    R.delta1 = r->delta1;
    R.theory = r->theory;
    if (opts->area_limit && opts->max_area > 0)
        R.area_bound = ldexp(opts->max_area, -2 * r->exponent);
    if (opts->area_from_input) {
        /* bare -a: regional bounds, or per previous triangle with -r */
        int nreg = opts->refine ? in->ntriangles : in->nregions;
        R.nregion_area = nreg + 1;
        R.region_area = gdr_calloc((size_t)nreg + 1, sizeof(double));
        if (!R.region_area)
            return run_fail(err, GDR_ERR_NOMEM, "out of memory");
        for (int k = 0; k < nreg; k++) {
            double a = opts->refine ? (in->triangle_areas ? in->triangle_areas[k] : -1)
                                    : in->regions[4 * (size_t)k + 3];
            R.region_area[k + 1] = a > 0 ? ldexp(a, -2 * r->exponent) : 0;
        }
    }
    R.cap = opts->max_steiner >= 0 ? opts->max_steiner : INT32_MAX / 8;
    enum gdr_status st = GDR_OK;
    if (!(R.q = gdr_calloc((size_t)NBUCKETS + 1, sizeof *R.q)) || setup_corners(&R) ||
        setup_attributes(&R) ||
        !(R.reported = gdr_calloc((size_t)R.nverts0 + 1, 1))) {
        refine_free(&R);
        return run_fail(err, GDR_ERR_NOMEM, "out of memory");
    }

    struct mesh *m = R.m;
    int nomem = 0;
    /*
     * The runaway guard.  Delaunay refinement that cannot reach its bound
     * (above 20.7 degrees there is no proof) creates ever shorter edges; no
     * mesh gdr is asked for needs an edge 2^30 times shorter than both the
     * shortest edge of the input triangulation and the side of the smallest
     * area bound.  A point that would make one stops the loop.
     */
    double lmin = INFINITY;
    for (int t = 0; t < m->ntris; t++)
        if (in_domain(m, t))
            for (int i = 0; i < 3; i++) {
                double d = dist2(mesh_point(m, m->tv[3 * t + mesh_next(i)]),
                                 mesh_point(m, m->tv[3 * t + mesh_prev(i)]));
                if (d < lmin)
                    lmin = d;
            }
    double amin = R.area_bound > 0 ? R.area_bound : INFINITY;
    for (int k = 1; k < R.nregion_area; k++)
        if (R.region_area[k] > 0 && R.region_area[k] < amin)
            amin = R.region_area[k];
    R.tiny2 = ldexp(lmin < amin ? lmin : amin, -60);
    strategy_view_init(&R.view, m, r->exponent, view_bad, &R, R.tiny2, R.lens);
    /* Area bounds say up front how big the mesh will be: a triangle of area
     * A under bound B becomes about 2 A / B triangles.  Refuse a request
     * beyond the limit before spending the memory on it. */
    if (opts->max_triangles > 0 && (R.area_bound > 0 || R.nregion_area > 0)) {
        double estimate = 0;
        for (int t = 0; t < m->ntris; t++) {
            if (!in_domain(m, t))
                continue;
            double bound = R.area_bound;
            int reg = m->treg[t];
            if (reg > 0 && reg < R.nregion_area && R.region_area[reg] > 0 &&
                (bound <= 0 || R.region_area[reg] < bound))
                bound = R.region_area[reg];
            if (bound <= 0)
                continue;
            const double *a = mesh_point(m, m->tv[3 * t]), *b = mesh_point(m, m->tv[3 * t + 1]),
                         *c = mesh_point(m, m->tv[3 * t + 2]);
            double area = 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
            estimate += 2 * area / bound;
        }
        if (estimate > (double)opts->max_triangles) {
            refine_free(&R);
            return run_fail(err, GDR_ERR_USAGE,
                            "the area bound asks for about %.3g triangles, more than the "
                            "limit of %ld (--max-triangles=N raises it, 0 removes it)",
                            estimate, opts->max_triangles);
        }
    }
    /* ... and a budget: a mesh whose every edge were as short as the
     * shortest input edge (or the smallest area bound) would have about
     * domain area / that squared points; graded meshes need far fewer, so
     * GUARD_FACTOR times that is never reached by a refinement that ends. */
    if (opts->max_steiner < 0) {
        double area = 0;
        for (int t = 0; t < m->ntris; t++)
            if (in_domain(m, t)) {
                const double *a = mesh_point(m, m->tv[3 * t]), *b = mesh_point(m, m->tv[3 * t + 1]),
                             *c = mesh_point(m, m->tv[3 * t + 2]);
                area += 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
            }
        double unit = lmin < amin ? lmin : amin;
        double budget = GUARD_FACTOR * (area / unit) + GUARD_FACTOR * (double)in->npoints + 10000;
        R.cap = budget < (double)(INT32_MAX / 8) ? (long)budget : INT32_MAX / 8;
    }
    /* Encroached subsegments first, then every bad triangle. */
    for (int t = 0; t < m->ntris && !nomem; t++)
        if (in_domain(m, t))
            for (int i = 0; i < 3; i++)
                nomem |= check_subsegment(&R, 3 * t + i) != 0;
    nomem |= drain_segments(&R) != 0;
    for (int t = 0; t < m->ntris && !nomem; t++)
        if (in_domain(m, t))
            nomem |= push_bad(&R, t) != 0;
    struct bad e;
    int capped = 0; /* stopped with work left */
    unsigned long iterations = 0;
    while (!nomem && !R.guarded) {
        if (R.nenc > 0) {
            nomem |= drain_segments(&R) != 0;
            if ((R.steiner >= R.cap || R.limited) && R.nenc > 0) {
                capped = 1;
                break;
            }
            continue;
        }
        if (!pop_bad(&R, &e))
            break;
        int bad = still_there(m, &e) && in_domain(m, e.t) ? badness(&R, e.t, NULL) : 0;
        if (!bad)
            continue;
        int apex;
        if (R.sin2_bound > 0 && bad <= NBUCKETS && !too_big(&R, e.t) &&
            (apex = protected_triangle(&R, e.t)) >= 0) {
            stats->protected_triangles++;
            if (!R.reported[apex]) {
                R.reported[apex] = 1;
                report_small_angle(&R, apex);
            }
            continue;
        }
        if (R.steiner >= R.cap || at_triangle_limit(&R)) {
            capped = 1;
            break;
        }
        if (opts->progress && (++iterations & 4095) == 0)
            report_progress(&R);
        long before = R.steiner;
        int res = refine_triangle(&R, e.t);
        if (res == TRI_NOMEM) {
            nomem = 1;
        } else if (res == TRI_REQUEUE) {
            /* The segments in the way are split first; if none of them could
             * be (-Y, or too short for double precision), retrying would
             * loop: the triangle stays as it is. */
            nomem |= drain_segments(&R) != 0;
            if (R.steiner == before)
                stats->unsplittable++;
            else if (still_there(m, &e) && in_domain(m, e.t))
                nomem |= push_bad(&R, e.t) != 0;
            /* (a destroyed triangle's successors were queued as created) */
        }
    }
    if (nomem)
        st = run_fail(err, GDR_ERR_NOMEM, "out of memory");
    else if (R.guarded)
        stats->stopped = 2;
    if (R.precision && opts->message) {
        char msg[400];
        int e = r->exponent;
        snprintf(msg, sizeof msg,
                 "refinement reached the limit of double precision near (%.17g, %.17g): "
                 "a vertex would lie closer to another than 1/16 of the spacing of "
                 "doubles there; the input has a feature (such as a segment of length "
                 "%.3g) too small for its coordinates' magnitude to be meshed to the bound",
                 ldexp(R.precision_at[0], e), ldexp(R.precision_at[1], e),
                 ldexp(sqrt(lmin), e));
        opts->message(opts->message_context, msg);
    }
    else if (capped && R.limited)
        stats->stopped = 3;
    else if (capped)
        stats->stopped = opts->max_steiner >= 0 ? 1 : 2;
    stats->steiner_points += R.steiner;
    r->vtype = R.vtype; /* the point types, for the output */
    R.vtype = NULL;
    refine_free(&R);
    return st;
}
