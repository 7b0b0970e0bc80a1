/*
 * refine_arms.c - small input angles in refinement: the corners of the
 * input, the arms of its small angles, and the rules that keep their
 * triangles from being split without end (refine.c's top comment).
 */
#include "refine_arms.h"

#include "alloc.h"
#include "geom.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* ---- the arms of small input angles -------------------------------------
 *
 * An arm of a small-angle apex X is one of X's initial subsegments in a
 * small angle (a direction index k at X with class CLASS_SMALL).  Its
 * points are the points created on it (A->on names the initial
 * subsegment, so a point between two small angles belongs to both) and,
 * where the caller says so, the vertex at its far end.  Two points on
 * different arms of one small angle are the input's doing: a triangle
 * whose shortest edge joins two created ones is left alone
 * (arms_protected_triangle), and neither kind makes a subsegment of the
 * other arm encroached (arms_against_arm, in refine.c's check_subsegment). */

/* The input-angle class of the subsegment from corner x towards y. */
static int corner_dir(const struct refine_arms *A, int x, int y)
{
    if (x >= A->nverts0)
        return -1;
    const double *px = mesh_point(A->m, x), *py = mesh_point(A->m, y);
    double dx = py[0] - px[0], dy = py[1] - px[1], len = sqrt(dx * dx + dy * dy);
    int best = -1;
    double bestdot = -2;
    for (int k = A->dir_start[x]; k < A->dir_start[x + 1]; k++) {
        double d = (A->dir[2 * k] * dx + A->dir[2 * k + 1] * dy) / len;
        if (d > bestdot)
            bestdot = d, best = k;
    }
    return best;
}

/* The input-angle class of the subsegment from corner x towards y. */
int arms_corner_class(const struct refine_arms *A, int x, int y)
{
    int k = corner_dir(A, x, y);
    return k < 0 ? CLASS_NONE : A->dir_class[k];
}

/* Directions of all subsegments at every vertex present before refinement,
 * and for each the class of the smallest angle it makes with another. */
int arms_setup(struct refine_arms *A, const struct mesh *m, int vcap)
{
    A->m = m;
    int n = m->nverts;
    A->nverts0 = n;
    A->dir_start = gdr_calloc((size_t)n + 2, sizeof(int));
    if (!A->dir_start)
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
                A->dir_start[m->tv[3 * t + mesh_next(i)] + 1]++;
                A->dir_start[m->tv[3 * t + mesh_prev(i)] + 1]++;
            }
    }
    for (int v = 0; v < n; v++)
        A->dir_start[v + 1] += A->dir_start[v];
    int total = A->dir_start[n];
    A->dir = gdr_malloc_array((size_t)total + 1, 2 * sizeof(double));
    A->dir_class = gdr_calloc((size_t)total + 1, 1);
    A->dir_owner = gdr_malloc_array((size_t)total + 1, sizeof(int));
    A->dir_twin = gdr_malloc_array((size_t)total + 1, sizeof(int));
    int *fill = gdr_malloc_array((size_t)n + 1, sizeof(int));
    if (!A->dir || !A->dir_class || !A->dir_owner || !A->dir_twin || !fill) {
        gdr_free(fill);
        return -1;
    }
    memcpy(fill, A->dir_start, (size_t)n * sizeof(int));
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
            A->dir[2 * ka] = dx / len, A->dir[2 * ka + 1] = dy / len;
            A->dir[2 * kb] = -dx / len, A->dir[2 * kb + 1] = -dy / len;
            A->dir_owner[ka] = a, A->dir_owner[kb] = b;
            A->dir_twin[ka] = kb, A->dir_twin[kb] = ka;
        }
    }
    gdr_free(fill);
    /* cos 60 = 0.5, cos 90 = 0 */
    for (int v = 0; v < n; v++)
        for (int k = A->dir_start[v]; k < A->dir_start[v + 1]; k++) {
            double best = -1;
            for (int j = A->dir_start[v]; j < A->dir_start[v + 1]; j++)
                if (j != k) {
                    double c = A->dir[2 * k] * A->dir[2 * j] + A->dir[2 * k + 1] * A->dir[2 * j + 1];
                    if (c > best)
                        best = c;
                }
            A->dir_class[k] = best > 0.5 ? CLASS_SMALL : best > 0 ? CLASS_RIGHT : CLASS_NONE;
        }
    A->on = gdr_malloc_array((size_t)vcap, 2 * sizeof(int));
    if (!A->on)
        return -1;
    for (int v = 0; v < n; v++)
        A->on[2 * v] = A->on[2 * v + 1] = -1;
    return 0;
}

