"""Tests of tools/meshcheck, the independent mesh checker.

Small meshes are written by hand into tmp_path; each broken one must be
rejected for the right reason (asserted on the JSON "counts" field, which
names the failed checks, and on the message text).  Random point sets are
triangulated by the PyPI `triangle` package and the checker must accept the
result.  Nothing here uses gdr's binary.

The PSLG checks (--poly) get hand-built meshes for every check, valid and
broken, and Triangle's quality meshes (-pq30, and -pq30aA where there are
regions) of /work/shared/inputs/*.poly and the package's data/*.poly, which
must be accepted; flipping edges of such a mesh must be caught by exactly
"segments" or "constrained-delaunay".
"""

import json
import math
import os
import subprocess
import sys

import pytest

from conftest import need

try:                                # only the tests against Triangle need these
    import numpy as np
    import triangle
except ImportError:
    np = triangle = None

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MESHCHECK = os.path.join(ROOT, "tools", "meshcheck")


# ---------------------------------------------------------------- helpers

def write_node(path, pts, base=1, markers=None, header=None):
    with open(path, "w") as f:
        f.write(header if header is not None else
                "%d 2 0 %d\n" % (len(pts), 1 if markers else 0))
        for i, (x, y) in enumerate(pts):
            f.write("%d %.17g %.17g%s\n" % (i + base, x, y,
                                            " %d" % markers[i] if markers
                                            else ""))


def write_ele(path, tris, base=1):
    with open(path, "w") as f:
        f.write("%d 3 0\n" % len(tris))
        for i, t in enumerate(tris):
            f.write("%d %d %d %d\n" % (i + base, t[0] + base, t[1] + base,
                                       t[2] + base))


def write_mesh(tmp_path, pts, tris, name="m", base=1):
    """pts, tris 0-based; files numbered from `base`.  Returns BASE path."""
    b = str(tmp_path / name)
    write_node(b + ".node", pts, base)
    write_ele(b + ".ele", tris, base)
    return b


def run(*args):
    p = subprocess.run([MESHCHECK, "--json"] + [str(a) for a in args],
                       capture_output=True, text=True, timeout=600)
    rep = json.loads(p.stdout) if p.stdout.strip() else None
    return p.returncode, rep, p.stderr


def run_text(*args):
    p = subprocess.run([MESHCHECK] + [str(a) for a in args],
                       capture_output=True, text=True, timeout=600)
    return p.returncode, p.stdout, p.stderr


def assert_valid(*args):
    rc, rep, err = run(*args)
    assert rc == 0, (rep and rep["errors"], err)
    assert rep["valid"] is True
    return rep


def assert_fails(check, *args, message=None):
    """The mesh is rejected (exit 1) and `check` is among the reasons."""
    rc, rep, err = run(*args)
    assert rc == 1, (rc, rep, err)
    assert rep["valid"] is False
    assert check in rep["counts"], rep["errors"]
    if message is not None:
        msgs = [e["message"] for e in rep["errors"] if e["check"] == check]
        assert any(message in m for m in msgs), msgs
    return rep


def assert_malformed(*args, where=None, message=None):
    rc, rep, err = run(*args)
    assert rc == 2, (rc, rep, err)
    assert rep == {"valid": False, "fatal": rep["fatal"]}
    if where is not None:
        assert where in err, err
    if message is not None:
        assert message in err, err
    return err


SQUARE = [(0, 0), (1, 0), (1, 1), (0, 1)]


# ---------------------------------------------------------- valid meshes

@pytest.mark.parametrize("tris", [[(0, 1, 2), (0, 2, 3)],
                                  [(0, 1, 3), (1, 2, 3)]])
def test_square_both_diagonals(tmp_path, tris):
    b = write_mesh(tmp_path, SQUARE, tris)
    rep = assert_valid("--convex", b)
    s = rep["stats"]
    assert (s["vertices"], s["triangles"], s["edges"], s["boundary_edges"]) \
        == (4, 2, 5, 4)
    assert s["cocircular_edges"] == 1          # incircle == 0 is Delaunay
    assert s["min_angle"] == pytest.approx(45)
    assert s["max_angle"] == pytest.approx(90)
    assert s["area"] == 1.0 and s["hull_area"] == 1.0
    assert rep["checks"]["delaunay"].startswith("ok")
    assert_valid(b)                            # general mode too


def test_zero_and_one_based(tmp_path):
    tris = [(0, 1, 2), (0, 2, 3)]
    for base in (0, 1):
        b = write_mesh(tmp_path, SQUARE, tris, name="b%d" % base, base=base)
        assert_valid("--convex", b + ".node", b + ".ele")
    # numbers in messages follow the file's numbering
    b = write_mesh(tmp_path, SQUARE, [(0, 2, 1)], name="cw0", base=0)
    assert_fails("orientation", b, message="triangle 0 (0 2 1)")
    b = write_mesh(tmp_path, SQUARE, [(0, 2, 1)], name="cw1", base=1)
    assert_fails("orientation", b, message="triangle 1 (1 3 2)")


def test_base_argument_forms(tmp_path):
    b = write_mesh(tmp_path, SQUARE, [(0, 1, 2), (0, 2, 3)])
    assert_valid(b + ".node")                  # BASE.node accepted as BASE
    rc, out, err = run_text("-q", "--convex", b)
    assert rc == 0 and out == "" and err == ""
    rc, out, err = run_text("--convex", b)
    assert rc == 0 and "valid" in out and "triangles 2" in out


def test_annulus_valid_in_general_mode(tmp_path):
    o = [(0, 0), (3, 0), (3, 3), (0, 3)]
    i = [(1, 1), (2, 1), (2, 2), (1, 2)]
    pts = o + i
    tris = []
    for k in range(4):
        o0, o1, i0, i1 = k, (k + 1) % 4, 4 + k, 4 + (k + 1) % 4
        tris += [(o0, o1, i1), (o0, i1, i0)]
    b = write_mesh(tmp_path, pts, tris)
    rep = assert_valid("--no-delaunay", b)
    assert rep["stats"]["boundary_loops"] == 2
    assert rep["checks"]["nesting"] == "ok (2 loops)"
    assert_fails("convex", "--convex", b, message="2 loops")


# ------------------------------------------------------- broken meshes

def test_non_delaunay_flip(tmp_path):
    # kite: the diagonal a-c is not Delaunay (d is inside circle abc)
    pts = [(0, 0), (2, -1), (4, 0), (2, 1)]
    good = write_mesh(tmp_path, pts, [(0, 1, 3), (1, 2, 3)], name="good")
    bad = write_mesh(tmp_path, pts, [(0, 1, 2), (0, 2, 3)], name="bad")
    assert_valid("--convex", good)
    rep = assert_fails("delaunay", "--convex", bad,
                       message="not locally Delaunay")
    assert list(rep["counts"]) == ["delaunay"]
    assert_valid("--convex", "--no-delaunay", bad)


def test_clockwise_triangle(tmp_path):
    b = write_mesh(tmp_path, [(0, 0), (1, 0), (0, 1)], [(0, 2, 1)])
    assert_fails("orientation", b, message="clockwise")


def test_degenerate_and_repeated(tmp_path):
    b = write_mesh(tmp_path, [(0, 0), (1, 1), (2, 2)], [(0, 1, 2)], "deg")
    assert_fails("degenerate", b, message="collinear")
    b = write_mesh(tmp_path, [(0, 0), (1, 0), (0, 1)], [(0, 1, 1)], "rep")
    assert_fails("repeated-vertex", b)


def test_out_of_range_index(tmp_path):
    b = write_mesh(tmp_path, [(0, 0), (1, 0), (0, 1)], [(0, 1, 3)])
    assert_fails("index", b, message="refers to vertex 4, but the vertices "
                 "are numbered 1..3")
    b = write_mesh(tmp_path, [(0, 0), (1, 0), (0, 1)], [(0, 1, 3)], "z", 0)
    assert_fails("index", b, message="vertex 3, but the vertices are "
                 "numbered 0..2")


def test_overlapping_separate_triangles(tmp_path):
    pts = [(0, 0), (4, 0), (0, 4), (1, 1), (5, 1), (1, 5)]
    b = write_mesh(tmp_path, pts, [(0, 1, 2), (3, 4, 5)])
    assert_fails("boundary-simple", b, message="intersect")
    assert_fails("convex", "--convex", b, message="2 loops")


def test_nested_separate_meshes(tmp_path):
    # A small triangle lying inside a square mesh, sharing nothing.
    # Orientation, manifold edges and every fan are fine, and the total
    # area equals the boundary's enclosed area -- yet they overlap.
    pts = SQUARE + [(0.2, 0.1), (0.3, 0.1), (0.2, 0.2)]
    b = write_mesh(tmp_path, pts, [(0, 1, 2), (0, 2, 3), (4, 5, 6)])
    rep = assert_fails("nesting", b, message="covered 2 times")
    assert rep["checks"]["fan"] == "ok"
    assert rep["checks"]["boundary-simple"] == "ok"


