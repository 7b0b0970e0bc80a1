"""PNG images (--png[=WxH], --view, --colour).

Each image is decoded with Pillow and checked against the mesh written by
the same run (validated by tools/meshcheck first): its size, that a pixel
deep inside a hole is background, that the pixel at the incentre of a large
triangle carries exactly that triangle's colour (the viridis map of its
smallest angle, recomputed here from the published anchors, or a region
colour), and that the picture changes where the mesh or the view changes.
World points are mapped to pixels by the tEXt chunk "gdr:window" =
"x0 y0 x1 y1 X0 Y0 X1 Y1" (pixel (i, j) covers [i, i+1) x [j, j+1), Y down).
Two runs must write identical bytes.

The image of an -Mz run shows its zone (--zone-overlay, on by default): the
band tinted over the fills and the centre line drawn in its own colour.  The
tests compare it pixel by pixel with the image of the same run made with
--zone-overlay=off (the same mesh, the same window): the line's colour lies
along band.zone's polyline (or, for the image zone, the ridge near it); a
pixel inside the band is the old pixel tinted by the documented amount; and
every pixel that changed lies in the band (for the image zone, within the
dark pixels of slice.pgm, under --view), so nothing else moved.  A run with
another strategy, given the same zone, draws exactly what it draws without it.
"""

import math
import os
import subprocess
import sys

import pytest

from conftest import (IN_CI, REPO, describe, meshcheck, need, need_gdr, read_ele, read_node,
                      run_gdr)

sys.path.insert(0, str(REPO / "tools"))
import zone_figures as zf  # noqa: E402

EXAMPLES = REPO / "examples"
WHITE = (255, 255, 255)


@pytest.fixture(autouse=True)
def osmesa_leaks(monkeypatch):
    """Under LeakSanitizer: OSMesa's own never-freed framebuffer list is not
    gdr's leak (tests/lsan_osmesa.supp); any other leak still fails."""
    old = os.environ.get("LSAN_OPTIONS", "")
    supp = f"suppressions={REPO / 'tests' / 'lsan_osmesa.supp'}:print_suppressions=0"
    monkeypatch.setenv("LSAN_OPTIONS", f"{old}:{supp}" if old else supp)

# Viridis at 0, 1/8, ..., 1: the published anchor colours.
VIRIDIS = [(0x44, 0x01, 0x54), (0x47, 0x2c, 0x7a), (0x3b, 0x51, 0x8b), (0x2c, 0x71, 0x8e),
           (0x21, 0x90, 0x8d), (0x27, 0xad, 0x81), (0x5c, 0xc8, 0x63), (0xaa, 0xdc, 0x32),
           (0xfd, 0xe7, 0x25)]


def viridis(deg):
    t = min(max(deg / 60.0 * 8.0, 0.0), 8.0)
    i = min(int(t), 7)
    f = t - i
    return tuple(a + (b - a) * f for a, b in zip(VIRIDIS[i], VIRIDIS[i + 1]))


def min_angle(p, q, r):
    best = 180.0
    for a, b, c in ((p, q, r), (q, r, p), (r, p, q)):
        ux, uy, wx, wy = b[0] - a[0], b[1] - a[1], c[0] - a[0], c[1] - a[1]
        best = min(best, math.degrees(math.atan2(abs(ux * wy - uy * wx), ux * wx + uy * wy)))
    return best


