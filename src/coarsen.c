/*
 * coarsen.c - removing the Steiner points a finished quality mesh does not
 * need (coarsen.h).
 *
 * Removing a vertex v from a constrained Delaunay triangulation changes
 * only v's star: the polygon of its neighbours (its link) is filled with
 * the constrained Delaunay triangulation of the link, and the rest of the
 * mesh stays as it is.  A link is star-shaped from v, so its Delaunay
 * triangulation can be built ear by ear: a convex corner whose
 * circumcircle holds no other link vertex is always there (the classical
 * vertex-deletion argument), and cutting it off leaves a polygon of the
 * same kind.  A vertex on a segment
 * has two half-links, one on each side of the segment, and the closing
 * edge of each is the merged subsegment.
 *
 * The pass is conservative: a removal is made only if every new triangle
 * in the domain passes refinement's own tests (angle, area, -u), no apex
 * of one encroaches upon a subsegment beside it (when the rules ask: -D),
 * and every triangle has positive orientation, all decided with the exact
 * predicates.  Stars of more than STAR_MAX triangles are left alone.
 */
#include "coarsen.h"

#include "alloc.h"
#include "predicates.h"

#include <limits.h>
#include <math.h>
#include <string.h>

#define STAR_MAX 48
#define UNGLUED INT_MIN
#define MAX_PASSES 8

/* The star of a vertex v: its triangles counter-clockwise around it. */
struct star {
    int k;
    int t[STAR_MAX];     /* the triangles */
    int b[STAR_MAX];     /* b[j]: the corner after v in t[j]; the one before
                            it is b[j + 1] */
    int outer[STAR_MAX]; /* the slot beyond t[j]'s edge b[j] -> b[j + 1] */
    int seg[STAR_MAX];   /* the segment of the edge v-b[j], or MESH_NONE */
};

/* What replaces a star. */
struct fill {
    int n;
    int tv[3 * STAR_MAX];
    int reg[STAR_MAX];
    int domain[STAR_MAX];  /* a domain triangle (checked) */
    int link[3 * STAR_MAX]; /* per edge: >= 0 a slot beyond the star,
                               else -1 - (the twin edge's index here);
                               UNGLUED while unknown */
    int seg[3 * STAR_MAX];  /* per edge: its segment, or MESH_NONE */
};

static int star_of(const struct mesh *m, int v, struct star *s)
{
    int i, t0 = mesh_vertex_hint(m, v, &i);
    if (t0 == MESH_NONE)
        return -1;
    int t = t0;
    s->k = 0;
    do {
        if (s->k == STAR_MAX)
            return -1;
        int j = s->k++;
        s->t[j] = t;
        s->b[j] = m->tv[3 * t + mesh_next(i)];
        s->outer[j] = m->tn[3 * t + i];
        s->seg[j] = mesh_segment(m, 3 * t + mesh_prev(i)); /* edge v -> b[j] */
        int sl = m->tn[3 * t + mesh_next(i)];              /* across b[j+1] -> v */
        t = slot_tri(sl);
        i = mesh_next(slot_corner(sl));
    } while (t != t0);
    return 0;
}

/* Fill the polygon p[0..k-1] (counter-clockwise; for a half-link, closed
 * by the merged subsegment p[k-1] -> p[0]) with Delaunay ears into f as
 * triangles of region reg.  0, or -1 when no ear is found (which a valid
 * star never gives; the removal is then not made). */
static int fill_polygon(const struct mesh *m, const struct coarsen_rules *c, const int *poly,
                        int k, int reg, int domain, struct fill *f)
{
    int p[2 * STAR_MAX + 2];
    memcpy(p, poly, sizeof(int) * (size_t)k);
    while (k >= 3) {
        /* twice over, so that p[i + j] needs no wrap for i, j < k */
        memcpy(p + k, p, sizeof(int) * (size_t)k);
        int found = -1;
        for (int i = 0; i < k && found < 0; i++) {
            const double *pa = mesh_point(m, p[i]), *pb = mesh_point(m, p[i + 1]),
                         *pc = mesh_point(m, p[i + 2]);
            if (pred_orient2d(pa, pb, pc) <= 0)
                continue;
            int empty = 1;
            for (int j = i + 3; j < i + k && empty; j++)
                empty = pred_incircle(pa, pb, pc, mesh_point(m, p[j])) <= 0;
            if (empty)
                found = i;
        }
        if (found < 0)
            return -1;
        const int *ear = p + found;
        /* most removals fail here, so test each triangle as it is cut */
        if (domain && c->bad(c->ctx, mesh_point(m, ear[0]), mesh_point(m, ear[1]),
                             mesh_point(m, ear[2]), reg))
            return -1;
        int q = f->n++;
        for (int e = 0; e < 3; e++)
            f->tv[3 * q + e] = ear[e];
        f->reg[q] = reg;
        f->domain[q] = domain;
        int cut = found + 1 < k ? found + 1 : 0;
        memmove(p + cut, p + cut + 1, sizeof(int) * (size_t)(k - cut - 1));
        k--;
    }
    return 0;
}

