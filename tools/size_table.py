#!/usr/bin/env python3
"""Mesh sizes of gdr against Triangle on the whole corpus (issue 13's instrument).

    python3 tools/size_table.py [--gdr ./gdr] [--strategies o[,g...]]
        [--switches=EXTRA] [--bounds 10,15,20,20.7,21,25,28,30,33]
        [--jobs N] [--json OUT] [--markdown] [--quick] [--timeout S]
        [FILE.poly|FILE.node ...]

The corpus (default): examples/*.poly, examples/mri/head.poly,
examples/pslg/*.poly, examples/*.node (point sets: meshed without -p, the
convex hull is the boundary) and examples/realistic/*.poly.  For every
input and bound it runs `gdr -pq<bound> -M<s> EXTRA` for each strategy and
Triangle's Python module (`triangle.triangulate(d, 'pq<bound>' + EXTRA)`,
without p for point sets), and records per (input, bound, program): the
triangle count, the exit status, the shortest edge, the smallest and largest
angle, whether stderr says "could not be made", the wall time, and the
grading D = max over output vertices of lfs(v) / R(v), where R(v) is the
distance to the nearest other vertex of the output mesh and lfs(v) the local
feature size of the input at v (the radius of the smallest disk centred at v
that meets two non-incident input features, vertices and segments; the
convex hull's edges are the segments of a point set), computed with exact
point-to-segment distances (a KD-tree over short pieces of the segments
finds the candidates; a candidate set is accepted only when no feature left
out can be nearer).  Every gdr mesh is validated with `tools/meshcheck
--poly INPUT --min-angle BOUND` (for a point set, a .poly of its points and
convex hull edges: refinement rounds points on oblique hull edges;
small input angles excuse the triangles they force, see meshcheck --help);
a failure is printed loudly and makes the exit status 1.

It prints (plain text, or with --markdown a README-ready table): per bound
and strategy, the geometric mean of gdr/Triangle triangle counts and the
largest ratio with its input; monotonicity violations (a weaker bound giving
more than 2% more triangles than a stronger one, over 10, 15, 20, 20.7, 21,
25, 30), for gdr and, for reference, Triangle; small-angle failures (gdr's
shortest edge below half of Triangle's, and any "could not be made"); and
the per-input counts and grading.  --quick meshes only two small inputs at
three bounds (a smoke test).  Runs are deterministic; --jobs spreads them
over processes (default 1: the machine is shared).
"""

import argparse
import concurrent.futures
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parent.parent
BOUNDS = "10,15,20,20.7,21,25,28,30,33"
MONOTONE = (10, 15, 20, 20.7, 21, 25, 30)
QUICK_INPUTS = ["examples/gear.poly", "examples/lattice.node"]
QUICK_BOUNDS = "20,25,30"


# -- reading ---------------------------------------------------------------------------

def _rows(path):
    for line in Path(path).read_text().splitlines():
        fields = line.split("#", 1)[0].split()
        if fields:
            yield fields


def read_input(path):
    """(vertices n x 2, segments m x 2 (0-based), holes h x 2, regions) of a
    .poly or .node file; a .node has no segments."""
    path = Path(path)
    rows = _rows(path)
    head = next(rows)
    n, nattr, nmark = int(head[0]), int(head[2]), int(head[3])
    vrows = [next(rows) for _ in range(n)]
    if path.suffix == ".poly" and n == 0:
        nrows = _rows(path.with_suffix(".node"))
        h = next(nrows)
        n = int(h[0])
        vrows = [next(nrows) for _ in range(n)]
    first = int(vrows[0][0]) if vrows else 1
    verts = np.array([(float(r[1]), float(r[2])) for r in vrows], dtype=float).reshape(-1, 2)
    segs = np.zeros((0, 2), dtype=np.int64)
    holes = np.zeros((0, 2))
    regions = np.zeros((0, 4))
    if path.suffix == ".poly":
        m = int(next(rows)[0])
        srows = [next(rows) for _ in range(m)]
        segs = np.array([(int(r[1]) - first, int(r[2]) - first) for r in srows],
                        dtype=np.int64).reshape(-1, 2)
        h = int(next(rows)[0])
        holes = np.array([(float(r[1]), float(r[2])) for r in (next(rows) for _ in range(h))],
                         dtype=float).reshape(-1, 2)
        more = next(rows, None)
        if more is not None:
            regs = []
            for r in (next(rows) for _ in range(int(more[0]))):
                vals = [float(t) for t in r[1:5]] + [-1.0]
                regs.append(vals[:4])
            regions = np.array(regs, dtype=float).reshape(-1, 4)
    return verts, segs, holes, regions


