/*
 * test_strategy.c - placement strategies through the library API: a
 * program's own struct gdr_strategy in options.custom_strategy, the view
 * functions, the core's checks on bad proposals, -M@ parsing,
 * gdr_strategy_load's refusals, and the one registry of -M letters.
 */
#include "check.h"

#include "gdr.h"
#include "place.h"
#include "strategy_list.h"

#include <math.h>
#include <string.h>

/* A square with a square hole, a flat spike, and close pairs of loose
 * points, so that there are bad triangles and encroached segments. */
static const double pts[] = {0, 0, 10, 0, 10, 10, 0, 10, 3, 3, 6, 3, 6, 6, 3, 6, 5, 10.4,
                             1.5, 1, 1.8, 1.1, 7, 8, 7.05, 8.3, 8, 2, 8.4, 2.05};
static const int segs[] = {0, 1, 1, 2, 2, 8, 8, 3, 3, 0, 4, 5, 5, 6, 6, 7, 7, 4};
static const double hole[] = {4.5, 4.5};

static void input(struct gdr_input *in)
{
    memset(in, 0, sizeof *in);
    in->npoints = 15;
    in->points = (double *)pts;
    in->nsegments = 9;
    in->segments = (int *)segs;
    in->nholes = 1;
    in->holes = (double *)hole;
}

struct probe {
    long calls, segment_calls;
    int mode;                   /* 0: off-centre, 1: NaN, 2: far, 3: decline, 4: a corner */
    int view_ok;
};

static int probe_triangle(void *user, const struct gdr_bad_triangle *t,
                          const struct gdr_view *v, double out[2])
{
    struct probe *p = user;
    p->calls++;
    int n = gdr_view_count(v), found = 0;
    for (int k = 0; k < n; k++) {
        double c[3][2];
        int bad = gdr_view_triangle(v, k, c);
        int same = 0;
        for (int i = 0; i < 3; i++)
            same += c[i][0] == t->corner[i][0] && c[i][1] == t->corner[i][1];
        if (same == 3 && bad == 1)
            found = 1;
    }
    int nbad = -1;
    if (!found || gdr_view_cavity(v, t->corner[1], &nbad) != -1 ||
        gdr_view_triangle(v, n, NULL) != -1 || !(t->radius > 0) || t->in_theory != 1 ||
        !(fabs(t->min_angle - 20) < 1e-12))
        p->view_ok = 0;
    switch (p->mode) {
    case 1: out[0] = NAN, out[1] = 1; return 0;
    case 2: out[0] = 1e300, out[1] = -1e300; return 0;
    case 3: return 1;
    case 4: out[0] = t->corner[0][0], out[1] = t->corner[0][1]; return 0;
    default: out[0] = t->offcentre[0], out[1] = t->offcentre[1]; return 0;
    }
}

static int probe_segment(void *user, const struct gdr_bad_segment *s,
                         const struct gdr_view *v, double *t)
{
    struct probe *p = user;
    p->segment_calls++;
    if (gdr_view_count(v) < 1 || !(s->half_width >= 0 && s->half_width < 0.5))
        p->view_ok = 0;
    *t = p->mode == 1 ? NAN : p->mode == 2 ? 3.0 : 0.5;
    return p->mode == 3;
}

static enum gdr_status mesh(const char *sw, const struct gdr_strategy *s, struct gdr_mesh *m)
{
    struct gdr_options o;
    struct gdr_error e;
    struct gdr_input in;
    gdr_options_init(&o);
    input(&in);
    if (gdr_options_parse(&o, sw, &e) != GDR_OK)
        return e.status;
    o.custom_strategy = s;
    memset(m, 0, sizeof *m);
    return gdr_triangulate(&o, &in, m, &e);
}

static int same(const struct gdr_mesh *a, const struct gdr_mesh *b)
{
    return a->npoints == b->npoints && a->ntriangles == b->ntriangles &&
           memcmp(a->points, b->points, sizeof(double) * 2 * (size_t)a->npoints) == 0 &&
           memcmp(a->triangles, b->triangles, sizeof(int) * 3 * (size_t)a->ntriangles) == 0;
}

static void good(const struct gdr_mesh *m, double angle)
{
    char report[512];
    struct gdr_quality q;
    CHECK_EQ_INT(gdr_check(m, 0, report, sizeof report), GDR_OK);
    gdr_quality_compute(m, &q);
    CHECK(q.smallest_angle >= angle);
}

/* The program's own off-centres give -Mo's mesh exactly: the view changes
 * nothing, and world coordinates convert exactly. */
