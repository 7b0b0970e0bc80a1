#!/usr/bin/env python3
"""bench.py - the benchmark suite: gdr against Triangle, same inputs, same run.

    make bench                           (builds the driver, then runs this)
    make bench BENCH_ARGS="--quick"      (about 2 minutes instead of about 12)
    tools/bench.py --driver build/cc/bench_driver --gdr ./gdr [options]

The suite (issues 7 and 14).  Every size list may be "none" to skip that part.

  0 realistic  (issue 14, first) generated families, scalable, from fixed
               seeds: a fractal coast around an archipelago of island holes
               ("shoreline"), a fractal coast alone, nested contour lines
               round 16 hills with a region seed between every two
               (-pA), a clustered point cloud, -r of Triangle's -pq20 mesh of
               a shoreline, area-bounded shorelines at ~10^6 and ~10^7
               triangles, and the unit square as one row among them
               (REALISTIC; --realistic all|quick|none|row numbers).  Time
               and peak bytes per triangle of both; the geometric means over
               the families (unit square apart) lead the summary.
    sweeps     (issue 14) time per input vertex of every phase (read,
               Delaunay, segment recovery, carving, refinement, export,
               write: the driver's "phases") over sizes: the star polygon
               and the shoreline at --sweep-sizes (1e4,1e5,1e6), the unit
               square with k x k square holes and with k x k region seeds at
               --hole-sizes holes (1e2..1e5); the slope is the time per
               vertex at the largest size over that at the smallest.

  1 delaunay   N uniform random points in the unit square (numpy, fixed
               seed), switches "Q": the Delaunay triangulation, no output.
                                       (--sizes; 1e5,1e6,4e6; quick 1e5,1e6)
    polygon    (not in the issue; kept) CDT of a random star-shaped polygon
               of N vertices, "pQ".    (--polygon-sizes; 1e5)
  2 refine     quality mesh of the unit square, "pq30a<A>Q", A = 1.58 / N so
               that Triangle makes about N triangles; without output and with
               ASCII .node/.ele written.  (--refine-sizes; 1e5,1e6,4e6,1e7;
               quick 1e5,1e6)
    huge       gdr alone, the square with at least 5*10^7 triangles (A = 1/N;
               gdr makes 2^26 = 67,108,864): that it completes, its time and
               peak memory (--huge; 5e7; off with --quick or when
               --refine-sizes is given, unless --huge is given too).
  3 examples   examples/brain.poly (a brain-like outline) and the other
               examples (examples/*.poly, *.node, examples/pslg/*.poly,
               examples/mri/*.poly,
               /work/shared/inputs/*.poly when present, Triangle's sample
               inputs from the installed `triangle` package; identical files
               once), "[p]q<theta>Q" at theta in --angles (20,25,30,33), for
               Triangle and for every placement strategy `gdr -h` lists
               (-Mz needs a zone and is skipped): time, triangles, smallest
               angle reached, exit status.  (--examples all|repo|none|FILES)
  4 memory     peak resident memory per output triangle, for both, from the
               refine runs (below).

What is measured.  Every measurement runs in its own child process; the
programs alternate (the one that goes first alternates too), --reps times
each (3), and the tables show medians.

  lib      wall time (CLOCK_MONOTONIC / time.perf_counter) and CPU time of
           the one call that triangulates: gdr_triangulate() in
           tools/bench_driver.c (options from gdr_options_parse(switches))
           against triangle.triangulate(dict, switches) (the PyPI wrapper of
           Triangle 1.6, including its copying of numpy arrays in and out).
           Reading the input and starting the process are not timed.
  output   (item 2, "with output") two honest measures, both printed:
    cli      the whole command line, process start to exit: `gdr
             -pq30a<A>Q square.poly` against Triangle's own program
             `triangle -pq30a<A>Q square.poly`; both read the .poly and write
             .node, .ele and .poly (ASCII, %.17g).  Wall time and the
             child's ru_maxrss (getrusage), taken by the driver's -x, which
             forks from a 2 MB process.  Only where a `triangle` program
             exists (--triangle-bin; /usr/bin/triangle on the development
             machine, not in CI).  This is the measure the target uses.
    lib+w    the lib time plus writing the same two files with gdr's C
             writers: for gdr in the same child (driver -w); for Triangle,
             its mesh is dumped (untimed) and the driver's -t times gdr's
             writers on it.  Triangle is charged gdr's fast writer, not its
             own slower printf-based one: this favours Triangle, so a gdr
             ratio that passes here passes a fortiori.  Used for the target
             when there is no `triangle` program.
  memory   lib: the growth of the child's peak RSS (VmHWM of /proc/self/
           status) during the call, per output triangle (ru_maxrss would
           start at the forking parent's RSS); cli: the whole process's
           ru_maxrss per output triangle.  The target uses cli where it
           exists, lib otherwise, at 4*10^6.

Targets (ratios gdr / Triangle of medians in the same run) are checked at
the end, each PASS or MISS.  Issue 14: the realistic geometric mean <= 1;
CDT of polygons and hole grids at >= 10^5 vertices <= 0.5; -pq20/-pq30 on
shorelines, coasts and contours <= 0.7; point clouds and -r <= 0.7;
area-bounded 10^6-10^7 triangles <= 0.55; every sweep's worst phase slope
<= 1.5; peak memory per triangle <= 0.8 in every family.  Issue 7: refine 4*10^6 with output <= 0.7, without output
<= 0.8; Delaunay 10^6 <= 0.8; memory <= 0.5 of Triangle's bytes per
triangle; gdr's time per triangle at 10^7 within 1.3x of that at 10^5;
5*10^7 triangles complete within 24 GiB.

Writes bench/results.json and bench/results.csv (bench/ is not committed;
--out names the .json, the .csv goes beside it).  Findings and measured
results are in tools/BENCHMARKS.md.
"""

import argparse
import csv
import hashlib
import json
import math
import os
import platform
import re
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SEED = 20240601
REPO = Path(__file__).resolve().parent.parent
# Triangle 1.6 makes about 1.58 / A triangles from the unit square with
# -pq30a<A> (measured once: 158234 at A = 1e-5, 1584879 at 1e-6, 3995151 at
# 3.96e-7).
AREA_CONSTANT = 1.58
POLYGON_MIN_RADIUS = 0.25
GIB = 1024 ** 3


# -- children ------------------------------------------------------------------

def peak_rss_kb():
    """This process's own peak RSS in kB (see "memory" above)."""
    try:
        with open("/proc/self/status") as f:
            for text in f:
                if text.startswith("VmHWM:"):
                    return int(text.split()[1]), "VmHWM"
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, "ru_maxrss"


def load_input(path):
    """An input as triangle.triangulate takes it."""
    import numpy as np
    import triangle
    if path.endswith(".npz"):
        with np.load(path) as z:
            return {k: z[k] for k in z.files}
    if path.endswith(".bin"):
        return {"vertices": np.fromfile(path, dtype=np.float64).reshape(-1, 2)}
    p = Path(path)
    return triangle.load(str(p.parent), p.name[:-len(p.suffix)])


def smallest_angle(vertices, triangles):
    """The smallest angle of a mesh, in degrees (numpy; never timed)."""
    import numpy as np
    if len(triangles) == 0:
        return None
    p = vertices[triangles]                        # T x 3 x 2
    worst = 180.0
    for i in range(3):
        u = p[:, (i + 1) % 3] - p[:, i]
        v = p[:, (i + 2) % 3] - p[:, i]
        cross = np.abs(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0])
        dot = u[:, 0] * v[:, 0] + u[:, 1] * v[:, 1]
        worst = min(worst, float(np.degrees(np.arctan2(cross, dot)).min()))
    return worst


def child_triangle(path, switch_list, dump="", angles="0"):
    """Run in a child process: time Triangle's library call on one input,
    once per switch string (comma-separated); one JSON line each, flushed,
    so a run killed by its CPU limit keeps the ones before.  With `dump`,
    the (last) mesh is written as raw arrays for the driver's -t."""
    import numpy as np
    import triangle
    data = load_input(path)
    triangle.triangulate({"vertices": data["vertices"][:3]}, "Q")   # load its code
    for switches in switch_list.split(","):
        baseline, source = peak_rss_kb()
        c0, t0 = time.process_time(), time.perf_counter()
        result = triangle.triangulate(data, switches)
        seconds, cpu = time.perf_counter() - t0, time.process_time() - c0
        after, _ = peak_rss_kb()
        if "triangles" not in result:       # e.g. every triangle carved away
            print(json.dumps({"switches": switches, "status": "empty mesh"}), flush=True)
            continue
        report = {"switches": switches, "seconds": seconds, "cpu_seconds": cpu,
                  "triangles": int(len(result["triangles"])),
                  "points": int(len(data["vertices"])),
                  "output_points": int(len(result["vertices"])),
                  "baseline_maxrss_kb": baseline, "after_maxrss_kb": after,
                  "end_maxrss_kb": after, "peak_source": source, "status": 0}
        if angles == "1":
            report["min_angle"] = smallest_angle(result["vertices"], result["triangles"])
        if dump:
            np.ascontiguousarray(result["vertices"], dtype=np.float64).tofile(dump + ".f64")
            np.ascontiguousarray(result["triangles"], dtype=np.int32).tofile(dump + ".i32")
            markers = result.get("vertex_markers")
            if markers is None:
                markers = np.zeros(len(result["vertices"]), dtype=np.int32)
            np.ascontiguousarray(markers, dtype=np.int32).reshape(-1).tofile(dump + ".m32")
        del result
        print(json.dumps(report), flush=True)