def read_mesh(base):
    rows = _rows(f"{base}.node")
    n = int(next(rows)[0])
    vrows = [next(rows) for _ in range(n)]
    first = int(vrows[0][0]) if vrows else 1
    pts = np.array([(float(r[1]), float(r[2])) for r in vrows], dtype=float).reshape(-1, 2)
    rows = _rows(f"{base}.ele")
    t = int(next(rows)[0])
    tris = np.array([[int(v) - first for v in next(rows)[1:4]] for _ in range(t)],
                    dtype=np.int64).reshape(-1, 3)
    return pts, tris


# -- measuring a mesh ---------------------------------------------------------------------

def mesh_measures(pts, tris):
    """Triangle count, shortest edge, smallest and largest angle (degrees)."""
    if len(tris) == 0:
        return {"triangles": 0, "shortest_edge": None, "min_angle": None, "max_angle": None}
    a, b, c = pts[tris[:, 0]], pts[tris[:, 1]], pts[tris[:, 2]]
    la = np.hypot(*(b - c).T)
    lb = np.hypot(*(c - a).T)
    lc = np.hypot(*(a - b).T)

    def angle(u, v):    # angle between vectors u and v, robust (atan2 form)
        cr = np.abs(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0])
        dt = (u * v).sum(axis=1)
        return np.degrees(np.arctan2(cr, dt))
    angs = np.concatenate([angle(b - a, c - a), angle(c - b, a - b), angle(a - c, b - c)])
    return {"triangles": int(len(tris)),
            "shortest_edge": float(min(la.min(), lb.min(), lc.min())),
            "min_angle": float(angs.min()), "max_angle": float(angs.max())}


def hull_segments(verts):
    """Edges of the convex hull of a point set, through every input point that
    lies on the hull (so that no hull edge passes through an input vertex)."""
    from scipy.spatial import ConvexHull
    hull = ConvexHull(verts)
    order = list(hull.vertices)          # counter-clockwise
    segs = []
    scale = float(np.abs(verts).max()) or 1.0
    for i, j in zip(order, order[1:] + order[:1]):
        p, q = verts[i], verts[j]
        d = q - p
        cr = d[0] * (verts[:, 1] - p[1]) - d[1] * (verts[:, 0] - p[0])
        t = ((verts - p) @ d) / (d @ d)
        on = np.nonzero((np.abs(cr) <= 1e-12 * scale * scale) & (t > 0) & (t < 1))[0]
        chain = [i] + [int(k) for k in on[np.argsort(t[on])]] + [j]
        segs += list(zip(chain, chain[1:]))
    return np.array(segs, dtype=np.int64).reshape(-1, 2)


