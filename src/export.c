/*
 * export.c - from the internal triangle store to the caller's arrays.
 *
 * Numbering.  Output vertices are the input's, in input order (duplicates
 * included, unused), followed by the vertices gdr created, in creation
 * order; -j keeps only the vertices some triangle uses; with -o2 the edge
 * midpoints follow (see add_midpoints).  Coordinates of
 * input vertices are copied from the input, so the internal rescaling never
 * shows; created vertices are scaled back exactly.
 *
 * Boundary markers follow Triangle's documented and observable rules:
 *   - a vertex keeps a nonzero input marker; a vertex marked 0 takes the
 *     marker of the first segment (in input order) with a nonzero marker
 *     that it lies on; if still 0 and on the mesh boundary, it gets 1;
 *   - a segment edge carries its segment's marker, or 1 if that is 0 and
 *     the edge is on the boundary; any other edge is 1 on the boundary, 0
 *     inside;
 *   - with -c every boundary edge is also written as a segment.
 */
#include "run.h"

#include "alloc.h"
#include "scale.h"

#include <math.h>
#include <string.h>

/* Which constraints are written as segments (run.h): the input's, and the
 * boundary constraint (number nseg) when it is the convex hull of -c. */
static int is_segment(const struct mesh *m, int slot, int nseg, int hull)
{
    int seg = mesh_segment(m, slot);
    return seg != MESH_NONE && (seg < nseg || (hull && seg == nseg));
}

static int segment_marker(const struct gdr_input *in, int seg, int nseg)
{
    return seg < nseg && in->segment_markers ? in->segment_markers[seg] : 0;
}

struct subseg {
    int slot, seg;
};

/* -o2: one node at the midpoint of each edge, numbered after the vertices
 * in edge order (node npoints + e for edge e, as Triangle numbers them), with
 * the edge's marker and the mean of its ends' attributes; the fourth, fifth
 * and sixth node of a triangle lie opposite its first, second and third
 * corner.  0.5 a + 0.5 b is the correctly rounded midpoint (each half is
 * exact) and cannot overflow. */
static enum gdr_status add_midpoints(struct gdr_mesh *out, const int *mid, const int *tri_id,
                                     int ntris)
{
    int np = out->npoints, ne = out->nedges, na = out->nattributes;
    size_t total = (size_t)np + (size_t)ne + 1;
    double *p = gdr_realloc(out->points, total * 2 * sizeof(double));
    if (p)
        out->points = p;
    int *mk = p ? gdr_realloc(out->point_markers, total * sizeof(int)) : NULL;
    if (mk)
        out->point_markers = mk;
    unsigned char *ty = mk ? gdr_realloc(out->point_types, total) : NULL;
    if (ty)
        out->point_types = ty;
    double *at = NULL;
    if (ty && na && (at = gdr_realloc(out->attributes, total * (size_t)na * sizeof(double))))
        out->attributes = at;
    if (!p || !mk || !ty || (na && !at))
        return GDR_ERR_NOMEM;
    for (int e = 0; e < ne; e++) {
        size_t a = (size_t)out->edges[2 * e], b = (size_t)out->edges[2 * e + 1];
        size_t v = (size_t)np + (size_t)e;
        for (int d = 0; d < 2; d++)
            p[2 * v + d] = 0.5 * p[2 * a + d] + 0.5 * p[2 * b + d];
        for (int q = 0; q < na; q++)
            at[v * na + q] = 0.5 * at[a * na + q] + 0.5 * at[b * na + q];
        mk[v] = out->edge_markers[e];
        ty[v] = GDR_POINT_MIDNODE;
    }
    out->npoints = np + ne;
    for (int t = 0; t < ntris; t++) {
        int k = tri_id[t];
        if (k < 0)
            continue;
        for (int i = 0; i < 3; i++)
            out->triangles[6 * (size_t)k + 3 + i] = np + mid[3 * t + i];
    }
    return GDR_OK;
}
/* The translation's working arrays, in output numbering before -j. */
struct export {
    const struct run *r;
    const struct gdr_input *in;
    const struct gdr_options *opts;
    const struct mesh *m;
    int n, na;           /* input vertices, attributes per vertex */
    int total;           /* output vertices before -j */
    int nseg, hull;      /* input segments written; -c's hull is one more */
    int order2;          /* -o2 */
    int ntri;            /* triangles of the domain */
    int nedges;          /* their edges (counted by number_triangles) */
    int *tri_id;         /* internal triangle -> output triangle, -1 outside */
    int *num;            /* internal vertex -> output vertex */
    char *flags;         /* 1 used, 2 boundary */
    int *newnum;         /* -j: output vertex -> the one kept, -1 */
    int *mk;             /* vertex markers */
    double *xy, *attr;   /* coordinates, attributes */
    struct subseg *sub;  /* the subsegments written, by input segment */
    int nsub;
    int *count;          /* their counting sort's buckets */
    int *mid;            /* -o2: slot -> edge number, whose midpoint node it gets */
};

