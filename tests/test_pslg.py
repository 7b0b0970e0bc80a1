"""Property tests of gdr's constrained Delaunay triangulation of PSLGs (-p).

Inputs: the corpus in examples/pslg/ (written by tools/make_pslgs.py, which
this file checks), the four example PSLGs (examples/gear, lake, inclusion, slots), Triangle's own
sample PSLGs from the installed `triangle` package, and a random simple
polygon of 10^4 vertices made at test time.  Each is copied to tmp_path.

Every mesh gdr writes goes through the independent checker
(tools/meshcheck --poly: segments recovered as unions of edges, constrained
Delaunay with segment edges exempt, input vertices present, no triangle over
a hole point; --attributes for -A).  On top of that, independently of both
gdr and the checker:

* The triangulated area equals the area of the domain computed with shapely
  from the .poly: every segment (plus the convex hull's edges for -c) is a
  LineString; their unary_union nodes them at every crossing and merges
  overlaps, so shapely.polygonize gives the bounded faces of the
  arrangement, which partition the region the segments enclose.  The
  domain is the union of the faces that contain no hole point (all of them
  for -O); dangling segments bound no face and add no area.  The mesh area
  is summed exactly (fractions of the output doubles); it must equal
  shapely's area exactly when every input coordinate is an integer (no
  rounding anywhere), else to a relative 1e-12.
* No triangle lies in a hole face (centroids tested against the faces), and
  with -A each triangle's attribute is that of the region point in its face.
* Triangle (the PyPI package, run as a black box on a dict built by this
  file's own .poly reader) gives the same vertex set (as coordinates; the
  Steiner points gdr adds at segment crossings to within 1e-12 of the
  bounding box, since two correct programs may round an intersection
  differently) and the same number of triangles; where the constrained
  Delaunay triangulation is unique -- every interior edge that is not on a
  segment strictly locally Delaunay, checked exactly -- the same triangles.
"""

import filecmp
import math
import shutil
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

from conftest import REPO, describe, meshcheck, need, run_gdr

CORPUS_DIR = REPO / "examples" / "pslg"
# The four example PSLGs handed to the project (copied into examples/).
SHARED_DIR = Path(__file__).resolve().parent.parent / "examples"
SHARED = ["gear", "lake", "inclusion", "slots"]
CORPUS = ["square_hole", "rings", "letter_e", "letter_f", "tjunction", "crossing", "collinear",
          "vertex_in_segment", "comb", "angle10", "star", "areas"]
TRIANGLE_SAMPLES = ["A", "la", "face", "double_hex", "double_hex2", "double_hex3",
                    "square_circle_hole"]

sys.path.insert(0, str(REPO / "tools"))
import make_pslgs  # noqa: E402


# -- reading .poly files (our own reader, shared with test_refine.py) -----------

def _rows(path):
    for line in Path(path).read_text().splitlines():
        fields = line.split("#", 1)[0].split()
        if fields:
            yield fields


class Poly:
    """A .poly file: vertices (float pairs, and their text), 0-based segments,
    markers, holes and regions (x, y, attribute, max area)."""

    def __init__(self, path):
        path = Path(path)
        rows = _rows(path)
        head = next(rows)
        n, nattr, nmark = int(head[0]), int(head[2]), int(head[3])
        vrows = [next(rows) for _ in range(n)]
        if n == 0:          # the vertices are in the .node file of the same name
            nrows = _rows(path.with_suffix(".node"))
            head = next(nrows)
            n, nattr, nmark = int(head[0]), int(head[2]), int(head[3])
            vrows = [next(nrows) for _ in range(n)]
        self.first = int(vrows[0][0]) if vrows else 1
        self.text = [(r[1], r[2]) for r in vrows]
        self.vertices = [(float(x), float(y)) for x, y in self.text]
        self.vertex_attributes = [[float(t) for t in r[3:3 + nattr]] for r in vrows]
        self.vertex_markers = [int(r[3 + nattr]) for r in vrows] if nmark else None
        head = next(rows)
        m, smark = int(head[0]), int(head[1]) if len(head) > 1 else 0
        srows = [next(rows) for _ in range(m)]
        self.segments = [(int(r[1]) - self.first, int(r[2]) - self.first) for r in srows]
        self.segment_markers = [int(r[3]) for r in srows] if smark else None
        h = int(next(rows)[0])
        self.holes = [(float(r[1]), float(r[2])) for r in (next(rows) for _ in range(h))]
        self.regions = []
        more = next(rows, None)
        if more is not None:
            for r in (next(rows) for _ in range(int(more[0]))):
                # Triangle's la.poly gives no area: none means no bound here
                fields = [float(t) for t in r[1:5]] + [-1.0]
                self.regions.append(tuple(fields[:4]))

    @property
    def integral(self):
        """True when every coordinate is an integer (no rounding anywhere)."""
        return all(float(v).is_integer() for p in self.vertices for v in p)

    def triangle_dict(self, holes=True):
        """The input of triangle.triangulate."""
        d = {"vertices": np.asarray(self.vertices, dtype=float)}
        if self.segments:
            d["segments"] = np.asarray(self.segments, dtype=np.int32)
        if self.holes and holes:
            d["holes"] = np.asarray(self.holes, dtype=float)
        if self.regions:
            d["regions"] = np.asarray(self.regions, dtype=float)
        return d

    def bbox_diameter(self):
        xs, ys = zip(*self.vertices)
        return math.hypot(max(xs) - min(xs), max(ys) - min(ys))


