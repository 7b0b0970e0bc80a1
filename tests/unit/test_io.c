/*
 * test_io.c - the .node reader, output naming, the writers and safe output.
 *
 * Files live in a fresh folder under /tmp.  Layout literals below follow the
 * files Triangle 1.6 wrote (box.1.node, box.1.ele, dots.1.v.edge in the
 * `triangle` Python package's data folder).  If the environment offers a
 * locale whose decimal point is ',' (`make unit` builds de_DE.UTF-8 with
 * localedef and sets LOCPATH), the locale test proves that reading and
 * writing ignore it; otherwise it is skipped, and under CI=true that fails.
 */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <locale.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "gdr.h"
#include "io_helpers.h"

/* Read text as file `name` in the test folder (the reader opens it). */
static enum gdr_status read_text(const char *name, const char *text, struct gdr_input *in,
                                 struct gdr_error *e)
{
    put(name, text);
    memset(e, 0, sizeof *e);
    return gdr_read_node(NULL, path(name), in, e);
}

/* --- reader: good files ------------------------------------------------ */

static void test_read_basic(void)
{
    struct gdr_input in;
    struct gdr_error e;
    CHECK_EQ_INT(read_text("a.node", "4 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n", &in, &e), GDR_OK);
    CHECK_EQ_INT(in.npoints, 4);
    CHECK_EQ_INT(in.first_index, 1);
    CHECK_EQ_INT(in.nattributes, 0);
    CHECK(in.point_markers == NULL && in.attributes == NULL);
    CHECK(in.points[0] == 0 && in.points[2] == 1 && in.points[5] == 1 && in.points[7] == 1);
    gdr_input_free(&in);
    CHECK(in.points == NULL && in.npoints == 0);
    gdr_input_free(&in); /* twice is harmless */
}

static void test_read_zero_based_comments_crlf(void)
{
    struct gdr_input in;
    struct gdr_error e;
    const char *text = "# a comment line\r\n"
                       "\r\n"
                       "  3\t2  1  1   # header comment\r\n"
                       "0  -1.5e+2  .5  7  -3\r\n"
                       "   # indented comment\r\n"
                       "1\t2.\t-0\t1e-3\t0#glued comment\r\n"
                       "2 +4 1E2 -2.5E-1 2147483647"; /* no final newline */
    CHECK_EQ_INT(read_text("b.node", text, &in, &e), GDR_OK);
    if (e.status)
        fprintf(stderr, "    %s\n", e.message);
    CHECK_EQ_INT(in.npoints, 3);
    CHECK_EQ_INT(in.first_index, 0);
    CHECK_EQ_INT(in.nattributes, 1);
    CHECK(in.points[0] == -150.0 && in.points[1] == 0.5);
    CHECK(in.points[2] == 2.0 && in.points[3] == 0.0);
    CHECK(in.points[4] == 4.0 && in.points[5] == 100.0);
    CHECK(in.attributes[0] == 7.0 && in.attributes[1] == 1e-3 && in.attributes[2] == -0.25);
    CHECK_EQ_INT(in.point_markers[0], -3);
    CHECK_EQ_INT(in.point_markers[1], 0);
    CHECK_EQ_INT(in.point_markers[2], 2147483647);
    gdr_input_free(&in);
}

static void test_read_stream_and_empty(void)
{
    struct gdr_input in;
    struct gdr_error e;
    FILE *f;
    put("c.node", "0 2 0 0\n# nothing\n");
    f = fopen(path("c.node"), "rb");
    CHECK_EQ_INT(gdr_read_node(f, "stdin-like", &in, &e), GDR_OK);
    fclose(f);
    CHECK_EQ_INT(in.npoints, 0);
    CHECK(in.points == NULL);
    gdr_input_free(&in);

    /* more than the first allocation (4096): the arrays grow */
    {
        size_t cap = 10000 * 40 + 64, len = 0;
        char *big = malloc(cap);
        len += (size_t)snprintf(big, cap, "10000 2 2 1\n");
        for (int i = 1; i <= 10000; i++)
            len += (size_t)snprintf(big + len, cap - len, "%d %d.25 %d 1 %d %d\n", i, i, -i,
                                    2 * i, i % 3);
        CHECK_EQ_INT(read_text("big.node", big, &in, &e), GDR_OK);
        CHECK_EQ_INT(in.npoints, 10000);
        CHECK(in.points[2 * 9999] == 10000.25 && in.points[2 * 9999 + 1] == -10000.0);
        CHECK(in.attributes[2 * 9999 + 1] == 20000.0);
        CHECK_EQ_INT(in.point_markers[9999], 1);
        gdr_input_free(&in);
        free(big);
    }
}