def test_fan_winding_twice(tmp_path):
    # five triangles around the origin, each turning 144 degrees: the fan
    # wraps twice (pentagram boundary).
    ring = [(math.cos(math.radians(144 * k)), math.sin(math.radians(144 * k)))
            for k in range(5)]
    pts = [(0.0, 0.0)] + ring
    tris = [(0, 1 + k, 1 + (k + 1) % 5) for k in range(5)]
    b = write_mesh(tmp_path, pts, tris)
    rep = assert_fails("fan", b, message="interior vertex 1 turn 2 times")
    assert "boundary-simple" in rep["counts"]
    assert_fails("convex", "--convex", b, message="turns 2 times")


def _polar_strip(k, radii, turn, closed, grow=0.0):
    """Grid (i, j) -> polar point at angle i*turn/k, radius radii[j] + grow*i,
    triangulated with every triangle made counter-clockwise."""
    m = k if closed else k + 1
    pts = [((radii[j] + grow * i) * math.cos(turn * i / k),
            (radii[j] + grow * i) * math.sin(turn * i / k))
           for i in range(m) for j in range(len(radii))]
    R = len(radii)

    def v(i, j):
        return (i % m) * R + j
    tris = []
    for i in range(k):
        for j in range(R - 1):
            for t in ((v(i, j), v(i + 1, j), v(i + 1, j + 1)),
                      (v(i, j), v(i + 1, j + 1), v(i, j + 1))):
                a, b, c = (pts[x] for x in t)
                o = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
                tris.append(t if o > 0 else (t[0], t[2], t[1]))
    return pts, tris


def test_locally_fine_but_overlapping(tmp_path):
    """All triangles counter-clockwise, every edge manifold, every interior
    fan turning once, total area == boundary area -- and still overlapping.
    Only the boundary checks can see it."""
    # a closed strip wound twice around the origin (odd k: no vertex
    # coincides with another)
    pts, tris = _polar_strip(41, [1.0, 1.5, 2.0], 4 * math.pi, closed=True)
    b = write_mesh(tmp_path, pts, tris, "double")
    rep = assert_fails("boundary-simple", "--no-delaunay", b)
    for k in ("orientation", "non-manifold-edge", "edge-direction", "fan",
              "boundary-pinch", "area-sum"):
        assert rep["checks"][k] == "ok", (k, rep["checks"])
    assert_fails("convex", "--convex", b, message="2 loops")
    # the same strip wound once is a valid annulus
    pts, tris = _polar_strip(41, [1.0, 1.5, 2.0], 2 * math.pi, closed=True)
    assert_valid("--no-delaunay", write_mesh(tmp_path, pts, tris, "single"))
    # an open spiral whose second turn lies on top of its first
    pts, tris = _polar_strip(60, [1.0, 1.5, 2.0], 3 * math.pi, closed=False,
                             grow=0.005)
    b = write_mesh(tmp_path, pts, tris, "spiral")
    rep = assert_fails("boundary-simple", "--no-delaunay", b)
    assert rep["checks"]["fan"] == "ok"
    # ... and one that does not overlap itself is fine
    pts, tris = _polar_strip(60, [1.0, 1.5, 2.0], 3 * math.pi, closed=False,
                             grow=0.05)
    assert_valid("--no-delaunay", write_mesh(tmp_path, pts, tris, "spiral2"))


def test_boundary_checks_on_a_thin_diagonal_domain(tmp_path):
    """The strips above squashed by a shear of determinant 1 onto the line
    y = x, a million times longer than wide: the boundary grid (cells the
    size of a typical edge; a grid of the bounding box split sqrt(m) ways
    filed every edge of such a boundary in the same few cells) must still
    find the overlap of the double winding, and pass the single one."""
    def squash(pts):
        return [(1e3 * x + 1e-3 * y, 1e3 * x + 2e-3 * y) for x, y in pts]
    pts, tris = _polar_strip(401, [1.0, 1.5, 2.0], 4 * math.pi, closed=True)
    b = write_mesh(tmp_path, squash(pts), tris, "thin-double")
    rep = assert_fails("boundary-simple", "--no-delaunay", b)
    assert rep["checks"]["orientation"] == "ok", rep["checks"]
    pts, tris = _polar_strip(401, [1.0, 1.5, 2.0], 2 * math.pi, closed=True)
    assert_valid("--no-delaunay", write_mesh(tmp_path, squash(pts), tris, "thin-single"))


def test_missing_triangle_in_convex_hull(tmp_path):
    pts = [(x, y) for y in range(4) for x in range(4)]
    tris = []
    for y in range(3):
        for x in range(3):
            v = 4 * y + x
            tris += [(v, v + 1, v + 5), (v, v + 5, v + 4)]
    b = write_mesh(tmp_path, pts, tris, "full")
    assert_valid("--convex", b)
    holed = [t for t in tris if t != (5, 6, 10)]
    b = write_mesh(tmp_path, pts, holed, "holed")
    rep = assert_fails("convex", "--convex", b, message="2 loops")
    assert "hull-area" in rep["counts"]
    assert_valid(b)                     # as a general domain it is fine
    # a missing triangle on the hull makes a reflex boundary vertex
    notch = [t for t in tris if t != (1, 2, 6)]
    b = write_mesh(tmp_path, pts, notch, "notch")
    rep = assert_fails("convex", "--convex", b, message="reflex")
    assert "hull-area" in rep["counts"]


def test_non_manifold_edge(tmp_path):
    pts = [(0, 0), (1, 0), (0.5, 1), (0.5, -1), (0.5, 2)]
    b = write_mesh(tmp_path, pts, [(0, 1, 2), (1, 0, 3), (0, 1, 4)])
    assert_fails("non-manifold-edge", b, message="used by 3 triangles")


def test_same_direction_edge(tmp_path):
    pts = [(0, 0), (1, 0), (0.5, 1), (0.5, 2)]
    b = write_mesh(tmp_path, pts, [(0, 1, 2), (0, 1, 3)])
    assert_fails("edge-direction", b, message="same direction")


def test_pinched_boundary(tmp_path):
    # two triangles touching at one vertex: a bow tie, a valid domain
    # (Triangle and gdr mesh two squares sharing a corner like this)
    pts = [(0, 0), (1, -1), (1, 1), (-1, 1), (-1, -1)]
    b = write_mesh(tmp_path, pts, [(0, 1, 2), (0, 3, 4)])
    rep = assert_valid(b)
    assert rep["stats"]["pinched_vertices"] == 1
    assert rep["stats"]["boundary_loops"] == 2
    # but not convex
    assert_fails("convex", b, "--convex")


def test_pinched_boundary_overlapping_fans(tmp_path):
    # two fans at vertex 1 whose angles overlap (the second triangle lies
    # over the first near the pinch)
    pts = [(0, 0), (2, -1), (2, 1), (3, 0.5), (1, 2)]
    b = write_mesh(tmp_path, pts, [(0, 1, 2), (0, 3, 4)])
    assert_fails("fan", b, message="pinched vertex 1 overlap")
    # fans sharing a direction from the pinch (vertex 4 on edge 1-3)
    pts = [(0, 0), (2, 0), (1, 1), (1, 0), (1, -1)]
    b = write_mesh(tmp_path, pts, [(0, 1, 2), (0, 4, 3)], "m2")
    rep = assert_fails("fan", b)


def test_pinched_hole_touching_outer_boundary(tmp_path):
    # a square with a triangular hole whose corner touches the boundary's
    # midpoint (0.5, 0): one vertex, two fans, one loop visiting it twice
    pts = [(0, 0), (1, 0), (1, 1), (0, 1), (0.5, 0), (0.4, 0.5), (0.6, 0.5)]
    tris = [(0, 4, 5), (0, 5, 3), (3, 5, 6), (3, 6, 2), (6, 1, 2), (4, 1, 6)]
    b = write_mesh(tmp_path, pts, tris)
    rep = assert_valid(b)
    assert rep["stats"]["pinched_vertices"] == 1


def test_duplicated_vertex(tmp_path):
    tris = [(0, 1, 2), (0, 2, 3)]
    # an unused copy of vertex 1: a warning, not an error
    b = write_mesh(tmp_path, SQUARE + [(0, 0)], tris, "dup")
    rep = assert_valid("--convex", b)
    assert any("vertex 5 duplicates vertex 1" in w["message"]
               for w in rep["warnings"])
    # two used vertices at one position: an error
    pts = SQUARE + [(0, 0), (0.5, -1)]
    b = write_mesh(tmp_path, pts, [(0, 1, 2), (0, 2, 3), (4, 5, 1)], "dup2")
    assert_fails("duplicate-vertex", b, message="vertices 1 and 5 are both "
                 "used")


def test_unused_vertex(tmp_path):
    tris = [(0, 1, 2), (0, 2, 3)]
    b = write_mesh(tmp_path, SQUARE + [(0.5, 0.25)], tris)
    assert_fails("unused-vertex", "--convex", b, message="vertex 5")
    rep = assert_valid(b)                    # general mode: only a warning
    assert rep["warnings"][0]["check"] == "unused-vertex"


