/*
 * io_vtk.c - the mesh as a VTK file, for ParaView, VisIt and meshio (--vtk).
 *
 * Three layouts of one content:
 *
 *   GDR_VTK_XML_BINARY  <base>.vtu: VTK XML UnstructuredGrid, version 1.0,
 *                       every DataArray in one <AppendedData encoding="raw">
 *                       block, each preceded by its byte count as a UInt64
 *                       (header_type="UInt64"), byte_order="LittleEndian".
 *   GDR_VTK_XML_ASCII   <base>.vtu with format="ascii" DataArrays.
 *   GDR_VTK_LEGACY      <base>.vtk: legacy "# vtk DataFile Version 3.0",
 *                       ASCII, DATASET UNSTRUCTURED_GRID.
 *
 * Content: the points as 3 components (z = 0, Float64); one VTK_TRIANGLE
 * (type 5) per triangle, with Int64 connectivity and offsets numbered from 0
 * whatever -z says (VTK has no other numbering); with -o2 one
 * VTK_QUADRATIC_TRIANGLE (type 22) instead, its nodes in VTK's order: the
 * corners, then the midpoints of edges 0-1, 1-2 and 2-0 (gdr's sixth,
 * fourth and fifth node); cell data "min_angle" (degrees),
 * "radius_edge" (circumradius over shortest edge), "area" and, when the mesh
 * carries triangle attributes, "region" (the first one); point data
 * "boundary_marker" (Int32) when the .node would carry markers,
 * "point_type" (UInt8: enum gdr_point_type, 0 input, 1-3 Type-A/B/C, 4 shell
 * split, 5 segment crossing, 6 -o2 midpoint node, 7 -s midpoint) and "attributes" (Float64,
 * one component per vertex attribute; in the legacy layout a FIELD array,
 * since SCALARS allow at most four components).
 *
 * Bytes are produced explicitly little-endian (not by fwrite of host
 * memory), numbers in text as "%.17g" in the C locale (io_out), so a file is
 * byte-identical from run to run.  The quality figures come from atan2 and
 * sqrt: identical on one machine, equal to the last bit or so across libms.
 *
 * The command line goes into an XML comment (with "--" broken up, as XML
 * requires, and anything that is not printable ASCII replaced by '?') and
 * into the title line of the legacy format (which allows no comments).
 * Output goes through io_out like every writer: complete or not at all.
 */
#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200809L
#endif
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "alloc.h"
#include "gdr.h"
#include "geom.h"
#include "io.h"

#define VTK_TRIANGLE 5
#define VTK_QUADRATIC_TRIANGLE 22

/* VTK node k of a six-node cell is gdr's node vtk_node6[k]: gdr's k-th
 * extra node lies opposite corner k, VTK's on the edge from corner k. */
static const int vtk_node6[6] = {0, 1, 2, 5, 3, 4};

/* The arrays of the file, in the order they are written. */
enum vtk_array {
    VTK_A_MARKER,
    VTK_A_POINT_TYPE,
    VTK_A_ATTRIBUTES,
    VTK_A_MIN_ANGLE,
    VTK_A_RADIUS_EDGE,
    VTK_A_AREA,
    VTK_A_REGION,
    VTK_A_POINTS,
    VTK_A_CONNECTIVITY,
    VTK_A_OFFSETS,
    VTK_A_TYPES,
    VTK_NARRAYS
};

enum vtk_kind { VTK_F64, VTK_I32, VTK_I64, VTK_U8 };

static const struct {
    const char *name;       /* NULL: the points */
    enum vtk_kind kind;
    int components;         /* NumberOfComponents */
    int width;              /* values per point or triangle */
    int per_cell;           /* 1: per triangle, 0: per point */
} vtk_arrays[VTK_NARRAYS] = {
    {"boundary_marker", VTK_I32, 1, 1, 0},
    {"point_type", VTK_U8, 1, 1, 0},
    {"attributes", VTK_F64, 1, 1, 0}, /* components: the vertex attributes */
    {"min_angle", VTK_F64, 1, 1, 1},
    {"radius_edge", VTK_F64, 1, 1, 1},
    {"area", VTK_F64, 1, 1, 1},
    {"region", VTK_F64, 1, 1, 1},
    {NULL, VTK_F64, 3, 3, 0},
    {"connectivity", VTK_I64, 1, 3, 1},
    {"offsets", VTK_I64, 1, 1, 1},
    {"types", VTK_U8, 1, 1, 1},
};