static void export_free(struct export *x)
{
    gdr_free(x->tri_id), gdr_free(x->num), gdr_free(x->flags), gdr_free(x->newnum);
    gdr_free(x->mk), gdr_free(x->xy), gdr_free(x->attr), gdr_free(x->sub), gdr_free(x->count);
    gdr_free(x->mid);
}

/* The arrays by vertex and triangle, and the output vertex numbers (input
 * order, then creation order): 0, or -1 when out of memory. */
static int export_start(struct export *x, const struct run *r)
{
    const struct mesh *m = &r->mesh;
    memset(x, 0, sizeof *x);
    x->r = r;
    x->in = r->in;
    x->opts = r->opts;
    x->m = m;
    x->n = x->in->npoints;
    x->na = x->in->nattributes;
    int nsteiner = 0;
    for (int v = 0; v < m->nverts; v++)
        nsteiner += m->orig[v] < 0;
    x->total = x->n + nsteiner;
    x->nseg = x->opts->poly ? x->in->nsegments : 0;
    x->hull = x->opts->poly && x->opts->convex_hull;
    x->order2 = x->opts->order == 2;

    size_t total = (size_t)x->total + 1;
    x->tri_id = gdr_malloc_array((size_t)m->ntris + 1, sizeof(int));
    x->num = gdr_malloc_array((size_t)m->nverts + 1, sizeof(int));
    x->flags = gdr_calloc(total, 1);
    x->newnum = gdr_malloc_array(total, sizeof(int));
    x->mk = gdr_malloc_array(total, sizeof(int));
    x->xy = gdr_malloc_array(total, 2 * sizeof(double));
    x->attr = x->na ? gdr_malloc_array(total, (size_t)x->na * sizeof(double)) : NULL;
    if (!x->tri_id || !x->num || !x->flags || !x->newnum || !x->mk || !x->xy ||
        (x->na && !x->attr))
        return -1;
    for (int v = 0, k = 0; v < m->nverts; v++)
        x->num[v] = m->orig[v] >= 0 ? m->orig[v] : x->n + k++;
    return 0;
}

/* The triangles are visited in slot order, and their corners and
 * neighbours lie anywhere in memory: at 10^6 input points the loops below
 * missed the cache on most of them (a quarter of the run's misses).  So
 * they ask for the memory some iterations ahead; a hint only. */
#if defined(__GNUC__) || defined(__clang__)
#define PREFETCH(p) __builtin_prefetch(p)
#else
#define PREFETCH(p) ((void)(p))
#endif
enum { AHEAD = 16 };

/* Number the domain's triangles; flag the vertices they use, and those on
 * the domain's boundary; count the edges. */
