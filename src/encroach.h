/*
 * encroach.h - the subsegments whose diametral circles hold a vertex that
 * did not make them split: a set searched by point.
 *
 * Refinement splits a subsegment at once when a vertex on a feature that
 * meets it (its own ends' segments) lies in its diametral circle, as the
 * paper's algorithm does; a vertex on a feature apart from it (another
 * segment, a free input vertex) leaves it whole until a Steiner candidate
 * encroaches upon it too (the manual's SELECTION REGIONS section says why
 * the proof still holds).  Such a subsegment is not always an edge of the
 * candidate's cavity, so the candidates are looked up here: a hash of
 * square cells at every power-of-two size, each circle filed at the size
 * just above its diameter (at most four cells), each point found by one
 * cell per size in use.
 *
 * A subsegment that is split is forgotten (encroach_remove); the caller
 * still checks that a found one is an edge.
 */
#ifndef GDR_ENCROACH_H
#define GDR_ENCROACH_H

#include <stdint.h>

struct encroach_slot;

struct encroach_entry {
    int a, b;                   /* the subsegment's two vertices */
    double c[2], r2;            /* its diametral circle: centre, squared radius */
};

struct encroach_set {
    struct encroach_entry *ent;
    int n, cap;
    struct encroach_slot *slot; /* open addressing, a power of two */
    int nslot, used;
    int *node;                  /* 2 per node: entry, next node (-1 ends) */
    int nnode, node_cap;
    uint64_t levels[2];         /* which cell sizes hold entries */
};

void encroach_init(struct encroach_set *e);
void encroach_free(struct encroach_set *e);

/* File subsegment a-b (ends pa, pb) unless it is already there (then
 * *added grows by one); 0, or -1 out of memory. */
int encroach_add(struct encroach_set *e, int a, int b, const double *pa, const double *pb,
                 long *added);

/* Forget subsegment a-b (ends pa, pb): it was split. */
void encroach_remove(struct encroach_set *e, int a, int b, const double *pa, const double *pb);

/* Call fn(ctx, a, b) for every filed subsegment whose (filed) diametral
 * circle holds p strictly inside, until fn returns nonzero (then that
 * value is returned; 0 otherwise). */
int encroach_find(const struct encroach_set *e, const double *p,
                  int (*fn)(void *ctx, int a, int b), void *ctx);

#endif