def read_mesh(base):
    """Output vertices (float pairs), 0-based triangles and their first
    attribute (None without attributes) of the mesh base.node/.ele."""
    rows = _rows(f"{base}.node")
    n = int(next(rows)[0])
    vrows = [next(rows) for _ in range(n)]
    first = int(vrows[0][0])
    pts = [(float(r[1]), float(r[2])) for r in vrows]
    rows = _rows(f"{base}.ele")
    head = next(rows)
    t, nattr = int(head[0]), int(head[2])
    erows = [next(rows) for _ in range(t)]
    tris = [(int(r[1]) - first, int(r[2]) - first, int(r[3]) - first) for r in erows]
    attrs = [float(r[4]) for r in erows] if nattr else None
    return pts, tris, attrs


# -- the domain, independently of gdr -----------------------------------------------

def domain_faces(poly, convex=False, ignore_holes=False):
    """(kept faces, hole faces) of the segment arrangement, as shapely polygons
    (see the module comment for the construction)."""
    shapely = need("shapely", "domain areas")
    from shapely.geometry import LineString, MultiPoint
    from shapely.ops import polygonize, unary_union
    lines = [LineString([poly.vertices[a], poly.vertices[b]])
             for a, b in poly.segments if poly.vertices[a] != poly.vertices[b]]
    if convex:
        lines.append(MultiPoint(poly.vertices).convex_hull.exterior)
    faces = list(polygonize(unary_union(lines)))
    holes = [] if ignore_holes else [shapely.geometry.Point(h) for h in poly.holes]
    kept, gone = [], []
    for f in faces:
        (gone if any(f.contains(h) for h in holes) else kept).append(f)
    return kept, gone


def exact_area(pts, tris):
    total = Fraction(0)
    for a, b, c in tris:
        (ax, ay), (bx, by), (cx, cy) = pts[a], pts[b], pts[c]
        ax, ay, bx, by, cx, cy = map(Fraction, (ax, ay, bx, by, cx, cy))
        total += (bx - ax) * (cy - ay) - (cx - ax) * (by - ay)
    return total / 2


def centroids(pts, tris):
    p = np.asarray(pts, dtype=float)
    t = np.asarray(tris, dtype=np.int64)
    return (p[t[:, 0]] + p[t[:, 1]] + p[t[:, 2]]) / 3


