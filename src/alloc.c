/*
 * alloc.c - allocation wrappers.
 *
 * With -DGDR_ALLOC_FAILURES the wrappers consult a countdown set by the
 * environment variable GDR_FAIL_ALLOC=n: the n-th allocation returns NULL.
 * A second countdown, GDR_FAIL_WRITE=n, makes the n-th write of an output
 * file fail with ENOSPC (io_write.c asks gdr_write_should_fail()).  That
 * build exists only for the out-of-memory and failed-write tests
 * (tests/test_out_of_memory.py, tests/test_safe_output.py); the two
 * countdowns are the only process-wide state in the library and are absent
 * from the normal build.
 */
#include "alloc.h"

#include <limits.h>
#include <stdint.h>
#include <stdlib.h>

#ifdef GDR_ALLOC_FAILURES
static long alloc_countdown = -2; /* -2: not read yet; -1: never fail */

static int alloc_should_fail(void)
{
    if (alloc_countdown == -2) {
        const char *s = getenv("GDR_FAIL_ALLOC");
        alloc_countdown = s ? atol(s) : -1;
    }
    if (alloc_countdown < 0)
        return 0;
    return --alloc_countdown == 0;
}

static long write_countdown = -2;

int gdr_write_should_fail(void)
{
    if (write_countdown == -2) {
        const char *s = getenv("GDR_FAIL_WRITE");
        write_countdown = s ? atol(s) : -1;
    }
    if (write_countdown < 0)
        return 0;
    return --write_countdown == 0;
}
#else
static int alloc_should_fail(void) { return 0; }
#endif

void *gdr_malloc(size_t size)
{
    if (alloc_should_fail())
        return NULL;
    return malloc(size ? size : 1);
}

void *gdr_calloc(size_t count, size_t size)
{
    if (alloc_should_fail())
        return NULL;
    return calloc(count ? count : 1, size ? size : 1);
}

void *gdr_realloc(void *p, size_t size)
{
    if (alloc_should_fail())
        return NULL;
    return realloc(p, size ? size : 1);
}

void gdr_free(void *p) { free(p); }

void *gdr_malloc_array(size_t count, size_t size)
{
    if (size && count > SIZE_MAX / size)
        return NULL;
    return gdr_malloc(count * size);
}

int gdr_grow_slow(void **p, int *cap, int need, size_t elem)
{
    if (need <= *cap)
        return 0;
    long long n = *cap ? *cap : 64;
    while (n < need)
        n *= 2;
    if (n > INT_MAX || (elem && (size_t)n > SIZE_MAX / elem))
        return -1;
    void *q = gdr_realloc(*p, (size_t)n * elem);
    if (!q)
        return -1;
    *p = q;
    *cap = (int)n;
    return 0;
}
