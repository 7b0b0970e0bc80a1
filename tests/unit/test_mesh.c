/*
 * test_mesh.c - the triangle store, insertion and Delaunay construction,
 * checked through their invariants (mesh.h) after every kind of input.
 */
#include "check.h"

#include "delaunay.h"
#include "insert.h"
#include "mesh.h"
#include "predicates.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static uint64_t rng_state = 12345;
static double uniform(void)
{
    rng_state = rng_state * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

/* Every invariant mesh.h promises, plus the Delaunay property. */
static void check_invariants(const struct mesh *m, int expect_vertices)
{
    int live = 0, ghosts = 0, bad_link = 0, bad_orient = 0, bad_delaunay = 0,
        bad_ghost = 0;
    for (int t = 0; t < m->ntris; t++) {
        if (mesh_is_dead(m, t))
            continue;
        live++;
        const int *tv = m->tv + 3 * t;
        for (int i = 0; i < 3; i++) {
            int s = 3 * t + i, o = m->tn[s];
            if (o < 0 || o >= 3 * m->ntris || m->tn[o] != s)
                bad_link++;
            /* the two sides of an edge name the same two vertices, reversed */
            const int *ov = m->tv + 3 * slot_tri(o);
            int oc = slot_corner(o);
            if (tv[mesh_next(i)] != ov[mesh_prev(oc)] || tv[mesh_prev(i)] != ov[mesh_next(oc)])
                bad_link++;
        }
        if (tv[0] == MESH_INFINITE || tv[1] == MESH_INFINITE)
            bad_ghost++;
        if (mesh_is_ghost(m, t)) {
            ghosts++;
            continue;
        }
        const double *a = mesh_point(m, tv[0]), *b = mesh_point(m, tv[1]),
                     *c = mesh_point(m, tv[2]);
        if (pred_orient2d(a, b, c) <= 0)
            bad_orient++;
        for (int i = 0; i < 3; i++) {
            int o = m->tn[3 * t + i], nt = slot_tri(o);
            if (mesh_is_ghost(m, nt))
                continue;
            const double *d = mesh_point(m, m->tv[3 * nt + slot_corner(o)]);
            if (pred_incircle(a, b, c, d) > 0)
                bad_delaunay++;
        }
    }
    CHECK_EQ_INT(bad_link, 0);
    CHECK_EQ_INT(bad_orient, 0);
    CHECK_EQ_INT(bad_delaunay, 0);
    CHECK_EQ_INT(bad_ghost, 0);
    CHECK_EQ_INT(live, m->nlive);
    /* A sphere with V vertices (infinity included) has 2V - 4 faces. */
    CHECK_EQ_INT(live, 2 * (expect_vertices + 1) - 4);
    CHECK(ghosts >= 3);
}

struct dups { int count; int last_dup, last_kept; };
static void count_dup(void *ctx, int dup, int kept)
{
    struct dups *d = ctx;
    d->count++;
    d->last_dup = dup;
    d->last_kept = kept;
}

/* Build from points in the given order (no reordering). */
static int build(struct mesh *m, const double *xy, int n, struct dups *d)
{
    struct insert_scratch s;
    insert_scratch_init(&s);
    mesh_init(m, n, 2 * n + 4);
    for (int i = 0; i < n; i++)
        mesh_add_vertex(m, xy[2 * i], xy[2 * i + 1], i);
    memset(d, 0, sizeof *d);
    int r = delaunay_build(m, &s, count_dup, d);
    insert_scratch_free(&s);
    return r;
}

static void test_store_free_list(void)
{
    struct mesh m;
    CHECK_EQ_INT(mesh_init(&m, 4, 4), 0);
    CHECK_EQ_INT(mesh_reserve_triangles(&m, 4), 0);
    int a = mesh_new_triangle(&m), b = mesh_new_triangle(&m);
    CHECK(a != b);
    m.tv[3 * a] = 0, m.tv[3 * b] = 0;
    mesh_kill_triangle(&m, a);
    CHECK(mesh_is_dead(&m, a));
    CHECK_EQ_INT(m.nlive, 1);
    CHECK_EQ_INT(mesh_new_triangle(&m), a); /* recycled first */
    CHECK_EQ_INT(m.ntris, 2);
    mesh_free(&m);
}

static void test_random(void)
{
    int sizes[] = {3, 4, 5, 10, 100, 1000, 20000};
    for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
        int n = sizes[k];
        double *xy = malloc(2 * sizeof(double) * n);
        for (int i = 0; i < 2 * n; i++)
            xy[i] = uniform();
        int *order = malloc(sizeof(int) * n);
        CHECK_EQ_INT(delaunay_order(xy, n, order), 0);
        /* the order is a permutation */
        char *seen = calloc(n, 1);
        int perm_ok = 1;
        for (int i = 0; i < n; i++) {
            if (order[i] < 0 || order[i] >= n || seen[order[i]])
                perm_ok = 0;
            else
                seen[order[i]] = 1;
        }
        CHECK(perm_ok);
        double *sorted = malloc(2 * sizeof(double) * n);
        for (int i = 0; i < n; i++)
            sorted[2 * i] = xy[2 * order[i]], sorted[2 * i + 1] = xy[2 * order[i] + 1];
        struct mesh m;
        struct dups d;
        CHECK_EQ_INT(build(&m, sorted, n, &d), DELAUNAY_OK);
        CHECK_EQ_INT(d.count, 0);
        check_invariants(&m, n);
        mesh_free(&m);
        free(xy), free(order), free(seen), free(sorted);
    }
}

