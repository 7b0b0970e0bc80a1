/*
 * refine_queue.c - the bad-triangle bucket queue (refine_queue.h).
 */
#include "refine_queue.h"

#include "alloc.h"

/* The index of the lowest set bit of x (x != 0). */
static int queue_lowest_bit(uint64_t x)
{
#if defined(__GNUC__) || defined(__clang__)
    return __builtin_ctzll(x);
#else
    int k = 0;
    while (!(x & 1)) /* a portable fallback: at most 63 steps */
        x >>= 1, k++;
    return k;
#endif
}

int queue_init(struct refine_queue *Q)
{
    return (Q->q = gdr_calloc((size_t)NBUCKETS + 1, sizeof *Q->q)) ? 0 : -1;
}

void queue_free(struct refine_queue *Q)
{
    for (int k = 0; Q->q && k <= NBUCKETS; k++)
        gdr_free(Q->q[k].e);
    gdr_free(Q->q);
    Q->q = NULL;
}

int queue_push(struct refine_queue *Q, const struct mesh *m, int t, int k, int angle)
{
    struct bucket *b = &Q->q[k - 1];
    if (b->head > 0 && b->head == b->len)
        b->head = b->len = 0;
    Q->full[(k - 1) / 64] |= (uint64_t)1 << ((k - 1) % 64);
    if ((k - 1) / 64 < Q->from)
        Q->from = (k - 1) / 64;
    if (gdr_grow((void **)&b->e, &b->cap, b->len + 1, sizeof *b->e))
        return -1;
    b->e[b->len++] = (struct bad){t, {m->tv[3 * t], m->tv[3 * t + 1], m->tv[3 * t + 2]},
                                  angle};
    if (angle >= 0)
        Q->waiting[angle]++;
    return 0;
}

int queue_pop(struct refine_queue *Q, struct bad *out)
{
    /* the first bucket with entries, by its bit: a scan over thousands of
     * empty buckets after every insertion cost a third more time */
    for (int w = Q->from; w < (NBUCKETS + 64) / 64; w = ++Q->from)
        while (Q->full[w]) {
            int k = 64 * w + queue_lowest_bit(Q->full[w]);
            struct bucket *b = &Q->q[k];
            if (b->head < b->len) {
                *out = b->e[b->head++];
                if (out->angle >= 0)
                    Q->waiting[out->angle]--;
                return 1;
            }
            Q->full[w] &= ~((uint64_t)1 << (k % 64));
        }
    return 0;
}

int queue_still_there(const struct mesh *m, const struct bad *e)
{
    return !mesh_is_dead(m, e->t) && m->tv[3 * e->t] == e->v[0] &&
           m->tv[3 * e->t + 1] == e->v[1] && m->tv[3 * e->t + 2] == e->v[2];
}
