/*
 * refine_queue.h - the bad-triangle bucket queue of refinement (refine.c).
 *
 * Angle-bad triangles wait in NLENGTH classes of their shortest edge (a
 * quarter octave each), shortest first, and within a class in NANGLE
 * classes of their smallest angle, worst first; too-big ones wait last, in
 * one bucket.  A bit per bucket says which hold entries, so that popping
 * skips the empty ones at once.
 */
#ifndef GDR_REFINE_QUEUE_H
#define GDR_REFINE_QUEUE_H

#include "mesh.h"

#include <stdint.h>

/* angle-bad buckets: NLENGTH shortest-edge classes x NANGLE angle classes */
#define NLENGTH 1024
#define NANGLE 4
#define NBUCKETS (NLENGTH * NANGLE)
/* classes of the smallest angle, for the progress display only */
#define NPROGRESS 64

/* A queued triangle: its number and corners (to see whether it still
 * stands), and its progress class (-1 if not angle-bad). */
struct bad { int t, v[3], angle; };

struct bucket {
    struct bad *e;
    int head, len, cap;
};

struct refine_queue {
    struct bucket *q;       /* NBUCKETS + 1; the last one: only too big */
    uint64_t full[(NBUCKETS + 64) / 64]; /* which buckets hold entries */
    int from;               /* no bit in full[] before this word */
    long waiting[NPROGRESS]; /* angle-bad entries queued, by angle class */
};

/* 0, or -1 out of memory. */
int queue_init(struct refine_queue *Q);
void queue_free(struct refine_queue *Q);
/* Queue triangle t of m in bucket k - 1 (k from badness, >= 1) with its
 * progress class angle (or -1); -1 out of memory. */
int queue_push(struct refine_queue *Q, const struct mesh *m, int t, int k, int angle);
/* The next entry into *out: 1, or 0 when the queue is empty. */
int queue_pop(struct refine_queue *Q, struct bad *out);
/* Does the queued triangle still stand as it was queued? */
int queue_still_there(const struct mesh *m, const struct bad *e);

#endif
