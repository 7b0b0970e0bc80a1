"""Warnings come one line per kind (issue 15): an input with hundreds of
small input angles, crossings, duplicate vertices and duplicate segments
prints at most one line per kind by default and with -Q, and -V lists every
instance; the counts in the summaries equal the instances -V lists and what
the input was built to contain.  Every mesh is validated by the checker."""

import re

from conftest import describe, meshcheck, run_gdr

TEETH = 150          # a comb: each tooth's tip and each valley is an angle < 60 degrees
ROWS, COLUMNS = 9, 20  # interior segments crossing in ROWS * COLUMNS points
DUP_VERTICES = 100
DUP_SEGMENTS = 50


def comb_poly():
    pts, segs = [], []
    # the comb's outline, counter-clockwise: bottom edge, then the teeth
    outline = [(TEETH, -10.0), (0.0, -10.0), (0.0, 0.0)]
    for i in range(TEETH):
        outline += [(i + 0.5, 3.0), (i + 1.0, 0.0)]
    pts += outline
    n = len(outline)
    segs += [(k, (k + 1) % n) for k in range(n)]
    # a grid of dangling segments inside the body: every pair crosses once
    for r in range(1, ROWS + 1):
        pts += [(0.25, -r - 0.0), (TEETH - 0.25, -r - 0.0)]
        segs.append((len(pts) - 2, len(pts) - 1))
    for c in range(COLUMNS):
        x = 0.3 + c * (TEETH - 0.6) / (COLUMNS - 1)
        pts += [(x, -9.5), (x, -0.5)]
        segs.append((len(pts) - 2, len(pts) - 1))
    # copies of outline vertices (no segment uses them) and repeated segments
    pts += [pts[3 + 2 * k] for k in range(DUP_VERTICES)]
    segs += segs[:DUP_SEGMENTS]
    lines = [f"{len(pts)} 2 0 0"]
    lines += [f"{k + 1} {x!r} {y!r}" for k, (x, y) in enumerate(pts)]
    lines.append(f"{len(segs)} 0")
    lines += [f"{k + 1} {a + 1} {b + 1}" for k, (a, b) in enumerate(segs)]
    lines.append("0")
    return "\n".join(lines) + "\n"


def warnings(proc):
    return [ln for ln in proc.stderr.splitlines() if ln.startswith("gdr: warning:")]


def test_one_line_per_kind_and_v_lists_each(tmp_path):
    (tmp_path / "comb.poly").write_text(comb_poly())
    runs = {}
    for sw in ("-pq20", "-pq20Q", "-pq20V"):
        proc = run_gdr([sw, "comb.poly"], tmp_path, timeout=120)
        assert proc.returncode == 0, describe(proc)
        meshcheck(tmp_path / "comb.1", "--poly", tmp_path / "comb.poly", "--min-angle", 20)
        runs[sw] = proc
    kinds = {"input angles are below 60 degrees": "an input angle of",
             "segment crossings got a vertex each": "cross; a vertex was inserted",
             "input vertices duplicate others": "duplicates vertex",
             "segments duplicate others": "duplicates segment"}
    for sw in ("-pq20", "-pq20Q"):
        said = warnings(runs[sw])
        assert len(runs[sw].stderr.splitlines()) <= 6, describe(runs[sw])
        counts = {}
        for summary in kinds:
            lines = [ln for ln in said if summary in ln]
            assert len(lines) == 1, describe(runs[sw])
            counts[summary] = int(re.match(r"gdr: warning: (\d+) ", lines[0]).group(1))
        assert len(said) == len(kinds), describe(runs[sw])
    listed = warnings(runs["-pq20V"])
    for summary, instance in kinds.items():
        assert sum(instance in ln for ln in listed) == counts[summary], summary
    assert counts["segment crossings got a vertex each"] == ROWS * COLUMNS
    assert counts["input vertices duplicate others"] == DUP_VERTICES
    assert counts["segments duplicate others"] == DUP_SEGMENTS
    assert counts["input angles are below 60 degrees"] >= TEETH
    assert not any(ln.startswith("gdr: warning:") and "(-V lists each)" in ln for ln in listed)


def test_q_keeps_the_summaries_and_drops_the_notes(tmp_path):
    """Above the proof (-q30) the default run adds a note to the same
    one-line summaries; -Q prints those summaries and nothing else."""
    (tmp_path / "comb.poly").write_text(comb_poly())
    said = {}
    for sw in ("-pq30", "-pq30Q"):
        proc = run_gdr([sw, "comb.poly"], tmp_path, timeout=120)
        assert proc.returncode == 0, describe(proc)
        meshcheck(tmp_path / "comb.1", "--poly", tmp_path / "comb.poly", "--min-angle", 30)
        said[sw] = proc.stderr.splitlines()
    notes = [ln for ln in said["-pq30"] if ln.startswith("gdr: note:")]
    assert len(notes) == 1 and "proof" in notes[0], said["-pq30"]
    assert [ln for ln in said["-pq30"] if ln not in notes] == said["-pq30Q"]
    assert len(said["-pq30Q"]) == 4, said["-pq30Q"]
    assert all(ln.startswith("gdr: warning:") for ln in said["-pq30Q"]), said["-pq30Q"]