static void test_read_missing_file(void)
{
    struct gdr_input in;
    struct gdr_error e;
    CHECK_EQ_INT(gdr_read_node(NULL, path("nope.node"), &in, &e), GDR_ERR_IO);
    CHECK(has(e.message, "cannot open ") && has(e.message, "nope.node: No such file"));
    CHECK(in.points == NULL);
}

/* --- reader: malformed files ------------------------------------------- */

struct bad_case {
    const char *text;
    int line;              /* expected line in the message */
    const char *what;      /* expected words */
};

static void test_read_malformed(void)
{
    static const struct bad_case cases[] = {
        {"", 1, "no header"},
        {"# only a comment\n\n", 2, "no header"},
        {"3 2 0\n1 0 0\n2 1 0\n3 0 1\n", 1, "the header has 3 fields"},
        {"3 2 0 0 0\n1 0 0\n2 1 0\n3 0 1\n", 1, "the header has 5 fields"},
        {"3 3 0 0\n1 0 0\n2 1 0\n3 0 1\n", 1, "must be 2"},
        {"3 2 0 2\n1 0 0\n2 1 0\n3 0 1\n", 1, "must be 0 or 1"},
        {"-3 2 0 0\n", 1, "negative"},
        {"4294967299 2 0 0\n1 0 0\n", 1, "more than gdr accepts"},
        {"99999999999999999999999 2 0 0\n1 0 0\n", 1, "more than gdr accepts"},
        {"1e15 2 0 0\n1 0 0\n", 1, "not a whole number"},
        {"3.0 2 0 0\n1 0 0\n", 1, "not a whole number"},
        {"3 2 5000 0\n", 1, "more than gdr accepts"},
        {"3 2 x 0\n", 1, "not a whole number"},
        {"3 2 0 0\n1 0 0\n2 1\n3 0 1\n", 3, "vertex 2 has 2 fields; the header asks for 3"},
        {"3 2 0 0\n1 0 0\n2 1 0 5\n3 0 1\n", 3, "vertex 2 has 4 fields"},
        {"3 2 1 1\n1 0 0 1 1\n2 1 0 1\n3 0 1 1 1\n", 3,
         "asks for 5 (number, x, y, 1 attribute, boundary marker)"},
        {"3 2 0 0\n1 0 0\n2 abc 0\n3 0 1\n", 3, "x coordinate \"abc\" is not a number"},
        {"3 2 0 0\n1 0 0\n2 1 nan\n3 0 1\n", 3, "y coordinate \"nan\" is not a number"},
        {"3 2 0 0\n1 0 0\n2 1 inf\n3 0 1\n", 3, "\"inf\" is not a number"},
        {"3 2 0 0\n1 0 0\n2 1 -INFINITY\n3 0 1\n", 3, "is not a number"},
        {"3 2 0 0\n1 0 0\n2 1e999 0\n3 0 1\n", 3, "x coordinate 1e999 is out of range"},
        {"3 2 0 0\n1 0 0\n2 0x1p3 0\n3 0 1\n", 3, "\"0x1p3\" is not a number"},
        {"3 2 0 0\n1 0 0\n2 1,5 0\n3 0 1\n", 3, "not commas"},
        {"3 2 0 0\n1,0,0\n", 2, "not a whole number"},
        {"3 2 0 0\n1 0 0\n2 1. 0.\n3 0 1e\n", 4, "\"1e\" is not a number"},
        {"3 2 0 0\n1 0 0\n2 1 0\n", 3, "ends after 2 of the 3 vertices"},
        {"3 2 0 0\n1 0 0\n2 1 0\n\n# trailing\n", 5, "ends after 2 of the 3 vertices"},
        {"2 2 0 0\n1 0 0\n2 1 0\n3 0 1\n", 4, "more vertex lines than the 2"},
        {"3 2 0 0\n2 0 0\n3 1 0\n4 0 1\n", 2, "first vertex is numbered 2; it must be 0 or 1"},
        {"3 2 0 0\n1 0 0\n3 1 0\n4 0 1\n", 3, "vertex numbered 3, expected 2"},
        {"3 2 0 0\n1 0 0\n1 1 0\n2 0 1\n", 3, "vertex numbered 1, expected 2"},
        {"3 2 0 0\n0 0 0\n1.0 1 0\n2 0 1\n", 3, "vertex number \"1.0\" is not a whole number"},
        {"3 2 0 1\n1 0 0 1\n2 1 0 1.5\n3 0 1 1\n", 3, "boundary marker \"1.5\" is not a whole"},
        {"3 2 0 1\n1 0 0 1\n2 1 0 99999999999\n3 0 1 1\n", 3, "marker 99999999999 is out of"},
        {"3 2 1 0\n1 0 0 a\n", 2, "attribute 1 \"a\" is not a number"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        struct gdr_input in;
        struct gdr_error e;
        char want[64];
        snprintf(want, sizeof want, "bad.node:%d: ", cases[i].line);
        CHECK_EQ_INT(read_text("bad.node", cases[i].text, &in, &e), GDR_ERR_INPUT);
        CHECK(has(e.message, want));
        CHECK(has(e.message, cases[i].what));
        if (!has(e.message, want) || !has(e.message, cases[i].what))
            fprintf(stderr, "    case %zu: got \"%s\"\n", i, e.message);
        CHECK(in.points == NULL && in.npoints == 0 && in.point_markers == NULL);
    }
}

static void test_read_binary_and_long(void)
{
    struct gdr_input in;
    struct gdr_error e;
    static const char nul[] = "3 2 0 0\n1 0 0\n2 1\0 0\n3 0 1\n";
    char *line;

    put_bytes("nul.node", nul, sizeof nul - 1);
    CHECK_EQ_INT(gdr_read_node(NULL, path("nul.node"), &in, &e), GDR_ERR_INPUT);
    CHECK(has(e.message, "nul.node:3: NUL byte"));

    /* a token longer than 256 characters */
    line = malloc(70000 + 64);
    strcpy(line, "3 2 0 0\n1 0 0\n2 1");
    memset(line + strlen(line), '0', 300);
    strcpy(line + 17 + 300, " 0\n3 0 1\n");
    CHECK_EQ_INT(read_text("tok.node", line, &in, &e), GDR_ERR_INPUT);
    CHECK(has(e.message, "tok.node:3: a field is longer than 256"));

    /* a line longer than 64 KiB (spaces, so no field is too long) */
    strcpy(line, "3 2 0 0\n1 0 0\n2 1 0");
    memset(line + strlen(line), ' ', 70000);
    strcpy(line + 19 + 70000, "\n3 0 1\n");
    CHECK_EQ_INT(read_text("long.node", line, &in, &e), GDR_ERR_INPUT);
    CHECK(has(e.message, "long.node:3: line longer than 65536 bytes"));
    free(line);
}

/* --- output names ------------------------------------------------------ */

static void test_output_base(void)
{
    static const char *cases[][2] = {
        {"dots", "dots.1"},       {"mesh.3", "mesh.4"},     {"a.b", "a.b.1"},
        {"mesh.9", "mesh.10"},    {"m.199", "m.200"},       {"m.007", "m.8"},
        {"m.0", "m.1"},           {"dir.3/mesh", "dir.3/mesh.1"}, {"dir/.5", "dir/.5.1"},
        {".5", ".5.1"},           {"5", "5.1"},             {"mesh.", "mesh..1"},
        {"x.99999999999999999999", "x.100000000000000000000"},
    };
    char out[64];
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        CHECK_EQ_INT(gdr_output_base(cases[i][0], 0, out, sizeof out), GDR_OK);
        CHECK(strcmp(out, cases[i][1]) == 0);
        if (strcmp(out, cases[i][1]) != 0)
            fprintf(stderr, "    %s -> %s, expected %s\n", cases[i][0], out, cases[i][1]);
    }
    CHECK_EQ_INT(gdr_output_base("mesh.3", 1, out, sizeof out), GDR_OK);
    CHECK(strcmp(out, "mesh.3") == 0);
    /* buffer sizes: "dots.1" needs 7 bytes */
    CHECK_EQ_INT(gdr_output_base("dots", 0, out, 7), GDR_OK);
    CHECK_EQ_INT(gdr_output_base("dots", 0, out, 6), GDR_ERR_USAGE);
    CHECK_EQ_INT(gdr_output_base("m.9", 0, out, 5), GDR_OK);
    CHECK_EQ_INT(gdr_output_base("m.9", 0, out, 4), GDR_ERR_USAGE);
    CHECK_EQ_INT(gdr_output_base("dots", 1, out, 5), GDR_OK);
    CHECK_EQ_INT(gdr_output_base("dots", 1, out, 4), GDR_ERR_USAGE);
}