/* A lattice in row order: every cell cocircular, every insertion on the
 * hull or collinear with hull edges. */
static void test_lattice_row_order(void)
{
    int k = 30, n = k * k;
    double *xy = malloc(2 * sizeof(double) * n);
    for (int i = 0; i < n; i++)
        xy[2 * i] = i % k, xy[2 * i + 1] = i / k;
    struct mesh m;
    struct dups d;
    CHECK_EQ_INT(build(&m, xy, n, &d), DELAUNAY_OK);
    check_invariants(&m, n);
    mesh_free(&m);
    free(xy);
}

static void test_collinear_then_off_line(void)
{
    /* 50 points on a line, then points on its extensions and one off it */
    double xy[2 * 60];
    int n = 0;
    for (int i = 0; i < 50; i++)
        xy[2 * n] = (i * 7) % 50, xy[2 * n + 1] = 2 * ((i * 7) % 50), n++;
    xy[2 * n] = 3, xy[2 * n + 1] = 1, n++;
    xy[2 * n] = -5, xy[2 * n + 1] = -10, n++;
    xy[2 * n] = 60, xy[2 * n + 1] = 120, n++;
    struct mesh m;
    struct dups d;
    CHECK_EQ_INT(build(&m, xy, n, &d), DELAUNAY_OK);
    check_invariants(&m, n);
    mesh_free(&m);

    CHECK_EQ_INT(build(&m, xy, 50, &d), DELAUNAY_COLLINEAR);
    mesh_free(&m);
}

static void test_duplicates(void)
{
    double xy[] = {0, 0, 1, 0, 0, 1, 1, 0, 0.25, 0.25, 0, 0, 0.25, 0.25};
    struct mesh m;
    struct dups d;
    CHECK_EQ_INT(build(&m, xy, 7, &d), DELAUNAY_OK);
    CHECK_EQ_INT(d.count, 3);
    check_invariants(&m, 4);
    mesh_free(&m);

    double same[] = {1, 1, 1, 1, 1, 1};
    CHECK_EQ_INT(build(&m, same, 3, &d), DELAUNAY_COLLINEAR);
    mesh_free(&m);
}

