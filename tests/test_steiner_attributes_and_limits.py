"""Steiner point attributes, -r with unused vertices, and the limits of
refinement (--max-triangles, the runaway guard, double precision).

1. Steiner points get linearly interpolated vertex attributes, as Triangle
   gives them (from the ends of the subsegment a point splits, barycentric in
   the triangle it is inserted into).  With a field linear in x and y on the
   input vertices every interpolation is exact up to rounding, whichever
   parents were used, so every output vertex must carry the field's value.
2. -r keeps a .node vertex that no previous triangle uses in the output
   numbering without inserting it (it used to break the rebuild).
3. --max-triangles is a hard cap on refinement: a thin sliver hull whose
   quality mesh needs ~1e8 triangles stops with exit 8 and a valid mesh; the
   default run under a memory limit ends with exit 8 or 3, never a hang.
4. A subsegment 1e-13 long at a right-angle corner is refinable in double
   precision (graded mesh, exit 0); one below the spacing of doubles there
   (1e-17 next to x = 1) is not: the message must say so.

Every mesh goes through tools/meshcheck.
"""

import math
import random
import subprocess
import sys
import time
from pathlib import Path

import pytest

from conftest import describe, meshcheck, need, read_ele, read_node, run_gdr, write_node


def field(x, y):
    return 2 * x + 3 * y + 1


def field2(x, y):
    return -0.5 * x + 7 * y - 3


def check_linear_attributes(node):
    _, points, attrs, _ = read_node(node)
    scale = max(abs(field(x, y)) + abs(field2(x, y)) for x, y in points)
    bad = []
    for i, ((x, y), a) in enumerate(zip(points, attrs)):
        assert len(a) == 2, f"{node}: vertex {i} has {len(a)} attributes"
        for got, want in ((a[0], field(x, y)), (a[1], field2(x, y))):
            if abs(got - want) > 1e-12 * max(abs(want), scale):
                bad.append((i, x, y, got, want))
    assert not bad, f"{node}: {len(bad)} vertices off the linear field, e.g. {bad[:5]}"
    return len(points)


def attributes_of(points):
    return [(field(x, y), field2(x, y)) for x, y in points]


def test_attributes_node_q30(tmp_path):
    rng = random.Random(7)
    pts = [(0.0, 0.0), (10.0, 0.0), (10.0, 4.0), (0.0, 4.0)]
    pts += [(rng.uniform(0.5, 9.5), rng.uniform(0.5, 3.5)) for _ in range(12)]
    write_node(tmp_path / "pts.node", pts, attributes_of(pts))
    proc = run_gdr("-Q -q30 pts.node", tmp_path)
    assert proc.returncode == 0, describe(proc)
    meshcheck(tmp_path / "pts.1", "--points", tmp_path / "pts.node", "--min-angle", "30")
    n = check_linear_attributes(tmp_path / "pts.1.node")
    assert n > len(pts) + 10, "the test needs Steiner points"


POLY = """\
# a pentagon with a slanted side, a notch and an interior segment
7 2 2 0
1 0 0 {a1}
2 5 0 {a2}
3 6 3 {a3}
4 2.5 5 {a4}
5 0 3 {a5}
6 2 1 {a6}
7 3.5 2.5 {a7}
6 0
1 1 2
2 2 3
3 3 4
4 4 5
5 5 1
6 6 7
0
"""
POLY_POINTS = [(0, 0), (5, 0), (6, 3), (2.5, 5), (0, 3), (2, 1), (3.5, 2.5)]


def write_poly(path):
    subst = {}
    for i, (x, y) in enumerate(POLY_POINTS):
        subst[f"a{i + 1}"] = f"{field(x, y)!r} {field2(x, y)!r}"
    path.write_text(POLY.format(**subst))


