"""Property tests of the extended selection region E(t) (the manual's
SELECTION REGIONS section).

Within the proof (angle bounds up to 20.7 degrees, input angles of at least
60 degrees), refinement with points anywhere in E(t) must terminate with the
bound met everywhere and keep the grading the paper proves.  -Mr places
every Type-A point uniformly at random in E(t) (by rejection sampling), so
meshing each such example with several seeds samples the region; the core
itself asserts that every Type-A point it inserts lies in its region.

For each mesh: exit status 0, nothing stopped early, tools/meshcheck valid
against the PSLG with --min-angle at the bound, Type-A points outside the
paper's circle really used (so E(t) was exercised), and the measured grading
D = lfs(v) / R(v) at every vertex (lfs of the input computed exactly by
tools/size_table.py, R the distance to the nearest other vertex of the final
mesh, which is at most the insertion radius, so D is overestimated) far
below the paper's constant D_A for the run's parameters.
"""

import json
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from conftest import REPO, meshcheck, run_gdr

sys.path.insert(0, str(REPO / "tools"))
import size_table  # noqa: E402  (the corpus instrument: exact lfs)

BOUNDS = (10, 15, 20, 20.7)
SEEDS = (1, 2, 3)


def smallest_input_angle(verts, segs):
    """The smallest angle (degrees) between two segments at a common vertex."""
    around = {}
    for a, b in segs:
        if a == b:
            continue
        for u, v in ((a, b), (b, a)):
            d = verts[v] - verts[u]
            around.setdefault(int(u), []).append(math.atan2(d[1], d[0]))
    best = 360.0
    for angs in around.values():
        if len(angs) < 2:
            continue
        angs.sort()
        gaps = [angs[i + 1] - angs[i] for i in range(len(angs) - 1)]
        gaps.append(2 * math.pi - (angs[-1] - angs[0]))
        best = min(best, math.degrees(min(gaps)))
    return best


def examples_without_small_angles():
    out = []
    for path in sorted(list((REPO / "examples").glob("*.poly")) +
                       list((REPO / "examples" / "pslg").glob("*.poly"))):
        verts, segs, _, _ = size_table.read_input(path)
        if len(segs) and smallest_input_angle(verts, segs) >= 60:
            out.append(path)
    return out


EXAMPLES = examples_without_small_angles()


def paper_d_a(rho, d2, d1):
    """The paper's D_A (Theorem 6.4) for rho-bar, delta2, delta1."""
    r2 = math.sqrt(2)
    return max((2 - d2) * rho / (rho * d2 - 1),
               ((2 - d2) * rho * d1 + 2 - d1) / (rho * d1 * d2 - r2),
               ((2 - d2) * rho + 1) / (rho * d2 - r2))


def test_there_are_examples_to_test():
    # gear (90-degree teeth), lake, star, square_hole, ...: the set is not empty
    assert len(EXAMPLES) >= 4, EXAMPLES


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_random_points_of_the_extended_region_keep_the_guarantees(tmp_path, path):
    verts, segs, _, _ = size_table.read_input(path)
    features = size_table.Features(verts, segs)
    src = tmp_path / path.name
    src.write_bytes(path.read_bytes())
    if path.with_suffix(".node").exists():
        (tmp_path / path.with_suffix(".node").name).write_bytes(
            path.with_suffix(".node").read_bytes())
    extended = 0
    worst = []
    for bound in BOUNDS:
        for seed in SEEDS:
            proc = run_gdr([f"-Qpq{bound}Mr{seed}", "--stats=stats.json", src.name], tmp_path)
            assert proc.returncode == 0, (bound, seed, proc.stderr)
            stats = json.loads((tmp_path / "stats.json").read_text())
            assert stats["theory"] and stats["region"] == "extended"
            assert stats["stopped"] == 0
            base = tmp_path / (src.stem + ".1")
            meshcheck(base, "--poly", src, "--min-angle", bound, "-q")
            extended += stats["extended_points"]
            pts, tris = size_table.read_mesh(base)
            d = size_table.grading(features, pts, tris)
            rho = 1 / (2 * math.sin(math.radians(bound)))
            limit = paper_d_a(rho, stats["delta2"], stats["delta1"])
            worst.append((d, limit, bound, seed))
            # far below the paper's worst case: D_A is 15 at 10 degrees and
            # over 100 at 20; the measured D is a few units
            assert d <= limit / 4, (path.name, bound, seed, d, limit)
    # the runs did use points that only E(t) allows (inputs that need no
    # Steiner point at all are exempt)
    if any(w[0] is not None for w in worst):
        proc = run_gdr(["-Qpq20Mr1", "--stats=stats.json", src.name], tmp_path)
        steiner = json.loads((tmp_path / "stats.json").read_text())["type_a"]
        if steiner > 5:
            assert extended > 0, (path.name, worst)


