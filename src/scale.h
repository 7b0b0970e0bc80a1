/*
 * scale.h - exact rescaling of input coordinates for the predicates.
 */
#ifndef GDR_SCALE_H
#define GDR_SCALE_H

/*
 * Copy the 2n coordinates of xy into out, multiplied by 2^-e where e makes
 * the largest magnitude fall in [0.5, 1).  *exponent receives e.  Returns -1
 * when every coordinate is finite and the copy is exact and safe for the
 * predicates (predicates.h); otherwise the index (into xy) of the first
 * offending coordinate.
 */
long scale_points(const double *xy, long n, double *out, int *exponent);

/* out[i] = in[i] * 2^exponent for n doubles, exactly as ldexp rounds. */
void scale_back(const double *in, long n, int exponent, double *out);

#endif