def write_pslg(stem, vertices, segments, holes=None, regions=None):
    """<stem>.poly (Triangle's format, 1-based, %.17g so it reads back to the
    same doubles) and <stem>.npz (the same, as triangle.triangulate takes it),
    every vertex and segment with boundary marker 1; holes (H x 2) and
    regions (R x 4: x, y, attribute, maximum area) when given."""
    import numpy as np
    n = len(vertices)
    holes = np.zeros((0, 2)) if holes is None else np.asarray(holes, dtype=np.float64)
    regions = np.zeros((0, 4)) if regions is None else np.asarray(regions, dtype=np.float64)
    lines = [f"{n} 2 0 1"]
    lines += [f"{i + 1} {x!r} {y!r} 1" for i, (x, y) in enumerate(vertices.tolist())]
    lines.append(f"{len(segments)} 1")
    lines += [f"{i + 1} {a + 1} {b + 1} 1" for i, (a, b) in enumerate(segments.tolist())]
    lines.append(f"{len(holes)}")
    lines += [f"{i + 1} {x!r} {y!r}" for i, (x, y) in enumerate(holes.tolist())]
    if len(regions):
        lines.append(f"{len(regions)}")
        lines += [f"{i + 1} {x!r} {y!r} {a!r} {s!r}"
                  for i, (x, y, a, s) in enumerate(regions.tolist())]
    Path(stem + ".poly").write_text("\n".join(lines) + "\n")
    arrays = dict(vertices=vertices, segments=segments.astype(np.int32),
                  vertex_markers=np.ones((n, 1), dtype=np.int32),
                  segment_markers=np.ones((len(segments), 1), dtype=np.int32))
    if len(holes):
        arrays["holes"] = holes
    if len(regions):
        arrays["regions"] = regions
    np.savez(stem + ".npz", **arrays)


# -- generated inputs (issue 14): scalable, realistic families ----------------------
#
# Every family is made from a fixed seed and a size n (about the number of
# input vertices), so that a sweep over n meshes the same kind of input.
# All are simple by construction: a polygon whose vertices have strictly
# increasing angles around a centre and positive radii is star-shaped, hence
# simple; islands and hills sit in disjoint discs; nested contours share
# their angles, so contour j's chord in each angular wedge lies inside
# contour j+1's.

