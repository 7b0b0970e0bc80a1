/*
 * zone.c - boundary zones and the -Mz placement strategy.
 *
 * The paper's Fig. 1.1: in a medical image the boundary between two
 * materials is not a curve but a dark zone.  A mesh that conforms to it
 * should put its Steiner points inside the zone, so that edges run along
 * the boundary instead of across it.  GDR allows any point of a bad
 * triangle's selection disk (and of a segment's selection interval); -Mz
 * picks the one that is in, or nearest to, the zone.
 *
 * A zone is given by a SPEC (the command line's --zone=SPEC), in one of two
 * forms:
 *
 * 1. IMAGE@x0,y0,x1,y1[@t=T]   a greyscale image.
 *    IMAGE is a PGM file, ASCII ("P2") or binary ("P5"), maxval 1..65535
 *    (two bytes per sample, most significant first, above 255), '#'
 *    comments in the header (and, in P2, anywhere between values), at most
 *    2^26 pixels.  Its pixel grid covers the world rectangle
 *    [x0,x1] x [y0,y1]: column 0 at x0, row 0 (the first row of the file,
 *    the top of the picture) at y1.  The zone is the union of the pixels
 *    darker than T * maxval (T in (0, 1], default 0.5); among them, darker
 *    is better (the "centre line" of a blurred band is its darkest ridge).
 *
 * 2. FILE (any name without '@'; ".zone" by convention)   polylines:
 *
 *        # the centre line of the boundary, and how far the zone reaches
 *        zone 0.02                  <- header: "zone" and the half-width w > 0
 *        4                          <- a polyline of 4 points ...
 *        0 0                        <- ... one "x y" line each
 *        1 0
 *        1 1
 *        0 1
 *        3 closed                   <- "closed": the last point joins the first
 *        ...
 *
 *    Fields are separated by blanks, '#' starts a comment, blank lines are
 *    ignored; at least one polyline, n >= 1 points each (1: a disc), at most
 *    2^24 points in all.  The zone is the set of points within w of a
 *    polyline; nearer to a polyline is better.
 *
 * Readers are strict: a malformed file is GDR_ERR_INPUT "file:line: what";
 * a malformed SPEC is GDR_ERR_USAGE.  Sizes are checked before anything is
 * allocated for them.
 *
 * Distances.  For an image, each pixel stores its nearest dark pixel (by
 * centre distance, an exact Euclidean feature transform: a nearest-in-column
 * sweep, then the lower envelope of parabolas along each row, Felzenszwalb &
 * Huttenlocher 2004); the distance of a point is its distance to that
 * pixel's square, exact to within a pixel.  Outside the image rectangle the
 * point is clamped to its border first.  For polylines the segments are
 * grouped 16 at a time in input order (neighbours along a curve lie close
 * together), and a group whose bounding box is farther than the best
 * distance so far is skipped, so a query visits few segments and the answer
 * is exact.
 *
 * The centre line.  For polylines, the polylines themselves.  For an image,
 * its ridge of darkest values, found once when the image is read, to a
 * fraction of a pixel (zone_ridge: smoothing, then a Newton step across the
 * valley at each dark pixel), and kept as points.  For pictures (--png,
 * gdr_zone_shape) the points of adjacent pixels are also joined by links,
 * which only drawings use.
 *
 * The strategy (zone_strategy, see zone.h) prefers, in this order:
 *   1. a point of the centre line inside the selection disk, the one nearest
 *      the off-centre -- a vertex of a polyline (or a ridge point) when one
 *      is inside, as it lies on the line exactly, else the nearest point of a
 *      polyline's segment, on the line to within rounding.  Edges then end
 *      on the boundary instead of crossing it, and where the mesh joins
 *      consecutive such vertices its edges run along the line, which no
 *      other edge can then cross;
 *   2. else the point of the disk in the zone nearest its centre line
 *      (darkest), by sampling and a compass search;
 *   3. else (the zone out of reach) the circumcentre, as -Mc.
 * Segments likewise: where the segment crosses a polyline inside its
 * selection interval, else its zone point nearest the centre line, else the
 * midpoint.  Above 20.7 degrees, where the core gives no disk, the search
 * uses 0.3 r (the proof's disk at 10 degrees).
 *
 * Against -Mc, -Mz puts about twice the share of Steiner points into the
 * zone and halves the edges crossing the centre line, except near 20
 * degrees, where the selection disk is too small to choose in; step 2
 * trades some crossings for points in the zone, which the issue asks for.
 * The measurements behind these rules: tools/BENCHMARKS.md, "-Mz's rules".
 *
 * Determinism: the candidate points use constant unit vectors, never sin or
 * cos, whose last bit differs between C libraries; the ridge is integer
 * smoothing and + - * / sqrt, which IEEE 754 rounds the same everywhere.
 */
#include "zone.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "alloc.h"
#include "reader.h"

#define ZONE_MAX_PIXELS (1L << 26)
#define ZONE_MAX_POINTS (1L << 24)
#define ZONE_GROUP 16
#define ZONE_S45 0.70710678118654752440   /* sin 45, cos 22.5, sin 22.5 */
#define ZONE_C22 0.92387953251128675613
#define ZONE_S22 0.38268343236508977173

enum { ZONE_IMAGE = 1, ZONE_LINES = 2 };

struct gdr_zone {
    int kind;
    /* image */
    long w, h;
    unsigned maxval;
    double x0, y0, x1, y1;     /* the world rectangle */
    double px, py;             /* a pixel's width and height in the world */
    uint16_t *value;           /* w * h samples, row 0 at the top (y1) */
    int32_t *nearest;          /* w * h: index of the nearest dark pixel */
    double threshold;          /* darker than this is in the zone (T * maxval) */
    long nlinks;
    double *links;             /* 4 * nlinks: ridge points of adjacent pixels, joined */
    /* polylines */
    double half_width;
    long nseg;
    double *seg;               /* 4 * nseg: ax ay bx by */
    long ngroups;
    double *box;               /* 4 * ngroups: xmin ymin xmax ymax */
};

/* ---- queries ------------------------------------------------------------ */

static long zone_clampl(double v, long n)
{
    if (!(v >= 0))
        return 0;
    if (v >= (double)n)
        return n - 1;
    return (long)v;
}

static double zone_image_distance(const struct gdr_zone *z, double x, double y)
{
    long i = zone_clampl(floor((x - z->x0) / z->px), z->w);
    long j = zone_clampl(floor((z->y1 - y) / z->py), z->h);
    long k = z->nearest[j * z->w + i];
    if (k == j * z->w + i)
        return 0; /* a dark pixel (exactly, whatever the rounding of its square) */
    long qi = k % z->w, qj = k / z->w;
    double xl = z->x0 + (double)qi * z->px, xr = z->x0 + (double)(qi + 1) * z->px;
    double yt = z->y1 - (double)qj * z->py, yb = z->y1 - (double)(qj + 1) * z->py;
    double dx = x < xl ? xl - x : (x > xr ? x - xr : 0);
    double dy = y < yb ? yb - y : (y > yt ? y - yt : 0);
    return sqrt(dx * dx + dy * dy);
}

/* Squared distance from p to segment s (4 doubles). */
static double zone_seg_dist2(const double *s, double x, double y)
{
    double ex = s[2] - s[0], ey = s[3] - s[1];
    double wx = x - s[0], wy = y - s[1];
    double l2 = ex * ex + ey * ey, t = 0;
    if (l2 > 0) {
        t = (wx * ex + wy * ey) / l2;
        t = t < 0 ? 0 : (t > 1 ? 1 : t);
    }
    double dx = wx - t * ex, dy = wy - t * ey;
    return dx * dx + dy * dy;
}