class Picture:
    """A decoded image with the world-to-pixel mapping it records."""

    def __init__(self, path):
        Image = need("PIL.Image", "Pillow decodes the images")
        self.bytes = path.read_bytes()
        with Image.open(path) as im:
            im.load()
            self.image = im.convert("RGB")
            self.info = dict(im.info)
        self.size = self.image.size
        x0, y0, x1, y1, X0, Y0, X1, Y1 = (float(v) for v in self.info["gdr:window"].split())
        self.window = (x0, y0, x1, y1)
        self.plot = (X0, Y1, X1, Y0)        # left, top, right, bottom in pixels
        self._map = (x0, y0, X0, Y0, (X1 - X0) / (x1 - x0), (Y1 - Y0) / (y1 - y0))

    def to_pixel(self, x, y):
        x0, y0, X0, Y0, sx, sy = self._map
        return X0 + (x - x0) * sx, Y0 + (y - y0) * sy

    def scale(self):
        return self._map[4]

    def at(self, x, y):
        X, Y = self.to_pixel(x, y)
        return self.image.getpixel((int(math.floor(X)), int(math.floor(Y))))

    def region_pixels(self):
        """The pixels of the plot area, as a list (for comparisons)."""
        left, top, right, bottom = (int(round(v)) for v in self.plot)
        region = self.image.crop((left, top, right, bottom)).tobytes()
        return [region[k:k + 3] for k in range(0, len(region), 3)]


def require_png_support(proc):
    if proc.returncode == 6 and "without image support" in proc.stderr:
        msg = ("MISSING: gdr was built without OSMesa/libpng "
               "(apt-get install libosmesa6-dev libpng-dev, then rebuild)")
    elif proc.returncode == 6 and "cannot load libOSMesa" in proc.stderr:
        msg = "MISSING: libOSMesa.so.8 at run time (apt-get install libosmesa6)"
    else:
        return
    if IN_CI:
        pytest.fail(msg, pytrace=False)
    pytest.skip(msg)


def draw(tmp_path, name, switches, *extra, base=None, validate=True):
    """Mesh examples/<name> with `switches` and --png options `extra`;
    validate the mesh, return (Picture, points, triangles, attributes)."""
    src = EXAMPLES / name
    if not src.exists():
        src = EXAMPLES / "pslg" / name
    (tmp_path / name).write_bytes(src.read_bytes())
    proc = run_gdr([switches, *extra, name], tmp_path, timeout=60)
    require_png_support(proc)
    assert proc.returncode == 0, describe(proc)
    stem = name.rsplit(".", 1)[0] + ".1"
    if validate:
        opts = ["--poly", str(tmp_path / name)] if name.endswith(".poly") else ["--convex"]
        meshcheck(tmp_path / stem, *opts)
    _, points, _, _ = read_node(tmp_path / f"{stem}.node")
    tris = read_ele(tmp_path / f"{stem}.ele")
    attrs = read_first_attributes(tmp_path / f"{stem}.ele")
    return Picture(tmp_path / f"{stem}.png"), points, tris, attrs


def read_first_attributes(path):
    rows = [ln.split("#", 1)[0].split() for ln in path.read_text().splitlines()]
    rows = [r for r in rows if r]
    _, corners, nattr = (int(x) for x in rows[0][:3])
    return [float(r[1 + corners]) for r in rows[1:]] if nattr else None


def incircle(p, q, r):
    a, b, c = math.dist(q, r), math.dist(r, p), math.dist(p, q)
    s = a + b + c
    area = abs((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])) / 2
    centre = ((a * p[0] + b * q[0] + c * r[0]) / s, (a * p[1] + b * q[1] + c * r[1]) / s)
    return centre, 2 * area / s


def roomiest(points, tris, keep=lambda t: True):
    """Index, incentre and inradius of the triangle with the largest inscribed circle."""
    best = None
    for i, t in enumerate(tris):
        if not keep(i):
            continue
        centre, rad = incircle(*(points[v] for v in t))
        if best is None or rad > best[2]:
            best = (i, centre, rad)
    return best


def close(c1, c2, tol=1.5):
    return all(abs(a - b) <= tol for a, b in zip(c1, c2))


def test_size_given_and_default(tmp_path):
    pic, *_ = draw(tmp_path, "gear.poly", "-Qpq30", "--png=480x360")
    assert pic.size == (480, 360)
    assert pic.bytes[:8] == b"\x89PNG\r\n\x1a\n"
    other = tmp_path / "default"
    other.mkdir()
    pic, *_ = draw(other, "square_hole.poly", "-Qpq30", "--png")
    assert pic.size == (1600, 1200)
    assert pic.info.get("Software", "").startswith("gdr ")
    assert "triangles" in pic.info.get("Description", "")