def check_domain(poly, pts, tris, attrs=None, convex=False, ignore_holes=False):
    """Area, holes and attributes of a mesh against shapely's faces."""
    shapely = need("shapely", "domain areas")
    kept, gone = domain_faces(poly, convex, ignore_holes)
    want = sum(f.area for f in kept)
    got = exact_area(pts, tris)
    if poly.integral:
        assert got == Fraction(want), f"mesh area {float(got)!r}, domain area {want!r}"
    else:
        assert abs(float(got) - want) <= 1e-12 * want, \
            f"mesh area {float(got)!r}, domain area {want!r}"
    cx, cy = centroids(pts, tris).T
    for f in gone:
        inside = shapely.contains_xy(f, cx, cy)
        assert not inside.any(), f"{int(inside.sum())} triangles lie in a hole face"
    if attrs is not None and poly.regions:
        expected = np.zeros(len(tris))
        for f in kept:
            marks = [r[2] for r in poly.regions if f.contains(shapely.geometry.Point(r[:2]))]
            if marks:
                expected[shapely.contains_xy(f, cx, cy)] = marks[-1]
        wrong = np.nonzero(np.asarray(attrs) != expected)[0]
        assert not len(wrong), (f"{len(wrong)} triangles have the wrong attribute, e.g. "
                                f"triangle {wrong[0] + 1}: {attrs[wrong[0]]} not "
                                f"{expected[wrong[0]]}")


# -- comparing with Triangle ----------------------------------------------------

def _incircle_exact(a, b, c, d):
    ax, ay, bx, by, cx, cy, dx, dy = (Fraction(v) for v in (*a, *b, *c, *d))
    adx, ady, bdx, bdy, cdx, cdy = ax - dx, ay - dy, bx - dx, by - dy, cx - dx, cy - dy
    return ((adx * adx + ady * ady) * (bdx * cdy - cdx * bdy)
            + (bdx * bdx + bdy * bdy) * (cdx * ady - adx * cdy)
            + (cdx * cdx + cdy * cdy) * (adx * bdy - bdx * ady))


def cdt_is_unique(pts, tris, constrained):
    """True when every interior edge of `tris` not in `constrained` (a set of
    frozenset vertex pairs) has its opposite vertex strictly outside the
    circle: then the constrained Delaunay triangulation is unique.  A float
    filter with a generous bound decides most edges; exact fractions the
    rest."""
    opposite, quads = {}, []
    for a, b, c in tris:
        for u, v, w in ((a, b, c), (b, c, a), (c, a, b)):
            other = opposite.pop((v, u), None)
            if other is None:
                opposite[(u, v)] = w
            elif frozenset((u, v)) not in constrained:
                quads.append((u, v, w, other))
    if not quads:
        return True
    p = np.asarray(pts, dtype=float)
    q = np.asarray(quads, dtype=np.int64)
    a, b, c, d = (p[q[:, i]] for i in range(4))
    ad, bd, cd = a - d, b - d, c - d
    al, bl, cl = (ad ** 2).sum(1), (bd ** 2).sum(1), (cd ** 2).sum(1)
    det = (al * (bd[:, 0] * cd[:, 1] - cd[:, 0] * bd[:, 1])
           + bl * (cd[:, 0] * ad[:, 1] - ad[:, 0] * cd[:, 1])
           + cl * (ad[:, 0] * bd[:, 1] - bd[:, 0] * ad[:, 1]))
    perm = (al * (np.abs(bd[:, 0] * cd[:, 1]) + np.abs(cd[:, 0] * bd[:, 1]))
            + bl * (np.abs(cd[:, 0] * ad[:, 1]) + np.abs(ad[:, 0] * cd[:, 1]))
            + cl * (np.abs(ad[:, 0] * bd[:, 1]) + np.abs(bd[:, 0] * ad[:, 1])))
    for i in np.nonzero(~(np.abs(det) > 1e-10 * perm))[0].tolist():
        u, v, w, x = quads[i]
        if _incircle_exact(pts[u], pts[v], pts[w], pts[x]) == 0:
            return False
    return True


def triangle_mesh(poly, switches="p"):
    """Triangle's mesh of `poly`: (vertices, triangles, subsegments)."""
    triangle = need("triangle", "the reference triangulator")
    out = triangle.triangulate(poly.triangle_dict(holes="O" not in switches), switches + "Q")
    pts = [tuple(v) for v in out["vertices"].tolist()]
    tris = [tuple(t) for t in out["triangles"].tolist()]
    segs = [tuple(s) for s in out.get("segments", np.zeros((0, 2), int)).tolist()]
    return pts, tris, segs


def _used(pts, tris):
    return {pts[v] for t in tris for v in t}