/* --- writers ----------------------------------------------------------- */

/* A unit square split along 1-3, plus one interior point 4: three
 * triangles, markers, two vertex attributes, one triangle attribute. */
static double sq_points[] = {0, 0, 1, 0, 1, 1, 0, 1, 0.3, 0.1};
static double sq_attr[] = {1, -1, 0.1, 2, 1e-300, 3, -0.0, 4, 1.0 / 3.0, 5};
static int sq_markers[] = {1, 1, 2, 1, 0};
static int sq_tris[] = {0, 1, 4, 1, 2, 4, 4, 2, 0, 0, 2, 3};
static double sq_tattr[] = {7, 7, 7, 8.5};
static int sq_neigh[] = {1, 2, -1, 2, 0, -1, 3, 0, 1, -1, -1, 2};
static int sq_edges[] = {0, 1, 1, 4, 4, 0, 1, 2, 2, 4, 2, 0, 2, 3, 3, 0, 0, 4};
static int sq_emarkers[] = {1, 0, 0, 1, 0, 0, 1, 1, 0};

static void square(struct gdr_mesh *m)
{
    memset(m, 0, sizeof *m);
    m->npoints = 5;
    m->points = sq_points;
    m->nattributes = 2;
    m->attributes = sq_attr;
    m->point_markers = sq_markers;
    m->ntriangles = 4;
    m->corners = 3;
    m->triangles = sq_tris;
    m->ntriangle_attributes = 1;
    m->triangle_attributes = sq_tattr;
    m->neighbors = sq_neigh;
    m->nedges = 9;
    m->edges = sq_edges;
    m->edge_markers = sq_emarkers;
}