static double zone_box_dist2(const double *b, double x, double y)
{
    double dx = x < b[0] ? b[0] - x : (x > b[2] ? x - b[2] : 0);
    double dy = y < b[1] ? b[1] - y : (y > b[3] ? y - b[3] : 0);
    return dx * dx + dy * dy;
}

static double zone_group_dist2(const struct gdr_zone *z, long g, double x, double y,
                               double best)
{
    long end = (g + 1) * ZONE_GROUP < z->nseg ? (g + 1) * ZONE_GROUP : z->nseg;
    for (long s = g * ZONE_GROUP; s < end; s++) {
        double d = zone_seg_dist2(z->seg + 4 * s, x, y);
        if (d < best)
            best = d;
    }
    return best;
}

/* Distance from (x, y) to the nearest polyline. */
static double zone_line_distance(const struct gdr_zone *z, double x, double y)
{
    long first = 0;
    double lb = INFINITY;
    for (long g = 0; g < z->ngroups; g++) {
        double d = zone_box_dist2(z->box + 4 * g, x, y);
        if (d < lb)
            lb = d, first = g;
    }
    double best = zone_group_dist2(z, first, x, y, INFINITY);
    for (long g = 0; g < z->ngroups; g++)
        if (g != first && zone_box_dist2(z->box + 4 * g, x, y) < best)
            best = zone_group_dist2(z, g, x, y, best);
    return sqrt(best);
}

double gdr_zone_distance(const struct gdr_zone *z, double x, double y)
{
    if (z == NULL || !isfinite(x) || !isfinite(y))
        return INFINITY;
    if (z->kind == ZONE_IMAGE)
        return zone_image_distance(z, x, y);
    double d = zone_line_distance(z, x, y) - z->half_width;
    return d > 0 ? d : 0;
}

double zone_score(const struct gdr_zone *z, double x, double y)
{
    if (z == NULL || !isfinite(x) || !isfinite(y))
        return 1;
    if (z->kind == ZONE_LINES) {
        double s = zone_line_distance(z, x, y) / z->half_width;
        return s < 1 ? s : 1;
    }
    /* bilinear between pixel centres, clamped at the border */
    double u = (x - z->x0) / z->px - 0.5, v = (z->y1 - y) / z->py - 0.5;
    u = u < 0 ? 0 : (u > (double)(z->w - 1) ? (double)(z->w - 1) : u);
    v = v < 0 ? 0 : (v > (double)(z->h - 1) ? (double)(z->h - 1) : v);
    long i = (long)u, j = (long)v;
    long i1 = i + 1 < z->w ? i + 1 : i, j1 = j + 1 < z->h ? j + 1 : j;
    double fu = u - (double)i, fv = v - (double)j;
    const uint16_t *r0 = z->value + j * z->w, *r1 = z->value + j1 * z->w;
    double top = (1 - fu) * r0[i] + fu * r0[i1], bottom = (1 - fu) * r1[i] + fu * r1[i1];
    return ((1 - fv) * top + fv * bottom) / z->maxval;
}

void gdr_zone_free(struct gdr_zone *z)
{
    if (z == NULL)
        return;
    gdr_free(z->value);
    gdr_free(z->nearest);
    gdr_free(z->seg);
    gdr_free(z->box);
    gdr_free(z->links);
    gdr_free(z);
}

void gdr_zone_shape(const struct gdr_zone *z, struct gdr_zone_shape *shape)
{
    if (shape == NULL)
        return;
    memset(shape, 0, sizeof *shape);
    if (z == NULL)
        return;
    if (z->kind == ZONE_IMAGE) {
        shape->width = z->w, shape->height = z->h;
        shape->pixels = z->value;
        shape->threshold = z->threshold;
        shape->rect[0] = z->x0, shape->rect[1] = z->y0;
        shape->rect[2] = z->x1, shape->rect[3] = z->y1;
        shape->nlinks = z->nlinks;
        shape->links = z->links;
    } else {
        shape->half_width = z->half_width;
    }
    shape->nsegments = z->nseg;
    shape->segments = z->seg;
}

/* ---- the image: nearest dark pixels ------------------------------------- */

/*
 * nearest[] for every pixel, given value[] and the threshold.  Pass 1 puts
 * in nearest[] the row of the nearest dark pixel in the same column (-1:
 * none); pass 2, row by row, takes the lower envelope of the parabolas
 * (i - q)^2 px^2 + f(q), f(q) the squared vertical distance of column q's
 * candidate, and stores the winning pixel's index.
 */
static enum gdr_status zone_transform(struct gdr_zone *z, double threshold,
                                      const char *name, struct gdr_error *err)
{
    long w = z->w, h = z->h, ndark = 0;
    int32_t *nr = z->nearest;
    int32_t *below = gdr_malloc_array((size_t)w, sizeof *below);
    int32_t *col = gdr_malloc_array((size_t)w, sizeof *col);
    int32_t *env = gdr_malloc_array((size_t)w, sizeof *env);
    double *f = gdr_malloc_array((size_t)w, sizeof *f);
    double *cut = gdr_malloc_array((size_t)w + 1, sizeof *cut);
    enum gdr_status st = GDR_OK;
    if (!below || !col || !env || !f || !cut) {
        st = io_fail(err, GDR_ERR_NOMEM, "out of memory reading %s", name);
        goto done;
    }
    /* pass 1: downwards the last dark row above, upwards the next below */
    for (long i = 0; i < w; i++)
        col[i] = -1, below[i] = -1;
    for (long j = 0; j < h; j++)
        for (long i = 0; i < w; i++) {
            if (z->value[j * w + i] < threshold)
                col[i] = (int32_t)j, ndark++;
            nr[j * w + i] = col[i];
        }
    if (ndark == 0) {
        st = io_fail(err, GDR_ERR_INPUT,
                     "%s: no pixel is darker than the threshold %.6g (of maxval %u), "
                     "so the zone is empty (give a larger @t=, or check the image)",
                     name, threshold, z->maxval);
        goto done;
    }
    for (long j = h - 1; j >= 0; j--)
        for (long i = 0; i < w; i++) {
            if (z->value[j * w + i] < threshold)
                below[i] = (int32_t)j;
            int32_t up = nr[j * w + i];
            if (below[i] >= 0 && (up < 0 || below[i] - j < j - up))
                nr[j * w + i] = below[i];
        }
    /* pass 2, per row */
    double px2 = z->px * z->px;
    for (long j = 0; j < h; j++) {
        int32_t *row = nr + j * w;
        long n = 0; /* parabolas in the envelope */
        for (long q = 0; q < w; q++) {
            col[q] = row[q];
            if (row[q] < 0)
                continue;
            double dy = (double)(row[q] - j) * z->py;
            f[q] = dy * dy;
            /* drop parabolas the new one hides */
            for (;;) {
                if (n == 0) {
                    env[n] = (int32_t)q, cut[n] = -INFINITY, n++;
                    break;
                }
                long r = env[n - 1];
                double s = ((f[q] + px2 * (double)q * (double)q) -
                            (f[r] + px2 * (double)r * (double)r)) /
                           (2 * px2 * (double)(q - r));
                if (s <= cut[n - 1]) {
                    n--;
                    continue;
                }
                env[n] = (int32_t)q, cut[n] = s, n++;
                break;
            }
        }
        long k = 0;
        for (long i = 0; i < w; i++) {
            while (k + 1 < n && cut[k + 1] < (double)i)
                k++;
            long q = env[k];
            row[i] = (int32_t)((long)col[q] * w + q);
        }
    }
done:
    gdr_free(below);
    gdr_free(col);
    gdr_free(env);
    gdr_free(f);
    gdr_free(cut);
    return st;
}