static void number_triangles(struct export *x)
{
    /* in locals: a store through the char array flags may alias anything,
     * so the compiler reloaded every field and array after each one */
    const struct mesh *m = x->m;
    const int *tv = m->tv, *tn = m->tn, *num = x->num;
    int *tri_id = x->tri_id, ntri = x->ntri, ntris = m->ntris, nedges = 0;
    char *flags = x->flags;
    /* first the numbers, in one sequential pass; then a triangle's
     * neighbours are judged by their number, one random read each instead
     * of two (corners and region) */
    for (int t = 0; t < ntris; t++)
        tri_id[t] = mesh_in_domain(m, t) ? ntri++ : -1;
    x->ntri = ntri;
    for (int t = 0; t < ntris; t++) {
        if (t + 2 * AHEAD < ntris && tri_id[t + 2 * AHEAD] >= 0)
            for (int i = 0; i < 3; i++)
                PREFETCH(num + tv[3 * (t + 2 * AHEAD) + i]);
        if (t + AHEAD < ntris && tri_id[t + AHEAD] >= 0)
            for (int i = 0; i < 3; i++) {
                int f = 3 * (t + AHEAD) + i;
                PREFETCH(flags + num[tv[f]]);
                PREFETCH(tri_id + slot_tri(tn[f]));
            }
        if (tri_id[t] < 0)
            continue;
        int v[3] = {num[tv[3 * t]], num[tv[3 * t + 1]], num[tv[3 * t + 2]]};
        for (int i = 0; i < 3; i++) {
            flags[v[i]] |= 1;
            int nt = slot_tri(tn[3 * t + i]);
            if (tri_id[nt] < 0) {
                flags[v[mesh_next(i)]] |= 2;
                flags[v[mesh_prev(i)]] |= 2;
            }
            /* an edge is counted from its lower-numbered triangle, or its
             * only one (export_edges lists them so) */
            if (tri_id[nt] < 0 || t < nt)
                nedges++;
        }
    }
    x->nedges = nedges;
}

/* Coordinates, attributes and input markers in output numbering. */
static void vertex_values(struct export *x)
{
    const struct mesh *m = x->m;
    const struct run *r = x->r;
    int n = x->n, na = x->na;
    double *attr = x->attr;
    memcpy(x->xy, x->in->points, 2 * sizeof(double) * (size_t)n);
    if (na)
        memcpy(attr, x->in->attributes, sizeof(double) * (size_t)na * (size_t)n);
    for (int i = 0; i < n; i++)
        x->mk[i] = x->in->point_markers ? x->in->point_markers[i] : 0;
    for (int v = 0; v < m->nverts; v++) {
        int j = x->num[v];
        if (j < n)
            continue;
        scale_back(m->xy + 2 * (size_t)v, 2, r->exponent, x->xy + 2 * (size_t)j);
        x->mk[j] = 0;
        if (na)
            memset(attr + (size_t)j * na, 0, sizeof(double) * (size_t)na);
    }
    /* Vertices created on a segment interpolate their attributes linearly;
     * creation order guarantees both ends are already known.  Refinement
     * interpolated those of every vertex it saw or made (r->vattr). */
    for (int v = 0; v < m->nverts && r->vattr; v++)
        if (x->num[v] >= n)
            memcpy(attr + (size_t)x->num[v] * na, r->vattr + (size_t)v * na,
                   sizeof(double) * (size_t)na);
    for (int k = 0; k < r->cdt.nsteiner && na && !r->vattr; k++) {
        const struct cdt_steiner *s = &r->cdt.steiner[k];
        double *dst = attr + (size_t)x->num[s->v] * na;
        const double *pa = attr + (size_t)x->num[s->a] * na;
        const double *pb = attr + (size_t)x->num[s->b] * na;
        for (int q = 0; q < na; q++)
            dst[q] = (1 - s->t) * pa[q] + s->t * pb[q];
    }
}

/* Subsegments that bound or cross the domain, grouped by input segment in
 * input order (a counting sort), each edge once: 0, or -1 when out of
 * memory. */
