/*
 * io_poly.c - the readers of .poly (a PSLG), .ele (a mesh, for -r) and .area
 * (per-triangle area bounds, for -ra) files, in Triangle's formats.
 *
 *   .poly   "<#vertices> 2 <#attributes> <#markers 0|1>" and the vertex lines
 *           of a .node file (0 vertices: they are in the .node file);
 *           "<#segments> <#markers 0|1>", lines "<#> <endpoint> <endpoint>
 *           [marker]";  "<#holes>", lines "<#> <x> <y>";  optionally
 *           "<#regions>", lines "<#> <x> <y> <attribute> <maximum area>".
 *   .ele    "<#triangles> <nodes per triangle 3|6> <#attributes>", lines
 *           "<#> <node> <node> <node> [3 more nodes] [attributes]".
 *   .area   "<#triangles>", lines "<#> <maximum area>".
 *
 * The frame is io_node.c's (io.h): '#' comments and blank lines anywhere,
 * fields separated by spaces and tabs, the number syntax of io.h (no hex,
 * inf, nan, nor overflow), every fault an error "<name>:<line>: <what>".
 *
 * Where Triangle's documentation leaves room, the readers decide so:
 *   - Every list (segments, holes, regions, triangles, areas) is numbered
 *     consecutively from the vertices' first number (0 or 1).
 *   - A vertex number on a segment or triangle line must name a vertex.
 *     Triangle skips such a segment with a warning; gdr refuses the file,
 *     since a PSLG with a segment missing meshes the wrong domain.  So is
 *     a triangle that uses a vertex twice.  A segment from a vertex to
 *     itself is read; the core ignores it with a warning, as it does one
 *     between duplicate vertices.  Indices are stored 0-based.
 *   - The holes section is required: Triangle's format lists it as "One
 *     line", the regions section as "Optional line".  A file that ends
 *     before it is refused with a message saying to write "0".
 *   - A region line has 4 or 5 fields.  The documentation allows one value
 *     after the coordinates, serving as both the attribute and the area
 *     bound, and Triangle's own la.1.poly (from la.poly's 4-field lines)
 *     shows both set to that value; gdr stores it so.  A negative maximum
 *     area means no bound, in region and .area lines alike; values are
 *     stored as given.
 *   - Nothing may follow the last section.
 *   - A six-node .ele (-o2 output) is read by its corners, as Triangle
 *     does: the nodes it names only as 4th-6th nodes (the edge midpoints)
 *     are removed from the vertices, the rest renumbered in order, and the
 *     triangles stored with 3 corners.  Triangle drops those nodes from its
 *     output the same way.  -o2 output numbers them after every corner, so
 *     the corners keep their numbers (which a .poly read next refers to).
 *   - Vertices: a .poly's own replace any the caller read; with 0 listed,
 *     they are the caller's (read from the .node) or, if there are none and
 *     the name ends in ".poly", the reader reads <base>.node as Triangle
 *     does.  Alongside a mesh to refine (triangles in `in`), a .poly must
 *     list 0 vertices, as Triangle's .1.poly files do: the .ele numbers the
 *     .node's vertices.
 *
 * Memory: counts above IO_MAX_COUNT are refused before anything is
 * allocated, and arrays grow geometrically as lines arrive (from at most
 * 4096 items), so a count that lies cannot make gdr allocate much more than
 * the file holds.  On any failure the reader frees the whole of `in`.
 */
/* newlocale/uselocale, strerror_r: POSIX.1-2008 (the Makefile sets it too) */
#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200809L
#endif
#include <limits.h>
#include <stdlib.h>
#include <string.h>

#include "alloc.h"
#include "gdr.h"
#include "io.h"

static enum gdr_status poly_nomem(struct io_reader *r)
{
    return io_fail(r->err, GDR_ERR_NOMEM, "out of memory reading %s", r->lines.name);
}

static const char *poly_plural(long n) { return n == 1 ? "" : "s"; }