/* Points exactly on a circle (integer Pythagorean points): n - 2 triangles. */
static void test_cocircular(void)
{
    double xy[2 * 64];
    int n = 0;
    int r2 = 5 * 5 * 13 * 13; /* x^2 + y^2 = 65^2 has many integer points */
    for (int x = -65; x <= 65; x++) {
        for (int s = -1; s <= 1; s += 2) {
            int y2 = r2 - x * x, y = (int)lround(sqrt((double)y2));
            if (y * y != y2 || (y == 0 && s == 1))
                continue;
            xy[2 * n] = x, xy[2 * n + 1] = s * y, n++;
        }
    }
    struct mesh m;
    struct dups d;
    CHECK(n >= 20);
    CHECK_EQ_INT(build(&m, xy, n, &d), DELAUNAY_OK);
    check_invariants(&m, n);
    int real = 0;
    for (int t = 0; t < m.ntris; t++)
        real += !mesh_is_dead(&m, t) && !mesh_is_ghost(&m, t);
    CHECK_EQ_INT(real, n - 2);
    mesh_free(&m);
}

/* Vertex hints and insert_find_edge: after mesh_enable_vertex_hints every
 * vertex's hint is a live triangle with it; insertions keep the hints of
 * the vertices they touch, and whatever a hint says, mesh_vertex_hint
 * answers only with a triangle that has the vertex.  insert_find_edge
 * returns, for every edge, the slot where it runs b->a, from both ends
 * and with hints or without (then by walking from other places). */
static void test_hints_and_edge_slots(void)
{
    enum { N = 2000 };
    double *xy = malloc(2 * sizeof(double) * N);
    for (int i = 0; i < 2 * N; i++)
        xy[i] = uniform();
    struct mesh m;
    struct dups d;
    CHECK_EQ_INT(build(&m, xy, N / 2, &d), DELAUNAY_OK);
    CHECK_EQ_INT(mesh_enable_vertex_hints(&m), 0);
    int fresh = 1;
    for (int v = 0; v < m.nverts; v++) {
        int corner = -1, t = mesh_vertex_hint(&m, v, &corner);
        fresh &= t != MESH_NONE && m.tv[3 * t + corner] == v;
    }
    CHECK(fresh);
    /* the other half inserted with hints on */
    struct insert_scratch s;
    insert_scratch_init(&s);
    for (int i = N / 2; i < N; i++) {
        int v = mesh_add_vertex(&m, xy[2 * i], xy[2 * i + 1], i), twin;
        CHECK_EQ_INT(insert_vertex(&m, v, MESH_NONE, &s, &twin), INSERT_OK);
    }
    check_invariants(&m, N);
    int truthful = 1, found = 1, canonical = 1, edges = 0;
    for (int v = 0; v < m.nverts; v++) {
        int corner = -1, t = mesh_vertex_hint(&m, v, &corner);
        truthful &= t == MESH_NONE || (!mesh_is_dead(&m, t) && m.tv[3 * t + corner] == v);
    }
    for (int pass = 0; pass < 2; pass++) {
        if (pass == 1) /* no hints: every lookup walks, from wherever */
            for (int v = 0; v < m.nverts; v++)
                m.vtri[v] = MESH_NONE;
        for (int t = 0; t < m.ntris; t++) {
            if (mesh_is_dead(&m, t) || mesh_is_ghost(&m, t))
                continue;
            for (int i = 0; i < 3; i++) {
                int a = m.tv[3 * t + mesh_next(i)], b = m.tv[3 * t + mesh_prev(i)];
                m.last = slot_tri(m.tn[3 * t + i]); /* walks start beside it */
                int ab = insert_find_edge(&m, &s, a, b), ba = insert_find_edge(&m, &s, b, a);
                found &= ab != MESH_NONE && ba != MESH_NONE;
                /* a->b's answer runs b->a: it is the twin of this slot when
                 * this triangle has a->b */
                canonical &= ab == m.tn[3 * t + i] && ba == 3 * t + i;
                edges++;
            }
        }
    }
    CHECK(truthful);
    CHECK(found);
    CHECK(canonical);
    CHECK(edges > 6 * N);
    insert_scratch_free(&s);
    mesh_free(&m);
    free(xy);
}

int main(void)
{
    RUN(test_store_free_list);
    RUN(test_random);
    RUN(test_lattice_row_order);
    RUN(test_collinear_then_off_line);
    RUN(test_duplicates);
    RUN(test_cocircular);
    RUN(test_hints_and_edge_slots);
    return check_report("mesh");
}