static int collect_subsegments(struct export *x)
{
    const struct mesh *m = x->m;
    int nseg = x->nseg, hull = x->hull;
    x->sub = gdr_malloc_array((size_t)m->ntris * 3 + 1, sizeof *x->sub);
    x->count = gdr_calloc((size_t)nseg + 2, sizeof(int));
    if (!x->sub || !x->count)
        return -1;
    for (int t = 0; t < m->ntris; t++) {
        if (mesh_is_dead(m, t) || mesh_is_ghost(m, t))
            continue;
        for (int i = 0; i < 3; i++) {
            int sl = 3 * t + i, seg = m->tseg[sl], nt = slot_tri(m->tn[sl]);
            if (!is_segment(m, sl, nseg, hull) || !(mesh_in_domain(m, t) || mesh_in_domain(m, nt)))
                continue;
            /* once per edge: from the domain side, the lower triangle */
            if (!mesh_in_domain(m, t) || (mesh_in_domain(m, nt) && nt < t))
                continue;
            x->sub[x->nsub++] = (struct subseg){sl, seg};
            x->count[seg]++;
        }
    }
    struct subseg *sorted = gdr_malloc_array((size_t)x->nsub + 1, sizeof *sorted);
    if (!sorted)
        return -1;
    for (int s = 0, sum = 0; s <= nseg + 1; s++) {
        int c = x->count[s];
        x->count[s] = sum;
        sum += c;
    }
    for (int k = 0; k < x->nsub; k++)
        sorted[x->count[x->sub[k].seg]++] = x->sub[k];
    gdr_free(x->sub);
    x->sub = sorted;
    return 0;
}

/* Markers of vertices marked 0: the first nonzero segment marker (in input
 * order) of a segment through them, else 1 on the boundary. */
static void boundary_markers(struct export *x)
{
    const struct mesh *m = x->m;
    for (int k = 0; k < x->nsub; k++) {
        int smark = segment_marker(x->in, x->sub[k].seg, x->nseg);
        if (smark == 0)
            continue;
        int t = slot_tri(x->sub[k].slot), i = slot_corner(x->sub[k].slot);
        int ends[2] = {x->num[m->tv[3 * t + mesh_next(i)]], x->num[m->tv[3 * t + mesh_prev(i)]]};
        for (int e = 0; e < 2; e++)
            if (x->mk[ends[e]] == 0)
                x->mk[ends[e]] = smark;
    }
    for (int i = 0; i < x->total; i++)
        if (x->mk[i] == 0 && (x->flags[i] & 2))
            x->mk[i] = 1;
}

/* The output vertices (-j: only those in use), their markers and types;
 * x->num becomes internal -> final output number.  0, or -1 when out of
 * memory. */
static int export_vertices(struct export *x, struct gdr_mesh *out)
{
    const struct mesh *m = x->m;
    const struct run *r = x->r;
    int na = x->na, np = 0;
    for (int i = 0; i < x->total; i++)
        x->newnum[i] = (!x->opts->jettison || (x->flags[i] & 1)) ? np++ : -1;
    out->npoints = np;
    out->nattributes = na;
    out->points = gdr_malloc_array((size_t)np + 1, 2 * sizeof(double));
    out->point_markers = gdr_malloc_array((size_t)np + 1, sizeof(int));
    out->point_types = gdr_calloc((size_t)np + 1, 1);
    if (na)
        out->attributes = gdr_malloc_array((size_t)np + 1, (size_t)na * sizeof(double));
    if (!out->points || !out->point_markers || !out->point_types || (na && !out->attributes))
        return -1;
    for (int i = 0; i < x->total; i++) {
        int j = x->newnum[i];
        if (j < 0)
            continue;
        out->points[2 * (size_t)j] = x->xy[2 * (size_t)i];
        out->points[2 * (size_t)j + 1] = x->xy[2 * (size_t)i + 1];
        out->point_markers[j] = x->mk[i];
        if (na)
            memcpy(out->attributes + (size_t)j * na, x->attr + (size_t)i * na,
                   sizeof(double) * (size_t)na);
    }
    for (int v = 0; v < m->nverts; v++) {
        int *num = x->num;
        num[v] = x->newnum[num[v]];
        /* refinement knows the type of every point it made; before it, a
         * vertex that is not the input's is a crossing of two segments */
        int type = r->vtype ? r->vtype[v] : GDR_POINT_INPUT;
        if (type == GDR_POINT_INPUT && m->orig[v] < 0)
            type = GDR_POINT_CROSSING;
        if (num[v] >= 0)
            out->point_types[num[v]] = (unsigned char)type;
    }
    for (int k = 0; k < r->cdt.nsteiner; k++)
        if (r->cdt.steiner[k].split && x->num[r->cdt.steiner[k].v] >= 0)
            out->point_types[x->num[r->cdt.steiner[k].v]] = GDR_POINT_SPLIT;
    return 0;
}