/*
 * A list: the n record lines a count line announces (segments, holes,
 * regions, triangles, areas).  Each section describes its list once and
 * reads every line through poly_record, which checks what all lists share
 * in one order: the line is there, it carries the next number, it has
 * min..max fields; then it says whether the section's arrays must grow.
 */
struct poly_list {
    const char *item, *items;   /* "segment", "segments" */
    const char *announcer;      /* "segment count line", "header" */
    long n;                     /* records announced */
    int min_fields, max_fields;
    char needs[128];            /* after "<item> <#> has <k> fields; " */
    int cap;                    /* records the section's arrays hold room for */
};

/* Start list l of n records: lines keep up to l->max_fields fields. */
static enum gdr_status poly_list_start(struct io_reader *r, struct poly_list *l, long n)
{
    l->n = n;
    return io_reader_room(r, l->max_fields);
}

/* Read record k (0-based) of list l into r's fields: *number gets its number,
 * and *grow (unless grow is NULL) the capacity the section's arrays must grow
 * to, 0 if record k fits already. */
static enum gdr_status poly_record(struct io_reader *r, const struct gdr_input *in,
                                   struct poly_list *l, int k, long *number, size_t *grow)
{
    enum gdr_status st;
    int rc = io_reader_next(r);

    if (rc < 0)
        return r->err->status;
    if (rc == 0)
        return io_reader_fail(r, "the file ends after %d of the %ld %s the %s announces", k,
                              l->n, l->items, l->announcer);
    if ((st = io_reader_number(r, r->fields[0], l->item, l->items, k, in->first_index,
                               number)) != GDR_OK)
        return st;
    if (r->nfields < l->min_fields || r->nfields > l->max_fields)
        return io_reader_fail(r, "%s %ld has %d field%s; %s", l->item, *number, r->nfields,
                              poly_plural(r->nfields), l->needs);
    if (grow == NULL)
        return GDR_OK;
    *grow = 0;
    if (k >= l->cap) {
        size_t c = l->cap ? 2 * (size_t)l->cap : 4096;
        *grow = c > (size_t)l->n ? (size_t)l->n : c;
        l->cap = (int)*grow;
    }
    return GDR_OK;
}

/* Grow *p to cap records of `per` ints (doubles); *p is kept on failure, for
 * the caller to free.  Sizes cannot overflow: cap <= IO_MAX_COUNT and per <= 6
 * ints or IO_MAX_ATTRIBUTES doubles. */
static enum gdr_status poly_grow_ints(struct io_reader *r, int **p, size_t cap, size_t per)
{
    int *q = gdr_realloc(*p, cap * per * sizeof **p);
    if (q == NULL)
        return poly_nomem(r);
    *p = q;
    return GDR_OK;
}

static enum gdr_status poly_grow_reals(struct io_reader *r, double **p, size_t cap, size_t per)
{
    double *q = gdr_realloc(*p, cap * per * sizeof **p);
    if (q == NULL)
        return poly_nomem(r);
    *p = q;
    return GDR_OK;
}

/* A vertex number on a segment or triangle line: it must lie in
 * [first, first + npoints - 1]; *index gets it 0-based. */
static enum gdr_status poly_vertex_ref(struct io_reader *r, const char *token, const char *item,
                                       long number, const struct gdr_input *in, int *index)
{
    long v;
    int rc = io_parse_long(token, -LONG_MAX, LONG_MAX, &v);

    if (rc == IO_NOT_NUMBER)
        return io_reader_fail(r, "%s %ld: the vertex number \"%s\" is not a whole number%s",
                              item, number, token, io_hint(token));
    if (rc != 0 || v < in->first_index || v - in->first_index >= in->npoints) {
        if (in->npoints == 0)
            return io_reader_fail(r, "%s %ld refers to vertex %s, but there are no vertices",
                                  item, number, token);
        return io_reader_fail(r, "%s %ld refers to vertex %s, but the %d vertices are "
                              "numbered %d to %ld", item, number, token, in->npoints,
                              in->first_index, (long)in->first_index + in->npoints - 1);
    }
    *index = (int)(v - in->first_index);
    return GDR_OK;
}

