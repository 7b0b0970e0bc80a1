/*
 * test_coarsen.c - vertex removal (coarsen.h) against an independent
 * construction: removing vertices from a Delaunay triangulation must leave
 * the Delaunay triangulation of the vertices that remain.
 */
#include "check.h"

#include "coarsen.h"
#include "delaunay.h"
#include "insert.h"
#include "mesh.h"
#include "predicates.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static uint64_t rng_state = 777;
static double uniform(void)
{
    rng_state = rng_state * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

/* The Delaunay triangulation of xy[0..n-1], in that order, with segment and
 * region arrays (no segments, every triangle in region 0). */
static void build(struct mesh *m, const double *xy, int n)
{
    struct insert_scratch s;
    insert_scratch_init(&s);
    CHECK_EQ_INT(mesh_init(m, n, 2 * n + 4), 0);
    for (int i = 0; i < n; i++)
        mesh_add_vertex(m, xy[2 * i], xy[2 * i + 1], i);
    CHECK_EQ_INT(delaunay_build(m, &s, NULL, NULL), DELAUNAY_OK);
    CHECK_EQ_INT(mesh_enable_segments(m), 0);
    insert_scratch_free(&s);
}

static int cmp_key(const void *a, const void *b)
{
    const int64_t *x = a, *y = b;
    return *x < *y ? -1 : *x > *y;
}

/* The real triangles of m as sorted keys of their sorted corners. */
static int64_t *triangle_keys(const struct mesh *m, int *count)
{
    int64_t *k = malloc(sizeof *k * (size_t)(m->ntris + 1));
    int n = 0;
    for (int t = 0; t < m->ntris; t++) {
        if (mesh_is_dead(m, t) || mesh_is_ghost(m, t))
            continue;
        int v[3] = {m->tv[3 * t], m->tv[3 * t + 1], m->tv[3 * t + 2]};
        for (int i = 0; i < 2; i++)
            for (int j = i + 1; j < 3; j++)
                if (v[j] < v[i]) {
                    int x = v[i];
                    v[i] = v[j];
                    v[j] = x;
                }
        k[n++] = ((int64_t)v[0] << 42) | ((int64_t)v[1] << 21) | v[2];
    }
    qsort(k, (size_t)n, sizeof *k, cmp_key);
    *count = n;
    return k;
}

/* tn[] is an involution between the sides of each edge, every real
 * triangle is counter-clockwise, and every edge is locally Delaunay. */
static void check_store(const struct mesh *m)
{
    int bad_link = 0, bad_orient = 0, bad_delaunay = 0;
    for (int t = 0; t < m->ntris; t++) {
        if (mesh_is_dead(m, t))
            continue;
        for (int i = 0; i < 3; i++) {
            int s = 3 * t + i, o = m->tn[s];
            if (o < 0 || o >= 3 * m->ntris || m->tn[o] != s || mesh_is_dead(m, slot_tri(o)))
                bad_link++;
        }
        if (mesh_is_ghost(m, t))
            continue;
        const double *a = mesh_point(m, m->tv[3 * t]), *b = mesh_point(m, m->tv[3 * t + 1]),
                     *c = mesh_point(m, m->tv[3 * t + 2]);
        if (pred_orient2d(a, b, c) <= 0)
            bad_orient++;
        for (int i = 0; i < 3; i++) {
            int o = m->tn[3 * t + i], nt = slot_tri(o);
            if (!mesh_is_ghost(m, nt) &&
                pred_incircle(a, b, c, mesh_point(m, m->tv[3 * nt + slot_corner(o)])) > 0)
                bad_delaunay++;
        }
    }
    CHECK_EQ_INT(bad_link, 0);
    CHECK_EQ_INT(bad_orient, 0);
    CHECK_EQ_INT(bad_delaunay, 0);
}

static int accept_all(const void *ctx, const double *a, const double *b, const double *c,
                      int reg)
{
    (void)ctx, (void)a, (void)b, (void)c, (void)reg;
    return 0;
}

struct area_rule { const struct mesh *m; double max2; };
static int too_big(const void *ctx, const double *a, const double *b, const double *c, int reg)
{
    const struct area_rule *r = ctx;
    (void)reg;
    return pred_orient2d(a, b, c) > r->max2;
}

enum { KEEP = 204, ADDED = 300 };

/* Four far corners and 200 points inside them, then 300 more inside: the
 * added points are all inside the hull. */
static double *points(void)
{
    double *xy = malloc(sizeof(double) * 2 * (KEEP + ADDED));
    const double corners[8] = {-1, -1, 2, -1, 2, 2, -1, 2};
    memcpy(xy, corners, sizeof corners);
    for (int i = 8; i < 2 * (KEEP + ADDED); i++)
        xy[i] = uniform();
    return xy;
}

static void test_removing_everything_gives_the_delaunay_triangulation_of_the_rest(void)
{
    double *xy = points();
    struct mesh all, rest;
    build(&all, xy, KEEP + ADDED);
    build(&rest, xy, KEEP);
    unsigned char vtype[KEEP + ADDED];
    for (int v = 0; v < KEEP + ADDED; v++)
        vtype[v] = v < KEEP ? 0 : (unsigned char)(1 + v % 4);
    struct coarsen_rules c = {.first = KEEP, .bad = accept_all, .vtype = vtype};
    long on_segments = -1;
    CHECK_EQ_INT((int)coarsen_mesh(&all, &c, &on_segments), ADDED);
    CHECK_EQ_INT((int)on_segments, 0);
    CHECK_EQ_INT(all.nverts, KEEP);
    CHECK_EQ_INT((int)(c.removed_by_type[1] + c.removed_by_type[2] + c.removed_by_type[3] +
                       c.removed_by_type[4]), ADDED);
    CHECK_EQ_INT((int)c.removed_by_type[1], ADDED / 4);
    check_store(&all);
    int na, nr;
    int64_t *ka = triangle_keys(&all, &na), *kr = triangle_keys(&rest, &nr);
    CHECK_EQ_INT(na, nr);
    CHECK(na == nr && memcmp(ka, kr, sizeof *ka * (size_t)na) == 0);
    CHECK_EQ_INT(all.nlive, rest.nlive);
    free(ka);
    free(kr);
    mesh_free(&all);
    mesh_free(&rest);
    free(xy);
}

static void test_a_refusing_rule_is_obeyed(void)
{
    double *xy = points();
    struct mesh m;
    build(&m, xy, KEEP + ADDED);
    /* the largest triangle of the full triangulation, doubled area */
    double max2 = 0;
    for (int t = 0; t < m.ntris; t++)
        if (!mesh_is_dead(&m, t) && !mesh_is_ghost(&m, t)) {
            double a2 = pred_orient2d(mesh_point(&m, m.tv[3 * t]), mesh_point(&m, m.tv[3 * t + 1]),
                                      mesh_point(&m, m.tv[3 * t + 2]));
            if (a2 > max2)
                max2 = a2;
        }
    struct area_rule r = {&m, max2};
    struct coarsen_rules c = {.first = KEEP, .ctx = &r, .bad = too_big};
    long on_segments;
    long removed = coarsen_mesh(&m, &c, &on_segments);
    /* some points go, not all: the corners' triangles are the largest */
    CHECK(removed > 0 && removed < ADDED);
    CHECK_EQ_INT(m.nverts, KEEP + ADDED - (int)removed);
    check_store(&m);
    int over = 0;
    for (int t = 0; t < m.ntris; t++)
        if (!mesh_is_dead(&m, t) && !mesh_is_ghost(&m, t) &&
            too_big(&r, mesh_point(&m, m.tv[3 * t]), mesh_point(&m, m.tv[3 * t + 1]),
                    mesh_point(&m, m.tv[3 * t + 2]), 0))
            over++;
    CHECK_EQ_INT(over, 0);
    /* the kept vertices keep their coordinates, in creation order */
    int in_order = 1, at = KEEP;
    for (int v = KEEP; v < m.nverts; v++) {
        while (at < KEEP + ADDED && (xy[2 * at] != m.xy[2 * v] || xy[2 * at + 1] != m.xy[2 * v + 1]))
            at++;
        in_order &= at < KEEP + ADDED;
        at++;
    }
    CHECK(in_order);
    mesh_free(&m);
    free(xy);
}

int main(void)
{
    RUN(test_removing_everything_gives_the_delaunay_triangulation_of_the_rest);
    RUN(test_a_refusing_rule_is_obeyed);
    return check_report("coarsen");
}
