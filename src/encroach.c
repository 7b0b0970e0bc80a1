/*
 * encroach.c - the set of subsegments with an occupied diametral circle,
 * searched by point (encroach.h).
 */
#include "encroach.h"

#include "alloc.h"

#include <math.h>
#include <stddef.h>

/* Cell sizes 2^k for k in [LEVEL_MIN, LEVEL_MIN + 127]. */
#define LEVEL_MIN (-64)

struct encroach_slot {
    int64_t ix, iy;
    int level;                  /* -1: empty */
    int head;                   /* first node */
};

void encroach_init(struct encroach_set *e)
{
    *e = (struct encroach_set){0};
}

void encroach_free(struct encroach_set *e)
{
    gdr_free(e->ent);
    gdr_free(e->slot);
    gdr_free(e->node);
    encroach_init(e);
}

static uint64_t enc_hash(int level, int64_t ix, int64_t iy)
{
    uint64_t h = (uint64_t)ix * 0x9E3779B97F4A7C15ull ^ (uint64_t)iy * 0xC2B2AE3D27D4EB4Full ^
                 (uint64_t)level * 0x165667B19E3779F9ull;
    h ^= h >> 29;
    h *= 0xBF58476D1CE4E5B9ull;
    return h ^ (h >> 32);
}

/* The slot of cell (level, ix, iy): its own, or the empty one it would take. */
static struct encroach_slot *enc_slot(const struct encroach_set *e, int level, int64_t ix,
                                      int64_t iy)
{
    size_t mask = (size_t)e->nslot - 1;
    for (size_t k = enc_hash(level, ix, iy) & mask;; k = (k + 1) & mask) {
        struct encroach_slot *s = &e->slot[k];
        if (s->level < 0 || (s->level == level && s->ix == ix && s->iy == iy))
            return s;
    }
}

static int enc_rehash(struct encroach_set *e)
{
    int n = e->nslot ? 2 * e->nslot : 256;
    if (n > (1 << 28))
        return -1;
    struct encroach_slot *old = e->slot;
    int nold = e->nslot;
    struct encroach_slot *s = gdr_malloc((size_t)n * sizeof *s);
    if (!s)
        return -1;
    for (int k = 0; k < n; k++)
        s[k].level = -1;
    e->slot = s;
    e->nslot = n;
    for (int k = 0; k < nold; k++)
        if (old[k].level >= 0)
            *enc_slot(e, old[k].level, old[k].ix, old[k].iy) = old[k];
    gdr_free(old);
    return 0;
}

/* The size of the cells for a circle of diameter d near coordinates of
 * magnitude big: the power of two at or above d, but no finer than a
 * 2^-60 part of big (cell numbers must fit in 64 bits). */
static int enc_level(double d, double big)
{
    int k = d > 0 ? ilogb(d) + 1 : LEVEL_MIN;
    if (big > 0 && k < ilogb(big) - 60)
        k = ilogb(big) - 60;
    if (k < LEVEL_MIN)
        k = LEVEL_MIN;
    if (k > LEVEL_MIN + 127)
        k = LEVEL_MIN + 127;
    return k;
}

static int64_t enc_cell(double x, int k)
{
    return (int64_t)floor(ldexp(x, -k));
}

/* The cells of the circle of a-b: level, and the range x0..x1, y0..y1. */
struct enc_cells {
    int k, level;
    int64_t x0, x1, y0, y1;
    double c[2], r2;
};

static void enc_cells_of(const double *pa, const double *pb, struct enc_cells *q)
{
    q->c[0] = 0.5 * (pa[0] + pb[0]), q->c[1] = 0.5 * (pa[1] + pb[1]);
    double dx = pb[0] - pa[0], dy = pb[1] - pa[1];
    q->r2 = 0.25 * (dx * dx + dy * dy);
    double rad = sqrt(q->r2), big = fmax(fmax(fabs(pa[0]), fabs(pa[1])), fmax(fabs(pb[0]), fabs(pb[1])));
    q->k = enc_level(2 * rad, big), q->level = q->k - LEVEL_MIN;
    q->x0 = enc_cell(q->c[0] - rad, q->k), q->x1 = enc_cell(q->c[0] + rad, q->k);
    q->y0 = enc_cell(q->c[1] - rad, q->k), q->y1 = enc_cell(q->c[1] + rad, q->k);
}

