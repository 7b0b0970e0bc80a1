/*
 * test_poly_io.c - the .poly, .ele and .area readers and the .poly writer.
 *
 * Files live in a fresh folder under /tmp.  The writer's expected layouts
 * are written out by hand from the files Triangle 1.6 wrote (box.1.poly,
 * A.1.poly, la.1.poly in the `triangle` Python package's data folder); given
 * that folder as GDR_TRIANGLE_DATA, the last test also reads Triangle's
 * .1.node/.1.poly pairs back, rewrites them and compares byte for byte,
 * comment line aside.  `make unit` needs no Python: without the variable
 * that test says so and passes; tests/test_poly_samples.py runs this binary
 * with the test venv's folder and requires every file to be compared.
 */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "gdr.h"
#include "io_helpers.h"

static int empty(const struct gdr_input *in)
{
    static const struct gdr_input zero;
    return memcmp(in, &zero, sizeof zero) == 0;
}

static enum gdr_status read_poly(const char *name, const char *text, struct gdr_input *in,
                                 struct gdr_error *e)
{
    put(name, text);
    memset(e, 0, sizeof *e);
    return gdr_read_poly(NULL, path(name), in, e);
}

/* box.poly of Triangle's distribution, retyped with comments of our own */
static const char *box_poly = "# outer box and inner square hole\n"
                              "8 2 0 1\n"
                              " 1   0 0   0\n"
                              " 2   0 3   0\n"
                              " 3   3 0   0\n"
                              " 4   3 3   33\n"
                              " 5   1 1   0\n"
                              " 6   1 2   0\n"
                              " 7   2 1   0\n"
                              " 8   2 2   0\n"
                              "5 1\n"
                              " 1   1 2   5\n"
                              " 2   5 7   0\n"
                              " 3   7 8   0\n"
                              " 4   8 6   10\n"
                              " 5   6 5   0\n"
                              "1\n"
                              " 1   1.5 1.5\n";

/* --- .poly reader: good files ------------------------------------------ */

static void test_poly_box(void)
{
    struct gdr_input in;
    struct gdr_error e;
    memset(&in, 0, sizeof in);
    CHECK_EQ_INT(read_poly("box.poly", box_poly, &in, &e), GDR_OK);
    CHECK_EQ_INT(in.npoints, 8);
    CHECK_EQ_INT(in.first_index, 1);
    CHECK(in.point_markers != NULL && in.point_markers[3] == 33);
    CHECK(in.points[6] == 3 && in.points[7] == 3);
    CHECK_EQ_INT(in.nsegments, 5);
    CHECK(in.segments[0] == 0 && in.segments[1] == 1);   /* 1 2 -> 0-based */
    CHECK(in.segments[8] == 5 && in.segments[9] == 4);   /* 6 5 */
    CHECK(in.segment_markers != NULL && in.segment_markers[0] == 5 &&
          in.segment_markers[3] == 10);
    CHECK_EQ_INT(in.nholes, 1);
    CHECK(in.holes[0] == 1.5 && in.holes[1] == 1.5);
    CHECK_EQ_INT(in.nregions, 0); /* the optional section is absent */
    CHECK(in.regions == NULL);
    gdr_input_free(&in);
    CHECK(empty(&in));
}

static void test_poly_zero_based_regions(void)
{
    struct gdr_input in;
    struct gdr_error e;
    const char *text = "4 2 1 0\r\n"          /* CRLF, an attribute, no markers */
                       "0 0 0 7\r\n"
                       "1 1 0 7\r\n"
                       "2 1 1 7\r\n"
                       "3 0 1 7\r\n"
                       "4 0\r\n"
                       "0 0 1\r\n"
                       "1 1 2\r\n"
                       "2 2 3\r\n"
                       "3 3 0\r\n"
                       "0\r\n"
                       "# regions\r\n"
                       "3\r\n"
                       "0 0.25 0.25 1.5 0.01\r\n"
                       "1 0.5 0.5 2 -1   # attribute only\r\n"
                       "2 0.75 0.75 0.05\r\n"; /* one value: both */
    memset(&in, 0, sizeof in);
    CHECK_EQ_INT(read_poly("z.poly", text, &in, &e), GDR_OK);
    if (e.status)
        fprintf(stderr, "    %s\n", e.message);
    CHECK_EQ_INT(in.first_index, 0);
    CHECK_EQ_INT(in.nattributes, 1);
    CHECK(in.point_markers == NULL);
    CHECK_EQ_INT(in.nsegments, 4);
    CHECK(in.segment_markers == NULL);
    CHECK(in.segments[6] == 3 && in.segments[7] == 0);
    CHECK_EQ_INT(in.nholes, 0);
    CHECK_EQ_INT(in.nregions, 3);
    CHECK(in.regions[0] == 0.25 && in.regions[1] == 0.25 && in.regions[2] == 1.5 &&
          in.regions[3] == 0.01);
    CHECK(in.regions[6] == 2 && in.regions[7] == -1);
    CHECK(in.regions[10] == 0.05 && in.regions[11] == 0.05);
    gdr_input_free(&in);
}

