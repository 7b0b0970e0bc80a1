/*
 * alloc.h - the one allocation hook of the library.
 *
 * Every allocation in gdr goes through these wrappers, so a test build can
 * make the n-th allocation fail and prove that every failure path reports
 * "out of memory" and frees what it holds (see alloc.c).
 */
#ifndef GDR_ALLOC_H
#define GDR_ALLOC_H

#include <stddef.h>

void *gdr_malloc(size_t size);
void *gdr_calloc(size_t count, size_t size);
void *gdr_realloc(void *p, size_t size);
void gdr_free(void *p);

/* Overflow-checked count * size for array allocations; NULL on overflow. */
void *gdr_malloc_array(size_t count, size_t size);

/* Make room for `need` elements of `elem` bytes in *p, whose capacity is
 * *cap: doubling from 64, overflow-checked.  0, or -1 when out of memory
 * (or past what an int counts); *p is then unchanged.  Inline for the
 * common case, room already there, since cavity searches ask per step. */
int gdr_grow_slow(void **p, int *cap, int need, size_t elem);
static inline int gdr_grow(void **p, int *cap, int need, size_t elem)
{
    return need <= *cap ? 0 : gdr_grow_slow(p, cap, need, elem);
}

#ifdef GDR_ALLOC_FAILURES
/* Test build only: nonzero when this output write is the n-th one of
 * GDR_FAIL_WRITE=n, which must then fail as if the disk were full. */
int gdr_write_should_fail(void);
#endif

#endif