/* Move the vertex arrays of `from` into `to`, freeing those `to` held. */
static void poly_move_vertices(struct gdr_input *to, struct gdr_input *from)
{
    gdr_free(to->points);
    gdr_free(to->attributes);
    gdr_free(to->point_markers);
    to->npoints = from->npoints;
    to->points = from->points;
    to->nattributes = from->nattributes;
    to->attributes = from->attributes;
    to->point_markers = from->point_markers;
    to->first_index = from->first_index;
    from->points = from->attributes = NULL;
    from->point_markers = NULL;
    from->npoints = from->nattributes = 0;
}

/* --- .poly ------------------------------------------------------------- */

/* After the vertex section: settle where the vertices come from.  `own`
 * holds the .poly's own vertices (npoints may be 0). */
static enum gdr_status poly_vertices(struct io_reader *r, struct gdr_input *in,
                                     struct gdr_input *own)
{
    const char *name = r->lines.name;
    size_t len = strlen(name);
    struct gdr_input nodes;
    enum gdr_status st;
    char *path;

    if (own->npoints > 0) {
        /* a mesh to refine numbers the .node's vertices: they must stay */
        if (in->ntriangles > 0)
            return io_reader_fail(r, "the file lists %d vertices of its own, but the mesh "
                                  "to refine (the .ele file) uses the .node file's; a .poly "
                                  "read with a mesh must list 0 vertices", own->npoints);
        /* the .poly's own: Triangle reads no .node file then */
        poly_move_vertices(in, own);
        return GDR_OK;
    }
    if (in->npoints > 0)
        return GDR_OK; /* the caller read the .node file */
    if (len <= 5 || strcmp(name + len - 5, ".poly") != 0)
        return io_reader_fail(r, "the file lists 0 vertices, so its vertices are in a "
                              ".node file, but none was read");
    /* read "<base>.node" as Triangle does */
    path = gdr_malloc(len + 1);
    if (path == NULL)
        return poly_nomem(r);
    memcpy(path, name, len - 5);
    memcpy(path + len - 5, ".node", 6);
    st = gdr_read_node(NULL, path, &nodes, r->err);
    if (st == GDR_ERR_IO) {
        char why[sizeof r->err->message];
        snprintf(why, sizeof why, "%s", r->err->message);
        io_fail(r->err, st, "%s:%ld: the file lists 0 vertices, so they are read from "
                "%s: %s", name, r->lines.lineno, path, why);
    }
    gdr_free(path);
    if (st != GDR_OK)
        return st;
    poly_move_vertices(in, &nodes);
    gdr_input_free(&nodes);
    return GDR_OK;
}

static enum gdr_status poly_segments(struct io_reader *r, struct gdr_input *in,
                                     int vertex_lines)
{
    struct poly_list list = {"segment", "segments", "segment count line", 0, 0, 0, "", 0};
    long n, nmark;
    int rc;
    enum gdr_status st;

    rc = io_reader_next(r);
    if (rc < 0)
        return r->err->status;
    if (rc == 0)
        return io_reader_fail(r, "the file ends before the segment count line "
                              "\"<# of segments> <# of boundary markers (0 or 1)>\"");
    if (r->nfields != 2)
        return io_reader_fail(r, "the segment count line has %d field%s; it needs 2: number "
                              "of segments, number of boundary markers (0 or 1)%s",
                              r->nfields, poly_plural(r->nfields),
                              vertex_lines > 0 && r->nfields > 2
                                  ? " (or are there more vertex lines than the header "
                                    "announces?)"
                                  : "");
    if ((st = io_reader_count(r, r->fields[0], "number of segments", IO_MAX_COUNT, &n)) !=
            GDR_OK ||
        (st = io_reader_count(r, r->fields[1], "number of segment boundary markers",
                              LONG_MAX, &nmark)) != GDR_OK)
        return st;
    if (nmark > 1)
        return io_reader_fail(r, "the number of segment boundary markers is %ld; it must "
                              "be 0 or 1", nmark);
    list.min_fields = list.max_fields = 3 + (int)nmark;
    snprintf(list.needs, sizeof list.needs, "the segment count line asks for %d (number, "
             "endpoint, endpoint%s)", list.max_fields, nmark ? ", boundary marker" : "");
    if ((st = poly_list_start(r, &list, n)) != GDR_OK)
        return st;
    for (int k = 0; k < n; k++) {
        long number;
        size_t grow;
        int *seg;

        if ((st = poly_record(r, in, &list, k, &number, &grow)) != GDR_OK)
            return st;
        if (grow != 0 &&
            ((st = poly_grow_ints(r, &in->segments, grow, 2)) != GDR_OK ||
             (nmark && (st = poly_grow_ints(r, &in->segment_markers, grow, 1)) != GDR_OK)))
            return st;
        seg = in->segments + 2 * (size_t)k;
        if ((st = poly_vertex_ref(r, r->fields[1], "segment", number, in, &seg[0])) !=
                GDR_OK ||
            (st = poly_vertex_ref(r, r->fields[2], "segment", number, in, &seg[1])) != GDR_OK)
            return st;
        if (nmark && (st = io_reader_marker(r, r->fields[3], "segment", number,
                                            &in->segment_markers[k])) != GDR_OK)
            return st;
    }
    in->nsegments = (int)n;
    return GDR_OK;
}

