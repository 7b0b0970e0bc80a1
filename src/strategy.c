/*
 * strategy.c - what a placement strategy may see and ask, and plug-ins.
 *
 * The view is read-only by construction: gdr_view_cavity() runs the same
 * cavity search as an insertion (insert_cavity, which only reads the mesh
 * and fills scratch arrays) on the view's own scratch, from the triangle
 * the straight walk reaches, and restores the one field the search may
 * touch (m->last, on a duplicate).  So a strategy can score any number of
 * candidates without changing what the run does next.
 *
 * Coordinates.  The core works on the input scaled by 2^-exponent (an exact
 * power of two, scale.c; there is no translation), so world coordinates are
 * ldexp(internal, exponent) and back, exactly for every representable
 * point.
 *
 * Plug-ins are opened with dlopen (in glibc's libc since 2.34: nothing more
 * to link) and must export gdr_plugin_strategy (gdr.h).
 */
#include "strategy.h"

#include "selection.h"

#include "alloc.h"
#include "predicates.h"
#include "error.h"
#include "geom.h"

#include <dlfcn.h>
#include <math.h>
#include <string.h>
#include <sys/stat.h>

void strategy_view_init(struct gdr_view *v, struct mesh *m, int exponent,
                        strategy_bad_fn bad, const void *ctx, double tiny2, double enc_cos2)
{
    memset(v, 0, sizeof *v);
    v->m = m;
    insert_scratch_init(&v->s);
    v->exponent = exponent;
    v->bad = bad;
    v->ctx = ctx;
    v->tiny2 = tiny2;
    v->enc_cos2 = enc_cos2;
    v->t = MESH_NONE;
}

void strategy_view_free(struct gdr_view *v)
{
    insert_scratch_free(&v->s);
    gdr_free(v->near);
    v->near = NULL;
    v->nnear = v->near_cap = 0;
}

static int near_add(struct gdr_view *v, int t)
{
    for (int k = 0; k < v->nnear; k++)
        if (v->near[k] == t)
            return 0;
    if (gdr_grow((void **)&v->near, &v->near_cap, v->nnear + 1, sizeof *v->near))
        return -1;
    v->near[v->nnear++] = t;
    return 0;
}

/* Every domain triangle around corner `corner` of triangle t, in rotation
 * order from t (the surface is closed, so the rotation comes back). */
static int near_around(struct gdr_view *v, int t, int corner)
{
    const struct mesh *m = v->m;
    for (int u = t, c = corner, guard = 0; guard <= m->ntris; guard++) {
        if (mesh_in_domain(m, u) && near_add(v, u))
            return -1;
        int sl = m->tn[3 * u + mesh_next(c)];
        u = slot_tri(sl);
        c = mesh_next(slot_corner(sl));
        if (u == t)
            break;
    }
    return 0;
}

int strategy_view_at(struct gdr_view *v, int t)
{
    v->t = t;
    v->nnear = 0;
    if (near_add(v, t))
        return -1;
    for (int i = 0; i < 3; i++)
        if (near_around(v, t, i))
            return -1;
    return 0;
}

int strategy_view_at_segment(struct gdr_view *v, int sl)
{
    const struct mesh *m = v->m;
    int t = slot_tri(sl), i = slot_corner(sl);
    if (!mesh_in_domain(m, t)) {
        int o = m->tn[sl];
        t = slot_tri(o), i = slot_corner(o);
    }
    v->t = t;
    v->nnear = 0;
    if (near_around(v, t, mesh_next(i)) || near_around(v, t, mesh_prev(i)))
        return -1;
    return 0;
}