def test_the_paper_circle_allows_no_extended_points(tmp_path):
    src = tmp_path / "gear.poly"
    src.write_bytes((REPO / "examples" / "gear.poly").read_bytes())
    for strategy in ("o", "r3", "g"):
        proc = run_gdr([f"-Qpq20M{strategy}", "--region=circle", "--stats=stats.json",
                        src.name], tmp_path)
        assert proc.returncode == 0, proc.stderr
        stats = json.loads((tmp_path / "stats.json").read_text())
        assert stats["region"] == "circle" and stats["extended_points"] == 0
        assert stats["type_a"] > 0
        meshcheck(tmp_path / "gear.1", "--poly", src, "--min-angle", 20, "-q")
        circle = stats["type_a"]
        proc = run_gdr([f"-Qpq20M{strategy}", "--stats=stats.json", src.name], tmp_path)
        stats = json.loads((tmp_path / "stats.json").read_text())
        assert stats["region"] == "extended" and stats["extended_points"] > 0, strategy
        meshcheck(tmp_path / "gear.1", "--poly", src, "--min-angle", 20, "-q")
        assert circle > 0


def test_the_off_centre_is_inserted_unconfined_within_the_proof(tmp_path):
    """-Mo's off-centres are points of E(t) at 20 degrees: none is moved
    (no fallback), and many lie outside the paper's circle (61 of 176 Type-A
    points on the brain; the others are circumcentres of triangles whose
    off-centre would lie beyond the circumcentre, or of triangles bad only by
    their area)."""
    src = tmp_path / "brain.poly"
    src.write_bytes((REPO / "examples" / "brain.poly").read_bytes())
    proc = run_gdr(["-Qpq20", "--stats=stats.json", src.name], tmp_path)
    assert proc.returncode == 0, proc.stderr
    stats = json.loads((tmp_path / "stats.json").read_text())
    assert stats["fallbacks"] == 0
    assert stats["extended_points"] > stats["type_a"] / 4, stats
    meshcheck(tmp_path / "brain.1", "--poly", src, "--min-angle", 20, "-q")


def test_bad_region_value_is_a_usage_error(tmp_path):
    src = tmp_path / "gear.poly"
    src.write_bytes((REPO / "examples" / "gear.poly").read_bytes())
    proc = run_gdr(["-Qpq20", "--region=disk", src.name], tmp_path)
    assert proc.returncode == 1
    assert "--region takes 'extended' or 'circle', not 'disk'" in proc.stderr
    assert not (tmp_path / "gear.1.ele").exists()


def region_probe(tmp_path):
    """The region_probe plug-in: from $GDR_PLUGINS (make check), else built."""
    given = os.environ.get("GDR_PLUGINS")
    if given and (Path(given) / "region_probe.so").exists():
        return Path(given).resolve() / "region_probe.so"
    cc = os.environ.get("CC") or shutil.which("cc") or shutil.which("gcc")
    so = tmp_path / "region_probe.so"
    proc = subprocess.run([cc, "-std=c11", "-Wall", "-Wextra", "-Werror", "-shared", "-fPIC",
                           f"-I{REPO / 'include'}", str(REPO / "tests/plugins/region_probe.c"),
                           "-o", str(so)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    return so


def test_plugins_see_the_region(tmp_path):
    """tests/plugins/region_probe.c asks gdr_view_in_region() about the
    circumcentre, the paper's circle, points beyond region_reach and a grid
    over the reach disk, and proposes the region's point farthest from the
    circumcentre: the core accepts every proposal (no fallback), and they go
    outside the paper's circle."""
    src = tmp_path / "brain.poly"
    src.write_bytes((REPO / "examples" / "brain.poly").read_bytes())
    plugin = region_probe(tmp_path)
    proc = run_gdr([f"-Qpq20M@{plugin}", "--stats=stats.json", src.name], tmp_path)
    assert proc.returncode == 0, proc.stderr
    stats = json.loads((tmp_path / "stats.json").read_text())
    assert stats["fallbacks"] == 0, stats
    assert stats["extended_points"] > 0, stats
    meshcheck(tmp_path / "brain.1", "--poly", src, "--min-angle", 20, "-q")