static const char *const vtk_xml_type[] = {"Float64", "Int32", "Int64", "UInt8"};
static const char *const vtk_legacy_type[] = {"double", "int", "long", "unsigned_char"};
static const int vtk_size[] = {8, 4, 8, 1};

struct vtk_job {
    const struct gdr_mesh *m;
    int nodes;              /* per cell: 3, or 6 with -o2 */
    double *quality;        /* 3 per triangle: min angle, radius-edge, area */
    int present[VTK_NARRAYS];
};

/* One value of array a at flat index j: a double or an integer. */
static void vtk_value(const struct vtk_job *job, int a, size_t j, double *d, int64_t *n)
{
    const struct gdr_mesh *m = job->m;
    *d = 0.0;
    *n = 0;
    switch (a) {
    case VTK_A_MARKER:
        *n = m->point_markers[j];
        break;
    case VTK_A_POINT_TYPE:
        *n = m->point_types[j];
        break;
    case VTK_A_ATTRIBUTES:
        *d = m->attributes[j];
        break;
    case VTK_A_MIN_ANGLE:
    case VTK_A_RADIUS_EDGE:
    case VTK_A_AREA:
        *d = job->quality[3 * j + (size_t)(a - VTK_A_MIN_ANGLE)];
        break;
    case VTK_A_REGION:
        *d = m->triangle_attributes[j * (size_t)m->ntriangle_attributes];
        break;
    case VTK_A_POINTS:
        *d = j % 3 == 2 ? 0.0 : m->points[2 * (j / 3) + j % 3];
        break;
    case VTK_A_CONNECTIVITY:
        if (job->nodes == 6)
            *n = m->triangles[(j / 6) * (size_t)m->corners + (size_t)vtk_node6[j % 6]];
        else
            *n = m->triangles[(j / 3) * (size_t)m->corners + j % 3];
        break;
    case VTK_A_OFFSETS:
        *n = job->nodes * ((int64_t)j + 1);
        break;
    default:
        *n = job->nodes == 6 ? VTK_QUADRATIC_TRIANGLE : VTK_TRIANGLE;
        break;
    }
}

/* Values per point or triangle of array a. */
static int vtk_width(const struct vtk_job *job, int a)
{
    if (a == VTK_A_ATTRIBUTES)
        return job->m->nattributes;
    return a == VTK_A_CONNECTIVITY ? job->nodes : vtk_arrays[a].width;
}

static int vtk_components(const struct vtk_job *job, int a)
{
    return a == VTK_A_ATTRIBUTES ? job->m->nattributes : vtk_arrays[a].components;
}

static size_t vtk_count(const struct vtk_job *job, int a)
{
    size_t tuples = (size_t)(vtk_arrays[a].per_cell ? job->m->ntriangles : job->m->npoints);
    return tuples * (size_t)vtk_width(job, a);
}

/* Min angle (degrees), circumradius / shortest edge, and area of each
 * triangle.  Angles by atan2(|cross|, dot): accurate even when tiny. */
static void vtk_quality(const struct gdr_mesh *m, double *q)
{
    const double rad = 180.0 / GEOM_PI;
    for (int t = 0; t < m->ntriangles; t++) {
        const int *c = m->triangles + (size_t)t * (size_t)m->corners;
        double len[3], minangle = 180.0, shortest;
        for (int k = 0; k < 3; k++) {
            const double *p = m->points + 2 * (size_t)c[k];
            const double *u = m->points + 2 * (size_t)c[(k + 1) % 3];
            const double *v = m->points + 2 * (size_t)c[(k + 2) % 3];
            double ux = u[0] - p[0], uy = u[1] - p[1], vx = v[0] - p[0], vy = v[1] - p[1];
            double angle = geom_angle(ux, uy, vx, vy) * rad;
            if (angle < minangle)
                minangle = angle;
            len[k] = hypot(u[0] - v[0], u[1] - v[1]); /* the edge opposite corner k */
        }
        const double *a = m->points + 2 * (size_t)c[0];
        const double *b = m->points + 2 * (size_t)c[1];
        const double *e = m->points + 2 * (size_t)c[2];
        double cross = (b[0] - a[0]) * (e[1] - a[1]) - (b[1] - a[1]) * (e[0] - a[0]);
        shortest = fmin(len[0], fmin(len[1], len[2]));
        /* R = abc / (4 area) = abc / (2 |cross|) */
        double ratio = len[0] * len[1] * len[2] / (2.0 * fabs(cross)) / shortest;
        if (!isfinite(ratio)) /* a degenerate triangle: no valid mesh has one */
            ratio = DBL_MAX;
        q[3 * (size_t)t] = minangle;
        q[3 * (size_t)t + 1] = ratio;
        q[3 * (size_t)t + 2] = 0.5 * fabs(cross);
    }
}

