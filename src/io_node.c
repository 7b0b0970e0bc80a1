/*
 * io_node.c - the .node reader, and the vertex section that .node and
 * .poly files have in common (io.h).  Number and line scanning and the
 * reader frame every format shares are in reader.c.
 *
 * The format is Triangle's: a header "<#vertices> <dimension=2> <#attributes>
 * <#markers 0|1>", then one line "<number> <x> <y> [attributes] [marker]"
 * per vertex.  '#' starts a comment anywhere; blank lines are skipped; fields
 * are separated by spaces and tabs (Triangle documents nothing else, so a
 * comma is an error); CRLF line ends read like LF.  Three faults of the
 * text itself get a message of their own, not a confusing one about the
 * first field they spoil: a UTF-8 byte-order mark at the start (refused,
 * not skipped: Triangle would not read such a file either, and saying so
 * lets the user fix it for every tool), CR-only (old Mac) line ends, which
 * make one long line, and a line over the IO_MAX_LINE limit.
 *
 * The reader is strict, since a silently misread file makes a wrong mesh:
 * every line has exactly the fields the header announces; numbers follow
 * the decimal syntax of io.h (no hex, inf, nan, nor overflow); the first
 * vertex is numbered 0 or 1 and every next one previous+1; the file holds
 * exactly the announced vertices.  Each fault is reported as
 * "<name>:<line>: <what is wrong>" with the 1-based physical line.
 *
 * Memory: counts above IO_MAX_COUNT are refused before anything is
 * allocated, and arrays grow geometrically as lines arrive (starting at no
 * more than 4096 vertices), so a header that lies about its count cannot
 * make gdr allocate more than the file really holds.
 *
 * A header with 0 vertices reads as an empty input; the mesher, not the
 * reader, refuses inputs with too few vertices.
 */
/* newlocale/uselocale, strerror_r, fdopen: POSIX.1-2008 (the Makefile sets it too) */
#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200809L
#endif
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "alloc.h"
#include "gdr.h"
#include "io.h"

#define IO_CHUNK 65536

void gdr_input_free(struct gdr_input *in)
{
    if (in == NULL)
        return;
    gdr_free(in->points);
    gdr_free(in->attributes);
    gdr_free(in->point_markers);
    gdr_free(in->segments);
    gdr_free(in->segment_markers);
    gdr_free(in->holes);
    gdr_free(in->regions);
    gdr_free(in->triangles);
    gdr_free(in->triangle_attributes);
    gdr_free(in->triangle_areas);
    memset(in, 0, sizeof *in);
}

/* --- the vertex section of .node and .poly ------------------------------ */

static enum gdr_status node_header(struct io_reader *r, struct gdr_input *in, int *nmarkers)
{
    char **f = r->fields;
    int nf = r->nfields;
    long n, dim, nattr, nmark;
    enum gdr_status st;

    if (nf != 4)
        return io_reader_fail(r, "the header has %d field%s; it needs 4: number of "
                              "vertices, dimension (2), number of attributes, number of "
                              "boundary markers (0 or 1)", nf, nf == 1 ? "" : "s");
    if ((st = io_reader_count(r, f[0], "number of vertices", IO_MAX_COUNT, &n)) != GDR_OK)
        return st;
    if ((st = io_reader_count(r, f[1], "dimension", LONG_MAX, &dim)) != GDR_OK)
        return st;
    if (dim != 2)
        return io_reader_fail(r, "the dimension is %ld; gdr meshes in two dimensions, so "
                              "it must be 2", dim);
    if ((st = io_reader_count(r, f[2], "number of attributes", IO_MAX_ATTRIBUTES, &nattr)) !=
        GDR_OK)
        return st;
    if ((st = io_reader_count(r, f[3], "number of boundary markers", LONG_MAX, &nmark)) !=
        GDR_OK)
        return st;
    if (nmark > 1)
        return io_reader_fail(r, "the number of boundary markers is %ld; it must be 0 or 1",
                              nmark);
    in->npoints = (int)n;
    in->nattributes = (int)nattr;
    *nmarkers = (int)nmark;
    return GDR_OK;
}

/* Make room for vertex number `count` (0-based); *capacity vertices fit now. */
static enum gdr_status node_grow(struct io_reader *r, struct gdr_input *in, int count,
                                 int nmarkers, int *capacity)
{
    size_t cap;
    void *p;

    if (count < *capacity)
        return GDR_OK;
    cap = *capacity ? 2 * (size_t)*capacity : 4096;
    if (cap > (size_t)in->npoints)
        cap = (size_t)in->npoints;
    /* sizes cannot overflow: cap <= IO_MAX_COUNT and nattributes <= IO_MAX_ATTRIBUTES */
    p = gdr_realloc(in->points, cap * 2 * sizeof(double));
    if (p == NULL)
        goto nomem;
    in->points = p;
    if (in->nattributes > 0) {
        p = gdr_realloc(in->attributes, cap * (size_t)in->nattributes * sizeof(double));
        if (p == NULL)
            goto nomem;
        in->attributes = p;
    }
    if (nmarkers) {
        p = gdr_realloc(in->point_markers, cap * sizeof(int));
        if (p == NULL)
            goto nomem;
        in->point_markers = p;
    }
    *capacity = (int)cap;
    return GDR_OK;
nomem:
    return io_fail(r->err, GDR_ERR_NOMEM, "out of memory reading %s (%d vertices)",
                   r->lines.name, in->npoints);
}

