/*
 * render.c - the mesh as a PNG image (--png), drawn offscreen with OSMesa.
 *
 * Picture.  Triangles are filled by the colour of their smallest angle on a
 * viridis-like map (0 degrees dark purple .. 60 degrees yellow; the anchors
 * are the published viridis colours, interpolated linearly in sRGB), or,
 * with colour_by_region, by a pastel colour per distinct value of the first
 * triangle attribute (-A regions).  Every edge is drawn thin and dark grey
 * (left out when the median edge is under 5 pixels on screen, where edges
 * would only grey the picture),
 * the subsegments of the PSLG (mesh->segments) and the boundary of the
 * mesh bold and black with round joins (so a point set's hull is outlined
 * too); holes and the outside are never drawn, so they stay white.  On the
 * right sits a legend: in quality mode a colour bar from 0 to 60 degrees
 * with a histogram of the smallest angles of all the triangles (not only
 * those in view) beside it and the angle bound, when one is given, marked
 * as theta; in region mode one swatch per region (at most 16).  The caption
 * (the caller's text, UTF-8 with the degree sign and theta understood) runs
 * under the mesh.  Line widths and text scale with the image (1 unit =
 * min(W/1600, H/1200)) and with the density of the mesh on screen.
 *
 * The zone (po->zone, the boundary zone an -Mz run followed) is drawn over
 * the fills and under the edges, in world coordinates like the mesh: its
 * band (the dark pixels of an image, the points within the half-width of
 * polylines) tinted 40% towards magenta, inside the holes and outside the
 * domain too, and its centre line (the polylines, or the image's ridge
 * points joined between adjacent pixels) opaque red, a little bolder than
 * the boundary.  Edges that run along the line show as a dark core in it.
 * Without a zone not a pixel changes.
 *
 * Layout.  Margins of 36 units; the mesh, the legend beside it and the
 * caption below are centred as one group, and the plot box is the world
 * window at one scale for x and y, so shapes are never distorted.
 *
 * Geometry.  The world window is the view (po->view) or the bounding box
 * of the vertices (a degenerate box becomes a square about its centre).
 * With a view, drawing is cut at the window's edge and a hairline frame
 * says so.  A world point (x, y) lands at pixel
 * position (X, Y) = (X0 + (x - x0) s, Y0 - (y - y0) s), Y downwards, where
 * pixel (i, j) covers [i, i+1) x [j, j+1).  The PNG records this mapping in
 * a tEXt chunk "gdr:window" = "x0 y0 x1 y1 X0 Y0 X1 Y1" (world corners
 * (x0, y0), (x1, y1) and their pixel positions), so scripts and tests need
 * not repeat the layout arithmetic.  Coordinates are mapped in double on
 * the CPU and triangles are clipped to the plot area in double before they
 * become floats, so a deep zoom on a mesh with large coordinates stays
 * exact to a fraction of a pixel.
 *
 * Everything, text included, is drawn as filled triangles: lines are
 * rectangles, joins and dots are discs, and the built-in font is a 5 x 9
 * bitmap (our own glyphs) whose lit cells are joined by strokes, so text
 * comes out smooth at any size instead of blocky.  The scene is rendered by
 * OSMesa (legacy GL 1.x vertex arrays, no depth buffer, no dithering, no
 * blending but the zone's tint) at S = 2..4 times the size in each
 * direction and box-filtered down here, with integer rounding: the
 * anti-aliasing is ours and the output is byte-for-byte the same on every
 * run.  libpng writes it with a fixed zlib level and no tIME chunk.
 *
 * OSMesa is loaded only to draw: it pulls in libLLVM, which linked into
 * gdr cost every run ~50 MB and tens of milliseconds before main, even
 * `gdr -h`.  render_draw dlopens libOSMesa.so.8 (the soname; libOSMesa.so,
 * the -dev symlink, as a fallback) with RTLD_LOCAL and looks up every
 * OSMesa and GL function used here into a struct render_gl on its stack;
 * the GL calls go through that table, so they resolve inside OSMesa's own
 * dependency tree and never to a libGL the process may have loaded (that
 * draws black images; so never link -lGL).  Missing at run time, --png is
 * GDR_ERR_UNIMPLEMENTED naming the package (libosmesa6).  The headers are
 * still needed to build (types and constants).  libpng is loaded the same
 * way (render_png_open, libpng16.so.16), so that a run that draws nothing
 * maps neither it nor libz.
 * The handle is opened RTLD_NODELETE: dlclose after each image drops our
 * reference but OSMesa stays mapped, so a second image reloads nothing and
 * OSMesa's never-freed list (below) is still traced to libOSMesa.so at
 * exit (unmapped, LeakSanitizer names a wrong library for those frames and
 * the suppression misses).
 *
 * OSMesa's current context is per thread; it is created, made current and
 * destroyed inside gdr_write_png, so the library keeps no state between
 * calls.  (OSMesa itself keeps the framebuffers it makes in a list that is
 * reused and never freed, about 500 bytes a process; LeakSanitizer runs
 * suppress it with tests/lsan_osmesa.supp.)
 *
 * Built without GDR_HAVE_PNG (no OSMesa headers or libpng), gdr_write_png
 * says exactly what to install.
 */
#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200809L
#endif
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "alloc.h"
#include "gdr.h"
#include "geom.h"
#include "io.h"

#define RENDER_DEFAULT_WIDTH 1600
#define RENDER_DEFAULT_HEIGHT 1200
#define RENDER_MIN_SIZE 16
#define RENDER_MAX_SIZE 16384

void gdr_png_options_init(struct gdr_png_options *po)
{
    memset(po, 0, sizeof *po);
    po->width = RENDER_DEFAULT_WIDTH;
    po->height = RENDER_DEFAULT_HEIGHT;
    po->caption = NULL;
}

#ifndef GDR_HAVE_PNG

enum gdr_status gdr_write_png(const char *base, const struct gdr_mesh *m,
                              const struct gdr_png_options *po, struct gdr_error *err)
{
    (void)base;
    (void)m;
    (void)po;
    return io_fail(err, GDR_ERR_UNIMPLEMENTED,
                   "--png: gdr was built without image support: install libosmesa6-dev and "
                   "libpng-dev (Debian/Ubuntu) and rebuild");
}

#else /* GDR_HAVE_PNG */

#include <GL/osmesa.h>
#include <dlfcn.h>
#include <png.h>
#include <setjmp.h>

/* --- OSMesa, loaded at run time ------------------------------------------ */

/* Every OSMesa and GL entry point the renderer calls: X(return, name, params). */
#define RENDER_GL_FUNCS(X)                                                           \
    X(OSMesaContext, OSMesaCreateContextExt, (GLenum, GLint, GLint, GLint, OSMesaContext)) \
    X(GLboolean, OSMesaMakeCurrent, (OSMesaContext, void *, GLenum, GLsizei, GLsizei)) \
    X(void, OSMesaPixelStore, (GLint, GLint))                                        \
    X(void, OSMesaDestroyContext, (OSMesaContext))                                   \
    X(void, glViewport, (GLint, GLint, GLsizei, GLsizei))                            \
    X(void, glMatrixMode, (GLenum))                                                  \
    X(void, glLoadIdentity, (void))                                                  \
    X(void, glOrtho, (GLdouble, GLdouble, GLdouble, GLdouble, GLdouble, GLdouble))   \
    X(void, glDisable, (GLenum))                                                     \
    X(void, glColorMask, (GLboolean, GLboolean, GLboolean, GLboolean))               \
    X(void, glBlendFunc, (GLenum, GLenum))                                           \
    X(void, glEnable, (GLenum))                                                      \
    X(void, glShadeModel, (GLenum))                                                  \
    X(void, glEnableClientState, (GLenum))                                           \
    X(void, glClearColor, (GLclampf, GLclampf, GLclampf, GLclampf))                  \
    X(void, glClear, (GLbitfield))                                                   \
    X(void, glScissor, (GLint, GLint, GLsizei, GLsizei))                             \
    X(void, glFinish, (void))                                                        \
    X(void, glVertexPointer, (GLint, GLenum, GLsizei, const GLvoid *))               \
    X(void, glColorPointer, (GLint, GLenum, GLsizei, const GLvoid *))                \
    X(void, glDrawArrays, (GLenum, GLint, GLsizei))

struct render_gl {
    void *lib; /* the dlopen handle */
#define RENDER_GL_FIELD(ret, name, params) ret(*name) params;
    RENDER_GL_FUNCS(RENDER_GL_FIELD)
#undef RENDER_GL_FIELD
};

/* The library names tried in turn: the runtime soname, then the -dev link. */
static const char *const render_gl_libs[] = {"libOSMesa.so.8", "libOSMesa.so"};

/* Load OSMesa into gl.  On failure gl->lib is NULL and err says what to install. */
static enum gdr_status render_gl_open(struct render_gl *gl, struct gdr_error *err)
{
    char why[300] = "";
    const char *name = NULL, *e;

