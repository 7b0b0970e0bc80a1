"""The generated realistic corpus (examples/realistic/, tools/make_realistic.py)
and the size instrument (tools/size_table.py).

* The generator is deterministic: regenerated into tmp_path, every file equals
  the committed one byte for byte, and no file is missing or extra.
* Every committed file is a valid PSLG, checked here independently of the
  generator's own checks: read with test_pslg's Poly; six decimals per
  coordinate; no duplicate vertices; every vertex on exactly two segments
  (closed rings); two segments meet only at a shared endpoint (shapely);
  the segment arrangement's faces (shapely's polygonize) are the islands,
  one hole point in each, plus the water (faces without a hole point, of
  positive area).
* The lfs of size_table.Features equals a brute-force lfs (every pair of
  non-incident features) at random points of three inputs.
* `size_table.py --quick` runs on two small inputs, its JSON parses, it
  measured every (input, bound, program), and every gdr mesh validated.
"""

import filecmp
import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from conftest import REPO, need, need_gdr

sys.path.insert(0, str(REPO / "tools"))
sys.path.insert(0, str(Path(__file__).resolve().parent))
import make_realistic  # noqa: E402
from test_pslg import Poly  # noqa: E402

REALISTIC = REPO / "examples" / "realistic"
FILES = sorted(REALISTIC.glob("*.poly"))
SIX = re.compile(r"-?\d+\.\d{6}")


def test_generator_is_deterministic(tmp_path):
    need("shapely", "the generator's validity checks")
    proc = subprocess.run([sys.executable, str(REPO / "tools" / "make_realistic.py"),
                           "--out", str(tmp_path)], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    made = sorted(p.name for p in tmp_path.glob("*.poly"))
    assert made == [p.name for p in FILES]
    assert len(made) >= 8
    for name in made:
        assert filecmp.cmp(tmp_path / name, REALISTIC / name, shallow=False), \
            f"{name} differs from what tools/make_realistic.py writes"


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_realistic_file_is_valid_pslg(path):
    shapely = need("shapely", "PSLG validity")
    from shapely import STRtree
    from shapely.geometry import LineString, Point
    from shapely.ops import polygonize, unary_union
    poly = Poly(path)
    n = len(poly.vertices)
    assert 1000 <= n <= 10000, f"{n} vertices"
    assert path.stat().st_size < 1_100_000
    for x, y in poly.text + [tuple(f"{c:.6f}" for c in h) for h in poly.holes]:
        assert SIX.fullmatch(x) and SIX.fullmatch(y), (x, y)
    assert len(set(poly.vertices)) == n, "duplicate vertices"
    degree = np.bincount(np.asarray(poly.segments).ravel(), minlength=n)
    assert (degree == 2).all(), "not every vertex closes a ring"
    lines = [LineString([poly.vertices[a], poly.vertices[b]]) for a, b in poly.segments]
    tree = STRtree(lines)
    left, right = tree.query(lines, predicate="intersects")
    for i, j in zip(left, right):
        if i >= j:
            continue
        shared = set(poly.segments[i]) & set(poly.segments[j])
        assert len(shared) == 1, f"segments {i} and {j} meet away from a shared endpoint"
        meet = lines[i].intersection(lines[j])
        v = poly.vertices[shared.pop()]
        assert meet.geom_type == "Point" and (meet.x, meet.y) == v, \
            f"segments {i} and {j} overlap"
    # the faces of the arrangement (as test_pslg.domain_faces, with a tree
    # instead of its all-pairs hole search, for 1500 holes)
    faces = list(polygonize(unary_union(lines)))
    rings = sum(1 for k, (a, b) in enumerate(poly.segments) if b < a)   # each closes once
    assert len(faces) == rings, "every ring bounds one face"
    where, face = (STRtree(faces).query([Point(h) for h in poly.holes], predicate="within")
                   if poly.holes else ([], []))
    assert sorted(where) == list(range(len(poly.holes))), "a hole point is in no face or two"
    assert len(set(face)) == len(poly.holes), "two hole points in one face"
    water = [f for k, f in enumerate(faces) if k not in set(face)]
    assert water and sum(f.area for f in water) > 0
    assert shapely is not None


def test_lfs_is_exact():
    need("scipy", "the instrument's KD-tree")
    import size_table as st
    rng = np.random.default_rng(13)
    for name in ["examples/gear.poly", "examples/pslg/comb.poly", "examples/lattice.node"]:
        v, s, _, _ = st.read_input(REPO / name)
        if name.endswith(".node"):
            s = st.hull_segments(v)
        feats = [(i, i) for i in range(len(v))] + [tuple(map(int, e)) for e in s]
        lo, hi = v.min(axis=0), v.max(axis=0)
        x = np.vstack([lo + (hi - lo) * rng.random((60, 2)), v[:20]])
        got = st.Features(v, s).lfs(x)
        for p, g in zip(x, got):
            d = []
            for a, b in feats:
                A, B = v[a], v[b]
                D = B - A
                t = 0.0 if not D.any() else min(1.0, max(0.0, float((p - A) @ D / (D @ D))))
                d.append(float(np.hypot(*(A + t * D - p))))
            want = min(max(d[i], d[j]) for i in range(len(feats)) for j in range(i)
                       if not set(feats[i]) & set(feats[j]))
            assert abs(g - want) <= 1e-12 * (1 + want), (name, p, g, want)


def test_size_table_quick(tmp_path):
    gdr = need_gdr()
    need("triangle", "the yardstick")
    need("scipy", "the instrument's KD-tree")
    out = tmp_path / "q.json"
    proc = subprocess.run([sys.executable, str(REPO / "tools" / "size_table.py"), "--quick",
                           "--gdr", str(gdr), "--json", str(out), "--markdown"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "| gdr-Mo GM |" in proc.stdout
    data = json.loads(out.read_text())
    assert len(data["results"]) == 2 and data["bounds"] == [20, 25, 30]
    for name, res in data["results"].items():
        assert sorted(res) == ["20", "25", "30"]
        for bound, row in res.items():
            t, g = row["triangle"], row["gdr-Mo"]
            assert t["status"] == 0 and t["triangles"] > 0
            assert g["status"] == 0 and g["valid"] is True, (name, bound, g)
            assert g["triangles"] > 0 and g["min_angle"] >= float(bound) - 1e-9
            assert g["D"] is not None and g["D"] > 0