static enum gdr_status poly_holes(struct io_reader *r, struct gdr_input *in)
{
    struct poly_list list = {"hole", "holes", "hole count line", 0, 3, 3,
                             "it needs 3 (number, x, y)", 0};
    long n;
    int rc;
    enum gdr_status st;

    rc = io_reader_next(r);
    if (rc < 0)
        return r->err->status;
    if (rc == 0)
        return io_reader_fail(r, "the file ends before the hole count line (the holes "
                              "section follows the segments; write a line \"0\" if there "
                              "are no holes)");
    if (r->nfields != 1) {
        char more[128] = "";
        if (in->nsegments > 0)
            snprintf(more, sizeof more, " (or are there more segment lines than the %d the "
                     "segment count line announces?)", in->nsegments);
        return io_reader_fail(r, "the hole count line has %d fields; it needs 1: the "
                              "number of holes%s", r->nfields, more);
    }
    if ((st = io_reader_count(r, r->fields[0], "number of holes", IO_MAX_COUNT, &n)) != GDR_OK)
        return st;
    if ((st = poly_list_start(r, &list, n)) != GDR_OK)
        return st;
    for (int k = 0; k < n; k++) {
        long number;
        size_t grow;

        if ((st = poly_record(r, in, &list, k, &number, &grow)) != GDR_OK)
            return st;
        if (grow != 0 && (st = poly_grow_reals(r, &in->holes, grow, 2)) != GDR_OK)
            return st;
        if ((st = io_reader_real(r, r->fields[1], "hole", number, "x coordinate",
                                 &in->holes[2 * (size_t)k])) != GDR_OK ||
            (st = io_reader_real(r, r->fields[2], "hole", number, "y coordinate",
                                 &in->holes[2 * (size_t)k + 1])) != GDR_OK)
            return st;
    }
    in->nholes = (int)n;
    return GDR_OK;
}

static enum gdr_status poly_regions(struct io_reader *r, struct gdr_input *in)
{
    struct poly_list list = {"region", "regions", "region count line", 0, 4, 5,
                             "it needs 5 (number, x, y, attribute, maximum area), or 4 "
                             "(number, x, y, one value for both)", 0};
    long n;
    int rc;
    enum gdr_status st;

