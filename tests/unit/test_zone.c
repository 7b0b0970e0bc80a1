/*
 * test_zone.c - boundary zones (zone.c): distances from both kinds of zone,
 * the image's pixel geometry (row 0 at the top), scores, and the strategy's
 * proposals staying inside the selection disk and preferring the centre line
 * (a polyline's vertices, an image's ridge), then the zone.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "gdr.h"
#include "zone.h"

static char dir[] = "/tmp/gdr-zone-XXXXXX";

static const char *path(const char *name)
{
    static char buf[256];
    snprintf(buf, sizeof buf, "%s/%s", dir, name);
    return buf;
}

static void write_file(const char *name, const void *data, size_t n)
{
    FILE *f = fopen(path(name), "wb");
    fwrite(data, 1, n, f);
    fclose(f);
}

static int near(double a, double b) { return fabs(a - b) <= 1e-12; }

/* A 4 x 2 image over [0,4] x [0,2]: only pixel (row 0, column 1) is dark,
 * i.e. the unit square [1,2] x [1,2] (row 0 is the top). */
static void test_image_distance(void)
{
    static const char pgm[] = "P5\n# c\n4 2\n255\n\xff\x10\xff\xff\xff\xff\xff\xff";
    write_file("a.pgm", pgm, sizeof pgm - 1);
    char spec[300];
    snprintf(spec, sizeof spec, "%s@0,0,4,2", path("a.pgm"));
    struct gdr_zone *z = NULL;
    struct gdr_error err;
    CHECK_EQ_INT(gdr_zone_read(spec, &z, &err), GDR_OK);
    if (!z)
        return;
    CHECK(gdr_zone_distance(z, 1.5, 1.5) == 0);
    CHECK(near(gdr_zone_distance(z, 1.5, 0.5), 0.5));   /* below it */
    CHECK(near(gdr_zone_distance(z, 3.5, 1.5), 1.5));   /* to the right */
    CHECK(near(gdr_zone_distance(z, 3, 0), sqrt(2.0)));  /* a corner */
    CHECK(near(gdr_zone_distance(z, -1, 1.5), 2));      /* outside the image */
    CHECK(isinf(gdr_zone_distance(z, NAN, 0)));
    CHECK(zone_score(z, 1.5, 1.5) < 0.1);               /* 16 / 255 */
    gdr_zone_free(z);
}

static void test_line_distance(void)
{
    static const char text[] = "# an L\nzone 0.25\n3\n0 0\n2 0\n2 2\n1\n10 10\n";
    write_file("l.zone", text, sizeof text - 1);
    struct gdr_zone *z = NULL;
    struct gdr_error err;
    CHECK_EQ_INT(gdr_zone_read(path("l.zone"), &z, &err), GDR_OK);
    if (!z)
        return;
    CHECK(gdr_zone_distance(z, 1, 0.2) == 0);
    CHECK(near(gdr_zone_distance(z, 1, 1), 0.75));
    CHECK(near(gdr_zone_distance(z, 10, 11), 0.75));    /* the one-point "disc" */
    CHECK(near(zone_score(z, 1, 0.125), 0.5));
    CHECK(near(zone_score(z, 2, 1), 0));
    /* what a picture gets: the polylines' segments and half-width */
    struct gdr_zone_shape sh;
    gdr_zone_shape(z, &sh);
    CHECK(sh.width == 0 && sh.height == 0 && sh.pixels == NULL && sh.nlinks == 0);
    CHECK(sh.half_width == 0.25);
    CHECK_EQ_INT(sh.nsegments, 3); /* two of the L, the one-point polyline */
    if (sh.nsegments == 3) {
        static const double want[12] = {0, 0, 2, 0, 2, 0, 2, 2, 10, 10, 10, 10};
        CHECK(memcmp(sh.segments, want, sizeof want) == 0);
    }
    gdr_zone_free(z);
    gdr_zone_shape(NULL, &sh);
    CHECK(sh.nsegments == 0 && sh.segments == NULL && sh.half_width == 0);
}