def compare_with_triangle(poly, pts, tris, switches="p", unique_required=False):
    """Same vertex set and triangle count as Triangle; the same triangles where
    the CDT is unique.  Returns True when the triangles were compared."""
    tpts, ttris, tsegs = triangle_mesh(poly, switches)
    mine, theirs = _used(pts, tris), _used(tpts, ttris)
    inputs = set(poly.vertices)
    # Input vertices must agree exactly; Steiner points (crossings) closely.
    assert mine & inputs == theirs & inputs, (
        f"input vertices only in gdr's mesh: {sorted((mine - theirs) & inputs)[:5]}, "
        f"only in Triangle's: {sorted((theirs - mine) & inputs)[:5]}")
    rename = {}
    tol = 1e-12 * poly.bbox_diameter()
    left = sorted(theirs - mine)
    for p in sorted(mine - theirs):
        near = [q for q in left if math.hypot(p[0] - q[0], p[1] - q[1]) <= tol]
        assert near, f"gdr's vertex {p} is not in Triangle's mesh (nor within {tol:g})"
        rename[p] = near[0]
        left.remove(near[0])
    assert not left, f"Triangle's vertices {left[:5]} are not in gdr's mesh"
    assert len(tris) == len(ttris), f"gdr: {len(tris)} triangles, Triangle: {len(ttris)}"
    constrained = {frozenset(s) for s in tsegs}
    unique = cdt_is_unique(tpts, ttris, constrained)
    assert unique or not unique_required, "the test input is not in general position"
    if unique:
        key = [rename.get(p, p) for p in pts]
        a = {frozenset(key[v] for v in t) for t in tris}
        b = {frozenset(tpts[v] for v in t) for t in ttris}
        assert a == b, (f"{len(a - b)} triangles only in gdr's mesh, {len(b - a)} only in "
                        f"Triangle's (the CDT is unique)")
    return unique


# -- running gdr -----------------------------------------------------------------

def input_path(name):
    """The .poly file of a corpus or shared input (a loud skip, and a failure
    under CI=true, when a shared input is not on this machine)."""
    if name in SHARED:
        return need(str(SHARED_DIR / f"{name}.poly"), "one of the team's shared PSLGs",
                    f"copy them into {SHARED_DIR}")
    return CORPUS_DIR / f"{name}.poly"


def copy_input(name, tmp_path):
    """Copy a named input (corpus, shared or Triangle sample) to tmp_path;
    returns the copied .poly path."""
    if name in CORPUS or name in SHARED:
        shutil.copy(input_path(name), tmp_path)
        return tmp_path / f"{name}.poly"
    triangle = need("triangle", "Triangle's sample PSLGs")
    data = Path(triangle.__file__).parent / "data"
    for ext in ("poly", "node"):
        if (data / f"{name}.{ext}").exists():
            shutil.copy(data / f"{name}.{ext}", tmp_path)
    return tmp_path / f"{name}.poly"


def mesh_poly(poly_path, switches, timeout=30.0, check=()):
    """Run `gdr -Q<switches> poly_path` in its folder; assert status 0 and run
    meshcheck --poly on the result.  Returns (pts, tris, attrs, proc)."""
    folder, stem = poly_path.parent, poly_path.stem
    proc = run_gdr([f"-Q{switches}", poly_path.name], folder, timeout=timeout)
    assert proc.returncode == 0, describe(proc)
    opts = (["--poly", poly_path.name] + (["--ignore-holes"] if "O" in switches else [])
            + (["--attributes"] if "A" in switches else []) + list(check))
    meshcheck(f"{stem}.1", *opts, cwd=folder)
    pts, tris, attrs = read_mesh(folder / f"{stem}.1")
    return pts, tris, attrs, proc


def switch_sets(poly):
    sets = ["p", "pc"]
    if poly.holes:
        sets.append("pO")
    if poly.regions:
        sets.append("pA")
    return sets


# -- the corpus ---------------------------------------------------------------------

