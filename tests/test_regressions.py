"""The regression inputs of issue 16 (tests/regressions/, copied from the
differential campaign's ../shared/regressions/, and findings of our own
tools/differential.py runs, named in CASES): where gdr gave up, ran away or
lied where Triangle 1.6 meshed.

Each input runs with its command; the mesh goes through tools/meshcheck
(--poly with the input PSLG, --min-angle at the bound when the run says it
met the bounds), and where Triangle (its Python module, in a child process:
it can crash or hang on these) finishes, gdr's triangle count must be within
1.3x of Triangle's or Triangle's + 30 -- the issue's target -- except where
the table below says the target is not met yet (an upper bound then keeps
it from getting worse).  The overlap inputs may end with exit 8, within the
time and memory limits, with a message.
"""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import describe, meshcheck, need, run_gdr

HERE = Path(__file__).resolve().parent / "regressions"

TRIANGLE_CHILD = r"""
import sys, json, numpy as np, triangle
path, sw = sys.argv[1], sys.argv[2]
toks = [l.split('#')[0].split() for l in open(path)]
toks = [t for t in toks if t]
n = int(toks[0][0]); first = int(toks[1][0])
d = {'vertices': np.array([(float(t[1]), float(t[2])) for t in toks[1:1 + n]])}
if path.endswith('.poly'):
    k = 1 + n; ns = int(toks[k][0])
    s = [(int(t[1]) - first, int(t[2]) - first) for t in toks[k + 1:k + 1 + ns]]
    s = [x for x in s if x[0] != x[1]]
    if s: d['segments'] = np.array(s)
    k += 1 + ns; nh = int(toks[k][0])
    h = [(float(t[1]), float(t[2])) for t in toks[k + 1:k + 1 + nh]]
    if h: d['holes'] = np.array(h)
print(json.dumps(len(triangle.triangulate(d, sw + 'Q')['triangles'])))
"""

# (file, switches, exit statuses allowed, count target: "triangle" (the
# issue's), a number (an upper bound on gdr / Triangle while the target is
# not met), or None (Triangle does not finish or crashes on it))
CASES = [
    ("runaway_obtuse_corner_pentagon.poly", "pq32", {0}, "triangle"),
    ("runaway_obtuse_corner_pentagon.poly", "pq33", {0}, "triangle"),
    ("runaway_obtuse_corner_pentagon.poly", "pq34", {0}, "triangle"),
    ("runaway_obtuse_corner_pentagon.poly", "pq33Mc", {0}, "triangle"),
    ("runaway_q33_exit0_simple.poly", "pq33", {0}, "triangle"),
    ("unsplittable_q30.poly", "pq28", {0}, "triangle"),
    ("unsplittable_q30.poly", "pq30", {0}, "triangle"),
    ("unsplittable_q30.poly", "pq33", {0}, "triangle"),
    ("guard_vertex_near_segment.poly", "pq20", {0}, "triangle"),
    ("guard_point_near_hull.node", "q20", {0}, "triangle"),
    ("refusal_crossing_near_vertex.poly", "p", {0}, "triangle"),
    ("refusal_crossing_near_vertex.poly", "pq20", {0}, "triangle"),
    ("refusal_crossing_near_vertex_box.poly", "p", {0}, "triangle"),
    ("zero_length_segment.poly", "pq30", {0}, "triangle"),
    ("dup_vertex_segment.poly", "pq30", {0}, "triangle"),
    ("slow_near_collinear_cloud.node", "q30", {0}, "triangle"),
    # differential seed 500001 (defective): a piece 2.8e-5 long at
    # coordinates of 2 was refused as "too short for double precision"
    # against its own length, not its input segment's
    ("exit8_short_piece.poly", "pq20", {0}, "triangle"),
    ("exit8_short_piece.poly", "pq20.7", {0}, "triangle"),
    # differential seed 530005 (scale): segments some 1e-17 long at 6.6e-9,
    # where no double lies within 1e-12 of a segment's length of its line;
    # split points were refused (exit 8) until an ulp-sized band was allowed
    ("exit8_far_offset.poly", "pq20", {0}, "triangle"),
    ("exit8_far_offset.poly", "pq20.7", {0}, "triangle"),
    ("exit8_far_offset.poly", "pq30", {0}, "triangle"),
    # differential seed 550000 (defective): an input vertex 1.0e-12 of a
    # segment's length beside it; meshcheck took it for a vertex on the
    # segment, which gdr does not route through it, and called the mesh not
    # constrained Delaunay
    ("vertex_beside_segment.poly", "p", {0}, "triangle"),
    ("vertex_beside_segment.poly", "pq30", {0}, "triangle"),
    # ... and refinement down to that gap bends the chain of split points by
    # rounding; flat triangles in its dents made a split fail at every
    # parameter (exit 8, "rounds outside the triangles on either side") until
    # the split went beside the segment (insert.c, split_beside); seeds
    # 540000 and 550005 alike
    ("vertex_beside_segment.poly", "pq20", {0}, "triangle"),
    ("vertex_beside_segment.poly", "pq20.7", {0}, "triangle"),
    ("split_beside_sliver_540000.poly", "pq20", {0}, "triangle"),
    ("split_beside_sliver_540000.poly", "pq20.7", {0}, "triangle"),
    ("split_beside_sliver_550005.poly", "pq20", {0}, "triangle"),
    ("split_beside_sliver_550005.poly", "pq20.7", {0}, "triangle"),
    ("hang_q20_overlap.poly", "pq20", {0, 8}, None),
    ("hang_q20_cross_overlap.poly", "pq20", {0, 8}, None),
]


def triangle_count(path, sw):
    """Triangle's triangle count, or None if it crashes or takes over 20 s."""
    need("triangle")
    try:
        p = subprocess.run([sys.executable, "-c", TRIANGLE_CHILD, str(path), sw],
                           capture_output=True, text=True, timeout=20)
    except subprocess.TimeoutExpired:
        return None
    if p.returncode != 0:
        return None
    return json.loads(p.stdout)


def count_of(ele):
    return int(ele.read_text().split()[0])


@pytest.mark.parametrize("name,sw,statuses,target", CASES,
                         ids=[f"{c[0]}-{c[1]}" for c in CASES])
def test_regression(name, sw, statuses, target, tmp_path):
    src = HERE / name
    (tmp_path / name).write_bytes(src.read_bytes())
    proc = run_gdr(["-Q" + sw, name], tmp_path, timeout=30)
    assert proc.returncode in statuses, describe(proc)
    stem = Path(name).stem
    base = tmp_path / (stem + ".1")
    opts = ["--poly", tmp_path / name] if name.endswith(".poly") else []
    if "p" not in sw and "q" not in sw:
        opts = ["--points", tmp_path / name]
    bound = sw.split("q")[1].rstrip("Mc") if "q" in sw else ""
    if bound and proc.returncode == 0:
        opts += ["--min-angle", bound]
    meshcheck(base, *opts)
    if proc.returncode == 8:
        assert "gdr: warning:" in proc.stderr and "the mesh was written" in proc.stderr, \
            describe(proc)
    if target is None:
        return
    ref = triangle_count(tmp_path / name, sw)
    if ref is None:
        return
    n = count_of(Path(str(base) + ".ele"))
    if target == "triangle":
        assert n <= max(1.3 * ref, ref + 30), f"gdr {n} triangles, Triangle {ref}"
    else:
        assert n <= target * ref, f"gdr {n} triangles, Triangle {ref} (limit {target}x)"