/* A quick refusal, before the whole fill: is the triangle the fill must
 * put on the polygon's shortest edge (the likeliest to be skinny) bad?
 * Its apex is the vertex inside whose circle through the edge holds no
 * other; with another on that circle the fill may choose either, and
 * nothing is concluded.  Most removals fail, nearly all of them here. */
static int shortest_edge_bad(const struct mesh *m, const struct coarsen_rules *c, const int *p,
                             int n, int reg)
{
    int e = 0;
    double best = INFINITY;
    const double *x = mesh_point(m, p[n - 1]);
    for (int i = 0; i < n; i++) {
        const double *y = mesh_point(m, p[i]);
        double d = (x[0] - y[0]) * (x[0] - y[0]) + (x[1] - y[1]) * (x[1] - y[1]);
        if (d < best) {
            best = d;
            e = i;  /* the edge p[e - 1] -> p[e], cyclically */
        }
        x = y;
    }
    const double *pa = mesh_point(m, p[e > 0 ? e - 1 : n - 1]), *pb = mesh_point(m, p[e]),
                 *pw = NULL;
    int tie = 0;
    for (int j = 1; j < n - 1; j++) {
        int at = e + j < n ? e + j : e + j - n;
        const double *px = mesh_point(m, p[at]);
        if (pred_orient2d(pa, pb, px) <= 0)
            continue;
        double ic = pw ? pred_incircle(pa, pb, pw, px) : 1;
        if (ic > 0) {
            pw = px;
            tie = 0;
        } else if (ic == 0) {
            tie = 1;
        }
    }
    return pw && !tie && c->bad(c->ctx, pa, pb, pw, reg);
}

/* Is the polygon p[0..n-1] of region reg, filled, sure to hold a triangle
 * above the area bound?  Its n - 2 triangles cannot all be below their
 * mean.  (A cheap refusal first: with an area bound most removals fail
 * on area.) */
static int too_big_on_average(const struct mesh *m, const struct coarsen_rules *c,
                              const int *p, int n, int reg)
{
    double bound = c->area_bound ? c->area_bound(c->ctx, reg) : 0;
    if (bound <= 0)
        return 0;
    double area2 = 0;
    const double *o = mesh_point(m, p[0]);
    for (int i = 1; i + 1 < n; i++)
        area2 += pred_orient2d(o, mesh_point(m, p[i]), mesh_point(m, p[i + 1]));
    return 0.5 * area2 > bound * (n - 2) * (1 + 1e-9);
}

/* The kind of star triangles first..first+count-1 (indices mod k): 1 all
 * in the domain in one region, 0 all outside it (carved, not ghosts), 2
 * the two ghosts of a hull vertex, -1 a mix. */
static int side_kind(const struct mesh *m, const struct star *s, int first, int count, int *reg)
{
    int ghosts = 0, domain = 0;
    *reg = MESH_OUTSIDE;
    for (int n = 0; n < count; n++) {
        int t = s->t[(first + n) % s->k];
        if (mesh_is_ghost(m, t)) {
            ghosts++;
        } else if (mesh_in_domain(m, t)) {
            if (domain++ && m->treg[t] != *reg)
                return -1;
            *reg = m->treg[t];
        }
    }
    if (ghosts)
        return ghosts == 2 && count == 2 && !domain ? 2 : -1;
    return domain == count ? 1 : domain == 0 ? 0 : -1;
}

/* Fill the half-link from star triangle j1 to j2 (exclusive), closed by
 * the merged subsegment b[j2] -> b[j1]. */
