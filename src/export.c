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

enum gdr_status export_mesh(struct run *r, struct gdr_mesh *out,
                            struct gdr_error *err)
{
    const struct gdr_input *in = r->in;
    const struct gdr_options *opts = r->opts;
    const struct mesh *m = &r->mesh;
    int n = in->npoints, na = in->nattributes;
    int nsteiner = 0;
    for (int v = 0; v < m->nverts; v++)
        nsteiner += m->orig[v] < 0;
    int total = n + nsteiner; /* output vertices before -j */

    int *tri_id = gdr_malloc_array((size_t)m->ntris + 1, sizeof(int));
    int *num = gdr_malloc_array((size_t)m->nverts + 1, sizeof(int)); /* internal -> output */
    char *flags = gdr_calloc((size_t)total + 1, 1);                  /* 1 used, 2 boundary */
    int *newnum = gdr_malloc_array((size_t)total + 1, sizeof(int));  /* for -j */
    int *mk = gdr_malloc_array((size_t)total + 1, sizeof(int));
    double *xy = gdr_malloc_array((size_t)total + 1, 2 * sizeof(double));
    double *attr = na ? gdr_malloc_array((size_t)total + 1, (size_t)na * sizeof(double)) : NULL;
    struct subseg *sub = NULL;
    int *count = NULL;
    int nsub = 0, nseg = opts->poly ? in->nsegments : 0;
    int hull = opts->poly && opts->convex_hull;
    int order2 = opts->order == 2;
    int *mid = NULL; /* -o2: slot -> edge number, whose midpoint node it gets */
    if (!tri_id || !num || !flags || !newnum || !mk || !xy || (na && !attr))
        goto nomem;

    for (int v = 0, k = 0; v < m->nverts; v++)
        num[v] = m->orig[v] >= 0 ? m->orig[v] : n + k++;

    int ntri = 0;
    for (int t = 0; t < m->ntris; t++) {
        tri_id[t] = mesh_in_domain(m, t) ? ntri++ : -1;
        if (tri_id[t] < 0)
            continue;
        for (int i = 0; i < 3; i++) {
            flags[num[m->tv[3 * t + i]]] |= 1;
            int nt = slot_tri(m->tn[3 * t + i]);
            if (!mesh_in_domain(m, nt)) {
                flags[num[m->tv[3 * t + mesh_next(i)]]] |= 2;
                flags[num[m->tv[3 * t + mesh_prev(i)]]] |= 2;
            }
        }
    }
    if (ntri == 0) {
        gdr_free(tri_id), gdr_free(num), gdr_free(flags), gdr_free(newnum);
        gdr_free(mk), gdr_free(xy), gdr_free(attr);
        return run_fail(err, GDR_ERR_INPUT,
                        "every triangle was removed by the holes and the exterior: "
                        "is the boundary closed?");
    }

    /* Coordinates, attributes and input markers in output numbering. */
    memcpy(xy, in->points, 2 * sizeof(double) * (size_t)n);
    if (na)
        memcpy(attr, in->attributes, sizeof(double) * (size_t)na * (size_t)n);
    for (int i = 0; i < n; i++)
        mk[i] = in->point_markers ? in->point_markers[i] : 0;
    for (int v = 0; v < m->nverts; v++) {
        int j = num[v];
        if (j < n)
            continue;
        scale_back(m->xy + 2 * (size_t)v, 2, r->exponent, xy + 2 * (size_t)j);
        mk[j] = 0;
        if (na)
            memset(attr + (size_t)j * na, 0, sizeof(double) * (size_t)na);
    }
    /* Vertices created on a segment interpolate their attributes linearly;
     * creation order guarantees both ends are already known.  Refinement
     * interpolated those of every vertex it saw or made (r->vattr). */
    for (int v = 0; v < m->nverts && r->vattr; v++)
        if (num[v] >= n)
            memcpy(attr + (size_t)num[v] * na, r->vattr + (size_t)v * na,
                   sizeof(double) * (size_t)na);
    for (int k = 0; k < r->cdt.nsteiner && na && !r->vattr; k++) {
        const struct cdt_steiner *s = &r->cdt.steiner[k];
        double *dst = attr + (size_t)num[s->v] * na;
        const double *pa = attr + (size_t)num[s->a] * na, *pb = attr + (size_t)num[s->b] * na;
        for (int q = 0; q < na; q++)
            dst[q] = (1 - s->t) * pa[q] + s->t * pb[q];
    }