def test_points_option(tmp_path):
    b = write_mesh(tmp_path, SQUARE, [(0, 1, 2), (0, 2, 3)])
    p = str(tmp_path / "in.node")
    write_node(p, [(1, 1), (0, 0), (1, 0), (0, 0), (0, 1)])
    rep = assert_valid("--points", p, b)
    assert rep["stats"]["duplicate_input_points"] == 1
    assert "input point 4 duplicates input point 2" in rep["notes"]
    write_node(p, SQUARE + [(0.5, 0.5)])
    assert_fails("points-missing", "--points", p, b, message="input point 5")
    # a mesh vertex outside the hull of the input: the areas differ
    write_node(p, SQUARE[:3])
    assert_fails("hull-area", "--points", p, b)
    # the hull of the input is bigger than the mesh
    write_node(p, [(0, 0), (1, 0), (1, 1), (0, 1), (2, 2)])
    rep = assert_fails("hull-area", "--points", p, b)
    assert "points-missing" in rep["counts"]


def test_neigh(tmp_path):
    b = write_mesh(tmp_path, SQUARE, [(0, 1, 2), (0, 2, 3)])
    nb = str(tmp_path / "m.neigh")
    with open(nb, "w") as f:     # neighbour i is opposite corner i
        f.write("2 3\n1 -1 2 -1\n2 -1 -1 1\n")
    assert_valid("--neigh", nb, b)
    with open(nb, "w") as f:
        f.write("2 3\n1 2 -1 -1\n2 -1 -1 1\n")
    assert_fails("neigh", "--neigh", nb, b, message="triangle 1, neighbour 1")
    with open(nb, "w") as f:
        f.write("1 3\n1 -1 2 -1\n")
    assert_fails("neigh", "--neigh", nb, b, message="lists 1 triangles")
    with open(nb, "w") as f:
        f.write("2 3\n1 -1 2\n2 -1 -1 1\n")
    assert_malformed("--neigh", nb, b, where="m.neigh:2:")


def test_edge(tmp_path):
    b = write_mesh(tmp_path, SQUARE, [(0, 1, 2), (0, 2, 3)])
    ed = str(tmp_path / "m.edge")

    def write(lines, nmark=1):
        with open(ed, "w") as f:
            f.write("%d %d\n" % (len(lines), nmark))
            for i, ln in enumerate(lines):
                f.write("%d %s\n" % (i + 1, ln))

    good = ["1 2 1", "2 3 1", "3 1 0", "3 4 1", "4 1 1"]
    write(good)
    assert_valid("--edge", ed, "--edge-markers", b)
    write(good[:4])
    assert_fails("edge", "--edge", ed, b, message="mesh edge 1-4 is missing")
    write(good + ["2 4 0"])
    assert_fails("edge", "--edge", ed, b, message="not an edge of the mesh")
    write(good + ["1 2 1"])
    assert_fails("edge", "--edge", ed, b, message="repeats edge 1")
    write(good[:2] + ["3 1 5"] + good[3:])
    assert_valid("--edge", ed, b)            # markers not checked by default
    assert_fails("edge-markers", "--edge", ed, "--edge-markers", b,
                 message="interior edge 3 (3-1) has marker 5")
    write(["1 2 0"] + good[1:])
    assert_fails("edge-markers", "--edge", ed, "--edge-markers", b,
                 message="boundary edge 1 (1-2) has marker 0")
    write(good + ["4 9 0"])
    assert_fails("edge", "--edge", ed, b, message="edge 6 refers to vertex 9")
    write([g[:-2] for g in good], nmark=0)
    assert_valid("--edge", ed, b)
    assert_fails("edge-markers", "--edge", ed, "--edge-markers", b,
                 message="has no markers")


def test_min_angle_and_max_area(tmp_path):
    b = write_mesh(tmp_path, SQUARE, [(0, 1, 2), (0, 2, 3)])
    assert_valid("--min-angle", "45", b)                  # exactly 45
    assert_fails("min-angle", "--min-angle", "45.000000001", b)
    assert_valid("--max-area", "0.5", b)                  # exactly 1/2
    assert_fails("max-area", "--max-area", "0.4999999999999999999", b)
    # right triangle with legs 1 and 2: smallest angle atan(1/2) =
    # 26.56505117707798935157...; both thresholds are inside the float
    # filter's margin, so the exact path decides.
    b = write_mesh(tmp_path, [(0, 0), (2, 0), (0, 1)], [(0, 1, 2)], "r")
    assert_valid("--min-angle", "26.565051177077989351", b)
    assert_fails("min-angle", "--min-angle", "26.565051177077989352", b)
    # a nearly equilateral triangle: no triangle with rational corners is
    # equilateral, so 60 degrees (cos^2 = 1/4 exactly) must fail
    b = write_mesh(tmp_path, [(0, 0), (2, 0), (1, math.sqrt(3))], [(0, 1, 2)],
                   "eq")
    assert_valid("--min-angle", "59.9999", b)
    assert_fails("min-angle", "--min-angle", "60", b)


@pytest.mark.parametrize("scale", [2.0 ** 1000, 2.0 ** -1000, 1e300, 1e-300,
                                   1e-310, 2.0 ** -1070])
def test_extreme_scales(tmp_path, scale):
    """Exactness does not depend on the magnitude: the same meshes scaled
    near the ends of the double range give the same verdicts, and the float
    figures neither overflow nor underflow into wrong answers."""
    tris = [(0, 1, 2), (0, 2, 3)]
    b = write_mesh(tmp_path, [(x * scale, y * scale) for x, y in SQUARE],
                   tris, "sq")
    rep = assert_valid("--convex", "--min-angle", "45", b)
    assert rep["stats"]["min_angle"] == pytest.approx(45)
    assert_fails("min-angle", "--min-angle", "45.0000001", b)
    pts = [(x * scale, y * scale) for x, y in [(0, 0), (2, -1), (4, 0), (2, 1)]]
    b = write_mesh(tmp_path, pts, [(0, 1, 2), (0, 2, 3)], "kite")
    assert_fails("delaunay", "--convex", b)
    b = write_mesh(tmp_path, [(x * scale, y * scale) for x, y in
                              [(0, 0), (2, 0), (0, 1)]], [(0, 1, 2)], "r")
    assert_valid("--min-angle", "26.565051177077989351", b)
    assert_fails("min-angle", "--min-angle", "26.565051177077989352", b)


# ---------------------------------------------------------- malformed

def test_malformed_files(tmp_path):
    b = str(tmp_path / "x")
    write_ele(b + ".ele", [(0, 1, 2)])

    def node(text):
        with open(b + ".node", "w") as f:
            f.write(text)

    node("3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n")
    assert_valid(b)
    node("# comment\n3 2 0 0 # header\n\n1 0 0\n2 1 0 # c\n3 0 1\n#end\n")
    assert_valid(b)
    node("3 2 0 0\n1 0 0\n2 1\n3 0 1\n")
    assert_malformed(b, where="x.node:3:", message="expected 3 fields")
    node("3 2 0 0\n1 0 0\n2 1 zero\n3 0 1\n")
    assert_malformed(b, where="x.node:3:", message="must be a number")
    node("3 2 0 0\n1 0 0\n2 1 nan\n3 0 1\n")
    assert_malformed(b, where="x.node:3:", message="not a finite number")
    node("3 2 0 0\n2 0 0\n3 1 0\n4 0 1\n")
    assert_malformed(b, where="x.node:2:", message="numbered 0 or 1")
    node("3 2 0 0\n1 0 0\n3 1 0\n2 0 1\n")
    assert_malformed(b, where="x.node:3:", message="expected 2")
    node("3 2 0 0\n1 0 0\n2 1 0\n")
    assert_malformed(b, message="the file ends after 2")
    node("3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n4 1 1\n")
    assert_malformed(b, where="x.node:5:", message="unexpected line")
    node("3 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n")
    assert_malformed(b, where="x.node:1:", message="dimension must be 2")
    node("3 2 0\n1 0 0\n2 1 0\n3 0 1\n")
    assert_malformed(b, where="x.node:1:", message="header must have 4")
    node("3 2 1 1\n1 0 0 7 1\n2 1 0 7 0\n3 0 1 7 2\n")    # attribute+marker
    assert_valid(b)
    node("3 2 0 0\n1 0 0\n2 1_0 0\n3 0 1\n")
    assert_malformed(b, where="x.node:3:")
    node("")
    assert_malformed(b, message="empty file")
    node("3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n")
    with open(b + ".ele", "w") as f:
        f.write("1 3 0\n1 1 2 3.5\n")
    assert_malformed(b, where="x.ele:2:", message="must be an integer")
    with open(b + ".ele", "w") as f:
        f.write("1 3 0\n0 1 2 3\n")      # .ele must follow .node's base
    assert_malformed(b, where="x.ele:2:", message="expected 1")
    assert_malformed(str(tmp_path / "nothere"), message="cannot read")
    rc, rep, err = run("--bogus", b)
    assert rc == 2 and "unrecognized arguments" in err
    rc, rep, err = run("--max-area", "big", b)
    assert rc == 2 and "decimal number" in err


# ---------------------------------------------- against Triangle's output

@pytest.fixture
def triangle_lib():
    """The reference triangulator; skips loudly (fails under CI) without it."""
    need("numpy", "random point sets")
    need("triangle", "the reference triangulator")