static void test_errors(void)
{
    struct gdr_zone *z = (struct gdr_zone *)&z;
    struct gdr_error err;
    CHECK_EQ_INT(gdr_zone_read("", &z, &err), GDR_ERR_USAGE);
    CHECK(z == NULL);
    CHECK_EQ_INT(gdr_zone_read(path("none.zone"), &z, &err), GDR_ERR_IO);
    static const char big[] = "P5 70000 70000 255\n";
    write_file("big.pgm", big, sizeof big - 1);
    char spec[300];
    snprintf(spec, sizeof spec, "%s@0,0,1,1", path("big.pgm"));
    CHECK_EQ_INT(gdr_zone_read(spec, &z, &err), GDR_ERR_INPUT);
    CHECK(strstr(err.message, "more than gdr accepts") != NULL);
    gdr_zone_free(NULL);
}

/* The zone of spec and its strategy in *s; NULL (a failed check) if either
 * does not come. */
static struct gdr_zone *zone_with_strategy(const char *spec, struct gdr_strategy *s)
{
    struct gdr_zone *z = NULL;
    struct gdr_error err;
    CHECK_EQ_INT(gdr_zone_read(spec, &z, &err), GDR_OK);
    if (!z)
        return NULL;
    CHECK_EQ_INT(zone_strategy(z, s), 0);
    return z;
}

/* The strategy: a zone beside the circumcentre, within the disk, is chosen;
 * a zone out of reach gives the circumcentre. */
static void test_strategy(void)
{
    static const char text[] = "zone 0.01\n2\n0.3 -5\n0.3 5\n";
    write_file("s.zone", text, sizeof text - 1);
    struct gdr_strategy s;
    struct gdr_zone *z = zone_with_strategy(path("s.zone"), &s);
    if (!z)
        return;
    CHECK_EQ_INT(zone_strategy(NULL, &s), -1);
    struct gdr_bad_triangle t;
    memset(&t, 0, sizeof t);
    t.centre[0] = 0, t.centre[1] = 0, t.radius = 1, t.region_radius = 0.5;
    t.offcentre[0] = -0.2, t.offcentre[1] = 0, t.in_theory = 1, t.min_angle = 10;
    double p[2];
    CHECK_EQ_INT(s.triangle(s.user, &t, NULL, p), 0);
    CHECK(gdr_zone_distance(z, p[0], p[1]) == 0);
    CHECK(p[0] == 0.3);                                  /* on the centre line */
    CHECK(p[0] * p[0] + p[1] * p[1] <= 0.25);
    t.region_radius = 0.1;                               /* out of reach */
    CHECK_EQ_INT(s.triangle(s.user, &t, NULL, p), 0);
    CHECK(p[0] == 0 && p[1] == 0);
    struct gdr_bad_segment g = {{0, 0}, {1, 0}, 0.25, 0};
    double tau = -1;
    CHECK_EQ_INT(s.segment(s.user, &g, NULL, &tau), 0);
    CHECK(fabs(tau - 0.3) <= 1e-12);                     /* on the line, not the midpoint */
    gdr_zone_free(z);
}

/* A vertex of the centre line inside the disk is preferred (it is on the
 * line exactly); a line through the zone but not the disk: an in-zone point. */
static void test_strategy_vertex(void)
{
    static const char text[] = "zone 0.2\n3\n0.3 -5\n0.3 0.2\n0.3 5\n";
    write_file("v.zone", text, sizeof text - 1);
    struct gdr_strategy s;
    struct gdr_zone *z = zone_with_strategy(path("v.zone"), &s);
    if (!z)
        return;
    struct gdr_bad_triangle t;
    memset(&t, 0, sizeof t);
    t.radius = 1, t.region_radius = 0.5, t.in_theory = 1, t.min_angle = 10;
    t.offcentre[0] = -0.2;
    double p[2];
    CHECK_EQ_INT(s.triangle(s.user, &t, NULL, p), 0);
    CHECK(p[0] == 0.3 && p[1] == 0.2);
    t.region_radius = 0.2;                               /* the zone reaches, the line not */
    CHECK_EQ_INT(s.triangle(s.user, &t, NULL, p), 0);
    CHECK(gdr_zone_distance(z, p[0], p[1]) == 0);
    CHECK(p[0] * p[0] + p[1] * p[1] <= 0.04);
    gdr_zone_free(z);
}