class Features:
    """The input's features (vertices, then segments) for exact lfs queries."""

    def __init__(self, verts, segs):
        from scipy.spatial import cKDTree
        verts = np.asarray(verts, dtype=float)
        segs = np.asarray(segs, dtype=np.int64).reshape(-1, 2)
        segs = segs[(verts[segs[:, 0]] != verts[segs[:, 1]]).any(axis=1)]
        n = len(verts)
        # each feature by its two endpoints (a vertex: twice itself)
        self.ends = np.vstack([np.column_stack([np.arange(n), np.arange(n)]), segs])
        lengths = np.hypot(*(verts[segs[:, 1]] - verts[segs[:, 0]]).T)
        diag = float(np.hypot(*(verts.max(axis=0) - verts.min(axis=0)))) or 1.0
        self.h = max(float(np.median(lengths)) if len(segs) else 0.0,
                     diag / math.sqrt(max(1, n)) / 4, diag * 1e-6)
        pieces = np.maximum(1, np.ceil(lengths / self.h)).astype(np.int64)
        seg_of = np.repeat(np.arange(len(segs)), pieces)
        k = np.arange(len(seg_of)) - np.repeat(np.cumsum(pieces) - pieces, pieces)
        t0 = k / pieces[seg_of]
        t1 = (k + 1) / pieces[seg_of]
        p, q = verts[segs[seg_of, 0]], verts[segs[seg_of, 1]]
        a = p + (q - p) * t0[:, None]
        b = np.where((k + 1 == pieces[seg_of])[:, None], q, p + (q - p) * t1[:, None])
        # pieces: the vertices (zero length), then the segments' pieces
        self.pa = np.vstack([verts, a])
        self.pb = np.vstack([verts, b])
        self.pf = np.concatenate([np.arange(n), n + seg_of])
        self.half = np.hypot(*(self.pb - self.pa).T) / 2
        self.hmax = float(self.half.max()) if len(self.half) else 0.0
        self.tree = cKDTree((self.pa + self.pb) / 2)
        self.count = len(self.pf)

    def _dist(self, x, idx):
        """Exact distances from points x (P x 2) to pieces idx (P x k)."""
        a, b = self.pa[idx], self.pb[idx]
        d = b - a
        ll = (d * d).sum(axis=2)
        w = x[:, None, :] - a
        t = np.clip((w * d).sum(axis=2) / np.where(ll > 0, ll, 1.0), 0.0, 1.0)
        e = w - d * t[..., None]
        return np.sqrt((e * e).sum(axis=2))

    def lfs(self, x):
        x = np.asarray(x, dtype=float)
        out = np.full(len(x), np.nan)
        todo = np.arange(len(x))
        k = min(16, self.count)
        while len(todo):
            md, idx = self.tree.query(x[todo], k=k)
            md, idx = md.reshape(len(todo), -1), idx.reshape(len(todo), -1)
            d = self._dist(x[todo], idx)
            order = np.argsort(d, axis=1, kind="stable")
            d = np.take_along_axis(d, order, axis=1)
            f = self.pf[np.take_along_axis(idx, order, axis=1)]
            ea, eb = self.ends[f, 0], self.ends[f, 1]
            share = ((ea[:, :, None] == ea[:, None, :]) | (ea[:, :, None] == eb[:, None, :]) |
                     (eb[:, :, None] == ea[:, None, :]) | (eb[:, :, None] == eb[:, None, :]))
            earlier = np.tril(np.ones((k, k), dtype=bool), -1)      # [j, i]: i < j
            ok = (~share.transpose(0, 2, 1) & earlier[None]).any(axis=2)   # [p, j]
            found = ok.any(axis=1)
            j = np.argmax(ok, axis=1)
            cand = np.where(found, d[np.arange(len(todo)), j], np.inf)
            # a piece not among the k nearest midpoints is at least this far
            bound = md[:, -1] - self.hmax
            done = found & ((cand <= bound) | (k >= self.count))
            out[todo[done]] = cand[done]
            if k >= self.count:
                out[todo[~done]] = np.where(found[~done], cand[~done], np.inf)
                break
            todo = todo[~done]
            k = min(4 * k, self.count)
        return out


def grading(features, pts, tris):
    """max over the mesh's vertices (those of some triangle) of lfs / R."""
    from scipy.spatial import cKDTree
    used = np.unique(tris)
    if len(used) < 2:
        return None
    p = pts[used]
    r = cKDTree(p).query(p, k=2)[0][:, 1]
    lfs = features.lfs(p)
    with np.errstate(divide="ignore", invalid="ignore"):
        d = np.where(r > 0, lfs / r, np.inf)
    return float(np.nanmax(d))


# -- running ---------------------------------------------------------------------------------