/* The live entry of a-b, or NULL: it is in the chain of its first cell. */
static struct encroach_entry *enc_lookup(const struct encroach_set *e, int a, int b,
                                         const struct enc_cells *q)
{
    if (!e->nslot)
        return NULL;
    const struct encroach_slot *s = enc_slot(e, q->level, q->x0, q->y0);
    for (int nd = s->level >= 0 ? s->head : -1; nd >= 0; nd = e->node[2 * nd + 1]) {
        struct encroach_entry *x = &e->ent[e->node[2 * nd]];
        if ((x->a == a && x->b == b) || (x->a == b && x->b == a))
            return x;
    }
    return NULL;
}

void encroach_remove(struct encroach_set *e, int a, int b, const double *pa, const double *pb)
{
    struct enc_cells q;
    enc_cells_of(pa, pb, &q);
    struct encroach_entry *x = enc_lookup(e, a, b, &q);
    if (x)
        x->a = x->b = -1;
}

int encroach_add(struct encroach_set *e, int a, int b, const double *pa, const double *pb,
                 long *added)
{
    struct enc_cells q;
    enc_cells_of(pa, pb, &q);
    double cx = q.c[0], cy = q.c[1], r2 = q.r2;
    int level = q.level;
    int64_t x0 = q.x0, x1 = q.x1, y0 = q.y0, y1 = q.y1;
    if (enc_lookup(e, a, b, &q))
        return 0;
    if (gdr_grow((void **)&e->ent, &e->cap, e->n + 1, sizeof *e->ent))
        return -1;
    int j = e->n++;
    e->ent[j] = (struct encroach_entry){a, b, {cx, cy}, r2};
    ++*added;
    for (int64_t ix = x0; ix <= x1; ix++)
        for (int64_t iy = y0; iy <= y1; iy++) {
            if (2 * (e->used + 1) > e->nslot && enc_rehash(e))
                return -1;
            if (gdr_grow((void **)&e->node, &e->node_cap, e->nnode + 1, 2 * sizeof(int)))
                return -1;
            struct encroach_slot *s = enc_slot(e, level, ix, iy);
            if (s->level < 0) {
                *s = (struct encroach_slot){ix, iy, level, -1};
                e->used++;
            }
            int nd = e->nnode++;
            e->node[2 * nd] = j, e->node[2 * nd + 1] = s->head;
            s->head = nd;
        }
    e->levels[level / 64] |= (uint64_t)1 << (level % 64);
    return 0;
}

int encroach_find(const struct encroach_set *e, const double *p,
                  int (*fn)(void *ctx, int a, int b), void *ctx)
{
    if (!e->n)
        return 0;
    double big = fmax(fabs(p[0]), fabs(p[1]));
    for (int level = 0; level < 128; level++) {
        if (!(e->levels[level / 64] >> (level % 64) & 1))
            continue;
        int k = level + LEVEL_MIN;
        /* a point far beyond the cells' range cannot be in these circles
         * (their cells were chosen for coordinates of their own size) */
        if (big > 0 && ilogb(big) - 60 > k + 1)
            continue;
        const struct encroach_slot *s = enc_slot(e, level, enc_cell(p[0], k), enc_cell(p[1], k));
        if (s->level < 0)
            continue;
        for (int nd = s->head; nd >= 0; nd = e->node[2 * nd + 1]) {
            const struct encroach_entry *x = &e->ent[e->node[2 * nd]];
            double dx = p[0] - x->c[0], dy = p[1] - x->c[1];
            if (x->a >= 0 && dx * dx + dy * dy < x->r2) {
                int r = fn(ctx, x->a, x->b);
                if (r)
                    return r;
            }
        }
    }
    return 0;
}
