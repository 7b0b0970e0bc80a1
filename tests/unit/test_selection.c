/*
 * test_selection.c - the selection regions (src/selection.c): the extended
 * region E(t) holds the paper's circle, the circumcentre and the
 * off-centre; every point it accepts satisfies the two inequalities the
 * proof needs, checked in long double against the definitions; the pull
 * onto the region stays on its segment; the region is convex; and the
 * default parameters satisfy (3.1) and (3.2) strictly.
 */
#include "check.h"

#include "selection.h"

#include <math.h>
#include <stdint.h>

static uint64_t rng = 12345;

static double uniform(void)
{
    rng = rng * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(rng >> 11) * (1.0 / 9007199254740992.0);
}

static const double PI = 3.14159265358979323846;

/* A random skinny triangle (r / l >= rho): corners on the unit circle round
 * a random centre, the shortest edge from a to b. */
struct tri {
    double a[2], b[2], k[2], c[2], r, l;
};

static void skinny(struct tri *t, double rho)
{
    for (;;) {
        double cx = 10 * uniform() - 5, cy = 10 * uniform() - 5, r = 0.1 + 3 * uniform();
        /* the shortest edge subtends 2 asin(l / 2r) at c */
        double maxhalf = asin(1 / (2 * rho));
        double half = maxhalf * (0.02 + 0.98 * uniform());
        double base = 2 * PI * uniform();
        double apex = base + PI + (2 * uniform() - 1) * (PI - 2 * half) * 0.9;
        double ang[3] = {base - half, base + half, apex};
        double p[3][2];
        for (int i = 0; i < 3; i++)
            p[i][0] = cx + r * cos(ang[i]), p[i][1] = cy + r * sin(ang[i]);
        t->a[0] = p[0][0], t->a[1] = p[0][1], t->b[0] = p[1][0], t->b[1] = p[1][1];
        t->k[0] = p[2][0], t->k[1] = p[2][1];
        t->c[0] = cx, t->c[1] = cy, t->r = r;
        t->l = hypot(t->a[0] - t->b[0], t->a[1] - t->b[1]);
        double l1 = hypot(t->b[0] - t->k[0], t->b[1] - t->k[1]);
        double l2 = hypot(t->k[0] - t->a[0], t->k[1] - t->a[1]);
        if (t->l <= l1 && t->l <= l2 && r >= rho * t->l)
            return;
    }
}

/* Ungor's off-centre, written out here from its definition: on the
 * bisector of ab, at f (l/2) cot(theta/2) from the midpoint, or c if
 * nearer. */
static void offcentre(const struct tri *t, double theta, double out[2])
{
    double mx = 0.5 * (t->a[0] + t->b[0]), my = 0.5 * (t->a[1] + t->b[1]);
    double dx = t->c[0] - mx, dy = t->c[1] - my, dc = hypot(dx, dy);
    double h = SELECTION_OFFCENTRE_FACTOR * 0.5 * t->l / tan(0.5 * theta);
    if (h < dc)
        out[0] = mx + dx * h / dc, out[1] = my + dy * h / dc;
    else
        out[0] = t->c[0], out[1] = t->c[1];
}

static long double ldist(const double *p, const double *q)
{
    long double dx = (long double)p[0] - q[0], dy = (long double)p[1] - q[1];
    return sqrtl(dx * dx + dy * dy);
}

/* The proof's two inequalities for p, in long double: the donut width
 * r - |p - c| is at least C1 l, and |p - p^| at most B1 times it. */
static int proof_holds(const struct tri *t, const double p[2], double rho, double d2, int a_newer)
{
    long double donut = (long double)t->r - ldist(p, t->c);
    long double c1 = (long double)rho * d2, b1 = (2.0L - d2) / d2;
    long double tol = 1e-14L * t->r;
    const double *parent = a_newer ? t->a : t->b;
    return donut >= c1 * ldist(t->a, t->b) - tol && ldist(p, parent) <= b1 * donut + tol;
}

static void region_of(struct selection *s, const struct tri *t, double rho, double d2, int kind)
{
    selection_init(s, kind, 1, t->c, t->r, t->a, t->b, 1, 0, rho, d2);
}

