/*
 * test_options.c - the switch parser, the conflict check and the usage text,
 * and the option checks gdr_triangulate() makes before any work (the
 * strategies -Mz/-Mg it does not have, the -d conditions of the paper), and
 * the version the header and the library give.
 *
 * Status: every switch parses except -u (library only).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "gdr.h"
#include "strategy_list.h"

/* Parse `s` into fresh options; returns the status. */
static enum gdr_status parse(const char *s, struct gdr_options *o, struct gdr_error *e)
{
    gdr_options_init(o);
    memset(e, 0, sizeof *e);
    return gdr_options_parse(o, s, e);
}

static int has(const char *haystack, const char *needle)
{
    return strstr(haystack, needle) != NULL;
}

static void test_defaults(void)
{
    struct gdr_options o;
    gdr_options_init(&o);
    CHECK(o.min_angle == 20.0);
    CHECK_EQ_INT(o.max_steiner, -1);
    CHECK_EQ_INT(o.order, 1);
    CHECK_EQ_INT(o.strategy, 'o');
    CHECK_EQ_INT(o.seed, 1);
    CHECK(o.delta2 == 0.0 && o.delta1 == 0.0);
    CHECK_EQ_INT(o.deltas_given, 0);
    CHECK(o.message == NULL);
    CHECK(o.max_area <= 0.0);
}

static void test_implemented_letters(void)
{
    struct gdr_options o;
    struct gdr_error e;
    CHECK_EQ_INT(parse("-zengcjBNEIQCh", &o, &e), GDR_OK);
    CHECK(o.zero_based && o.edges && o.neighbors && o.off_file && o.convex_hull);
    CHECK(o.jettison && o.no_markers && o.no_node_output && o.no_ele_output);
    CHECK(o.no_iteration_number && o.quiet && o.check && o.help);
    /* without the leading '-' too, and in several calls */
    CHECK_EQ_INT(parse("V", &o, &e), GDR_OK);
    CHECK_EQ_INT(o.verbose, 1);
    CHECK_EQ_INT(gdr_options_parse(&o, "-VV", &e), GDR_OK);
    CHECK_EQ_INT(o.verbose, 3);
    CHECK_EQ_INT(gdr_options_parse(&o, "-e", &e), GDR_OK);
    CHECK(o.edges && o.verbose == 3);
    CHECK_EQ_INT(parse("", &o, &e), GDR_OK);
    CHECK_EQ_INT(parse("-", &o, &e), GDR_OK);
}

/* The switches of PSLGs and refinement parse and set their fields. */
static void test_refinement_letters(void)
{
    struct gdr_options o;
    struct gdr_error e;
    CHECK_EQ_INT(parse("-prqaADYSPO", &o, &e), GDR_OK);
    CHECK(o.poly && o.refine && o.quality && o.area_limit);
    CHECK(o.regional_attributes && o.conforming_delaunay && o.no_poly_output);
    CHECK(o.ignore_holes);
    CHECK_EQ_INT(o.no_steiner_boundary, 1);
    CHECK_EQ_INT(o.max_steiner, 0); /* the bare -S */
    CHECK(o.min_angle == 20.0 && o.max_area <= 0.0);
    CHECK_EQ_INT(parse("-pq33.5a0.25S1000Dd0.5,0.75Mr42", &o, &e), GDR_OK);
    CHECK(o.poly && o.quality && o.min_angle == 33.5 && o.max_area == 0.25);
    CHECK(o.conforming_delaunay && o.max_steiner == 1000);
    CHECK(o.deltas_given && o.delta2 == 0.5 && o.delta1 == 0.75);
    CHECK(o.strategy == 'r' && o.seed == 42);
    CHECK_EQ_INT(e.status, GDR_OK);
    /* -Y counts up to 2, and more Ys stay at 2 */
    CHECK_EQ_INT(parse("-YYY", &o, &e), GDR_OK);
    CHECK_EQ_INT(o.no_steiner_boundary, 2);
    CHECK_EQ_INT(parse("-Y", &o, &e), GDR_OK);
    CHECK_EQ_INT(gdr_options_parse(&o, "-Y", &e), GDR_OK);
    CHECK_EQ_INT(o.no_steiner_boundary, 2);
    /* the last number given wins, in later arguments too */
    CHECK_EQ_INT(parse("-q25", &o, &e), GDR_OK);
    CHECK_EQ_INT(gdr_options_parse(&o, "-q30", &e), GDR_OK);
    CHECK(o.min_angle == 30.0);
    CHECK_EQ_INT(parse("-q59.99", &o, &e), GDR_OK);
    CHECK(o.min_angle == 59.99);
}