/* --- writing values ----------------------------------------------------- */

static void vtk_bytes(struct io_out *o, const unsigned char *b, size_t n)
{
    if (o->error != 0)
        return;
    errno = 0;
    if (fwrite(b, 1, n, o->f) != n)
        o->error = errno ? errno : EIO;
}

static void vtk_le(struct io_out *o, uint64_t v, int size)
{
    unsigned char b[8];
    for (int i = 0; i < size; i++)
        b[i] = (unsigned char)(v >> (8 * i));
    vtk_bytes(o, b, (size_t)size);
}

static void vtk_binary_array(struct io_out *o, const struct vtk_job *job, int a)
{
    size_t n = vtk_count(job, a);
    enum vtk_kind kind = vtk_arrays[a].kind;
    vtk_le(o, (uint64_t)n * (uint64_t)vtk_size[kind], 8);
    for (size_t j = 0; j < n && o->error == 0; j++) {
        double d;
        int64_t v;
        uint64_t bits;
        vtk_value(job, a, j, &d, &v);
        if (kind == VTK_F64) {
            memcpy(&bits, &d, sizeof bits);
            vtk_le(o, bits, 8);
        } else {
            vtk_le(o, (uint64_t)v, vtk_size[kind]);
        }
    }
}

/* Values as text, one tuple per line (points and connectivity) or six to a
 * line, each line opened with `indent`. */
static void vtk_text_array(struct io_out *o, const struct vtk_job *job, int a,
                           const char *indent)
{
    size_t n = vtk_count(job, a);
    size_t per_line = vtk_width(job, a) > 1 ? (size_t)vtk_width(job, a) : 6;
    for (size_t j = 0; j < n && o->error == 0; j++) {
        double d;
        int64_t v;
        const char *sep = j % per_line == 0 ? indent : " ";
        vtk_value(job, a, j, &d, &v);
        if (vtk_arrays[a].kind == VTK_F64)
            io_out_real(o, sep, d);
        else
            io_out_printf(o, "%s%lld", sep, (long long)v);
        if (j % per_line == per_line - 1 || j + 1 == n)
            io_out_printf(o, "\n");
    }
}

/* The command line as text safe in an XML comment or a legacy title. */
static void vtk_command(struct io_out *o, const char *s, size_t max, int xml)
{
    char prev = ' ';
    for (size_t i = 0; s[i] != '\0' && i < max; i++) {
        char ch = s[i] >= 0x20 && s[i] < 0x7f ? s[i] : '?';
        if (xml && ch == '-' && prev == '-')
            io_out_printf(o, " ");
        io_out_printf(o, "%c", ch);
        prev = ch;
    }
}

/* --- the two XML layouts ------------------------------------------------ */

static void vtk_xml_array(struct io_out *o, const struct vtk_job *job, int a, int binary,
                          uint64_t *offset)
{
    enum vtk_kind kind = vtk_arrays[a].kind;
    io_out_printf(o, "        <DataArray type=\"%s\"", vtk_xml_type[kind]);
    if (vtk_arrays[a].name != NULL)
        io_out_printf(o, " Name=\"%s\"", vtk_arrays[a].name);
    if (vtk_components(job, a) > 1)
        io_out_printf(o, " NumberOfComponents=\"%d\"", vtk_components(job, a));
    if (binary) {
        io_out_printf(o, " format=\"appended\" offset=\"%llu\"/>\n",
                      (unsigned long long)*offset);
        *offset += 8 + (uint64_t)vtk_count(job, a) * (uint64_t)vtk_size[kind];
        return;
    }
    io_out_printf(o, " format=\"ascii\">\n");
    vtk_text_array(o, job, a, "          ");
    io_out_printf(o, "        </DataArray>\n");
}

