"""Coarsening (src/coarsen.c, --coarsen=on|off): after a refinement that met
every bound, gdr removes the Steiner points the mesh meets every bound
without.

Each case runs gdr twice, with coarsening (the default) and with
--coarsen=off, and checks what the manual promises of the pair:
  - the coarsened mesh passes tools/meshcheck with the run's bounds (angle,
    area), constrained Delaunay for a PSLG, and Delaunay with -D;
  - it only removed: its vertices are the plain run's, in the same order,
    with the same coordinates, markers and attributes, byte for byte;
  - the counts add up: removed_points is the difference in vertices, the
    type counts are those of the mesh, and the plain run removed nothing.
"""

import json
import shutil

import pytest

from conftest import REPO, _data_lines, describe, meshcheck, run_gdr

EX = REPO / "examples"

# (input, switches, meshcheck options beyond --poly): area bounds, regions,
# -D, the strategies, a point set, and an input with many small angles.
CASES = [
    ("gear.poly", "-pq20", ["--min-angle", "20"]),
    ("gear.poly", "-pq30", ["--min-angle", "30"]),
    ("brain.poly", "-pq20.7", ["--min-angle", "20.7"]),
    ("brain.poly", "-pq33", ["--min-angle", "33"]),
    ("lake.poly", "-pq25a0.5", ["--min-angle", "25", "--max-area", "0.5"]),
    ("slots.poly", "-pq30", ["--min-angle", "30"]),
    ("inclusion.poly", "-pAq15", ["--min-angle", "15", "--attributes"]),
    ("pslg/areas.poly", "-pAaq28", ["--min-angle", "28", "--region-areas", "--attributes"]),
    ("pslg/rings.poly", "-pq25Mg", ["--min-angle", "25"]),
    ("pslg/comb.poly", "-pq20Mr7", ["--min-angle", "20"]),
    ("pslg/crossing.poly", "-pDq20", ["--min-angle", "20"]),
    ("realistic/fjord_c.poly", "-pq30", ["--min-angle", "30"]),
    ("clusters.node", "-q30", ["--min-angle", "30"]),
    ("spiral.node", "-q20", ["--min-angle", "20"]),
]


def node_rows(path):
    """The vertex rows of a .node file without their numbers, as text."""
    rows = _data_lines(path)
    n = int(next(rows)[0])
    out = [tuple(r[1:]) for r in rows]
    assert len(out) == n, path
    return out


def run_pair(name, switches, tmp_path):
    src = EX / name
    runs = {}
    for mode in ("on", "off"):
        folder = tmp_path / mode
        folder.mkdir(parents=True)
        shutil.copy(src, folder)
        proc = run_gdr([f"-Q{switches.lstrip('-')}", f"--coarsen={mode}", "--stats=s.json",
                        src.name], folder, timeout=60)
        assert proc.returncode == 0, describe(proc)
        runs[mode] = (folder, json.loads((folder / "s.json").read_text()))
    return src, runs


@pytest.mark.parametrize("name,switches,checks", CASES, ids=[f"{c[0]}{c[1]}" for c in CASES])
def test_coarsening_only_removes_and_keeps_every_bound(name, switches, checks, tmp_path):
    src, runs = run_pair(name, switches, tmp_path)
    (on, s_on), (off, s_off) = runs["on"], runs["off"]
    base = f"{src.stem}.1"
    poly = ["--poly", src.name] if src.suffix == ".poly" else []
    meshcheck(on / base, *poly, *checks, cwd=on)
    if "D" in switches:
        meshcheck(on / base, *checks, cwd=on)  # conforming: Delaunay, segments aside

    kept, plain = node_rows(on / f"{base}.node"), node_rows(off / f"{base}.node")
    n_in = s_on["input_vertices"]
    assert kept[:n_in] == plain[:n_in], "the input vertices changed"
    # the kept Steiner points are a subsequence of the plain run's
    it = iter(plain[n_in:])
    assert all(any(row == other for other in it) for row in kept[n_in:]), \
        "a kept vertex is not one of the plain run's, in its order"

    assert s_off["removed_points"] == 0 and s_off["removed_on_segments"] == 0, s_off
    assert s_on["removed_points"] == len(plain) - len(kept), (s_on, len(plain), len(kept))
    assert 0 <= s_on["removed_on_segments"] <= s_on["removed_points"], s_on
    assert s_on["steiner_points"] == s_off["steiner_points"] - s_on["removed_points"]
    assert s_on["triangles"] <= s_off["triangles"], (s_on["triangles"], s_off["triangles"])
    for key in ("type_a", "type_b", "type_c", "type_shell"):
        assert s_on[key] <= s_off[key], key
    assert (s_on["crossings"] + s_on["type_a"] + s_on["type_b"] + s_on["type_c"]
            + s_on["type_shell"]) == s_on["steiner_points"], s_on


def test_coarsening_removes_points_inside_and_on_segments(tmp_path):
    """Across the cases, both kinds of removal happen (so the checks above
    are not vacuous), and the triangle count drops on the realistic input."""
    removed = on_segments = 0
    for k, (name, switches, _) in enumerate(CASES):
        _, runs = run_pair(name, switches, tmp_path / str(k))
        removed += runs["on"][1]["removed_points"]
        on_segments += runs["on"][1]["removed_on_segments"]
        if name.startswith("realistic/"):
            assert runs["on"][1]["triangles"] < runs["off"][1]["triangles"], name
    assert removed - on_segments > 0 and on_segments > 0, (removed, on_segments)


def test_attributes_of_kept_vertices_are_unchanged(tmp_path):
    """Vertex attributes are interpolated as points are made; dropping
    vertices must keep each survivor's row, attributes included."""
    rows = ["8 2 1 0",
            "1 0 0 0", "2 6 0 6", "3 6 4 14", "4 0 4 8",
            "5 2 1.5 5", "6 4 1.5 7", "7 4 2.5 9", "8 2 2.5 7",
            "8 0", "1 1 2", "2 2 3", "3 3 4", "4 4 1", "5 5 6", "6 6 7", "7 7 8", "8 8 5",
            "1", "1 3 2"]
    for mode in ("on", "off"):
        (tmp_path / mode).mkdir()
        (tmp_path / mode / "att.poly").write_text("\n".join(rows) + "\n")
    stats = {}
    for mode in ("on", "off"):
        proc = run_gdr(["-Qpq30a0.3", f"--coarsen={mode}", "--stats=s.json", "att.poly"],
                       tmp_path / mode)
        assert proc.returncode == 0, describe(proc)
        stats[mode] = json.loads((tmp_path / mode / "s.json").read_text())
        meshcheck(tmp_path / mode / "att.1", "--poly", "att.poly", "--min-angle", "30",
                  "--max-area", "0.3", cwd=tmp_path / mode)
    kept = set(node_rows(tmp_path / "on" / "att.1.node"))
    plain = set(node_rows(tmp_path / "off" / "att.1.node"))
    assert kept <= plain and stats["on"]["removed_points"] == len(plain) - len(kept)


def test_coarsen_values(tmp_path):
    shutil.copy(EX / "gear.poly", tmp_path)
    proc = run_gdr(["-pq30", "--coarsen=maybe", "gear.poly"], tmp_path)
    assert proc.returncode == 1 and "--coarsen takes on or off" in proc.stderr, describe(proc)
    assert not (tmp_path / "gear.1.ele").exists()
