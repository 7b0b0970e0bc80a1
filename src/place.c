/*
 * place.c - the built-in placement strategies and their table.
 *
 *   c  centre:     circumcentres and midpoints (Ruppert; the paper's baseline)
 *   o  off-centre: Ungor's off-centre for triangles, midpoints for segments
 *   r  random:     a uniform point of the selection circle / interval
 *   g  optimised:  the candidate that destroys most bad triangles (place_opt.c)
 *
 * Random placement must give the same bytes on every machine for the same
 * seed, so it uses only + - * / and comparisons (rejection sampling from the
 * square), never libm's transcendental functions, whose last bit varies
 * between C libraries.
 */
#include "place.h"

#include "selection.h"

#include <math.h>
#include <stddef.h>

double place_uniform(struct place_state *st)
{
    uint64_t z = (st->rng += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return (double)(z >> 11) * (1.0 / 9007199254740992.0);
}

static void centre_triangle(struct place_state *st, const struct place_triangle *t,
                            double out[2])
{
    (void)st;
    out[0] = t->centre[0];
    out[1] = t->centre[1];
}

static double midpoint_segment(struct place_state *st, const struct place_segment *s)
{
    (void)st;
    (void)s;
    return 0.5;
}

/*
 * Ungor's off-centre: on the bisector of the shortest edge pq, the point o
 * whose triangle pqo has exactly the angle bound at o, when that is nearer
 * to pq than the circumcentre; else the circumcentre.  With m the midpoint
 * of pq, |mo| = |pq|/2 * cot(theta/2).  The 0.95 keeps the new triangle a
 * little better than the bound, so rounding cannot make it bad again.
 */
void place_offcentre(const struct place_triangle *t, double out[2])
{
    const double *p = t->corner[(t->shortest + 1) % 3];
    const double *q = t->corner[(t->shortest + 2) % 3];
    double mx = 0.5 * (p[0] + q[0]), my = 0.5 * (p[1] + q[1]);
    double dx = t->centre[0] - mx, dy = t->centre[1] - my;
    double dc = sqrt(dx * dx + dy * dy);
    double half = 0.5 * sqrt((q[0] - p[0]) * (q[0] - p[0]) + (q[1] - p[1]) * (q[1] - p[1]));
    double d = 0.95 * half * t->offcentre_cot;
    if (dc > 0 && d < dc) {
        out[0] = mx + dx * (d / dc);
        out[1] = my + dy * (d / dc);
    } else {
        out[0] = t->centre[0];
        out[1] = t->centre[1];
    }
}

/* Within the proof the off-centre is a point of E(t) up to about 20.5
 * degrees (selection.c); above, where E(t) thins to a sliver round the
 * segment from p^ to c, it is swung round p^ onto that segment, which keeps
 * its distance from the edge's end (measured, -q20.7: shore_500 20620
 * triangles pulled towards c, 14719 swung, 14980 at -q21; brain 774, 672,
 * 684), else pulled towards c. */
void place_offcentre_in_region(const struct place_triangle *t, double out[2])
{
    place_offcentre(t, out);
    if (!t->in_theory || selection_contains(t->sel, out))
        return;
    double q[2];
    if (selection_swing(t->sel, out, q))
        out[0] = q[0], out[1] = q[1];
    else
        selection_pull(t->sel, out);
}

static void offcentre_triangle(struct place_state *st, const struct place_triangle *t,
                               double out[2])
{
    (void)st;
    place_offcentre_in_region(t, out);
}

/* A uniform point of the selection region, by rejection from the square
 * round the disk that holds it (E(t) fills a fair share of it: a few tries);
 * after 1000 misses, the centre. */
static void random_triangle(struct place_state *st, const struct place_triangle *t,
                            double out[2])
{
    /* without the proof: the circle of the given parameters */
    double R = t->in_theory ? selection_radius(t->sel) : t->region_radius;
    for (int k = 0; k < 1000; k++) {
        double u = 2 * place_uniform(st) - 1, v = 2 * place_uniform(st) - 1;
        out[0] = t->centre[0] + u * R;
        out[1] = t->centre[1] + v * R;
        if (u * u + v * v <= 1 && (!t->in_theory || selection_contains(t->sel, out)))
            return;
    }
    out[0] = t->centre[0], out[1] = t->centre[1];
}

static double random_segment(struct place_state *st, const struct place_segment *s)
{
    return 0.5 + (2 * place_uniform(st) - 1) * s->half_width;
}

/* The built-in rows of strategy_list.h (tests/unit/test_strategy.c checks
 * that the two agree). */
const struct place_strategy place_table[] = {
    {'c', centre_triangle, midpoint_segment, 0},    /* circumcentres, midpoints (Ruppert) */
    {'o', offcentre_triangle, midpoint_segment, 0}, /* Ungor's off-centres, midpoints */
    {'r', random_triangle, random_segment, 0},      /* uniform points of the regions, seeded */
    {'g', place_opt_triangle, midpoint_segment, 1}, /* the cavity that mends most */
    {0, NULL, NULL, 0},
};

const struct place_strategy *place_find(char letter)
{
    for (const struct place_strategy *p = place_table; p->letter; p++)
        if (p->letter == letter)
            return p;
    return NULL;
}