def test_hole_is_background_and_triangles_are_filled(tmp_path):
    pic, points, tris, _ = draw(tmp_path, "square_hole.poly", "-Qpq30", "--png=640x480")
    # the hole is the square (4, 6) x (4, 6): its middle is background
    assert pic.at(5, 5) == WHITE
    assert pic.at(4.5, 5.5) == WHITE
    # so is the outside of the domain, a little left of the square
    assert pic.at(-0.4, 5) == WHITE
    assert pic.at(10.4, 9) == WHITE
    # the roomiest triangle is filled with the colour of its smallest angle
    i, (cx, cy), rad = roomiest(points, tris)
    assert rad * pic.scale() > 6, "the test wants a triangle many pixels across"
    want = viridis(min_angle(*(points[v] for v in tris[i])))
    got = pic.at(cx, cy)
    assert got != WHITE
    assert close(got, want), (got, want)
    # its edges are drawn dark over the fill, and the hole's boundary (an
    # input segment) darker still
    tri = [points[v] for v in tris[i]]
    for k in range(3):
        (ax, ay), (bx, by) = tri[k], tri[(k + 1) % 3]
        assert sum(pic.at((ax + bx) / 2, (ay + by) / 2)) < sum(got) - 30
    assert sum(pic.at(4, 5)) < 3 * 90 and sum(pic.at(5, 6)) < 3 * 90
    # every triangle whose incircle is big enough on screen is filled
    for t in tris:
        centre, r = incircle(*(points[v] for v in t))
        if r * pic.scale() > 4:
            assert pic.at(*centre) != WHITE