/* A count of 0 vertices: the vertices the caller read from the .node. */
static void test_poly_vertices_from_caller(void)
{
    struct gdr_input in;
    struct gdr_error e;
    put("c.node", "3 2 0 0\n0 0 0\n1 1 0\n2 0 1\n");
    CHECK_EQ_INT(gdr_read_node(NULL, path("c.node"), &in, &e), GDR_OK);
    CHECK_EQ_INT(read_poly("other.poly", "0 2 0 0\n3 1\n0 0 1 4\n1 1 2 5\n2 2 0 6\n0\n", &in,
                           &e),
                 GDR_OK);
    if (e.status)
        fprintf(stderr, "    %s\n", e.message);
    CHECK_EQ_INT(in.npoints, 3);
    CHECK_EQ_INT(in.nsegments, 3);
    CHECK(in.segments[4] == 2 && in.segments[5] == 0 && in.segment_markers[2] == 6);
    /* numbered from the .node's base: 1 would be wrong here */
    CHECK_EQ_INT(read_poly("other.poly", "0 2 0 0\n1 0\n1 1 2\n0\n", &in, &e), GDR_ERR_INPUT);
    CHECK(has(e.message, "other.poly:3: the first segment is numbered 1; it must be 0"));
    CHECK(empty(&in)); /* failure frees all of `in` */
}

/* A count of 0 vertices and none given: the reader reads <base>.node. */
static void test_poly_vertices_from_node_file(void)
{
    struct gdr_input in;
    struct gdr_error e;
    memset(&in, 0, sizeof in);
    put("auto.node", "4 2 0 1\n1 0 0 1\n2 1 0 1\n3 1 1 1\n4 0 1 1\n");
    CHECK_EQ_INT(read_poly("auto.poly", "0 2 0 1\n1 1\n1 4 2 9\n0\n", &in, &e), GDR_OK);
    CHECK_EQ_INT(in.npoints, 4);
    CHECK_EQ_INT(in.first_index, 1);
    CHECK(in.point_markers != NULL);
    CHECK(in.nsegments == 1 && in.segments[0] == 3 && in.segments[1] == 1);
    gdr_input_free(&in);

    CHECK_EQ_INT(read_poly("lonely.poly", "0 2 0 0\n0 0\n0\n", &in, &e), GDR_ERR_IO);
    CHECK(has(e.message, "lonely.poly:1: the file lists 0 vertices, so they are read from "));
    CHECK(has(e.message, "lonely.node: No such file"));
    CHECK(empty(&in));

    /* a .node error names the .node file */
    put("badnode.node", "2 2 0 0\n1 0 0\n");
    CHECK_EQ_INT(read_poly("badnode.poly", "0 2 0 0\n0 0\n0\n", &in, &e), GDR_ERR_INPUT);
    CHECK(has(e.message, "badnode.node:2: the file ends after 1 of the 2 vertices"));

    /* from a stream with no .poly name there is no .node to find */
    {
        FILE *f = fopen(path("auto.poly"), "rb");
        memset(&e, 0, sizeof e);
        CHECK_EQ_INT(gdr_read_poly(f, NULL, &in, &e), GDR_ERR_INPUT);
        CHECK(has(e.message, "(stdin):1: the file lists 0 vertices, so its vertices are in "
                             "a .node file, but none was read"));
        fclose(f);
    }
}

/* The .poly's own vertices replace the caller's; a -r mesh in `in` stays. */
static void test_poly_keeps_mesh(void)
{
    struct gdr_input in;
    struct gdr_error e;
    put("m.node", "4 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n");
    put("m.ele", "2 3 0\n1 1 2 3\n2 1 3 4\n");
    CHECK_EQ_INT(gdr_read_node(NULL, path("m.node"), &in, &e), GDR_OK);
    CHECK_EQ_INT(gdr_read_ele(NULL, path("m.ele"), &in, &e), GDR_OK);
    CHECK_EQ_INT(read_poly("m.poly", "0 2 0 0\n1 0\n1 1 3\n1\n1 5 5\n", &in, &e), GDR_OK);
    CHECK_EQ_INT(in.ntriangles, 2);
    CHECK(in.triangles != NULL && in.triangles[5] == 3);
    CHECK(in.nsegments == 1 && in.nholes == 1);
    /* read again: the PSLG is replaced, not appended to */
    CHECK_EQ_INT(read_poly("m.poly", "0 2 0 0\n2 0\n1 1 2\n2 2 3\n0\n", &in, &e), GDR_OK);
    CHECK(in.nsegments == 2 && in.nholes == 0 && in.holes == NULL && in.ntriangles == 2);
    /* with a mesh in `in`, the .poly may not bring vertices of its own */
    CHECK_EQ_INT(read_poly("own.poly", "3 2 0 0\n0 5 5\n1 6 5\n2 5 6\n0 0\n0\n", &in, &e),
                 GDR_ERR_INPUT);
    CHECK(has(e.message, "own.poly:4: the file lists 3 vertices of its own, but the mesh to "
                         "refine (the .ele file) uses the .node file's"));
    CHECK(empty(&in));
    /* without one, own vertices win over the caller's */
    CHECK_EQ_INT(gdr_read_node(NULL, path("m.node"), &in, &e), GDR_OK);
    CHECK_EQ_INT(read_poly("own.poly", "3 2 0 0\n0 5 5\n1 6 5\n2 5 6\n0 0\n0\n", &in, &e),
                 GDR_OK);
    CHECK(in.npoints == 3 && in.first_index == 0 && in.points[0] == 5);
    gdr_input_free(&in);
}

/* --- .poly reader: malformed files ------------------------------------- */

struct bad {
    const char *text;
    int line;
    const char *what;
    enum gdr_status status;
};

#define HDR3 "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n" /* lines 1-4 */