static void test_custom_offcentre_is_mo(void)
{
    struct probe p = {0, 0, 0, 1};
    struct gdr_strategy s = {"probe", probe_triangle, probe_segment, &p};
    struct gdr_mesh a, b;
    CHECK_EQ_INT(mesh("pq20Mo", NULL, &a), GDR_OK);
    CHECK_EQ_INT(mesh("pq20", &s, &b), GDR_OK);
    CHECK(same(&a, &b));
    CHECK(p.calls > 0);
    CHECK(p.segment_calls > 0);
    CHECK(p.view_ok);
    CHECK(b.stats.strategy == '@');
    good(&b, 20);
    gdr_mesh_free(&a);
    gdr_mesh_free(&b);
}

/* Bad proposals: the mesh is still valid and meets the bound, and each
 * correction is counted. */
static void test_bad_proposals_fall_back(void)
{
    for (int mode = 1; mode <= 4; mode++) {
        struct probe p = {0, 0, mode, 1};
        struct gdr_strategy s = {"bad", probe_triangle, probe_segment, &p};
        struct gdr_mesh m;
        CHECK_EQ_INT(mesh("pq20", &s, &m), GDR_OK);
        good(&m, 20);
        CHECK(m.stats.fallbacks >= m.stats.type_a);
        CHECK(m.stats.fallbacks > 0);
        CHECK(p.calls > 0);
        gdr_mesh_free(&m);
        /* and above the proof's range */
        CHECK_EQ_INT(mesh("pq30", &s, &m), GDR_OK);
        good(&m, 30);
        CHECK(m.stats.fallbacks > 0);
        gdr_mesh_free(&m);
    }
}

static void test_optimised(void)
{
    struct gdr_mesh m;
    CHECK_EQ_INT(mesh("pq20Mg", NULL, &m), GDR_OK);
    good(&m, 20);
    CHECK(m.stats.strategy == 'g');
    gdr_mesh_free(&m);
    CHECK_EQ_INT(mesh("pq30Mg", NULL, &m), GDR_OK);
    good(&m, 30);
    gdr_mesh_free(&m);
}

static void test_parse_and_load(void)
{
    struct gdr_options o;
    struct gdr_error e;
    gdr_options_init(&o);
    const char *sw = "pq25M@./x.so:0.5";
    CHECK_EQ_INT(gdr_options_parse(&o, sw, &e), GDR_OK);
    CHECK(o.strategy == '@');
    CHECK(o.strategy_plugin && strcmp(o.strategy_plugin, "./x.so:0.5") == 0);
    CHECK(o.quality && o.min_angle == 25);
    gdr_options_init(&o);
    CHECK_EQ_INT(gdr_options_parse(&o, "M@", &e), GDR_ERR_USAGE);
    /* '@' without a loaded strategy is refused, not silently -Mo */
    struct gdr_mesh m;
    CHECK_EQ_INT(mesh("pqM@./x.so", NULL, &m), GDR_ERR_USAGE);
    gdr_mesh_free(&m);

    const struct gdr_strategy *s = (const void *)&o;
    void *h = &o;
    CHECK_EQ_INT(gdr_strategy_load("./no/such/plugin.so", &s, &h, &e), GDR_ERR_USAGE);
    CHECK(s == NULL && h == NULL);
    CHECK(strstr(e.message, "cannot load the plug-in") != NULL);
    CHECK_EQ_INT(gdr_strategy_load("plugin.so", &s, &h, &e), GDR_ERR_USAGE);
    CHECK_EQ_INT(gdr_strategy_load(NULL, &s, &h, &e), GDR_ERR_USAGE);
    gdr_strategy_unload(NULL);
}

/* strategy_list.h is the one registry: every built-in letter has a row of
 * place_table, and place_table has no other. */
static void test_registry_and_table_agree(void)
{
    int listed = 0;
#define ROW_(l, synopsis, name, kind)                                  \
    CHECK((place_find(l) != NULL) == strategy_is_builtin(l));          \
    CHECK(strategy_kind(l) == (kind));                                 \
    listed += strategy_is_builtin(l);
    STRATEGY_LIST(ROW_)
#undef ROW_
    int rows = 0;
    for (const struct place_strategy *p = place_table; p->letter; p++, rows++)
        CHECK(strategy_is_builtin(p->letter));
    CHECK_EQ_INT(rows, listed);
    CHECK(strategy_kind('x') == -1 && !strategy_is_builtin('z') && !strategy_is_builtin('@'));
    CHECK(strategy_is_builtin(STRATEGY_DEFAULT));
}

int main(void)
{
    RUN(test_registry_and_table_agree);
    RUN(test_custom_offcentre_is_mo);
    RUN(test_bad_proposals_fall_back);
    RUN(test_optimised);
    RUN(test_parse_and_load);
    return check_report("strategy");
}