def test_attributes_poly_and_refine(tmp_path):
    write_poly(tmp_path / "p.poly")
    proc = run_gdr("-Q -pq30a0.05 p.poly", tmp_path)
    assert proc.returncode == 0, describe(proc)
    meshcheck(tmp_path / "p.1", "--poly", tmp_path / "p.poly", "--min-angle", "30",
              "--max-area", "0.05")
    n1 = check_linear_attributes(tmp_path / "p.1.node")
    assert n1 > 50
    # -r: refine the mesh further; its Steiner points interpolate the
    # attributes of the previous mesh's vertices (the field again)
    proc = run_gdr("-Q -rpq30a0.01 p.1", tmp_path)
    assert proc.returncode == 0, describe(proc)
    meshcheck(tmp_path / "p.2", "--poly", tmp_path / "p.poly", "--min-angle", "30",
              "--max-area", "0.01")
    n2 = check_linear_attributes(tmp_path / "p.2.node")
    assert n2 > 2 * n1
    # byte-deterministic
    first = (tmp_path / "p.2.node").read_bytes()
    proc = run_gdr("-Q -rpq30a0.01 p.1", tmp_path)
    assert proc.returncode == 0, describe(proc)
    assert (tmp_path / "p.2.node").read_bytes() == first


def test_attributes_crossing_then_refine(tmp_path):
    # two crossing segments: the crossing vertex interpolates, and so do
    # the refinement points next to it
    pts = [(0, 0), (4, 0), (4, 4), (0, 4), (0.5, 0.7), (3.3, 3.1), (0.6, 3.5), (3.2, 0.4)]
    lines = [f"{len(pts)} 2 2 0"]
    for i, (x, y) in enumerate(pts):
        lines.append(f"{i + 1} {x!r} {y!r} {field(x, y)!r} {field2(x, y)!r}")
    lines += ["6 0", "1 1 2", "2 2 3", "3 3 4", "4 4 1", "5 5 6", "6 7 8", "0"]
    (tmp_path / "x.poly").write_text("\n".join(lines) + "\n")
    proc = run_gdr("-Q -pq25 x.poly", tmp_path)
    assert proc.returncode == 0, describe(proc)
    meshcheck(tmp_path / "x.1", "--poly", tmp_path / "x.poly", "--min-angle", "25")
    check_linear_attributes(tmp_path / "x.1.node")


# ---- 2: -r with a vertex no triangle uses ---------------------------------

def test_refine_keeps_unused_vertex(tmp_path):
    (tmp_path / "u.1.node").write_text(
        "6 2 1 1\n1 0 0 1 0\n2 1 0 3 0\n3 1 1 6 0\n4 0 1 4 0\n"
        "5 0.3 0.4 2.5 7\n6 0.5 0.5 9 0\n")
    (tmp_path / "u.1.ele").write_text("2 3 0\n1 1 2 3\n2 1 3 4\n")
    proc = run_gdr("-Q -r u.1", tmp_path)
    assert proc.returncode == 0, describe(proc)
    _, points, attrs, marks = read_node(tmp_path / "u.2.node")
    assert len(points) == 6
    assert points[4] == (0.3, 0.4) and attrs[4] == [2.5] and marks[4] == 7
    assert points[5] == (0.5, 0.5) and attrs[5] == [9.0] and marks[5] == 0
    assert len(read_ele(tmp_path / "u.2.ele")) == 2
    meshcheck(tmp_path / "u.2")
    # refined: the unused vertices stay where they are, unused
    proc = run_gdr("-Q -rqa0.05 u.1", tmp_path)
    assert proc.returncode == 0, describe(proc)
    _, points, attrs, marks = read_node(tmp_path / "u.2.node")
    assert points[4] == (0.3, 0.4) and points[5] == (0.5, 0.5)
    tris = read_ele(tmp_path / "u.2.ele")
    assert len(tris) > 20
    assert not any(4 in t or 5 in t for t in tris)
    meshcheck(tmp_path / "u.2", "--min-angle", "20", "--max-area", "0.05")
    # -j drops them
    proc = run_gdr("-Q -rj u.1", tmp_path)
    assert proc.returncode == 0, describe(proc)
    assert len(read_node(tmp_path / "u.2.node")[1]) == 4
    meshcheck(tmp_path / "u.2")


# ---- 3: the triangle limit ------------------------------------------------

# A strip 10^7 long and 1 wide: -q needs triangles about as long as it is
# wide all along it (tens of millions), which no up-front estimate sees.
STRIP = "4 2 0 0\n1 0 0\n2 1e7 0\n3 1e7 1\n4 0 1\n"


def test_strip_stops_at_triangle_limit(tmp_path):
    (tmp_path / "t.node").write_text(STRIP)
    start = time.monotonic()
    proc = run_gdr("-Q -q --max-triangles=2000 t.node", tmp_path, timeout=30)
    assert proc.returncode == 8, describe(proc)
    assert time.monotonic() - start < 20
    assert "refinement stopped by the triangle limit" in proc.stderr, describe(proc)
    ntri = len(read_ele(tmp_path / "t.1.ele"))
    assert 200 < ntri <= 2000
    meshcheck(tmp_path / "t.1", "--convex")