static const struct bad bad_poly[] = {
    {"", 1, "no header line", GDR_ERR_INPUT},
    {"# nothing\n", 1, "no header line", GDR_ERR_INPUT},
    /* the vertex section is the .node reader's */
    {"3 2 0\n", 1, "the header has 3 fields; it needs 4", GDR_ERR_INPUT},
    {"3 2 0 0\n1 0 0\n2 1 nan\n", 3, "vertex 2: the y coordinate \"nan\" is not a number",
     GDR_ERR_INPUT},
    {"3 2 0 0\n1 0 0\n2 1 0\n", 3, "the file ends after 2 of the 3 vertices", GDR_ERR_INPUT},
    /* segment count line */
    {HDR3, 4, "the file ends before the segment count line", GDR_ERR_INPUT},
    {HDR3 "3\n", 5, "the segment count line has 1 field; it needs 2", GDR_ERR_INPUT},
    {HDR3 "4 0 1 0\n", 5, "(or are there more vertex lines than the header announces?)",
     GDR_ERR_INPUT},
    {HDR3 "x 0\n", 5, "the number of segments \"x\" is not a whole number", GDR_ERR_INPUT},
    {HDR3 "-1 0\n", 5, "the number of segments -1 is negative", GDR_ERR_INPUT},
    {HDR3 "9999999999 0\n", 5, "the number of segments 9999999999 is more than gdr accepts",
     GDR_ERR_INPUT},
    {HDR3 "1 2\n", 5, "the number of segment boundary markers is 2; it must be 0 or 1",
     GDR_ERR_INPUT},
    /* segment lines */
    {HDR3 "2 0\n1 1 2\n", 6, "the file ends after 1 of the 2 segments", GDR_ERR_INPUT},
    {HDR3 "1 0\n0 1 2\n0\n", 6, "the first segment is numbered 0; it must be 1",
     GDR_ERR_INPUT},
    {HDR3 "2 0\n1 1 2\n3 2 3\n0\n", 7, "segment numbered 3, expected 2 (segments are "
                                       "numbered consecutively)", GDR_ERR_INPUT},
    {HDR3 "1 0\n1 1\n0\n", 6, "segment 1 has 2 fields; the segment count line asks for 3 "
                              "(number, endpoint, endpoint)", GDR_ERR_INPUT},
    {HDR3 "1 1\n1 1 2\n0\n", 6, "segment 1 has 3 fields; the segment count line asks for 4 "
                                "(number, endpoint, endpoint, boundary marker)",
     GDR_ERR_INPUT},
    {HDR3 "1 0\n1 1 2 7\n0\n", 6, "segment 1 has 4 fields", GDR_ERR_INPUT},
    {HDR3 "1 0\n1 1 4\n0\n", 6, "segment 1 refers to vertex 4, but the 3 vertices are "
                                "numbered 1 to 3", GDR_ERR_INPUT},
    {HDR3 "1 0\n1 0 2\n0\n", 6, "segment 1 refers to vertex 0, but the 3 vertices are "
                                "numbered 1 to 3", GDR_ERR_INPUT},
    {HDR3 "1 0\n1 -2 2\n0\n", 6, "segment 1 refers to vertex -2", GDR_ERR_INPUT},
    {HDR3 "1 0\n1 1 99999999999999999999\n0\n", 6,
     "segment 1 refers to vertex 99999999999999999999", GDR_ERR_INPUT},
    {HDR3 "1 0\n1 1 2.0\n0\n", 6, "segment 1: the vertex number \"2.0\" is not a whole number",
     GDR_ERR_INPUT},
    {HDR3 "1 0\n1 1,2 3\n0\n", 6, "not commas", GDR_ERR_INPUT},
    {HDR3 "1 1\n1 1 2 x\n0\n", 6, "segment 1: the boundary marker \"x\" is not a whole number",
     GDR_ERR_INPUT},
    {HDR3 "1 1\n1 1 2 3000000000\n0\n", 6, "segment 1: the boundary marker 3000000000 is out "
                                           "of range", GDR_ERR_INPUT},
    /* holes */
    {HDR3 "1 0\n1 1 2\n", 6, "the file ends before the hole count line", GDR_ERR_INPUT},
    {HDR3 "1 0\n1 1 2\n", 6, "write a line \"0\" if there are no holes", GDR_ERR_INPUT},
    {HDR3 "1 0\n1 1 2\n2 2 3\n0\n", 7, "the hole count line has 3 fields; it needs 1: the "
                                       "number of holes (or are there more segment lines "
                                       "than the 1 the segment count line announces?)",
     GDR_ERR_INPUT},
    {HDR3 "0 0\n-1\n", 6, "the number of holes -1 is negative", GDR_ERR_INPUT},
    {HDR3 "0 0\n2\n1 0.5 0.5\n", 7, "the file ends after 1 of the 2 holes", GDR_ERR_INPUT},
    {HDR3 "0 0\n1\n2 0.5 0.5\n", 7, "the first hole is numbered 2; it must be 1",
     GDR_ERR_INPUT},
    {HDR3 "0 0\n1\n1 0.5\n", 7, "hole 1 has 2 fields; it needs 3 (number, x, y)",
     GDR_ERR_INPUT},
    {HDR3 "0 0\n1\n1 0.5 0.5 0\n", 7, "hole 1 has 4 fields", GDR_ERR_INPUT},
    {HDR3 "0 0\n1\n1 nan 0.5\n", 7, "hole 1: the x coordinate \"nan\" is not a number",
     GDR_ERR_INPUT},
    {HDR3 "0 0\n1\n1 0.5 inf\n", 7, "hole 1: the y coordinate \"inf\" is not a number",
     GDR_ERR_INPUT},
    {HDR3 "0 0\n1\n1 1e999 0\n", 7, "hole 1: the x coordinate 1e999 is out of range",
     GDR_ERR_INPUT},
    /* regions */
    {HDR3 "0 0\n1\n1 0.5 0.5\n2 0.2 0.2\n", 8, "the region count line has 3 fields; it "
                                               "needs 1: the number of regional attributes and/or area constraints (or are there more "
     "hole lines than the 1 the hole count line announces?)",
     GDR_ERR_INPUT},
    {HDR3 "0 0\n0\n1\n", 7, "the file ends after 0 of the 1 regions", GDR_ERR_INPUT},
    {HDR3 "0 0\n0\nmany\n", 7, "the number of regions \"many\" is not a whole number",
     GDR_ERR_INPUT},
    {HDR3 "0 0\n0\n1\n1 0.5 0.5\n", 8, "region 1 has 3 fields; it needs 5 (number, x, y, "
                                       "attribute, maximum area), or 4", GDR_ERR_INPUT},
    {HDR3 "0 0\n0\n1\n1 0.5 0.5 1 2 3\n", 8, "region 1 has 6 fields", GDR_ERR_INPUT},
    {HDR3 "0 0\n0\n1\n0 0.5 0.5 1 2\n", 8, "the first region is numbered 0; it must be 1",
     GDR_ERR_INPUT},
    {HDR3 "0 0\n0\n2\n1 0.5 0.5 1 2\n3 0.5 0.5 1 2\n", 9, "region numbered 3, expected 2",
     GDR_ERR_INPUT},
    {HDR3 "0 0\n0\n1\n1 nan 0.5 1 2\n", 8, "region 1: the x coordinate \"nan\" is not",
     GDR_ERR_INPUT},
    {HDR3 "0 0\n0\n1\n1 0.5 0.5 1 1e400\n", 8, "region 1: the maximum area 1e400 is out of "
                                               "range", GDR_ERR_INPUT},
    {HDR3 "0 0\n0\n1\n1 0.5 0.5 one 2\n", 8, "region 1: the attribute \"one\" is not a number",
     GDR_ERR_INPUT},
    {HDR3 "0 0\n0\n1\n1 0.5 0.5 -inf\n", 8, "region 1: the attribute/maximum area \"-inf\"",
     GDR_ERR_INPUT},
    /* nothing after the last section */
    {HDR3 "0 0\n0\n1\n1 0.5 0.5 1 2\n2 0.1 0.1 1 2\n", 9, "a line after the last section "
                                                          "(the region count line announces "
                                                          "1 region;", GDR_ERR_INPUT},
    {HDR3 "0 0\n0\n0\n\n# end\n0\n", 10, "a line after the last section", GDR_ERR_INPUT},
    /* the frame's own checks apply */
    {HDR3 "0 0\n0\n1\n1 0.5 0.5 1 " /* a 300-character token */
          "22222222222222222222222222222222222222222222222222222222222222222222222222222222"
          "22222222222222222222222222222222222222222222222222222222222222222222222222222222"
          "22222222222222222222222222222222222222222222222222222222222222222222222222222222"
          "222222222222222222222222222222222222222222222222222222222222\n",
     8, "a field is longer than 256 characters", GDR_ERR_INPUT},
};