static void vtk_write_xml(struct io_out *o, const struct vtk_job *job, int binary,
                          const char *generated_by)
{
    static const struct {
        const char *section;
        int first, last;
    } sections[] = {
        {"PointData", VTK_A_MARKER, VTK_A_ATTRIBUTES},
        {"CellData", VTK_A_MIN_ANGLE, VTK_A_REGION},
        {"Points", VTK_A_POINTS, VTK_A_POINTS},
        {"Cells", VTK_A_CONNECTIVITY, VTK_A_TYPES},
    };
    uint64_t offset = 0;

    io_out_printf(o, "<?xml version=\"1.0\"?>\n");
    if (generated_by != NULL) {
        io_out_printf(o, "<!-- Generated by ");
        vtk_command(o, generated_by, (size_t)-1, 1);
        io_out_printf(o, " -->\n");
    }
    io_out_printf(o, "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
                     "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
                     "  <UnstructuredGrid>\n"
                     "    <Piece NumberOfPoints=\"%d\" NumberOfCells=\"%d\">\n",
                  job->m->npoints, job->m->ntriangles);
    for (size_t s = 0; s < sizeof sections / sizeof sections[0]; s++) {
        const char *section = sections[s].section;
        int any = 0;
        for (int a = sections[s].first; a <= sections[s].last; a++)
            any |= job->present[a];
        if (!any)
            continue;
        if (s == 0)
            io_out_printf(o, "      <%s Scalars=\"%s\">\n", section,
                          vtk_arrays[job->present[VTK_A_MARKER] ? VTK_A_MARKER
                                                                : VTK_A_POINT_TYPE].name);
        else if (s == 1)
            io_out_printf(o, "      <%s Scalars=\"min_angle\">\n", section);
        else
            io_out_printf(o, "      <%s>\n", section);
        for (int a = sections[s].first; a <= sections[s].last; a++)
            if (job->present[a])
                vtk_xml_array(o, job, a, binary, &offset);
        io_out_printf(o, "      </%s>\n", section);
    }
    io_out_printf(o, "    </Piece>\n  </UnstructuredGrid>\n");
    if (binary) {
        io_out_printf(o, "  <AppendedData encoding=\"raw\">\n   _");
        for (int a = 0; a < VTK_NARRAYS; a++)
            if (job->present[a])
                vtk_binary_array(o, job, a);
        io_out_printf(o, "\n  </AppendedData>\n");
    }
    io_out_printf(o, "</VTKFile>\n");
}

/* --- the legacy layout -------------------------------------------------- */

static void vtk_legacy_scalars(struct io_out *o, const struct vtk_job *job, int a)
{
    if (!job->present[a])
        return;
    io_out_printf(o, "SCALARS %s %s 1\nLOOKUP_TABLE default\n", vtk_arrays[a].name,
                  vtk_legacy_type[vtk_arrays[a].kind]);
    vtk_text_array(o, job, a, "");
}