/* The initial subsegment that subsegment a-b is part of, by its directions
 * at its two ends (-1, -1 if none): a created end's, or a-b's own. */
void arms_initial_subsegment(const struct refine_arms *A, int a, int b, int *k0, int *k1)
{
    *k0 = *k1 = -1;
    if (a >= A->nverts0)
        *k0 = A->on[2 * a], *k1 = A->on[2 * a + 1];
    else if (b >= A->nverts0)
        *k0 = A->on[2 * b], *k1 = A->on[2 * b + 1];
    else
        for (int k = A->dir_start[a]; k < A->dir_start[a + 1]; k++)
            if (A->dir_owner[A->dir_twin[k]] == b)
                *k0 = k, *k1 = A->dir_twin[k];
}

/* The arm of X that vertex v lies on: a direction index at X, -2 for X
 * itself, -1 if none.  The far end counts only with far_ends. */
static int arm_of(const struct refine_arms *A, int v, int x, int far_ends)
{
    if (v == x)
        return -2;
    if (v >= A->nverts0) {
        for (int j = 0; j < 2; j++) {
            int k = A->on[2 * v + j];
            if (k >= 0 && A->dir_owner[k] == x && A->dir_class[k] == CLASS_SMALL)
                return k;
        }
        return -1;
    }
    if (!far_ends || x >= A->nverts0)
        return -1;
    for (int k = A->dir_start[x]; k < A->dir_start[x + 1]; k++)
        if (A->dir_class[k] == CLASS_SMALL && A->dir_owner[A->dir_twin[k]] == v)
            return k;
    return -1;
}

/* Do arms j and k (or X itself, -2) of apex X differ and make a small
 * angle? */
static int arms_apart(const struct refine_arms *A, int j, int k)
{
    if (j == -1 || k == -1 || j == k)
        return 0;
    if (j == -2 || k == -2)
        return 1;
    return A->dir[2 * j] * A->dir[2 * k] + A->dir[2 * j + 1] * A->dir[2 * k + 1] > 0.5;
}


int arms_apart_at(const struct refine_arms *A, int p, int q, int x)
{
    return arms_apart(A, arm_of(A, p, x, 1), arm_of(A, q, x, 1));
}

/* The small-angle apex that makes p-q an edge across one of its angles:
 * p and q created points on two different arms of it, or one of them the
 * apex and the other a created point on its arm; -1 if none.  Not the
 * far ends: created points lie on concentric shells, while the ends of
 * two arms may be at any distances (a 15-degree wedge with arms 4 and 1
 * long must still be split). */