static void test_poly_malformed(void)
{
    for (size_t i = 0; i < sizeof bad_poly / sizeof bad_poly[0]; i++) {
        struct gdr_input in;
        struct gdr_error e;
        char want[64];
        enum gdr_status st;
        memset(&in, 0, sizeof in);
        st = read_poly("bad.poly", bad_poly[i].text, &in, &e);
        snprintf(want, sizeof want, "bad.poly:%d: ", bad_poly[i].line);
        CHECK_EQ_INT(st, bad_poly[i].status);
        CHECK(has(e.message, want) && has(e.message, bad_poly[i].what));
        CHECK(empty(&in));
        if (st != bad_poly[i].status || !has(e.message, want) ||
            !has(e.message, bad_poly[i].what))
            fprintf(stderr, "    case %zu: want \"%s...%s\", got status %d \"%s\"\n", i, want,
                    bad_poly[i].what, st, e.message);
    }
}

static void test_poly_nul_byte_and_missing_file(void)
{
    struct gdr_input in;
    struct gdr_error e;
    FILE *f = fopen(path("nul.poly"), "wb");
    static const char nul[] = HDR3 "0 0\n0\0\n"; /* the NUL on line 6 */
    fwrite(nul, 1, sizeof nul - 1, f);
    fclose(f);
    memset(&in, 0, sizeof in);
    memset(&e, 0, sizeof e);
    CHECK_EQ_INT(gdr_read_poly(NULL, path("nul.poly"), &in, &e), GDR_ERR_INPUT);
    CHECK(has(e.message, "nul.poly:6: NUL byte"));
    CHECK_EQ_INT(gdr_read_poly(NULL, path("none.poly"), &in, &e), GDR_ERR_IO);
    CHECK(has(e.message, "cannot open ") && has(e.message, "none.poly: No such file"));
    CHECK(empty(&in));
    CHECK_EQ_INT(gdr_read_poly(NULL, NULL, &in, &e), GDR_ERR_INTERNAL);
    CHECK_EQ_INT(gdr_read_poly(NULL, path("none.poly"), NULL, &e), GDR_ERR_INTERNAL);
    /* a NULL err is allowed */
    CHECK_EQ_INT(gdr_read_poly(NULL, path("nul.poly"), &in, NULL), GDR_ERR_INPUT);
}