def run_gdr(gdr, src, bound, strategy, switches, timeout, features):
    with tempfile.TemporaryDirectory() as tmp:
        inp = Path(tmp) / src.name
        inp.write_bytes(src.read_bytes())
        if src.suffix == ".poly":
            node = src.with_suffix(".node")
            if node.exists() and read_input_count(src) == 0:
                (Path(tmp) / node.name).write_bytes(node.read_bytes())
        p = "p" if src.suffix == ".poly" else ""
        stats = Path(tmp) / "stats.json"
        cmd = [str(gdr), f"-{p}Qq{bound:g}M{strategy}", "-P", f"--stats={stats}",
               *switches.split(), str(inp)]
        t0 = time.perf_counter()
        try:
            proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        except subprocess.TimeoutExpired:
            return {"status": "timeout", "seconds": timeout, "command": " ".join(cmd[1:])}
        secs = time.perf_counter() - t0
        rec = {"status": proc.returncode, "seconds": secs,
               "could_not": "could not be made" in proc.stderr,
               "command": "gdr " + " ".join(cmd[1:-1]) + " " + src.name}
        base = Path(tmp) / (src.stem + ".1")
        if not Path(f"{base}.ele").exists():
            rec["stderr"] = proc.stderr[-2000:]
            return rec
        pts, tris = read_mesh(base)
        rec.update(mesh_measures(pts, tris))
        rec["D"] = grading(features, pts, tris)
        check = [sys.executable, str(REPO / "tools" / "meshcheck"), "-q"]
        if src.suffix == ".poly":
            check += ["--poly", str(inp)]
        else:
            # refining a point set rounds the points it puts on oblique hull
            # edges, so the exact hull test of --points does not apply: check
            # against the PSLG of the points and their hull's edges instead
            hull = Path(tmp) / "hull.poly"
            hull.write_text(hull_poly(src, features))
            check += ["--poly", str(hull)]
        check += ["--min-angle", f"{bound:g}", str(base)]
        mc = subprocess.run(check, capture_output=True, text=True)
        rec["valid"] = mc.returncode == 0
        if mc.returncode:
            rec["meshcheck"] = (mc.stdout + mc.stderr)[-2000:]
        return rec


def hull_poly(src, features):
    """The .poly text of a point set and its convex hull's edges (in
    features.ends after the vertices), coordinates copied as written."""
    rows = _rows(src)
    head = next(rows)
    n = int(head[0])
    vrows = [next(rows) for _ in range(n)]
    segs = features.ends[n:]
    lines = [f"{n} 2 0 0"] + [f"{i + 1} {r[1]} {r[2]}" for i, r in enumerate(vrows)]
    lines.append(f"{len(segs)} 0")
    lines += [f"{i + 1} {a + 1} {b + 1}" for i, (a, b) in enumerate(segs)]
    lines.append("0")
    return "\n".join(lines) + "\n"


def read_input_count(src):
    return int(next(_rows(src))[0])


def run_triangle(src, bound, switches, features, data):
    import triangle
    verts, segs, holes, regions = data
    d = {"vertices": verts}
    p = ""
    if src.suffix == ".poly":
        p = "p"
        if len(segs):
            d["segments"] = segs.astype(np.int32)
        if len(holes):
            d["holes"] = holes
        if len(regions):
            d["regions"] = regions
    opts = f"{p}q{bound:g}" + "".join(switches.replace("-", "").split())
    t0 = time.perf_counter()
    try:
        m = triangle.triangulate(d, opts)
    except Exception as e:              # Triangle's module raises on bad input
        return {"status": f"error: {e}", "seconds": time.perf_counter() - t0}
    secs = time.perf_counter() - t0
    pts = np.asarray(m["vertices"], dtype=float)
    tris = np.asarray(m.get("triangles", np.zeros((0, 3))), dtype=np.int64).reshape(-1, 3)
    rec = {"status": 0, "seconds": secs, "command": f"triangle.triangulate(.., '{opts}')"}
    rec.update(mesh_measures(pts, tris))
    rec["D"] = grading(features, pts, tris)
    return rec


def one_input(src, bounds, strategies, gdr, switches, timeout):
    """All runs of one input: {"bound": {"triangle": rec, "gdr-Mo": rec, ...}}."""
    data = read_input(src)
    verts, segs = data[0], data[1]
    if src.suffix != ".poly":
        segs = hull_segments(verts)
    features = Features(verts, segs)
    out = {}
    for b in bounds:
        row = {"triangle": run_triangle(src, b, switches, features, data)}
        for s in strategies:
            row[f"gdr-M{s}"] = run_gdr(gdr, src, b, s, switches, timeout, features)
        out[f"{b:g}"] = row
    return out


def corpus():
    ex = REPO / "examples"
    return (sorted(ex.glob("realistic/*.poly")) + sorted(ex.glob("*.poly")) +
            [ex / "mri" / "head.poly"] + sorted(ex.glob("pslg/*.poly")) +
            sorted(ex.glob("*.node")))


# -- summarising ---------------------------------------------------------------------------

def name_of(path):
    path = Path(path).resolve()
    return str(path.relative_to(REPO)) if path.is_relative_to(REPO) else str(path)


def count(rec):
    n = rec.get("triangles")
    return n if isinstance(n, int) and n > 0 else None


