/*
 * mesh.c - storage of the triangle store: growth, allocation, free list.
 *
 * Arrays grow by half again their size (amortised O(1) per element) so the
 * peak memory of a large mesh stays within 1.5x of what it needs.  Dead
 * triangles are recycled through a free list threaded through tn[].
 */
#include "mesh.h"
#include "alloc.h"

#include <stdlib.h>
#include <string.h>

static int grow(void **p, int *cap, int need, size_t elem_size)
{
    if (need <= *cap)
        return 0;
    size_t ncap = (size_t)*cap + (size_t)*cap / 2 + 16;
    if (ncap < (size_t)need)
        ncap = (size_t)need;
    if (ncap > INT32_MAX / 3)
        ncap = INT32_MAX / 3;
    if (ncap < (size_t)need)
        return -1;
    void *q = gdr_realloc(*p, ncap * elem_size);
    if (!q)
        return -1;
    *p = q;
    *cap = (int)ncap;
    return 0;
}

int mesh_init(struct mesh *m, int vertex_capacity, int triangle_capacity)
{
    memset(m, 0, sizeof *m);
    m->free_list = MESH_NONE;
    m->last = MESH_NONE;
    if (mesh_reserve_vertices(m, vertex_capacity) ||
        mesh_reserve_triangles(m, triangle_capacity)) {
        mesh_free(m);
        return -1;
    }
    return 0;
}

void mesh_free(struct mesh *m)
{
    gdr_free(m->xy);
    gdr_free(m->orig);
    gdr_free(m->tv);
    gdr_free(m->tn);
    gdr_free(m->tseg);
    gdr_free(m->treg);
    gdr_free(m->vtri);
    memset(m, 0, sizeof *m);
    m->free_list = MESH_NONE;
    m->last = MESH_NONE;
}

int mesh_enable_segments(struct mesh *m)
{
    size_t cap = (size_t)m->cap_tris;
    m->tseg = gdr_malloc_array(cap + 1, 3 * sizeof(int));
    m->treg = gdr_malloc_array(cap + 1, sizeof(int));
    if (!m->tseg || !m->treg)
        return -1;
    for (size_t i = 0; i < 3 * cap; i++)
        m->tseg[i] = MESH_NONE;
    for (size_t i = 0; i < cap; i++)
        m->treg[i] = 0;
    return 0;
}

int mesh_enable_vertex_hints(struct mesh *m)
{
    m->vtri = gdr_malloc_array((size_t)m->cap_verts + 1, sizeof(int));
    if (!m->vtri)
        return -1;
    for (int v = 0; v < m->cap_verts; v++)
        m->vtri[v] = MESH_NONE;
    for (int t = 0; t < m->ntris; t++)
        if (!mesh_is_dead(m, t))
            for (int i = 0; i < 3; i++)
                mesh_set_hint(m, m->tv[3 * t + i], t);
    return 0;
}

int mesh_reserve_vertices(struct mesh *m, int n)
{
    int cap = m->cap_verts, cap2 = m->cap_verts, cap3 = m->cap_verts;
    if (grow((void **)&m->xy, &cap, n, 2 * sizeof(double)))
        return -1;
    if (grow((void **)&m->orig, &cap2, n, sizeof(int)))
        return -1;
    if (m->vtri && grow((void **)&m->vtri, &cap3, n, sizeof(int)))
        return -1;
    m->cap_verts = cap < cap2 ? cap : cap2;
    if (m->vtri && cap3 < m->cap_verts)
        m->cap_verts = cap3;
    return 0;
}

int mesh_reserve_triangles(struct mesh *m, int n)
{
    /* Only fresh slots count: dead ones on the free list are reused first,
     * but reserving for the worst case keeps mesh_new_triangle infallible. */
    int need = m->ntris + n;
    if (need < m->ntris)
        return -1;
    if (need <= m->cap_tris)
        return 0;
    int c[4] = {m->cap_tris, m->cap_tris, m->cap_tris, m->cap_tris};
    if (grow((void **)&m->tv, &c[0], need, 3 * sizeof(int)) ||
        grow((void **)&m->tn, &c[1], need, 3 * sizeof(int)))
        return -1;
    if (m->tseg && (grow((void **)&m->tseg, &c[2], need, 3 * sizeof(int)) ||
                    grow((void **)&m->treg, &c[3], need, sizeof(int))))
        return -1;
    m->cap_tris = c[0] < c[1] ? c[0] : c[1];
    if (m->tseg && c[2] < m->cap_tris)
        m->cap_tris = c[2];
    if (m->tseg && c[3] < m->cap_tris)
        m->cap_tris = c[3];
    return 0;
}

int mesh_add_vertex(struct mesh *m, double x, double y, int orig)
{
    if (mesh_reserve_vertices(m, m->nverts + 1))
        return -1;
    int v = m->nverts++;
    m->xy[2 * (size_t)v] = x;
    m->xy[2 * (size_t)v + 1] = y;
    m->orig[v] = orig;
    if (m->vtri)
        m->vtri[v] = MESH_NONE;
    return v;
}

int mesh_new_triangle(struct mesh *m)
{
    int t;
    if (m->free_list != MESH_NONE) {
        t = m->free_list;
        m->free_list = m->tn[3 * t];
    } else {
        t = m->ntris++;
    }
    m->nlive++;
    return t;
}

void mesh_kill_triangle(struct mesh *m, int t)
{
    m->tv[3 * t] = MESH_DEAD;
    m->tn[3 * t] = m->free_list;
    m->free_list = t;
    m->nlive--;
}