/* --- .ele reader ------------------------------------------------------- */

static enum gdr_status read_mesh(const char *node, const char *ele, struct gdr_input *in,
                                 struct gdr_error *e)
{
    enum gdr_status st;
    put("t.node", node);
    put("t.ele", ele);
    memset(e, 0, sizeof *e);
    st = gdr_read_node(NULL, path("t.node"), in, e);
    if (st == GDR_OK)
        st = gdr_read_ele(NULL, path("t.ele"), in, e);
    return st;
}

#define SQ1 "4 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n"
#define SQ0 "4 2 0 0\n0 0 0\n1 1 0\n2 1 1\n3 0 1\n"

static void test_ele_good(void)
{
    struct gdr_input in;
    struct gdr_error e;
    CHECK_EQ_INT(read_mesh(SQ1, "# two\n2 3 0\n1 1 2 3\n2 1 3 4 # last\n", &in, &e), GDR_OK);
    CHECK_EQ_INT(in.ntriangles, 2);
    CHECK_EQ_INT(in.corners, 3);
    CHECK_EQ_INT(in.ntriangle_attributes, 0);
    CHECK(in.triangle_attributes == NULL && in.triangle_areas == NULL);
    CHECK(in.triangles[0] == 0 && in.triangles[2] == 2 && in.triangles[5] == 3);
    gdr_input_free(&in);

    /* 0-based, 6 nodes, 2 attributes: read by the corners, as Triangle does;
     * the nodes named only as midpoints go, the others are renumbered */
    CHECK_EQ_INT(read_mesh("7 2 0 1\n0 0 0 5\n1 1 0 6\n2 2 0 7\n3 1 1 8\n4 0 2 9\n"
                           "5 0 1 10\n6 0.5 0.5 11\n",
                           "1 6 2\n0 0 2 4 3 5 1 1.5 -2\n", &in, &e),
                 GDR_OK);
    CHECK_EQ_INT(in.corners, 3);
    CHECK_EQ_INT(in.npoints, 4); /* 0 2 4, and 6 which no triangle names */
    CHECK(in.triangles[0] == 0 && in.triangles[1] == 1 && in.triangles[2] == 2);
    CHECK(in.points[2] == 2 && in.points[5] == 2 && in.points[6] == 0.5);
    CHECK(in.point_markers[1] == 7 && in.point_markers[3] == 11);
    CHECK_EQ_INT(in.ntriangle_attributes, 2);
    CHECK(in.triangle_attributes[0] == 1.5 && in.triangle_attributes[1] == -2);
    gdr_input_free(&in);

    /* 0 triangles is a valid file */
    CHECK_EQ_INT(read_mesh(SQ1, "0 3 0\n", &in, &e), GDR_OK);
    CHECK(in.ntriangles == 0 && in.triangles == NULL && in.npoints == 4);
    gdr_input_free(&in);
}

static const struct bad bad_ele[] = {
    {"", 1, "no header line", GDR_ERR_INPUT},
    {"2 3\n", 1, "the header has 2 fields; it needs 3: number of triangles, nodes per "
                 "triangle (3 or 6), number of attributes", GDR_ERR_INPUT},
    {"2 3 0 0\n", 1, "the header has 4 fields", GDR_ERR_INPUT},
    {"2 4 0\n", 1, "the number of nodes per triangle is 4; it must be 3 or 6", GDR_ERR_INPUT},
    {"-2 3 0\n", 1, "the number of triangles -2 is negative", GDR_ERR_INPUT},
    {"2 3 2000\n", 1, "the number of attributes 2000 is more than gdr accepts", GDR_ERR_INPUT},
    {"2 3 0\n1 1 2 3\n", 2, "the file ends after 1 of the 2 triangles the header announces",
     GDR_ERR_INPUT},
    {"1 3 0\n0 1 2 3\n", 2, "the first triangle is numbered 0; it must be 1, as the vertices "
                            "are numbered from 1", GDR_ERR_INPUT},
    {"2 3 0\n1 1 2 3\n3 1 3 4\n", 3, "triangle numbered 3, expected 2", GDR_ERR_INPUT},
    {"1 3 0\n1 1 2\n", 2, "triangle 1 has 3 fields; the header asks for 4 (number, 3 nodes)",
     GDR_ERR_INPUT},
    {"1 3 1\n1 1 2 3\n", 2, "triangle 1 has 4 fields; the header asks for 5 (number, 3 nodes, "
                            "1 attribute)", GDR_ERR_INPUT},
    {"1 3 0\n1 1 2 5\n", 2, "triangle 1 refers to vertex 5, but the 4 vertices are numbered 1 "
                            "to 4", GDR_ERR_INPUT},
    {"1 3 0\n1 0 2 3\n", 2, "triangle 1 refers to vertex 0", GDR_ERR_INPUT},
    {"1 3 0\n1 1 x 3\n", 2, "triangle 1: the vertex number \"x\" is not a whole number",
     GDR_ERR_INPUT},
    {"1 3 0\n1 1 2 1\n", 2, "triangle 1 uses vertex 1 twice as a corner", GDR_ERR_INPUT},
    {"1 3 0\n1 1 3 3\n", 2, "triangle 1 uses vertex 3 twice as a corner", GDR_ERR_INPUT},
    {"1 3 1\n1 1 2 3 nan\n", 2, "triangle 1: the attribute 1 \"nan\" is not a number",
     GDR_ERR_INPUT},
    {"1 3 0\n1 1 2 3\n2 1 3 4\n", 3, "more triangle lines than the 1 the header announces",
     GDR_ERR_INPUT},
};