def summarise(results, bounds, strategies):
    """Everything the report prints, as plain data."""
    s = {"per_bound": {}, "monotone": [], "small": [], "could_not": [], "invalid": [],
         "failed": []}
    for prog in [f"gdr-M{x}" for x in strategies]:
        for b in bounds:
            key = f"{b:g}"
            ratios = []
            for name, res in results.items():
                g, t = count(res[key][prog]), count(res[key]["triangle"])
                if g and t:
                    ratios.append((g / t, name))
            if ratios:
                gm = math.exp(sum(math.log(r) for r, _ in ratios) / len(ratios))
                worst = max(ratios)
                s["per_bound"][(prog, key)] = {"gm": gm, "max": worst[0], "max_input": worst[1],
                                               "n": len(ratios)}
    mono = [b for b in MONOTONE if b in bounds]
    for name, res in results.items():
        for prog in ["triangle"] + [f"gdr-M{x}" for x in strategies]:
            for i, strong in enumerate(mono):
                for weak in mono[:i]:
                    nw, ns = count(res[f"{weak:g}"][prog]), count(res[f"{strong:g}"][prog])
                    if nw and ns and nw > 1.02 * ns:
                        s["monotone"].append((prog, name, weak, nw, strong, ns))
        for b in bounds:
            key = f"{b:g}"
            t = res[key]["triangle"]
            for prog in [f"gdr-M{x}" for x in strategies]:
                g = res[key][prog]
                if g.get("status") not in (0,) or count(g) is None:
                    s["failed"].append((prog, name, key, g.get("status"),
                                        g.get("stderr", "").strip()[-200:]))
                if g.get("valid") is False:
                    s["invalid"].append((prog, name, key, g.get("meshcheck", "")))
                if g.get("could_not"):
                    s["could_not"].append((prog, name, key))
                ge, te = g.get("shortest_edge"), t.get("shortest_edge")
                if ge is not None and te is not None and ge < 0.5 * te:
                    s["small"].append((prog, name, key, ge, te))
    return s