def fractal_radius(rng, n, beta=1.8, lo=0.55, hi=1.0):
    """n radii of a closed fractal curve: a random spectrum with amplitude
    k^-beta/2 (fractional Brownian motion on the circle), rescaled to
    [lo, hi]."""
    import numpy as np
    k = np.arange(n // 2 + 1, dtype=np.float64)
    amp = np.zeros_like(k)
    amp[1:] = k[1:] ** (-beta / 2)
    spec = amp * np.exp(2j * np.pi * rng.random(len(k)))
    r = np.fft.irfft(spec, n)
    r = (r - r.min()) / max(r.max() - r.min(), 1e-300)
    return lo + (hi - lo) * r


def ring(cx, cy, radii, angles):
    import numpy as np
    return np.column_stack((cx + radii * np.cos(angles), cy + radii * np.sin(angles)))


def loop_segments(first, count):
    import numpy as np
    i = np.arange(count)
    return np.column_stack((first + i, first + (i + 1) % count))


def jittered_angles(rng, n):
    import numpy as np
    return 2.0 * np.pi * (np.arange(n) + 0.8 * rng.random(n)) / n


def gen_fractal(n):
    """A fractal coast: one star-shaped polygon of n vertices."""
    import numpy as np
    rng = np.random.default_rng(SEED + 2)
    v = ring(0.0, 0.0, fractal_radius(rng, n), jittered_angles(rng, n))
    return v, loop_segments(0, n), None, None


def gen_shoreline(n):
    """A coast (a third of the vertices) around an archipelago of small
    fractal islands, 6 to 14 vertices each, every one a hole."""
    import numpy as np
    rng = np.random.default_rng(SEED + 3)
    ncoast = max(64, n // 3)
    parts = [ring(0.0, 0.0, fractal_radius(rng, ncoast), jittered_angles(rng, ncoast))]
    segs = [loop_segments(0, ncoast)]
    nislands = max(1, (n - ncoast) // 10)
    # islands in the cells of a grid inside the disc of radius 0.5 (the
    # coast stays above 0.55), each within its cell's inscribed circle
    side = int(np.ceil(np.sqrt(nislands * 4 / np.pi))) + 1
    cell = 1.0 / side
    centres = [(-0.5 + (i + 0.5) * cell, -0.5 + (j + 0.5) * cell)
               for i in range(side) for j in range(side)]
    centres = [c for c in centres if np.hypot(*c) + cell < 0.5]
    rng.shuffle(centres)
    centres = centres[:nislands]
    holes, first = [], ncoast
    for cx, cy in centres:
        k = int(rng.integers(6, 15))
        size = cell * rng.uniform(0.15, 0.45)
        cx += rng.uniform(-1, 1) * (0.45 * cell - size)
        cy += rng.uniform(-1, 1) * (0.45 * cell - size)
        parts.append(ring(cx, cy, size * fractal_radius(rng, k, lo=0.4), jittered_angles(rng, k)))
        segs.append(loop_segments(first, k))
        holes.append((cx, cy))
        first += k
    return np.vstack(parts), np.vstack(segs), np.array(holes), None


def gen_contours(n):
    """Contour lines: 16 hills in disjoint discs, each with nested closed
    contours (fractal, sharing one set of angles per hill), inside a square;
    one region seed between every two contours (attribute = level)."""
    import numpy as np
    rng = np.random.default_rng(SEED + 4)
    hills, per_hill = 16, max(32, n // 16)
    levels = max(2, int(round(np.sqrt(per_hill) / 4)))
    m = max(8, per_hill // levels)
    parts = [np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])]
    segs, regions, first = [loop_segments(0, 4)], [(-0.99, -0.99, 0.0, -1.0)], 4
    for h in range(hills):
        cx, cy = -0.75 + 0.5 * (h % 4), -0.75 + 0.5 * (h // 4)
        angles = jittered_angles(rng, m)
        shape = fractal_radius(rng, m, beta=2.2, lo=0.6, hi=1.0)
        step = 0.24 / levels
        prev = None
        for j in range(levels):
            wobble = fractal_radius(rng, m, beta=2.0, lo=-0.3, hi=0.3)
            r = step * (j + 1 + wobble) * shape
            parts.append(ring(cx, cy, r, angles))
            segs.append(loop_segments(first, m))
            first += m
            # the seed between contour j-1 (or the top) and contour j, on
            # the ray of angle 0, where both have a vertex
            inner = 0.0 if prev is None else prev[0]
            regions.append((cx + 0.5 * (inner + r[0]) * np.cos(angles[0]),
                            cy + 0.5 * (inner + r[0]) * np.sin(angles[0]),
                            float(levels - j), -1.0))
            prev = r
    return np.vstack(parts), np.vstack(segs), None, np.array(regions)


def gen_holes(k, seeds):
    """The unit square with k x k small square holes (seeds "holes") or
    inclusions with a region seed each (seeds "regions")."""
    import numpy as np
    parts = [np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])]
    c = (np.arange(k) + 0.5) / k
    cx, cy = [a.reshape(-1) for a in np.meshgrid(c, c)]
    h = 0.25 / k
    sq = np.stack([np.column_stack((cx - h, cy - h)), np.column_stack((cx + h, cy - h)),
                   np.column_stack((cx + h, cy + h)), np.column_stack((cx - h, cy + h))],
                  axis=1).reshape(-1, 2)
    parts.append(sq)
    segs = [loop_segments(0, 4)]
    base = 4 + 4 * np.arange(k * k)
    quad = np.stack([base, base + 1, base + 1, base + 2, base + 2, base + 3, base + 3, base],
                    axis=1).reshape(-1, 2)
    segs.append(quad)
    centres = np.column_stack((cx, cy))
    if seeds == "holes":
        return np.vstack(parts), np.vstack(segs), centres, None
    regions = np.column_stack((centres, np.arange(1, k * k + 1, dtype=np.float64),
                               -np.ones(k * k)))
    regions = np.vstack([[[0.5 / k, 0.02 / k, 0.0, -1.0]], regions])
    return np.vstack(parts), np.vstack(segs), None, regions


def gen_cloud(n):
    """A clustered point cloud in the unit square: half uniform, half in
    200 Gaussian clusters of varied width."""
    import numpy as np
    rng = np.random.default_rng(SEED + 5)
    nu = n // 2
    centres = rng.random((200, 2))
    widths = 10 ** rng.uniform(-3, -1.3, 200)
    pick = rng.integers(0, 200, n - nu)
    clus = centres[pick] + rng.normal(size=(n - nu, 2)) * widths[pick, None]
    clus = clus[(clus > 0.0).all(axis=1) & (clus < 1.0).all(axis=1)]
    pts = np.unique(np.vstack([rng.random((nu, 2)), clus]), axis=0)
    return pts[rng.permutation(len(pts))]


def child_generate(kind, n, stem):
    """Run in a child process, so the parent never holds numpy (see main)."""
    import numpy as np
    if kind == "points":
        np.random.default_rng(SEED).random((n, 2)).astype(np.float64).tofile(stem + ".bin")
    elif kind == "polygon":
        rng = np.random.default_rng(SEED + 1)
        r = rng.uniform(POLYGON_MIN_RADIUS, 1.0, n)
        a = 2.0 * np.pi * np.arange(n) / n
        v = np.column_stack((r * np.cos(a), r * np.sin(a)))
        i = np.arange(n)
        write_pslg(stem, v, np.column_stack((i, (i + 1) % n)))
    elif kind == "square":
        v = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
        i = np.arange(4)
        write_pslg(stem, v, np.column_stack((i, (i + 1) % 4)))
    elif kind in ("fractal", "shoreline", "contours"):
        write_pslg(stem, *{"fractal": gen_fractal, "shoreline": gen_shoreline,
                           "contours": gen_contours}[kind](n))
    elif kind in ("holes", "regions"):
        # n is the number of holes (or inclusions): k x k of them
        write_pslg(stem, *gen_holes(max(1, int(round(math.sqrt(n)))), kind))
    elif kind == "cloud":
        pts = gen_cloud(n)
        pts.astype(np.float64).tofile(stem + ".bin")
        with open(stem + ".node", "w") as f:
            f.write(f"{len(pts)} 2 0 0\n")
            f.write("".join(f"{i + 1} {x!r} {y!r}\n" for i, (x, y) in enumerate(pts.tolist())))
    elif kind == "rmesh":
        # -r: Triangle's -pq20 mesh of the shoreline of n vertices, as
        # <stem>.node/.ele/.poly (the .poly lists its vertices as 0: they
        # are the .node's) and <stem>.npz with the triangles
        import triangle
        v, s, h, _ = gen_shoreline(n)
        mesh = triangle.triangulate({"vertices": v, "segments": s, "holes": h}, "pq20Q")
        mv, mt = mesh["vertices"], mesh["triangles"]
        ms = mesh.get("segments", np.zeros((0, 2), dtype=np.int32))
        with open(stem + ".node", "w") as f:
            f.write(f"{len(mv)} 2 0 0\n")
            f.write("".join(f"{i + 1} {x!r} {y!r}\n" for i, (x, y) in enumerate(mv.tolist())))
        with open(stem + ".ele", "w") as f:
            f.write(f"{len(mt)} 3 0\n")
            f.write("".join(f"{i + 1} {a + 1} {b + 1} {c + 1}\n"
                            for i, (a, b, c) in enumerate(mt.tolist())))
        with open(stem + ".poly", "w") as f:
            f.write(f"0 2 0 0\n{len(ms)} 0\n")
            f.write("".join(f"{i + 1} {a + 1} {b + 1}\n" for i, (a, b) in enumerate(ms.tolist())))
            f.write("0\n")
        np.savez(stem + ".npz", vertices=mv, triangles=mt.astype(np.int32),
                 segments=ms.astype(np.int32))
    else:
        raise SystemExit(f"bench.py: unknown input kind {kind}")


# -- measuring -------------------------------------------------------------------

# CPU seconds of every child (and its children), for the duration estimate:
# on a loaded machine the wall time of the suite says little, this does.
CHILD_CPU = [0.0]


class ChildFailed(RuntimeError):
    def __init__(self, message, code, out=b""):
        super().__init__(message)
        self.code = code
        self.out = out


def spawn(cmd, cwd=None, cpu_limit=None):
    """Run one child; return (stdout, stderr, rusage, wall seconds).  A plain
    fork/exec, because subprocess reaps the child itself and its rusage would
    be lost; os.wait4 returns it.  cpu_limit (seconds) is RLIMIT_CPU in the
    child: a run that loops is killed by SIGXCPU (reported as a timeout)."""
    r, w = os.pipe()
    er, ew = os.pipe()
    t0 = time.perf_counter()
    pid = os.fork()
    if pid == 0:
        try:
            os.dup2(w, 1)
            os.dup2(ew, 2)
            os.close(r)
            os.close(er)
            if cwd:
                os.chdir(cwd)
            if cpu_limit:
                lim = int(math.ceil(cpu_limit))
                resource.setrlimit(resource.RLIMIT_CPU, (lim, lim + 5))
            os.execv(cmd[0], [str(c) for c in cmd])
        finally:
            os._exit(127)
    os.close(w)
    os.close(ew)
    with os.fdopen(r, "rb") as fo, os.fdopen(er, "rb") as fe:
        out = fo.read()      # the children print a few short lines, so the
        err = fe.read()      # pipes cannot fill while we read them in turn
    _, status, usage = os.wait4(pid, 0)
    seconds = time.perf_counter() - t0
    CHILD_CPU[0] += usage.ru_utime + usage.ru_stime
    code = os.waitstatus_to_exitcode(status)
    if code != 0:
        what = "timeout" if code in (-24, -9) else f"failed ({code})"
        raise ChildFailed(f"{' '.join(map(str, cmd))} {what}: {err.decode()[-300:]}", code, out)
    return out, err, usage, seconds


def lib_report(out, usage):
    """A driver or Triangle child's last JSON line plus memory per triangle.
    With the driver's -w the writers run after "after_maxrss_kb" was taken,
    so the peak at the end is used for the with-output figure."""
    report = json.loads(out.decode().strip().splitlines()[-1])
    report["maxrss_kb"] = usage.ru_maxrss if usage else None
    tris = max(1, report["triangles"])
    report["bytes_per_triangle"] = (report["after_maxrss_kb"] - report["baseline_maxrss_kb"]) \
        * 1024 / tris
    report["bytes_per_triangle_end"] = (report["end_maxrss_kb"] - report["baseline_maxrss_kb"]) \
        * 1024 / tris
    report["floor_bound"] = report["peak_source"] == "ru_maxrss"
    report["seconds_total"] = report["seconds"] + report.get("seconds_write", 0.0)
    report["cpu_seconds_total"] = report["cpu_seconds"] + report.get("cpu_seconds_write", 0.0)
    return report


def run_lib(cmd, cpu_limit=None):
    out, _, usage, _ = spawn(cmd, cpu_limit=cpu_limit)
    return lib_report(out, usage)


def run_triangle_write(ctx, inp, switches, dump):
    """Triangle's library call, then gdr's writers timed on Triangle's mesh
    (driver -t): the lib+w measure for Triangle (see the top)."""
    rep = run_lib([sys.executable, ctx["self"], "--child-triangle",
                   inp["npz"] or inp["bin"], switches, dump])
    out, _, _, _ = spawn([ctx["driver"], "-t", dump + ".f64", dump + ".i32", dump + ".m32",
                          dump + "-out"])
    w = json.loads(out.decode().strip().splitlines()[-1])
    for ext in (".f64", ".i32", ".m32", "-out.node", "-out.ele"):
        os.unlink(dump + ext)
    rep["seconds_write"], rep["cpu_seconds_write"] = w["seconds_write"], w["cpu_seconds_write"]
    rep["seconds_total"] = rep["seconds"] + rep["seconds_write"]
    rep["cpu_seconds_total"] = rep["cpu_seconds"] + rep["cpu_seconds_write"]
    return rep


def run_cli(driver, program, switches, poly, workdir):
    """A whole command-line run, through the driver's -x, in a fresh folder
    holding a copy of `poly`; counts the triangles in the .ele it wrote,
    then removes the outputs."""
    Path(workdir).mkdir(exist_ok=True)
    name = Path(poly).name
    shutil.copy(poly, Path(workdir) / name)
    out, err, _, _ = spawn([driver, "-x", program, switches, name], cwd=workdir)
    report = json.loads(out.decode().strip().splitlines()[-1])
    if report["status"] != 0:
        raise RuntimeError(f"{program} {switches} {name} failed ({report['status']}): "
                           f"{err.decode()}")
    with open(Path(workdir) / f"{name[:-len('.poly')]}.1.ele") as f:
        triangles = int(f.readline().split()[0])
    for p in Path(workdir).iterdir():
        p.unlink()
    return {"seconds": report["seconds"], "seconds_total": report["seconds"],
            "cpu_seconds": report["cpu_seconds"], "cpu_seconds_total": report["cpu_seconds"],
            "triangles": triangles, "maxrss_kb": report["maxrss_kb"],
            "bytes_per_triangle": report["maxrss_kb"] * 1024 / max(1, triangles),
            "floor_bound": False}


def measure(programs, reps):
    """Alternate the programs `reps` times (who goes first alternates too)."""
    names = list(programs)
    runs = {name: [] for name in names}
    for k in range(reps):
        for name in (names if k % 2 == 0 else names[::-1]):
            runs[name].append(programs[name]())
    return runs


def summarise(reps, floor_kb):
    med = lambda f: statistics.median(r[f] for r in reps)
    s = {"seconds": med("seconds"), "seconds_min": min(r["seconds"] for r in reps),
         "cpu_seconds": med("cpu_seconds"),
         "seconds_total": med("seconds_total"), "cpu_seconds_total": med("cpu_seconds_total"),
         "bytes_per_triangle": med("bytes_per_triangle"),
         "triangles": reps[0]["triangles"],
         "output_points": reps[0].get("output_points"),
         "memory_is_lower_bound": any(r["floor_bound"] and r.get("baseline_maxrss_kb", 0)
                                      < floor_kb + 2048 for r in reps),
         "runs": reps}
    if all("seconds_write" in r for r in reps):
        s["seconds_write"] = med("seconds_write")
    if all("phases" in r for r in reps):
        s["phases"] = {k: statistics.median(r["phases"][k] for r in reps)
                       for k in reps[0]["phases"]}
    return s


def ratio(a, b):
    return a / b if (a is not None and b) else None


def fixed(a):
    """A positive number in fixed notation: Triangle reads no exponents, and
    "a1e-05" would be -a1 followed by the switch -e."""
    digits = max(0, 3 - math.floor(math.log10(a)))
    return f"{a:.{digits}f}".rstrip("0").rstrip(".")


def parse_sizes(text):
    if text.strip().lower() in ("", "none", "0"):
        return []
    return [int(float(s)) for s in text.replace(" ", "").split(",") if s]


def parse_angles(text):
    return [] if text.strip().lower() in ("", "none") else \
        [float(s) for s in text.split(",") if s]


def angle_text(a):
    return f"{a:g}"


def say(text):
    print(text, flush=True)


# -- the benchmarks --------------------------------------------------------------

def lib_pair(ctx, inp, switches):
    gdr_input = (inp.get("ele") if "r" in switches else None) or inp["poly"] or inp["bin"]
    programs = {
        "triangle": lambda: run_lib([sys.executable, ctx["self"], "--child-triangle",
                                     inp["npz"] or inp["bin"], switches]),
        "gdr": lambda: run_lib([ctx["driver"], "-s", switches, gdr_input]),
    }
    runs = measure(programs, ctx["reps"])
    row = {name: summarise(r, ctx["floor"]) for name, r in runs.items()}
    g, t = row["gdr"], row["triangle"]
    row["ratio_seconds"] = ratio(g["seconds"], t["seconds"])
    row["ratio_cpu_seconds"] = ratio(g["cpu_seconds"], t["cpu_seconds"])
    row["ratio_bytes_per_triangle"] = ratio(g["bytes_per_triangle"], t["bytes_per_triangle"])
    row["same_triangle_count"] = g["triangles"] == t["triangles"]
    return row


def bench_delaunay(ctx, n):
    inp = ctx["generate"]("points", n)
    row = {"points": n, "switches": "Q"}
    row.update(lib_pair(ctx, inp, "Q"))
    say(f"  delaunay {n}: Triangle {row['triangle']['seconds']:.3f} s, gdr "
        f"{row['gdr']['seconds']:.3f} s, ratio {row['ratio_seconds']:.2f}")
    return row


def bench_polygon(ctx, n):
    inp = ctx["generate"]("polygon", n)
    row = {"vertices": n, "switches": "pQ"}
    row.update(lib_pair(ctx, inp, "pQ"))
    say(f"  polygon {n}: Triangle {row['triangle']['seconds']:.3f} s, gdr "
        f"{row['gdr']['seconds']:.3f} s, ratio {row['ratio_seconds']:.2f}")
    return row


# Item 5 of issue 14: the realistic families, first in the suite.  Each is
# (name, generator kind, size, switches, what); sizes are input vertices,
# except for the -r and area-bounded rows, where the area bound sets the
# output size (A given per row, for about the triangle count named).
REALISTIC = [
    ("shoreline", "shoreline", 10_000, "pq20Q", "coast + islands (holes), 10^4 vertices"),
    ("shoreline", "shoreline", 100_000, "pq30Q", "coast + islands (holes), 10^5 vertices"),
    ("fractal coast", "fractal", 10_000, "pq30Q", "fractal coast, 10^4 vertices"),
    ("fractal coast", "fractal", 100_000, "pq20Q", "fractal coast, 10^5 vertices"),
    ("contours", "contours", 10_000, "pAq30Q", "nested contours, region seeds, 10^4"),
    ("contours", "contours", 100_000, "pAq20Q", "nested contours, region seeds, 10^5"),
    ("point cloud", "cloud", 100_000, "q30Q", "clustered points, 10^5"),
    ("point cloud", "cloud", 1_000_000, "q30Q", "clustered points, 10^6"),
    ("-r refine", "rmesh", 10_000, "rpq30a0.0002Q", "Triangle's -pq20 shoreline mesh, ~10^4"),
    ("-r refine", "rmesh", 10_000, "rpq30a0.000002Q", "the same, ~10^6 triangles"),
    ("area-bounded", "shoreline", 10_000, "pq30a0.000002Q", "shoreline, ~10^6 triangles"),
    ("area-bounded", "shoreline", 10_000, "pq30a0.0000003Q", "shoreline, ~7*10^6 triangles"),
    ("unit square", "square", 0, "pq30a0.0000016Q", "the unit square, ~10^6 triangles"),
]
QUICK_REALISTIC = {0, 2, 4, 6, 8, 10, 12}


def bench_family(ctx, label, kind, n, switches, what):
    inp = ctx["generate"](kind, n)
    row = {"family": label, "kind": kind, "size": n, "switches": switches, "what": what}
    row.update(lib_pair(ctx, inp, switches))
    g, t = row["gdr"], row["triangle"]
    say(f"  {label} ({what}) -{switches}: {g['triangles']} / {t['triangles']} triangles, "
        f"gdr {g['seconds']:.3f} s, Triangle {t['seconds']:.3f} s, ratio "
        f"{row['ratio_seconds']:.2f}; bytes/triangle {g['bytes_per_triangle']:.0f} / "
        f"{t['bytes_per_triangle']:.0f} ({row['ratio_bytes_per_triangle']:.2f})")
    return row


# Item 1 of issue 14: sweeps whose time per input vertex must stay flat.
SWEEPS = [("polygon", "polygon", "pQ", "random star-shaped polygon"),
          ("holes", "holes", "pQ", "unit square with k x k square holes"),
          ("regions", "regions", "pAQ", "unit square with k x k region seeds"),
          ("shoreline", "shoreline", "pQ", "coast with island holes")]
PHASES = ["read", "delaunay", "segments", "carve", "refine", "export", "write"]


def bench_sweep(ctx, label, kind, switches, what, sizes):
    """gdr's phases per input vertex over sizes, and Triangle's total."""
    rows = []
    for n in sizes:
        inp = ctx["generate"](kind, n)
        row = {"sweep": label, "kind": kind, "size": n, "switches": switches, "what": what}
        if n <= ctx["sweep_triangle_max"]:
            row.update(lib_pair(ctx, inp, switches))
        else:
            # gdr alone: Triangle is superlinear on some of these (the
            # polygon: 0.5 s at 10^4, 17 s at 10^5 vertices)
            reps = measure({"gdr": lambda: run_lib([ctx["driver"], "-s", switches,
                                                    inp["poly"] or inp["bin"]])}, ctx["reps"])
            row["gdr"] = summarise(reps["gdr"], ctx["floor"])
            row["triangle"] = {"seconds": None, "cpu_seconds": None, "triangles": None,
                               "bytes_per_triangle": None, "status": "not run"}
            row["ratio_seconds"] = row["ratio_cpu_seconds"] = None
            row["ratio_bytes_per_triangle"] = None
        g = row["gdr"]
        pts = max(1, g["runs"][0]["points"])
        row["input_vertices"] = pts
        # the phases are wall time; on a loaded machine a long run is
        # preempted and a 1 ms one is not, so each is scaled by the call's
        # CPU / wall ratio (reading and writing, outside the call, too)
        scale = min(1.0, g["cpu_seconds"] / g["seconds"]) if g["seconds"] else 1.0
        row["cpu_wall_ratio"] = scale
        row["phase_us_per_vertex"] = {k: 1e6 * v * scale / pts
                                      for k, v in g.get("phases", {}).items()}
        say(f"  {label} {n}: {pts} vertices, gdr {g['seconds']:.3f} s, Triangle "
            f"{fnum(row['triangle']['seconds'], '.3f')} s, ratio "
            f"{fnum(row['ratio_seconds'], '.2f')}; "
            f"us/vertex " + " ".join(f"{k} {v:.2f}" for k, v in
                                     row["phase_us_per_vertex"].items() if v >= 0.005))
        rows.append(row)
    # the slope: time per vertex at the largest size over that at 10^4
    # (a phase below 10% of the total at both ends is noise, not reported)
    # from the first size with 10^4 input vertices (the issue's range; the
    # smallest hole grids are a millisecond, all fixed costs)
    base = next((r for r in rows if r["input_vertices"] >= 10_000), None)
    if base is not None and base is not rows[-1]:
        lo, hi = base, rows[-1]
        slope = {}
        for k in PHASES:
            a, b = lo["phase_us_per_vertex"].get(k, 0), hi["phase_us_per_vertex"].get(k, 0)
            tot_a = sum(lo["phase_us_per_vertex"].values()) or 1
            tot_b = sum(hi["phase_us_per_vertex"].values()) or 1
            if a > 0 and (a / tot_a > 0.10 or b / tot_b > 0.10):
                slope[k] = b / a
        ga = lo["gdr"]["cpu_seconds"] / lo["input_vertices"]
        gb = hi["gdr"]["cpu_seconds"] / hi["input_vertices"]
        slope["total (CPU)"] = gb / ga
        rows[-1]["slope"] = slope
        rows[-1]["slope_sizes"] = [lo["input_vertices"], hi["input_vertices"]]
        say(f"  {label}: time per vertex at {hi['input_vertices']} over "
            f"{lo['input_vertices']}: " + ", ".join(f"{k} {v:.2f}" for k, v in slope.items()))
    return rows


def bench_refine(ctx, n):
    """Item 2 (and 4): lib, lib+w and, where Triangle's program exists, cli."""
    inp = ctx["generate"]("square", 0)
    area = fixed(ctx["area_constant"] / n)
    switches = f"pq30a{area}Q"
    base = os.path.join(ctx["tmp"], "gdr-write", "out")
    Path(base).parent.mkdir(exist_ok=True)
    dump = os.path.join(ctx["tmp"], "tri-dump")

    def gdr_lib_write():
        rep = run_lib([ctx["driver"], "-s", switches, "-w", base, inp["poly"]])
        for ext in (".node", ".ele"):
            os.unlink(base + ext)
        return rep

    programs = {"triangle": lambda: run_triangle_write(ctx, inp, switches, dump),
                "gdr": gdr_lib_write}
    if ctx["triangle_bin"]:
        cli = lambda prog, where: run_cli(ctx["driver"], prog, "-" + switches, inp["poly"],
                                          os.path.join(ctx["tmp"], where))
        programs["triangle_cli"] = lambda: cli(ctx["triangle_bin"], "cli-triangle")
        programs["gdr_cli"] = lambda: cli(ctx["gdr"], "cli-gdr")
    runs = measure(programs, ctx["reps"])
    row = {"target_triangles": n, "max_area": area, "switches": switches}
    row.update({name: summarise(r, ctx["floor"]) for name, r in runs.items()})
    g, t = row["gdr"], row["triangle"]
    row["ratio_seconds"] = ratio(g["seconds"], t["seconds"])
    row["ratio_cpu_seconds"] = ratio(g["cpu_seconds"], t["cpu_seconds"])
    row["ratio_seconds_with_output_libw"] = ratio(g["seconds_total"], t["seconds_total"])
    row["ratio_cpu_seconds_with_output_libw"] = ratio(g["cpu_seconds_total"],
                                                      t["cpu_seconds_total"])
    row["ratio_bytes_per_triangle"] = ratio(g["bytes_per_triangle"], t["bytes_per_triangle"])
    row["ratio_seconds_per_triangle"] = ratio(g["seconds"] / g["triangles"],
                                              t["seconds"] / t["triangles"])
    if ctx["triangle_bin"]:
        gc, tc = row["gdr_cli"], row["triangle_cli"]
        row["ratio_seconds_cli"] = ratio(gc["seconds"], tc["seconds"])
        row["ratio_cpu_seconds_cli"] = ratio(gc["cpu_seconds"], tc["cpu_seconds"])
        row["ratio_bytes_per_triangle_cli"] = ratio(gc["bytes_per_triangle"],
                                                    tc["bytes_per_triangle"])
    say(f"  refine ~{n} (-{switches}): triangles Triangle {t['triangles']}, gdr "
        f"{g['triangles']}; lib ratio {row['ratio_seconds']:.2f}, lib+w "
        f"{row['ratio_seconds_with_output_libw']:.2f}"
        + (f", cli {row['ratio_seconds_cli']:.2f}" if ctx["triangle_bin"] else ""))
    return row


def bench_huge(ctx, n):
    """gdr alone at n triangles or more: completes? time, peak memory.
    gdr's meshes of the square have the power of two above 1/A triangles,
    so A = 1/n (not Triangle's 1.58/n) gives at least n: 2^26 for 5e7."""
    inp = ctx["generate"]("square", 0)
    area = fixed(1.0 / n)
    switches = f"pq30a{area}Q"
    row = {"target_triangles": n, "max_area": area, "switches": switches,
           "memory_limit_gib": ctx["memory_gib"]}
    try:
        rep = run_lib([ctx["driver"], "-s", switches, inp["poly"]])
        row.update({"completed": rep["status"] == 0 and rep["triangles"] >= n,
                    "seconds": rep["seconds"],
                    "cpu_seconds": rep["cpu_seconds"], "triangles": rep["triangles"],
                    "peak_gib": rep["after_maxrss_kb"] * 1024 / GIB,
                    "bytes_per_triangle": rep["bytes_per_triangle"], "run": rep})
    except ChildFailed as e:
        row.update({"completed": False, "error": str(e)})
    say(f"  huge ~{n}: " + (f"{row['triangles']} triangles in {row['seconds']:.1f} s, peak "
                            f"{row['peak_gib']:.2f} GiB" if row.get("completed")
                            else f"did not complete: {row.get('error', '')[:200]}"))
    return row


def strategies_from_help(gdr):
    """The placement strategies `gdr -h` lists on its -M line."""
    try:
        text = subprocess.run([gdr, "-h"], capture_output=True, text=True).stdout
    except OSError:
        return ["c", "o", "r"]
    m = re.search(r"-M<s>\S*\s+placement strategy s:\s*([^(\n]*)", text)
    found = re.findall(r"\b([a-z])(?:\[seed\])?(?:,|\s|$)", m.group(1)) if m else []
    return found or ["c", "o", "r"]


def example_files(which):
    """Item 3's inputs: brain.poly first, then the rest, each content once."""
    if which == "none":
        return []
    if which not in ("all", "repo"):
        return [Path(p) for p in which.split(",")]
    ex = REPO / "examples"
    files = [ex / "brain.poly"] + sorted(ex.glob("*.poly")) + sorted(ex.glob("*.node"))
    if which == "all":
        files += sorted((ex / "pslg").glob("*.poly")) + sorted((ex / "mri").glob("*.poly"))
        files += sorted(Path("/work/shared/inputs").glob("*.poly"))
        import importlib.util       # finds the package without importing numpy
        spec = importlib.util.find_spec("triangle")
        data = Path(spec.origin).parent / "data" if spec and spec.origin else None
        if data and data.is_dir():
            for p in sorted(data.glob("*.poly")) + sorted(data.glob("*.node")):
                stem = p.name[:-len(p.suffix)]
                # inputs only: not outputs (x.1.node), not the .node of a .poly or .ele
                if re.search(r"\.\d+(\.|$)", stem) or (p.suffix == ".node" and (
                        (data / f"{stem}.poly").exists() or (data / f"{stem}.ele").exists())):
                    continue
                files.append(p)
    seen, out = set(), []
    for f in files:
        if not f.exists():
            continue
        digest = hashlib.sha1(f.read_bytes()).hexdigest()
        if digest not in seen:
            seen.add(digest)
            out.append(f)
    return out


def bench_examples(ctx, files, angles, strategies):
    """Item 3: every input, every angle, Triangle and each gdr strategy."""
    rows = []
    limit = ctx["cpu_limit"]
    for f in files:
        work = Path(ctx["tmp"]) / "examples" / f.parent.name
        work.mkdir(parents=True, exist_ok=True)
        local = work / f.name
        shutil.copy(f, local)
        node = f.with_suffix(".node")
        if f.suffix == ".poly" and node.exists():
            shutil.copy(node, work / node.name)
        p = "p" if f.suffix == ".poly" else ""
        switch_list = [f"{p}q{angle_text(a)}Q" for a in angles]
        results = {}                       # (angle, program) -> list of runs

        def triangle_run():
            try:
                out, _, _, _ = spawn([sys.executable, ctx["self"], "--child-triangle",
                                      str(local), ",".join(switch_list), "", "1"],
                                     cpu_limit=limit * len(angles))
                lines, failure = out.decode().strip().splitlines(), None
            except ChildFailed as e:
                lines, failure = e.out.decode().strip().splitlines(), e
            done = {}
            for text in lines:
                r = json.loads(text)
                done[r["switches"]] = r
            for a, sw in zip(angles, switch_list):
                why = str(failure).strip().splitlines()[-1] if failure else ""
                r = done.get(sw) or {"status": "timeout" if failure and failure.code in (-24, -9)
                                     else f"failed: {why}" if failure else "missing"}
                results.setdefault((a, "triangle"), []).append(r)

        def gdr_run(strategy):
            for a, sw in zip(angles, switch_list):
                full = sw[:-1] + f"M{strategy}Q"
                try:
                    r = run_lib([ctx["driver"], "-m", "-s", full, str(local)], cpu_limit=limit)
                except ChildFailed as e:
                    msg = e.args[0].split(": ", 1)[-1].strip()
                    r = {"status": "timeout" if e.code in (-24, -9)
                         else "not implemented" if e.code == 6 else f"exit {e.code}: {msg}"}
                results.setdefault((a, "gdr -M" + strategy), []).append(r)

        programs = {"triangle": triangle_run}
        for s in strategies:
            programs["gdr -M" + s] = (lambda s=s: gdr_run(s))
        measure(programs, ctx["reps"])
        for a in angles:
            name = (str(f.relative_to(REPO)) if REPO in f.parents else
                    f"triangle-data/{f.name}" if f.parent.name == "data" and
                    f.parent.parent.name == "triangle" else str(f))
            row = {"input": name, "path": str(f),
                   "angle": a, "programs": {}}
            for name in programs:
                reps = results[(a, name)]
                ok = [r for r in reps if r.get("status") in (0, 8)]
                if len(ok) == len(reps):
                    row["programs"][name] = {
                        "status": reps[0]["status"],
                        "seconds": statistics.median(r["seconds"] for r in ok),
                        "cpu_seconds": statistics.median(r["cpu_seconds"] for r in ok),
                        "triangles": ok[0]["triangles"], "min_angle": ok[0].get("min_angle"),
                        "runs": reps}
                else:
                    bad = next(r for r in reps if r.get("status") not in (0, 8))
                    row["programs"][name] = {"status": bad.get("status"), "runs": reps}
            rows.append(row)
        say(f"  examples {row['input']}: done")
    return rows


# -- report ------------------------------------------------------------------------

def fnum(x, spec):
    return "-" if x is None else format(x, spec)


def report_rows(results):
    """The printed table and the CSV share these rows."""
    rows = []

    def add(item, case, program, s, switches, extra=None):
        r = {"item": item, "case": case, "program": program, "switches": switches,
             "seconds": s.get("seconds"), "cpu_seconds": s.get("cpu_seconds"),
             "seconds_with_output": s.get("seconds_with_output"),
             "triangles": s.get("triangles"), "min_angle": s.get("min_angle"),
             "bytes_per_triangle": s.get("bytes_per_triangle"),
             "ratio_seconds": s.get("ratio_seconds"),
             "ratio_seconds_with_output": s.get("ratio_seconds_with_output"),
             "ratio_bytes_per_triangle": s.get("ratio_bytes_per_triangle"),
             "status": s.get("status", 0)}
        r.update(extra or {})
        rows.append(r)

    for d in results["realistic"]:
        case = f"{d['family']} {d['size'] or ''}".strip()
        add("realistic", case, "triangle", d["triangle"], d["switches"])
        add("realistic", case, "gdr",
            dict(d["gdr"], ratio_seconds=d["ratio_seconds"],
                 ratio_bytes_per_triangle=d["ratio_bytes_per_triangle"]), d["switches"])
    for d in results["sweeps"]:
        case = f"{d['sweep']} {d['size']}"
        add("sweep", case, "triangle", d["triangle"], d["switches"])
        add("sweep", case, "gdr",
            dict(d["gdr"], ratio_seconds=d["ratio_seconds"],
                 ratio_bytes_per_triangle=d["ratio_bytes_per_triangle"]), d["switches"])
    for d in results["delaunay"]:
        add("1 delaunay", f"{d['points']} points", "triangle", d["triangle"], d["switches"])
        add("1 delaunay", f"{d['points']} points", "gdr",
            dict(d["gdr"], ratio_seconds=d["ratio_seconds"],
                 ratio_bytes_per_triangle=d["ratio_bytes_per_triangle"]), d["switches"])
    for d in results["polygon"]:
        add("polygon", f"{d['vertices']} vertices", "triangle", d["triangle"], d["switches"])
        add("polygon", f"{d['vertices']} vertices", "gdr",
            dict(d["gdr"], ratio_seconds=d["ratio_seconds"],
                 ratio_bytes_per_triangle=d["ratio_bytes_per_triangle"]), d["switches"])
    for d in results["refine"]:
        case = f"~{d['target_triangles']} tris"
        t, g = d["triangle"], d["gdr"]
        add("2 refine", case, "triangle lib / lib+w",
            dict(t, seconds_with_output=t["seconds_total"]), d["switches"])
        add("2 refine", case, "gdr lib / lib+w",
            dict(g, seconds_with_output=g["seconds_total"], ratio_seconds=d["ratio_seconds"],
                 ratio_seconds_with_output=d["ratio_seconds_with_output_libw"],
                 ratio_bytes_per_triangle=d["ratio_bytes_per_triangle"]), d["switches"])
        if "gdr_cli" in d:
            tc, gc = d["triangle_cli"], d["gdr_cli"]
            add("2 refine", case, "triangle cli", dict(tc, seconds=None,
                seconds_with_output=tc["seconds"]), "-" + d["switches"])
            add("2 refine", case, "gdr cli", dict(gc, seconds=None,
                seconds_with_output=gc["seconds"],
                ratio_seconds_with_output=d["ratio_seconds_cli"],
                ratio_bytes_per_triangle=d["ratio_bytes_per_triangle_cli"]), "-" + d["switches"])
    for d in results["huge"]:
        add("2 huge", f"~{d['target_triangles']} tris", "gdr lib",
            {"seconds": d.get("seconds"), "cpu_seconds": d.get("cpu_seconds"),
             "triangles": d.get("triangles"), "bytes_per_triangle": d.get("bytes_per_triangle"),
             "status": 0 if d.get("completed") else "failed"}, d["switches"],
            {"peak_gib": d.get("peak_gib")})
    for d in results["examples"]:
        for name, s in d["programs"].items():
            add("3 examples", f"{d['input']} q{angle_text(d['angle'])}", name, s, "")
    return rows


def print_table(rows):
    head = (f"{'item':<10} {'case':<34} {'program':<20} {'lib s':>8} {'+output s':>9} "
            f"{'triangles':>9} {'min deg':>7} {'B/tri':>6} {'t ratio':>7} {'+out r':>6} "
            f"{'mem r':>5}")
    say("\n" + head + "\n" + "-" * len(head))
    for r in rows:
        status = r["status"]
        if status not in (0, None):
            tail = "stopped early (8)" if status == 8 else \
                (str(status).strip().splitlines() or [""])[0][:90]
        else:
            tail = ""
        if status not in (0, 8, None):
            say(f"{r['item']:<10} {r['case'][:34]:<34} {r['program']:<20} {tail}")
            continue
        say(f"{r['item']:<10} {r['case'][:34]:<34} {r['program']:<20} "
            f"{fnum(r['seconds'], '8.4f'):>8} {fnum(r['seconds_with_output'], '9.3f'):>9} "
            f"{fnum(r['triangles'], 'd'):>9} {fnum(r['min_angle'], '7.2f'):>7} "
            f"{fnum(r['bytes_per_triangle'], '6.0f'):>6} {fnum(r['ratio_seconds'], '7.2f'):>7} "
            f"{fnum(r['ratio_seconds_with_output'], '6.2f'):>6} "
            f"{fnum(r['ratio_bytes_per_triangle'], '5.2f'):>5} {tail}")


def geomean(values):
    values = [v for v in values if v]
    return math.exp(sum(math.log(v) for v in values) / len(values)) if values else None


def realistic_summary(results):
    """Geometric means over the realistic families (the unit square apart):
    of the time ratios, of the memory ratios, and per family."""
    rows = [d for d in results["realistic"] if d["family"] != "unit square"]
    fam = {}
    for d in rows:
        fam.setdefault(d["family"], []).append(d)
    return {"time": geomean([d["ratio_seconds"] for d in rows]),
            "cpu": geomean([d["ratio_cpu_seconds"] for d in rows]),
            "memory": geomean([d["ratio_bytes_per_triangle"] for d in rows]),
            "families": {k: {"time": geomean([d["ratio_seconds"] for d in v]),
                             "memory": geomean([d["ratio_bytes_per_triangle"] for d in v]),
                             "gdr_bytes_per_triangle": geomean(
                                 [d["gdr"]["bytes_per_triangle"] for d in v]),
                             "triangle_bytes_per_triangle": geomean(
                                 [d["triangle"]["bytes_per_triangle"] for d in v])}
                         for k, v in fam.items()}}


def targets(results, ctx):
    """Each target of issues 7 and 14: value, limit, PASS/MISS (or n/a)."""
    out = []

    def add(name, value, limit, how, le=True):
        if value is None:
            verdict = "n/a"
        else:
            verdict = "PASS" if (value <= limit if le else value >= limit) else "MISS"
        out.append({"target": name, "value": value, "limit": limit, "measure": how,
                    "verdict": verdict})

    # issue 14
    rs = realistic_summary(results)
    add("realistic families: geometric mean time", rs["time"], 1.0,
        "lib call, wall, gdr / Triangle, unit square excluded")
    cdt = [d for d in results["sweeps"] if d["kind"] in ("polygon", "holes") and
           d.get("input_vertices", 0) >= 100_000 and d["ratio_seconds"] is not None]
    add("CDT -p of polygons and hole grids >= 1e5 vertices (worst)",
        max((d["ratio_seconds"] for d in cdt), default=None), 0.5, "lib call, wall")
    q = [d for d in results["realistic"] if d["kind"] in ("shoreline", "fractal", "contours")
         and "a0" not in d["switches"]]
    add("-pq20/-pq30 on shorelines, coasts, contours (worst)",
        max((d["ratio_seconds"] for d in q), default=None), 0.7, "lib call, wall")
    pc = [d for d in results["realistic"] if d["kind"] == "cloud"]
    add("point clouds -q30 (worst)", max((d["ratio_seconds"] for d in pc), default=None), 0.7,
        "lib call, wall")
    rr = [d for d in results["realistic"] if d["kind"] == "rmesh"]
    add("-r refinement (worst)", max((d["ratio_seconds"] for d in rr), default=None), 0.7,
        "lib call, wall")
    ab = [d for d in results["realistic"] if d["family"] == "area-bounded"]
    add("area-bounded 1e6-1e7 triangles (worst)",
        max((d["ratio_seconds"] for d in ab), default=None), 0.55, "lib call, wall")
    for d in results["sweeps"]:
        if "slope" in d:
            worst = max(d["slope"].items(), key=lambda kv: kv[1])
            add(f"sweep {d['sweep']}: time/vertex {d['slope_sizes'][1]} over "
                f"{d['slope_sizes'][0]} (worst phase)", worst[1], 1.5,
                f"phase {worst[0]} (wall scaled by CPU/wall of the call)")
    # rows of fewer than 10^4 triangles measure pages, not the mesh
    mem = [d for d in results["realistic"] + results["sweeps"]
           if d["ratio_bytes_per_triangle"] is not None and d["gdr"]["triangles"] >= 10_000]
    if mem:
        worst = max(mem, key=lambda d: d["ratio_bytes_per_triangle"] or 0)
        add("peak memory per triangle, every family (worst)",
            worst["ratio_bytes_per_triangle"], 0.8,
            f"peak RSS growth of the lib call; worst: {worst.get('family') or worst['sweep']} "
            f"{worst['size']} -{worst['switches']}")

    ref = {d["target_triangles"]: d for d in results["refine"]}
    dl = {d["points"]: d for d in results["delaunay"]}
    r4 = ref.get(4_000_000)
    cpu = lambda d, key: f" (CPU time: {d[key]:.2f})" if d and d.get(key) else ""
    if r4 and "ratio_seconds_cli" in r4:
        add("refine 4e6, output included", r4["ratio_seconds_cli"], 0.7,
            "whole process, gdr vs triangle program, wall" + cpu(r4, "ratio_cpu_seconds_cli"))
    else:
        add("refine 4e6, output included", r4 and r4["ratio_seconds_with_output_libw"], 0.7,
            "lib call + C writers (Triangle charged gdr's writer), wall"
            + cpu(r4, "ratio_cpu_seconds_with_output_libw"))
    add("refine 4e6, no output", r4 and r4["ratio_seconds"], 0.8,
        "lib call, wall" + cpu(r4, "ratio_cpu_seconds"))
    d6 = dl.get(1_000_000)
    add("delaunay 1e6 points", d6 and d6["ratio_seconds"], 0.8,
        "lib call, wall" + cpu(d6, "ratio_cpu_seconds"))
    if r4 and "ratio_bytes_per_triangle_cli" in r4:
        add("memory per triangle (refine 4e6)", r4["ratio_bytes_per_triangle_cli"], 0.5,
            f"whole-process ru_maxrss per triangle: gdr "
            f"{r4['gdr_cli']['bytes_per_triangle']:.0f} B, Triangle "
            f"{r4['triangle_cli']['bytes_per_triangle']:.0f} B")
    else:
        add("memory per triangle (refine 4e6)", r4 and r4["ratio_bytes_per_triangle"], 0.5,
            "peak RSS growth of the lib call per triangle" + (
                f": gdr {r4['gdr']['bytes_per_triangle']:.0f} B, Triangle "
                f"{r4['triangle']['bytes_per_triangle']:.0f} B" if r4 else ""))
    lo, hi = ref.get(100_000), ref.get(10_000_000)
    scale = None
    if lo and hi:
        per = lambda d: d["gdr"]["seconds"] / d["gdr"]["triangles"]
        scale = per(hi) / per(lo)
    cscale = None
    if lo and hi:
        cper = lambda d: d["gdr"]["cpu_seconds"] / d["gdr"]["triangles"]
        cscale = cper(hi) / cper(lo)
    add("scaling: gdr s/triangle at 1e7 over 1e5", scale, 1.3, "lib call, wall"
        + (f" (CPU time: {cscale:.2f})" if cscale else ""))
    huge = results["huge"][0] if results["huge"] else None
    add(f"{huge['target_triangles'] if huge else '5e7'} triangles within "
        f"{ctx['memory_gib']:g} GiB", huge and huge.get("completed") and huge["peak_gib"],
        ctx["memory_gib"], "gdr lib call: completes; peak RSS in GiB")
    return out


def print_targets(tg):
    say(f"\n{'target':<42} {'value':>8} {'limit':>6} verdict  measure")
    for t in tg:
        say(f"{t['target']:<42} {fnum(t['value'], '8.3f'):>8} {t['limit']:>6g} "
            f"{t['verdict']:<7}  {t['measure']}")


def write_csv(path, rows):
    keys = ["item", "case", "program", "switches", "seconds", "cpu_seconds",
            "seconds_with_output", "triangles", "min_angle", "bytes_per_triangle",
            "ratio_seconds", "ratio_seconds_with_output", "ratio_bytes_per_triangle", "status"]
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow(r)


# -- main -------------------------------------------------------------------------

def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--driver", default=str(REPO / "build" / "cc" / "bench_driver"),
                    help="the compiled tools/bench_driver.c (make bench builds it)")
    ap.add_argument("--gdr", default=str(REPO / "gdr"), help="the gdr program (for cli)")
    ap.add_argument("--triangle-bin", default=shutil.which("triangle") or "",
                    help="Triangle's own program for the cli comparison "
                         "(default: `triangle` on PATH; '' to skip)")
    ap.add_argument("--no-cli", action="store_true", help="skip the cli comparison")
    ap.add_argument("--quick", action="store_true",
                    help="smaller sizes, the repository's examples at 20 and 30 degrees, "
                         "no 5e7 run")
    ap.add_argument("--sizes", type=parse_sizes, default=None,
                    help="item 1: point counts (default 1e5,1e6,4e6; quick 1e5,1e6)")
    ap.add_argument("--polygon-sizes", type=parse_sizes, default=[100_000],
                    help="polygon vertex counts (default 1e5)")
    ap.add_argument("--refine-sizes", type=parse_sizes, default=None,
                    help="item 2: approximate triangle counts (default 1e5,1e6,4e6,1e7; "
                         "quick 1e5,1e6)")
    ap.add_argument("--huge", type=parse_sizes, default=None,
                    help="gdr alone at this many triangles (default 5e7; none with --quick "
                         "or an explicit --refine-sizes)")
    ap.add_argument("--memory-gib", type=float, default=24.0,
                    help="the memory the huge run must fit in (default 24)")
    ap.add_argument("--examples", default=None,
                    help="item 3 inputs: all (default), repo (examples/ only; quick), none, "
                         "or a comma-separated list of files")
    ap.add_argument("--angles", type=parse_angles, default=None,
                    help="item 3 angles (default 20,25,30,33; quick 20,30)")
    ap.add_argument("--cpu-limit", type=float, default=60.0,
                    help="item 3: CPU seconds a run may take before it counts as a timeout")
    ap.add_argument("--area-constant", type=float, default=AREA_CONSTANT,
                    help=f"A = this / N (default {AREA_CONSTANT})")
    ap.add_argument("--reps", type=int, default=3, help="runs of each program (default 3)")
    ap.add_argument("--out", default=str(REPO / "bench" / "results.json"),
                    help="the JSON results; the CSV goes beside it (.csv)")
    ap.add_argument("--realistic", default=None,
                    help="the realistic families (issue 14, item 5): all (default), quick "
                         "(one row per family), none, or comma-separated row numbers")
    ap.add_argument("--sweep-sizes", type=parse_sizes, default=None,
                    help="sizes of the polygon and shoreline sweeps, in vertices "
                         "(default 1e4,1e5,1e6; quick 1e4,1e5)")
    ap.add_argument("--hole-sizes", type=parse_sizes, default=None,
                    help="hole and region counts of the grid sweeps "
                         "(default 1e2,1e3,1e4,1e5; quick 1e2,1e3,1e4)")
    ap.add_argument("--sweep-triangle-max", type=float, default=1e5,
                    help="sweeps: Triangle runs only up to this size, gdr alone above "
                         "(default 1e5)")
    ap.add_argument("--child-triangle", nargs="+", metavar="ARG", help=argparse.SUPPRESS)
    ap.add_argument("--child-generate", nargs=3, metavar=("KIND", "N", "STEM"),
                    help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child_triangle:
        return child_triangle(*args.child_triangle)
    if args.child_generate:
        return child_generate(args.child_generate[0], int(args.child_generate[1]),
                              args.child_generate[2])
    explicit_refine = args.refine_sizes is not None
    if args.sizes is None:
        args.sizes = [100_000, 1_000_000] + ([] if args.quick else [4_000_000])
    if args.refine_sizes is None:
        args.refine_sizes = [100_000, 1_000_000] + ([] if args.quick else
                                                     [4_000_000, 10_000_000])
    if args.huge is None:
        args.huge = [] if (args.quick or explicit_refine) else [50_000_000]
    if args.examples is None:
        args.examples = "repo" if (args.quick or explicit_refine) else "all"
    if args.angles is None:
        args.angles = [20.0, 30.0] if args.quick else [20.0, 25.0, 30.0, 33.0]
    if args.realistic is None:
        args.realistic = "quick" if args.quick else "all"
    if args.realistic == "all":
        realistic_rows = list(range(len(REALISTIC)))
    elif args.realistic == "quick":
        realistic_rows = sorted(QUICK_REALISTIC)
    elif args.realistic == "none":
        realistic_rows = []
    else:
        realistic_rows = [int(k) for k in args.realistic.split(",")]
    if args.sweep_sizes is None:
        args.sweep_sizes = [10_000, 100_000] + ([] if args.quick else [1_000_000])
    if args.hole_sizes is None:
        args.hole_sizes = [100, 1000, 10_000] + ([] if args.quick else [100_000])

    # On Linux a child's ru_maxrss starts at the RSS of the process it was
    # forked from (execve keeps the old image's high-water mark).  The lib
    # children read VmHWM instead, which starts afresh; where /proc is
    # missing they fall back to ru_maxrss, so this parent stays small -- it
    # never imports numpy -- and the inherited floor is measured with
    # /bin/true: a child whose baseline is not above it under-reports its
    # growth, and such figures are flagged.
    floor_kb = spawn(["/bin/true"])[2].ru_maxrss
    driver = Path(args.driver)
    if not os.access(driver, os.X_OK):
        sys.exit(f"bench.py: no driver at {driver}: run `make bench`")
    triangle_bin = "" if args.no_cli else args.triangle_bin
    if triangle_bin and not os.access(args.gdr, os.X_OK):
        sys.exit(f"bench.py: no gdr program at {args.gdr} (or pass --no-cli)")
    strategies = [s for s in strategies_from_help(args.gdr) if s != "z"]
    results = {"seed": SEED, "reps": args.reps, "machine": platform.platform(),
               "processor": platform.processor() or platform.machine(),
               "cpus": os.cpu_count(), "load_average_start": os.getloadavg(),
               "python": platform.python_version(), "date": time.strftime("%Y-%m-%d %H:%M:%S"),
               "measures": "see the docstring of tools/bench.py",
               "inherited_maxrss_floor_kb": floor_kb, "triangle_bin": triangle_bin or None,
               "strategies": strategies,
               "notes": ["-Mz is skipped: it needs a zone file (--zone)"],
               "realistic": [], "sweeps": [],
               "delaunay": [], "polygon": [], "refine": [], "huge": [], "examples": []}
    started = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        me = str(Path(__file__).resolve())
        made = {}

        def generate(kind, n):
            stem = os.path.join(tmp, "square" if kind == "square" else f"{kind}-{n}")
            if stem not in made:
                subprocess.run([sys.executable, me, "--child-generate", kind, str(n), stem],
                               check=True)
                made[stem] = True
            has = lambda ext: stem + ext if os.path.exists(stem + ext) else None
            return {"bin": has(".bin"), "poly": has(".poly"), "npz": has(".npz"),
                    "ele": has(".ele")}

        ctx = {"self": me, "driver": str(driver.resolve()),
               "gdr": str(Path(args.gdr).resolve()), "triangle_bin": triangle_bin,
               "reps": args.reps, "floor": floor_kb, "tmp": tmp, "generate": generate,
               "area_constant": args.area_constant, "memory_gib": args.memory_gib,
               "cpu_limit": args.cpu_limit, "sweep_triangle_max": args.sweep_triangle_max}
        if not triangle_bin:
            say("note: no `triangle` program (or --no-cli): the command-line comparison "
                "is skipped; 'with output' is lib+w (see tools/bench.py)")
        say("note: -Mz is skipped (it needs a zone file)")
        if realistic_rows:
            say("== realistic families (issue 14): Triangle's module against gdr's library")
            for k in realistic_rows:
                results["realistic"].append(bench_family(ctx, *REALISTIC[k]))
        for label, kind, switches, what in SWEEPS:
            sizes = args.hole_sizes if kind in ("holes", "regions") else args.sweep_sizes
            if sizes:
                say(f"== sweep: {what}, -{switches}, sizes {sizes}")
                results["sweeps"] += bench_sweep(ctx, label, kind, switches, what, sizes)
        for title, sizes, fn, key in (
                ("item 1: Delaunay of N random points, Q", args.sizes, bench_delaunay,
                 "delaunay"),
                ("CDT of a random star-shaped polygon, pQ", args.polygon_sizes, bench_polygon,
                 "polygon"),
                ("item 2: quality mesh of the unit square, pq30a<A>Q", args.refine_sizes,
                 bench_refine, "refine"),
                ("gdr alone at 5e7 triangles", args.huge, bench_huge, "huge")):
            if sizes:
                say(f"== {title}")
                for n in sizes:
                    results[key].append(fn(ctx, n))
        files = example_files(args.examples)
        if files and args.angles:
            say(f"== item 3: {len(files)} examples at {args.angles} degrees, Triangle and "
                f"gdr -M{', -M'.join(strategies)}")
            results["examples"] = bench_examples(ctx, files, args.angles, strategies)
    results["seconds_elapsed"] = time.perf_counter() - started
    # the driver's -x children are grandchildren: RUSAGE_CHILDREN of this
    # process counts them too (spawn's figures miss them)
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    results["children_cpu_seconds"] = max(CHILD_CPU[0], ru.ru_utime + ru.ru_stime)
    results["load_average_end"] = os.getloadavg()
    rows = report_rows(results)
    print_table(rows)
    if results["realistic"]:
        rs = realistic_summary(results)
        results["realistic_summary"] = rs
        say(f"\nrealistic families, geometric mean gdr / Triangle: time "
            f"{fnum(rs['time'], '.2f')} (CPU {fnum(rs['cpu'], '.2f')}), peak memory per "
            f"triangle {fnum(rs['memory'], '.2f')}")
        for k, v in rs["families"].items():
            say(f"  {k:<14} time {fnum(v['time'], '.2f')}, memory {fnum(v['memory'], '.2f')} "
                f"({fnum(v['gdr_bytes_per_triangle'], '.0f')} vs "
                f"{fnum(v['triangle_bytes_per_triangle'], '.0f')} bytes per triangle)")
    results["targets"] = targets(results, ctx)
    print_targets(results["targets"])
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(results, indent=1) + "\n")
    write_csv(out.with_suffix(".csv"), rows)
    say(f"\nwrote {out} and {out.with_suffix('.csv')}")
    say(f"suite: {results['seconds_elapsed']:.0f} s wall, {results['children_cpu_seconds']:.0f} s "
        f"CPU in the children (the wall time of an idle machine is about the CPU time: "
        f"every run is single-threaded and they run one at a time); load average "
        f"{results['load_average_start'][0]:.1f} at the start, "
        f"{results['load_average_end'][0]:.1f} at the end")
    return 0


if __name__ == "__main__":
    sys.exit(main())