static void test_ele_malformed(void)
{
    for (size_t i = 0; i < sizeof bad_ele / sizeof bad_ele[0]; i++) {
        struct gdr_input in;
        struct gdr_error e;
        char want[64];
        enum gdr_status st = read_mesh(SQ1, bad_ele[i].text, &in, &e);
        snprintf(want, sizeof want, "t.ele:%d: ", bad_ele[i].line);
        CHECK_EQ_INT(st, bad_ele[i].status);
        CHECK(has(e.message, want) && has(e.message, bad_ele[i].what));
        CHECK(empty(&in));
        if (st != bad_ele[i].status || !has(e.message, want) || !has(e.message, bad_ele[i].what))
            fprintf(stderr, "    case %zu: want \"%s...%s\", got status %d \"%s\"\n", i, want,
                    bad_ele[i].what, st, e.message);
    }
    {
        /* 0-based vertices: 4 is out of range, 0 is not */
        struct gdr_input in;
        struct gdr_error e;
        CHECK_EQ_INT(read_mesh(SQ0, "1 3 0\n0 1 2 4\n", &in, &e), GDR_ERR_INPUT);
        CHECK(has(e.message, "triangle 0 refers to vertex 4, but the 4 vertices are numbered "
                             "0 to 3"));
    }
}

/* --- .area reader ------------------------------------------------------ */

static enum gdr_status read_area(const char *text, struct gdr_input *in, struct gdr_error *e)
{
    enum gdr_status st = read_mesh(SQ1, "2 3 0\n1 1 2 3\n2 1 3 4\n", in, e);
    put("t.area", text);
    if (st == GDR_OK)
        st = gdr_read_area(NULL, path("t.area"), in, e);
    return st;
}

static void test_area_good(void)
{
    struct gdr_input in;
    struct gdr_error e;
    CHECK_EQ_INT(read_area("2\n1 -1\n2 0.02 # bound\n", &in, &e), GDR_OK);
    CHECK(in.triangle_areas != NULL && in.triangle_areas[0] == -1 &&
          in.triangle_areas[1] == 0.02);
    CHECK_EQ_INT(in.ntriangles, 2);
    gdr_input_free(&in);
}

static const struct bad bad_area[] = {
    {"", 1, "no header line", GDR_ERR_INPUT},
    {"2 1\n", 1, "the header has 2 fields; it needs 1: the number of triangles", GDR_ERR_INPUT},
    {"3\n1 1\n2 1\n3 1\n", 1, "the file lists 3 triangles, but the mesh (the .ele file) has 2",
     GDR_ERR_INPUT},
    {"2\n1 1\n", 2, "the file ends after 1 of the 2 triangles", GDR_ERR_INPUT},
    {"2\n0 1\n1 1\n", 2, "the first triangle is numbered 0; it must be 1", GDR_ERR_INPUT},
    {"2\n1 1\n1 1\n", 3, "triangle numbered 1, expected 2", GDR_ERR_INPUT},
    {"2\n1\n2 1\n", 2, "triangle 1 has 1 field; it needs 2 (number, maximum area)",
     GDR_ERR_INPUT},
    {"2\n1 1 1\n2 1\n", 2, "triangle 1 has 3 fields", GDR_ERR_INPUT},
    {"2\n1 1\n2 nan\n", 3, "triangle 2: the maximum area \"nan\" is not a number",
     GDR_ERR_INPUT},
    {"2\n1 1\n2 1e999\n", 3, "triangle 2: the maximum area 1e999 is out of range",
     GDR_ERR_INPUT},
    {"2\n1 1\n2 1\n3 1\n", 4, "more triangle lines than the 2 the header announces",
     GDR_ERR_INPUT},
};

static void test_area_malformed(void)
{
    for (size_t i = 0; i < sizeof bad_area / sizeof bad_area[0]; i++) {
        struct gdr_input in;
        struct gdr_error e;
        char want[64];
        enum gdr_status st = read_area(bad_area[i].text, &in, &e);
        snprintf(want, sizeof want, "t.area:%d: ", bad_area[i].line);
        CHECK_EQ_INT(st, bad_area[i].status);
        CHECK(has(e.message, want) && has(e.message, bad_area[i].what));
        CHECK(empty(&in));
        if (st != bad_area[i].status || !has(e.message, want) ||
            !has(e.message, bad_area[i].what))
            fprintf(stderr, "    case %zu: want \"%s...%s\", got status %d \"%s\"\n", i, want,
                    bad_area[i].what, st, e.message);
    }
}

/* --- .poly writer ------------------------------------------------------ */

/* The box of box.1.poly: 8 vertices, 8 subsegments, 1 hole. */
static int box_seg[] = {0, 1, 4, 6, 7, 6, 5, 7, 4, 5, 2, 0, 3, 2, 1, 3};
static int box_mark[] = {5, 1, 1, 10, 1, 1, 1, 1};
static int box_vmark[] = {1, 1, 1, 33, 1, 1, 1, 1};
static double box_xy[] = {0, 0, 0, 3, 3, 0, 3, 3, 1, 1, 1, 2, 2, 1, 2, 2};
static double box_hole[] = {1.5, 1.5};