static void test_defaults(void)
{
    for (double deg = 1; deg <= 20.70; deg += 0.01) {
        double th = deg * PI / 180, rho = 1 / (2 * sin(th)), d2, d1;
        if (rho < sqrt(2.0))
            break;
        selection_defaults(th, &d2, &d1);
        double lo2 = sqrt(2.0) / rho;
        CHECK(d2 > lo2 || lo2 >= 1);
        CHECK(d2 <= 1);
        CHECK(d1 > sqrt(2.0) / (rho * d2) || d1 == 1);
        CHECK(d1 <= 1);
        /* the off-centre fits whenever some delta2 lets it */
        double off = selection_offcentre_delta2(th);
        if (off > lo2)
            CHECK(d2 <= off);
    }
    /* 20 degrees: the numbers the manual gives */
    double d2, d1;
    selection_defaults(20 * PI / 180, &d2, &d1);
    CHECK(fabs(d2 - 0.97944) < 5e-5);
    CHECK(fabs(selection_offcentre_delta2(20 * PI / 180) - 0.99153) < 5e-5);
}

static void test_contains_circle_centre_offcentre(void)
{
    static const double degs[] = {5, 10, 15, 20, 20.3, 20.5};
    long offcentres_out_of_circle = 0;
    for (size_t i = 0; i < sizeof degs / sizeof degs[0]; i++) {
        double th = degs[i] * PI / 180, rho = 1 / (2 * sin(th)), d2, d1;
        selection_defaults(th, &d2, &d1);
        for (int n = 0; n < 20000; n++) {
            struct tri t;
            skinny(&t, rho);
            struct selection s;
            region_of(&s, &t, rho, d2, GDR_REGION_EXTENDED);
            CHECK(s.kind == GDR_REGION_EXTENDED);
            CHECK(selection_contains(&s, t.c));
            /* a point of the circle's rim (and a hair inside it) */
            double a = 2 * PI * uniform();
            double q[2] = {t.c[0] + s.circle * cos(a) * 0.999999,
                           t.c[1] + s.circle * sin(a) * 0.999999};
            CHECK(selection_contains(&s, q));
            double o[2];
            offcentre(&t, th, o);
            int in = selection_contains(&s, o);
            CHECK(in);
            if (!in)
                fprintf(stderr, "    off-centre outside E(t) at %g degrees, r/l %g\n", degs[i],
                        t.r / t.l);
            offcentres_out_of_circle += !selection_in_circle(&s, o);
            /* the circle alone refuses the off-centre of thin triangles */
            struct selection sc;
            region_of(&sc, &t, rho, d2, GDR_REGION_CIRCLE);
            CHECK(selection_contains(&sc, o) == selection_in_circle(&sc, o));
        }
    }
    CHECK(offcentres_out_of_circle > 1000);
}

static void test_accepted_points_satisfy_the_proof(void)
{
    static const double degs[] = {5, 12, 20, 20.6};
    for (size_t i = 0; i < sizeof degs / sizeof degs[0]; i++) {
        double th = degs[i] * PI / 180, rho = 1 / (2 * sin(th)), d2, d1;
        selection_defaults(th, &d2, &d1);
        long accepted = 0, outside_circle = 0;
        for (int n = 0; n < 4000; n++) {
            struct tri t;
            skinny(&t, rho);
            struct selection s;
            region_of(&s, &t, rho, d2, GDR_REGION_EXTENDED);
            double R = selection_radius(&s);
            CHECK(R >= s.circle);
            for (int k = 0; k < 50; k++) {
                double p[2] = {t.c[0] + R * (2 * uniform() - 1), t.c[1] + R * (2 * uniform() - 1)};
                if (!selection_contains(&s, p))
                    continue;
                accepted++;
                outside_circle += !selection_in_circle(&s, p);
                CHECK(proof_holds(&t, p, rho, d2, 1));
            }
            /* nothing outside the disk of selection_radius */
            double a = 2 * PI * uniform();
            double far[2] = {t.c[0] + 1.001 * R * cos(a), t.c[1] + 1.001 * R * sin(a)};
            CHECK(!selection_contains(&s, far) || R == 0);
        }
        CHECK(accepted > 1000);
        CHECK(outside_circle > accepted / 4);
    }
}