static void test_no_effect_letters(void)
{
    struct gdr_options o;
    struct gdr_error e;
    CHECK_EQ_INT(parse("-XiFl", &o, &e), GDR_OK);
    CHECK(o.no_exact && o.incremental && o.sweepline && o.no_alternating_cuts);
}

/* The notes of -X -i -F -l: sent by gdr_options_check, once each, not with -Q. */
struct notes {
    int count;
    char last[256];
    int saw_x, saw_i;
};
static void note(void *ctx, const char *msg)
{
    struct notes *n = ctx;
    n->count++;
    strncpy(n->last, msg, sizeof n->last - 1);
    if (strcmp(msg, "switch -X has no effect: gdr always uses exact arithmetic") == 0)
        n->saw_x = 1;
    if (strcmp(msg, "switch -i has no effect: gdr has one construction algorithm") == 0)
        n->saw_i = 1;
}

static void test_notes(void)
{
    struct gdr_options o;
    struct gdr_error e;
    struct notes n = {0, "", 0, 0};

    gdr_options_init(&o);
    o.message = note;
    o.message_context = &n;
    CHECK_EQ_INT(gdr_options_parse(&o, "-XX", &e), GDR_OK);
    CHECK_EQ_INT(gdr_options_parse(&o, "-i", &e), GDR_OK);
    CHECK_EQ_INT(n.count, 0); /* nothing until the check */
    CHECK_EQ_INT(gdr_options_check(&o, &e), GDR_OK);
    CHECK_EQ_INT(n.count, 2);
    CHECK(n.saw_x && n.saw_i);

    memset(&n, 0, sizeof n);
    gdr_options_init(&o);
    o.message = note;
    o.message_context = &n;
    CHECK_EQ_INT(gdr_options_parse(&o, "-F", &e), GDR_OK);
    CHECK_EQ_INT(gdr_options_parse(&o, "-l", &e), GDR_OK);
    CHECK_EQ_INT(gdr_options_check(&o, &e), GDR_OK);
    CHECK_EQ_INT(n.count, 2);
    CHECK(has(n.last, "switch -l has no effect: gdr has one construction algorithm"));

    /* -Q after -X still silences it */
    memset(&n, 0, sizeof n);
    gdr_options_init(&o);
    o.message = note;
    o.message_context = &n;
    CHECK_EQ_INT(gdr_options_parse(&o, "-X", &e), GDR_OK);
    CHECK_EQ_INT(gdr_options_parse(&o, "-Q", &e), GDR_OK);
    CHECK_EQ_INT(gdr_options_check(&o, &e), GDR_OK);
    CHECK_EQ_INT(n.count, 0);

    /* no callback: no crash */
    gdr_options_init(&o);
    CHECK_EQ_INT(gdr_options_parse(&o, "-X", &e), GDR_OK);
    CHECK_EQ_INT(gdr_options_check(&o, &e), GDR_OK);
}

static void test_grouped_fields_are_set(void)
{
    struct gdr_options o;
    struct gdr_error e;
    CHECK_EQ_INT(parse("-pq30a0.01vo2s", &o, &e), GDR_OK);
    CHECK(o.poly && o.quality && o.area_limit && o.voronoi && o.split_segments);
    CHECK_EQ_INT(o.order, 2);
    CHECK(o.min_angle == 30.0);
    CHECK(o.max_area == 0.01);
    /* a usage error anywhere in the string is the result */
    CHECK_EQ_INT(parse("-sx", &o, &e), GDR_ERR_USAGE);
    CHECK(strcmp(e.message, "unknown switch -x") == 0);
    CHECK_EQ_INT(parse("-psq75", &o, &e), GDR_ERR_USAGE);
    CHECK(has(e.message, "switch -q"));
    /* malformed numbers are usage errors */
    CHECK_EQ_INT(parse("-q75", &o, &e), GDR_ERR_USAGE);
    CHECK(has(e.message, "switch -q"));
    CHECK_EQ_INT(parse("-a1e999", &o, &e), GDR_ERR_USAGE);
    CHECK(has(e.message, "switch -a") && has(e.message, "out of range"));
}