def test_mesh_change_changes_the_image(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    p20, *_ = draw(tmp_path / "a", "gear.poly", "-Qpq20", "--png=480x360")
    p30, *_ = draw(tmp_path / "b", "gear.poly", "-Qpq30", "--png=480x360")
    # same vertices' bounding box, so the same window; different triangles
    assert p20.info["gdr:window"] == p30.info["gdr:window"]
    a, b = p20.region_pixels(), p30.region_pixels()
    differ = sum(1 for x, y in zip(a, b) if x != y)
    assert differ > 0.02 * len(a), differ
    # the hole in the middle of the gear is background in both
    assert p20.at(0, 0) == WHITE and p30.at(0, 0) == WHITE


def test_view_zooms(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    full, *_ = draw(tmp_path / "a", "gear.poly", "-Qpq30", "--png=480x360")
    zoom, points, tris, _ = draw(tmp_path / "b", "gear.poly", "-Qpq30", "--png=480x360",
                                 "--view=0.5,-0.25,1.1,0.25")
    x0, y0, x1, y1 = zoom.window
    # the window holds the view (grown to the plot's aspect ratio)
    assert x0 <= 0.5 and y0 <= -0.25 and x1 >= 1.1 and y1 >= 0.25
    assert x1 - x0 < 0.7 and y1 - y0 < 0.7
    assert zoom.scale() > 2.5 * full.scale()
    assert zoom.region_pixels() != full.region_pixels()
    # a triangle inside the view is filled, at its own colour
    def inside(i):
        return all(x0 < points[v][0] < x1 and y0 < points[v][1] < y1 for v in tris[i])
    i, (cx, cy), rad = roomiest(points, tris, inside)
    assert rad * zoom.scale() > 5
    assert close(zoom.at(cx, cy), viridis(min_angle(*(points[v] for v in tris[i]))))


def test_two_runs_write_the_same_bytes(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    for name, switches in (("spiral.node", "-Q"), ("lake.poly", "-Qpq25")):
        one, *_ = draw(tmp_path / "a", name, switches, "--png=400x300")
        two, *_ = draw(tmp_path / "b", name, switches, "--png=400x300")
        assert one.bytes == two.bytes, name


def test_region_colours(tmp_path):
    pic, points, tris, attrs = draw(tmp_path, "inclusion.poly", "-QpqaA", "--png=640x480",
                                    "--colour=region")
    assert attrs is not None and len(set(attrs)) == 2
    colours = {}
    for value in sorted(set(attrs)):
        i, centre, rad = roomiest(points, tris, lambda k: attrs[k] == value)
        assert rad * pic.scale() > 3
        colours[value] = pic.at(*centre)
        assert colours[value] != WHITE
    a, b = colours.values()
    assert sum(abs(x - y) for x, y in zip(a, b)) > 60, colours
    # every triangle of one region has the same colour
    for k in range(len(tris)):
        centre, rad = incircle(*(points[v] for v in tris[k]))
        if rad * pic.scale() > 3:
            assert close(pic.at(*centre), colours[attrs[k]], tol=0)


def test_standard_output(tmp_path):
    gdr = need_gdr()
    (tmp_path / "square_hole.poly").write_bytes((EXAMPLES / "pslg" / "square_hole.poly").read_bytes())
    proc = subprocess.run(["gdr", "-Qpq30", "--png=200x150,-", "square_hole.poly"],
                          executable=str(gdr), cwd=tmp_path, capture_output=True, timeout=60)
    if proc.returncode == 6:
        require_png_support(subprocess.CompletedProcess(proc.args, 6, "",
                                                        proc.stderr.decode()))
    assert proc.returncode == 0, proc.stderr.decode()
    assert proc.stdout[:8] == b"\x89PNG\r\n\x1a\n"
    # "--png=-" writes that one format: no mesh files (so none to validate)
    assert not list(tmp_path.glob("square_hole.1.*"))
    out = tmp_path / "out.png"
    out.write_bytes(proc.stdout)
    assert Picture(out).size == (200, 150)


@pytest.mark.parametrize("value", ["10x10", "800", "800x", "axb", "20000x100"])
def test_bad_size_is_a_usage_error(tmp_path, value):
    (tmp_path / "square_hole.poly").write_bytes((EXAMPLES / "pslg" / "square_hole.poly").read_bytes())
    proc = run_gdr(["-Qp", f"--png={value}", "square_hole.poly"], tmp_path)
    assert proc.returncode == 1, describe(proc)
    assert "--png" in proc.stderr
    assert not list(tmp_path.glob("*.png"))


@pytest.mark.parametrize("value", ["1,2,3", "1,1,0,2", "0,0,1,x", "-inf,0,1,1", "0,0,inf,1",
                                   "0x0,0,1,1", "0,0,0x1p1,1", "nan,0,1,1", "0,0,1,1,"])
def test_bad_view_is_a_usage_error(tmp_path, value):
    (tmp_path / "square_hole.poly").write_bytes((EXAMPLES / "pslg" / "square_hole.poly").read_bytes())
    proc = run_gdr(["-Qp", "--png", f"--view={value}", "square_hole.poly"], tmp_path)
    assert proc.returncode == 1, describe(proc)
    assert "--view" in proc.stderr


def test_osmesa_is_not_linked():
    """OSMesa pulls in libLLVM (~50 MB and tens of ms at every start, even
    `gdr -h`): gdr loads it only to draw, so the binary must not need it."""
    ldd = need("ldd", "lists the libraries gdr is linked with")
    out = subprocess.run([str(ldd), str(need_gdr())], capture_output=True, text=True,
                         timeout=30)
    assert out.returncode == 0, out.stderr
    assert "libOSMesa" not in out.stdout and "libLLVM" not in out.stdout, out.stdout
    assert "libGL." not in out.stdout, out.stdout


def test_missing_osmesa_says_what_to_install(tmp_path, monkeypatch):
    """Without a loadable libOSMesa (here an empty file that shadows it),
    --png is "not implemented" (status 6) and names the package; a run
    without --png does not need the library at all."""
    fake = tmp_path / "lib"
    fake.mkdir()
    for name in ("libOSMesa.so.8", "libOSMesa.so"):
        (fake / name).write_bytes(b"")
    old = os.environ.get("LD_LIBRARY_PATH")
    monkeypatch.setenv("LD_LIBRARY_PATH", f"{fake}:{old}" if old else str(fake))
    (tmp_path / "square_hole.poly").write_bytes((EXAMPLES / "pslg" / "square_hole.poly").read_bytes())
    proc = run_gdr(["-Qpq30", "--png=200x150", "square_hole.poly"], tmp_path)
    if "without image support" in proc.stderr:
        require_png_support(proc)   # a build without images says so instead
    assert proc.returncode == 6, describe(proc)
    assert "libOSMesa.so.8" in proc.stderr and "libosmesa6" in proc.stderr, proc.stderr
    assert not list(tmp_path.glob("*.png"))
    proc = run_gdr(["-Qpq30", "square_hole.poly"], tmp_path)
    assert proc.returncode == 0, describe(proc)
    meshcheck(tmp_path / "square_hole.1", "--poly", str(tmp_path / "square_hole.poly"))


# -- the zone of -Mz ---------------------------------------------------------------

# src/render.c: the band is tinted 1 - 153/255 = 40% towards ZONE_TINT, the
# centre line is ZONE_LINE; neither colour occurs in an image without a zone.
ZONE_TINT = (255, 0, 170)
ZONE_LINE = (230, 20, 20)
ZONE_ALPHA = 1 - 153 / 255
MRI_SWITCHES = "-Qpq15a0.004"


def mri_draw(tmp_path, strategy, spec, *extra):
    """Mesh examples/mri/head.poly at 3200x1200 (where the caption fits, so
    the layout does not depend on the command line's length); validate the
    mesh, return (Picture, the .node and .ele without their provenance line)."""
    tmp_path.mkdir(exist_ok=True)
    zf.copy_example(tmp_path)
    args = [MRI_SWITCHES + strategy]
    if spec:
        args.append("--zone=" + spec)
    proc = run_gdr([*args, "--png=3200x1200", *extra, "head.poly"], tmp_path, timeout=120)
    require_png_support(proc)
    assert proc.returncode == 0, describe(proc)
    meshcheck(tmp_path / "head.1", "--poly", tmp_path / "head.poly", "--min-angle", "15", "-q")
    mesh = []
    for ext in ("node", "ele"):
        lines = (tmp_path / f"head.1.{ext}").read_text().splitlines()
        mesh.append([ln for ln in lines if not ln.startswith("# Generated by")])
    return Picture(tmp_path / "head.1.png"), mesh


def pixels(pic):
    np = need("numpy", "the zone tests compare images as arrays")
    return np.asarray(pic.image, dtype=np.int64)


def plot_mask(pic, shape):
    """True on the pixels of the plot area."""
    np = need("numpy")
    left, top, right, bottom = pic.plot
    ys, xs = np.mgrid[0:shape[0], 0:shape[1]]
    return (xs + 0.5 > left) & (xs + 0.5 < right) & (ys + 0.5 > top) & (ys + 0.5 < bottom)


def to_world(pic, xs, ys):
    """World coordinates of the centres of pixels (xs, ys) (arrays)."""
    x0, y0, X0, Y0, sx, sy = pic._map
    return x0 + (xs + 0.5 - X0) / sx, y0 + (ys + 0.5 - Y0) / sy


def zone_pair(tmp_path, spec, *extra):
    on, mesh_on = mri_draw(tmp_path / "on", "Mz", spec, *extra)
    off, mesh_off = mri_draw(tmp_path / "off", "Mz", spec, *extra, "--zone-overlay=off")
    # the option changes the picture only: the same mesh, the same window
    assert mesh_on == mesh_off
    assert on.info["gdr:window"] == off.info["gdr:window"]
    return on, off


def is_colour(a, colour):
    np = need("numpy")
    return (a == np.array(colour)).all(axis=-1)


def tinted(a, b, tol=2):
    """Whether pixels a are pixels b tinted (array of booleans)."""
    np = need("numpy")
    want = b + ZONE_ALPHA * (np.array(ZONE_TINT) - b)
    return (np.abs(a - want) <= tol).all(axis=-1)


def test_zone_polylines_overlay(tmp_path):
    np = need("numpy")
    hw, polys = zf.read_zone(zf.MRI / "band.zone")
    on, off = zone_pair(tmp_path, zf.LINE_SPEC)
    A, B = pixels(on), pixels(off)
    s = on.scale()
    assert hw * s > 4, "the band should be several pixels wide"
    # along the centre line (every 2 pixels of it), the line's colour
    samples, normals = [], []
    for pts in polys:
        for a, b in zip(pts[:-1], pts[1:]):
            n = max(1, int(math.dist(a, b) * s / 2))
            d = (b - a) / math.dist(a, b)
            for k in range(n):
                samples.append(a + (b - a) * (k + 0.5) / n)
                normals.append((-d[1], d[0]))
    samples, normals = np.array(samples), np.array(normals)

    def at(img, pts):
        X, Y = on.to_pixel(pts[:, 0], pts[:, 1])
        return img[np.floor(Y).astype(int), np.floor(X).astype(int)]

    # the line lies under the mesh's edges, and -Mz runs edges along it: where
    # one covers the sample, the line shows beside it
    on_line = is_colour(at(A, samples), ZONE_LINE)
    assert on_line.mean() > 0.6, on_line.mean()
    X, Y = on.to_pixel(samples[:, 0], samples[:, 1])
    X, Y = np.floor(X).astype(int), np.floor(Y).astype(int)
    beside = np.zeros(len(samples), bool)
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            beside |= is_colour(A[Y + dy, X + dx], ZONE_LINE)
    assert beside.mean() > 0.95, beside.mean()
    assert not is_colour(B, ZONE_LINE).any()
    assert is_colour(A, ZONE_LINE).sum() > 2 * len(samples)
    # inside the band, beside the line on both sides: the old pixel tinted
    for side in (1, -1):
        inside = samples + side * 0.65 * hw * normals
        ok = tinted(at(A, inside), at(B, inside))
        assert ok.mean() > 0.7, (side, ok.mean())    # the rest: mesh edges
    # outside the band nothing changed: every changed pixel is within the
    # band, plus a pixel of anti-aliasing
    ys, xs = np.nonzero((A != B).any(axis=-1) & plot_mask(on, A.shape))
    assert len(xs) > 0
    wx, wy = to_world(on, xs, ys)
    dist = zf.polyline_distance(np.column_stack([wx, wy]), polys)
    assert dist.max() <= hw + 1.5 / s, (dist.max(), hw)
    # and the changed pixels fill the band (its area, to within its rim)
    length = sum(np.hypot(*(p[1:] - p[:-1]).T).sum() for p in polys)
    assert len(xs) > 0.85 * 2 * hw * length * s * s, (len(xs), 2 * hw * length * s * s)


def dark_distance(img, maxval, wx, wy, rect=zf.RECT):
    """Distance in image pixels from world points to the nearest pixel
    darker than half maxval (searched 3 pixels around; farther is 3)."""
    np = need("numpy")
    h, w = img.shape
    u = (wx - rect[0]) / (rect[2] - rect[0]) * w
    v = (rect[3] - wy) / (rect[3] - rect[1]) * h
    best = np.full(len(u), 3.0)
    i0, j0 = np.floor(u).astype(int), np.floor(v).astype(int)
    for dj in range(-3, 4):
        for di in range(-3, 4):
            i, j = i0 + di, j0 + dj
            ok = (i >= 0) & (i < w) & (j >= 0) & (j < h)
            dark = np.zeros(len(u), bool)
            dark[ok] = img[j[ok], i[ok]] < 0.5 * maxval
            dx = np.maximum(np.maximum(i - u, u - (i + 1)), 0)
            dy = np.maximum(np.maximum(j - v, v - (j + 1)), 0)
            d = np.hypot(dx, dy)
            best = np.where(dark & (d < best), d, best)
    return best


def test_zone_image_overlay_under_a_view(tmp_path):
    np = need("numpy")
    img, maxval = zf.read_pgm(zf.MRI / "slice.pgm")
    _, polys = zf.read_zone(zf.MRI / "band.zone")
    view = "--view=0.25,-0.55,0.7,-0.15"
    on, off = zone_pair(tmp_path, zf.PGM_SPEC, view)
    A, B = pixels(on), pixels(off)
    s = on.scale()
    px = zf.PIXEL * s                      # one pixel of slice.pgm on screen
    assert px > 8, px
    inplot = plot_mask(on, A.shape)
    ys, xs = np.mgrid[0:A.shape[0], 0:A.shape[1]]
    wx, wy = to_world(on, xs[inplot], ys[inplot])
    d = dark_distance(img, maxval, wx, wy)
    a, b = A[inplot], B[inplot]
    changed = (a != b).any(axis=-1)
    # every changed pixel lies in the zone, but for a pixel of anti-aliasing
    # at its rim (the ridge, and the centre line drawn on it, run well inside
    # the dark pixels here: measured 0.28 screen pixels out at most)
    assert changed.any()
    assert (d[changed] <= 2 / px).all(), d[changed].max() * px
    # well inside the dark pixels, the old pixel tinted, or the centre line
    deep = d == 0
    u = (wx - zf.RECT[0]) / zf.PIXEL
    v = (zf.RECT[3] - wy) / zf.PIXEL
    margin = np.minimum(np.minimum(u % 1, 1 - u % 1), np.minimum(v % 1, 1 - v % 1)) * px
    deep &= margin > 1.5
    assert deep.sum() > 1000
    line = is_colour(a, ZONE_LINE)
    ok = tinted(a[deep], b[deep]) | line[deep]
    assert ok.mean() > 0.8, ok.mean()
    assert tinted(a[deep], b[deep]).mean() > 0.4
    # the centre line (the image's ridge) is drawn, near the polyline the
    # image was drawn from, and only with the overlay on
    assert not is_colour(B, ZONE_LINE).any()
    assert line.sum() > 2000, line.sum()
    dist = zf.polyline_distance(np.column_stack([wx[line], wy[line]]), polys)
    assert dist.max() <= 1.5 * zf.PIXEL + 4 / s, dist.max() / zf.PIXEL
    # the window is the view's, as for the mesh
    x0, y0, x1, y1 = on.window
    assert x0 <= 0.25 and y0 <= -0.55 and x1 >= 0.7 and y1 >= -0.15 and x1 - x0 < 0.7


def test_zone_is_drawn_only_for_mz(tmp_path):
    """-Mc given the zone ignores it, in the mesh and in the picture: the plot
    is the same pixel for pixel as without --zone (the caption, which
    repeats the command line, differs)."""
    np = need("numpy")
    with_zone, mesh_a = mri_draw(tmp_path / "a", "Mc", zf.LINE_SPEC)
    without, mesh_b = mri_draw(tmp_path / "b", "Mc", None)
    assert mesh_a == mesh_b
    assert with_zone.info["gdr:window"] == without.info["gdr:window"]
    assert with_zone.region_pixels() == without.region_pixels()
    assert not is_colour(pixels(with_zone), ZONE_LINE).any()


def test_zone_overlay_bad_value(tmp_path):
    zf.copy_example(tmp_path)
    proc = run_gdr(["-Qpq15Mz", "--zone=band.zone", "--png", "--zone-overlay=no", "head.poly"],
                   tmp_path)
    assert proc.returncode == 1, describe(proc)
    assert "--zone-overlay takes on or off, not 'no'" in proc.stderr
    assert not list(tmp_path.glob("head.1.*"))