    rc = io_reader_next(r);
    if (rc <= 0)
        return rc < 0 ? r->err->status : GDR_OK; /* the section is optional */
    if (r->nfields != 1) {
        char more[128] = "";
        if (in->nholes > 0)
            snprintf(more, sizeof more, " (or are there more hole lines than the %d the "
                     "hole count line announces?)", in->nholes);
        return io_reader_fail(r, "the region count line has %d fields; it needs 1: the "
                              "number of regional attributes and/or area constraints%s",
                              r->nfields, more);
    }
    if ((st = io_reader_count(r, r->fields[0], "number of regions", IO_MAX_COUNT, &n)) !=
        GDR_OK)
        return st;
    if ((st = poly_list_start(r, &list, n)) != GDR_OK)
        return st;
    for (int k = 0; k < n; k++) {
        long number;
        size_t grow;
        double *reg;

        if ((st = poly_record(r, in, &list, k, &number, &grow)) != GDR_OK)
            return st;
        if (grow != 0 && (st = poly_grow_reals(r, &in->regions, grow, 4)) != GDR_OK)
            return st;
        reg = in->regions + 4 * (size_t)k;
        if ((st = io_reader_real(r, r->fields[1], "region", number, "x coordinate",
                                 &reg[0])) != GDR_OK ||
            (st = io_reader_real(r, r->fields[2], "region", number, "y coordinate",
                                 &reg[1])) != GDR_OK ||
            (st = io_reader_real(r, r->fields[3], "region", number,
                                 r->nfields == 5 ? "attribute" : "attribute/maximum area",
                                 &reg[2])) != GDR_OK)
            return st;
        if (r->nfields == 4)
            reg[3] = reg[2];
        else if ((st = io_reader_real(r, r->fields[4], "region", number, "maximum area",
                                      &reg[3])) != GDR_OK)
            return st;
    }
    in->nregions = (int)n;
    return io_reader_end(r, "a line after the last section (the region count line "
                         "announces %ld region%s; nothing may follow them)", n,
                         poly_plural(n));
}

enum gdr_status gdr_read_poly(FILE *stream, const char *name, struct gdr_input *in,
                              struct gdr_error *err)
{
    struct io_reader r;
    struct gdr_input own;
    int nmarkers = 0;
    enum gdr_status st;

    if (in == NULL)
        return io_fail(err, GDR_ERR_INTERNAL, "gdr_read_poly: NULL input");
    memset(&own, 0, sizeof own);
    /* a PSLG already in `in` is replaced */
    gdr_free(in->segments);
    gdr_free(in->segment_markers);
    gdr_free(in->holes);
    gdr_free(in->regions);
    in->segments = in->segment_markers = NULL;
    in->holes = in->regions = NULL;
    in->nsegments = in->nholes = in->nregions = 0;
    st = io_reader_begin(&r, stream, name, "gdr_read_poly", err);
    if (st == GDR_OK)
        st = io_read_vertices(&r, &own, &nmarkers);
    if (st == GDR_OK) {
        int vertex_lines = own.npoints;
        if ((st = poly_vertices(&r, in, &own)) == GDR_OK &&
            (st = poly_segments(&r, in, vertex_lines)) == GDR_OK &&
            (st = poly_holes(&r, in)) == GDR_OK)
            st = poly_regions(&r, in);
    }
    st = io_reader_close(&r, st);
    gdr_input_free(&own);
    if (st != GDR_OK)
        gdr_input_free(in);
    return st;
}

/* --- .ele -------------------------------------------------------------- */

static enum gdr_status ele_header(struct io_reader *r, long *n, long *corners, long *nattr)
{
    enum gdr_status st;

    if (r->nfields != 3)
        return io_reader_fail(r, "the header has %d field%s; it needs 3: number of "
                              "triangles, nodes per triangle (3 or 6), number of attributes",
                              r->nfields, poly_plural(r->nfields));
    if ((st = io_reader_count(r, r->fields[0], "number of triangles", IO_MAX_COUNT, n)) !=
            GDR_OK ||
        (st = io_reader_count(r, r->fields[1], "number of nodes per triangle", LONG_MAX,
                              corners)) != GDR_OK)
        return st;
    if (*corners != 3 && *corners != 6)
        return io_reader_fail(r, "the number of nodes per triangle is %ld; it must be 3 or 6",
                              *corners);
    return io_reader_count(r, r->fields[2], "number of attributes", IO_MAX_ATTRIBUTES, nattr);
}

/* The triangles of a .ele file, whose header line is the current line of r. */
static enum gdr_status ele_triangles(struct io_reader *r, struct gdr_input *in)
{
    struct poly_list list = {"triangle", "triangles", "header", 0, 0, 0, "", 0};
    long n, corners, nattr;
    char attrs[48] = "";
    enum gdr_status st;