def test_strip_default_under_memory_limit(tmp_path):
    (tmp_path / "t.node").write_text(STRIP)
    # 64 MiB of address space (not the harness's 2 GiB, which takes longer)
    import resource

    def limits():
        resource.setrlimit(resource.RLIMIT_AS, (64 << 20, 64 << 20))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))

    from conftest import need_gdr, sanitized
    binary = need_gdr()
    args = ["gdr", "-Q", "-q", "t.node"]
    if sanitized(binary):
        # address-space limits do not work with the sanitizers' shadow
        # memory: the triangle limit stands in for the memory limit
        args.insert(1, "--max-triangles=200000")
    start = time.monotonic()
    proc = subprocess.run(args, executable=str(binary), cwd=tmp_path, capture_output=True,
                          text=True, timeout=120,
                          preexec_fn=None if sanitized(binary) else limits)
    assert time.monotonic() - start < 60
    assert proc.returncode in (3, 8), describe(proc)
    assert proc.stderr.startswith("gdr: ")
    if proc.returncode == 3:
        assert "out of memory" in proc.stderr
        assert not (tmp_path / "t.1.ele").exists()


# A hull sliver: the corner at (1.7e8, -1) is 6.7e-7 degrees.  The points of
# its two arms used to split each other's pieces all along it (10^8
# triangles, or out of memory); Triangle 1.6 makes 54 triangles.
SLIVER = "4 2 0 0\n1 1 1\n2 2 -1\n3 3 -1\n4 1.7e8 -1\n"
SLIVER_HULL = "4 2 0 0\n1 1 1\n2 2 -1\n3 3 -1\n4 1.7e8 -1\n4 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n0\n"


def test_hull_sliver_meshes_small(tmp_path):
    (tmp_path / "t.node").write_text(SLIVER)
    (tmp_path / "hull.poly").write_text(SLIVER_HULL)
    start = time.monotonic()
    proc = run_gdr("-q t.node", tmp_path, timeout=30)
    assert proc.returncode == 0, describe(proc)
    assert time.monotonic() - start < 5
    assert "an input angle of 6.74e-07 degrees at vertex 4 (170000000, -1)" in proc.stderr
    tri = need("triangle", "the reference mesher")
    ref = tri.triangulate({"vertices": [[1, 1], [2, -1], [3, -1], [1.7e8, -1]]}, "qQ")
    assert len(read_ele(tmp_path / "t.1.ele")) <= 2 * len(ref["triangles"])
    # the hull's long sides are slanted: split points round off them, so the
    # mesh is checked against the hull as a PSLG (which allows that rounding)
    # and the bound holds away from the small angle
    meshcheck(tmp_path / "t.1", "--poly", tmp_path / "hull.poly", "--min-angle", "20")


# ---- 4: a tiny subsegment at a right-angle corner ---------------------------

def corner_poly(tiny):
    return (f"5 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n5 1 {tiny}\n"
            "5 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n5 5 3\n0\n")


@pytest.mark.parametrize("switches,angle", [("-pq", "20"), ("-pq30", "30")])
def test_tiny_subsegment_is_refinable(tmp_path, switches, angle):
    (tmp_path / "c.poly").write_text(corner_poly("1e-13"))
    proc = run_gdr(f"-Q {switches} c.poly", tmp_path)
    assert proc.returncode == 0, describe(proc)
    meshcheck(tmp_path / "c.1", "--poly", tmp_path / "c.poly", "--min-angle", angle)


def test_subsegment_below_double_precision(tmp_path):
    # 1e-17 next to x = 1, where doubles are 1.1e-16 apart: no vertex can be
    # placed beside the piece, so refinement stops at once and says why
    (tmp_path / "c.poly").write_text(corner_poly("1e-17"))
    proc = run_gdr("-Q -pq c.poly", tmp_path, timeout=10)
    assert proc.returncode == 8, describe(proc)
    assert "limit of double precision" in proc.stderr, describe(proc)
    assert "segment of length 1e-17" in proc.stderr, describe(proc)
    meshcheck(tmp_path / "c.1", "--poly", tmp_path / "c.poly")