    memset(gl, 0, sizeof *gl);
    for (size_t i = 0; i < sizeof render_gl_libs / sizeof *render_gl_libs; i++) {
        name = render_gl_libs[i];
        gl->lib = dlopen(name, RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
        if (gl->lib != NULL)
            break;
        e = dlerror();
        if (i == 0) /* the soname's failure says most */
            snprintf(why, sizeof why, "%s", e != NULL ? e : "not found");
    }
    if (gl->lib == NULL)
        return io_fail(err, GDR_ERR_UNIMPLEMENTED,
                       "--png: cannot load %s (%s): install libosmesa6 (Debian/Ubuntu) "
                       "to draw images",
                       render_gl_libs[0], why);
    /* POSIX guarantees a function's dlsym pointer converts to its type */
#define RENDER_GL_LOAD(ret, fn, params)                                                \
    if ((gl->fn = (ret(*) params)dlsym(gl->lib, #fn)) == NULL) {                       \
        dlclose(gl->lib);                                                              \
        gl->lib = NULL;                                                                \
        return io_fail(err, GDR_ERR_UNIMPLEMENTED,                                     \
                       "--png: %s has no %s: install libosmesa6 (Debian/Ubuntu) to "  \
                       "draw images",                                                  \
                       name, #fn);                                                     \
    }
    RENDER_GL_FUNCS(RENDER_GL_LOAD)
#undef RENDER_GL_LOAD
    return GDR_OK;
}

/* --- colours ------------------------------------------------------------ */

struct render_rgb {
    unsigned char r, g, b;
};

/* Viridis at t = 0, 1/8, ..., 1 (the published anchor colours). */
static const struct render_rgb render_viridis[9] = {
    {0x44, 0x01, 0x54}, {0x47, 0x2c, 0x7a}, {0x3b, 0x51, 0x8b},
    {0x2c, 0x71, 0x8e}, {0x21, 0x90, 0x8d}, {0x27, 0xad, 0x81},
    {0x5c, 0xc8, 0x63}, {0xaa, 0xdc, 0x32}, {0xfd, 0xe7, 0x25},
};

/* Region colours: light, distinct, and dark grey edges read on all of them. */
static const struct render_rgb render_pastel[10] = {
    {0xa6, 0xce, 0xe3}, {0xfd, 0xbf, 0x6f}, {0xb2, 0xdf, 0x8a}, {0xfb, 0x9a, 0x99},
    {0xca, 0xb2, 0xd6}, {0xff, 0xff, 0x99}, {0x8d, 0xd3, 0xc7}, {0xe5, 0xc4, 0x94},
    {0xbc, 0xbd, 0xdc}, {0xd9, 0xd9, 0xd9},
};

static const struct render_rgb render_edge = {58, 58, 58};
static const struct render_rgb render_black = {0, 0, 0};
static const struct render_rgb render_ink = {34, 34, 34};
static const struct render_rgb render_grey = {150, 150, 150};
/* The zone (-Mz): a tint for its band, a colour for its centre line; on the
 * viridis and pastel fills, the edges and white, neither occurs. */
static const struct render_rgb render_zone_tint = {255, 0, 170};
static const struct render_rgb render_zone_colour = {230, 20, 20};

static unsigned char render_mix(unsigned char a, unsigned char b, double t)
{
    double v = a + (b - a) * t;
    return (unsigned char)lround(v < 0 ? 0 : v > 255 ? 255 : v);
}

/* The map at angle `deg` in [0, 60]. */
static struct render_rgb render_viridis_at(double deg)
{
    double t = (deg / 60.0) * 8.0;
    int i;
    struct render_rgb c;

    if (!(t > 0))
        return render_viridis[0];
    if (t >= 8)
        return render_viridis[8];
    i = (int)t;
    t -= i;
    c.r = render_mix(render_viridis[i].r, render_viridis[i + 1].r, t);
    c.g = render_mix(render_viridis[i].g, render_viridis[i + 1].g, t);
    c.b = render_mix(render_viridis[i].b, render_viridis[i + 1].b, t);
    return c;
}

/* --- the batch: filled triangles on their way to GL ---------------------- */

#define RENDER_BATCH 24576 /* vertices; a multiple of 3 */

struct render_batch {
    const struct render_gl *gl;
    float xy[2 * RENDER_BATCH];
    unsigned char rgba[4 * RENDER_BATCH];
    int n;
    unsigned char alpha;            /* of every vertex: 255 but for the zone's marks */
};

static void render_flush(struct render_batch *b)
{
    if (b->n == 0)
        return;
    b->gl->glVertexPointer(2, GL_FLOAT, 0, b->xy);
    b->gl->glColorPointer(4, GL_UNSIGNED_BYTE, 0, b->rgba);
    b->gl->glDrawArrays(GL_TRIANGLES, 0, b->n);
    b->n = 0;
}

static void render_vertex(struct render_batch *b, double x, double y, struct render_rgb c)
{
    b->xy[2 * b->n] = (float)x;
    b->xy[2 * b->n + 1] = (float)y;
    b->rgba[4 * b->n] = c.r;
    b->rgba[4 * b->n + 1] = c.g;
    b->rgba[4 * b->n + 2] = c.b;
    b->rgba[4 * b->n + 3] = b->alpha;
    b->n++;
}

/* One triangle with a colour per corner (GL interpolates between them). */
static void render_tri3(struct render_batch *b, const double *p, const double *q,
                        const double *r, struct render_rgb cp, struct render_rgb cq,
                        struct render_rgb cr)
{
    if (b->n + 3 > RENDER_BATCH)
        render_flush(b);
    render_vertex(b, p[0], p[1], cp);
    render_vertex(b, q[0], q[1], cq);
    render_vertex(b, r[0], r[1], cr);
}

static void render_tri(struct render_batch *b, const double *p, const double *q,
                       const double *r, struct render_rgb c)
{
    render_tri3(b, p, q, r, c, c, c);
}

static void render_rect(struct render_batch *b, double x0, double y0, double x1, double y1,
                        struct render_rgb c)
{
    double p[2] = {x0, y0}, q[2] = {x1, y0}, r[2] = {x1, y1}, s[2] = {x0, y1};
    render_tri(b, p, q, r, c);
    render_tri(b, p, r, s, c);
}

/* A disc of radius rad as a polygon fine enough that no facet shows. */
static void render_disc(struct render_batch *b, double x, double y, double rad,
                        struct render_rgb c)
{
    int k = rad < 1.5 ? 8 : rad < 4 ? 12 : 20;
    double centre[2] = {x, y}, prev[2] = {x + rad, y};
    for (int i = 1; i <= k; i++) {
        double a = 2 * GEOM_PI * i / k, next[2] = {x + rad * cos(a), y + rad * sin(a)};
        render_tri(b, centre, prev, next, c);
        prev[0] = next[0];
        prev[1] = next[1];
    }
}

/* A line from p to q of width w as a rectangle, each end extended by `ext`. */
static void render_line(struct render_batch *b, const double *p, const double *q, double w,
                        double ext, struct render_rgb c)
{
    double dx = q[0] - p[0], dy = q[1] - p[1], len = hypot(dx, dy);
    double ux, uy, nx, ny, a[2], bq[2], cq[2], d[2];
    if (!(len > 0))
        return;
    ux = dx / len;
    uy = dy / len;
    nx = -uy * w / 2;
    ny = ux * w / 2;
    a[0] = p[0] - ux * ext + nx, a[1] = p[1] - uy * ext + ny;
    d[0] = p[0] - ux * ext - nx, d[1] = p[1] - uy * ext - ny;
    bq[0] = q[0] + ux * ext + nx, bq[1] = q[1] + uy * ext + ny;
    cq[0] = q[0] + ux * ext - nx, cq[1] = q[1] + uy * ext - ny;
    render_tri(b, a, bq, cq, c);
    render_tri(b, a, cq, d, c);
}

/* --- clipping to the plot area (in double, before floats) ---------------- */

struct render_box {
    double x0, y0, x1, y1;
};

/* Clip the polygon p (n <= 9 points) against one side; returns the count. */
static int render_clip_side(const double *p, int n, double *out, int axis, double bound,
                            int keep_below)
{
    int m = 0;
    for (int i = 0; i < n; i++) {
        const double *a = p + 2 * i, *b = p + 2 * ((i + 1) % n);
        double da = keep_below ? bound - a[axis] : a[axis] - bound;
        double db = keep_below ? bound - b[axis] : b[axis] - bound;
        if (da >= 0) {
            out[2 * m] = a[0];
            out[2 * m + 1] = a[1];
            m++;
        }
        if ((da >= 0) != (db >= 0)) {
            double t = da / (da - db);
            out[2 * m] = a[0] + (b[0] - a[0]) * t;
            out[2 * m + 1] = a[1] + (b[1] - a[1]) * t;
            out[2 * m + axis] = bound;
            m++;
        }
    }
    return m;
}

/* Fill triangle pqr clipped to box (Sutherland-Hodgman, then a fan). */
static void render_tri_clipped(struct render_batch *b, const double *p, const double *q,
                               const double *r, const struct render_box *box,
                               struct render_rgb c)
{
    double s[2][20];
    int n = 3;
    double lo_x = fmin(p[0], fmin(q[0], r[0])), hi_x = fmax(p[0], fmax(q[0], r[0]));
    double lo_y = fmin(p[1], fmin(q[1], r[1])), hi_y = fmax(p[1], fmax(q[1], r[1]));

    if (hi_x < box->x0 || lo_x > box->x1 || hi_y < box->y0 || lo_y > box->y1)
        return;
    if (lo_x >= box->x0 && hi_x <= box->x1 && lo_y >= box->y0 && hi_y <= box->y1) {
        render_tri(b, p, q, r, c);
        return;
    }
    memcpy(s[0], p, 2 * sizeof *p);
    memcpy(s[0] + 2, q, 2 * sizeof *q);
    memcpy(s[0] + 4, r, 2 * sizeof *r);
    n = render_clip_side(s[0], n, s[1], 0, box->x0, 0);
    n = render_clip_side(s[1], n, s[0], 0, box->x1, 1);
    n = render_clip_side(s[0], n, s[1], 1, box->y0, 0);
    n = render_clip_side(s[1], n, s[0], 1, box->y1, 1);
    for (int i = 1; i + 1 < n; i++)
        render_tri(b, s[0], s[0] + 2 * i, s[0] + 2 * i + 2, c);
}

/* Clip segment pq to box (Liang-Barsky); 0 when nothing is left. */
static int render_clip_line(double *p, double *q, const struct render_box *box)
{
    double t0 = 0, t1 = 1, d[2] = {q[0] - p[0], q[1] - p[1]};
    double lo[2] = {box->x0, box->y0}, hi[2] = {box->x1, box->y1};
    for (int k = 0; k < 2; k++) {
        double e[2] = {-d[k], d[k]}, f[2] = {p[k] - lo[k], hi[k] - p[k]};
        for (int j = 0; j < 2; j++) {
            if (e[j] == 0) {
                if (f[j] < 0)
                    return 0;
            } else {
                double t = f[j] / e[j];
                if (e[j] < 0) {
                    if (t > t1)
                        return 0;
                    if (t > t0)
                        t0 = t;
                } else {
                    if (t < t0)
                        return 0;
                    if (t < t1)
                        t1 = t;
                }
            }
        }
    }
    if (t1 < 1) {
        q[0] = p[0] + d[0] * t1;
        q[1] = p[1] + d[1] * t1;
    }
    if (t0 > 0) {
        p[0] += d[0] * t0;
        p[1] += d[1] * t0;
    }
    return 1;
}

/* --- the font -------------------------------------------------------------
 *
 * 5 columns by 9 rows: rows 0-6 hold capitals and digits, lower case runs
 * from row 2 to row 6, rows 7-8 are descenders.  A glyph is 9 groups of 5
 * cells ('#' lit) separated by spaces; trailing blank rows may be left out.
 * Glyphs are proportional (advance = lit columns + 1) except digits, which
 * keep the full width so that numbers line up.
 */
static const char *const render_font[] = {
    /* ' ' */ "",
    /* '!' */ "..#.. ..#.. ..#.. ..#.. ..#.. ..... ..#..",
    /* '"' */ ".#.#. .#.#.",
    /* '#' */ ".#.#. .#.#. ##### .#.#. ##### .#.#. .#.#.",
    /* '$' */ "..#.. .#### #.#.. .###. ..#.# ####. ..#..",
    /* '%' */ "##... ##..# ...#. ..#.. .#... #..## ...##",
    /* '&' */ ".##.. #..#. #.#.. .#... #.#.# #..#. .##.#",
    /* ''' */ "..#.. ..#..",
    /* '(' */ "...#. ..#.. .#... .#... .#... ..#.. ...#.",
    /* ')' */ ".#... ..#.. ...#. ...#. ...#. ..#.. .#...",
    /* '*' */ "..... ..#.. #.#.# .###. #.#.# ..#..",
    /* '+' */ "..... ..#.. ..#.. ##### ..#.. ..#..",
    /* ',' */ "..... ..... ..... ..... ..... ..#.. ..#.. .#...",
    /* '-' */ "..... ..... ..... .###.",
    /* '.' */ "..... ..... ..... ..... ..... ..... ..#..",
    /* '/' */ "....# ....# ...#. ..#.. .#... #.... #....",
    /* '0' */ ".###. #...# #...# #...# #...# #...# .###.",
    /* '1' */ "..#.. .##.. #.#.. ..#.. ..#.. ..#.. #####",
    /* '2' */ ".###. #...# ....# ...#. ..#.. .#... #####",
    /* '3' */ ".###. #...# ....# ..##. ....# #...# .###.",
    /* '4' */ "...#. ..##. .#.#. #..#. ##### ...#. ...#.",
    /* '5' */ "##### #.... ####. ....# ....# #...# .###.",
    /* '6' */ "..##. .#... #.... ####. #...# #...# .###.",
    /* '7' */ "##### ....# ...#. ..#.. .#... .#... .#...",
    /* '8' */ ".###. #...# #...# .###. #...# #...# .###.",
    /* '9' */ ".###. #...# #...# .#### ....# ...#. .##..",
    /* ':' */ "..... ..... ..#.. ..... ..... ..... ..#..",
    /* ';' */ "..... ..... ..#.. ..... ..... ..... ..#.. .#...",
    /* '<' */ "...#. ..#.. .#... #.... .#... ..#.. ...#.",
    /* '=' */ "..... ..... ##### ..... ##### ",
    /* '>' */ ".#... ..#.. ...#. ....# ...#. ..#.. .#...",
    /* '?' */ ".###. #...# ....# ...#. ..#.. ..... ..#..",
    /* '@' */ ".###. #...# #.### #.#.# #.### #.... .####",
    /* 'A' */ ".###. #...# #...# ##### #...# #...# #...#",
    /* 'B' */ "####. #...# #...# ####. #...# #...# ####.",
    /* 'C' */ ".###. #...# #.... #.... #.... #...# .###.",
    /* 'D' */ "####. #...# #...# #...# #...# #...# ####.",
    /* 'E' */ "##### #.... #.... ####. #.... #.... #####",
    /* 'F' */ "##### #.... #.... ####. #.... #.... #....",
    /* 'G' */ ".###. #...# #.... #.### #...# #...# .####",
    /* 'H' */ "#...# #...# #...# ##### #...# #...# #...#",
    /* 'I' */ ".###. ..#.. ..#.. ..#.. ..#.. ..#.. .###.",
    /* 'J' */ "..### ...#. ...#. ...#. ...#. #..#. .##..",
    /* 'K' */ "#...# #..#. #.#.. ##... #.#.. #..#. #...#",
    /* 'L' */ "#.... #.... #.... #.... #.... #.... #####",
    /* 'M' */ "#...# ##.## #.#.# #.#.# #...# #...# #...#",
    /* 'N' */ "#...# #...# ##..# #.#.# #..## #...# #...#",
    /* 'O' */ ".###. #...# #...# #...# #...# #...# .###.",
    /* 'P' */ "####. #...# #...# ####. #.... #.... #....",
    /* 'Q' */ ".###. #...# #...# #...# #.#.# #..#. .##.#",
    /* 'R' */ "####. #...# #...# ####. #.#.. #..#. #...#",
    /* 'S' */ ".###. #...# #.... .###. ....# #...# .###.",
    /* 'T' */ "##### ..#.. ..#.. ..#.. ..#.. ..#.. ..#..",
    /* 'U' */ "#...# #...# #...# #...# #...# #...# .###.",
    /* 'V' */ "#...# #...# #...# #...# .#.#. .#.#. ..#..",
    /* 'W' */ "#...# #...# #...# #.#.# #.#.# #.#.# .#.#.",
    /* 'X' */ "#...# #...# .#.#. ..#.. .#.#. #...# #...#",
    /* 'Y' */ "#...# #...# .#.#. ..#.. ..#.. ..#.. ..#..",
    /* 'Z' */ "##### ....# ...#. ..#.. .#... #.... #####",
    /* '[' */ ".###. .#... .#... .#... .#... .#... .###.",
    /* '\' */ "#.... #.... .#... ..#.. ...#. ....# ....#",
    /* ']' */ ".###. ...#. ...#. ...#. ...#. ...#. .###.",
    /* '^' */ "..#.. .#.#. #...#",
    /* '_' */ "..... ..... ..... ..... ..... ..... ..... #####",
    /* '`' */ ".#... ..#..",
    /* 'a' */ "..... ..... .###. ....# .#### #...# .####",
    /* 'b' */ "#.... #.... ####. #...# #...# #...# ####.",
    /* 'c' */ "..... ..... .#### #.... #.... #.... .####",
    /* 'd' */ "....# ....# .#### #...# #...# #...# .####",
    /* 'e' */ "..... ..... .###. #...# ##### #.... .####",
    /* 'f' */ "..##. .#... .#... ###.. .#... .#... .#...",
    /* 'g' */ "..... ..... .#### #...# #...# #...# .#### ....# .###.",
    /* 'h' */ "#.... #.... ####. #...# #...# #...# #...#",
    /* 'i' */ "..#.. ..... .##.. ..#.. ..#.. ..#.. .###.",
    /* 'j' */ "...#. ..... ..##. ...#. ...#. ...#. ...#. #..#. .##..",
    /* 'k' */ "#.... #.... #..#. #.#.. ##... #.#.. #..#.",
    /* 'l' */ ".##.. ..#.. ..#.. ..#.. ..#.. ..#.. .###.",
    /* 'm' */ "..... ..... ##.#. #.#.# #.#.# #.#.# #.#.#",
    /* 'n' */ "..... ..... #.##. ##..# #...# #...# #...#",
    /* 'o' */ "..... ..... .###. #...# #...# #...# .###.",
    /* 'p' */ "..... ..... ####. #...# #...# #...# ####. #.... #....",
    /* 'q' */ "..... ..... .#### #...# #...# #...# .#### ....# ....#",
    /* 'r' */ "..... ..... #.##. ##..# #.... #.... #....",
    /* 's' */ "..... ..... .#### #.... .###. ....# ####.",
    /* 't' */ ".#... .#... ###.. .#... .#... .#..# ..##.",
    /* 'u' */ "..... ..... #...# #...# #...# #..## .##.#",
    /* 'v' */ "..... ..... #...# #...# #...# .#.#. ..#..",
    /* 'w' */ "..... ..... #...# #...# #.#.# #.#.# .#.#.",
    /* 'x' */ "..... ..... #...# .#.#. ..#.. .#.#. #...#",
    /* 'y' */ "..... ..... #...# #...# #...# #...# .#### ....# .###.",
    /* 'z' */ "..... ..... ##### ...#. ..#.. .#... #####",
    /* '{' */ "...#. ..#.. ..#.. .#... ..#.. ..#.. ...#.",
    /* '|' */ "..#.. ..#.. ..#.. ..#.. ..#.. ..#.. ..#.. ..#..",
    /* '}' */ ".#... ..#.. ..#.. ...#. ..#.. ..#.. .#...",
    /* '~' */ "..... ..... ..... .#... #.#.# ...#.",
};
#define RENDER_GLYPH_DEGREE 256 /* codes past ASCII */
#define RENDER_GLYPH_THETA 257
static const char *const render_font_extra[] = {
    /* U+00B0 degree */ ".##.. #..#. #..#. .##..",
    /* U+03B8 theta  */ ".###. #...# #...# ##### #...# #...# .###.",
};

static const char *render_glyph(int code)
{
    if (code >= 32 && code < 127)
        return render_font[code - 32];
    if (code == RENDER_GLYPH_DEGREE || code == RENDER_GLYPH_THETA)
        return render_font_extra[code - RENDER_GLYPH_DEGREE];
    return render_font['?' - 32];
}

static int render_lit(const char *g, int row, int col)
{
    size_t at;
    if (row < 0 || row > 8 || col < 0 || col > 4)
        return 0;
    at = (size_t)row * 6 + (size_t)col;
    return at < strlen(g) && g[at] == '#';
}

/* Next glyph code of UTF-8 text s (advancing *s): ASCII, the degree sign and
 * theta; anything else becomes '?'. */
static int render_next_code(const char **s)
{
    const unsigned char *u = (const unsigned char *)*s;
    if (u[0] < 0x80) {
        (*s)++;
        return u[0] >= 32 ? u[0] : '?';
    }
    if (u[0] == 0xc2 && u[1] == 0xb0) {
        *s += 2;
        return RENDER_GLYPH_DEGREE;
    }
    if (u[0] == 0xce && u[1] == 0xb8) {
        *s += 2;
        return RENDER_GLYPH_THETA;
    }
    (*s)++;
    while ((**s & 0xc0) == 0x80) /* skip the rest of the sequence */
        (*s)++;
    return '?';
}

/* Lit column range of a glyph: *first, and the advance in cells. */
static int render_advance(int code, int *first)
{
    const char *g = render_glyph(code);
    int lo = 5, hi = -1;
    for (int r = 0; r < 9; r++)
        for (int c = 0; c < 5; c++)
            if (render_lit(g, r, c)) {
                lo = c < lo ? c : lo;
                hi = c > hi ? c : hi;
            }
    if ((code >= '0' && code <= '9') || hi < 0) {
        *first = 0;
        return hi < 0 ? 3 : 6;
    }
    *first = lo;
    return hi - lo + 2;
}

/* Width of text in pixels at cell size `cell` (no trailing gap). */
static double render_text_width(const char *s, double cell)
{
    int cells = 0, first;
    while (*s)
        cells += render_advance(render_next_code(&s), &first);
    return cells > 0 ? (cells - 1) * cell : 0;
}

/* Draw text with its top-left corner (of row 0) at (x, y). */
static void render_text(struct render_batch *b, const char *s, double x, double y,
                        double cell, struct render_rgb ink)
{
    double w = 0.82 * cell;
    while (*s) {
        int code = render_next_code(&s), first, adv = render_advance(code, &first);
        const char *g = render_glyph(code);
        for (int r = 0; r < 9; r++)
            for (int c = 0; c < 5; c++) {
                double p[2], q[2];
                if (!render_lit(g, r, c))
                    continue;
                p[0] = x + (c - first + 0.5) * cell;
                p[1] = y + (r + 0.5) * cell;
                render_disc(b, p[0], p[1], w / 2, ink);
                /* strokes to the right, down, and diagonally where no
                 * orthogonal path joins the two cells already */
                static const int dirs[4][2] = {{0, 1}, {1, 0}, {1, 1}, {1, -1}};
                for (int k = 0; k < 4; k++) {
                    int r2 = r + dirs[k][0], c2 = c + dirs[k][1];
                    if (!render_lit(g, r2, c2))
                        continue;
                    if (k >= 2 && (render_lit(g, r, c2) || render_lit(g, r2, c)))
                        continue;
                    q[0] = p[0] + dirs[k][1] * cell;
                    q[1] = p[1] + dirs[k][0] * cell;
                    render_line(b, p, q, w, 0, ink);
                }
            }
        x += adv * cell;
    }
}

/* --- the mesh ------------------------------------------------------------ */

/* Smallest angle of triangle abc in degrees (0 for a degenerate one). */
static double render_min_angle(const double *a, const double *b, const double *c)
{
    const double *v[3] = {a, b, c};
    double best = 180;
    for (int i = 0; i < 3; i++) {
        const double *p = v[i], *q = v[(i + 1) % 3], *r = v[(i + 2) % 3];
        double ux = q[0] - p[0], uy = q[1] - p[1], wx = r[0] - p[0], wy = r[1] - p[1];
        double ang = geom_angle(ux, uy, wx, wy) * (180 / GEOM_PI);
        best = ang < best ? ang : best;
    }
    return best;
}

static int render_cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return x < y ? -1 : x > y ? 1 : 0;
}

static int render_cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y ? 1 : 0;
}

/* Everything the drawing needs, worked out before GL starts. */
struct render_scene {
    const struct gdr_mesh *m;
    const struct gdr_png_options *po;
    int width, height;
    double unit;                    /* 1 at 1600 x 1200 */
    struct render_box plot;         /* pixels */
    double x0, y0, scale;           /* world window corner; pixels per unit */
    double X0, Y0;                  /* its pixel position */
    double wx1, wy1;                /* the other world corner */
    double edge_w, seg_w;           /* line widths in pixels */
    int edges;                      /* 0: too dense to draw the edges */
    double *angles;                 /* smallest angle of each triangle */
    uint64_t *boundary;             /* edges of one triangle only: lo << 32 | hi */
    size_t nboundary;
    double *regions;                /* sorted distinct region values */
    int nregions;
    double caption_cell, legend_cell;
    double caption_x, caption_y;    /* top left of the caption */
    double legend_x, legend_y;      /* top left of the legend */
    double legend_w, legend_h, bar_h;
    int legend, caption;
    const struct gdr_zone_shape *zone; /* drawn over the fills, or NULL */
    double zone_w;                  /* the width of its centre line in pixels */
};

static void render_map(const struct render_scene *sc, const double *w, double *px)
{
    px[0] = sc->X0 + (w[0] - sc->x0) * sc->scale;
    px[1] = sc->Y0 - (w[1] - sc->y0) * sc->scale;
}

static double render_region_of(const struct render_scene *sc, int t)
{
    const struct gdr_mesh *m = sc->m;
    return m->ntriangle_attributes > 0 && m->triangle_attributes != NULL
               ? m->triangle_attributes[(size_t)t * (size_t)m->ntriangle_attributes]
               : 0.0;
}

static int render_region_index(const struct render_scene *sc, double v)
{
    int lo = 0, hi = sc->nregions - 1;
    while (lo < hi) {
        int mid = (lo + hi) / 2;
        if (sc->regions[mid] < v)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

static const int *render_corners(const struct gdr_mesh *m, int t)
{
    return m->triangles + (size_t)t * (size_t)m->corners;
}

/* Layout, world window, quality figures and line widths. */
static enum gdr_status render_prepare(struct render_scene *sc, struct gdr_error *err)
{
    const struct gdr_mesh *m = sc->m;
    const struct gdr_png_options *po = sc->po;
    double u, margin, wx0, wy0, wx1, wy1, ww, wh, s, *len;
    size_t nlen = 0;
    int W = sc->width, H = sc->height;

    u = fmin(W / 1600.0, H / 1200.0);
    sc->unit = u;
    margin = fmax(6, 36 * u);

    /* text sizes: at least legible, and the caption must fit the width */
    sc->caption = po->caption != NULL && po->caption[0] != '\0';
    sc->caption_cell = fmax(1.4, 3.2 * u);
    if (sc->caption) {
        double cells = render_text_width(po->caption, 1.0);
        if (cells > 0 && sc->caption_cell * cells > W - 2 * margin)
            sc->caption_cell = (W - 2 * margin) / cells;
    }
    sc->legend_cell = fmax(1.3, 2.8 * u);

    sc->angles = gdr_malloc_array(m->ntriangles > 0 ? (size_t)m->ntriangles : 1, sizeof(double));
    sc->regions = gdr_malloc_array(m->ntriangles > 0 ? (size_t)m->ntriangles : 1, sizeof(double));
    len = gdr_malloc_array(m->ntriangles > 0 ? 3 * (size_t)m->ntriangles : 1, sizeof(double));
    sc->boundary = gdr_malloc_array(m->ntriangles > 0 ? 3 * (size_t)m->ntriangles : 1,
                                    sizeof(uint64_t));
    if (sc->angles == NULL || sc->regions == NULL || len == NULL || sc->boundary == NULL) {
        gdr_free(len);
        return io_fail(err, GDR_ERR_NOMEM, "out of memory drawing the mesh");
    }
    for (int t = 0; t < m->ntriangles; t++) {
        const int *v = render_corners(m, t);
        sc->angles[t] = render_min_angle(m->points + 2 * v[0], m->points + 2 * v[1],
                                         m->points + 2 * v[2]);
        sc->regions[t] = render_region_of(sc, t);
    }
    /* the boundary (drawn bold like segments: a point set has none): the
     * edges that occur once among the sorted edges of all triangles */
    for (int t = 0; t < m->ntriangles; t++) {
        const int *v = render_corners(m, t);
        for (int k = 0; k < 3; k++) {
            uint64_t a = (uint64_t)v[k], c = (uint64_t)v[(k + 1) % 3];
            sc->boundary[3 * (size_t)t + (size_t)k] = a < c ? a << 32 | c : c << 32 | a;
        }
    }
    qsort(sc->boundary, 3 * (size_t)m->ntriangles, sizeof(uint64_t), render_cmp_u64);
    {
        size_t n = 3 * (size_t)m->ntriangles, kept = 0;
        for (size_t i = 0; i < n;) {
            size_t j = i + 1;
            while (j < n && sc->boundary[j] == sc->boundary[i])
                j++;
            if (j == i + 1)
                sc->boundary[kept++] = sc->boundary[i];
            i = j;
        }
        sc->nboundary = kept;
    }
    qsort(sc->regions, (size_t)m->ntriangles, sizeof(double), render_cmp_double);
    sc->nregions = 0;
    for (int t = 0; t < m->ntriangles; t++)
        if (sc->nregions == 0 || sc->regions[t] != sc->regions[sc->nregions - 1])
            sc->regions[sc->nregions++] = sc->regions[t];

    /* the world window: the view, or the vertices' bounding box (a
     * degenerate one becomes a square about its centre) */
    if (po->have_view) {
        wx0 = po->view[0], wy0 = po->view[1], wx1 = po->view[2], wy1 = po->view[3];
    } else if (m->npoints > 0) {
        wx0 = wx1 = m->points[0];
        wy0 = wy1 = m->points[1];
        for (int i = 1; i < m->npoints; i++) {
            wx0 = fmin(wx0, m->points[2 * i]);
            wx1 = fmax(wx1, m->points[2 * i]);
            wy0 = fmin(wy0, m->points[2 * i + 1]);
            wy1 = fmax(wy1, m->points[2 * i + 1]);
        }
    } else {
        wx0 = wy0 = 0, wx1 = wy1 = 1;
    }
    ww = wx1 - wx0;
    wh = wy1 - wy0;
    if (!(ww > 1e-9 * wh) || !(wh > 1e-9 * ww)) {
        double side = fmax(fmax(ww, wh), fmax(1e-300, 1e-9 * fmax(fabs(wx0), fabs(wy0))));
        double cx = wx0 / 2 + wx1 / 2, cy = wy0 / 2 + wy1 / 2;
        wx0 = cx - side / 2, wx1 = cx + side / 2, wy0 = cy - side / 2, wy1 = cy + side / 2;
        ww = wh = side;
    }

    /* the legend: histogram, bar, ticks and labels (quality), or swatches
     * and labels (regions); dropped when the image has no room for it */
    {
        double cell = sc->legend_cell, need;
        double avail_h = H - 2 * margin;
        sc->bar_h = fmin(0.5 * avail_h, 500 * u);
        if (po->colour_by_region) {
            double widest = render_text_width("regions", cell);
            char label[64];
            int shown = sc->nregions < 16 ? sc->nregions : 16;
            for (int i = 0; i < shown; i++) {
                snprintf(label, sizeof label, "%g", sc->regions[i]);
                widest = fmax(widest, 12 * cell + render_text_width(label, cell));
            }
            need = widest;
            sc->legend_h = 12 * cell + shown * 12 * cell + (sc->nregions > 16 ? 9 * cell : 0);
        } else {
            need = fmax(render_text_width("min angle", cell),
                        16 * cell + 9 * cell + 2 * cell + render_text_width("60°", cell));
            sc->legend_h = 14 * cell + sc->bar_h + 4 * cell;
        }
        sc->legend = need + 2 * margin < 0.35 * W && sc->legend_h < avail_h;
        sc->legend_w = sc->legend ? need : 0;
    }

    /* the group of mesh, legend and caption, centred in the image; the plot
     * box is the window at one scale for x and y */
    {
        double cap_h = sc->caption ? 9 * sc->caption_cell : 0;
        double cap_gap = sc->caption ? 0.6 * margin : 0, leg_gap = sc->legend ? margin : 0;
        double avail_w = W - 2 * margin, avail_h = H - 2 * margin;
        double pw = avail_w - sc->legend_w - leg_gap, ph = avail_h - cap_h - cap_gap;
        double body_h, group_w, group_h, gx, gy, wu, hu;
        s = fmin(pw / ww, ph / wh);
        wu = ww * s;
        hu = wh * s;
        body_h = fmax(hu, sc->legend ? sc->legend_h : 0);
        group_w = wu + leg_gap + sc->legend_w;
        group_h = body_h + cap_gap + cap_h;
        gx = margin + (avail_w - group_w) / 2;
        gy = margin + (avail_h - group_h) / 2;
        sc->plot.x0 = gx;
        sc->plot.x1 = gx + wu;
        sc->plot.y0 = gy + (body_h - hu) / 2;
        sc->plot.y1 = sc->plot.y0 + hu;
        sc->legend_x = gx + wu + leg_gap;
        sc->legend_y = gy + (body_h - sc->legend_h) / 2;
        if (sc->caption) {
            double cw = render_text_width(po->caption, sc->caption_cell);
            sc->caption_x = fmin(fmax(gx + (group_w - cw) / 2, margin), W - margin - cw);
            sc->caption_y = gy + body_h + cap_gap;
        }
        sc->scale = s;
        sc->x0 = wx0;
        sc->y0 = wy0;
        sc->wx1 = wx1;
        sc->wy1 = wy1;
        sc->X0 = sc->plot.x0;
        sc->Y0 = sc->plot.y1;
    }

    /* line widths follow the density of what is in view: the median edge
     * length on screen L; thin edges 3% of L (0.3 .. 1.1 units), segments
     * 12% of L (at least twice the edges, at most 2.6 units).  Below
     * L = 5 pixels edges would only grey the picture: the fills alone show
     * the mesh's quality, so edges are left out. */
    for (int t = 0; t < m->ntriangles; t++) {
        const int *v = render_corners(m, t);
        double p[3][2];
        int inside = 0;
        for (int k = 0; k < 3; k++) {
            render_map(sc, m->points + 2 * v[k], p[k]);
            inside |= p[k][0] >= sc->plot.x0 && p[k][0] <= sc->plot.x1 &&
                      p[k][1] >= sc->plot.y0 && p[k][1] <= sc->plot.y1;
        }
        if (inside)
            for (int k = 0; k < 3; k++)
                len[nlen++] = hypot(p[k][0] - p[(k + 1) % 3][0], p[k][1] - p[(k + 1) % 3][1]);
    }
    {
        double med = 40 * u;
        if (nlen > 0) {
            qsort(len, nlen, sizeof(double), render_cmp_double);
            med = len[nlen / 2];
        }
        double ul = fmax(u, 0.6); /* small images keep lines that read */
        sc->edge_w = fmin(fmax(0.03 * med, 0.3), 1.1 * ul);
        sc->edges = med >= 5;
        sc->seg_w = fmin(fmax(0.12 * med, 2 * sc->edge_w), fmax(2 * sc->edge_w, 2.6 * ul));
        /* the zone's centre line a little bolder than the boundary, and at
         * least 2.5 units, so that it reads over any fill */
        sc->zone_w = fmax(1.25 * sc->seg_w, 2.5 * ul);
    }
    sc->zone = po->zone;
    gdr_free(len);
    return GDR_OK;
}

static void render_fills(struct render_batch *b, const struct render_scene *sc)
{
    const struct gdr_mesh *m = sc->m;

    for (int t = 0; t < m->ntriangles; t++) {
        const int *v = render_corners(m, t);
        double p[3][2];
        struct render_rgb c;
        for (int k = 0; k < 3; k++)
            render_map(sc, m->points + 2 * v[k], p[k]);
        if (sc->po->colour_by_region)
            c = render_pastel[render_region_index(sc, render_region_of(sc, t)) % 10];
        else
            c = render_viridis_at(sc->angles[t]);
        render_tri_clipped(b, p[0], p[1], p[2], &sc->plot, c);
    }
}

/* Edges, then input segments and the boundary over them. */
static void render_lines(struct render_batch *b, const struct render_scene *sc)
{
    const struct gdr_mesh *m = sc->m;
    struct render_box line_box = sc->plot;
    double grow = sc->seg_w;

    /* edges: lines are clipped to the plot grown by a line width; the
     * scissor box trims what pokes out */
    line_box.x0 -= grow, line_box.y0 -= grow, line_box.x1 += grow, line_box.y1 += grow;
    for (int t = 0; t < m->ntriangles && sc->edges; t++) {
        const int *v = render_corners(m, t);
        for (int k = 0; k < 3; k++) {
            double p[2], q[2];
            render_map(sc, m->points + 2 * v[k], p);
            render_map(sc, m->points + 2 * v[(k + 1) % 3], q);
            if (render_clip_line(p, q, &line_box))
                render_line(b, p, q, sc->edge_w, sc->edge_w / 2, render_edge);
        }
    }
    /* input segments and the boundary, bold, round joins */
    for (size_t s = 0; s < (size_t)m->nsegments + sc->nboundary; s++) {
        int v[2];
        double p[2], q[2], p0[2], q0[2];
        if (s < (size_t)m->nsegments) {
            v[0] = m->segments[2 * s];
            v[1] = m->segments[2 * s + 1];
        } else {
            v[0] = (int)(sc->boundary[s - (size_t)m->nsegments] >> 32);
            v[1] = (int)(sc->boundary[s - (size_t)m->nsegments] & 0xffffffffu);
        }
        render_map(sc, m->points + 2 * v[0], p);
        render_map(sc, m->points + 2 * v[1], q);
        memcpy(p0, p, sizeof p);
        memcpy(q0, q, sizeof q);
        if (!render_clip_line(p, q, &line_box))
            continue;
        render_line(b, p, q, sc->seg_w, 0, render_black);
        if (p[0] == p0[0] && p[1] == p0[1])
            render_disc(b, p[0], p[1], sc->seg_w / 2, render_black);
        if (q[0] == q0[0] && q[1] == q0[1])
            render_disc(b, q[0], q[1], sc->seg_w / 2, render_black);
    }
}

/* --- the zone of -Mz -------------------------------------------------------
 *
 * Over the fills and under the edges: the band (the points gdr_zone_distance
 * puts in the zone) tinted, and the centre line (the polylines, or the
 * image's ridge) opaque.  The band is marked in the alpha channel of the
 * samples first (the colour masked off; overlapping marks are harmless),
 * then one rectangle over the plot is blended in where the marks are, so
 * each sample is tinted exactly once however many pieces of the band cover
 * it; outside them the blend factors are exactly 0 and 1 and the fills come
 * through untouched.
 */

/* Alpha of a marked sample: the tint is 1 - 153/255 = 40% over the fill. */
#define RENDER_ZONE_MARK 153
/* The sagitta allowed between a disc of the band and its polygon, in pixels. */
#define RENDER_ZONE_SAG 0.05

/* Disc (centre c, radius r in pixels) clipped to box, facets fine enough
 * for its size: a piece of the band, however deep the zoom. */
static void render_zone_disc(struct render_batch *b, const double *c, double r,
                             const struct render_box *box)
{
    if (!(r > 0) || c[0] + r < box->x0 || c[0] - r > box->x1 || c[1] + r < box->y0 ||
        c[1] - r > box->y1)
        return;
    double far_x = fmax(fabs(box->x0 - c[0]), fabs(box->x1 - c[0]));
    double far_y = fmax(fabs(box->y0 - c[1]), fabs(box->y1 - c[1]));
    if (far_x * far_x + far_y * far_y <= r * r) { /* it covers the box */
        render_rect(b, box->x0, box->y0, box->x1, box->y1, render_black);
        return;
    }
    double kf = ceil(GEOM_PI * sqrt(r / (2 * RENDER_ZONE_SAG)));
    int k = kf < 12 ? 12 : kf > 4096 ? 4096 : (int)kf;
    double prev[2] = {c[0] + r, c[1]};
    for (int i = 1; i <= k; i++) {
        double a = 2 * GEOM_PI * i / k;
        double next[2] = {i == k ? c[0] + r : c[0] + r * cos(a), i == k ? c[1] : c[1] + r * sin(a)};
        render_tri_clipped(b, c, prev, next, box, render_black);
        prev[0] = next[0], prev[1] = next[1];
    }
}

/* The band's marks (only the alpha of the vertices counts). */
static void render_zone_band(struct render_batch *b, const struct render_scene *sc)
{
    const struct gdr_zone_shape *z = sc->zone;
    const struct render_box *box = &sc->plot;

    if (z->width > 0) {
        /* the dark pixels, as runs along each row; beyond the rectangle
         * the border pixels reach out to the window's edge */
        double px = (z->rect[2] - z->rect[0]) / (double)z->width;
        double py = (z->rect[3] - z->rect[1]) / (double)z->height;
        for (long j = 0; j < z->height; j++) {
            double top = j == 0 ? INFINITY : z->rect[3] - (double)j * py;
            double bottom = j == z->height - 1 ? -INFINITY : z->rect[3] - (double)(j + 1) * py;
            double Y0 = fmax(sc->Y0 - (top - sc->y0) * sc->scale, box->y0);
            double Y1 = fmin(sc->Y0 - (bottom - sc->y0) * sc->scale, box->y1);
            if (!(Y0 < Y1))
                continue;
            const uint16_t *row = z->pixels + (size_t)j * (size_t)z->width;
            for (long i = 0; i < z->width;) {
                if (!(row[i] < z->threshold)) {
                    i++;
                    continue;
                }
                long i0 = i;
                while (i < z->width && row[i] < z->threshold)
                    i++;
                double left = i0 == 0 ? -INFINITY : z->rect[0] + (double)i0 * px;
                double right = i == z->width ? INFINITY : z->rect[0] + (double)i * px;
                double X0 = fmax(sc->X0 + (left - sc->x0) * sc->scale, box->x0);
                double X1 = fmin(sc->X0 + (right - sc->x0) * sc->scale, box->x1);
                if (X0 < X1)
                    render_rect(b, X0, Y0, X1, Y1, render_black);
            }
        }
        return;
    }
    /* polylines: a capsule around each segment (a disc at every vertex) */
    double r = z->half_width * sc->scale;
    for (long k = 0; k < z->nsegments; k++) {
        const double *s = z->segments + 4 * k;
        double p[2], q[2];
        render_map(sc, s, p);
        render_map(sc, s + 2, q);
        if (fmax(p[0], q[0]) + r < box->x0 || fmin(p[0], q[0]) - r > box->x1 ||
            fmax(p[1], q[1]) + r < box->y0 || fmin(p[1], q[1]) - r > box->y1)
            continue;
        double dx = q[0] - p[0], dy = q[1] - p[1], len = hypot(dx, dy);
        if (len > 0) {
            double nx = -dy / len * r, ny = dx / len * r;
            double a[2] = {p[0] + nx, p[1] + ny}, c[2] = {q[0] + nx, q[1] + ny};
            double d[2] = {q[0] - nx, q[1] - ny}, e[2] = {p[0] - nx, p[1] - ny};
            render_tri_clipped(b, a, c, d, box, render_black);
            render_tri_clipped(b, a, d, e, box, render_black);
        }
        render_zone_disc(b, p, r, box);
        /* the end too, unless the next segment starts there */
        if (len > 0 && (k + 1 == z->nsegments || s[4] != s[2] || s[5] != s[3]))
            render_zone_disc(b, q, r, box);
    }
}

/* The centre line: segments with round ends, points (an image's ridge) as
 * dots, and the links between them. */
static void render_zone_line(struct render_batch *b, const struct render_scene *sc)
{
    const struct gdr_zone_shape *z = sc->zone;
    double w = sc->zone_w;
    struct render_box box = sc->plot;
    box.x0 -= w, box.y0 -= w, box.x1 += w, box.y1 += w;
    for (long k = 0; k < z->nsegments + z->nlinks; k++) {
        const double *s = k < z->nsegments ? z->segments + 4 * k
                                           : z->links + 4 * (k - z->nsegments);
        double p[2], q[2], p0[2], q0[2];
        render_map(sc, s, p);
        render_map(sc, s + 2, q);
        memcpy(p0, p, sizeof p);
        memcpy(q0, q, sizeof q);
        if (!render_clip_line(p, q, &box))
            continue;
        render_line(b, p, q, w, 0, render_zone_colour);
        if (p[0] == p0[0] && p[1] == p0[1])
            render_disc(b, p[0], p[1], w / 2, render_zone_colour);
        if (q[0] == q0[0] && q[1] == q0[1] && (q[0] != p[0] || q[1] != p[1]))
            render_disc(b, q[0], q[1], w / 2, render_zone_colour);
    }
}

static void render_zone(struct render_batch *b, const struct render_scene *sc)
{
    const struct render_gl *gl = b->gl;
    const struct render_box *p = &sc->plot;

    render_flush(b); /* the fills */
    gl->glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE);
    b->alpha = RENDER_ZONE_MARK;
    render_zone_band(b, sc);
    render_flush(b);
    b->alpha = 255;
    gl->glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    /* result = tint (1 - dst alpha) + fill (dst alpha) */
    gl->glEnable(GL_BLEND);
    gl->glBlendFunc(GL_ONE_MINUS_DST_ALPHA, GL_DST_ALPHA);
    render_rect(b, p->x0, p->y0, p->x1, p->y1, render_zone_tint);
    render_flush(b);
    gl->glDisable(GL_BLEND);
    render_zone_line(b, sc);
}

static void render_legend(struct render_batch *b, const struct render_scene *sc)
{
    double cell = sc->legend_cell, u = sc->unit, x = sc->legend_x;
    double top = sc->legend_y;
    double frame = fmax(1, 1.2 * u);
    char label[64];

    if (sc->po->colour_by_region) {
        double sw = 8 * cell, y = top; /* rows of 12 cells */
        render_text(b, "regions", x, y, cell, render_ink);
        y += 12 * cell;
        for (int i = 0; i < sc->nregions && i < 16; i++) {
            render_rect(b, x - frame, y - frame, x + sw + frame, y + sw + frame, render_ink);
            render_rect(b, x, y, x + sw, y + sw, render_pastel[i % 10]);
            snprintf(label, sizeof label, "%g", sc->regions[i]);
            render_text(b, label, x + sw + 4 * cell, y + sw / 2 - 3.5 * cell, cell, render_ink);
            y += sw + 4 * cell;
        }
        if (sc->nregions > 16)
            render_text(b, "...", x, y, cell, render_ink);
        return;
    }

    /* histogram | colour bar | ticks and labels, 60 degrees at the top */
    {
        double hist_w = 14 * cell, bar_x = x + hist_w + 2 * cell, bar_w = 7 * cell;
        double bar_top = top + 14 * cell;
        double bar_h = sc->bar_h;
        long bins[60] = {0}, most = 0;
        /* 1-degree bins for big meshes, wider ones where counts are few */
        const struct gdr_mesh *m = sc->m;
        int width = m->ntriangles >= 6000   ? 1
                    : m->ntriangles >= 1500 ? 2
                    : m->ntriangles >= 300  ? 3
                                            : 5;
        int nbins = 60 / width;

        render_text(b, "min angle", x, top, cell, render_ink);
        /* the bar, one band per degree, colours interpolated by GL */
        for (int d = 0; d < 60; d++) {
            double ya = bar_top + bar_h * (60 - d) / 60.0, yb = bar_top + bar_h * (59 - d) / 60.0;
            double p[2] = {bar_x, ya}, q[2] = {bar_x + bar_w, ya};
            double r[2] = {bar_x + bar_w, yb}, s[2] = {bar_x, yb};
            struct render_rgb ca = render_viridis_at(d), cb = render_viridis_at(d + 1);
            render_tri3(b, p, q, r, ca, ca, cb);
            render_tri3(b, p, r, s, ca, cb, cb);
        }
        render_rect(b, bar_x - frame, bar_top - frame, bar_x + bar_w + frame, bar_top, render_ink);
        render_rect(b, bar_x - frame, bar_top + bar_h, bar_x + bar_w + frame,
                    bar_top + bar_h + frame, render_ink);
        render_rect(b, bar_x - frame, bar_top, bar_x, bar_top + bar_h, render_ink);
        render_rect(b, bar_x + bar_w, bar_top, bar_x + bar_w + frame, bar_top + bar_h,
                    render_ink);
        for (int d = 0; d <= 60; d += 10) {
            double y = bar_top + bar_h * (60 - d) / 60.0;
            render_rect(b, bar_x + bar_w, y - frame / 2, bar_x + bar_w + 2 * cell, y + frame / 2,
                        render_ink);
            snprintf(label, sizeof label, "%d°", d);
            render_text(b, label, bar_x + bar_w + 3 * cell, y - 3.5 * cell, cell, render_ink);
        }
        /* histogram of the smallest angles, bars growing leftwards */
        for (int t = 0; t < m->ntriangles; t++) {
            int d = (int)floor(sc->angles[t] / width);
            d = d < 0 ? 0 : d >= nbins ? nbins - 1 : d;
            most = ++bins[d] > most ? bins[d] : most;
        }
        for (int d = 0; d < nbins && most > 0; d++) {
            double ya = bar_top + bar_h * (nbins - d) / nbins;
            double yb = bar_top + bar_h * (nbins - 1 - d) / nbins;
            double len = hist_w * (double)bins[d] / (double)most;
            if (bins[d] > 0)
                render_rect(b, bar_x - cell - fmax(len, frame), yb + 0.06 * (ya - yb),
                            bar_x - cell, ya - 0.06 * (ya - yb), render_grey);
        }
        /* the angle bound theta */
        if (sc->po->angle_bound > 0 && sc->po->angle_bound <= 60) {
            double y = bar_top + bar_h * (60 - sc->po->angle_bound) / 60.0;
            render_rect(b, bar_x - cell - hist_w, y - frame / 2, bar_x + bar_w, y + frame / 2,
                        render_ink);
            render_text(b, "θ", bar_x - cell - hist_w - 6 * cell, y - 3.5 * cell, cell,
                        render_ink);
        }
    }
}

/* --- output -------------------------------------------------------------- */

/* The libpng functions used, loaded by render_png_open (as OSMesa's). */
#define RENDER_PNG_FUNCS(X)                                                              \
    X(png_structp, png_create_write_struct,                                              \
      (png_const_charp, png_voidp, png_error_ptr, png_error_ptr))                        \
    X(png_infop, png_create_info_struct, (png_const_structrp))                          \
    X(void, png_destroy_write_struct, (png_structpp, png_infopp))                        \
    X(jmp_buf *, png_set_longjmp_fn, (png_structrp, png_longjmp_ptr, size_t))            \
    X(void, png_longjmp, (png_const_structrp, int))                                      \
    X(void, png_set_write_fn, (png_structrp, png_voidp, png_rw_ptr, png_flush_ptr))      \
    X(void, png_set_compression_level, (png_structrp, int))                              \
    X(void, png_set_IHDR, (png_const_structrp, png_inforp, png_uint_32, png_uint_32, int, \
                           int, int, int, int))                                          \
    X(void, png_set_text, (png_const_structrp, png_inforp, png_const_textp, int))        \
    X(void, png_write_info, (png_structrp, png_const_inforp))                            \
    X(void, png_write_image, (png_structrp, png_bytepp))                                 \
    X(void, png_write_end, (png_structrp, png_inforp))

struct render_png {
    void *lib; /* the dlopen handle */
#define RENDER_PNG_FIELD(ret, name, params) ret(*name) params;
    RENDER_PNG_FUNCS(RENDER_PNG_FIELD)
#undef RENDER_PNG_FIELD
};

static const char *const render_png_libs[] = {"libpng16.so.16", "libpng16.so"};

/* Load libpng into p.  On failure p->lib is NULL and err says what to install. */
static enum gdr_status render_png_open(struct render_png *p, struct gdr_error *err)
{
    char why[300] = "";
    const char *name = NULL, *e;

    memset(p, 0, sizeof *p);
    for (size_t i = 0; i < sizeof render_png_libs / sizeof *render_png_libs; i++) {
        name = render_png_libs[i];
        p->lib = dlopen(name, RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
        if (p->lib != NULL)
            break;
        e = dlerror();
        if (i == 0)
            snprintf(why, sizeof why, "%s", e != NULL ? e : "not found");
    }
    if (p->lib == NULL)
        return io_fail(err, GDR_ERR_UNIMPLEMENTED,
                       "--png: cannot load %s (%s): install libpng16-16 (Debian/Ubuntu) "
                       "to write images", render_png_libs[0], why);
#define RENDER_PNG_LOAD(ret, fn, params)                                               \
    if ((p->fn = (ret(*) params)dlsym(p->lib, #fn)) == NULL) {                         \
        dlclose(p->lib);                                                               \
        p->lib = NULL;                                                                 \
        return io_fail(err, GDR_ERR_UNIMPLEMENTED, "--png: %s has no %s", name, #fn);  \
    }
    RENDER_PNG_FUNCS(RENDER_PNG_LOAD)
#undef RENDER_PNG_LOAD
    return GDR_OK;
}

struct render_png_ctx {
    const struct render_png *lib;
    struct io_out *o;
    char message[200];
};

/* libpng's callbacks get at the encoder through this (set and cleared in
 * render_png_encode, on the calling thread), not through libpng's
 * io/error pointers: fetching those would need the library again. */
static _Thread_local struct render_png_ctx *render_png_current;

static void render_png_write(png_structp png, png_bytep data, size_t len)
{
    (void)png;
    struct render_png_ctx *ctx = render_png_current;
    struct io_out *o = ctx->o;
    if (o->error != 0)
        return;
#ifdef GDR_ALLOC_FAILURES
    if (gdr_write_should_fail()) {
        o->error = ENOSPC;
        return;
    }
#endif
    errno = 0;
    if (fwrite(data, 1, len, o->f) != len)
        o->error = errno ? errno : EIO;
}

static void render_png_flush(png_structp png)
{
    (void)png;
}

static void render_png_error(png_structp png, png_const_charp msg)
{
    struct render_png_ctx *ctx = render_png_current;
    snprintf(ctx->message, sizeof ctx->message, "%s", msg);
    ctx->lib->png_longjmp(png, 1);
}

static void render_png_warning(png_structp png, png_const_charp msg)
{
    (void)png; /* the library never prints */
    (void)msg;
}

/* Encode rows (RGB, 8 bits) through o.  0, or -1 with ctx->message set. */
static int render_png_encode(struct render_png_ctx *ctx, png_bytep *rows, int w, int h,
                             png_text *text, int ntext)
{
    const struct render_png *P = ctx->lib;
    render_png_current = ctx;
    png_structp png = P->png_create_write_struct(PNG_LIBPNG_VER_STRING, ctx, render_png_error,
                                                 render_png_warning);
    png_infop info = png != NULL ? P->png_create_info_struct(png) : NULL;

    if (info == NULL) {
        P->png_destroy_write_struct(&png, NULL);
        snprintf(ctx->message, sizeof ctx->message, "out of memory");
        render_png_current = NULL;
        return -1;
    }
    if (setjmp(*P->png_set_longjmp_fn(png, longjmp, sizeof(jmp_buf)))) {
        P->png_destroy_write_struct(&png, &info);
        render_png_current = NULL;
        return -1;
    }
    P->png_set_write_fn(png, ctx, render_png_write, render_png_flush);
    P->png_set_compression_level(png, 9);
    P->png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, 8, PNG_COLOR_TYPE_RGB,
                    PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    P->png_set_text(png, info, text, ntext);
    P->png_write_info(png, info);
    P->png_write_image(png, rows);
    P->png_write_end(png, info);
    P->png_destroy_write_struct(&png, &info);
    render_png_current = NULL;
    return 0;
}

/* Render the scene at S x size into a fresh OSMesa context and box-filter it
 * into rgb (3 bytes a pixel). */
static enum gdr_status render_draw(const struct render_scene *sc, unsigned char *rgb,
                                   struct gdr_error *err)
{
    int W = sc->width, H = sc->height, S = 4;
    struct render_gl gl;
    OSMesaContext ctx;
    unsigned char *buf = NULL;
    struct render_batch *b;
    enum gdr_status st = GDR_OK;

    /* the largest factor that keeps the buffer under 32M samples */
    while (S > 1 && (W * S > RENDER_MAX_SIZE || H * S > RENDER_MAX_SIZE ||
                     (double)W * H * S * S > 32e6))
        S--;
    st = render_gl_open(&gl, err);
    if (st != GDR_OK)
        return st;
    b = gdr_malloc(sizeof *b);
    if (b == NULL) {
        dlclose(gl.lib);
        return io_fail(err, GDR_ERR_NOMEM, "out of memory drawing the mesh");
    }
    b->gl = &gl;
    b->n = 0;
    b->alpha = 255;
    ctx = gl.OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, NULL);
    if (ctx == NULL) {
        gdr_free(b);
        dlclose(gl.lib);
        return io_fail(err, GDR_ERR_INTERNAL, "OSMesa could not create a rendering context");
    }
    /* a smaller factor when OSMesa refuses the size (an allocation that
     * fails is out of memory, plainly) */
    for (;; S--) {
        gdr_free(buf);
        buf = gdr_malloc_array((size_t)W * S * (size_t)H * S, 4);
        if (buf == NULL) {
            st = io_fail(err, GDR_ERR_NOMEM, "out of memory drawing the mesh");
            goto done;
        }
        if (gl.OSMesaMakeCurrent(ctx, buf, GL_UNSIGNED_BYTE, W * S, H * S))
            break;
        if (S == 1) {
            st = io_fail(err, GDR_ERR_INTERNAL, "OSMesa cannot draw a %d x %d image", W, H);
            goto done;
        }
    }
    gl.OSMesaPixelStore(OSMESA_Y_UP, 0); /* row 0 of buf is the top */

    gl.glViewport(0, 0, W * S, H * S);
    gl.glMatrixMode(GL_PROJECTION);
    gl.glLoadIdentity();
    gl.glOrtho(0, W, H, 0, -1, 1);     /* output pixels, y down */
    gl.glMatrixMode(GL_MODELVIEW);
    gl.glLoadIdentity();
    gl.glDisable(GL_DEPTH_TEST);
    gl.glDisable(GL_DITHER);
    gl.glDisable(GL_BLEND);
    gl.glShadeModel(GL_SMOOTH);
    gl.glEnableClientState(GL_VERTEX_ARRAY);
    gl.glEnableClientState(GL_COLOR_ARRAY);
    gl.glClearColor(1, 1, 1, 1);
    gl.glClear(GL_COLOR_BUFFER_BIT);

    /* the mesh, scissored to the plot area (in GL's y-up window pixels) */
    gl.glEnable(GL_SCISSOR_TEST);
    {
        int sx0 = (int)floor(sc->plot.x0 * S), sx1 = (int)ceil(sc->plot.x1 * S);
        int sy0 = (int)floor(sc->plot.y0 * S), sy1 = (int)ceil(sc->plot.y1 * S);
        if (!sc->po->have_view) { /* room for the boundary's line width */
            int g = (int)ceil(sc->seg_w * S);
            sx0 -= g, sy0 -= g, sx1 += g, sy1 += g;
        }
        gl.glScissor(sx0, H * S - sy1, sx1 - sx0, sy1 - sy0);
    }
    render_fills(b, sc);
    if (sc->zone != NULL)
        render_zone(b, sc);
    render_lines(b, sc);
    render_flush(b);
    gl.glDisable(GL_SCISSOR_TEST);

    if (sc->po->have_view) { /* a hairline frame says the picture is cut */
        double f = fmax(0.6, 0.8 * sc->unit);
        const struct render_box *p = &sc->plot;
        render_rect(b, p->x0 - f, p->y0 - f, p->x1 + f, p->y0, render_grey);
        render_rect(b, p->x0 - f, p->y1, p->x1 + f, p->y1 + f, render_grey);
        render_rect(b, p->x0 - f, p->y0, p->x0, p->y1, render_grey);
        render_rect(b, p->x1, p->y0, p->x1 + f, p->y1, render_grey);
    }
    if (sc->legend)
        render_legend(b, sc);
    if (sc->caption) {
        render_text(b, sc->po->caption, sc->caption_x, sc->caption_y, sc->caption_cell,
                    render_ink);
    }
    render_flush(b);
    gl.glFinish();

    /* box filter, rounding to nearest */
    {
        size_t row = (size_t)W * S * 4;
        unsigned area = (unsigned)(S * S);
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++)
                for (int k = 0; k < 3; k++) {
                    unsigned sum = 0;
                    for (int j = 0; j < S; j++) {
                        const unsigned char *p = buf + (size_t)(y * S + j) * row +
                                                 (size_t)x * S * 4 + (size_t)k;
                        for (int i = 0; i < S; i++)
                            sum += p[4 * i];
                    }
                    rgb[((size_t)y * W + x) * 3 + k] = (unsigned char)((sum + area / 2) / area);
                }
    }
done:
    gl.OSMesaDestroyContext(ctx);
    dlclose(gl.lib);
    gdr_free(buf);
    gdr_free(b);
    return st;
}

/* A zone the drawing can trust: sizes, pointers and finite coordinates. */
static int render_zone_valid(const struct gdr_zone_shape *z)
{
    if (z->width < 0 || z->height < 0 || z->nsegments < 0 || z->nlinks < 0 ||
        z->nsegments > LONG_MAX / 4 || z->nlinks > LONG_MAX / 4 ||
        (z->nsegments > 0 && z->segments == NULL) || (z->nlinks > 0 && z->links == NULL))
        return 0;
    if (z->width > 0 || z->height > 0) {
        if (z->width == 0 || z->height == 0 || z->pixels == NULL ||
            z->width > INT32_MAX / z->height || !isfinite(z->threshold))
            return 0;
        for (int k = 0; k < 4; k++)
            if (!isfinite(z->rect[k]))
                return 0;
        if (!(z->rect[0] < z->rect[2] && z->rect[1] < z->rect[3]))
            return 0;
    } else if (!(z->half_width >= 0) || !isfinite(z->half_width)) {
        return 0;
    }
    for (long k = 0; k < 4 * z->nsegments; k++)
        if (!isfinite(z->segments[k]))
            return 0;
    for (long k = 0; k < 4 * z->nlinks; k++)
        if (!isfinite(z->links[k]))
            return 0;
    return 1;
}

enum gdr_status gdr_write_png(const char *base, const struct gdr_mesh *m,
                              const struct gdr_png_options *po, struct gdr_error *err)
{
    struct gdr_png_options defaults;
    struct render_scene sc;
    struct io_out o;
    struct render_png_ctx ctx;
    unsigned char *rgb = NULL;
    png_bytep *rows = NULL;
    char window[400], software[64];
    png_text text[3];
    int ntext = 0;
    enum gdr_status st;

    if (po == NULL) {
        gdr_png_options_init(&defaults);
        po = &defaults;
    }
    if (po->width < RENDER_MIN_SIZE || po->width > RENDER_MAX_SIZE ||
        po->height < RENDER_MIN_SIZE || po->height > RENDER_MAX_SIZE)
        return io_fail(err, GDR_ERR_USAGE,
                       "image size %dx%d: width and height must lie in [%d, %d]", po->width,
                       po->height, RENDER_MIN_SIZE, RENDER_MAX_SIZE);
    if (po->have_view &&
        !(isfinite(po->view[0]) && isfinite(po->view[1]) && isfinite(po->view[2]) &&
          isfinite(po->view[3]) && po->view[0] < po->view[2] && po->view[1] < po->view[3]))
        return io_fail(err, GDR_ERR_USAGE,
                       "view %g,%g,%g,%g: it must be x0,y0,x1,y1 with x0 < x1 and y0 < y1",
                       po->view[0], po->view[1], po->view[2], po->view[3]);
    if (m->ntriangles < 0 || m->npoints < 0 || (m->ntriangles > 0 && m->triangles == NULL) ||
        (m->npoints > 0 && m->points == NULL) || (m->ntriangles > 0 && m->corners < 3) ||
        m->nsegments < 0 || (m->nsegments > 0 && m->segments == NULL))
        return io_fail(err, GDR_ERR_INTERNAL, "cannot write %s.png: the mesh is inconsistent",
                       base);
    for (size_t i = 0; i < (size_t)m->ntriangles * (size_t)m->corners; i++)
        if (m->triangles[i] < 0 || m->triangles[i] >= m->npoints)
            return io_fail(err, GDR_ERR_INTERNAL,
                           "cannot write %s.png: a triangle refers to a missing vertex", base);
    for (size_t i = 0; i < 2 * (size_t)m->nsegments; i++)
        if (m->segments[i] < 0 || m->segments[i] >= m->npoints)
            return io_fail(err, GDR_ERR_INTERNAL,
                           "cannot write %s.png: a segment refers to a missing vertex", base);
    if (po->zone != NULL && !render_zone_valid(po->zone))
        return io_fail(err, GDR_ERR_INTERNAL, "cannot write %s.png: the zone is inconsistent",
                       base);

    memset(&sc, 0, sizeof sc);
    sc.m = m;
    sc.po = po;
    sc.width = po->width;
    sc.height = po->height;
    st = render_prepare(&sc, err);
    if (st == GDR_OK) {
        rgb = gdr_malloc_array((size_t)sc.width * (size_t)sc.height, 3);
        rows = gdr_malloc_array((size_t)sc.height, sizeof *rows);
        if (rgb == NULL || rows == NULL)
            st = io_fail(err, GDR_ERR_NOMEM, "out of memory drawing the mesh");
    }
    struct render_png png;
    memset(&png, 0, sizeof png);
    if (st == GDR_OK)
        st = render_png_open(&png, err);
    if (st == GDR_OK)
        st = render_draw(&sc, rgb, err);
    if (st == GDR_OK)
        st = io_out_open(&o, base, ".png", err);
    if (st == GDR_OK) {
        /* io_out_open entered the C locale: %.17g prints a '.' */
        snprintf(window, sizeof window, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g",
                 sc.x0, sc.y0, sc.wx1, sc.wy1, sc.X0, sc.Y0,
                 sc.X0 + (sc.wx1 - sc.x0) * sc.scale, sc.Y0 - (sc.wy1 - sc.y0) * sc.scale);
        snprintf(software, sizeof software, "gdr %s", GDR_VERSION);
        memset(text, 0, sizeof text);
        text[ntext].compression = PNG_TEXT_COMPRESSION_NONE;
        text[ntext].key = (png_charp) "Software";
        text[ntext++].text = software;
        text[ntext].compression = PNG_TEXT_COMPRESSION_NONE;
        text[ntext].key = (png_charp) "gdr:window";
        text[ntext++].text = window;
        if (sc.caption) { /* UTF-8: an iTXt chunk */
            text[ntext].compression = PNG_ITXT_COMPRESSION_NONE;
            text[ntext].key = (png_charp) "Description";
            text[ntext].lang = (png_charp) "";
            text[ntext].lang_key = (png_charp) "";
            text[ntext++].text = (png_charp)po->caption;
        }
        for (int y = 0; y < sc.height; y++)
            rows[y] = rgb + (size_t)y * (size_t)sc.width * 3;
        ctx.lib = &png;
        ctx.o = &o;
        ctx.message[0] = '\0';
        if (render_png_encode(&ctx, rows, sc.width, sc.height, text, ntext) != 0) {
            if (o.to_stdout)
                st = io_fail(err, GDR_ERR_IO, "cannot write a PNG to standard output: %s",
                             ctx.message);
            else
                st = io_fail(err, GDR_ERR_IO, "cannot write %s: %s", o.path, ctx.message);
            io_out_abort(&o);
        } else {
            st = io_out_close(&o, err);
        }
    }
    if (png.lib != NULL)
        dlclose(png.lib);
    gdr_free(rows);
    gdr_free(rgb);
    gdr_free(sc.angles);
    gdr_free(sc.regions);
    gdr_free(sc.boundary);
    return st;
}

#endif /* GDR_HAVE_PNG */