static void test_write_node_roundtrip(void)
{
    struct gdr_mesh m;
    struct gdr_options o;
    struct gdr_error e;
    struct gdr_input in;
    char base[TEST_PATH_SIZE];
    char *text;

    square(&m);
    gdr_options_init(&o);
    snprintf(base, sizeof base, "%s", path("sq.1"));
    CHECK_EQ_INT(gdr_write_node(base, &m, &o, "gdr sq", &e), GDR_OK);
    text = slurp(path("sq.1.node"));
    CHECK(text != NULL && strncmp(text, "5  2  2  1\n   1    0  0  1  -1    1\n", 36) == 0);
    CHECK(text != NULL && has(text, "\n   5    0.29999999999999999  0.10000000000000001  "
                                    "0.33333333333333331  5    0\n# Generated by gdr sq\n"));
    CHECK(text != NULL && has(text, "\n   4    0  1  -0  4    1\n"));
    free(text);
    CHECK_EQ_INT(gdr_read_node(NULL, path("sq.1.node"), &in, &e), GDR_OK);
    CHECK_EQ_INT(in.npoints, 5);
    CHECK_EQ_INT(in.nattributes, 2);
    CHECK_EQ_INT(in.first_index, 1);
    CHECK(memcmp(in.points, sq_points, sizeof sq_points) == 0);
    CHECK(memcmp(in.attributes, sq_attr, sizeof sq_attr) == 0); /* -0 and 1e-300 too */
    CHECK(memcmp(in.point_markers, sq_markers, sizeof sq_markers) == 0);
    gdr_input_free(&in);

    /* -z -B, no generated_by line */
    o.zero_based = 1;
    o.no_markers = 1;
    CHECK_EQ_INT(gdr_write_node(base, &m, &o, NULL, &e), GDR_OK);
    text = slurp(path("sq.1.node"));
    CHECK(text != NULL && strncmp(text, "5  2  2  0\n   0    0  0  1  -1\n", 31) == 0);
    CHECK(text != NULL && !has(text, "#"));
    free(text);
    CHECK_EQ_INT(gdr_read_node(NULL, path("sq.1.node"), &in, &e), GDR_OK);
    CHECK_EQ_INT(in.first_index, 0);
    CHECK(in.point_markers == NULL);
    CHECK(memcmp(in.points, sq_points, sizeof sq_points) == 0);
    gdr_input_free(&in);

    /* no markers in the mesh: header says 0 even without -B */
    m.point_markers = NULL;
    m.nattributes = 0;
    m.attributes = NULL;
    gdr_options_init(&o);
    CHECK_EQ_INT(gdr_write_node(base, &m, &o, "x", &e), GDR_OK);
    text = slurp(path("sq.1.node"));
    CHECK(text != NULL && strcmp(text, "5  2  0  0\n"
                                       "   1    0  0\n"
                                       "   2    1  0\n"
                                       "   3    1  1\n"
                                       "   4    0  1\n"
                                       "   5    0.29999999999999999  0.10000000000000001\n"
                                       "# Generated by x\n") == 0);
    free(text);
}