static struct gdr_mesh box_mesh(void)
{
    struct gdr_mesh m;
    memset(&m, 0, sizeof m);
    m.npoints = 8;
    m.points = box_xy;
    m.point_markers = box_vmark;
    m.nsegments = 8;
    m.segments = box_seg;
    m.segment_markers = box_mark;
    m.nholes = 1;
    m.holes = box_hole;
    return m;
}

static void test_write_box(void)
{
    struct gdr_mesh m = box_mesh();
    struct gdr_options o;
    struct gdr_error e;
    char *text;
    char base[TEST_PATH_SIZE];
    /* Triangle's box.1.poly, from its "triangle -pc box" run */
    const char *want = "0  2  0  1\n"
                       "8  1\n"
                       "   1       1     2       5\n"
                       "   2       5     7       1\n"
                       "   3       8     7       1\n"
                       "   4       6     8      10\n"
                       "   5       5     6       1\n"
                       "   6       3     1       1\n"
                       "   7       4     3       1\n"
                       "   8       2     4       1\n"
                       "1\n"
                       "   1   1.5  1.5\n"
                       "# Generated by gdr -p box\n";
    gdr_options_init(&o);
    snprintf(base, sizeof base, "%s", path("box.1"));
    CHECK_EQ_INT(gdr_write_poly(base, &m, &o, "gdr -p box", &e), GDR_OK);
    text = slurp(path("box.1.poly"));
    CHECK(text != NULL && strcmp(text, want) == 0);
    if (text && strcmp(text, want) != 0)
        fprintf(stderr, "    got:\n%s", text);
    free(text);

    /* -z -B, no comment: numbers from 0, no marker columns */
    o.zero_based = 1;
    o.no_markers = 1;
    CHECK_EQ_INT(gdr_write_poly(base, &m, &o, NULL, &e), GDR_OK);
    text = slurp(path("box.1.poly"));
    want = "0  2  0  0\n"
           "8  0\n"
           "   0       0     1\n"
           "   1       4     6\n"
           "   2       7     6\n"
           "   3       5     7\n"
           "   4       4     5\n"
           "   5       2     0\n"
           "   6       3     2\n"
           "   7       1     3\n"
           "1\n"
           "   0   1.5  1.5\n";
    CHECK(text != NULL && strcmp(text, want) == 0);
    if (text && strcmp(text, want) != 0)
        fprintf(stderr, "    got:\n%s", text);
    free(text);
}

static void test_write_regions_attributes(void)
{
    /* as A.1.poly (an attribute per vertex) and la.1.poly (regions) show */
    double xy[] = {0, 0, 1, 0, 0, 1}, attr[] = {1, 2, 3};
    int seg[] = {0, 1, 1, 2, 2, 0};
    double reg[] = {6, -0.2, 0.05, 0.05, 0.25, 0.25, 1, -1};
    struct gdr_mesh m;
    struct gdr_options o;
    struct gdr_error e;
    char *text;
    const char *want = "0  2  1  0\n"
                       "3  0\n"
                       "   1       1     2\n"
                       "   2       2     3\n"
                       "   3       3     1\n"
                       "0\n"
                       "2\n"
                       "   1   6  -0.20000000000000001  0.050000000000000003  "
                       "0.050000000000000003\n"
                       "   2   0.25  0.25  1  -1\n";
    memset(&m, 0, sizeof m);
    m.npoints = 3;
    m.points = xy;
    m.nattributes = 1;
    m.attributes = attr;
    m.nsegments = 3;
    m.segments = seg;
    m.nregions = 2;
    m.regions = reg;
    gdr_options_init(&o);
    CHECK_EQ_INT(gdr_write_poly(path("r.1"), &m, &o, NULL, &e), GDR_OK);
    text = slurp(path("r.1.poly"));
    CHECK(text != NULL && strcmp(text, want) == 0);
    if (text && strcmp(text, want) != 0)
        fprintf(stderr, "    got:\n%s", text);
    free(text);

    /* an inconsistent mesh is a bug, and leaves no file */
    seg[5] = 3;
    CHECK_EQ_INT(gdr_write_poly(path("bug.1"), &m, &o, NULL, &e), GDR_ERR_INTERNAL);
    CHECK(has(e.message, "segment endpoint that is not a vertex"));
    CHECK(access(path("bug.1.poly"), F_OK) != 0);
    m.nsegments = 1;
    m.segments = NULL;
    CHECK_EQ_INT(gdr_write_poly(path("bug.1"), &m, &o, NULL, &e), GDR_ERR_INTERNAL);
    CHECK_EQ_INT(gdr_write_poly(path("no/such/dir/x"), &m, &o, NULL, &e), GDR_ERR_INTERNAL);
    m.nsegments = 0;
    CHECK_EQ_INT(gdr_write_poly(path("no/such/dir/x"), &m, &o, NULL, &e), GDR_ERR_IO);
    CHECK(has(e.message, "cannot write ") && has(e.message, "no/such/dir/x.poly"));
}