/* Bounding boxes of the segments, ZONE_GROUP at a time (see the top). */
static enum gdr_status zone_group(struct gdr_zone *z, const char *name, struct gdr_error *err)
{
    z->ngroups = (z->nseg + ZONE_GROUP - 1) / ZONE_GROUP;
    if (z->ngroups == 0)
        return GDR_OK;
    z->box = gdr_malloc_array((size_t)z->ngroups, 4 * sizeof *z->box);
    if (!z->box)
        return io_fail(err, GDR_ERR_NOMEM, "out of memory reading %s", name);
    for (long g = 0; g < z->ngroups; g++) {
        double *b = z->box + 4 * g;
        b[0] = b[1] = INFINITY, b[2] = b[3] = -INFINITY;
        for (long s = g * ZONE_GROUP; s < z->nseg && s < (g + 1) * ZONE_GROUP; s++)
            for (int e = 0; e < 4; e += 2) {
                const double *q = z->seg + 4 * s + e;
                b[0] = fmin(b[0], q[0]), b[1] = fmin(b[1], q[1]);
                b[2] = fmax(b[2], q[0]), b[3] = fmax(b[3], q[1]);
            }
    }
    return GDR_OK;
}

/* ---- the image: the ridge ---------------------------------------------- */

static enum gdr_status zone_add_link(struct gdr_zone *z, long *cap, long a, long b)
{
    if (z->nlinks == *cap) {
        long ncap = *cap ? 2 * *cap : 1024;
        double *grown = gdr_realloc(z->links, (size_t)ncap * 4 * sizeof *grown);
        if (!grown)
            return GDR_ERR_NOMEM;
        z->links = grown, *cap = ncap;
    }
    double *l = z->links + 4 * z->nlinks++;
    l[0] = z->seg[4 * a], l[1] = z->seg[4 * a + 1];
    l[2] = z->seg[4 * b], l[3] = z->seg[4 * b + 1];
    return GDR_OK;
}

/*
 * For pictures only (gdr_zone_shape; the strategy never sees them): the
 * ridge points, at most one a pixel and in row-major order (where[k] is the
 * pixel of point k), joined to those of the 8 adjacent pixels, so that the
 * centre line reads as a line at any zoom.  A diagonal is left out where
 * the two points are already joined through an orthogonal neighbour.  Two
 * rows of w indices suffice: the row of the points being joined, and the row
 * above it.
 */
static enum gdr_status zone_link(struct gdr_zone *z, const int32_t *where, const char *name,
                                 struct gdr_error *err)
{
    long w = z->w, n = z->nseg, cap = 0;
    int32_t *prev = gdr_malloc_array((size_t)w, sizeof *prev);
    int32_t *cur = gdr_malloc_array((size_t)w, sizeof *cur);
    enum gdr_status st = GDR_OK;
    if (!prev || !cur) {
        st = GDR_ERR_NOMEM;
        goto done;
    }
    for (long i = 0; i < w; i++)
        prev[i] = cur[i] = -1;
    long ps = 0, pe = 0, prow = -2; /* prev holds the points [ps, pe) of row prow */
    for (long k = 0; k < n && st == GDR_OK;) {
        long j = where[k] / w, e = k;
        while (e < n && where[e] / w == j)
            e++;
        if (prow != j - 1) { /* the row above has no point */
            for (long m = ps; m < pe; m++)
                prev[where[m] % w] = -1;
            ps = pe = k;
        }
        for (long m = k; m < e; m++)
            cur[where[m] % w] = (int32_t)m;
        for (long m = k; m < e && st == GDR_OK; m++) {
            long i = where[m] % w;
            long west = i > 0 ? cur[i - 1] : -1, east = i + 1 < w ? cur[i + 1] : -1;
            long north = prev[i], nw = i > 0 ? prev[i - 1] : -1;
            long ne = i + 1 < w ? prev[i + 1] : -1;
            if (west >= 0)
                st = zone_add_link(z, &cap, west, m);
            if (st == GDR_OK && north >= 0)
                st = zone_add_link(z, &cap, north, m);
            if (st == GDR_OK && nw >= 0 && west < 0 && north < 0)
                st = zone_add_link(z, &cap, nw, m);
            if (st == GDR_OK && ne >= 0 && east < 0 && north < 0)
                st = zone_add_link(z, &cap, ne, m);
        }
        for (long m = ps; m < pe; m++)
            prev[where[m] % w] = -1;
        for (long m = k; m < e; m++) {
            long i = where[m] % w;
            prev[i] = cur[i], cur[i] = -1;
        }
        ps = k, pe = e, prow = j;
        k = e;
    }
done:
    gdr_free(prev);
    gdr_free(cur);
    if (st != GDR_OK)
        return io_fail(err, GDR_ERR_NOMEM, "out of memory reading %s", name);
    return GDR_OK;
}

/*
 * The centre line of an image's dark band is its ridge of darkest values.
 * It is found to a fraction of a pixel, as points: the image is smoothed by
 * the binomial filter [1 4 6 4 1] / 16 along rows and columns (a Gaussian of
 * one pixel, in exact integer arithmetic), and at each dark pixel a local
 * quadratic (central differences) gives the gradient g and the Hessian H.
 * Across a valley H has a large positive eigenvalue l with unit eigenvector
 * n; the Newton step -(g.n)/l n along n reaches the valley's floor.  When
 * that step stays inside the pixel, the pixel holds a ridge point there.
 * The points (about one per pixel along the band) are stored as segments of
 * length zero, so the polylines' search (zone_line_in_disk) serves both.
 */