static void test_write_ele_edge_neigh_off(void)
{
    struct gdr_mesh m;
    struct gdr_options o;
    struct gdr_error e;
    char base[TEST_PATH_SIZE];
    char *text;

    square(&m);
    gdr_options_init(&o);
    snprintf(base, sizeof base, "%s", path("sq.1"));

    CHECK_EQ_INT(gdr_write_ele(base, &m, &o, "gdr sq", &e), GDR_OK);
    text = slurp(path("sq.1.ele"));
    CHECK(text != NULL && strcmp(text, "4  3  1\n"
                                       "   1       1     2     5  7\n"
                                       "   2       2     3     5  7\n"
                                       "   3       5     3     1  7\n"
                                       "   4       1     3     4  8.5\n"
                                       "# Generated by gdr sq\n") == 0);
    free(text);
    m.ntriangle_attributes = 0;
    o.zero_based = 1;
    CHECK_EQ_INT(gdr_write_ele(base, &m, &o, NULL, &e), GDR_OK);
    text = slurp(path("sq.1.ele"));
    CHECK(text != NULL && strcmp(text, "4  3  0\n"
                                       "   0       0     1     4\n"
                                       "   1       1     2     4\n"
                                       "   2       4     2     0\n"
                                       "   3       0     2     3\n") == 0);
    free(text);

    gdr_options_init(&o);
    CHECK_EQ_INT(gdr_write_edge(base, &m, &o, "gdr -e sq", &e), GDR_OK);
    text = slurp(path("sq.1.edge"));
    CHECK(text != NULL && strncmp(text, "9  1\n   1   1  2   1\n   2   2  5   0\n", 37) == 0);
    CHECK(text != NULL && has(text, "\n   9   1  5   0\n# Generated by gdr -e sq\n"));
    free(text);
    o.no_markers = 1;
    o.zero_based = 1;
    CHECK_EQ_INT(gdr_write_edge(base, &m, &o, NULL, &e), GDR_OK);
    text = slurp(path("sq.1.edge"));
    CHECK(text != NULL && strncmp(text, "9  0\n   0   0  1\n   1   1  4\n", 29) == 0);
    free(text);

    gdr_options_init(&o);
    CHECK_EQ_INT(gdr_write_neigh(base, &m, &o, "gdr -n sq", &e), GDR_OK);
    text = slurp(path("sq.1.neigh"));
    CHECK(text != NULL && strcmp(text, "4  3\n"
                                       "   1    2  3  -1\n"
                                       "   2    3  1  -1\n"
                                       "   3    4  1  2\n"
                                       "   4    -1  -1  3\n"
                                       "# Generated by gdr -n sq\n") == 0);
    free(text);
    o.zero_based = 1;
    CHECK_EQ_INT(gdr_write_neigh(base, &m, &o, NULL, &e), GDR_OK);
    text = slurp(path("sq.1.neigh"));
    CHECK(text != NULL && strncmp(text, "4  3\n   0    1  2  -1\n", 22) == 0);
    free(text);

    CHECK_EQ_INT(gdr_write_off(base, &m, &o, "gdr -g sq", &e), GDR_OK);
    text = slurp(path("sq.1.off"));
    CHECK(text != NULL && strcmp(text, "OFF\n"
                                       "5  4  0\n"
                                       "0  0  0.0\n"
                                       "1  0  0.0\n"
                                       "1  1  0.0\n"
                                       "0  1  0.0\n"
                                       "0.29999999999999999  0.10000000000000001  0.0\n"
                                       "3  0  1  4\n"
                                       "3  1  2  4\n"
                                       "3  4  2  0\n"
                                       "3  0  2  3\n"
                                       "# Generated by gdr -g sq\n") == 0);
    free(text);

    /* a mesh that is not consistent is a bug, reported before any file */
    m.triangles[0] = 7;
    unlink(path("sq.1.ele"));
    CHECK_EQ_INT(gdr_write_ele(base, &m, &o, NULL, &e), GDR_ERR_INTERNAL);
    CHECK(access(path("sq.1.ele"), F_OK) != 0);
    m.triangles[0] = 0;
    m.neighbors = NULL;
    CHECK_EQ_INT(gdr_write_neigh(base, &m, &o, NULL, &e), GDR_ERR_INTERNAL);
}