/* Triangles, neighbours (-n), triangle attributes (-r's, -A's); the count
 * of edges into out->nedges.  0, or -1 when out of memory. */
static int export_triangles(struct export *x, struct gdr_mesh *out)
{
    const struct mesh *m = x->m;
    const struct gdr_input *in = x->in;
    const struct gdr_options *opts = x->opts;
    int ntri = x->ntri;
    out->ntriangles = ntri;
    out->corners = x->order2 ? 6 : 3;
    out->triangles = gdr_malloc_array((size_t)ntri, (size_t)out->corners * sizeof(int));
    if (!out->triangles)
        return -1;
    if (opts->neighbors && !(out->neighbors = gdr_malloc_array((size_t)ntri, 3 * sizeof(int))))
        return -1;
    /* -r carries the previous mesh's triangle attributes; -A appends the
     * regional attribute as one more. */
    int nta = opts->refine ? in->ntriangle_attributes : 0;
    int regional = opts->regional_attributes && m->treg && !opts->refine;
    if (nta + regional > 0) {
        out->ntriangle_attributes = nta + regional;
        if (!(out->triangle_attributes =
                  gdr_malloc_array((size_t)ntri, (size_t)(nta + regional) * sizeof(double))))
            return -1;
    }
    for (int t = 0; t < m->ntris; t++) {
        if (t + AHEAD < m->ntris && x->tri_id[t + AHEAD] >= 0)
            for (int i = 0; i < 3; i++) {
                int f = 3 * (t + AHEAD) + i;
                PREFETCH(x->num + m->tv[f]);
                if (out->neighbors)
                    PREFETCH(x->tri_id + slot_tri(m->tn[f]));
            }
        int k = x->tri_id[t];
        if (k < 0)
            continue;
        for (int i = 0; i < 3; i++) {
            out->triangles[(size_t)out->corners * k + i] = x->num[m->tv[3 * t + i]];
            if (out->neighbors)
                out->neighbors[3 * (size_t)k + i] = x->tri_id[slot_tri(m->tn[3 * t + i])];
        }
        double *ta = out->triangle_attributes ? out->triangle_attributes +
                                                    (size_t)k * (nta + regional) : NULL;
        for (int q = 0; q < nta; q++)
            ta[q] = in->triangle_attributes[(size_t)(m->treg[t] - 1) * nta + q];
        if (regional) {
            int reg = m->treg[t];
            ta[nta] = reg > 0 ? in->regions[4 * (size_t)(reg - 1) + 2] : 0.0;
        }
    }
    out->nedges = x->nedges;
    return 0;
}

/* Edges (-e; -o2 numbers its midpoint nodes by them, then adds them).  An
 * edge is listed from its lower-numbered triangle, or its only one.  0, or
 * -1 when out of memory. */
static int export_edges(struct export *x, struct gdr_mesh *out)
{
    const struct mesh *m = x->m;
    int nedges = out->nedges;
    if (!x->opts->edges && !x->order2)
        return 0;
    out->edges = gdr_malloc_array((size_t)nedges + 1, 2 * sizeof(int));
    out->edge_markers = gdr_malloc_array((size_t)nedges + 1, sizeof(int));
    if (!out->edges || !out->edge_markers)
        return -1;
    if (x->order2 && !(x->mid = gdr_malloc_array((size_t)m->ntris + 1, 3 * sizeof(int))))
        return -1;
    int *mid = x->mid, e = 0;
    for (int t = 0; t < m->ntris; t++) {
        if (x->tri_id[t] < 0)
            continue;
        for (int i = 0; i < 3; i++) {
            int nt = slot_tri(m->tn[3 * t + i]);
            int boundary = x->tri_id[nt] < 0;
            if (!(boundary || t < nt)) {
                if (mid) /* the twin slot, in a triangle already seen */
                    mid[3 * t + i] = mid[m->tn[3 * t + i]];
                continue;
            }
            if (mid)
                mid[3 * t + i] = e;
            out->edges[2 * e] = x->num[m->tv[3 * t + mesh_next(i)]];
            out->edges[2 * e + 1] = x->num[m->tv[3 * t + mesh_prev(i)]];
            int seg = mesh_segment(m, 3 * t + i), mark = 0;
            if (seg != MESH_NONE)
                mark = segment_marker(x->in, seg, x->nseg);
            out->edge_markers[e] = mark == 0 && boundary ? 1 : mark;
            e++;
        }
    }
    if (x->order2 && add_midpoints(out, mid, x->tri_id, m->ntris) != GDR_OK)
        return -1;
    if (!x->opts->edges) {
        gdr_free(out->edges), gdr_free(out->edge_markers);
        out->edges = out->edge_markers = NULL;
    }
    return 0;
}