def triangle_mesh(tmp_path, pts, name, switches="ne"):
    r = triangle.triangulate({"vertices": np.asarray(pts, dtype=float)},
                             switches)
    b = str(tmp_path / name)
    write_node(b + ".node", [tuple(v) for v in r["vertices"]])
    write_ele(b + ".ele", [tuple(t) for t in r["triangles"]])
    write_node(b + ".in.node", [tuple(p) for p in pts])
    with open(b + ".neigh", "w") as f:
        f.write("%d 3\n" % len(r["triangles"]))
        for i, nb in enumerate(r["neighbors"]):
            f.write("%d %s\n" % (i + 1, " ".join(str(k + 1 if k >= 0 else -1)
                                                for k in nb)))
    with open(b + ".edge", "w") as f:
        f.write("%d 1\n" % len(r["edges"]))
        for i, (e, mk) in enumerate(zip(r["edges"], r["edge_markers"])):
            f.write("%d %d %d %d\n" % (i + 1, e[0] + 1, e[1] + 1, mk[0]))
    return b, r


@pytest.mark.parametrize("seed,n,kind", [
    (1, 10, "uniform"), (2, 100, "uniform"), (3, 2000, "uniform"),
    (4, 400, "grid"), (5, 300, "circle"), (6, 500, "duplicates"),
    (7, 1000, "clustered")])