static enum gdr_status zone_ridge(struct gdr_zone *z, double threshold, const char *name,
                                  struct gdr_error *err)
{
    long w = z->w, h = z->h, cap = 0;
    static const uint32_t k5[5] = {1, 4, 6, 4, 1};
    /* rings of rows, so the memory is O(w): the rows filtered along x of
     * the (clamped) rows j - 2 .. j + 2, and the smoothed rows j - 1 .. j + 1 */
    uint32_t *tmp = gdr_malloc_array((size_t)(5 * w), sizeof *tmp);
    uint32_t *sm = gdr_malloc_array((size_t)(3 * w), sizeof *sm);
    int32_t *where = NULL; /* the pixel of each point, for zone_link */
    enum gdr_status st = GDR_OK;
    if (!tmp || !sm) {
        st = io_fail(err, GDR_ERR_NOMEM, "out of memory reading %s", name);
        goto done;
    }
    double hx = z->px, hy = z->py;
    for (long r = -4; r < h; r++) {
        /* the row filtered along x of row r + 2 (clamped to the image) */
        long src = zone_clampl((double)(r + 2), h);
        uint32_t *t = tmp + ((r + 2 + 5) % 5) * w;
        for (long i = 0; i < w; i++) {
            uint32_t acc = 0;
            for (int d = -2; d <= 2; d++)
                acc += k5[d + 2] * z->value[src * w + zone_clampl((double)(i + d), w)];
            t[i] = acc;
        }
        if (r < 0)
            continue;
        /* smoothed row r, 256 x the filtered value exactly (65535 * 256 < 2^32) */
        uint32_t *out = sm + (r % 3) * w;
        for (long i = 0; i < w; i++) {
            uint32_t acc = 0;
            for (int d = -2; d <= 2; d++)
                acc += k5[d + 2] * tmp[((r + d + 5) % 5) * w + i];
            out[i] = acc;
        }
        /* row j = r - 1 now has both neighbours */
        long j = r - 1;
        if (j < 1 || j + 1 >= h)
            continue;
        for (long i = 1; i + 1 < w; i++) {
            if (!(z->value[j * w + i] < threshold))
                continue;
#define S(di, dj) ((double)sm[((j + (dj)) % 3) * w + (i + (di))])
            double gx = (S(1, 0) - S(-1, 0)) / (2 * hx);
            double gy = (S(0, -1) - S(0, 1)) / (2 * hy);
            double hxx = (S(1, 0) - 2 * S(0, 0) + S(-1, 0)) / (hx * hx);
            double hyy = (S(0, -1) - 2 * S(0, 0) + S(0, 1)) / (hy * hy);
            double hxy = -(S(1, 1) - S(1, -1) - S(-1, 1) + S(-1, -1)) / (4 * hx * hy);
            double m = 0.5 * (hxx + hyy), dd = 0.5 * (hxx - hyy);
            double l = m + sqrt(dd * dd + hxy * hxy);
            if (!(l > 0))
                continue;
            /* the eigenvector of l: (hxy, l - hxx) or (l - hyy, hxy) */
            double nx = hxy, ny = l - hxx;
            if (fabs(l - hyy) > fabs(ny))
                nx = l - hyy, ny = hxy;
            double nn = sqrt(nx * nx + ny * ny);
            if (!(nn > 0)) /* H = l I: any direction; take the gradient's */
                nx = gx, ny = gy, nn = sqrt(gx * gx + gy * gy);
            if (!(nn > 0))
                nx = 1, ny = 0, nn = 1;
            nx /= nn, ny /= nn;
            /* a valley floor: no darker than both neighbours across it
             * (this drops the dark side of the band's blurred edges) */
            int di = nx > ZONE_S22 ? 1 : (nx < -ZONE_S22 ? -1 : 0);
            int dj = ny > ZONE_S22 ? -1 : (ny < -ZONE_S22 ? 1 : 0);
            if (S(0, 0) > S(di, dj) || S(0, 0) > S(-di, -dj))
                continue;
            double step = -(gx * nx + gy * ny) / l;
            double ox = step * nx / hx, oy = -step * ny / hy; /* in pixels, column / row */
#undef S
            if (!(fabs(ox) <= 0.5) || !(fabs(oy) <= 0.5))
                continue;
            if (z->nseg == cap) {
                long ncap = cap ? 2 * cap : 1024;
                double *grown = gdr_realloc(z->seg, (size_t)ncap * 4 * sizeof *grown);
                if (grown)
                    z->seg = grown;
                int32_t *grown_where = gdr_realloc(where, (size_t)ncap * sizeof *where);
                if (grown_where)
                    where = grown_where;
                if (!grown || !grown_where) {
                    st = io_fail(err, GDR_ERR_NOMEM, "out of memory reading %s", name);
                    goto done;
                }
                cap = ncap;
            }
            where[z->nseg] = (int32_t)(j * w + i);
            double *s = z->seg + 4 * z->nseg++;
            s[0] = s[2] = z->x0 + ((double)i + 0.5 + ox) * hx;
            s[1] = s[3] = z->y1 - ((double)j + 0.5 + oy) * hy;
        }
    }
    st = zone_group(z, name, err);
    if (st == GDR_OK)
        st = zone_link(z, where, name, err);
done:
    gdr_free(tmp);
    gdr_free(sm);
    gdr_free(where);
    return st;
}

/* ---- the PGM reader ------------------------------------------------------ */

struct zone_pgm {
    FILE *f;
    const char *name;
    long line;
    struct gdr_error *err;
    long w;                    /* the width, for pixel positions */
    long token_line;           /* the line of the last number read */
};

#if defined(__GNUC__) || defined(__clang__)
__attribute__((format(printf, 2, 3)))
#endif
static enum gdr_status zone_pgm_fail(struct zone_pgm *p, const char *fmt, ...)
{
    char what[900];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    return io_fail(p->err, GDR_ERR_INPUT, "%s:%ld: %s", p->name, p->line, what);
}

static enum gdr_status zone_pgm_ioerror(struct zone_pgm *p)
{
    char why[256];
    return io_fail(p->err, GDR_ERR_IO, "cannot read %s: %s", p->name,
                   io_strerror(errno ? errno : EIO, why, sizeof why));
}

/* Skip whitespace and '#' comments; returns the next byte (not consumed). */
static int zone_pgm_skip(struct zone_pgm *p)
{
    for (;;) {
        int c = getc(p->f);
        if (c == '#') {
            while ((c = getc(p->f)) != EOF && c != '\n')
                ;
        }
        if (c == '\n')
            p->line++;
        if (c == EOF || !isspace(c)) {
            if (c != EOF)
                ungetc(c, p->f);
            return c;
        }
    }
}

/* A decimal whole number in [lo, hi] called `what`. */
static enum gdr_status zone_pgm_number(struct zone_pgm *p, const char *item, long k,
                                       long lo, long hi, long *out)
{
    /* the item's name, made only for a message: "width", "pixel (row 3, column 7)" */
    char what[96];
    if (k >= 0)
        snprintf(what, sizeof what, "value of pixel (row %ld, column %ld)", k / p->w, k % p->w);
    else
        snprintf(what, sizeof what, "%s", item);
    int c = zone_pgm_skip(p);
    if (c == EOF) {
        if (ferror(p->f))
            return zone_pgm_ioerror(p);
        return zone_pgm_fail(p, "the file ends before the %s", what);
    }
    if (!isdigit(c)) {
        char bad = isprint(c) ? (char)c : '?';
        return zone_pgm_fail(p, "the %s is not a whole number (found '%c')", what, bad);
    }
    p->token_line = p->line;
    long v = 0;
    int big = 0;
    while ((c = getc(p->f)) != EOF && isdigit(c)) {
        if (v > (LONG_MAX - 9) / 10)
            big = 1;
        else
            v = v * 10 + (c - '0');
    }
    if (c != EOF) {
        if (!isspace(c) && c != '#') {
            char bad = isprint(c) ? (char)c : '?';
            return zone_pgm_fail(p, "the %s is followed by '%c', not by a blank", what, bad);
        }
        ungetc(c, p->f);
    }
    if (big || v > hi)
        return zone_pgm_fail(p, "the %s is more than gdr accepts (at most %ld)", what, hi);
    if (v < lo)
        return zone_pgm_fail(p, "the %s %ld is less than %ld", what, v, lo);
    *out = v;
    return GDR_OK;
}

static enum gdr_status zone_read_pgm(struct gdr_zone *z, const char *name,
                                     struct gdr_error *err)
{
    char why[256];
    struct zone_pgm p = {NULL, name, 1, err, 1, 1};
    unsigned char *buf = NULL;
    enum gdr_status st = GDR_OK;

