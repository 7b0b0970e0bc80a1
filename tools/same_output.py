#!/usr/bin/env python3
"""same_output.py - do two gdr programs write the same bytes?

    tools/same_output.py OLD_GDR NEW_GDR [--quick] [--jobs 2] [--keep DIR]

For refactors and optimisations that must not change any mesh: runs both
programs on the same cases, each in its own fresh folder, and compares every
file they write (and their exit statuses) byte for byte.  Exit status 0 when
all agree, 1 with the differing cases listed.

The cases: every example input (examples/, examples/pslg, examples/mri,
/work/shared/inputs and /work/shared/regressions when present, Triangle's
sample inputs from the installed `triangle` package), each with a dozen
switch sets (plain, -e -n -v -o2 -A, -q at several angles, -a, the
strategies -Mc -Mr7 -Mg, -s, -D, -Y, -c, -j); -r runs that refine a mesh
written by OLD_GDR; and the generated families of tools/bench.py at a few
thousand to 10^5 vertices (star polygon, fractal coast, shoreline with
islands, nested contours with region seeds, hole and region grids, a
clustered point cloud, -r on Triangle's mesh of a shoreline).  --quick
leaves out the largest generated inputs.
"""

import argparse
import concurrent.futures
import hashlib
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
PY = sys.executable

POLY_SWITCHES = ["pQ", "peznQ", "pq20Q", "pq25aQ", "pq30eQ", "pq33Q", "pq20McQ", "pq20Mr7Q",
                 "pq30MgQ", "po2q20Q", "pAq25Q", "psq20Q", "psQ", "pDq20Q", "pYq25Q", "pcq20Q",
                 "pjq28a0.01Q", "pq30vQ"]
NODE_SWITCHES = ["Q", "eznQ", "q20Q", "q30Q", "q33Q", "q20McQ", "q25Mr7Q", "q30MgQ", "o2q20Q",
                 "cq25Q", "Dq20Q", "vQ"]
# (family, size, switch sets): tools/bench.py --child-generate makes them
GENERATED = [("polygon", 20000, ["pQ", "pq20Q"]), ("fractal", 20000, ["pQ", "pq30Q"]),
             ("shoreline", 20000, ["pQ", "pq20Q", "pq30Q", "psQ"]),
             ("contours", 20000, ["pAQ", "pAq30Q"]),
             ("holes", 2500, ["pQ", "pq30Q"]), ("regions", 2500, ["pAQ", "pAq25Q"]),
             ("cloud", 20000, ["Q", "q30Q"]),
             ("rmesh", 5000, ["rpq30a0.0001Q", "rq25Q"]),
             ("polygon", 200000, ["pQ"]), ("shoreline", 200000, ["pq20Q"]),
             ("holes", 40000, ["pQ"]), ("cloud", 200000, ["q30Q"])]
QUICK_MAX = 50000
MEMORY_LIMIT = 3 << 30
# the shrunk failures of /work/shared/regressions: some run until memory is
# gone with -q, so they are run without refinement only
REGRESSION_SWITCHES = ["pQ", "psQ", "pcQ"]


def inputs():
    ex = REPO / "examples"
    files = sorted(ex.glob("*.poly")) + sorted(ex.glob("*.node"))
    files += sorted((ex / "pslg").glob("*.poly")) + sorted((ex / "mri").glob("*.poly"))
    d = Path("/work/shared/inputs")
    files += sorted(d.glob("*.poly"))
    try:
        out = subprocess.run([PY, "-c", "import triangle, os; print(os.path.join("
                              "os.path.dirname(triangle.__file__), 'data'))"],
                             capture_output=True, text=True)
        data = Path(out.stdout.strip())
        for p in sorted(data.glob("*.poly")) + sorted(data.glob("*.node")):
            stem = p.name[:-len(p.suffix)]
            if "." in stem or (p.suffix == ".node" and (
                    (data / f"{stem}.poly").exists() or (data / f"{stem}.ele").exists())):
                continue
            files.append(p)
    except OSError:
        pass
    return files


def stage(src, folder):
    """Copy an input (and the .node beside a .poly) into folder."""
    folder.mkdir(parents=True, exist_ok=True)
    for ext in (src.suffix, ".node", ".ele", ".poly", ".area"):
        p = src.with_suffix(ext)
        if p.exists():
            shutil.copy(p, folder / p.name)
    return folder / src.name


def limit_memory():
    import resource
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))


def run_one(gdr, switches, name, folder, timeout=600):
    try:
        r = subprocess.run([gdr, "-" + switches, name], cwd=folder, capture_output=True,
                           timeout=timeout, preexec_fn=limit_memory)
        return r.returncode, r.stderr
    except subprocess.TimeoutExpired:
        return "timeout", b""