static void test_numbers(void)
{
    struct gdr_options o;
    struct gdr_error e;

    parse("-q30a0.01", &o, &e);
    CHECK(o.min_angle == 30.0 && o.max_area == 0.01);
    parse("-a1e-5", &o, &e);
    CHECK(o.max_area == 1e-5 && !o.edges);
    /* 'e' without a digit after it is the edge switch */
    parse("-a1e", &o, &e);
    CHECK(o.max_area == 1.0 && o.edges);
    parse("-a1en", &o, &e);
    CHECK(o.max_area == 1.0 && o.edges && o.neighbors);
    parse("-a2e+1", &o, &e);
    CHECK(o.max_area == 20.0 && !o.edges);
    parse("-a2E3", &o, &e);
    CHECK(o.max_area == 2000.0);
    parse("-a2.5E+3", &o, &e);
    CHECK(o.max_area == 2500.0);
    parse("-a.5", &o, &e);
    CHECK(o.max_area == 0.5);
    parse("-q30.", &o, &e);
    CHECK(o.min_angle == 30.0);
    parse("-q+25.5", &o, &e);
    CHECK(o.min_angle == 25.5);
    parse("-q0", &o, &e);
    CHECK(o.quality && o.min_angle == 0.0);
    parse("-q", &o, &e);
    CHECK(o.quality && o.min_angle == 20.0);
    parse("-a", &o, &e);
    CHECK(o.area_limit && o.max_area <= 0.0 && o.area_from_input);
    parse("-a0.5", &o, &e);
    CHECK(o.area_limit && o.max_area == 0.5 && !o.area_from_input);
    parse("-a0.5a", &o, &e); /* a bare -a keeps the global bound; both apply */
    CHECK(o.max_area == 0.5 && o.area_from_input);
    parse("-qa", &o, &e);
    CHECK(o.quality && o.area_limit && o.min_angle == 20.0);
    /* "e-" with no digit: e is a switch, then '-' is unknown */
    CHECK_EQ_INT(parse("-a1e-", &o, &e), GDR_ERR_USAGE);
    CHECK(strcmp(e.message, "unknown switch --") == 0);
    /* greedy: "30.5.5" is 30.5 then '.' */
    CHECK_EQ_INT(parse("-q30.5.5", &o, &e), GDR_ERR_USAGE);
    CHECK(strcmp(e.message, "unknown switch -.") == 0);
}