/* Subsegments for the .poly output (with -c the hull is among them), and
 * the input's holes and regions.  0, or -1 when out of memory. */
static int export_segments(struct export *x, struct gdr_mesh *out)
{
    const struct mesh *m = x->m;
    const struct gdr_input *in = x->in;
    out->segments = gdr_malloc_array((size_t)x->nsub + 1, 2 * sizeof(int));
    out->segment_markers = gdr_malloc_array((size_t)x->nsub + 1, sizeof(int));
    if (!out->segments || !out->segment_markers)
        return -1;
    int ns = 0;
    for (int k = 0; k < x->nsub; k++) {
        const struct subseg *s = &x->sub[k];
        int t = slot_tri(s->slot), i = slot_corner(s->slot);
        int boundary = x->tri_id[slot_tri(m->tn[s->slot])] < 0;
        int mark = segment_marker(in, s->seg, x->nseg);
        int u = m->tv[3 * t + mesh_next(i)], v = m->tv[3 * t + mesh_prev(i)];
        if (s->seg < x->nseg) {
            /* written in the direction of the input segment */
            const double *a = in->points + 2 * (size_t)in->segments[2 * (size_t)s->seg];
            const double *b = in->points + 2 * (size_t)in->segments[2 * (size_t)s->seg + 1];
            const double *pu = mesh_point(m, u), *pv = mesh_point(m, v);
            if ((pv[0] - pu[0]) * (b[0] - a[0]) + (pv[1] - pu[1]) * (b[1] - a[1]) < 0) {
                int w = u;
                u = v;
                v = w;
            }
        }
        out->segments[2 * ns] = x->num[u];
        out->segments[2 * ns + 1] = x->num[v];
        out->segment_markers[ns++] = mark == 0 && boundary ? 1 : mark;
    }
    out->nsegments = ns;
    if (in->nholes > 0) {
        if (!(out->holes = gdr_malloc_array((size_t)in->nholes, 2 * sizeof(double))))
            return -1;
        memcpy(out->holes, in->holes, 2 * sizeof(double) * (size_t)in->nholes);
        out->nholes = in->nholes;
    }
    if (in->nregions > 0) {
        if (!(out->regions = gdr_malloc_array((size_t)in->nregions, 4 * sizeof(double))))
            return -1;
        memcpy(out->regions, in->regions, 4 * sizeof(double) * (size_t)in->nregions);
        out->nregions = in->nregions;
    }
    return 0;
}

enum gdr_status export_mesh(struct run *r, struct gdr_mesh *out,
                            struct gdr_error *err)
{
    struct export x;
    if (export_start(&x, r) != 0)
        goto nomem;
    number_triangles(&x);
    if (x.ntri == 0) {
        export_free(&x);
        return run_fail(err, GDR_ERR_INPUT,
                        "every triangle was removed by the holes and the exterior: "
                        "is the boundary closed?");
    }
    vertex_values(&x);
    if (r->mesh.tseg && x.nseg + x.hull > 0 && collect_subsegments(&x) != 0)
        goto nomem;
    boundary_markers(&x);
    if (export_vertices(&x, out) != 0 || export_triangles(&x, out) != 0 ||
        export_edges(&x, out) != 0 || (r->mesh.tseg && export_segments(&x, out) != 0))
        goto nomem;
    export_free(&x);
    return GDR_OK;

nomem:
    export_free(&x);
    gdr_mesh_free(out);
    return run_fail(err, GDR_ERR_NOMEM, "out of memory");
}
