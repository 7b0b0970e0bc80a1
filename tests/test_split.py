"""-s: segments forced in by recursive midpoint splits instead of as constraints.

Every example PSLG is meshed with -ps and -pqs; the checker validates each
mesh against the PSLG (every segment a union of mesh edges, constrained
Delaunay, the angle bound away from small input angles), and --stats must
count the midpoints exactly as the output's new vertices that are not
crossings.  Where -s split something, the vertex count is compared with
Triangle's -ps on the same input (a black box): the recursion is the same
idea, so the counts agree on these inputs, except letter_e (13 against 14)."""

import json
import shutil

import pytest

from conftest import REPO, describe, meshcheck, run_gdr
from test_pslg import Poly, triangle_mesh

INPUTS = sorted((REPO / "examples").glob("*.poly")) + sorted((REPO / "examples" / "pslg").glob("*.poly"))


@pytest.mark.parametrize("poly", INPUTS, ids=lambda p: p.stem)
def test_split_segments_mesh_is_valid(poly, tmp_path):
    shutil.copy(poly, tmp_path)
    for switches, extra in (("-Qps", []), ("-Qpqs", ["--min-angle", "20"])):
        proc = run_gdr([switches, "--stats=s.json", poly.name], tmp_path)
        assert proc.returncode == 0, describe(proc)
        stats = json.loads((tmp_path / "s.json").read_text())
        assert stats["steiner_points"] >= stats["segment_splits"] + stats["crossings"]
        meshcheck(tmp_path / f"{poly.stem}.1", "--poly", tmp_path / poly.name, *extra)
        if switches == "-Qps":
            assert stats["steiner_points"] == stats["segment_splits"] + stats["crossings"]


def test_split_matches_triangle_vertex_counts(tmp_path):
    differ = []
    for poly in INPUTS:
        shutil.copy(poly, tmp_path)
        proc = run_gdr(["-Qps", "--stats=s.json", poly.name], tmp_path)
        assert proc.returncode == 0, describe(proc)
        ours = json.loads((tmp_path / "s.json").read_text())["vertices"]
        theirs = len(triangle_mesh(Poly(poly), "ps")[0])
        if ours != theirs:
            differ.append(f"{poly.name}: gdr {ours}, Triangle {theirs}")
    assert differ == ["letter_e.poly: gdr 13, Triangle 14"], differ
