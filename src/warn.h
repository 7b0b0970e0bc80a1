/*
 * warn.h - the warnings of one run, by kind.
 *
 * An input with thousands of sharp corners or crossings would otherwise
 * print thousands of lines.  Each kind of warning is counted; by default
 * the caller's message callback gets one line per kind at the end of the
 * run (warn_flush): the one instance itself when there is one, else the
 * count and the most notable instance (the first, or the smallest angle).
 * When asked to list them (-V), every instance goes out as it happens.
 */
#ifndef GDR_WARN_H
#define GDR_WARN_H

#include "gdr.h"

/* In the order the summaries are printed: the pipeline's. */
enum warn_kind {
    WARN_DUPLICATE_VERTEX,
    WARN_ZERO_SEGMENT,
    WARN_DUPLICATE_SEGMENT,
    WARN_CROSSING,
    WARN_OVERLAP,
    WARN_HOLE,
    WARN_REGION,
    WARN_SMALL_ANGLE,
    WARN_PRECISION,
    WARN_UNMET,
    WARN_NKINDS
};

struct warn {
    gdr_message_fn message;    /* NULL: nothing is said */
    void *context;
    int list;                  /* every instance, as it happens */
    long count[WARN_NKINDS];
    double rank[WARN_NKINDS];  /* of the instance kept: smaller is more notable */
    char kept[WARN_NKINDS][400];
};

void warn_init(struct warn *w, gdr_message_fn message, void *context, int list);
/* One instance of kind k; rank orders the instances of a kind (the one of
 * smallest rank is kept for the summary, the first among equals). */
void warn_add(struct warn *w, enum warn_kind k, double rank, const char *fmt, ...)
#if defined(__GNUC__) || defined(__clang__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
/* The summaries, one line per kind that occurred (none when listing). */
void warn_flush(struct warn *w);

#endif