/* The Triangle layout of box.1.node / box.1.ele, byte for byte (first lines). */
static void test_triangle_layout(void)
{
    static double pts[] = {0, 0, 0, 3, 3, 0};
    static int mk[] = {5, 5, 1};
    static int tri[] = {0, 2, 1};
    struct gdr_mesh m;
    struct gdr_options o;
    struct gdr_error e;
    char base[TEST_PATH_SIZE];
    char *text;

    memset(&m, 0, sizeof m);
    m.npoints = 3;
    m.points = pts;
    m.point_markers = mk;
    m.ntriangles = 1;
    m.corners = 3;
    m.triangles = tri;
    gdr_options_init(&o);
    snprintf(base, sizeof base, "%s", path("box.1"));
    CHECK_EQ_INT(gdr_write_node(base, &m, &o, "triangle -pc box", &e), GDR_OK);
    text = slurp(path("box.1.node"));
    CHECK(text != NULL && strcmp(text, "3  2  0  1\n"
                                       "   1    0  0    5\n"
                                       "   2    0  3    5\n"
                                       "   3    3  0    1\n"
                                       "# Generated by triangle -pc box\n") == 0);
    free(text);
    CHECK_EQ_INT(gdr_write_ele(base, &m, &o, "triangle -pc box", &e), GDR_OK);
    text = slurp(path("box.1.ele"));
    CHECK(text != NULL &&
          strcmp(text, "1  3  0\n   1       1     3     2\n# Generated by triangle -pc box\n") ==
              0);
    free(text);
}

/* --- safe output ------------------------------------------------------- */

/* Number of entries of the test folder whose name starts with prefix. */
static int count_prefix(const char *prefix)
{
    DIR *d = opendir(dir);
    struct dirent *de;
    int n = 0;
    while ((de = readdir(d)) != NULL)
        if (strncmp(de->d_name, prefix, strlen(prefix)) == 0)
            n++;
    closedir(d);
    return n;
}