    if ((st = ele_header(r, &n, &corners, &nattr)) != GDR_OK)
        return st;
    list.min_fields = list.max_fields = 1 + (int)corners + (int)nattr;
    if (nattr > 0)
        snprintf(attrs, sizeof attrs, ", %ld attribute%s", nattr, poly_plural(nattr));
    snprintf(list.needs, sizeof list.needs, "the header asks for %d (number, %ld nodes%s)",
             list.max_fields, corners, attrs);
    if ((st = poly_list_start(r, &list, n)) != GDR_OK)
        return st;
    for (int t = 0; t < n; t++) {
        long number;
        size_t grow;
        int *c;

        if ((st = poly_record(r, in, &list, t, &number, &grow)) != GDR_OK)
            return st;
        if (grow != 0 &&
            ((st = poly_grow_ints(r, &in->triangles, grow, (size_t)corners)) != GDR_OK ||
             (nattr > 0 && (st = poly_grow_reals(r, &in->triangle_attributes, grow,
                                                 (size_t)nattr)) != GDR_OK)))
            return st;
        c = in->triangles + (size_t)t * (size_t)corners;
        for (int k = 0; k < corners; k++)
            if ((st = poly_vertex_ref(r, r->fields[1 + k], "triangle", number, in, &c[k])) !=
                GDR_OK)
                return st;
        if (c[0] == c[1] || c[0] == c[2] || c[1] == c[2])
            return io_reader_fail(r, "triangle %ld uses vertex %s twice as a corner", number,
                                  c[0] == c[1] || c[0] == c[2] ? r->fields[1] : r->fields[2]);
        for (int a = 0; a < nattr; a++) {
            char what[32];
            snprintf(what, sizeof what, "attribute %d", a + 1);
            if ((st = io_reader_real(r, r->fields[1 + corners + a], "triangle", number, what,
                                     &in->triangle_attributes[(size_t)t * (size_t)nattr +
                                                              (size_t)a])) != GDR_OK)
                return st;
        }
    }
    if ((st = io_reader_end(r, "more triangle lines than the %ld the header announces", n)) !=
        GDR_OK)
        return st;
    in->ntriangles = (int)n;
    in->corners = (int)corners;
    in->ntriangle_attributes = (int)nattr;
    return GDR_OK;
}

/* A six-node mesh: keep the corners (and segment ends), drop the vertices
 * used only as extra nodes, and store 3 corners per triangle. */
static enum gdr_status ele_drop_extra_nodes(struct gdr_input *in, struct gdr_error *err)
{
    int n = in->npoints, nt = in->ntriangles, na = in->nattributes;
    int *num = gdr_malloc_array((size_t)n + 1, sizeof(int));
    int *tri = gdr_malloc_array((size_t)nt + 1, 3 * sizeof(int));
    if (num == NULL || tri == NULL) {
        gdr_free(num), gdr_free(tri);
        return io_fail(err, GDR_ERR_NOMEM, "out of memory");
    }
    for (int v = 0; v < n; v++)
        num[v] = 1; /* kept unless named as an extra node only */
    for (size_t k = 0; k < (size_t)nt; k++)
        for (int i = 3; i < 6; i++)
            num[in->triangles[6 * k + (size_t)i]] = 0;
    for (size_t k = 0; k < (size_t)nt; k++)
        for (int i = 0; i < 3; i++)
            num[in->triangles[6 * k + (size_t)i]] = 1;
    for (size_t k = 0; k < 2 * (size_t)in->nsegments && in->segments; k++)
        num[in->segments[k]] = 1;
    int kept = 0;
    for (int v = 0; v < n; v++) {
        int keep = num[v];
        num[v] = keep ? kept : -1;
        if (!keep)
            continue;
        in->points[2 * (size_t)kept] = in->points[2 * (size_t)v];
        in->points[2 * (size_t)kept + 1] = in->points[2 * (size_t)v + 1];
        if (na > 0 && in->attributes)
            memmove(in->attributes + (size_t)kept * na, in->attributes + (size_t)v * na,
                    (size_t)na * sizeof(double));
        if (in->point_markers)
            in->point_markers[kept] = in->point_markers[v];
        kept++;
    }
    for (size_t k = 0; k < (size_t)nt; k++)
        for (int i = 0; i < 3; i++)
            tri[3 * k + (size_t)i] = num[in->triangles[6 * k + (size_t)i]];
    for (size_t k = 0; k < 2 * (size_t)in->nsegments && in->segments; k++)
        in->segments[k] = num[in->segments[k]];
    gdr_free(in->triangles);
    in->triangles = tri;
    in->corners = 3;
    in->npoints = kept;
    gdr_free(num);
    return GDR_OK;
}