static void vtk_write_legacy(struct io_out *o, const struct vtk_job *job,
                             const char *generated_by)
{
    const struct gdr_mesh *m = job->m;

    /* the title line holds at most 256 characters */
    io_out_printf(o, "# vtk DataFile Version 3.0\n");
    if (generated_by != NULL) {
        io_out_printf(o, "Generated by ");
        vtk_command(o, generated_by, 200, 0);
        io_out_printf(o, "\n");
    } else {
        io_out_printf(o, "gdr mesh\n");
    }
    io_out_printf(o, "ASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS %d double\n", m->npoints);
    vtk_text_array(o, job, VTK_A_POINTS, "");
    io_out_printf(o, "CELLS %d %lld\n", m->ntriangles, (job->nodes + 1LL) * m->ntriangles);
    for (int t = 0; t < m->ntriangles && o->error == 0; t++) {
        const int *c = m->triangles + (size_t)t * (size_t)m->corners;
        if (job->nodes == 6)
            io_out_printf(o, "6 %d %d %d %d %d %d\n", c[0], c[1], c[2], c[5], c[3], c[4]);
        else
            io_out_printf(o, "3 %d %d %d\n", c[0], c[1], c[2]);
    }
    io_out_printf(o, "CELL_TYPES %d\n", m->ntriangles);
    for (int t = 0; t < m->ntriangles && o->error == 0; t++)
        io_out_printf(o, "%d\n", job->nodes == 6 ? VTK_QUADRATIC_TRIANGLE : VTK_TRIANGLE);
    io_out_printf(o, "CELL_DATA %d\n", m->ntriangles);
    for (int a = VTK_A_MIN_ANGLE; a <= VTK_A_REGION; a++)
        vtk_legacy_scalars(o, job, a);
    if (job->present[VTK_A_MARKER] || job->present[VTK_A_POINT_TYPE] ||
        job->present[VTK_A_ATTRIBUTES]) {
        io_out_printf(o, "POINT_DATA %d\n", m->npoints);
        vtk_legacy_scalars(o, job, VTK_A_MARKER);
        vtk_legacy_scalars(o, job, VTK_A_POINT_TYPE);
        if (job->present[VTK_A_ATTRIBUTES]) {
            /* any number of components: a field array, not SCALARS (1-4) */
            io_out_printf(o, "FIELD FieldData 1\nattributes %d %d double\n", m->nattributes,
                          m->npoints);
            vtk_text_array(o, job, VTK_A_ATTRIBUTES, "");
        }
    }
}

/* --- entry points ------------------------------------------------------- */

enum gdr_status gdr_write_vtk(const char *base, const struct gdr_mesh *m,
                              const struct gdr_options *opts, enum gdr_vtk_format format,
                              const char *generated_by, struct gdr_error *err)
{
    struct vtk_job job;
    struct io_out o;
    enum gdr_status st;
    const char *ext = format == GDR_VTK_LEGACY ? ".vtk" : ".vtu";

    if (format != GDR_VTK_XML_BINARY && format != GDR_VTK_XML_ASCII &&
        format != GDR_VTK_LEGACY)
        return io_fail(err, GDR_ERR_USAGE, "cannot write %s%s: unknown VTK format %d", base,
                       ext, (int)format);
    if (m->npoints < 0 || (m->npoints > 0 && m->points == NULL) || m->ntriangles < 0 ||
        (m->ntriangles > 0 && m->triangles == NULL) || (m->corners != 3 && m->corners != 6) ||
        m->ntriangle_attributes < 0 ||
        (m->ntriangle_attributes > 0 && m->ntriangles > 0 && m->triangle_attributes == NULL))
        return io_fail(err, GDR_ERR_INTERNAL, "cannot write %s%s: the mesh has inconsistent "
                       "arrays", base, ext);
    for (size_t i = 0; i < (size_t)m->ntriangles; i++)
        for (size_t k = 0; k < (size_t)m->corners; k++) {
            int v = m->triangles[i * (size_t)m->corners + k];
            if (v < 0 || v >= m->npoints)
                return io_fail(err, GDR_ERR_INTERNAL, "cannot write %s%s: the mesh has a "
                               "triangle corner that is not a vertex", base, ext);
        }

    memset(&job, 0, sizeof job);
    job.m = m;
    job.nodes = m->corners;
    for (int a = 0; a < VTK_NARRAYS; a++)
        job.present[a] = 1;
    job.present[VTK_A_MARKER] = m->point_markers != NULL && !(opts != NULL && opts->no_markers);
    job.present[VTK_A_REGION] = m->ntriangle_attributes > 0;
    job.present[VTK_A_POINT_TYPE] = m->point_types != NULL;
    job.present[VTK_A_ATTRIBUTES] = m->nattributes > 0 && m->attributes != NULL;
    job.quality = gdr_malloc(3 * (size_t)m->ntriangles * sizeof *job.quality + 1);
    if (job.quality == NULL)
        return io_fail(err, GDR_ERR_NOMEM, "out of memory writing %s%s", base, ext);
    vtk_quality(m, job.quality);

    if ((st = io_out_open(&o, base, ext, err)) == GDR_OK) {
        if (format == GDR_VTK_LEGACY)
            vtk_write_legacy(&o, &job, generated_by);
        else
            vtk_write_xml(&o, &job, format == GDR_VTK_XML_BINARY, generated_by);
        st = io_out_close(&o, err);
    }
    gdr_free(job.quality);
    return st;
}