    p.f = fopen(name, "rb");
    if (p.f == NULL)
        return io_fail(err, GDR_ERR_IO, "cannot open %s: %s", name,
                       io_strerror(errno, why, sizeof why));
    int m0 = getc(p.f), m1 = getc(p.f);
    int binary = m0 == 'P' && m1 == '5';
    if (!(m0 == 'P' && (m1 == '2' || m1 == '5'))) {
        if (ferror(p.f))
            st = zone_pgm_ioerror(&p);
        else if (m0 == 'P' && m1 >= '1' && m1 <= '7' && m1 != '2' && m1 != '5')
            st = zone_pgm_fail(&p, "a P%c image is not a greyscale PGM: convert it "
                               "to one (P2 or P5) first", m1);
        else
            st = zone_pgm_fail(&p, "not a PGM image (a PGM starts with \"P2\" or \"P5\")");
        goto done;
    }
    long w, h, maxval;
    if ((st = zone_pgm_number(&p, "width", -1, 1, ZONE_MAX_PIXELS, &w)) != GDR_OK ||
        (st = zone_pgm_number(&p, "height", -1, 1, ZONE_MAX_PIXELS, &h)) != GDR_OK)
        goto done;
    if (w * h > ZONE_MAX_PIXELS) {
        st = zone_pgm_fail(&p, "the image is %ld x %ld = %ld pixels, more than gdr "
                           "accepts (at most %ld)", w, h, w * h, ZONE_MAX_PIXELS);
        goto done;
    }
    if ((st = zone_pgm_number(&p, "maxval", -1, 1, 65535, &maxval)) != GDR_OK)
        goto done;
    z->w = w, z->h = h, z->maxval = (unsigned)maxval;
    p.w = w;
    z->value = gdr_malloc_array((size_t)(w * h), sizeof *z->value);
    z->nearest = gdr_malloc_array((size_t)(w * h), sizeof *z->nearest);
    if (!z->value || !z->nearest) {
        st = io_fail(err, GDR_ERR_NOMEM, "out of memory reading %s", name);
        goto done;
    }
    long n = w * h;
    if (binary) {
        /* exactly one whitespace byte ends the header */
        int c = getc(p.f);
        if (c == EOF || !isspace(c)) {
            st = c == EOF ? zone_pgm_fail(&p, "the file ends before the pixel data")
                          : zone_pgm_fail(&p, "the maxval must be followed by one blank "
                                          "before the pixel data");
            goto done;
        }
        if (c == '\n')
            p.line++;
        size_t bytes = maxval > 255 ? 2 : 1;
        buf = gdr_malloc_array((size_t)w, bytes);
        if (!buf) {
            st = io_fail(err, GDR_ERR_NOMEM, "out of memory reading %s", name);
            goto done;
        }
        for (long j = 0; j < h; j++) {
            size_t got = fread(buf, bytes, (size_t)w, p.f);
            if (got < (size_t)w) {
                if (ferror(p.f))
                    st = zone_pgm_ioerror(&p);
                else
                    st = zone_pgm_fail(&p, "the pixel data ends after %ld of the %ld "
                                       "pixels (the file is truncated)",
                                       j * w + (long)got, n);
                goto done;
            }
            for (long i = 0; i < w; i++) {
                unsigned v = bytes == 2 ? (unsigned)buf[2 * i] << 8 | buf[2 * i + 1]
                                        : buf[i];
                if (v > (unsigned)maxval) {
                    st = zone_pgm_fail(&p, "pixel (row %ld, column %ld) is %u, more than "
                                       "the maxval %ld", j, i, v, maxval);
                    goto done;
                }
                z->value[j * w + i] = (uint16_t)v;
            }
        }
        /* only blanks may follow: the file holds one image */
        int t;
        while ((t = getc(p.f)) != EOF)
            if (!isspace(t)) {
                st = zone_pgm_fail(&p, "data follows the last pixel (gdr reads a single "
                                   "image per file)");
                goto done;
            }
        if (ferror(p.f)) {
            st = zone_pgm_ioerror(&p);
            goto done;
        }
    } else {
        for (long k = 0; k < n; k++) {
            long v;
            if (zone_pgm_skip(&p) == EOF && !ferror(p.f)) {
                p.line = p.token_line; /* the last line with data */
                st = zone_pgm_fail(&p, "the pixel data ends after %ld of the %ld pixels "
                                   "(the file is truncated)", k, n);
                goto done;
            }
            if ((st = zone_pgm_number(&p, NULL, k, 0, maxval, &v)) != GDR_OK)
                goto done;
            z->value[k] = (uint16_t)v;
        }
        if (zone_pgm_skip(&p) != EOF) {
            st = zone_pgm_fail(&p, "data follows the last of the %ld pixels (gdr reads a "
                               "single image per file)", n);
            goto done;
        }
        if (ferror(p.f)) {
            st = zone_pgm_ioerror(&p);
            goto done;
        }
    }
done:
    gdr_free(buf);
    if (fclose(p.f) != 0 && st == GDR_OK)
        st = io_fail(err, GDR_ERR_IO, "cannot read %s: %s", name,
                     io_strerror(errno, why, sizeof why));
    return st;
}

/* ---- the polyline reader ------------------------------------------------- */

static enum gdr_status zone_add_segment(struct gdr_zone *z, long *cap, const double *a,
                                        const double *b, struct io_reader *r)
{
    if (z->nseg == *cap) {
        long ncap = *cap ? 2 * *cap : 256;
        double *grown = gdr_realloc(z->seg, (size_t)ncap * 4 * sizeof *grown);
        if (!grown)
            return io_fail(r->err, GDR_ERR_NOMEM, "out of memory reading %s", r->lines.name);
        z->seg = grown, *cap = ncap;
    }
    double *s = z->seg + 4 * z->nseg++;
    s[0] = a[0], s[1] = a[1], s[2] = b[0], s[3] = b[1];
    return GDR_OK;
}

static enum gdr_status zone_read_lines(struct gdr_zone *z, const char *name,
                                       struct gdr_error *err)
{
    struct io_reader r;
    enum gdr_status st = io_reader_begin(&r, NULL, name, "gdr_zone_read", err);
    long cap = 0, total = 0, npoly = 0;
    int rc;

    if (st != GDR_OK)
        return io_reader_close(&r, st);
    if (strcmp(r.fields[0], "zone") != 0 || r.nfields != 2) {
        st = io_reader_fail(&r, "the header must be \"zone <half-width>\" (this is not a "
                            "zone file%s)", r.nfields >= 1 && r.fields[0][0] == 'P' &&
                            (r.fields[0][1] == '2' || r.fields[0][1] == '5')
                            ? "; a PGM image needs its world rectangle: "
                              "--zone=IMAGE.pgm@x0,y0,x1,y1" : "");
        return io_reader_close(&r, st);
    }
    double hw;
    if (io_parse_real(r.fields[1], &hw) != 0 || !isfinite(hw) || !(hw > 0)) {
        st = io_reader_fail(&r, "the half-width \"%s\" is not a positive number%s",
                            r.fields[1], io_hint(r.fields[1]));
        return io_reader_close(&r, st);
    }
    z->half_width = hw;
    while ((rc = io_reader_next(&r)) > 0) {
        long n;
        npoly++;
        int closed = r.nfields == 2 && strcmp(r.fields[1], "closed") == 0;
        if (r.nfields > 2 || (r.nfields == 2 && !closed)) {
            st = io_reader_fail(&r, "polyline %ld: expected \"<points>\" or \"<points> "
                                "closed\"", npoly);
            return io_reader_close(&r, st);
        }
        if ((st = io_reader_count(&r, r.fields[0], "number of points", ZONE_MAX_POINTS - total,
                                  &n)) != GDR_OK)
            return io_reader_close(&r, st);
        if (n < 1) {
            st = io_reader_fail(&r, "polyline %ld has no points", npoly);
            return io_reader_close(&r, st);
        }
        total += n;
        double first[2] = {0, 0}, prev[2] = {0, 0};
        for (long k = 0; k < n; k++) {
            double q[2];
            rc = io_reader_next(&r);
            if (rc < 0)
                return io_reader_close(&r, r.err->status);
            if (rc == 0) {
                st = io_reader_fail(&r, "the file ends after %ld of the %ld points of "
                                    "polyline %ld", k, n, npoly);
                return io_reader_close(&r, st);
            }
            if (r.nfields != 2) {
                st = io_reader_fail(&r, "point %ld of polyline %ld has %d fields, expected "
                                    "2 (x y)", k + 1, npoly, r.nfields);
                return io_reader_close(&r, st);
            }
            if ((st = io_reader_real(&r, r.fields[0], "point", k + 1, "x coordinate",
                                     &q[0])) != GDR_OK ||
                (st = io_reader_real(&r, r.fields[1], "point", k + 1, "y coordinate",
                                     &q[1])) != GDR_OK)
                return io_reader_close(&r, st);
            if (!isfinite(q[0]) || !isfinite(q[1])) {
                st = io_reader_fail(&r, "point %ld of polyline %ld is not finite", k + 1, npoly);
                return io_reader_close(&r, st);
            }
            if (k == 0) {
                first[0] = q[0], first[1] = q[1];
                if (n == 1)
                    st = zone_add_segment(z, &cap, q, q, &r);
            } else {
                st = zone_add_segment(z, &cap, prev, q, &r);
            }
            if (st != GDR_OK)
                return io_reader_close(&r, st);
            prev[0] = q[0], prev[1] = q[1];
        }
        if (closed && n > 2 && (st = zone_add_segment(z, &cap, prev, first, &r)) != GDR_OK)
            return io_reader_close(&r, st);
    }
    if (rc < 0)
        return io_reader_close(&r, r.err->status);
    if (npoly == 0) {
        st = io_reader_fail(&r, "the zone file lists no polyline (after the header: "
                            "\"<points>\", then one \"x y\" line per point)");
        return io_reader_close(&r, st);
    }
    st = io_reader_close(&r, GDR_OK);
    if (st != GDR_OK)
        return st;
    return zone_group(z, name, err);
}

