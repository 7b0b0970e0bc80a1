/*
 * geom.h - the small geometric helpers every module uses the same way
 * (plain double arithmetic, not the exact predicates of predicates.h).
 * Inline, so that sharing them changes no rounding anywhere.
 */
#ifndef GDR_GEOM_H
#define GDR_GEOM_H

#include <math.h>

#define GEOM_PI 3.14159265358979323846

/* Squared distance between points a and b. */
static inline double geom_dist2(const double *a, const double *b)
{
    double dx = a[0] - b[0], dy = a[1] - b[1];
    return dx * dx + dy * dy;
}

/* Does x see the segment a-b at an obtuse angle whose squared cosine
 * exceeds cos2?  cos2 = 0: x lies inside a-b's diametral circle; else
 * inside a diametral lens, the points that see a-b at more than
 * acos(-sqrt(cos2)). */
static inline int geom_sees_obtuse(const double *a, const double *b, const double *x,
                                   double cos2)
{
    double ax = a[0] - x[0], ay = a[1] - x[1], bx = b[0] - x[0], by = b[1] - x[1];
    double dot = ax * bx + ay * by;
    if (dot >= 0)
        return 0;
    return cos2 == 0 || dot * dot > cos2 * (ax * ax + ay * ay) * (bx * bx + by * by);
}

/* Circumcentre of a, b, c, computed relative to a for accuracy. */
static inline void geom_circumcentre(const double *a, const double *b, const double *c,
                                     double out[2])
{
    double bx = b[0] - a[0], by = b[1] - a[1], cx = c[0] - a[0], cy = c[1] - a[1];
    double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
    double d = 2 * (bx * cy - by * cx);
    out[0] = a[0] + (cy * b2 - by * c2) / d;
    out[1] = a[1] + (bx * c2 - cx * b2) / d;
}

/* Of three squared edge lengths l[i] (edge i opposite corner i), the
 * shortest: the first among equals. */
static inline int geom_shortest(const double l[3])
{
    return l[0] <= l[1] ? (l[0] <= l[2] ? 0 : 2) : (l[1] <= l[2] ? 1 : 2);
}

/* The angle between directions u and v, in radians: atan2, not acos, since
 * a cosine rounds to 1 below about 1e-8 radians. */
static inline double geom_angle(double ux, double uy, double vx, double vy)
{
    return atan2(fabs(ux * vy - uy * vx), ux * vx + uy * vy);
}

#endif