static int fill_side(const struct mesh *m, const struct coarsen_rules *c, const struct star *s,
                     int j1, int j2, struct fill *f)
{
    int count = (j2 - j1 + s->k) % s->k, reg;
    if (count < 2)
        return -1; /* a triangle with v on its edge a-b: degenerate */
    int kind = side_kind(m, s, j1, count, &reg);
    if (kind < 0)
        return -1;
    int chain[STAR_MAX + 1];
    for (int n = 0; n <= count; n++)
        chain[n] = s->b[(j1 + n) % s->k];
    if (kind == 2) {
        /* two ghosts a-v and v-b become one, a-b (the hull keeps its
         * turns: v lay between a and b) */
        int q = f->n++;
        f->tv[3 * q] = chain[2];
        f->tv[3 * q + 1] = chain[0];
        f->tv[3 * q + 2] = MESH_INFINITE;
        f->reg[q] = MESH_OUTSIDE;
        f->domain[q] = 0;
        return 0;
    }
    if (kind == 1 && (too_big_on_average(m, c, chain, count + 1, reg) ||
                      shortest_edge_bad(m, c, chain, count + 1, reg)))
        return -1;
    return fill_polygon(m, c, chain, count + 1, reg, kind == 1, f);
}

/* Find what each new edge is glued to, and its segment; check the domain
 * triangles' subsegments (fill_polygon checked the triangles).  seg, a, b:
 * the merged subsegment (seg MESH_NONE for a free vertex).  0 if the fill
 * may replace the star. */
static int glue(const struct mesh *m, const struct coarsen_rules *c, const struct star *s,
                struct fill *f, int seg, int a, int b)
{
    for (int q = 0; q < f->n; q++) {
        const int *tv = f->tv + 3 * q;
        for (int e = 0; e < 3; e++) {
            int x = tv[mesh_next(e)], y = tv[mesh_prev(e)], k = 3 * q + e;
            f->link[k] = UNGLUED;
            for (int r = 0; r < 3 * f->n && f->link[k] == UNGLUED; r++)
                if (r / 3 != q && f->tv[3 * (r / 3) + mesh_next(r % 3)] == y &&
                    f->tv[3 * (r / 3) + mesh_prev(r % 3)] == x)
                    f->link[k] = -1 - r;
            if (f->link[k] != UNGLUED) {
                f->seg[k] = seg != MESH_NONE && ((x == a && y == b) || (x == b && y == a))
                                ? seg : MESH_NONE;
            } else {
                for (int j = 0; j < s->k && f->link[k] == UNGLUED; j++)
                    if (s->b[j] == x && s->b[(j + 1) % s->k] == y)
                        f->link[k] = s->outer[j];
                if (f->link[k] == UNGLUED)
                    return -1;
                f->seg[k] = mesh_segment(m, f->link[k]);
            }
            if (c->encroaches && f->domain[q] && f->seg[k] != MESH_NONE &&
                c->encroaches(c->ctx, mesh_point(m, x), mesh_point(m, y),
                              mesh_point(m, tv[e])))
                return -1;
        }
    }
    return 0;
}

/* Replace the star by the fill. */
static void commit(struct mesh *m, const struct star *s, const struct fill *f)
{
    int id[STAR_MAX];
    for (int j = 0; j < s->k; j++)
        mesh_kill_triangle(m, s->t[j]);
    for (int q = 0; q < f->n; q++) {
        int t = id[q] = mesh_new_triangle(m);
        for (int e = 0; e < 3; e++) {
            m->tv[3 * t + e] = f->tv[3 * q + e];
            mesh_set_hint(m, f->tv[3 * q + e], t);
        }
        m->treg[t] = f->reg[q];
    }
    for (int q = 0; q < f->n; q++)
        for (int e = 0; e < 3; e++) {
            int k = 3 * q + e, sl = 3 * id[q] + e, l = f->link[k];
            m->tseg[sl] = f->seg[k];
            if (l >= 0)
                mesh_link(m, sl, l);
            else
                m->tn[sl] = 3 * id[(-1 - l) / 3] + (-1 - l) % 3;
        }
    m->last = id[0];
}