def test_triangle_output_accepted(tmp_path, triangle_lib, seed, n, kind):
    rng = np.random.default_rng(seed)
    if kind == "uniform":
        pts = rng.random((n, 2)) * 100 - 50
    elif kind == "grid":           # many cocircular and collinear points
        k = int(math.sqrt(n))
        pts = np.array([(x, y) for x in range(k) for y in range(k)], float)
    elif kind == "circle":         # all cocircular, plus the centre
        a = rng.random(n) * 2 * math.pi
        pts = np.vstack([np.column_stack([np.cos(a), np.sin(a)]), [[0, 0]]])
    elif kind == "duplicates":
        pts = np.round(rng.random((n, 2)) * 10) / 4
    else:                          # tiny and huge scales together
        pts = np.vstack([rng.random((n // 2, 2)) * 1e-9,
                         rng.random((n // 2, 2)) * 1e3])
    b, r = triangle_mesh(tmp_path, pts, "t")
    rep = assert_valid("--points", b + ".in.node", "--neigh", b + ".neigh",
                       "--edge", b + ".edge", "--edge-markers", b)
    assert rep["stats"]["triangles"] == len(r["triangles"])
    assert rep["checks"]["hull-area"] == "ok"
    assert_valid("--convex", b)
    if kind == "duplicates":
        assert rep["stats"]["duplicate_input_points"] > 0


def test_flipped_triangle_output_rejected(tmp_path, triangle_lib):
    rng = np.random.default_rng(11)
    pts = rng.random((200, 2))
    r = triangle.triangulate({"vertices": pts}, "n")
    tris = [list(t) for t in r["triangles"]]
    # flip the first interior edge whose quadrilateral is strictly convex
    for t, nbs in enumerate(r["neighbors"]):
        for i, u in enumerate(nbs):
            if u < 0:
                continue
            a, b_, c = tris[t][i], tris[t][(i + 1) % 3], tris[t][(i + 2) % 3]
            d = [v for v in tris[u] if v not in (b_, c)][0]

            def o(p, q, s):
                p, q, s = pts[p], pts[q], pts[s]
                return (q[0] - p[0]) * (s[1] - p[1]) - (q[1] - p[1]) * (s[0]
                                                                      - p[0])
            if o(a, b_, d) > 0 and o(a, d, c) > 0:
                tris[t], tris[u] = [a, b_, d], [a, d, c]
                break
        else:
            continue
        break
    b = write_mesh(tmp_path, [tuple(p) for p in pts], tris, "flip", base=1)
    rep = assert_fails("delaunay", "--convex", b)
    assert list(rep["counts"]) == ["delaunay"]
    assert_valid("--convex", "--no-delaunay", b)


# ------------------------------------------- brute-force oracle comparison

def _load_checker():
    import importlib.util
    spec = importlib.util.spec_from_file_location(
        "meshcheck_module", os.path.join(ROOT, "tools", "meshcheck.py"))
    mod = importlib.util.module_from_spec(spec)
    saved, sys.dont_write_bytecode = sys.dont_write_bytecode, True
    try:                            # leave no __pycache__ in tools/
        spec.loader.exec_module(mod)
    finally:
        sys.dont_write_bytecode = saved
    return mod


def _orient(p, q, r):
    return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])


def _wedge_contains(p, d1, d2, x):
    """x (not p) in the closed wedge at p from ray p->d1 ccw to p->d2."""
    return _orient(p, d1, x) >= 0 and _orient(p, x, d2) >= 0 and \
        not (_orient(p, d1, x) == 0 and
             (x[0] - p[0]) * (d1[0] - p[0]) + (x[1] - p[1]) * (d1[1] - p[1])
             < 0)


def _pair_ok(P, t1, t2):
    """Exact: closed triangles t1, t2 meet exactly in the hull of their
    shared corners (the simplicial-complex condition)."""
    s = set(t1) & set(t2)
    if len(s) == 3:
        return False
    if len(s) == 2:
        a, b = sorted(s)
        x = [v for v in t1 if v not in s][0]
        y = [v for v in t2 if v not in s][0]
        return _orient(P[a], P[b], P[x]) * _orient(P[a], P[b], P[y]) < 0
    if len(s) == 1:
        (p,) = s

        def wedge(t):
            i = t.index(p)
            return t[(i + 1) % 3], t[(i + 2) % 3]
        d1, d2 = wedge(t1)
        e1, e2 = wedge(t2)
        return not any(_wedge_contains(P[p], P[d1], P[d2], P[v])
                       for v in (e1, e2)) and \
            not any(_wedge_contains(P[p], P[e1], P[e2], P[v])
                    for v in (d1, d2))
    for u, w in ((t1, t2), (t2, t1)):           # separating axis, strict
        for i in range(3):
            a, b = P[u[i]], P[u[(i + 1) % 3]]
            if all(_orient(a, b, P[v]) < 0 for v in w):
                return True
    return False


def _oracle_valid(P, tris):
    """Brute force: CCW, pairwise simplicial, no vertex on a triangle it is
    not a corner of, manifold vertex links."""
    if any(_orient(P[a], P[b], P[c]) <= 0 for a, b, c in tris):
        return False
    for i in range(len(tris)):
        for j in range(i + 1, len(tris)):
            if not _pair_ok(P, tris[i], tris[j]):
                return False
    for v in set(k for t in tris for k in t):       # unused ones don't count
        for t in tris:
            if v in t:
                continue
            a, b, c = (P[k] for k in t)
            if _orient(a, b, P[v]) >= 0 and _orient(b, c, P[v]) >= 0 and \
                    _orient(c, a, P[v]) >= 0:
                return False
    return True


def _oracle_delaunay(P, tris):
    """Brute force: no vertex strictly inside any circumcircle."""
    for a, b, c in tris:
        A, B, C = P[a], P[b], P[c]
        for v, D in enumerate(P):
            if v in (a, b, c):
                continue
            m = [[X[0] - D[0], X[1] - D[1],
                  (X[0] - D[0]) ** 2 + (X[1] - D[1]) ** 2] for X in (A, B, C)]
            det = (m[0][0] * (m[1][1] * m[2][2] - m[2][1] * m[1][2])
                   - m[0][1] * (m[1][0] * m[2][2] - m[2][0] * m[1][2])
                   + m[0][2] * (m[1][0] * m[2][1] - m[2][0] * m[1][1]))
            if det > 0:
                return False
    return True


def test_checker_agrees_with_brute_force(tmp_path, triangle_lib):
    """Perturb vertices of small Triangle meshes at random; the checker's
    verdict (general mode and convex mode, with and without Delaunay) must
    match exact brute-force oracles.  The fast checks are local (fans,
    boundary loops, local Delaunay); the oracle is global and pairwise."""
    from fractions import Fraction
    M = _load_checker()
    rng = np.random.default_rng(2024)
    seen = {"valid": 0, "invalid": 0, "delaunay": 0, "not-delaunay": 0}
    for trial in range(400):
        n = int(rng.integers(4, 14))
        pts = np.round(rng.random((n, 2)) * 16) / 4     # many degeneracies
        r = triangle.triangulate({"vertices": pts}, "")
        if "triangles" not in r:                # all points collinear
            continue
        V = [tuple(map(float, v)) for v in r["vertices"]]
        tris = [tuple(int(k) for k in t) for t in r["triangles"]]
        used = sorted(set(k for t in tris for k in t))
        for _ in range(int(rng.integers(0, 3))):        # move 0..2 vertices
            v = used[int(rng.integers(len(used)))]
            if rng.random() < 0.5:
                V[v] = (V[v][0] + float(rng.normal()) * 0.5,
                        V[v][1] + float(rng.normal()) * 0.5)
            else:
                V[v] = tuple(float(x) for x in rng.random(2) * 4)
        if rng.random() < 0.2 and len(tris) > 1:         # drop a triangle
            tris.pop(int(rng.integers(len(tris))))
        if rng.random() < 0.1:                           # reverse one
            k = int(rng.integers(len(tris)))
            tris[k] = tris[k][::-1]
        b = write_mesh(tmp_path, V, tris, "o%d" % trial)
        node, ele = M.Node(b + ".node"), M.Ele(b + ".ele", 1)
        P = [tuple(Fraction(c) for c in p) for p in V]
        usedv = set(k for t in tris for k in t)
        # vertices nobody uses are irrelevant to the oracle; the checker
        # only warns about them in general mode
        ok = _oracle_valid(P, tris)
        if ok:
            Pu = {k: P[k] for k in usedv}
            # two used vertices at one position are invalid
            ok = len(set(Pu.values())) == len(Pu)
        rep = M.check_mesh(node, ele, M.Options(delaunay=False))
        # pinched vertices (the boundary touching itself) are valid
        assert rep.valid == ok, (trial, rep.errors, V, tris)
        seen["valid" if rep.valid else "invalid"] += 1
        if rep.valid:
            # convex mode: valid iff additionally the union is the hull of
            # all vertices (and nothing is unused)
            repc = M.check_mesh(node, ele, M.Options(convex=True))
            hull_ok = all(k in usedv for k in range(len(V)) if
                          P[k] not in {P[u] for u in usedv}) and \
                M.convex_hull_area2(*_ints(M, V)) == \
                sum(_orient(*(_scaled(M, V, k) for k in t)) for t in tris)
            dl = _oracle_delaunay(P, tris)
            assert ("convex" not in repc.counts and
                    "hull-area" not in repc.counts and
                    "unused-vertex" not in repc.counts) == hull_ok, \
                (trial, repc.errors)
            if hull_ok:
                assert ("delaunay" not in repc.counts) == dl, \
                    (trial, repc.errors)
                seen["delaunay" if dl else "not-delaunay"] += 1
    assert min(seen.values()) >= 10, seen


def _ints(M, V):
    xs, ys = [p[0] for p in V], [p[1] for p in V]
    s = M.common_scale(xs, ys)
    return xs, ys, M.to_ints(xs, s), M.to_ints(ys, s)


def _scaled(M, V, k):
    xs, ys, X, Y = _ints(M, V)
    return (X[k], Y[k])


def test_overlaid_triangle_meshes_rejected(tmp_path, triangle_lib):
    """Two valid Triangle meshes listed in one file overlap; the oracle and
    the checker must both say so (or both accept when they are apart)."""
    from fractions import Fraction
    M = _load_checker()
    rng = np.random.default_rng(7)
    for trial in range(60):
        V, tris = [], []
        for piece in range(2):
            pts = rng.random((int(rng.integers(3, 9)), 2)) + \
                [float(rng.random()) * 2.5 * piece, 0.0]
            r = triangle.triangulate({"vertices": pts}, "")
            if "triangles" not in r:
                break
            off = len(V)
            V += [tuple(map(float, v)) for v in r["vertices"]]
            tris += [tuple(int(k) + off for k in t) for t in r["triangles"]]
        else:
            b = write_mesh(tmp_path, V, tris, "ov%d" % trial)
            rep = M.check_mesh(M.Node(b + ".node"), M.Ele(b + ".ele", 1),
                               M.Options(delaunay=False))
            P = [tuple(Fraction(c) for c in p) for p in V]
            ok = _oracle_valid(P, tris)
            assert rep.valid == ok, (trial, rep.errors)
            if not ok:
                assert set(rep.counts) & {"boundary-simple", "nesting",
                                          "fan", "duplicate-vertex"}, \
                    rep.counts


def test_second_order_triangle_output(tmp_path, triangle_lib):
    """-o2 meshes: six nodes per triangle; the midpoint nodes count as used
    and are not hull corners."""
    rng = np.random.default_rng(3)
    pts = rng.random((30, 2))
    r = triangle.triangulate({"vertices": pts}, "o2")
    b = str(tmp_path / "o2")
    write_node(b + ".node", [tuple(v) for v in r["vertices"]],
               markers=[int(m[0]) for m in r["vertex_markers"]])
    with open(b + ".ele", "w") as f:
        f.write("%d 6 0\n" % len(r["triangles"]))
        for i, t in enumerate(r["triangles"]):
            f.write("%d %s\n" % (i + 1, " ".join(str(k + 1) for k in t)))
    rep = assert_valid("--convex", b)
    assert rep["stats"]["second_order_nodes"] == len(r["vertices"]) - 30


def test_quiet_text_output(tmp_path):
    b = write_mesh(tmp_path, [(0, 0), (1, 0), (0, 1)], [(0, 2, 1)])
    rc, out, err = run_text("-q", b)
    assert rc == 1
    assert out.startswith("meshcheck: orientation: triangle 1 (1 3 2) is "
                          "clockwise")
    rc, out, err = run_text(b)
    assert rc == 1 and "INVALID (1 problem)" in out
    assert "FAIL orientation:" in out


# ------------------------------------------------------- PSLGs (--poly)

def write_poly(path, verts, segs, holes=(), regions=None, base=1):
    """verts, segs 0-based; regions: (x, y, attribute, max_area) rows."""
    with open(path, "w") as f:
        f.write("%d 2 0 0\n" % len(verts))
        for i, (x, y) in enumerate(verts):
            f.write("%d %.17g %.17g\n" % (i + base, x, y))
        f.write("%d 0\n" % len(segs))
        for i, (a, b) in enumerate(segs):
            f.write("%d %d %d\n" % (i + base, a + base, b + base))
        f.write("%d\n" % len(holes))
        for i, (x, y) in enumerate(holes):
            f.write("%d %.17g %.17g\n" % (i + base, x, y))
        if regions is not None:
            f.write("%d\n" % len(regions))
            for i, r in enumerate(regions):
                f.write("%d %s\n" % (i + base,
                                      " ".join("%.17g" % v for v in r)))
    return str(path)


def write_ele_attr(path, tris, attrs, base=1):
    with open(path, "w") as f:
        f.write("%d 3 1\n" % len(tris))
        for i, (t, a) in enumerate(zip(tris, attrs)):
            f.write("%d %d %d %d %.17g\n" % (i + base, t[0] + base,
                                             t[1] + base, t[2] + base, a))


SQUARE_SEGS = [(0, 1), (1, 2), (2, 3), (3, 0)]


def test_poly_segment_must_be_mesh_edges(tmp_path):
    poly = write_poly(tmp_path / "d.poly", SQUARE, SQUARE_SEGS + [(0, 2)])
    good = write_mesh(tmp_path, SQUARE, [(0, 1, 2), (0, 2, 3)], "good")
    rep = assert_valid("--poly", poly, good)
    assert rep["checks"]["segments"] == "ok (5 segments)"
    assert rep["checks"]["delaunay"].startswith("skipped")
    # the diagonal makes four 45-degree angles, at (0, 0) and (1, 1)
    assert sorted(a["vertex"] for a in rep["small_angles"]) == [1, 1, 3, 3]
    rep = assert_valid("--poly", poly, "--small-angle", "30", good)
    assert rep["small_angles"] == []
    bad = write_mesh(tmp_path, SQUARE, [(0, 1, 3), (1, 2, 3)], "bad")
    rep = assert_fails("segments", "--poly", poly, bad,
                       message="segment 5 (1-3) is not a union of mesh edges: "
                       "after vertex 1 (0, 0) it runs into the interior of "
                       "triangle 1")
    assert list(rep["counts"]) == ["segments"]
    # the diagonal split at its midpoint: a chain of two edges
    pts = SQUARE + [(0.5, 0.5)]
    tris = [(0, 1, 4), (1, 2, 4), (2, 3, 4), (3, 0, 4)]
    assert_valid("--poly", poly, write_mesh(tmp_path, pts, tris, "split"))


def test_poly_vertices_near_a_segment(tmp_path):
    """A vertex within the rounding band (relative distance 1e-12) of the
    segment continues it; one further off does not."""
    a, b, e, f = (0.0, 0.0), (3.0, 1.0), (1.5, -1.0), (1.5, 2.0)
    poly = write_poly(tmp_path / "s.poly", [a, e, b, f],
                      [(0, 1), (1, 2), (2, 3), (3, 0), (0, 2)])
    tris = [(0, 1, 4), (1, 2, 4), (2, 3, 4), (3, 0, 4)]
    for dy, ok in [(0.0, True), (1e-15, True), (3e-13, True), (4e-12, False),
                   (1e-9, False)]:
        p = (1.5, 0.5 + dy)
        b_ = write_mesh(tmp_path, [a, e, b, f, p], tris, "n%g" % dy)
        if ok:
            rep = assert_valid("--poly", poly, b_)
            assert rep["stats"]["segment_vertices_rounded"] == (dy != 0)
            if dy:
                assert any("off the segment's line by rounding" in n
                           for n in rep["notes"])
        else:
            assert_fails("segments", "--poly", poly, b_,
                         message="runs into the interior of triangle")
    # a rounded vertex p just below ab, and the edge ab skipping it (a
    # sliver a-p-b): p lies on the segment, so the chain is a-p-b and the
    # long edge a-b is an ordinary edge -- which is not Delaunay
    p = (1.5, 0.5 - 1e-15)
    sliver = write_mesh(tmp_path, [a, e, b, f, p],
                        [(0, 1, 4), (1, 2, 4), (0, 4, 2), (0, 2, 3)], "sl")
    rep = assert_fails("constrained-delaunay", "--poly", poly, sliver,
                       message="edge 3-1 (between triangles 3 and 4) is no "
                       "segment edge")
    assert list(rep["counts"]) == ["constrained-delaunay"]


def test_poly_vertices_near_a_segment_far_shorter_than_its_coordinates(tmp_path):
    """Far from the origin the doubles round a split point an ulp or two off
    a short segment's line, far more than 1e-12 of its length: within 4 ulp
    of the ends' coordinates the vertex continues the segment, 50 ulp off it
    does not."""
    import math
    o, s = 1.0e4, 1.0e-6                 # ulp(1e4) = 1.8e-12, |ab| = 3.2e-6
    a, b = (o, o), (o + 3 * s, o + s)
    e, f = (o + 1.5 * s, o - s), (o + 1.5 * s, o + 2 * s)
    poly = write_poly(tmp_path / "far.poly", [a, e, b, f],
                      [(0, 1), (1, 2), (2, 3), (3, 0), (0, 2)])
    tris = [(0, 1, 4), (1, 2, 4), (2, 3, 4), (3, 0, 4)]
    for k, ok in [(0, True), (2, True), (-2, True), (50, False)]:
        y = o + 0.5 * s
        for _ in range(abs(k)):
            y = math.nextafter(y, math.inf if k > 0 else -math.inf)
        b_ = write_mesh(tmp_path, [a, e, b, f, (o + 1.5 * s, y)], tris, "far%d" % k)
        if ok:
            rep = assert_valid("--poly", poly, b_)
            if k:
                assert rep["stats"]["segment_vertices_rounded"] == 1
        else:
            assert_fails("segments", "--poly", poly, b_,
                         message="runs into the interior of triangle")


def test_poly_input_vertex_beside_a_segment(tmp_path):
    """An input vertex within the relative band (3e-13 off segment ab, far
    more than an ulp) is a vertex of its own beside the segment, not on it:
    the mesh may keep the edge a-b and the vertex beside it; a Steiner point
    there lies on the segment: the chain runs a-p-b, and the edge a-b beside
    it is an ordinary edge, which is not Delaunay."""
    a, b, e, f = (0.0, 0.0), (3.0, 1.0), (1.5, -1.0), (1.5, 2.0)
    p = (1.5, 0.5 + 3e-13)
    tris = [(0, 1, 2), (0, 2, 4), (2, 3, 4), (3, 0, 4)]
    with_p = write_poly(tmp_path / "input.poly", [a, e, b, f, p],
                        [(0, 1), (1, 2), (2, 3), (3, 0), (0, 2)])
    without = write_poly(tmp_path / "steiner.poly", [a, e, b, f],
                         [(0, 1), (1, 2), (2, 3), (3, 0), (0, 2)])
    mesh = write_mesh(tmp_path, [a, e, b, f, p], tris, "beside")
    assert_valid("--poly", with_p, mesh)
    assert_fails("constrained-delaunay", "--poly", without, mesh,
                 message="is no segment edge and is not locally Delaunay")


def test_poly_constrained_delaunay(tmp_path):
    # kite: the diagonal 1-3 is not Delaunay; as a segment it is allowed
    pts = [(0, 0), (2, -1), (4, 0), (2, 1)]
    ring = [(0, 1), (1, 2), (2, 3), (3, 0)]
    mesh = write_mesh(tmp_path, pts, [(0, 1, 2), (0, 2, 3)], "kite")
    with_seg = write_poly(tmp_path / "seg.poly", pts, ring + [(0, 2)])
    without = write_poly(tmp_path / "noseg.poly", pts, ring)
    rep = assert_valid("--poly", with_seg, mesh)
    assert rep["stats"]["segment_edges_not_delaunay"] == 1
    assert rep["checks"]["constrained-delaunay"] == \
        "ok (1 interior segment edge exempt)"
    rep = assert_fails("constrained-delaunay", "--poly", without, mesh,
                       message="(between triangles 1 and 2) is no segment "
                       "edge and is not locally Delaunay")
    assert list(rep["counts"]) == ["constrained-delaunay"]
    assert_valid("--poly", without, "--no-delaunay", mesh)
    # the plain Delaunay test alone rejects it too, of course
    assert_fails("delaunay", mesh)


def _annulus(tmp_path, name, fill):
    """Square [0,3]^2 with the square hole [1,2]^2; `fill` also meshes it."""
    o = [(0, 0), (3, 0), (3, 3), (0, 3)]
    i = [(1, 1), (2, 1), (2, 2), (1, 2)]
    tris = []
    for k in range(4):
        o0, o1, i0, i1 = k, (k + 1) % 4, 4 + k, 4 + (k + 1) % 4
        tris += [(o0, o1, i1), (o0, i1, i0)]
    if fill:
        tris += [(4, 5, 6), (4, 6, 7)]
    return write_mesh(tmp_path, o + i, tris, name), o + i


def test_poly_holes(tmp_path):
    b, pts = _annulus(tmp_path, "ring", fill=False)
    segs = SQUARE_SEGS + [(4, 5), (5, 6), (6, 7), (7, 4)]
    poly = write_poly(tmp_path / "ring.poly", pts, segs, holes=[(1.5, 1.7)])
    rep = assert_valid("--poly", poly, "--no-delaunay", b)
    assert rep["checks"]["holes"] == "ok"
    filled, _ = _annulus(tmp_path, "filled", fill=True)
    rep = assert_fails("holes", "--poly", poly, "--no-delaunay", filled,
                       message="hole point 1 (1.5, 1.7) lies inside triangle "
                       "10 (5 7 8)")
    assert list(rep["counts"]) == ["holes"]
    rep = assert_valid("--poly", poly, "--no-delaunay", "--ignore-holes",
                       filled)
    assert rep["checks"]["holes"] == "skipped: --ignore-holes"
    # a hole point on the (non-segment) diagonal of the filled hole
    poly2 = write_poly(tmp_path / "ring2.poly", pts, segs, holes=[(1.5, 1.5)])
    assert_fails("holes", "--poly", poly2, "--no-delaunay", filled,
                 message="lies on the edge between")
    # a hole point outside the domain is fine
    poly3 = write_poly(tmp_path / "ring3.poly", pts, segs, holes=[(9, 9)])
    assert_valid("--poly", poly3, "--no-delaunay", b)


def test_poly_segment_dangling_into_a_hole(tmp_path):
    """A segment inside a hole has no triangle on either side: it lies
    outside the mesh, which is allowed; the same segment across triangles
    is not."""
    b, pts = _annulus(tmp_path, "ring", fill=False)
    pts = pts + [(1.5, 1.5)]                  # vertex 9, unused: in the hole
    write_node(b + ".node", pts)
    segs = SQUARE_SEGS + [(4, 5), (5, 6), (6, 7), (7, 4), (4, 8)]
    poly = write_poly(tmp_path / "d.poly", pts, segs, holes=[(1.7, 1.2)])
    rep = assert_valid("--poly", poly, "--no-delaunay", b)
    assert any("runs outside the mesh" in n for n in rep["notes"])
    assert rep["stats"]["segment_parts_outside"] == 1
    # the same vertex, unused but inside a triangle of the filled mesh
    filled, _ = _annulus(tmp_path, "filled", fill=True)
    write_node(filled + ".node", pts)
    poly2 = write_poly(tmp_path / "d2.poly", pts, segs)
    rep = assert_fails("vertices", "--poly", poly2, "--no-delaunay", filled,
                       message="input vertex 9 is mesh vertex 9 (1.5, 1.5), "
                       "which no triangle uses, but it lies in triangle")
    msgs = [e["message"] for e in rep["errors"] if e["check"] == "segments"]
    assert msgs == ["segment 9 (5-9) is not a union of mesh edges: between "
                    "vertex 5 (1, 1) and vertex 9 (1.5, 1.5) it meets "
                    "triangle 9 (5 6 7)"], msgs


def test_poly_vertices_and_ignored_segments(tmp_path):
    mesh = write_mesh(tmp_path, SQUARE, [(0, 1, 2), (0, 2, 3)])
    verts = SQUARE + [(0, 0)]                 # vertex 5 repeats vertex 1
    segs = SQUARE_SEGS + [(1, 1), (2, 1), (4, 1)]
    poly = write_poly(tmp_path / "v.poly", verts, segs)
    rep = assert_valid("--poly", poly, mesh)
    notes = rep["notes"]
    assert "input vertex 5 duplicates input vertex 1" in notes
    assert "input segment 5 (2-2) has length zero: ignored" in notes
    assert "input segment 6 (3-2) repeats input segment 2: ignored" in notes
    assert "input segment 7 (5-2) repeats input segment 1: ignored" in notes
    assert rep["stats"]["segments"] == 4
    poly = write_poly(tmp_path / "w.poly", SQUARE + [(0.25, 0.5)], SQUARE_SEGS)
    assert_fails("vertices", "--poly", poly, mesh,
                 message="input vertex 5 (0.25, 0.5) is not a mesh vertex")


def test_poly_vertices_from_node_file(tmp_path):
    """A .poly listing no vertices takes them from the .node beside it."""
    mesh = write_mesh(tmp_path, SQUARE, [(0, 1, 2), (0, 2, 3)])
    write_node(str(tmp_path / "in.node"), SQUARE, base=0)
    with open(tmp_path / "in.poly", "w") as f:
        f.write("0 2 0 0\n5 0\n0 0 1\n1 1 2\n2 2 3\n3 3 0\n4 0 2\n")
    rep = assert_valid("--poly", tmp_path / "in.poly", mesh)
    assert rep["stats"]["segments"] == 5
    assert_fails("segments", "--poly", tmp_path / "in.poly",
                 write_mesh(tmp_path, SQUARE, [(0, 1, 3), (1, 2, 3)], "x"))


def test_poly_malformed(tmp_path):
    mesh = write_mesh(tmp_path, SQUARE, [(0, 1, 2), (0, 2, 3)])
    p = tmp_path / "bad.poly"

    def poly(text):
        p.write_text(text)

    poly("4 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n1 0\n1 1 5\n")
    assert_malformed("--poly", p, mesh, where="bad.poly:7:",
                     message="segment 1 refers to vertex 5")
    poly("4 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n1 0\n1 1 2 3\n")
    assert_malformed("--poly", p, mesh, where="bad.poly:7:",
                     message="expected 3 fields")
    poly("4 2 0 0\n1 0 0\n2 1 0\n3 1 1\n")
    assert_malformed("--poly", p, mesh, message="the file ends after 3")
    poly("4 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n0 0\n0\n1\n1 0.5 0.5 1\n9\n")
    assert_malformed("--poly", p, mesh, where="bad.poly:10:",
                     message="unexpected line")
    # four-field region lines (Triangle's la.poly): no area bound
    poly("4 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n0 0\n0\n1\n1 0.5 0.5 1\n")
    rep = assert_valid("--poly", p, "--region-areas", mesh)
    assert any("without a maximum area" in n for n in rep["notes"])
    rc, rep, err = run("--attributes", mesh)
    assert rc == 2 and "--attributes needs --poly" in err
    rc, rep, err = run("--poly", p, "--small-angle", "95", mesh)
    assert rc == 2 and "(0, 90]" in err


def _two_squares(tmp_path, name, attrs, with_ele_attrs=True):
    """[0,1]x[0,1] (triangles 1, 2) and [1,2]x[0,1] (triangles 3, 4)."""
    pts = [(0, 0), (1, 0), (2, 0), (2, 1), (1, 1), (0, 1)]
    tris = [(0, 1, 4), (0, 4, 5), (1, 2, 3), (1, 3, 4)]
    b = str(tmp_path / name)
    write_node(b + ".node", pts)
    if with_ele_attrs:
        write_ele_attr(b + ".ele", tris, attrs)
    else:
        write_ele(b + ".ele", tris)
    return b, pts


def test_poly_attributes_change_only_across_segments(tmp_path):
    b, pts = _two_squares(tmp_path, "m", [1, 1, 2, 2])
    ring = [(0, 1), (1, 2), (2, 3), (3, 4), (4, 5), (5, 0)]
    middle = write_poly(tmp_path / "mid.poly", pts, ring + [(1, 4)])
    plain = write_poly(tmp_path / "plain.poly", pts, ring)
    assert_fails("regions", "--poly", middle, "--attributes", b,
                 message="it lies in no region with a region point, so it "
                 "must be 0")
    regions = [(0.5, 0.5, 1, -1), (1.5, 0.5, 2, -1)]
    middle = write_poly(tmp_path / "mid.poly", pts, ring + [(1, 4)],
                        regions=regions)
    rep = assert_valid("--poly", middle, "--attributes", b)
    assert rep["checks"]["attributes"] == "ok"
    assert rep["checks"]["regions"] == "ok (2 region points)"
    assert rep["stats"]["mesh_pieces"] == 2
    # without the middle segment the attribute crosses a non-segment edge
    rep = assert_fails("attributes", "--poly", plain, "--attributes", b,
                       message="triangles 1 and 4 have attributes 1 and 2, "
                       "but the edge 2-5 between them is on no input segment")
    # one region whose attribute is wrong, and a later region overriding
    bw, _ = _two_squares(tmp_path, "w", [1, 1, 3, 3])
    assert_fails("regions", "--poly", middle, "--attributes", bw,
                 message="triangle 3 (2 3 4) has attribute 3, but it lies in "
                 "the region of region point 2 (attribute 2)")
    over = write_poly(tmp_path / "over.poly", pts, ring + [(1, 4)],
                      regions=regions + [(1.8, 0.2, 3, -1)])
    assert_valid("--poly", over, "--attributes", bw)
    # a region point on the middle segment is ambiguous: ignored
    amb = write_poly(tmp_path / "amb.poly", pts, ring + [(1, 4)],
                     regions=regions + [(1, 0.5, 7, -1)])
    rep = assert_valid("--poly", amb, "--attributes", b)
    assert any("region point 3 (1, 0.5) lies on an input segment" in n
               for n in rep["notes"])
    # --attributes on a mesh without attributes
    bn, _ = _two_squares(tmp_path, "n", None, with_ele_attrs=False)
    assert_fails("attributes", "--poly", middle, "--attributes", bn,
                 message="has no triangle attributes")


def test_poly_region_areas(tmp_path):
    b, pts = _two_squares(tmp_path, "m", [1, 1, 2, 2])   # areas 1/2 each
    ring = [(0, 1), (1, 2), (2, 3), (3, 4), (4, 5), (5, 0)]

    def regions(left, right):
        return write_poly(tmp_path / "r.poly", pts, ring + [(1, 4)],
                          regions=[(0.5, 0.5, 1, left), (1.5, 0.5, 2, right)])
    assert_valid("--poly", regions(0.5, 0.5), "--region-areas", b)  # exact
    assert_valid("--poly", regions(0.6, -1), "--region-areas", b)
    assert_valid("--poly", regions(0, 0), "--region-areas", b)   # no bounds
    rep = assert_fails("region-areas", "--poly", regions(1, 0.4),
                       "--region-areas", b,
                       message="has area 0.5, above the maximum area 0.4")
    assert rep["counts"]["region-areas"] == 2
    # without the middle segment both squares are one region: the later
    # region point's bound holds for all four triangles
    both = write_poly(tmp_path / "b.poly", pts, ring,
                      regions=[(0.5, 0.5, 1, 0.4), (1.5, 0.5, 1, 1)])
    assert_valid("--poly", both, "--region-areas", b)
    both = write_poly(tmp_path / "b.poly", pts, ring,
                      regions=[(0.5, 0.5, 1, 1), (1.5, 0.5, 1, 0.4)])
    rep = assert_fails("region-areas", "--poly", both, "--region-areas", b)
    assert rep["counts"]["region-areas"] == 4
    # --max-area still applies on its own
    assert_fails("max-area", "--poly", regions(1, 1), "--max-area", "0.4", b)


def _wedge(tmp_path, extra_vertex=False):
    """A 20-degree wedge cut on concentric shells at 1 and 2 (its triangles
    are forced below 30 degrees), and apart from it a thin 2 x 0.2 box split
    into two 5.7-degree triangles that nothing forces."""
    c, s = math.cos(math.radians(20)), math.sin(math.radians(20))
    pts = [(0, 0), (1, 0), (c, s), (2, 0), (2 * c, 2 * s), (4, 0),
           (4 * c, 4 * s), (10, 0), (12, 0), (12, 0.2), (10, 0.2)]
    tris = [(0, 1, 2), (1, 3, 2), (3, 4, 2), (3, 5, 4), (5, 6, 4),
            (7, 8, 9), (7, 9, 10)]
    if extra_vertex:
        # a vertex on arm 1-2 close to the shell point (2, 0): the triangle
        # (2, 0)-(2.2, 0)-(2 cos, 2 sin) has its shortest edge along ONE arm
        pts.append((2.2, 0))
        tris[3:5] = [(3, 11, 4), (11, 5, 4), (5, 6, 4)]
    poly = write_poly(tmp_path / "w.poly",
                      [pts[0], pts[5], pts[6]] + pts[7:11],
                      [(0, 1), (1, 2), (2, 0), (3, 4), (4, 5), (5, 6), (6, 3)])
    return write_mesh(tmp_path, pts, tris, "w"), poly


def test_poly_small_input_angle_exemption(tmp_path):
    b, poly = _wedge(tmp_path)
    rep = assert_fails("min-angle", "--poly", poly, "--min-angle", "30", b)
    assert list(rep["counts"]) == ["min-angle"]
    bad = [e["message"] for e in rep["errors"]]
    assert len(bad) == 2 and all("5.71059 degrees" in m for m in bad), bad
    assert rep["stats"]["min_angle_exempted"] == 3
    (sa,) = rep["small_angles"]
    assert sa["apex"] == [0.0, 0.0] and sa["vertex"] == 1
    assert sa["segments"] == [1, 3]
    assert sa["angle"] == pytest.approx(20)
    assert any(n.startswith("small input angle 20 degrees at (0, 0)")
               for n in rep["notes"])
    # without --poly nothing is exempt
    rep = assert_fails("min-angle", "--min-angle", "30", b)
    assert rep["counts"]["min-angle"] == 5
    # at --small-angle 15 the 20-degree corner is not small: no exemption
    rep = assert_fails("min-angle", "--poly", poly, "--min-angle", "30",
                       "--small-angle", "15", b)
    assert rep["counts"]["min-angle"] == 5 and rep["small_angles"] == []
    # the apex triangle's 20-degree angle is exempt only up to the input angle
    assert rep["stats"]["min_angle"] == pytest.approx(5.71059, abs=1e-5)


def test_poly_skinny_triangle_along_one_arm_is_not_exempt(tmp_path):
    b, poly = _wedge(tmp_path, extra_vertex=True)
    rep = assert_fails("min-angle", "--poly", poly, "--min-angle", "30", b,
                       message="triangle 4 (4 12 5)")
    assert rep["counts"]["min-angle"] == 3          # it and the thin box


# ---------------------------------------- PSLG meshes made by Triangle

TRIANGLE_DATA = None if triangle is None else \
    os.path.join(os.path.dirname(triangle.__file__), "data")
SHARED_INPUTS = "/work/shared/inputs"


def _poly_inputs():
    import glob
    names = sorted(glob.glob(os.path.join(SHARED_INPUTS, "*.poly")))
    if TRIANGLE_DATA:
        names += sorted(glob.glob(os.path.join(TRIANGLE_DATA, "*.poly")))
    return names


def _poly_dict(M, path):
    """The PSLG as Triangle's Python dict, from meshcheck's own reader."""
    P = M.Poly(path)
    d = {"vertices": np.column_stack([P.xs, P.ys])}
    if P.sa:
        d["segments"] = np.column_stack([P.sa, P.sb])
    if P.hole_xs:
        d["holes"] = np.column_stack([P.hole_xs, P.hole_ys])
    if P.regions:
        # a four-field region line: Triangle takes the attribute as the area
        d["regions"] = np.array([[x, y, a, float(ar) if ar is not None else a]
                                 for x, y, a, ar in P.regions])
    return d


def _write_triangle_mesh(b, r):
    write_node(b + ".node", [tuple(map(float, v)) for v in r["vertices"]])
    tris = [tuple(int(k) for k in t) for t in r["triangles"]]
    if "triangle_attributes" in r:
        write_ele_attr(b + ".ele", tris,
                       [float(a[0]) for a in r["triangle_attributes"]])
    else:
        write_ele(b + ".ele", tris)


# Triangle 1.6 leaves one 21.8-degree triangle in la.poly -pq30 (two at
# -pq33) at the 73.5-degree corner of segments 19 (22-23) and 139 (22-48):
# its shortest edge joins the two shell points 0.5 from vertex 22.  That is
# below the 60-degree small-angle rule gdr documents, so the default
# verdict there is "min-angle" only, and --small-angle 75 accepts it.
TRIANGLE_SMALL_ANGLE = {"la.poly": "75"}


@pytest.mark.parametrize("path", _poly_inputs(), ids=os.path.basename)
def test_triangle_pslg_meshes_accepted(tmp_path, triangle_lib, path):
    M = _load_checker()
    name = os.path.basename(path)
    if not os.path.exists(path):
        pytest.skip("%s is not on this machine" % path)
    r = triangle.triangulate(_poly_dict(M, path), "pq30")
    if len(r.get("triangles", ())) == 0:
        # box.poly has no closed outer boundary: Triangle eats every triangle
        assert name == "box.poly"
        return
    b = str(tmp_path / "t")
    _write_triangle_mesh(b, r)
    args = ["--poly", path, "--min-angle", "30"]
    lim = TRIANGLE_SMALL_ANGLE.get(name)
    if lim:
        rep = assert_fails("min-angle", *args, b)
        assert list(rep["counts"]) == ["min-angle"]
        args += ["--small-angle", lim]
    rep = assert_valid(*args, b)
    assert rep["stats"]["triangles"] == len(r["triangles"])
    for k in ("vertices", "segments", "constrained-delaunay", "holes",
              "min-angle"):
        assert rep["checks"][k].startswith("ok"), (k, rep["checks"])
    P = M.Poly(path)
    if P.regions:                 # regional attributes and areas (-aA)
        r = triangle.triangulate(_poly_dict(M, path), "pq30aA")
        _write_triangle_mesh(b, r)
        rep = assert_valid(*args, "--attributes", "--region-areas", b)
        assert rep["checks"]["regions"].startswith("ok")
        assert rep["checks"]["region-areas"] == "ok"
        assert rep["stats"]["triangles_with_region_area"] > 0 or \
            P.short_regions == len(P.regions)


def test_triangle_crossings_and_small_angles(tmp_path, triangle_lib):
    """Crossing segments meet at added vertices that are rarely exactly on
    either; small angles at crossings, T-junctions and shared endpoints."""
    verts = [(0, 0), (10, 0), (10, 10), (0, 10), (2, 2), (8, 8), (2, 8),
             (8, 2), (1, 3), (9, 4), (5, 9.5), (3, 0.5), (9, 0.8)]
    segs = SQUARE_SEGS + [(4, 5), (6, 7), (8, 9), (4, 10), (11, 12),
                          (11, 7)]
    poly = write_poly(tmp_path / "x.poly", verts, segs)
    M = _load_checker()
    for sw in ("p", "pq30", "pq30a0.5"):
        r = triangle.triangulate(_poly_dict(M, poly), sw)
        b = str(tmp_path / ("x" + sw.replace(".", "")))
        _write_triangle_mesh(b, r)
        extra = [] if sw == "p" else ["--min-angle", "30"]
        rep = assert_valid("--poly", poly, *extra, b)
        assert rep["stats"]["segment_vertices_rounded"] > 0
        # crossings at (3.29, 3.29) [twice: vertical angles], (6.33, 3.67)
        # [twice]; shared endpoint (2, 2); the vertex (8, 2) at the end of
        # segment 11-8 and of 7-8
        apexes = sorted(tuple(round(c, 2) for c in a["apex"])
                        for a in rep["small_angles"])
        assert (2.0, 2.0) in apexes and (3.29, 3.29) in apexes and \
            (6.33, 3.67) in apexes, apexes
        if sw != "p":
            assert rep["stats"]["min_angle_exempted"] > 0


def _incircle(a, b, c, d):
    m = [[p[0] - d[0], p[1] - d[1], (p[0] - d[0]) ** 2 + (p[1] - d[1]) ** 2]
         for p in (a, b, c)]
    return (m[0][0] * (m[1][1] * m[2][2] - m[2][1] * m[1][2])
            - m[0][1] * (m[1][0] * m[2][2] - m[2][0] * m[1][2])
            + m[0][2] * (m[1][0] * m[2][1] - m[2][0] * m[1][1]))


def test_flipped_edges_of_triangle_pslg_mesh(tmp_path, triangle_lib):
    """Flip interior edges of a valid Triangle mesh one at a time: flipping
    a segment edge loses the segment ("segments"); flipping any other edge
    whose quadrilateral is strictly convex and not cocircular breaks
    constrained Delaunay and nothing else (angles aside)."""
    from fractions import Fraction
    M = _load_checker()
    verts = [(0, 0), (10, 0), (10, 10), (0, 10), (2, 2), (8, 8), (2, 8),
             (8, 2), (1, 3), (9, 4)]
    segs = SQUARE_SEGS + [(4, 5), (6, 7), (8, 9)]
    poly = write_poly(tmp_path / "x.poly", verts, segs)
    r = triangle.triangulate(_poly_dict(M, poly), "pq25a2n")
    V = [tuple(map(float, v)) for v in r["vertices"]]
    T0 = [tuple(int(k) for k in t) for t in r["triangles"]]
    b = str(tmp_path / "m")
    _write_triangle_mesh(b, r)
    rep = assert_valid("--poly", poly, b)
    segedges = set()
    P = [tuple(Fraction(c) for c in p) for p in V]
    # segment edges by brute force: both ends within the rounding band of
    # one input segment (the same definition, computed independently)
    for a, c in segs:
        A_, C_ = P[a], P[c]
        L2 = (C_[0] - A_[0]) ** 2 + (C_[1] - A_[1]) ** 2
        on = {v for v, p in enumerate(P)
              if abs(_orient(A_, C_, p)) * 10 ** 12 <= L2 and
              0 <= (p[0] - A_[0]) * (C_[0] - A_[0]) +
              (p[1] - A_[1]) * (C_[1] - A_[1]) <= L2}
        for t in T0:
            for i in range(3):
                u, w = t[i], t[(i + 1) % 3]
                if u in on and w in on:
                    segedges.add(frozenset((u, w)))
    rng = np.random.default_rng(5)
    tried = {"segment": 0, "other": 0}
    nbr = r["neighbors"]
    for trial in rng.permutation(len(T0))[:60]:
        t = int(trial)
        for i in range(3):
            u = int(nbr[t][i])
            if u < 0:
                continue
            a, b_, c = T0[t][i], T0[t][(i + 1) % 3], T0[t][(i + 2) % 3]
            d = [v for v in T0[u] if v not in (b_, c)][0]
            if not (_orient(P[a], P[b_], P[d]) > 0 and
                    _orient(P[a], P[d], P[c]) > 0) or \
                    _incircle(P[a], P[b_], P[c], P[d]) == 0:
                continue
            tris = list(T0)
            tris[t], tris[u] = (a, b_, d), (a, d, c)
            mb = write_mesh(tmp_path, V, tris, "f%d_%d" % (t, i))
            rc, rep, err = run("--poly", poly, mb)
            if frozenset((b_, c)) in segedges:
                tried["segment"] += 1
                assert rc == 1 and "segments" in rep["counts"], rep["counts"]
            else:
                tried["other"] += 1
                assert rc == 1 and set(rep["counts"]) == \
                    {"constrained-delaunay"}, rep["counts"]
            break
    assert min(tried.values()) >= 5, tried