/* ---- the SPEC ------------------------------------------------------------ */

static enum gdr_status zone_spec_fail(struct gdr_error *err, const char *spec,
                                      const char *what)
{
    return io_fail(err, GDR_ERR_USAGE, "--zone=%s: %s (give --zone=IMAGE.pgm@x0,y0,x1,y1"
                   "[@t=T] or --zone=FILE.zone; see gdr(1))", spec, what);
}

/* The numbers of "a,b,c,d" (n of them) in s; 0 or -1. */
static int zone_spec_numbers(const char *s, double *v, int n)
{
    char tok[IO_MAX_TOKEN + 1];
    for (int k = 0; k < n; k++) {
        const char *end = strchr(s, ',');
        size_t len = end && k < n - 1 ? (size_t)(end - s) : strlen(s);
        if (len == 0 || len > IO_MAX_TOKEN)
            return -1;
        memcpy(tok, s, len);
        tok[len] = '\0';
        if (io_parse_real(tok, &v[k]) != 0 || !isfinite(v[k]))
            return -1;
        s += len;
        if (k < n - 1) {
            if (*s != ',')
                return -1;
            s++;
        }
    }
    return *s == '\0' ? 0 : -1;
}

static enum gdr_status zone_parse(const char *spec, struct gdr_zone *z,
                                  struct gdr_error *err)
{
    size_t len = strlen(spec);
    char *name = gdr_malloc(len + 1);
    if (!name)
        return io_fail(err, GDR_ERR_NOMEM, "out of memory");
    memcpy(name, spec, len + 1);
    enum gdr_status st = GDR_OK;
    char *at = strrchr(name, '@');
    if (at == NULL) {
        z->kind = ZONE_LINES;
        st = zone_read_lines(z, name, err);
        gdr_free(name);
        return st;
    }
    double threshold = 0.5, rect[4];
    if (strncmp(at + 1, "t=", 2) == 0) {
        if (zone_spec_numbers(at + 3, &threshold, 1) != 0 || !(threshold > 0) ||
            !(threshold <= 1)) {
            st = zone_spec_fail(err, spec, "the threshold t= must be a number in (0, 1], a "
                                "fraction of the image's maxval");
            goto done;
        }
        *at = '\0';
        at = strrchr(name, '@');
        if (at == NULL) {
            st = zone_spec_fail(err, spec, "an image needs its world rectangle "
                                "@x0,y0,x1,y1");
            goto done;
        }
    }
    if (zone_spec_numbers(at + 1, rect, 4) != 0) {
        st = zone_spec_fail(err, spec, "after '@' gdr expects the image's world rectangle "
                            "as four numbers x0,y0,x1,y1");
        goto done;
    }
    if (!(rect[2] > rect[0]) || !(rect[3] > rect[1])) {
        st = zone_spec_fail(err, spec, "the world rectangle x0,y0,x1,y1 needs x1 > x0 "
                            "and y1 > y0");
        goto done;
    }
    *at = '\0';
    if (name[0] == '\0') {
        st = zone_spec_fail(err, spec, "no image file name before '@'");
        goto done;
    }
    z->kind = ZONE_IMAGE;
    z->x0 = rect[0], z->y0 = rect[1], z->x1 = rect[2], z->y1 = rect[3];
    if ((st = zone_read_pgm(z, name, err)) != GDR_OK)
        goto done;
    z->px = (z->x1 - z->x0) / (double)z->w;
    z->py = (z->y1 - z->y0) / (double)z->h;
    if (!(z->px > 0) || !(z->py > 0) || !isfinite(z->px) || !isfinite(z->py)) {
        st = zone_spec_fail(err, spec, "the world rectangle is too small or too large "
                            "for the image's pixels");
        goto done;
    }
    z->threshold = threshold * (double)z->maxval;
    st = zone_transform(z, threshold * (double)z->maxval, name, err);
    if (st == GDR_OK)
        st = zone_ridge(z, threshold * (double)z->maxval, name, err);
done:
    gdr_free(name);
    return st;
}

enum gdr_status gdr_zone_read(const char *spec, struct gdr_zone **zone,
                              struct gdr_error *err)
{
    struct io_locale loc;
    if (zone == NULL)
        return io_fail(err, GDR_ERR_INTERNAL, "gdr_zone_read: zone is NULL");
    *zone = NULL;
    if (spec == NULL || spec[0] == '\0')
        return io_fail(err, GDR_ERR_USAGE, "--zone needs a value: --zone=IMAGE.pgm@x0,y0,"
                       "x1,y1[@t=T] or --zone=FILE.zone (see gdr(1))");
    struct gdr_zone *z = gdr_calloc(1, sizeof *z);
    if (z == NULL)
        return io_fail(err, GDR_ERR_NOMEM, "out of memory");
    if (io_locale_enter(&loc) != GDR_OK) {
        gdr_free(z);
        return io_fail(err, GDR_ERR_NOMEM, "out of memory");
    }
    enum gdr_status st = zone_parse(spec, z, err);
    io_locale_leave(&loc);
    if (st != GDR_OK) {
        gdr_zone_free(z);
        return st;
    }
    *zone = z;
    return GDR_OK;
}

/* ---- the strategy -------------------------------------------------------- */

/* Unit vectors: 8 at 45-degree and 16 at 22.5-degree steps (constants, not
 * libm, so every machine gets the same bits). */
static const double zone_ring8[8][2] = {
    {1, 0}, {ZONE_S45, ZONE_S45}, {0, 1}, {-ZONE_S45, ZONE_S45},
    {-1, 0}, {-ZONE_S45, -ZONE_S45}, {0, -1}, {ZONE_S45, -ZONE_S45},
};
static const double zone_ring16[16][2] = {
    {1, 0}, {ZONE_C22, ZONE_S22}, {ZONE_S45, ZONE_S45}, {ZONE_S22, ZONE_C22},
    {0, 1}, {-ZONE_S22, ZONE_C22}, {-ZONE_S45, ZONE_S45}, {-ZONE_C22, ZONE_S22},
    {-1, 0}, {-ZONE_C22, -ZONE_S22}, {-ZONE_S45, -ZONE_S45}, {-ZONE_S22, -ZONE_C22},
    {0, -1}, {ZONE_S22, -ZONE_C22}, {ZONE_S45, -ZONE_S45}, {ZONE_C22, -ZONE_S22},
};

#define ZONE_CANDIDATES (2 + 8 + 16)
/* Scores closer than this count as equal, and the size target decides. */
#define ZONE_TIE 0.02

struct zone_candidate {
    double p[2];
    double dist;               /* to the zone; 0 inside */
    double score;              /* zone_score when inside */
    double size;               /* distance to the size target */
};