static void test_pull_and_convexity(void)
{
    double th = 20 * PI / 180, rho = 1 / (2 * sin(th)), d2, d1;
    selection_defaults(th, &d2, &d1);
    for (int n = 0; n < 3000; n++) {
        struct tri t;
        skinny(&t, rho);
        struct selection s;
        region_of(&s, &t, rho, d2, GDR_REGION_EXTENDED);
        /* pulling a far point: inside afterwards, on the segment to c */
        double a = 2 * PI * uniform(), f = 2 * uniform();
        double p[2] = {t.c[0] + f * t.r * cos(a), t.c[1] + f * t.r * sin(a)}, q[2] = {p[0], p[1]};
        int moved = selection_pull(&s, q);
        CHECK(selection_contains(&s, q));
        CHECK(moved == !selection_contains(&s, p));
        double cross = (p[0] - t.c[0]) * (q[1] - t.c[1]) - (p[1] - t.c[1]) * (q[0] - t.c[0]);
        CHECK(fabs(cross) <= 1e-9 * t.r * t.r);
        /* and it went as far as it could: a little further is outside */
        if (moved) {
            double g[2] = {q[0] + 1e-6 * (p[0] - t.c[0]), q[1] + 1e-6 * (p[1] - t.c[1])};
            CHECK(!selection_contains(&s, g));
        }
        /* convexity: midpoints of accepted pairs are accepted */
        double R = selection_radius(&s), u[2], w[2];
        int got = 0;
        for (int k = 0; k < 200 && got < 2; k++) {
            double *x = got ? w : u;
            x[0] = t.c[0] + R * (2 * uniform() - 1), x[1] = t.c[1] + R * (2 * uniform() - 1);
            got += selection_contains(&s, x);
        }
        if (got == 2) {
            double mid[2] = {0.5 * (u[0] + w[0]), 0.5 * (u[1] + w[1])};
            CHECK(selection_contains(&s, mid));
        }
    }
}

/* Above about 20.51 degrees no delta2 holds every off-centre: swinging it
 * round p^ onto the segment p^-c gives a point of E(t) as far from p^. */
static void test_swing_above_the_off_centre_window(void)
{
    static const double degs[] = {20.55, 20.6, 20.7};
    long swung = 0;
    for (size_t i = 0; i < sizeof degs / sizeof degs[0]; i++) {
        double th = degs[i] * PI / 180, rho = 1 / (2 * sin(th)), d2, d1;
        selection_defaults(th, &d2, &d1);
        CHECK(selection_offcentre_delta2(th) < sqrt(2.0) / rho);
        for (int n = 0; n < 5000; n++) {
            struct tri t;
            skinny(&t, rho);
            struct selection s;
            region_of(&s, &t, rho, d2, GDR_REGION_EXTENDED);
            double o[2], q[2];
            offcentre(&t, th, o);
            if (selection_contains(&s, o))
                continue;
            CHECK(selection_swing(&s, o, q));
            CHECK(selection_contains(&s, q));
            CHECK(proof_holds(&t, q, rho, d2, 1));
            CHECK(fabs(hypot(q[0] - t.a[0], q[1] - t.a[1]) - hypot(o[0] - t.a[0], o[1] - t.a[1])) <=
                  1e-9 * t.r);
            swung++;
        }
    }
    CHECK(swung > 1000);
}

static void test_area_only_and_unconfined(void)
{
    /* an equilateral triangle bad only by its area: E(t) is undefined
     * (r < rho l), the circle is used */
    double rho = 1 / (2 * sin(20 * PI / 180)), d2, d1;
    selection_defaults(20 * PI / 180, &d2, &d1);
    double a[2] = {0, 0}, b[2] = {1, 0}, c[2] = {0.5, sqrt(3.0) / 6};
    double r = 1 / sqrt(3.0);
    struct selection s;
    selection_init(&s, GDR_REGION_EXTENDED, 1, c, r, a, b, 1, 1, rho, d2);
    CHECK(s.kind == GDR_REGION_CIRCLE);
    CHECK(s.nparents == 2);
    double in[2] = {c[0] + 0.99 * s.circle, c[1]}, out[2] = {c[0] + 1.01 * s.circle, c[1]};
    CHECK(selection_contains(&s, in));
    CHECK(!selection_contains(&s, out));
    /* without the proof: the open circumdisk */
    selection_init(&s, GDR_REGION_EXTENDED, 0, c, r, a, b, 1, 1, rho, d2);
    double edge[2] = {c[0] + 0.999 * r, c[1]}, beyond[2] = {c[0] + 1.0001 * r, c[1]};
    CHECK(selection_contains(&s, edge));
    CHECK(!selection_contains(&s, beyond));
    double nan[2] = {NAN, 0};
    CHECK(!selection_contains(&s, nan));
}

int main(void)
{
    RUN(test_defaults);
    RUN(test_contains_circle_centre_offcentre);
    RUN(test_accepted_points_satisfy_the_proof);
    RUN(test_pull_and_convexity);
    RUN(test_swing_above_the_off_centre_window);
    RUN(test_area_only_and_unconfined);
    return check_report("selection");
}