    /* Subsegments that bound or cross the domain, grouped by input segment
     * in input order (a counting sort), each edge once. */
    if (m->tseg && nseg + hull > 0) {
        sub = gdr_malloc_array((size_t)m->ntris * 3 + 1, sizeof *sub);
        count = gdr_calloc((size_t)nseg + 2, sizeof(int));
        if (!sub || !count)
            goto nomem;
        struct subseg *tmp = NULL;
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
                sub[nsub++] = (struct subseg){sl, seg};
                count[seg]++;
            }
        }
        tmp = gdr_malloc_array((size_t)nsub + 1, sizeof *tmp);
        if (!tmp)
            goto nomem;
        for (int s = 0, sum = 0; s <= nseg + 1; s++) {
            int c = count[s];
            count[s] = sum;
            sum += c;
        }
        for (int k = 0; k < nsub; k++)
            tmp[count[sub[k].seg]++] = sub[k];
        gdr_free(sub);
        sub = tmp;
        /* vertex markers from segments, first nonzero segment wins */
        for (int k = 0; k < nsub; k++) {
            int smark = segment_marker(in, sub[k].seg, nseg);
            if (smark == 0)
                continue;
            int t = slot_tri(sub[k].slot), i = slot_corner(sub[k].slot);
            int ends[2] = {num[m->tv[3 * t + mesh_next(i)]], num[m->tv[3 * t + mesh_prev(i)]]};
            for (int e = 0; e < 2; e++)
                if (mk[ends[e]] == 0)
                    mk[ends[e]] = smark;
        }
    }
    for (int i = 0; i < total; i++)
        if (mk[i] == 0 && (flags[i] & 2))
            mk[i] = 1;

    /* -j: only the vertices in use. */
    int np = 0;
    for (int i = 0; i < total; i++)
        newnum[i] = (!opts->jettison || (flags[i] & 1)) ? np++ : -1;
    out->npoints = np;
    out->nattributes = na;
    out->points = gdr_malloc_array((size_t)np + 1, 2 * sizeof(double));
    out->point_markers = gdr_malloc_array((size_t)np + 1, sizeof(int));
    out->point_types = gdr_calloc((size_t)np + 1, 1);
    if (na)
        out->attributes = gdr_malloc_array((size_t)np + 1, (size_t)na * sizeof(double));
    if (!out->points || !out->point_markers || !out->point_types || (na && !out->attributes))
        goto nomem;
    for (int i = 0; i < total; i++) {
        int j = newnum[i];
        if (j < 0)
            continue;
        out->points[2 * (size_t)j] = xy[2 * (size_t)i];
        out->points[2 * (size_t)j + 1] = xy[2 * (size_t)i + 1];
        out->point_markers[j] = mk[i];
        if (na)
            memcpy(out->attributes + (size_t)j * na, attr + (size_t)i * na,
                   sizeof(double) * (size_t)na);
    }
    for (int v = 0; v < m->nverts; v++) {
        num[v] = newnum[num[v]];
        /* refinement knows the type of every point it made; before it, a
         * vertex that is not the input's is a crossing of two segments */
        int type = r->vtype ? r->vtype[v] : GDR_POINT_INPUT;
        if (type == GDR_POINT_INPUT && m->orig[v] < 0)
            type = GDR_POINT_CROSSING;
        if (num[v] >= 0)
            out->point_types[num[v]] = (unsigned char)type;
    }
    for (int k = 0; k < r->cdt.nsteiner; k++)
        if (r->cdt.steiner[k].split && num[r->cdt.steiner[k].v] >= 0)
            out->point_types[num[r->cdt.steiner[k].v]] = GDR_POINT_SPLIT;

    /* Triangles, neighbours, regional attributes. */
    out->ntriangles = ntri;
    out->corners = order2 ? 6 : 3;
    out->triangles = gdr_malloc_array((size_t)ntri, (size_t)out->corners * sizeof(int));
    if (!out->triangles)
        goto nomem;
    if (opts->neighbors && !(out->neighbors = gdr_malloc_array((size_t)ntri, 3 * sizeof(int))))
        goto nomem;
    /* -r carries the previous mesh's triangle attributes; -A appends the
     * regional attribute as one more. */
    int nta = opts->refine ? in->ntriangle_attributes : 0;
    int regional = opts->regional_attributes && m->treg && !opts->refine;
    if (nta + regional > 0) {
        out->ntriangle_attributes = nta + regional;
        if (!(out->triangle_attributes =
                  gdr_malloc_array((size_t)ntri, (size_t)(nta + regional) * sizeof(double))))
            goto nomem;
    }
    int nedges = 0;
    for (int t = 0; t < m->ntris; t++) {
        int k = tri_id[t];
        if (k < 0)
            continue;
        for (int i = 0; i < 3; i++) {
            out->triangles[(size_t)out->corners * k + i] = num[m->tv[3 * t + i]];
            int nt = slot_tri(m->tn[3 * t + i]);
            if (out->neighbors)
                out->neighbors[3 * (size_t)k + i] = tri_id[nt];
            if (tri_id[nt] < 0 || t < nt)
                nedges++;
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

    /* Edges (-e; -o2 numbers its midpoint nodes by them).  An edge is
     * listed from its lower-numbered triangle, or its only one. */
    out->nedges = nedges;
    if (opts->edges || order2) {
        out->edges = gdr_malloc_array((size_t)nedges + 1, 2 * sizeof(int));
        out->edge_markers = gdr_malloc_array((size_t)nedges + 1, sizeof(int));
        if (!out->edges || !out->edge_markers)
            goto nomem;
        if (order2 && !(mid = gdr_malloc_array((size_t)m->ntris + 1, 3 * sizeof(int))))
            goto nomem;
        int e = 0;
        for (int t = 0; t < m->ntris; t++) {
            if (tri_id[t] < 0)
                continue;
            for (int i = 0; i < 3; i++) {
                int nt = slot_tri(m->tn[3 * t + i]);
                int boundary = tri_id[nt] < 0;
                if (!(boundary || t < nt)) {
                    if (mid) /* the twin slot, in a triangle already seen */
                        mid[3 * t + i] = mid[m->tn[3 * t + i]];
                    continue;
                }
                if (mid)
                    mid[3 * t + i] = e;
                out->edges[2 * e] = num[m->tv[3 * t + mesh_next(i)]];
                out->edges[2 * e + 1] = num[m->tv[3 * t + mesh_prev(i)]];
                int seg = mesh_segment(m, 3 * t + i), mark = 0;
                if (seg != MESH_NONE)
                    mark = segment_marker(in, seg, nseg);
                out->edge_markers[e] = mark == 0 && boundary ? 1 : mark;
                e++;
            }
        }
    }
    if (order2 && add_midpoints(out, mid, tri_id, m->ntris) != GDR_OK)
        goto nomem;
    if (!opts->edges) {
        gdr_free(out->edges), gdr_free(out->edge_markers);
        out->edges = out->edge_markers = NULL;
    }

    /* Subsegments for the .poly output (with -c the hull is among them). */
    if (m->tseg) {
        out->segments = gdr_malloc_array((size_t)nsub + 1, 2 * sizeof(int));
        out->segment_markers = gdr_malloc_array((size_t)nsub + 1, sizeof(int));
        if (!out->segments || !out->segment_markers)
            goto nomem;
        int ns = 0;
        for (int k = 0; k < nsub; k++) {
            int t = slot_tri(sub[k].slot), i = slot_corner(sub[k].slot);
            int boundary = tri_id[slot_tri(m->tn[sub[k].slot])] < 0;
            int mark = segment_marker(in, sub[k].seg, nseg);
            int u = m->tv[3 * t + mesh_next(i)], v = m->tv[3 * t + mesh_prev(i)];
            if (sub[k].seg < nseg) {
                /* written in the direction of the input segment */
                const double *a = in->points + 2 * (size_t)in->segments[2 * (size_t)sub[k].seg];
                const double *b = in->points + 2 * (size_t)in->segments[2 * (size_t)sub[k].seg + 1];
                const double *pu = mesh_point(m, u), *pv = mesh_point(m, v);
                if ((pv[0] - pu[0]) * (b[0] - a[0]) + (pv[1] - pu[1]) * (b[1] - a[1]) < 0) {
                    int w = u;
                    u = v;
                    v = w;
                }
            }
            out->segments[2 * ns] = num[u];
            out->segments[2 * ns + 1] = num[v];
            out->segment_markers[ns++] = mark == 0 && boundary ? 1 : mark;
        }
        out->nsegments = ns;
        if (in->nholes > 0) {
            if (!(out->holes = gdr_malloc_array((size_t)in->nholes, 2 * sizeof(double))))
                goto nomem;
            memcpy(out->holes, in->holes, 2 * sizeof(double) * (size_t)in->nholes);
            out->nholes = in->nholes;
        }
        if (in->nregions > 0) {
            if (!(out->regions = gdr_malloc_array((size_t)in->nregions, 4 * sizeof(double))))
                goto nomem;
            memcpy(out->regions, in->regions, 4 * sizeof(double) * (size_t)in->nregions);
            out->nregions = in->nregions;
        }
    }

    gdr_free(tri_id), gdr_free(num), gdr_free(flags), gdr_free(newnum);
    gdr_free(mk), gdr_free(xy), gdr_free(attr), gdr_free(sub), gdr_free(count);
    gdr_free(mid);
    return GDR_OK;

nomem:
    gdr_free(tri_id), gdr_free(num), gdr_free(flags), gdr_free(newnum);
    gdr_free(mk), gdr_free(xy), gdr_free(attr), gdr_free(sub), gdr_free(count);
    gdr_free(mid);
    gdr_mesh_free(out);
    return run_fail(err, GDR_ERR_NOMEM, "out of memory");
}