static int zone_better(const struct zone_candidate *a, const struct zone_candidate *b,
                       double tie_dist)
{
    int ain = a->dist == 0, bin = b->dist == 0;
    if (ain != bin)
        return ain;
    if (ain) {
        if (fabs(a->score - b->score) > ZONE_TIE)
            return a->score < b->score;
    } else if (fabs(a->dist - b->dist) > tie_dist) {
        return a->dist < b->dist;
    }
    return a->size < b->size;
}

static void zone_rate(const struct gdr_zone *z, struct zone_candidate *c,
                      const double target[2])
{
    c->dist = gdr_zone_distance(z, c->p[0], c->p[1]);
    c->score = c->dist == 0 ? zone_score(z, c->p[0], c->p[1]) : 1;
    double dx = c->p[0] - target[0], dy = c->p[1] - target[1];
    c->size = sqrt(dx * dx + dy * dy);
}

/* Sort by preference (insertion sort: 26 items, deterministic). */
static void zone_sort(struct zone_candidate *c, int n, double tie_dist)
{
    for (int i = 1; i < n; i++) {
        struct zone_candidate t = c[i];
        int j = i;
        while (j > 0 && zone_better(&t, &c[j - 1], tie_dist)) {
            c[j] = c[j - 1];
            j--;
        }
        c[j] = t;
    }
}

/*
 * The disk searched: the selection disk when the proof applies.  Above
 * 20.7 degrees the core gives no region (radius 0, a hint only); then 0.3
 * r, the proof's disk at 10 degrees, which keeps every new vertex at least
 * 0.7 r from the old ones (the circumdisk is empty); of r/10, 0.2 r and
 * 0.3 r it crossed the line least, with as many Steiner points.
 */
static double zone_disk(const struct gdr_bad_triangle *t)
{
    if (t->in_theory)
        return t->region_reach > t->region_radius ? t->region_reach : t->region_radius;
    if (t->region_radius > 0)
        return t->region_radius;
    return 0.3 * t->radius;
}

/* Within the proof the disk holds the whole selection region, which may be
 * smaller (E(t) reaches deep into the circumdisk only towards the shortest
 * edge): a point must also be in it.  Without a view, the disk is all. */
static int zone_usable(const struct gdr_bad_triangle *t, const struct gdr_view *v, const double p[2])
{
    return !t->in_theory || v == NULL || gdr_view_in_region(v, p) != 0;
}

/* One number to minimise: the score (in [0, 1]) inside the zone, more than
 * 2 outside it, growing with the distance. */
static double zone_objective(const struct gdr_zone *z, const double p[2], double R)
{
    double d = gdr_zone_distance(z, p[0], p[1]);
    return d == 0 ? zone_score(z, p[0], p[1]) : 2 + d / R;
}

/*
 * Polish the best sample p: a compass search inside the disk (centre o,
 * radius R), steps R/4, R/8, ... R/256 along the 8 unit vectors, moving to the
 * best improving neighbour.  The 26 samples may all miss a zone thinner
 * than their spacing (about R/2) or stop a little off its darkest ridge;
 * this walks into it and along the gradient to the ridge or centre line.
 */
static void zone_polish(const struct gdr_zone *z, double p[2], const double o[2], double R)
{
    double f = zone_objective(z, p, R), step = 0.25 * R;
    for (int round = 0; round < 24 && step > R / 256; round++) {
        int best = -1;
        double fbest = f, q[2];
        for (int k = 0; k < 8; k++) {
            q[0] = p[0] + step * zone_ring8[k][0], q[1] = p[1] + step * zone_ring8[k][1];
            double dx = q[0] - o[0], dy = q[1] - o[1];
            if (dx * dx + dy * dy > R * R)
                continue;
            double fq = zone_objective(z, q, R);
            if (fq < fbest)
                fbest = fq, best = k;
        }
        if (best < 0) {
            step *= 0.5;
            continue;
        }
        p[0] += step * zone_ring8[best][0], p[1] += step * zone_ring8[best][1];
        f = fbest;
    }
}

/*
 * The centre line: the polylines, or the image's ridge points.  The point of
 * it inside the disk (o, R) nearest to q goes to out; 0 when the line does
 * not meet the disk.  A segment is clipped to the disk (a quadratic in its
 * parameter), then the clipped piece's point nearest q is taken and checked
 * against the disk again, as rounding may have put it a hair outside.
 */
static int zone_line_in_disk(const struct gdr_zone *z, const double o[2], double R,
                             const double q[2], double out[2],
                             const struct gdr_bad_triangle *bt, const struct gdr_view *v)
{
    int found = 0;
    double best = INFINITY;
    for (long g = 0; g < z->ngroups; g++) {
        if (zone_box_dist2(z->box + 4 * g, o[0], o[1]) > R * R)
            continue;
        long end = (g + 1) * ZONE_GROUP < z->nseg ? (g + 1) * ZONE_GROUP : z->nseg;
        for (long k = g * ZONE_GROUP; k < end; k++) {
            const double *s = z->seg + 4 * k;
            double ex = s[2] - s[0], ey = s[3] - s[1];
            double wx = s[0] - o[0], wy = s[1] - o[1];
            double l2 = ex * ex + ey * ey, t0 = 0, t1 = 0;
            if (l2 > 0) {
                /* |w + t e|^2 <= R'^2, R' a hair smaller than R */
                double b = wx * ex + wy * ey, rr = R * (1 - 1e-9);
                double disc = b * b - l2 * (wx * wx + wy * wy - rr * rr);
                if (!(disc >= 0))
                    continue;
                double sq = sqrt(disc);
                t0 = (-b - sq) / l2, t1 = (-b + sq) / l2;
                t0 = t0 > 0 ? t0 : 0, t1 = t1 < 1 ? t1 : 1;
                if (!(t0 <= t1))
                    continue;
            }
            double t = l2 > 0 ? ((q[0] - s[0]) * ex + (q[1] - s[1]) * ey) / l2 : 0;
            t = t < t0 ? t0 : (t > t1 ? t1 : t);
            /* the region's part of [t0, t1] is one interval (it is convex):
             * find a point of it by samples, then the one nearest t by
             * bisection towards t */
            double pt[2] = {s[0] + t * ex, s[1] + t * ey};
            if (l2 > 0 && !zone_usable(bt, v, pt)) {
                double in = -1;
                for (int j = 0; j <= 16 && in < 0; j++) {
                    double u = t0 + (t1 - t0) * j / 16.0;
                    double pu[2] = {s[0] + u * ex, s[1] + u * ey};
                    if (zone_usable(bt, v, pu))
                        in = u;
                }
                if (in < 0)
                    continue;
                double lo = in, hi = t;
                for (int j = 0; j < 40; j++) {
                    double mid = 0.5 * (lo + hi);
                    double pm[2] = {s[0] + mid * ex, s[1] + mid * ey};
                    if (zone_usable(bt, v, pm))
                        lo = mid;
                    else
                        hi = mid;
                }
                t = lo;
            }
            /* the segment's own ends exactly, else a + t e */
            double p[2] = {t == 0 ? s[0] : (t == 1 ? s[2] : s[0] + t * ex),
                           t == 0 ? s[1] : (t == 1 ? s[3] : s[1] + t * ey)};
            double dx = p[0] - o[0], dy = p[1] - o[1];
            if (!(dx * dx + dy * dy <= R * R))
                continue;
            double d = (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]);
            /* a vertex of the line (t 0 or 1) is exactly on it, a + t e
             * only to within rounding: vertices first */
            int vertex = t == 0 || t == 1;
            if (vertex > found - 1 || (vertex == found - 1 && d < best))
                best = d, out[0] = p[0], out[1] = p[1], found = 1 + vertex;
        }
    }
    return found > 0;
}

/* The parameter t (|t - 1/2| <= h) nearest 1/2 at which segment a-b meets
 * a polyline; 0 when none does (and always for an image). */