static int across_small_angle(const struct refine_arms *A, int p, int q)
{
    for (int i = 0; i < 2; i++) {
        int v = i ? q : p;
        if (v < A->nverts0)
            continue;
        for (int j = 0; j < 2; j++) {
            int k = A->on[2 * v + j];
            if (k < 0 || A->dir_class[k] != CLASS_SMALL)
                continue;
            int x = A->dir_owner[k];
            if (arms_apart(A, arm_of(A, p, x, 0), arm_of(A, q, x, 0)))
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
int arms_against_arm(const struct refine_arms *A, int a, int b, int w)
{
    int k0, k1;
    arms_initial_subsegment(A, a, b, &k0, &k1);
    for (int j = 0; j < 2; j++) {
        int k = j ? k1 : k0;
        if (k < 0 || A->dir_class[k] != CLASS_SMALL)
            continue;
        int rw = arm_of(A, w, A->dir_owner[k], 1);
        if (rw >= 0 && arms_apart(A, k, rw))
            return 1;
    }
    return 0;
}

/* The apex of the small input angle whose rule protects triangle t, or -1. */
int arms_protected_triangle(const struct refine_arms *A, int t)
{
    const struct mesh *m = A->m;
    const int *tv = m->tv + 3 * t;
    double l[3];
    for (int i = 0; i < 3; i++)
        l[i] = geom_dist2(mesh_point(m, tv[mesh_next(i)]), mesh_point(m, tv[mesh_prev(i)]));
    int k = geom_shortest(l);
    /* the apex itself and a point of its arms, or points of two different
     * arms of it -- not two points of one arm */
    return across_small_angle(A, tv[mesh_next(k)], tv[mesh_prev(k)]);
}

/* Tell the user where a small input angle keeps triangles below the bound:
 * the apex (in the caller's coordinates and numbering) and the angle. */
void arms_report_small_angle(const struct refine_arms *A, int apex, int exponent,
                             int first_index, struct warn *warnings)
{
    double best = 4;
    for (int k = A->dir_start[apex]; k < A->dir_start[apex + 1]; k++)
        for (int j = A->dir_start[apex]; j < A->dir_start[apex + 1]; j++)
            if (j != k) {
                const double *u = A->dir + 2 * k, *w = A->dir + 2 * j;
                double a = geom_angle(u[0], u[1], w[0], w[1]);
                if (a < best)
                    best = a;
            }
    double deg = best * (180 / GEOM_PI);
    const double *p = mesh_point(A->m, apex);
    int e = exponent, orig = A->m->orig[apex];
    char where[64];
    if (orig >= 0)
        snprintf(where, sizeof where, "vertex %d", orig + first_index);
    else
        snprintf(where, sizeof where, "the crossing of two segments");
    warn_add(warnings, WARN_SMALL_ANGLE, deg,
             "an input angle of %.3g degrees at %s (%.17g, %.17g) is below 60 "
             "degrees: the triangles it forces there are left below the angle bound",
             deg, where, ldexp(p[0], e), ldexp(p[1], e));
}

void arms_free(struct refine_arms *A)
{
    gdr_free(A->on);
    gdr_free(A->dir_start);
    gdr_free(A->dir);
    gdr_free(A->dir_class);
    gdr_free(A->dir_owner);
    gdr_free(A->dir_twin);
    memset(A, 0, sizeof *A);
}

/* The input features a vertex lies on, by their end vertices: a created
 * segment point's initial subsegment (2), an input vertex itself (1), or
 * none (0: a Type-A point). */
static int arms_features(const struct refine_arms *A, int v, int out[2])
{
    if (v >= A->nverts0) {
        if (A->on[2 * v] < 0)
            return 0;
        out[0] = A->dir_owner[A->on[2 * v]], out[1] = A->dir_owner[A->on[2 * v + 1]];
        return 2;
    }
    out[0] = v;
    return 1;
}
/* Does w lie on a feature that meets the initial subsegment of a-b: one of
 * its ends, or a segment from one of them?  (A Type-A point never lies in
 * a diametral circle; it counts as meeting, so that it would be split at
 * once.) */
int arms_meets(const struct refine_arms *A, int a, int b, int w)
{
    int k0, k1;
    arms_initial_subsegment(A, a, b, &k0, &k1);
    if (k0 < 0)
        return 1;
    int e[2] = {A->dir_owner[k0], A->dir_owner[k1]}, f[2];
    int n = arms_features(A, w, f);
    if (n == 0)
        return 1;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < 2; j++) {
            if (f[i] == e[j])
                return 1;
            if (n == 1) /* an input vertex joined to an end by a segment */
                for (int k = A->dir_start[e[j]]; k < A->dir_start[e[j] + 1]; k++)
                    if (A->dir_owner[A->dir_twin[k]] == f[i])
                        return 1;
        }
    return 0;
}