/* An image's ridge to a fraction of a pixel: a 16-bit valley, quadratic
 * across, its floor at x = 10.3 (pixels one unit wide). */
static void test_image_ridge(void)
{
    enum { W = 32, H = 8 };
    static unsigned char pgm[64 + 2 * W * H];
    int n = snprintf((char *)pgm, 64, "P5\n%d %d\n65535\n", W, H);
    for (int j = 0; j < H; j++)
        for (int i = 0; i < W; i++) {
            double x = i + 0.5 - 10.3, v = 1000 + 1000 * x * x;
            unsigned u = v > 65535 ? 65535 : (unsigned)(v + 0.5);
            pgm[n + 2 * (j * W + i)] = (unsigned char)(u >> 8);
            pgm[n + 2 * (j * W + i) + 1] = (unsigned char)(u & 255);
        }
    write_file("r.pgm", pgm, (size_t)n + 2 * W * H);
    char spec[300];
    snprintf(spec, sizeof spec, "%s@0,0,%d,%d", path("r.pgm"), W, H);
    struct gdr_strategy s;
    struct gdr_zone *z = zone_with_strategy(spec, &s);
    if (!z)
        return;
    struct gdr_bad_triangle t;
    memset(&t, 0, sizeof t);
    t.centre[0] = 10, t.centre[1] = 4, t.radius = 2, t.region_radius = 1;
    t.offcentre[0] = 9.5, t.offcentre[1] = 4, t.in_theory = 1, t.min_angle = 10;
    double p[2];
    CHECK_EQ_INT(s.triangle(s.user, &t, NULL, p), 0);
    CHECK(fabs(p[0] - 10.3) < 0.01);
    CHECK((p[0] - 10) * (p[0] - 10) + (p[1] - 4) * (p[1] - 4) <= 1);
    /* a picture gets the image as read and the ridge: one point a row (the
     * valley's floor), joined row to row into one chain by the links */
    struct gdr_zone_shape sh;
    gdr_zone_shape(z, &sh);
    CHECK(sh.width == W && sh.height == H && sh.pixels != NULL);
    CHECK(sh.threshold == 0.5 * 65535);
    CHECK(sh.rect[0] == 0 && sh.rect[1] == 0 && sh.rect[2] == W && sh.rect[3] == H);
    const unsigned char *at = pgm + n + 2 * (3 * W + 10); /* row 3, column 10 */
    if (sh.pixels)
        CHECK(sh.pixels[3 * W + 10] == (at[0] << 8 | at[1]));
    CHECK_EQ_INT(sh.nsegments, H - 2); /* rows 1 .. H-2 have both neighbours */
    CHECK_EQ_INT(sh.nlinks, sh.nsegments - 1);
    for (long k = 0; k < sh.nsegments; k++) {
        const double *q = sh.segments + 4 * k;
        CHECK(q[0] == q[2] && q[1] == q[3] && fabs(q[0] - 10.3) < 0.05);
    }
    for (long k = 0; k < sh.nlinks; k++) {
        const double *l = sh.links + 4 * k;
        int ends = 0;
        for (long m = 0; m < sh.nsegments; m++) {
            const double *q = sh.segments + 4 * m;
            ends += (q[0] == l[0] && q[1] == l[1]) + (q[0] == l[2] && q[1] == l[3]);
        }
        CHECK_EQ_INT(ends, 2);                 /* both ends are ridge points */
        CHECK(near(fabs(l[3] - l[1]), 1));     /* of adjacent rows */
    }
    gdr_zone_free(z);
}

int main(void)
{
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 1;
    }
    RUN(test_image_distance);
    RUN(test_line_distance);
    RUN(test_errors);
    RUN(test_strategy);
    RUN(test_strategy_vertex);
    RUN(test_image_ridge);
    const char *names[] = {"a.pgm", "l.zone", "big.pgm", "s.zone", "v.zone", "r.pgm"};
    for (size_t k = 0; k < sizeof names / sizeof names[0]; k++)
        remove(path(names[k]));
    rmdir(dir);
    return check_report("zone");
}