static int zone_line_on_segment(const struct gdr_zone *z, const double a[2], const double b[2],
                                double h, double *tbest)
{
    if (z->kind != ZONE_LINES)
        return 0;
    double ex = b[0] - a[0], ey = b[1] - a[1];
    double box[4] = {fmin(a[0], b[0]), fmin(a[1], b[1]), fmax(a[0], b[0]), fmax(a[1], b[1])};
    int found = 0;
    for (long g = 0; g < z->ngroups; g++) {
        const double *gb = z->box + 4 * g;
        if (gb[0] > box[2] || gb[2] < box[0] || gb[1] > box[3] || gb[3] < box[1])
            continue;
        long end = (g + 1) * ZONE_GROUP < z->nseg ? (g + 1) * ZONE_GROUP : z->nseg;
        for (long k = g * ZONE_GROUP; k < end; k++) {
            const double *s = z->seg + 4 * k;
            double fx = s[2] - s[0], fy = s[3] - s[1];
            double den = ex * fy - ey * fx;
            if (!(fabs(den) > 0))
                continue; /* parallel, or a one-point polyline */
            double cx = s[0] - a[0], cy = s[1] - a[1];
            double t = (cx * fy - cy * fx) / den, u = (cx * ey - cy * ex) / den;
            if (!(u >= 0 && u <= 1 && fabs(t - 0.5) <= h))
                continue;
            if (!found || fabs(t - 0.5) < fabs(*tbest - 0.5))
                *tbest = t, found = 1;
        }
    }
    return found;
}

static int zone_triangle(void *user, const struct gdr_bad_triangle *t,
                         const struct gdr_view *v, double out[2])
{
    const struct gdr_zone *z = user;
    struct zone_candidate c[ZONE_CANDIDATES];
    /* a hair inside the disk, so that rounding in the core's own distance
     * test cannot push a point on the rim outside it */
    double R = zone_disk(t) * (1 - 1e-9);
    const double *o = t->centre;
    if (!(R >= 0) || !isfinite(R))
        return 1;
    /* The size target: the off-centre, or the nearest point to it of the
     * paper's circle (the disk without the proof).  The line is then sought
     * in the whole region: fewer crossings than either the off-centre
     * itself or the circle alone. */
    double target[2] = {t->offcentre[0], t->offcentre[1]};
    double dx = target[0] - o[0], dy = target[1] - o[1], d = sqrt(dx * dx + dy * dy);
    double RT = t->in_theory ? t->region_radius * (1 - 1e-9) : R;
    if (!(d <= RT)) {
        double k = d > 0 && isfinite(d) ? RT / d : 0;
        target[0] = o[0] + dx * k, target[1] = o[1] + dy * k;
    }
    /* On the centre line, if it meets the disk: edges then end on the
     * boundary instead of crossing it. */
    double on[2];
    if (R > 0 && zone_line_in_disk(z, o, R, target, on, t, v) &&
        (v == NULL || gdr_view_cavity(v, on, NULL) >= 0)) {
        out[0] = on[0], out[1] = on[1];
        return 0;
    }
    int n = 0;
    c[n].p[0] = o[0], c[n].p[1] = o[1], n++;
    c[n].p[0] = target[0], c[n].p[1] = target[1], n++;
    for (int k = 0; k < 8; k++, n++)
        c[n].p[0] = o[0] + 0.5 * R * zone_ring8[k][0], c[n].p[1] = o[1] + 0.5 * R * zone_ring8[k][1];
    for (int k = 0; k < 16; k++, n++)
        c[n].p[0] = o[0] + R * zone_ring16[k][0], c[n].p[1] = o[1] + R * zone_ring16[k][1];
    for (int k = 0; k < n; k++)
        zone_rate(z, &c[k], target);
    zone_sort(c, n, 1e-3 * R);
    /* Polish the best sample (which may lie outside a zone thinner than the
     * samples' spacing); take it if it ends in the zone. */
    double p[2] = {c[0].p[0], c[0].p[1]};
    if (R > 0)
        zone_polish(z, p, o, R);
    if (gdr_zone_distance(z, p[0], p[1]) == 0 && zone_usable(t, v, p) &&
        (v == NULL || gdr_view_cavity(v, p, NULL) >= 0)) {
        out[0] = p[0], out[1] = p[1];
        return 0;
    }
    for (int k = 0; k < n && c[k].dist == 0; k++)
        if (zone_usable(t, v, c[k].p) && (v == NULL || gdr_view_cavity(v, c[k].p, NULL) >= 0)) {
            out[0] = c[k].p[0], out[1] = c[k].p[1];
            return 0;
        }
    /* Out of reach: the circumcentre, as -Mc; heading for the zone instead
     * put fewer vertices into it, as points off the centre leave more
     * triangles to split. */
    out[0] = o[0], out[1] = o[1];
    return 0;
}

static int zone_segment(void *user, const struct gdr_bad_segment *s,
                        const struct gdr_view *v, double *t)
{
    (void)v;
    const struct gdr_zone *z = user;
    struct zone_candidate c[17];
    double h = s->half_width;
    if (!(h >= 0) || !(h <= 0.5))
        return 1;
    /* where the segment crosses a polyline, if it does inside the interval */
    if (zone_line_on_segment(z, s->a, s->b, h, t))
        return 0;
    /* 17 parameters 1/2 + k h / 8, k = -8..8; the size target is the midpoint */
    double len = sqrt((s->b[0] - s->a[0]) * (s->b[0] - s->a[0]) +
                      (s->b[1] - s->a[1]) * (s->b[1] - s->a[1]));
    double mid[2] = {0.5 * (s->a[0] + s->b[0]), 0.5 * (s->a[1] + s->b[1])};
    double par[17];
    for (int k = 0; k < 17; k++) {
        par[k] = 0.5 + (double)(k - 8) * h / 8;
        c[k].p[0] = s->a[0] + par[k] * (s->b[0] - s->a[0]);
        c[k].p[1] = s->a[1] + par[k] * (s->b[1] - s->a[1]);
        zone_rate(z, &c[k], mid);
    }
    int best = 8;
    for (int k = 0; k < 17; k++)
        if (zone_better(&c[k], &c[best], 1e-3 * h * len))
            best = k;
    /* polish along the segment, as for triangles: steps h/16 ... h/1024 */
    double tb = par[best], scale = h * len > 0 ? h * len : 1;
    double p[2] = {c[best].p[0], c[best].p[1]};
    double f = zone_objective(z, p, scale);
    for (double step = h / 16; h > 0 && step > h / 1024;) {
        int moved = 0;
        for (int sgn = -1; sgn <= 1; sgn += 2) {
            double tq = tb + sgn * step;
            if (fabs(tq - 0.5) > h)
                continue;
            double q[2] = {s->a[0] + tq * (s->b[0] - s->a[0]), s->a[1] + tq * (s->b[1] - s->a[1])};
            double fq = zone_objective(z, q, scale);
            if (fq < f) {
                f = fq, tb = tq, moved = 1;
                break;
            }
        }
        if (!moved)
            step *= 0.5;
    }
    /* in the zone, that point; else the midpoint, as for triangles */
    p[0] = s->a[0] + tb * (s->b[0] - s->a[0]), p[1] = s->a[1] + tb * (s->b[1] - s->a[1]);
    *t = gdr_zone_distance(z, p[0], p[1]) == 0 ? tb : 0.5;
    return 0;
}

int zone_strategy(const struct gdr_zone *z, struct gdr_strategy *out)
{
    if (z == NULL || out == NULL)
        return -1;
    out->name = "zone";
    out->triangle = zone_triangle;
    out->segment = zone_segment;
    out->user = (void *)z;
    return 0;
}