def test_corpus_is_reproducible(tmp_path):
    proc = subprocess.run([sys.executable, str(REPO / "tools" / "make_pslgs.py"),
                           "--out", str(tmp_path)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    made = sorted(p.name for p in tmp_path.glob("*.poly"))
    assert made == sorted(p.name for p in CORPUS_DIR.glob("*.poly")) == \
        sorted(f"{n}.poly" for n in CORPUS)
    for name in made:
        assert filecmp.cmp(tmp_path / name, CORPUS_DIR / name, shallow=False), \
            f"examples/pslg/{name} differs from what tools/make_pslgs.py writes"
        first = (CORPUS_DIR / name).read_text().splitlines()[0]
        assert first.startswith(f"# {name}: "), f"{name}: no one-line comment header"
    assert sum((CORPUS_DIR / n).stat().st_size for n in made) < 20_000


@pytest.mark.parametrize("name", CORPUS + SHARED)
def test_pslg(name, tmp_path):
    path = copy_input(name, tmp_path)
    poly = Poly(path)
    for switches in switch_sets(poly):
        pts, tris, attrs, _ = mesh_poly(path, switches)
        check_domain(poly, pts, tris, attrs if "A" in switches else None,
                     convex="c" in switches, ignore_holes="O" in switches)
        compare_with_triangle(poly, pts, tris, switches)


def test_general_position_inputs_give_triangles_triangles(tmp_path):
    # These corpus inputs were made in general position: the comparison of
    # triangles (not only counts) must take place.
    for name in ["letter_f", "star", "angle10"]:
        folder = tmp_path / name
        folder.mkdir()
        path = copy_input(name, folder)
        pts, tris, _, _ = mesh_poly(path, "p")
        assert compare_with_triangle(Poly(path), pts, tris, "p", unique_required=True)


def test_crossings_are_reported(tmp_path):
    """One summary line by default (and with -Q); -V lists each crossing."""
    path = copy_input("crossing", tmp_path)
    for switches, lines in (["-p"], 1), (["-pQ"], 1), (["-pV"], 3):
        proc = run_gdr(switches + [path.name], tmp_path)
        assert proc.returncode == 0, describe(proc)
        said = [ln for ln in proc.stderr.splitlines()
                if ln.startswith("gdr: warning:") and "cross" in ln]
        assert len(said) == lines, describe(proc)
        if lines == 1:
            assert said[0].startswith("gdr: warning: 3 segment crossings"), describe(proc)
        else:
            assert all("cross; a vertex was inserted" in ln for ln in said), describe(proc)
        meshcheck("crossing.1", "--poly", "crossing.poly", cwd=tmp_path)


@pytest.mark.parametrize("name", TRIANGLE_SAMPLES + ["box"])
def test_triangle_samples(name, tmp_path):
    path = copy_input(name, tmp_path)
    poly = Poly(path)
    switches = "pc" if name == "box" else "p"
    pts, tris, _, _ = mesh_poly(path, switches)
    check_domain(poly, pts, tris, convex="c" in switches)
    compare_with_triangle(poly, pts, tris, switches)


# -- a large random polygon -------------------------------------------------------

def test_random_polygon_10000(tmp_path):
    shapely = need("shapely", "simplicity of the polygon")
    path = tmp_path / "star10000.poly"
    path.write_text(make_pslgs.star_polygon(10_000, 2026))
    poly = Poly(path)
    assert shapely.geometry.Polygon(poly.vertices).is_valid
    pts, tris, _, _ = mesh_poly(path, "p", timeout=60)
    assert len(tris) == 10_000 - 2
    check_domain(poly, pts, tris)
    compare_with_triangle(poly, pts, tris, "p")


# -- -r: rebuilding a mesh ---------------------------------------------------------

@pytest.mark.parametrize("name,switches", [("rings", "p"), ("crossing", "p"), ("gear", "p"),
                                           ("inclusion", "pA"), ("lake", "pq30"),
                                           ("star", "pq20")])
def test_rebuild_gives_the_same_triangles(name, switches, tmp_path):
    path = copy_input(name, tmp_path)
    pts, tris, _, _ = mesh_poly(path, switches)
    proc = run_gdr(["-Qrp", f"{name}.1"], tmp_path)
    assert proc.returncode == 0, describe(proc)
    meshcheck(f"{name}.2", "--poly", path.name, cwd=tmp_path)
    pts2, tris2, _ = read_mesh(tmp_path / f"{name}.2")
    a = {frozenset(pts[v] for v in t) for t in tris}
    b = {frozenset(pts2[v] for v in t) for t in tris2}
    assert a == b, f"-r changed the mesh: {len(a - b)} triangles gone, {len(b - a)} new"