static void test_safe_output(void)
{
    struct gdr_mesh m;
    struct gdr_options o;
    struct gdr_error e;
    struct stat st;
    char base[TEST_PATH_SIZE];
    mode_t old;

    square(&m);
    gdr_options_init(&o);

    /* a file where a folder is expected */
    put("plain", "x");
    snprintf(base, sizeof base, "%s", path("plain/out"));
    CHECK_EQ_INT(gdr_write_node(base, &m, &o, NULL, &e), GDR_ERR_IO);
    CHECK(has(e.message, "cannot write ") && has(e.message, "plain/out.node: Not a directory"));

    /* a folder that does not exist */
    CHECK_EQ_INT(gdr_write_ele("/nonexistent-gdr-dir/x", &m, &o, NULL, &e), GDR_ERR_IO);
    CHECK(has(e.message, "/nonexistent-gdr-dir/x.ele: No such file or directory"));
    CHECK_EQ_INT(gdr_write_off("/proc/gdr-test/x", &m, &o, NULL, &e), GDR_ERR_IO);

    /* the target is a folder: everything is written, the rename fails, and
     * the temporary file is removed */
    CHECK(mkdir(path("dirtarget.node"), 0755) == 0);
    snprintf(base, sizeof base, "%s", path("dirtarget"));
    CHECK_EQ_INT(gdr_write_node(base, &m, &o, "x", &e), GDR_ERR_IO);
    CHECK(has(e.message, "dirtarget.node: Is a directory"));
    CHECK_EQ_INT(count_prefix("dirtarget"), 1); /* the folder, no temporary */
    rmdir(path("dirtarget.node"));

    /* success leaves exactly the file, with umask permissions (not 0600) */
    old = umask(022);
    snprintf(base, sizeof base, "%s", path("perm"));
    CHECK_EQ_INT(gdr_write_node(base, &m, &o, NULL, &e), GDR_OK);
    CHECK(stat(path("perm.node"), &st) == 0 && (st.st_mode & 0777) == 0644);
    CHECK_EQ_INT(count_prefix("perm"), 1);
    /* rewriting replaces the file */
    CHECK_EQ_INT(gdr_write_node(base, &m, &o, "again", &e), GDR_OK);
    CHECK_EQ_INT(count_prefix("perm"), 1);
    umask(old);
}

static void test_locale_independence(void)
{
    struct gdr_input in;
    struct gdr_error e;
    struct gdr_mesh m;
    char base[TEST_PATH_SIZE];
    char *text;
    const char *names[] = {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "de_DE"};
    int set = 0;
    for (size_t i = 0; i < sizeof names / sizeof names[0] && !set; i++)
        set = setlocale(LC_NUMERIC, names[i]) != NULL;
    if (!set || localeconv()->decimal_point[0] != ',') {
        const char *ci = getenv("CI");
        fprintf(stderr, "    (no locale with a decimal comma: skipped%s)\n",
                ci && strcmp(ci, "true") == 0 ? ", which CI counts as a failure" : "");
        CHECK(!(ci && strcmp(ci, "true") == 0));
        setlocale(LC_NUMERIC, "C");
        return;
    }
    CHECK_EQ_INT(read_text("loc.node", "3 2 0 0\n1 0.5 0\n2 1 0\n3 0 1.25\n", &in, &e), GDR_OK);
    CHECK(in.points[0] == 0.5 && in.points[5] == 1.25);
    gdr_input_free(&in);
    CHECK_EQ_INT(read_text("loc.node", "3 2 0 0\n1 0,5 0\n2 1 0\n3 0 1\n", &in, &e),
                 GDR_ERR_INPUT);
    square(&m);
    snprintf(base, sizeof base, "%s", path("loc"));
    CHECK_EQ_INT(gdr_write_node(base, &m, NULL, NULL, &e), GDR_OK);
    text = slurp(path("loc.node"));
    CHECK(text != NULL && has(text, "0.29999999999999999") && !has(text, "0,3"));
    free(text);
    {
        struct gdr_options o;
        gdr_options_init(&o);
        CHECK_EQ_INT(gdr_options_parse(&o, "-a0.5", &e), GDR_OK);
        CHECK(o.max_area == 0.5);
    }
    setlocale(LC_NUMERIC, "C");
}

int main(void)
{
    if (make_dir("/tmp/gdr-test-io-XXXXXX") != 0)
        return 2;
    RUN(test_read_basic);
    RUN(test_read_zero_based_comments_crlf);
    RUN(test_read_stream_and_empty);
    RUN(test_read_missing_file);
    RUN(test_read_malformed);
    RUN(test_read_binary_and_long);
    RUN(test_output_base);
    RUN(test_write_node_roundtrip);
    RUN(test_write_ele_edge_neigh_off);
    RUN(test_triangle_layout);
    RUN(test_safe_output);
    RUN(test_locale_independence);
    remove_dir();
    return check_report("io");
}
