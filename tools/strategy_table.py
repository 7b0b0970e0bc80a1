#!/usr/bin/env python3
"""Compare placement strategies by triangle count (the paper's Table 7.1).

    python3 tools/strategy_table.py [--gdr ./gdr] [--strategies c,o,g]
                                    [--angles 5,10,15,20,25,30] [--compact]
                                    [--jobs N] [FILE.poly|FILE.node ...]

Meshes each input (default: examples/brain.poly first, then every
examples/*.poly, examples/mri/*.poly, examples/pslg/*.poly and
examples/*.node) with `gdr -pq<angle> -M<s>` (a .node point set without
-p: `gdr -q<angle> -M<s>`, its convex hull is the boundary) and prints
one markdown table per input: a row per strategy, a column per angle
bound, each cell the number of triangles; a last row gives -Mg's change
against -Mo in percent; the last line counts the cells where -Mg does not
beat -Mo, and of those the ones where it needs more triangles.  A run that
stopped before meeting the bound (exit 8) is marked with '*'.  --compact
prints one table instead, a row per input (named by its path), each cell
"-Mo / -Mg (change)".  Everything is deterministic: the same gdr gives the
same table, whatever --jobs (runs in parallel, default: the CPUs).
Standard library only.
"""

import argparse
import concurrent.futures
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
NAMES = {"c": "Circumcentre (-Mc)", "o": "Off-centre (-Mo)", "r": "Random (-Mr)",
         "g": "Optimisation-based (-Mg)"}


def triangles(gdr, poly, angle, strategy, extra=()):
    """(triangle count, exit status) of one run; the mesh goes nowhere."""
    with tempfile.TemporaryDirectory() as tmp:
        src = Path(tmp) / poly.name
        src.write_bytes(poly.read_bytes())
        stats = Path(tmp) / "stats.json"
        p = "p" if poly.suffix == ".poly" else ""
        cmd = [gdr, f"-{p}Qq{angle:g}M{strategy}", "-NEP", f"--stats={stats}", *extra, str(src)]
        run = subprocess.run(cmd, capture_output=True, text=True)
        if run.returncode not in (0, 8):
            raise SystemExit(f"{' '.join(cmd)}: exit {run.returncode}: {run.stderr.strip()}")
        return json.loads(stats.read_text())["triangles"], run.returncode


def all_counts(pool, gdr, poly, angles, strategies):
    """{strategy: [(count, status) per angle]}, the runs spread over pool."""
    runs = {s: [pool.submit(triangles, gdr, poly, a, s) for a in angles] for s in strategies}
    return {s: [f.result() for f in fs] for s, fs in runs.items()}


def table(pool, gdr, poly, angles, strategies):
    counts = all_counts(pool, gdr, poly, angles, strategies)
    rel = poly.relative_to(REPO) if poly.is_relative_to(REPO) else poly
    lines = [f"**{rel}**", "",
             "| Strategy | " + " | ".join(f"{a:g}°" for a in angles) + " |",
             "|---|" + "---:|" * len(angles)]
    for s in strategies:
        cells = [f"{n}{'*' if rc == 8 else ''}" for n, rc in counts[s]]
        lines.append(f"| {NAMES.get(s, '-M' + s)} | " + " | ".join(cells) + " |")
    if "o" in counts and "g" in counts:
        cells = [f"{100.0 * (g[0] - o[0]) / o[0]:+.1f}%" for o, g in zip(counts["o"], counts["g"])]
        lines.append("| -Mg vs -Mo | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n", counts


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--gdr", default=os.environ.get("GDR", str(REPO / "gdr")))
    ap.add_argument("--strategies", default="c,o,g")
    ap.add_argument("--angles", default="5,10,15,20,25,30")
    ap.add_argument("--compact", action="store_true",
                    help="one table: -Mo / -Mg triangle counts per input and angle")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1,
                    help="gdr runs at a time (default: the CPUs)")
    ap.add_argument("inputs", nargs="*", type=Path)
    a = ap.parse_args()
    angles = [float(x) for x in a.angles.split(",")]
    strategies = a.strategies.split(",")
    inputs = a.inputs or ([REPO / "examples" / "brain.poly"] +
                          sorted(p for p in (REPO / "examples").glob("*.poly")
                                 if p.name != "brain.poly") +
                          sorted((REPO / "examples" / "mri").glob("*.poly")) +
                          sorted((REPO / "examples" / "pslg").glob("*.poly")) +
                          sorted((REPO / "examples").glob("*.node")))
    worse = lost = 0
    if a.compact:
        strategies = ["o", "g"]
        print("| Input | " + " | ".join(f"{x:g}°" for x in angles) + " |")
        print("|---|" + "---:|" * len(angles))
    pool = concurrent.futures.ThreadPoolExecutor(max(1, a.jobs))
    for poly in inputs:
        if a.compact:
            counts = all_counts(pool, a.gdr, poly.resolve(), angles, strategies)
            cells = [f"{o[0]} / {g[0]} ({100.0 * (g[0] - o[0]) / o[0]:+.1f}%)"
                     for o, g in zip(counts["o"], counts["g"])]
            res = poly.resolve()
            name = res.relative_to(REPO) if res.is_relative_to(REPO) else poly
            print(f"| {name} | " + " | ".join(cells) + " |")
        else:
            text, counts = table(pool, a.gdr, poly.resolve(), angles, strategies)
            print(text)
        if "o" in counts and "g" in counts:
            worse += sum(g[0] >= o[0] for o, g in zip(counts["o"], counts["g"]))
            lost += sum(g[0] > o[0] for o, g in zip(counts["o"], counts["g"]))
    pool.shutdown()
    if a.compact:
        print()
    if "o" in strategies and "g" in strategies:
        print(f"Cells where -Mg does not beat -Mo: {worse} (of which -Mg needs more: {lost})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
