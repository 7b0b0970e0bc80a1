/*
 * scale.c - exact power-of-two rescaling.
 *
 * Multiplying a double by a power of two is exact unless the result leaves
 * the normal range.  After scaling the extent to [0.5, 1) nothing can
 * overflow; a coordinate that becomes too small for the expansion arithmetic
 * (predicates.h) is reported, never silently rounded.
 */
#include "scale.h"

#include "predicates.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

/* 2^e for -1000 < e < 1000, from its bits: ldexp's value, without the libm
 * call (export scales every Steiner vertex back by one call here). */
static double pow2(int e)
{
    uint64_t u = (uint64_t)(e + 1023) << 52;
    double d;
    memcpy(&d, &u, sizeof d);
    return d;
}

long scale_points(const double *xy, long n, double *out, int *exponent)
{
    double big = 0;
    for (long i = 0; i < 2 * n; i++) {
        if (!isfinite(xy[i]))
            return i;
        if (fabs(xy[i]) > big)
            big = fabs(xy[i]);
    }
    int e = 0;
    if (big > 0)
        frexp(big, &e);
    *exponent = e;
    /* With 2^-e and 2^e both normal doubles, multiplying by them is the
     * same correctly rounded operation as ldexp, and four libm calls per
     * point cheaper (Delaunay of 10^6 points: 6% of the instructions). */
    int mul = e > -1000 && e < 1000;
    double down = mul ? pow2(-e) : 0, up = mul ? pow2(e) : 0;
    for (long i = 0; i < 2 * n; i++) {
        double v = mul ? xy[i] * down : ldexp(xy[i], -e);
        if (!pred_coordinate_safe(v) || (mul ? v * up : ldexp(v, e)) != xy[i])
            return i;
        out[i] = v;
    }
    return -1;
}

void scale_back(const double *in, long n, int exponent, double *out)
{
    int mul = exponent > -1000 && exponent < 1000;
    double up = mul ? pow2(exponent) : 0;
    for (long i = 0; i < n; i++)
        out[i] = mul ? in[i] * up : ldexp(in[i], exponent);
}