def mesh_set(files, stem):
    """The mesh of <stem>.node/.ele as sets: vertex coordinates, and
    triangles as sorted triples of corner coordinates (numbering-free)."""
    def rows(data):
        return [r.split() for r in data.decode().splitlines()
                if r.strip() and not r.lstrip().startswith("#")]
    node, ele = rows(files[stem + ".node"]), rows(files[stem + ".ele"])
    n = int(node[0][0])
    pts = {int(r[0]): (r[1], r[2]) for r in node[1:n + 1]}
    t = int(ele[0][0])
    tris = {tuple(sorted(pts[int(x)] for x in r[1:4])) for r in ele[1:t + 1]}
    return sorted(pts.values()), tris


def same_mesh(of, nf):
    """When bytes differ: are the meshes still the same, up to numbering?"""
    stems = {f[:-len(".ele")] for f in of if f.endswith(".ele")}
    verdicts = []
    for stem in sorted(stems):
        if stem + ".node" not in of or stem + ".node" not in nf:
            continue
        try:
            same = mesh_set(of, stem) == mesh_set(nf, stem)
        except (ValueError, KeyError, IndexError):
            continue
        verdicts.append("same mesh, other numbering" if same else "DIFFERENT MESH")
    return f" ({'; '.join(verdicts)})" if verdicts else ""


def compare(case, old, new, tmp):
    """Run one case with both programs; None if the same, else what differs."""
    src, switches, prep = case
    results = {}
    for tag, gdr in (("old", old), ("new", new)):
        folder = Path(tmp) / tag
        if folder.exists():
            shutil.rmtree(folder)
        inp = stage(src, folder)
        name = inp.name
        if prep:
            # -r of an example: refine the mesh OLD_GDR makes of it first
            code, _ = run_one(old, prep, name, folder)
            if code != 0:
                return None
            name = inp.name[:-len(inp.suffix)] + ".1"
            for ext in (".node", ".ele", ".poly"):
                p = folder / (name + ext)
                if p.exists():
                    shutil.copy(p, folder / ("in" + ext))
                    p.unlink()
            name = "in"
        before = set(os.listdir(folder))
        code, err = run_one(gdr, switches, name, folder)
        files = {f: hashlib.sha256((folder / f).read_bytes()).digest()
                 for f in set(os.listdir(folder)) - before}
        results[tag] = (code, err, files)
    (oc, oe, of), (nc, ne, nf) = results["old"], results["new"]
    label = f"{src} -{switches}" + (f" (after -{prep})" if prep else "")
    if oc != nc:
        return f"{label}: exit {oc} vs {nc}"
    if set(of) != set(nf):
        return f"{label}: files {sorted(of)} vs {sorted(nf)}"
    bad = [f for f in of if of[f] != nf[f]]
    verdict = None
    if bad:
        read = lambda tag: {f: (Path(tmp) / tag / f).read_bytes() for f in of
                            if f.endswith((".node", ".ele"))}
        verdict = f"{label}: {', '.join(sorted(bad))} differ" + same_mesh(read("old"),
                                                                          read("new"))
    elif oe != ne:
        verdict = f"{label}: messages differ (files the same)"
    shutil.rmtree(tmp, ignore_errors=True)
    return verdict


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--gen-dir", default=None,
                    help="where the generated inputs are kept between runs "
                         "(default: a temporary folder)")
    args = ap.parse_args()
    old, new = str(Path(args.old).resolve()), str(Path(args.new).resolve())
    cases = []
    for f in sorted(Path("/work/shared/regressions").glob("*.poly")):
        cases += [(f, s, None) for s in REGRESSION_SWITCHES]
    for f in inputs():
        sw = POLY_SWITCHES if f.suffix == ".poly" else NODE_SWITCHES
        cases += [(f, s, None) for s in sw]
        p = "p" if f.suffix == ".poly" else ""
        cases.append((f, f"r{p}q30Q", f"{p}q20Q"))
        cases.append((f, "rq25a0.5Q", f"{p}Q"))
    with tempfile.TemporaryDirectory() as tmp:
        gen = Path(args.gen_dir) if args.gen_dir else Path(tmp) / "gen"
        gen.mkdir(parents=True, exist_ok=True)
        for kind, n, sws in GENERATED:
            if args.quick and n > QUICK_MAX:
                continue
            stem = gen / f"{kind}-{n}"
            ext = ".ele" if kind == "rmesh" else ".node" if kind == "cloud" else ".poly"
            if not stem.with_suffix(ext).exists():
                subprocess.run([PY, str(REPO / "tools" / "bench.py"), "--child-generate",
                                kind, str(n), str(stem)], check=True)
            src = Path(str(stem) + (".node" if kind in ("cloud", "rmesh") else ".poly"))
            cases += [(src, s, None) for s in sws]
        print(f"{len(cases)} cases", flush=True)
        bad = []
        with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
            futs = [pool.submit(compare, c, old, new, os.path.join(tmp, f"c{i}"))
                    for i, c in enumerate(cases)]
            for fut in futs:
                d = fut.result()
                if d:
                    bad.append(d)
                    print("DIFFERS:", d, flush=True)
    print(f"{len(cases) - len(bad)} of {len(cases)} cases the same")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