static enum gdr_status node_vertex(struct io_reader *r, struct gdr_input *in, int count,
                                   int nmarkers, int *capacity)
{
    char **f = r->fields;
    int nf = r->nfields, want = 3 + in->nattributes + nmarkers;
    long number;
    enum gdr_status st;
    int rc;

    rc = io_parse_long(f[0], -LONG_MAX, LONG_MAX, &number);
    if (rc == IO_NOT_NUMBER)
        return io_reader_fail(r, "the vertex number \"%s\" is not a whole number%s", f[0],
                              io_hint(f[0]));
    if (count == 0) {
        if (rc != 0 || (number != 0 && number != 1))
            return io_reader_fail(r, "the first vertex is numbered %s; it must be 0 or 1",
                                  f[0]);
        in->first_index = (int)number;
    } else if (rc != 0 || number != in->first_index + (long)count) {
        return io_reader_fail(r, "vertex numbered %s, expected %ld (vertices are numbered "
                              "consecutively)", f[0], in->first_index + (long)count);
    }
    if (nf != want) {
        char attrs[48] = "";
        if (in->nattributes == 1)
            snprintf(attrs, sizeof attrs, ", 1 attribute");
        else if (in->nattributes > 1)
            snprintf(attrs, sizeof attrs, ", %d attributes", in->nattributes);
        return io_reader_fail(r, "vertex %ld has %d field%s; the header asks for %d "
                              "(number, x, y%s%s)", number, nf, nf == 1 ? "" : "s", want,
                              attrs, nmarkers ? ", boundary marker" : "");
    }
    if ((st = node_grow(r, in, count, nmarkers, capacity)) != GDR_OK)
        return st;
    if ((st = io_reader_real(r, f[1], "vertex", number, "x coordinate",
                             &in->points[2 * count])) != GDR_OK ||
        (st = io_reader_real(r, f[2], "vertex", number, "y coordinate",
                             &in->points[2 * count + 1])) != GDR_OK)
        return st;
    for (int a = 0; a < in->nattributes; a++) {
        char what[32];
        snprintf(what, sizeof what, "attribute %d", a + 1);
        st = io_reader_real(r, f[3 + a], "vertex", number, what,
                            &in->attributes[(size_t)count * (size_t)in->nattributes +
                                            (size_t)a]);
        if (st != GDR_OK)
            return st;
    }
    if (nmarkers)
        return io_reader_marker(r, f[3 + in->nattributes], "vertex", number,
                                &in->point_markers[count]);
    return GDR_OK;
}

enum gdr_status io_read_vertices(struct io_reader *r, struct gdr_input *in, int *nmarkers)
{
    int capacity = 0;
    enum gdr_status st;

    if ((st = node_header(r, in, nmarkers)) != GDR_OK)
        return st;
    if ((st = io_reader_room(r, 3 + in->nattributes + *nmarkers)) != GDR_OK)
        return st;
    for (int count = 0; count < in->npoints; count++) {
        int rc = io_reader_next(r);
        if (rc < 0)
            return r->err->status;
        if (rc == 0)
            return io_reader_fail(r, "the file ends after %d of the %d vertices the header "
                                  "announces", count, in->npoints);
        if ((st = node_vertex(r, in, count, *nmarkers, &capacity)) != GDR_OK)
            return st;
    }
    return GDR_OK;
}

/* --- the .node reader -------------------------------------------------- */

enum gdr_status gdr_read_node(FILE *stream, const char *name, struct gdr_input *in,
                              struct gdr_error *err)
{
    struct io_reader r;
    int nmarkers = 0;
    enum gdr_status st;

    if (in == NULL)
        return io_fail(err, GDR_ERR_INTERNAL, "gdr_read_node: NULL input");
    memset(in, 0, sizeof *in);
    st = io_reader_begin(&r, stream, name, "gdr_read_node", err);
    if (st == GDR_OK)
        st = io_read_vertices(&r, in, &nmarkers);
    if (st == GDR_OK)
        st = io_reader_end(&r, "more vertex lines than the %d the header announces",
                           in->npoints);
    st = io_reader_close(&r, st);
    if (st != GDR_OK)
        gdr_input_free(in);
    return st;
}