/* Try to remove v: 1 removed (on a segment: 2), 0 kept; *s is its star. */
static int try_remove(struct mesh *m, const struct coarsen_rules *c, int v, struct star *s)
{
    struct fill f;
    if (star_of(m, v, s) != 0)
        return 0;
    int segs[2], nseg = 0;
    for (int j = 0; j < s->k; j++)
        if (s->seg[j] != MESH_NONE) {
            if (nseg == 2)
                return 0;
            segs[nseg++] = j;
        }
    f.n = 0;
    if (nseg == 0) {
        int reg;
        if (side_kind(m, s, 0, s->k, &reg) != 1 || too_big_on_average(m, c, s->b, s->k, reg) ||
            shortest_edge_bad(m, c, s->b, s->k, reg) ||
            fill_polygon(m, c, s->b, s->k, reg, 1, &f) != 0 ||
            glue(m, c, s, &f, MESH_NONE, -1, -1) != 0)
            return 0;
    } else {
        if (nseg != 2 || s->seg[segs[0]] != s->seg[segs[1]])
            return 0;
        int a = s->b[segs[0]], b = s->b[segs[1]];
        const double *pa = mesh_point(m, a), *pb = mesh_point(m, b), *pv = mesh_point(m, v);
        /* v must lie between a and b */
        if ((pa[0] - pv[0]) * (pb[0] - pv[0]) + (pa[1] - pv[1]) * (pb[1] - pv[1]) >= 0)
            return 0;
        if (fill_side(m, c, s, segs[0], segs[1], &f) != 0 ||
            fill_side(m, c, s, segs[1], segs[0], &f) != 0 ||
            glue(m, c, s, &f, s->seg[segs[0]], a, b) != 0)
            return 0;
    }
    if (f.n != s->k - 2)
        return 0;
    commit(m, s, &f);
    return nseg ? 2 : 1;
}

/* Drop the vertices marked in gone (from c->first on), keeping order. */
static void compact(struct mesh *m, struct coarsen_rules *c, const unsigned char *gone,
                    int *map)
{
    int n = c->first;
    for (int v = 0; v < m->nverts; v++) {
        if (v < c->first) {
            map[v] = v;
            continue;
        }
        if (gone[v - c->first] & 1) {
            map[v] = -1;
            if (c->vtype)
                c->removed_by_type[c->vtype[v] & 7]++;
            continue;
        }
        map[v] = n;
        m->xy[2 * (size_t)n] = m->xy[2 * (size_t)v];
        m->xy[2 * (size_t)n + 1] = m->xy[2 * (size_t)v + 1];
        m->orig[n] = m->orig[v];
        if (m->vtri)
            m->vtri[n] = m->vtri[v];
        if (c->vtype)
            c->vtype[n] = c->vtype[v];
        if (c->vattr)
            memmove(c->vattr + (size_t)n * c->nattr, c->vattr + (size_t)v * c->nattr,
                    sizeof(double) * (size_t)c->nattr);
        n++;
    }
    m->nverts = n;
    for (int t = 0; t < m->ntris; t++)
        if (!mesh_is_dead(m, t))
            for (int i = 0; i < 3; i++)
                if (m->tv[3 * t + i] >= 0)
                    m->tv[3 * t + i] = map[m->tv[3 * t + i]];
}

long coarsen_mesh(struct mesh *m, struct coarsen_rules *c, long *on_segments)
{
    *on_segments = 0;
    int created = m->nverts - c->first;
    if (created <= 0 || !m->tseg || !m->treg)
        return 0;
    /* fresh hints; each removal keeps those of its link vertices */
    if (!m->vtri) {
        if (mesh_enable_vertex_hints(m) != 0)
            return -1;
    } else {
        for (int t = 0; t < m->ntris; t++)
            if (!mesh_is_dead(m, t))
                for (int i = 0; i < 3; i++)
                    mesh_set_hint(m, m->tv[3 * t + i], t);
    }
    unsigned char *gone = gdr_calloc((size_t)created, 1);
    int *map = gdr_malloc_array((size_t)m->nverts + 1, sizeof(int));
    if (!gone || !map) {
        gdr_free(gone);
        gdr_free(map);
        return -1;
    }
    long removed = 0;
    /* A removal can free its neighbours: later passes visit the created
     * vertices next to a removal of the pass before (gone[]: bit 0 removed,
     * bit 1 to visit in this pass, bit 2 in the next). */
    for (int v = 0; v < created; v++)
        gone[v] = 2;
    for (int pass = 0, more = 1; pass < MAX_PASSES && more; pass++) {
        more = 0;
        for (int v = m->nverts - 1; v >= c->first; v--) {
            unsigned char *g = &gone[v - c->first];
            if (!(*g & 2))
                continue;
            *g &= (unsigned char)~2;
            struct star s;
            int k = try_remove(m, c, v, &s);
            if (!k)
                continue;
            *g = 1;
            removed++;
            *on_segments += k == 2;
            more = 1;
            for (int j = 0; j < s.k; j++)
                if (s.b[j] >= c->first && !(gone[s.b[j] - c->first] & 1))
                    gone[s.b[j] - c->first] |= 4;
        }
        for (int v = 0; v < created; v++)
            if (gone[v] & 4)
                gone[v] = (unsigned char)((gone[v] & 1) | 2);
    }
    if (removed)
        compact(m, c, gone, map);
    gdr_free(gone);
    gdr_free(map);
    return removed;
}