int strategy_walk(const struct mesh *m, int t, const double *p, int *blocked)
{
    const double *a = mesh_point(m, m->tv[3 * t]), *b = mesh_point(m, m->tv[3 * t + 1]),
                 *c = mesh_point(m, m->tv[3 * t + 2]);
    double o[2] = {(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3};
    int came = -1;
    for (int guard = 0; guard <= m->ntris; guard++) {
        const int *tv = m->tv + 3 * t;
        int exit = -1, any = -1;
        for (int i = 0; i < 3; i++) {
            if (i == came)
                continue;
            const double *u = mesh_point(m, tv[mesh_next(i)]), *w = mesh_point(m, tv[mesh_prev(i)]);
            if (pred_orient2d(u, w, p) >= 0)
                continue;
            any = i;
            if (pred_orient2d(o, p, u) <= 0 && pred_orient2d(o, p, w) >= 0) {
                exit = i;
                break;
            }
        }
        if (any < 0)
            return t;
        if (exit < 0)
            exit = any;
        int sl = 3 * t + exit;
        if (m->tseg[sl] != MESH_NONE) {
            *blocked = sl;
            return MESH_NONE;
        }
        int nxt = m->tn[sl];
        t = slot_tri(nxt);
        came = slot_corner(nxt);
        if (!mesh_in_domain(m, t)) { /* cannot happen: the domain is closed */
            *blocked = MESH_NONE;
            return MESH_NONE;
        }
    }
    *blocked = MESH_NONE;
    return MESH_NONE;
}

/* sin^2 of the smallest angle of a b c */
static double min_sin2(const double *a, const double *b, const double *c)
{
    double l0 = geom_dist2(b, c), l1 = geom_dist2(c, a), l2 = geom_dist2(a, b);
    double lmin = l0 < l1 ? (l0 < l2 ? l0 : l2) : (l1 < l2 ? l1 : l2);
    double area2 = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    return area2 * area2 * lmin / (l0 * l1 * l2);
}

int strategy_cavity(struct gdr_view *v, const double *p, struct strategy_eval *e)
{
    struct mesh *m = v->m;
    if (!isfinite(p[0]) || !isfinite(p[1]) || v->t == MESH_NONE)
        return -1;
    if (!pred_coordinate_safe(p[0]) || !pred_coordinate_safe(p[1]))
        return -1;
    int blocked = MESH_NONE;
    int where = strategy_walk(m, v->t, p, &blocked);
    if (where == MESH_NONE)
        return -1;
    int last = m->last;
    int r = insert_cavity(m, p, where, MESH_NONE, &v->s);
    m->last = last;
    if (r != INSERT_OK)
        return -1;
    memset(e, 0, sizeof *e);
    e->worst_sin2 = 1;
    e->nearest2 = INFINITY;
    e->ncav = v->s.ncav;
    for (int k = 0; k < v->s.ncav; k++) {
        int t = v->s.cavity[k];
        const int *tv = m->tv + 3 * t;
        if (v->bad(v->ctx, mesh_point(m, tv[0]), mesh_point(m, tv[1]), mesh_point(m, tv[2]),
                   m->treg[t]))
            e->nbad++;
    }
    for (int k = 0; k < v->s.nbnd; k++) {
        const int *b = v->s.boundary + 4 * k;
        if (b[0] == MESH_INFINITE || b[1] == MESH_INFINITE)
            return -1; /* beyond the hull: not in the domain */
        const double *pa = mesh_point(m, b[0]), *pb = mesh_point(m, b[1]);
        double d2 = geom_dist2(p, pa);
        if (d2 < v->tiny2)
            return -1;
        if (d2 < e->nearest2)
            e->nearest2 = d2;
        if (m->tseg[b[2]] != MESH_NONE) {
            if (geom_sees_obtuse(pa, pb, p, v->enc_cos2))
                e->encroached++;
        }
        double s2 = min_sin2(pa, pb, p);
        if (s2 < e->worst_sin2)
            e->worst_sin2 = s2;
        if (v->bad(v->ctx, pa, pb, p, b[3]))
            e->newbad++;
    }
    return 0;
}

/* ---- the public view ---------------------------------------------------- */

int gdr_view_count(const struct gdr_view *v)
{
    return v ? v->nnear : 0;
}

int gdr_view_triangle(const struct gdr_view *v, int k, double corners[3][2])
{
    if (!v || k < 0 || k >= v->nnear)
        return -1;
    const struct mesh *m = v->m;
    const int *tv = m->tv + 3 * v->near[k];
    for (int i = 0; i < 3; i++) {
        const double *q = mesh_point(m, tv[i]);
        corners[i][0] = ldexp(q[0], v->exponent);
        corners[i][1] = ldexp(q[1], v->exponent);
    }
    return v->bad(v->ctx, mesh_point(m, tv[0]), mesh_point(m, tv[1]), mesh_point(m, tv[2]),
                  m->treg[v->near[k]]) != 0;
}

int gdr_view_cavity(const struct gdr_view *v, const double p[2], int *bad)
{
    if (!v || !p)
        return -1;
    double q[2] = {ldexp(p[0], -v->exponent), ldexp(p[1], -v->exponent)};
    struct strategy_eval e;
    /* the view's scratch is the only state this changes: not the mesh */
    if (strategy_cavity((struct gdr_view *)v, q, &e))
        return -1;
    if (bad)
        *bad = e.nbad;
    return e.ncav;
}

int gdr_view_in_region(const struct gdr_view *v, const double p[2])
{
    if (!v || !p || !v->sel)
        return -1;
    double q[2] = {ldexp(p[0], -v->exponent), ldexp(p[1], -v->exponent)};
    return selection_contains(v->sel, q);
}

/* ---- plug-ins --------------------------------------------------------- */

typedef const struct gdr_strategy *(*plugin_fn)(const char *argument);

enum gdr_status gdr_strategy_load(const char *spec, const struct gdr_strategy **strategy,
                                  void **handle, struct gdr_error *err)
{
    if (strategy)
        *strategy = NULL;
    if (handle)
        *handle = NULL;
    if (!spec || !strategy || !handle)
        return run_fail(err, GDR_ERR_USAGE, "gdr_strategy_load: NULL argument");
    /* FILE[:ARGUMENT]; a spec that names an existing file has no argument */
    char path[4096];
    const char *arg = "";
    struct stat sb;
    size_t len = strlen(spec);
    if (stat(spec, &sb) != 0) {
        const char *colon = strchr(spec, ':');
        if (colon) {
            len = (size_t)(colon - spec);
            arg = colon + 1;
        }
    }
    if (len == 0)
        return run_fail(err, GDR_ERR_USAGE, "-M@ needs a plug-in file: -M@./myplace.so[:argument]");
    if (len >= sizeof path)
        return run_fail(err, GDR_ERR_USAGE, "-M@: the plug-in's file name is too long");
    memcpy(path, spec, len);
    path[len] = '\0';
    /* dlopen searches the library path for a bare name: ask for ./ */
    if (!strchr(path, '/'))
        return run_fail(err, GDR_ERR_USAGE,
                        "-M@%s: give the plug-in as a path (e.g. -M@./%s), so that it is not "
                        "looked up in the system's library folders", path, path);
    void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        const char *why = dlerror();
        return run_fail(err, GDR_ERR_USAGE, "-M@%s: cannot load the plug-in: %s", path,
                        why ? why : "unknown error");
    }
    /* POSIX: a function pointer may be read through an object pointer */
    plugin_fn fn;
    void *sym = dlsym(h, "gdr_plugin_strategy");
    memcpy(&fn, &sym, sizeof fn);
    if (!sym) {
        dlclose(h);
        return run_fail(err, GDR_ERR_USAGE,
                        "-M@%s: the plug-in exports no function gdr_plugin_strategy "
                        "(see gdr.h, Placement strategies)", path);
    }
    /* the ABI it was built for, before anything of it runs */
    const int *abi = dlsym(h, "gdr_plugin_abi");
    if (!abi || *abi != GDR_PLUGIN_ABI) {
        int got = abi ? *abi : 0;
        dlclose(h);
        if (!abi)
            return run_fail(err, GDR_ERR_USAGE,
                            "-M@%s: the plug-in does not say which plug-in ABI it was built "
                            "for: rebuild it with GDR_PLUGIN_ABI_EXPORT; in its source "
                            "(gdr.h, Placement strategies)", path);
        return run_fail(err, GDR_ERR_USAGE,
                        "-M@%s: the plug-in was built for plug-in ABI %d; this gdr has ABI "
                        "%d: rebuild it against this gdr's gdr.h", path, got, GDR_PLUGIN_ABI);
    }
    const struct gdr_strategy *s = fn(arg);
    if (!s) {
        dlclose(h);
        return run_fail(err, GDR_ERR_USAGE, "-M@%s: the plug-in refused the argument \"%s\"",
                        path, arg);
    }
    if (!s->triangle) {
        dlclose(h);
        return run_fail(err, GDR_ERR_USAGE,
                        "-M@%s: the plug-in's strategy has no triangle function", path);
    }
    *strategy = s;
    *handle = h;
    return GDR_OK;
}

void gdr_strategy_unload(void *handle)
{
    if (handle)
        dlclose(handle);
}