enum gdr_status gdr_read_ele(FILE *stream, const char *name, struct gdr_input *in,
                             struct gdr_error *err)
{
    struct io_reader r;
    enum gdr_status st;

    if (in == NULL)
        return io_fail(err, GDR_ERR_INTERNAL, "gdr_read_ele: NULL input");
    gdr_free(in->triangles);
    gdr_free(in->triangle_attributes);
    gdr_free(in->triangle_areas);
    in->triangles = NULL;
    in->triangle_attributes = in->triangle_areas = NULL;
    in->ntriangles = in->corners = in->ntriangle_attributes = 0;
    st = io_reader_begin(&r, stream, name, "gdr_read_ele", err);
    if (st == GDR_OK)
        st = ele_triangles(&r, in);
    st = io_reader_close(&r, st);
    if (st == GDR_OK && in->corners == 6)
        st = ele_drop_extra_nodes(in, err);
    if (st != GDR_OK)
        gdr_input_free(in);
    return st;
}

/* --- .area ------------------------------------------------------------- */

/* The bounds of a .area file, whose header line is the current line of r. */
static enum gdr_status area_bounds(struct io_reader *r, struct gdr_input *in)
{
    struct poly_list list = {"triangle", "triangles", "header", 0, 2, 2,
                             "it needs 2 (number, maximum area)", 0};
    long n;
    enum gdr_status st;

    if (r->nfields != 1)
        return io_reader_fail(r, "the header has %d fields; it needs 1: the number of "
                              "triangles", r->nfields);
    if ((st = io_reader_count(r, r->fields[0], "number of triangles", IO_MAX_COUNT, &n)) !=
        GDR_OK)
        return st;
    if (n != in->ntriangles)
        return io_reader_fail(r, "the file lists %ld triangle%s, but the mesh (the .ele "
                              "file) has %d; every triangle needs a maximum area", n,
                              poly_plural(n), in->ntriangles);
    if (n > 0 && (in->triangle_areas = gdr_malloc_array((size_t)n, sizeof(double))) == NULL)
        return poly_nomem(r); /* n is the .ele's count, already held in memory */
    if ((st = poly_list_start(r, &list, n)) != GDR_OK)
        return st;
    for (int t = 0; t < n; t++) {
        long number;

        if ((st = poly_record(r, in, &list, t, &number, NULL)) != GDR_OK)
            return st;
        if ((st = io_reader_real(r, r->fields[1], "triangle", number, "maximum area",
                                 &in->triangle_areas[t])) != GDR_OK)
            return st;
    }
    return io_reader_end(r, "more triangle lines than the %ld the header announces", n);
}

enum gdr_status gdr_read_area(FILE *stream, const char *name, struct gdr_input *in,
                              struct gdr_error *err)
{
    struct io_reader r;
    enum gdr_status st;

    if (in == NULL)
        return io_fail(err, GDR_ERR_INTERNAL, "gdr_read_area: NULL input");
    gdr_free(in->triangle_areas);
    in->triangle_areas = NULL;
    st = io_reader_begin(&r, stream, name, "gdr_read_area", err);
    if (st == GDR_OK)
        st = area_bounds(&r, in);
    st = io_reader_close(&r, st);
    if (st != GDR_OK)
        gdr_input_free(in);
    return st;
}