def report(results, bounds, strategies, markdown):
    s = summarise(results, bounds, strategies)
    progs = [f"gdr-M{x}" for x in strategies]
    L = []
    if markdown:
        L.append("Geometric mean of gdr / Triangle triangle counts over the corpus "
                 f"({len(results)} inputs), and the largest ratio:")
        L.append("")
        L.append("| Program | " + " | ".join(f"{b:g}°" for b in bounds) + " |")
        L.append("|---|" + "---:|" * len(bounds))
        for prog in progs:
            cells = []
            for b in bounds:
                e = s["per_bound"].get((prog, f"{b:g}"))
                cells.append(f"{e['gm']:.3f}" if e else "–")
            L.append(f"| {prog} GM | " + " | ".join(cells) + " |")
            cells = []
            for b in bounds:
                e = s["per_bound"].get((prog, f"{b:g}"))
                cells.append(f"{e['max']:.2f} ({Path(e['max_input']).stem})" if e else "–")
            L.append(f"| {prog} max | " + " | ".join(cells) + " |")
        L.append("")
    else:
        for prog in progs:
            for b in bounds:
                e = s["per_bound"].get((prog, f"{b:g}"))
                if e:
                    L.append(f"{prog} q{b:g}: geometric mean {e['gm']:.3f} over {e['n']} inputs, "
                             f"max {e['max']:.3f} ({e['max_input']})")
    nmono_g = sum(1 for m in s["monotone"] if m[0] != "triangle")
    nmono_t = sum(1 for m in s["monotone"] if m[0] == "triangle")
    L.append(f"Monotonicity violations (weaker bound > 2% more triangles, bounds "
             f"{', '.join(f'{b:g}' for b in MONOTONE if b in bounds)}): gdr {nmono_g}, "
             f"Triangle {nmono_t}")
    L.append(f"Small-angle failures (gdr shortest edge < 0.5 x Triangle's): {len(s['small'])}; "
             f"'could not be made': {len(s['could_not'])}")
    L.append(f"Meshes rejected by meshcheck: {len(s['invalid'])}; gdr runs without a mesh "
             f"or with a non-zero exit: {len(s['failed'])}")
    if markdown:
        L.append("")
    for prog, name, weak, nw, strong, ns in s["monotone"]:
        L.append(f"- monotone: {prog} {name}: q{weak:g} {nw} > q{strong:g} {ns} "
                 f"({100.0 * (nw / ns - 1):+.1f}%)")
    for prog, name, key, ge, te in s["small"]:
        L.append(f"- small: {prog} {name} q{key}: shortest edge {ge:.3g}, Triangle's {te:.3g}")
    for prog, name, key in s["could_not"]:
        L.append(f"- could not be made: {prog} {name} q{key}")
    for prog, name, key, status, err in s["failed"]:
        L.append(f"- FAILED: {prog} {name} q{key}: status {status} {err}")
    for prog, name, key, text in s["invalid"]:
        first = " / ".join(ln.strip() for ln in text.strip().splitlines()[:3])
        L.append(f"- INVALID MESH: {prog} {name} q{key}: {first}")
    L.append("")
    def per_input(title, cell):
        """A table of one cell per input and bound."""
        L.append(title)
        L.append("")
        L.append("| Input | " + " | ".join(f"{b:g}°" for b in bounds) + " |")
        L.append("|---|" + "---:|" * len(bounds))
        for name, res in results.items():
            L.append(f"| {name} | " + " | ".join(cell(res[f"{b:g}"]) for b in bounds) + " |")

    def triangles(row):
        t = count(row["triangle"])
        gs = [count(row[p]) for p in progs]
        mark = ["*" if row[p].get("valid") is False or row[p].get("status") not in (0,)
                else "" for p in progs]
        text = " / ".join([str(t)] + [f"{g}{m}" for g, m in zip(gs, mark)])
        if t and gs[0]:
            text += f" ({gs[0] / t:.2f})"
        return text

    def grading(row):
        vals = [row[p].get("D") for p in ["triangle"] + progs]
        return " / ".join("–" if v is None else f"{v:.1f}" for v in vals)

    per_input("Triangles, " + " / ".join(["Triangle"] + progs) + " (ratio of the first gdr):",
              triangles)
    L.append("")
    per_input("Grading, max D = lfs/R over output vertices, Triangle / " + " / ".join(progs) +
              ":", grading)
    return "\n".join(L) + "\n", s


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--gdr", default=os.environ.get("GDR", str(REPO / "gdr")))
    ap.add_argument("--strategies", default="o")
    ap.add_argument("--switches", default="", help="extra switches for both programs, e.g. -Y")
    ap.add_argument("--bounds", default=BOUNDS)
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--json", type=Path, help="write the raw results here")
    ap.add_argument("--markdown", action="store_true")
    ap.add_argument("--quick", action="store_true",
                    help=f"only {', '.join(QUICK_INPUTS)} at {QUICK_BOUNDS}")
    ap.add_argument("--timeout", type=float, default=300.0, help="seconds per gdr run")
    ap.add_argument("inputs", nargs="*", type=Path)
    a = ap.parse_args()
    bounds_text = QUICK_BOUNDS if a.quick and a.bounds == BOUNDS else a.bounds
    bounds = [float(x) for x in bounds_text.split(",")]
    bounds = [int(b) if b.is_integer() else b for b in bounds]
    strategies = a.strategies.split(",")
    inputs = a.inputs or ([REPO / q for q in QUICK_INPUTS] if a.quick else corpus())
    inputs = [p.resolve() for p in inputs]
    gdr = Path(a.gdr).resolve()
    t0 = time.perf_counter()
    with concurrent.futures.ProcessPoolExecutor(max(1, a.jobs)) as pool:
        futs = {p: pool.submit(one_input, p, bounds, strategies, gdr, a.switches, a.timeout)
                for p in inputs}
        results = {name_of(p): f.result() for p, f in futs.items()}
    text, s = report(results, bounds, strategies, a.markdown)
    sys.stdout.write(text)
    sys.stdout.write(f"\n{len(inputs)} inputs, {len(bounds)} bounds, strategies "
                     f"{','.join(strategies)}: {time.perf_counter() - t0:.0f} s\n")
    if a.json:
        a.json.write_text(json.dumps({"gdr": str(gdr), "switches": a.switches,
                                      "bounds": bounds, "strategies": strategies,
                                      "results": results}, indent=1, sort_keys=True) + "\n")
    if s["invalid"] or s["failed"]:
        sys.stderr.write(f"size_table: {len(s['invalid'])} gdr meshes REJECTED by meshcheck, "
                         f"{len(s['failed'])} gdr runs FAILED (see above)\n")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
