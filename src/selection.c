/*
 * selection.c - the selection regions of bad triangles (selection.h) and the
 * default selection parameters.
 *
 * Rounding.  The region's tests run in floating point.  A margin of
 * SELECTION_MARGIN times r on each distance condition (relative error
 * about 1e-16 in each term) makes a point that passes satisfy the exact
 * inequalities for the computed c and r; the circle keeps the test it has
 * always had (|p - c| <= r (1 - delta2) as computed), so E(t) accepts every
 * point the circle does.
 */
#include "selection.h"

#include "geom.h"

#include <math.h>

#define SELECTION_MARGIN 1e-12

static double sel_dist(const double *a, const double *b)
{
    return sqrt(geom_dist2(a, b));
}

void selection_init(struct selection *s, enum gdr_region kind, int confined,
                    const double c[2], double r, const double *a, const double *b,
                    int a_newer, int b_newer, double rho, double delta2)
{
    double l = sel_dist(a, b);
    s->c[0] = c[0], s->c[1] = c[1];
    s->r = r;
    s->confined = confined;
    s->circle = r * (1 - delta2);
    s->reach = r - rho * delta2 * l;
    s->b1 = (2 - delta2) / delta2;
    s->nparents = 0;
    if (a_newer || !b_newer)
        s->parent[s->nparents][0] = a[0], s->parent[s->nparents][1] = a[1], s->nparents++;
    if (b_newer || !a_newer)
        s->parent[s->nparents][0] = b[0], s->parent[s->nparents][1] = b[1], s->nparents++;
    /* E(t) needs r >= rho l (a skinny triangle): then it contains the
     * circle.  A triangle bad only by its area keeps the circle. */
    s->kind = kind == GDR_REGION_EXTENDED && confined && s->reach >= s->circle && isfinite(s->reach)
                  ? GDR_REGION_EXTENDED
                  : GDR_REGION_CIRCLE;
}

int selection_in_circle(const struct selection *s, const double p[2])
{
    return sel_dist(p, s->c) <= s->circle;
}

int selection_contains(const struct selection *s, const double p[2])
{
    if (!(isfinite(p[0]) && isfinite(p[1])))
        return 0;
    double d = sel_dist(p, s->c);
    if (!s->confined)
        return d < s->r;
    if (d <= s->circle)
        return 1;
    if (s->kind != GDR_REGION_EXTENDED)
        return 0;
    double eps = SELECTION_MARGIN * s->r;
    /* r - |p - c| >= C1 l, i.e. |p - c| <= reach */
    if (!(d <= s->reach - eps))
        return 0;
    /* |p - p^| <= B1 (r - |p - c|), for one parent */
    double donut = s->r - d - eps;
    for (int k = 0; k < s->nparents; k++)
        if (sel_dist(p, s->parent[k]) + eps <= s->b1 * donut)
            return 1;
    return 0;
}

int selection_swing(const struct selection *s, const double o[2], double out[2])
{
    if (s->kind != GDR_REGION_EXTENDED)
        return 0;
    const double *q = s->parent[0];
    if (s->nparents > 1 && sel_dist(o, s->parent[1]) < sel_dist(o, q))
        q = s->parent[1];
    /* on the segment from p^ to c: |x - p^| = r - |x - c|, so the third
     * condition holds (B1 >= 1) and the second one from C1 l on */
    double f = sel_dist(o, q) / s->r;
    if (!(f > 0 && f < 1))
        return 0;
    out[0] = q[0] + f * (s->c[0] - q[0]), out[1] = q[1] + f * (s->c[1] - q[1]);
    return selection_contains(s, out);
}

double selection_radius(const struct selection *s)
{
    if (!s->confined)
        return s->r;
    return s->kind == GDR_REGION_EXTENDED ? s->reach : s->circle;
}

int selection_pull(const struct selection *s, double p[2])
{
    if (selection_contains(s, p))
        return 0;
    double q[2] = {p[0], p[1]};
    if (!(isfinite(q[0]) && isfinite(q[1]))) {
        p[0] = s->c[0], p[1] = s->c[1];
        return 1;
    }
    /* Start inside the disk that holds the region, then bisect between
     * c (inside) and that point: the region is convex, so the points of
     * the segment in it form one piece that begins at c. */
    double dx = q[0] - s->c[0], dy = q[1] - s->c[1], d = sqrt(dx * dx + dy * dy);
    double lim = selection_radius(s);
    double hi = d > lim && d > 0 ? lim / d : 1, lo = 0;
    for (int k = 0; k < 60; k++) {
        double mid = 0.5 * (lo + hi);
        double x[2] = {s->c[0] + mid * dx, s->c[1] + mid * dy};
        if (selection_contains(s, x))
            lo = mid;
        else
            hi = mid;
    }
    p[0] = s->c[0] + lo * dx, p[1] = s->c[1] + lo * dy;
    if (!selection_contains(s, p))
        p[0] = s->c[0], p[1] = s->c[1];
    return 1;
}

/*
 * The off-centre o lies on the shortest edge's bisector at h = k (l/2)
 * cot(theta/2) from its midpoint (k = SELECTION_OFFCENTRE_FACTOR), where
 * that is nearer than c.  Then r - |o - c| >= h, and h >= C1 l because
 * k (1 + cos theta) >= delta2; and |o - p^| = sqrt((l/2)^2 + h^2) <=
 * B1 h exactly when B1 >= sqrt(1 + (tan(theta/2) / k)^2), that is when
 * delta2 is at most the value below.  (With o = c the conditions hold for
 * every delta2.)
 */
double selection_offcentre_delta2(double theta)
{
    double t = tan(0.5 * theta) / SELECTION_OFFCENTRE_FACTOR;
    return 2 / (1 + sqrt(1 + t * t));
}

/*
 * Defaults.  (3.1) asks delta2 >= lo2 = sqrt2 / rho, (3.2) delta1 >=
 * sqrt2 / (rho delta2), and the grading constants of Theorem 6.4 are finite
 * only when both hold strictly.  A smaller delta2 is a larger region; the
 * off-centre is inside E(t) when delta2 <= selection_offcentre_delta2.
 * So delta2 is sqrt(lo2) (the default of gdr 0.1, where both parameters
 * met their bounds with equality in the product), or halfway between lo2
 * and the off-centre limit when that is smaller (from about 18 degrees:
 * 0.9799 at 20), so that -Mo's point is always in the region while one
 * exists; from about 20.51 degrees no delta2 puts every off-centre inside
 * (the limit falls below lo2): sqrt(lo2) then, and an off-centre outside
 * E(t) is moved onto its boundary towards c.  delta1 is the geometric mean
 * of its lower bound and 1, strictly inside (3.2).
 */
void selection_defaults(double theta, double *delta2, double *delta1)
{
    double lo2 = 2 * sqrt(2.0) * sin(theta);
    if (lo2 > 1)
        lo2 = 1;
    double d2 = sqrt(lo2), off = selection_offcentre_delta2(theta);
    if (off > lo2 && 0.5 * (lo2 + off) < d2)
        d2 = 0.5 * (lo2 + off);
    double lo1 = lo2 / d2;
    *delta2 = d2;
    *delta1 = sqrt(lo1 < 1 ? lo1 : 1);
}