static void test_bad_numbers(void)
{
    struct gdr_options o;
    struct gdr_error e;
    static const char *bad[][2] = {
        {"-q60", "switch -q"},  {"-q-1", "switch -q"},   {"-q90", "switch -q"},
        {"-a0", "switch -a"},   {"-a-1", "switch -a"},   {"-a1e400", "switch -a"},
        {"-q1e999", "switch -q"}, {"-a0x10", "switch -a"}, {"-S-1", "switch -S"},
        {"-S2.5", "switch -S"}, {"-S1e300", "switch -S"}, {"-o", "switch -o"},
        {"-o3", "switch -o"},   {"-o22", "switch -o"},   {"-d", "switch -d"},
        {"-d0.5,", "switch -d"}, {"-d-1", "switch -d"},   {"-M", "switch -M"},
        {"-Mx", "switch -M"},   {"-Mc5", "switch -Mc"},
        {"-Mr99999999999999999999999", "switch -Mr"},
        {"-a1234567890123456789012345678901234567890123456789012345678901234567890",
         "switch -a"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        CHECK_EQ_INT(parse(bad[i][0], &o, &e), GDR_ERR_USAGE);
        CHECK(has(e.message, bad[i][1]));
        if (!has(e.message, bad[i][1]))
            fprintf(stderr, "    %s: got \"%s\"\n", bad[i][0], e.message);
    }
    /* inf and nan are not numbers: the letters read as switches */
    CHECK_EQ_INT(parse("-ainf", &o, &e), GDR_ERR_USAGE);
    CHECK(strcmp(e.message, "unknown switch -f") == 0);
    CHECK_EQ_INT(parse("-a0x1p3", &o, &e), GDR_ERR_USAGE);
    CHECK(has(e.message, "hexadecimal"));
    CHECK_EQ_INT(parse("-a+0x1", &o, &e), GDR_ERR_USAGE);
    CHECK(has(e.message, "hexadecimal"));
    /* only a lone 0 before the x looks like hex: 30x is 30, then -x */
    CHECK_EQ_INT(parse("-q30x", &o, &e), GDR_ERR_USAGE);
    CHECK(strcmp(e.message, "unknown switch -x") == 0);
    CHECK_EQ_INT(parse("-a10x", &o, &e), GDR_ERR_USAGE);
    CHECK(strcmp(e.message, "unknown switch -x") == 0);
    /* 0 then X is -q0 and the (accepted) switch -X */
    CHECK_EQ_INT(parse("-q0X", &o, &e), GDR_OK);
    CHECK(o.no_exact && o.quality && o.min_angle == 0.0);
    /* the exact messages of the ranges */
    CHECK_EQ_INT(parse("-q60", &o, &e), GDR_ERR_USAGE);
    CHECK(strcmp(e.message, "switch -q: the minimum angle must be at least 0 and less "
                            "than 60 degrees, not 60") == 0);
    CHECK_EQ_INT(parse("-a0", &o, &e), GDR_ERR_USAGE);
    CHECK(strcmp(e.message, "switch -a: the maximum area must be positive, not 0") == 0);
    CHECK_EQ_INT(parse("-S-1", &o, &e), GDR_ERR_USAGE);
    CHECK(strcmp(e.message, "switch -S: the Steiner point count must not be negative") == 0);
    CHECK_EQ_INT(parse("-S2.5", &o, &e), GDR_ERR_USAGE);
    CHECK(strcmp(e.message, "switch -S needs a whole number of Steiner points, not 2.5") == 0);
    CHECK_EQ_INT(parse("-d-0.5", &o, &e), GDR_ERR_USAGE);
    CHECK(strcmp(e.message, "switch -d: the deltas must not be negative") == 0);
    CHECK_EQ_INT(parse("-d", &o, &e), GDR_ERR_USAGE);
    CHECK(strcmp(e.message, "switch -d needs a number: -d<delta2>[,<delta1>]") == 0);
    CHECK_EQ_INT(parse("-d0.9,", &o, &e), GDR_ERR_USAGE);
    CHECK(strcmp(e.message, "switch -d needs a number after the comma: "
                            "-d<delta2>,<delta1>") == 0);
    CHECK_EQ_INT(parse("-M", &o, &e), GDR_ERR_USAGE);
    CHECK(strcmp(e.message, "switch -M needs a strategy letter: c, o, r, z or g") == 0);
    CHECK_EQ_INT(parse("-Mx", &o, &e), GDR_ERR_USAGE);
    CHECK(strcmp(e.message, "switch -M: unknown strategy 'x' (use c, o, r, z or g)") == 0);
    CHECK_EQ_INT(parse("-Mo5", &o, &e), GDR_ERR_USAGE);
    CHECK(strcmp(e.message, "switch -Mo takes no number (only -Mr takes a seed)") == 0);
}

static void test_gdr_switches(void)
{
    struct gdr_options o;
    struct gdr_error e;
    CHECK_EQ_INT(parse("-d0.25,0.125", &o, &e), GDR_OK);
    CHECK(o.deltas_given && o.delta2 == 0.25 && o.delta1 == 0.125);
    CHECK_EQ_INT(parse("-d0.5", &o, &e), GDR_OK);
    CHECK(o.deltas_given && o.delta2 == 0.5 && o.delta1 == 0.0);
    CHECK_EQ_INT(parse("-d0.5e", &o, &e), GDR_OK);
    CHECK(o.delta2 == 0.5 && o.edges);
    /* the parser takes any deltas >= 0; the ranges depend on -q and are
     * checked by gdr_triangulate (test_library_checks) */
    CHECK_EQ_INT(parse("-d1.5,7", &o, &e), GDR_OK);
    CHECK(o.delta2 == 1.5 && o.delta1 == 7.0);
    CHECK_EQ_INT(parse("-d0", &o, &e), GDR_OK);
    CHECK(o.deltas_given && o.delta2 == 0.0);
    /* every strategy letter of the registry parses (@ takes a file: below) */
    char letters[16];
    int nletters = strategy_letters(letters);
    CHECK_EQ_INT(nletters, 5);
    for (int i = 0; i < nletters; i++) {
        char s[8] = "-M?";
        s[2] = letters[i];
        CHECK_EQ_INT(parse(s, &o, &e), GDR_OK);
        CHECK_EQ_INT(o.strategy, letters[i]);
        CHECK_EQ_INT(o.seed, 1);
    }
    CHECK_EQ_INT(parse("-Mr12345e", &o, &e), GDR_OK);
    CHECK(o.strategy == 'r' && o.seed == 12345 && o.edges);
    CHECK_EQ_INT(parse("-Mr", &o, &e), GDR_OK);
    CHECK(o.strategy == 'r' && o.seed == 1);
    CHECK_EQ_INT(parse("-Mr0", &o, &e), GDR_OK);
    CHECK(o.strategy == 'r' && o.seed == 0);
    CHECK_EQ_INT(parse("-Mr7Mc", &o, &e), GDR_OK); /* the last letter wins */
    CHECK(o.strategy == 'c' && o.seed == 7);
    CHECK_EQ_INT(parse("-S", &o, &e), GDR_OK);
    CHECK_EQ_INT(o.max_steiner, 0);
    CHECK_EQ_INT(parse("-S1e3", &o, &e), GDR_OK);
    CHECK_EQ_INT(o.max_steiner, 1000);
    CHECK_EQ_INT(parse("-S0", &o, &e), GDR_OK);
    CHECK_EQ_INT(o.max_steiner, 0);
    CHECK_EQ_INT(parse("-o2", &o, &e), GDR_OK);
    CHECK_EQ_INT(o.order, 2);
    CHECK_EQ_INT(parse("-v", &o, &e), GDR_OK);
    CHECK_EQ_INT(o.voronoi, 1);
    CHECK_EQ_INT(parse("-YY", &o, &e), GDR_OK);
    CHECK_EQ_INT(o.no_steiner_boundary, 2);
    CHECK_EQ_INT(parse("-Y", &o, &e), GDR_OK);
    CHECK_EQ_INT(o.no_steiner_boundary, 1);
}

/* gdr_triangulate on a unit square with the given switches; the status. */
static enum gdr_status triangulate(const char *switches, struct gdr_mesh *mesh,
                                   struct gdr_error *e)
{
    static double xy[] = {0, 0, 1, 0, 1, 1, 0, 1};
    struct gdr_input in;
    struct gdr_options o;
    memset(&in, 0, sizeof in);
    in.npoints = 4;
    in.points = xy;
    gdr_options_init(&o);
    memset(mesh, 0, sizeof *mesh);
    enum gdr_status st = gdr_options_parse(&o, switches, e);
    if (st != GDR_OK)
        return st;
    return gdr_triangulate(&o, &in, mesh, e);
}

/* What the parser accepts but the library refuses before any work: the
 * strategies that lack their input and deltas outside (3.1) and (3.2). */
static void test_library_checks(void)
{
    struct gdr_mesh m;
    struct gdr_error e;
    /* -Mz without a zone (options.zone, --zone) */
    CHECK_EQ_INT(triangulate("-qMz", &m, &e), GDR_ERR_USAGE);
    CHECK(strstr(e.message, "-Mz needs a boundary zone") != NULL);
    CHECK_EQ_INT(m.ntriangles, 0);
    /* -M@ without a loaded plug-in (gdr_strategy_load) */
    CHECK_EQ_INT(triangulate("-qM@./p.so", &m, &e), GDR_ERR_USAGE);
    gdr_mesh_free(&m);

    /* the strategies it has mesh the square; the defaults are recorded */
    static const char *fine[] = {"-v", "-o2", "-q", "-qMc", "-qMo", "-qMr", "-qMr7", "-q30", "-qD",
                                 "-qY", "-qYY", "-qS0", "-a0.1", "-Da0.1", "-s", "-qs"};
    for (size_t i = 0; i < sizeof fine / sizeof fine[0]; i++) {
        CHECK_EQ_INT(triangulate(fine[i], &m, &e), GDR_OK);
        CHECK(m.ntriangles >= 2);
        gdr_mesh_free(&m);
    }
    /* -q20, rho = 1/(2 sin 20): delta2 halfway between (3.1)'s bound sqrt2/rho
     * and the off-centre's limit 2/(1 + sqrt(1 + (tan 10 / 0.95)^2)) (the
     * manual's SELECTION REGIONS), delta1 = sqrt(sqrt2/(rho delta2)) */
    CHECK_EQ_INT(triangulate("-q", &m, &e), GDR_OK);
    double th = 20 * (3.14159265358979323846 / 180), rho = 1 / (2 * sin(th));
    double lo = sqrt(2.0) / rho, tq = tan(th / 2) / 0.95;
    double d2 = 0.5 * (lo + 2 / (1 + sqrt(1 + tq * tq))), d1 = sqrt(lo / d2);
    CHECK(fabs(m.stats.delta2 - d2) < 1e-12 && fabs(m.stats.delta1 - d1) < 1e-12);
    CHECK(m.stats.region == GDR_REGION_EXTENDED);
    CHECK(m.stats.theory == 1 && m.stats.strategy == 'o');
    gdr_mesh_free(&m);
    /* above 20.70 degrees: no proof, both 1 */
    CHECK_EQ_INT(triangulate("-q30", &m, &e), GDR_OK);
    CHECK(m.stats.theory == 0 && m.stats.delta2 == 1.0 && m.stats.delta1 == 1.0);
    gdr_mesh_free(&m);
    CHECK_EQ_INT(triangulate("-q30d0.5", &m, &e), GDR_OK); /* used as given */
    CHECK(m.stats.delta2 == 0.5 && m.stats.delta1 == 1.0);
    gdr_mesh_free(&m);
    /* a given delta2 alone: delta1 is the least (3.2) allows */
    CHECK_EQ_INT(triangulate("-qd1", &m, &e), GDR_OK);
    CHECK(m.stats.delta2 == 1.0 && fabs(m.stats.delta1 - sqrt(2.0) / rho) < 1e-12);
    gdr_mesh_free(&m);
    CHECK_EQ_INT(triangulate("-qd0.98,0.99", &m, &e), GDR_OK);
    CHECK(m.stats.delta2 == 0.98 && m.stats.delta1 == 0.99);
    gdr_mesh_free(&m);
    CHECK_EQ_INT(triangulate("-q10d0.5", &m, &e), GDR_OK); /* sqrt2/rho = 0.49 */
    gdr_mesh_free(&m);

    /* outside (3.1) and (3.2): usage errors that give the interval */
    CHECK_EQ_INT(triangulate("-qd0.5", &m, &e), GDR_ERR_USAGE);
    CHECK(strcmp(e.message, "-d0.5: for -q20 the selection circle parameter delta2 must "
                            "lie in [0.967379, 1] (condition 3.1: sqrt(2)/rho <= delta2 "
                            "<= 1, rho = 1/(2 sin 20) = 1.4619)") == 0);
    CHECK_EQ_INT(m.ntriangles, 0);
    CHECK_EQ_INT(triangulate("-qd1.5", &m, &e), GDR_ERR_USAGE);
    CHECK(has(e.message, "condition 3.1"));
    CHECK_EQ_INT(triangulate("-qd0.98,0.5", &m, &e), GDR_ERR_USAGE);
    CHECK(strcmp(e.message, "-d0.98,0.5: for -q20 and delta2 = 0.98 the selection "
                            "interval parameter delta1 must lie in [0.987121, 1] "
                            "(condition 3.2: sqrt(2)/(rho delta2) <= delta1 <= 1)") == 0);
    CHECK_EQ_INT(triangulate("-qd1,1.5", &m, &e), GDR_ERR_USAGE);
    CHECK(has(e.message, "condition 3.2"));
    CHECK_EQ_INT(triangulate("-q10d0.5,0.5", &m, &e), GDR_ERR_USAGE);
    CHECK(has(e.message, "[0.982302, 1]"));
    gdr_mesh_free(&m);
}

static void test_unknown_and_library(void)
{
    struct gdr_options o;
    struct gdr_error e;
    CHECK_EQ_INT(parse("-x", &o, &e), GDR_ERR_USAGE);
    CHECK(strcmp(e.message, "unknown switch -x") == 0);
    CHECK_EQ_INT(parse("-eW", &o, &e), GDR_ERR_USAGE);
    CHECK(strcmp(e.message, "unknown switch -W") == 0);
    CHECK_EQ_INT(parse("-e\x01", &o, &e), GDR_ERR_USAGE);
    CHECK(has(e.message, "0x01"));
    CHECK_EQ_INT(parse("--help", &o, &e), GDR_ERR_USAGE);
    CHECK(has(e.message, "--help"));
    CHECK_EQ_INT(parse("-u", &o, &e), GDR_ERR_USAGE);
    CHECK(strcmp(e.message, "switch -u is only available through the library API "
                            "(struct gdr_options.user_test)") == 0);
}

static void test_conflicts(void)
{
    struct gdr_options o;
    struct gdr_error e;
    /* within one string, or with -I already parsed, parse itself reports it */
    CHECK_EQ_INT(parse("-rI", &o, &e), GDR_ERR_USAGE);
    CHECK(has(e.message, "-r and -I conflict: "));
    CHECK_EQ_INT(gdr_options_check(&o, &e), GDR_ERR_USAGE);
    parse("-I", &o, &e);
    CHECK_EQ_INT(gdr_options_parse(&o, "-r", &e), GDR_ERR_USAGE);
    CHECK(has(e.message, "-r and -I conflict: "));
    /* -r first, -I in a later argument: that parse reports it, and so does
     * the final check */
    CHECK_EQ_INT(parse("-r", &o, &e), GDR_OK);
    CHECK_EQ_INT(gdr_options_parse(&o, "-I", &e), GDR_ERR_USAGE);
    CHECK_EQ_INT(gdr_options_check(&o, &e), GDR_ERR_USAGE);
    CHECK(has(e.message, "-r and -I conflict: "));
    parse("-I", &o, &e);
    CHECK_EQ_INT(gdr_options_check(&o, &e), GDR_OK);
}

/* The usage text and the parser come from one table: every switch line's
 * letter parses and every letter that parses has a line. */
static void test_usage_matches_parser(void)
{
    const char *u = gdr_usage();
    int lines = 0;
    CHECK(has(u, "gdr [-switches] input_file"));
    CHECK(has(u, "man gdr"));
    for (int c = 0x21; c < 0x7f; c++) {
        char line_start[8], sw[16];
        const char *line;
        struct gdr_options o;
        struct gdr_error e;
        enum gdr_status st;
        if (c == '-')
            continue;
        snprintf(line_start, sizeof line_start, "\n  -%c", c);
        line = strstr(u, line_start);
        /* the argument each switch needs to parse at all */
        snprintf(sw, sizeof sw, "-%c%s", c,
                 c == 'o' ? "2" : c == 'd' ? "0.5" : c == 'M' ? "o" : "");
        st = parse(sw, &o, &e);
        if (line == NULL) {
            CHECK_EQ_INT(st, GDR_ERR_USAGE);
            CHECK(has(e.message, "unknown switch"));
            continue;
        }
        lines++;
        {
            const char *end = strchr(line + 1, '\n');
            int len = end ? (int)(end - line - 1) : (int)strlen(line + 1);
            char text[160];
            snprintf(text, sizeof text, "%.*s", len, line + 1);
            CHECK_EQ_INT(st, c == 'u' ? GDR_ERR_USAGE : GDR_OK);
            if (st != (c == 'u' ? GDR_ERR_USAGE : GDR_OK))
                fprintf(stderr, "    usage line \"%s\" vs status %d\n", text, st);
            /* the docs start in one column and the lines fit 80 columns */
            CHECK(text[16] != ' ' && text[15] == ' ');
            CHECK(len < 80);
        }
    }
    CHECK_EQ_INT(lines, 34); /* Triangle 1.6's 32 switches, plus -d and -M */
}

/* GDR_VERSION_NUMBER is GDR_VERSION as a number (nothing else ties the
 * two), and the library linked is the header's. */
static void test_version(void)
{
    int major = -1, minor = -1, patch = -1;
    CHECK(sscanf(GDR_VERSION, "%d.%d.%d", &major, &minor, &patch) == 3);
    CHECK_EQ_INT(GDR_VERSION_NUMBER, major * 10000 + minor * 100 + patch);
    CHECK(strcmp(gdr_version(), GDR_VERSION) == 0);
}

int main(void)
{
    RUN(test_defaults);
    RUN(test_implemented_letters);
    RUN(test_refinement_letters);
    RUN(test_no_effect_letters);
    RUN(test_notes);
    RUN(test_grouped_fields_are_set);
    RUN(test_numbers);
    RUN(test_bad_numbers);
    RUN(test_gdr_switches);
    RUN(test_library_checks);
    RUN(test_unknown_and_library);
    RUN(test_conflicts);
    RUN(test_usage_matches_parser);
    RUN(test_version);
    return check_report("options");
}