/* Write .node + .poly, read them back through the .poly reader. */
static void test_round_trip(void)
{
    double xy[] = {0.1, 0.2, 1.0 / 3, -0.0, 1e-300, 7e10, 2.5, 2.5};
    int seg[] = {0, 1, 1, 2, 2, 3, 3, 0}, smark[] = {-4, 0, 2147483647, 1}, vmark[] = {1, 2, 3, 4};
    double holes[] = {0.7, 0.3};
    double reg[] = {0.5, 0.5, -7.25, 1e-3};
    struct gdr_mesh m;
    struct gdr_options o;
    struct gdr_input in;
    struct gdr_error e;
    memset(&m, 0, sizeof m);
    m.npoints = 4;
    m.points = xy;
    m.point_markers = vmark;
    m.nsegments = 4;
    m.segments = seg;
    m.segment_markers = smark;
    m.nholes = 1;
    m.holes = holes;
    m.nregions = 1;
    m.regions = reg;
    for (int z = 0; z < 2; z++) {
        gdr_options_init(&o);
        o.zero_based = z;
        CHECK_EQ_INT(gdr_write_node(path("rt.1"), &m, &o, "gdr -p rt", &e), GDR_OK);
        CHECK_EQ_INT(gdr_write_poly(path("rt.1"), &m, &o, "gdr -p rt", &e), GDR_OK);
        memset(&in, 0, sizeof in);
        memset(&e, 0, sizeof e);
        CHECK_EQ_INT(gdr_read_poly(NULL, path("rt.1.poly"), &in, &e), GDR_OK);
        if (e.status)
            fprintf(stderr, "    %s\n", e.message);
        CHECK_EQ_INT(in.first_index, z ? 0 : 1);
        CHECK(in.npoints == 4 && memcmp(in.points, xy, sizeof xy) == 0);
        CHECK(in.point_markers && memcmp(in.point_markers, vmark, sizeof vmark) == 0);
        CHECK(in.nsegments == 4 && memcmp(in.segments, seg, sizeof seg) == 0);
        CHECK(in.segment_markers && memcmp(in.segment_markers, smark, sizeof smark) == 0);
        CHECK(in.nholes == 1 && memcmp(in.holes, holes, sizeof holes) == 0);
        CHECK(in.nregions == 1 && memcmp(in.regions, reg, sizeof reg) == 0);
        gdr_input_free(&in);
    }
}

/* Triangle's own .1.poly files, read with their .1.node and written again. */
static void test_triangle_files(void)
{
    static const char *names[] = {"box.1", "box.4", "A.1", "la.1", "face.1", "double_hex.1"};
    const char *data = getenv("GDR_TRIANGLE_DATA");
    char src[TEST_PATH_SIZE];
    int tried = 0;
    if (data == NULL || data[0] == '\0') {
        fprintf(stderr, "    (GDR_TRIANGLE_DATA not set: Triangle's files are compared by "
                        "tests/test_poly_samples.py)\n");
        return;
    }
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        char *node, *poly, *text, *cut;
        struct gdr_input in;
        struct gdr_mesh m;
        struct gdr_options o;
        struct gdr_error e;
        char file[64];
        snprintf(src, sizeof src, "%s/%s.node", data, names[i]);
        node = slurp(src);
        snprintf(src, sizeof src, "%s/%s.poly", data, names[i]);
        poly = slurp(src);
        if (node == NULL || poly == NULL) {
            free(node), free(poly);
            continue;
        }
        tried++;
        snprintf(file, sizeof file, "t_%s.node", names[i]);
        put(file, node);
        snprintf(file, sizeof file, "t_%s.poly", names[i]);
        put(file, poly);
        memset(&in, 0, sizeof in);
        memset(&e, 0, sizeof e);
        CHECK_EQ_INT(gdr_read_poly(NULL, path(file), &in, &e), GDR_OK);
        if (e.status)
            fprintf(stderr, "    %s\n", e.message);
        memset(&m, 0, sizeof m);
        m.npoints = in.npoints;
        m.points = in.points;
        m.nattributes = in.nattributes;
        m.attributes = in.attributes;
        m.point_markers = in.point_markers;
        m.nsegments = in.nsegments;
        m.segments = in.segments;
        m.segment_markers = in.segment_markers;
        m.nholes = in.nholes;
        m.holes = in.holes;
        m.nregions = in.nregions;
        m.regions = in.regions;
        gdr_options_init(&o);
        snprintf(file, sizeof file, "w_%s", names[i]);
        CHECK_EQ_INT(gdr_write_poly(path(file), &m, &o, NULL, &e), GDR_OK);
        snprintf(file, sizeof file, "w_%s.poly", names[i]);
        text = slurp(path(file));
        if ((cut = strstr(poly, "# Generated by")) != NULL)
            *cut = '\0';
        CHECK(text != NULL && strcmp(text, poly) == 0);
        if (text == NULL || strcmp(text, poly) != 0)
            fprintf(stderr, "    %s.poly differs from Triangle's\n", names[i]);
        free(text), free(node), free(poly);
        gdr_input_free(&in);
    }
    /* a folder given but holding none of them is a mistake, not a skip */
    printf("triangle files compared: %d of %d\n", tried, (int)(sizeof names / sizeof names[0]));
    CHECK(tried > 0);
}

/* --- driver ------------------------------------------------------------ */

int main(void)
{
    if (make_dir("/tmp/gdr-test-poly-XXXXXX") != 0)
        return 2;
    RUN(test_poly_box);
    RUN(test_poly_zero_based_regions);
    RUN(test_poly_vertices_from_caller);
    RUN(test_poly_vertices_from_node_file);
    RUN(test_poly_keeps_mesh);
    RUN(test_poly_malformed);
    RUN(test_poly_nul_byte_and_missing_file);
    RUN(test_ele_good);
    RUN(test_ele_malformed);
    RUN(test_area_good);
    RUN(test_area_malformed);
    RUN(test_write_box);
    RUN(test_write_regions_attributes);
    RUN(test_round_trip);
    RUN(test_triangle_files);
    remove_dir();
    return check_report("poly_io");
}
