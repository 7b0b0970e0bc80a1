"""The manual, the README and the examples must not rot.

- man/gdr.1 lints clean with `mandoc -Tlint -Wwarning`;
- every gdr command in the manual's EXAMPLES section that meshes a file from
  examples/ runs (in a scratch copy of the tree) with exit status 0, and every
  mesh it writes passes tools/meshcheck, with the -q angle and -a area bounds
  the command asked for;
- the manual lists Triangle's switches in Triangle's order, then gdr's own,
  and says "Not implemented yet" for exactly the switches that `gdr -h`
  marks "(not yet)"; the README's switch table says the same;
- PLACEMENT STRATEGIES lists exactly the letters `gdr -h` gives for -M, and
  gdr takes c, o and r and refuses z and g with exit status 6;
- the keys the manual gives for --stats are exactly those gdr writes;
- tools/make_examples.py regenerates examples/*.node byte for byte, and the
  examples stay small;
- the "Mesh quality statistics" that `gdr -V` prints agree with figures
  recomputed here from the mesh gdr wrote.
"""

import json
import math
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import REPO, meshcheck, need, read_ele, read_node, run_gdr

MAN = REPO / "man" / "gdr.1"
README = REPO / "README.md"
EXAMPLES = REPO / "examples"

# Triangle 1.6's switches in the order of its documentation, then gdr's own.
TRIANGLE_ORDER = ["p", "r", "q", "a", "u", "A", "c", "D", "j", "e", "v", "n", "g",
                  "B", "P", "N", "E", "I", "O", "X", "z", "o2", "Y", "S", "i", "F",
                  "l", "s", "C", "Q", "V", "h"]
GDR_OWN = ["d", "M"]


# -- helpers -------------------------------------------------------------------

def man_sections():
    """{section name: [source lines]} of the mdoc source."""
    sections, name = {}, None
    for line in MAN.read_text().splitlines():
        if line.startswith(".Sh "):
            name = line[4:].strip()
            sections[name] = []
        elif name is not None:
            sections[name].append(line)
    return sections


def man_switches():
    """[(switch, paragraph text)] of the SWITCHES section, in order: an item is
    `.It Fl <switch>...` and runs to the next `.It` or the end of its list."""
    items, current = [], None
    for line in man_sections()["SWITCHES"]:
        m = re.match(r"\.It Fl (\w+)(?!@)", line)
        if m:
            current = [m.group(1), []]
            items.append(current)
        elif line.startswith((".It", ".El")):
            current = None
        elif current is not None:
            current[1].append(line)
    out = []
    for token, text in items:
        # "-o2" is the switch o2; every other item is one letter, maybe with
        # its argument glued on in the source (".It Fl q Ns Op Ar angle").
        switch = token if token == "o2" else token[0]
        out.append((switch, " ".join(text)))
    return out


def usage_status(gdr_binary):
    """{switch letter: True if `gdr -h` marks it "(not yet)"}."""
    proc = run_gdr(["-h"], cwd=REPO, binary=gdr_binary)
    assert proc.returncode == 0, proc.stderr
    status = {}
    for line in proc.stdout.splitlines():
        m = re.match(r"  -(\w)", line)
        if m:
            status[m.group(1)] = line.rstrip().endswith("(not yet)")
    assert len(status) >= len(TRIANGLE_ORDER) + len(GDR_OWN) - 1, proc.stdout
    return status


def letter(switch):
    return switch[0]


def example_commands():
    """The `.Dl gdr ...` lines of EXAMPLES that name a file in examples/."""
    cmds = []
    for line in man_sections()["EXAMPLES"]:
        if line.startswith(".Dl gdr "):
            args = shlex.split(line[len(".Dl gdr "):])
            if any(a.startswith("examples/") for a in args):
                cmds.append(args)
    return cmds


def switch_letters(args):
    """The switch arguments of a command (not the long options), joined."""
    return "".join(a[1:] for a in args if a.startswith("-") and not a.startswith("--"))


def input_node(args, arg):
    """The .node file whose points must all be in the mesh, and whose convex
    hull is its domain: the input of a point set (for -r: base.node).  None
    for a PSLG (-p): its domain is not a hull."""
    if "p" in switch_letters(args) or arg.endswith(".poly"):
        return None
    return arg if arg.endswith(".node") else arg + ".node"


# A number as the switch parser reads it ("0.5", ".5", "1e-5"; an 'e' without
# a digit after it is the next switch).
NUMBER = r"(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"


def bounds(args):
    """meshcheck options for the bounds a command asks for: --min-angle for
    -q (20 when bare), --max-area for -a<area>.  No letter but q is a q, and
    no letter but a an a, in a switch string (the strategies are c o r z g)."""
    letters = switch_letters(args)
    opts = []
    m = re.search(r"q(" + NUMBER + ")?", letters)
    if m:
        opts += ["--min-angle", m.group(1) or "20"]
    m = re.search(r"a(" + NUMBER + ")", letters)
    if m:
        opts += ["--max-area", m.group(1)]
    return opts


# -- the manual ----------------------------------------------------------------

def test_man_page_lints_clean():
    mandoc = need("mandoc", "the manual is linted with mandoc",
                  "apt-get install mandoc")
    proc = subprocess.run([str(mandoc), "-Tlint", "-Wwarning", str(MAN)],
                          capture_output=True, text=True)
    # mandoc may complain about the system's mandoc.db, which is not ours.
    messages = [line for line in (proc.stdout + proc.stderr).splitlines()
                if line.strip() and "mandoc.db" not in line]
    assert not messages, "\n".join(messages)
    assert proc.returncode == 0


def test_man_page_has_the_sections():
    names = list(man_sections())
    for want in ["NAME", "SYNOPSIS", "DESCRIPTION", "ALGORITHM", "SWITCHES",
                 "PLACEMENT STRATEGIES", "FILE FORMATS", "OUTPUT NAMING",
                 "EXIT STATUS", "EXAMPLES", "DIAGNOSTICS", "ROBUSTNESS",
                 "DIFFERENCES FROM TRIANGLE", "SEE ALSO", "AUTHORS"]:
        assert want in names, f"section {want} is missing"


def test_man_page_lists_every_switch_in_triangles_order():
    listed = [s for s, _ in man_switches()]
    assert listed == TRIANGLE_ORDER + GDR_OWN


def test_man_page_status_agrees_with_usage(gdr):
    status = usage_status(gdr)
    wrong = []
    for switch, text in man_switches():
        says_not_yet = "Not implemented yet" in text
        if says_not_yet != status[letter(switch)]:
            wrong.append(f"-{switch}: manual says {'not ' if not says_not_yet else ''}"
                         f"'Not implemented yet', gdr -h says "
                         f"{'(not yet)' if status[letter(switch)] else 'implemented'}")
    assert not wrong, "\n".join(wrong)


def test_man_page_exit_statuses_match_the_header():
    header = (REPO / "include" / "gdr.h").read_text()
    body = re.search(r"enum gdr_status \{(.*?)\};", header, re.S).group(1)
    codes = {int(v) for v in re.findall(r"GDR_\w+ = (\d+)", body)}
    text = "\n".join(man_sections()["EXIT STATUS"])
    listed = {int(v) for v in re.findall(r"^\.It (\d+)$", text, re.M)}
    assert listed == codes


def test_man_page_examples_run(gdr, tmp_path):
    cmds = example_commands()
    assert len(cmds) >= 5, "EXAMPLES should show several commands on examples/"
    shutil.copytree(EXAMPLES, tmp_path / "examples")
    folder = tmp_path / "examples"
    for args in cmds:
        before = {p: p.stat().st_mtime_ns for p in folder.iterdir()}
        proc = run_gdr(args, cwd=tmp_path, timeout=60)
        assert proc.returncode == 0, f"gdr {shlex.join(args)}\n{proc.stderr}"
        written = [p for p in folder.iterdir()
                   if p not in before or p.stat().st_mtime_ns != before[p]]
        inp = next(a for a in args if a.startswith("examples/"))
        points = input_node(args, inp)
        opts = bounds(args)
        if points is not None:
            points = tmp_path / points
            opts += ["--points", points]
        for ele in sorted(p for p in written if p.suffix == ".ele"):
            node = ele.with_suffix(".node")
            if not node.exists():
                node = points   # -N: the triangles index the input's vertices
            meshcheck((node, ele), *opts, cwd=tmp_path)


def test_example_bounds_are_read_right():
    assert bounds(["-Qpq30a0.005e", "x.poly"]) == ["--min-angle", "30", "--max-area", "0.005"]
    assert bounds(["-pqV", "x.poly"]) == ["--min-angle", "20"]
    assert bounds(["-Qrpqa1e-3", "--stats=s.json", "x"]) == ["--min-angle", "20",
                                                             "--max-area", "1e-3"]
    assert bounds(["-a", "-Mr7", "x"]) == []
    assert input_node(["-Qpq", "examples/gear.poly"], "examples/gear.poly") is None
    assert input_node(["-rQCe", "examples/spiral.1"], "examples/spiral.1") == \
        "examples/spiral.1.node"


# -- placement strategies and --stats ------------------------------------------

def section_items(section, macro):
    """The first words of the `.It <macro> ...` lines of a section."""
    items = []
    for line in man_sections()[section]:
        m = re.match(r"\.It " + macro + r" (\w+)((?: , \w+)*)", line)
        if m:
            items.append(m.group(1))
            items += re.findall(r"\w+", m.group(2))
    return items


def test_man_page_lists_the_strategies(gdr, tmp_path):
    listed = section_items("PLACEMENT STRATEGIES", "Cm")
    proc = run_gdr(["-h"], cwd=REPO, binary=gdr)
    line = next(ln for ln in proc.stdout.splitlines() if ln.startswith("  -M"))
    # "s: c, o, r[seed], z, g, @FILE.so, default o" (strategy_list.h)
    letters, default = line.split(":", 1)[1].rsplit("default", 1)
    usage = re.findall(r"\b([a-z])\b(?:\[seed\])?(?=,)", letters)
    assert default.strip() in usage, line
    assert sorted(listed) == sorted(usage), (listed, line)
    shutil.copy(EXAMPLES / "gear.poly", tmp_path)
    # a zone for -Mz: a line across the gear
    (tmp_path / "line.zone").write_text("zone 0.05\n2\n-2 0.1\n2 0.1\n")
    for letter in listed:
        if letter == "z":
            proc = run_gdr(["-Qpq", "-Mz", "gear.poly"], cwd=tmp_path, timeout=60)
            assert proc.returncode == 1, proc.stderr
            assert "-Mz needs a boundary zone" in proc.stderr
            assert not (tmp_path / "gear.1.ele").exists()
        args = ["--zone=line.zone"] if letter == "z" else []
        proc = run_gdr(["-Qpq", f"-M{letter}", *args, "gear.poly"], cwd=tmp_path, timeout=60)
        assert proc.returncode == 0, proc.stderr
        meshcheck(tmp_path / "gear.1", "--poly", tmp_path / "gear.poly", "--min-angle", "20",
                  cwd=tmp_path)
        (tmp_path / "gear.1.ele").unlink()


def stats_keys_in_manual():
    """(top-level keys, keys of "seconds") that the --stats paragraph gives."""
    lines = man_sections()["SWITCHES"]
    start = next(i for i, ln in enumerate(lines) if ln.startswith(".It Fl -stats"))
    end = next(i for i in range(start + 1, len(lines)) if lines[i].startswith(".It Fl -lens"))
    keys, seconds, in_seconds = [], [], False
    for line in lines[start:end]:
        if line.startswith(".It Li "):
            names = re.findall(r"[a-z_0-9]+", line[len(".It Li "):])
            keys += names
            in_seconds = names == ["seconds"]
        elif line.startswith(".It") or line.startswith(".El"):
            in_seconds = False
        elif in_seconds and line.startswith(".Li "):
            seconds += re.findall(r"[a-z_0-9]+", line[len(".Li "):])
    return keys, seconds


def test_man_page_gives_the_stats_keys(gdr, tmp_path):
    keys, seconds = stats_keys_in_manual()
    shutil.copy(EXAMPLES / "gear.poly", tmp_path)
    proc = run_gdr(["-Qpq", "--stats=-", "gear.poly"], cwd=tmp_path, timeout=60)
    assert proc.returncode == 0, proc.stderr
    data = json.loads(proc.stdout)
    assert sorted(keys) == sorted(data), \
        f"manual: {sorted(set(keys) - set(data))} not written; " \
        f"written: {sorted(set(data) - set(keys))} not in the manual"
    assert sorted(seconds) == sorted(data["seconds"])


# -- the README ----------------------------------------------------------------

def readme_switch_rows():
    """[(switch, status cell)] of the README's switch table."""
    rows = []
    for line in README.read_text().splitlines():
        m = re.match(r"\|\s*`-(\w+)[^`]*`\s*\|.*\|\s*([^|]+?)\s*\|\s*$", line)
        if m:
            token = m.group(1)
            rows.append((token if token == "o2" else token[0], m.group(2)))
    return rows


def test_readme_switch_table_agrees_with_usage(gdr):
    status = usage_status(gdr)
    rows = readme_switch_rows()
    assert [s for s, _ in rows] == TRIANGLE_ORDER + GDR_OWN
    wrong = [f"-{s}: README says '{cell}'" for s, cell in rows
             if cell.lower().startswith("not yet") != status[letter(s)]]
    assert not wrong, "\n".join(wrong)


def usage_long_options(gdr_binary):
    """The long options `gdr -h` lists, in its order (without the "--")."""
    out = subprocess.run([str(gdr_binary), "-h"], capture_output=True, text=True,
                         timeout=30).stdout
    assert "\nlong options:\n" in out, out
    return [re.match(r"  --([a-z-]+)", ln).group(1)
            for ln in out.split("\nlong options:\n")[1].splitlines() if ln.startswith("  --")]


def test_long_options_agree_with_usage_manual_and_readme(gdr):
    """-h, the manual's .It Fl -name items and the README's option table list
    the same long options, and each one -h lists is accepted by the parser."""
    listed = usage_long_options(gdr)
    assert len(listed) == 16 and len(set(listed)) == len(listed), listed
    man = re.findall(r"^\.It Fl -([a-z-]+)", MAN.read_text(), re.M)
    assert sorted(set(man)) == sorted(listed), (man, listed)
    table = README.read_text().split("| `--stats=FILE`")[1].split("\n\n")[0]
    readme = set(re.findall(r"`--([a-z-]+)", "`--stats=FILE`" + table))
    assert readme == set(listed), (sorted(readme), listed)
    out = subprocess.run([str(gdr), "--frobnicate"], capture_output=True, text=True, timeout=30)
    assert out.returncode == 1 and "unknown option --frobnicate" in out.stderr
    for name in listed:
        out = subprocess.run([str(gdr), f"--{name}"], capture_output=True, text=True, timeout=30)
        assert "unknown option" not in out.stderr, (name, out.stderr)


# -- the examples --------------------------------------------------------------

def test_examples_are_reproducible(tmp_path):
    proc = subprocess.run([sys.executable, str(REPO / "tools" / "make_examples.py"),
                           "--out", str(tmp_path)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    made = sorted(p.name for p in tmp_path.glob("*.node"))
    committed = sorted(p.name for p in EXAMPLES.glob("*.node"))
    assert made == committed
    for name in made:
        assert (tmp_path / name).read_bytes() == (EXAMPLES / name).read_bytes(), \
            f"examples/{name} differs from what tools/make_examples.py writes"
    total = sum((EXAMPLES / n).stat().st_size for n in committed)
    assert total < 100_000, f"examples/*.node hold {total} bytes"


@pytest.mark.parametrize("name", ["spiral", "lattice", "circle", "random1000", "clusters"])
def test_example_meshes_check(gdr, tmp_path, name):
    shutil.copy(EXAMPLES / f"{name}.node", tmp_path)
    proc = run_gdr(["-QC", f"{name}.node"], cwd=tmp_path, timeout=60)
    assert proc.returncode == 0, proc.stderr
    meshcheck(tmp_path / f"{name}.1", "--points", tmp_path / f"{name}.node", cwd=tmp_path)


# -- the statistics of -V --------------------------------------------------------

ASPECT_UPPER = [1.5, 2, 2.5, 3, 4, 6, 10, 15, 25, 50, 100, 300, 1000, 10000, 100000]


def quality(points, tris):
    """The figures of src/stats.c, recomputed with its documented rules."""
    q = {"area": [], "edge": [], "alt2": [], "aspect2": [], "angle": [],
         "ahist": [0] * 16, "thist": [0] * 18}
    for t in tris:
        p = [points[v] for v in t[:3]]
        len2 = [(p[(k + 1) % 3][0] - p[k][0]) ** 2 + (p[(k + 1) % 3][1] - p[k][1]) ** 2
                for k in range(3)]
        cross = abs((p[0][0] - p[2][0]) * (p[1][1] - p[2][1]) -
                    (p[0][1] - p[2][1]) * (p[1][0] - p[2][0]))
        longest2 = max(len2)
        alt2 = cross * cross / longest2
        aspect2 = longest2 / alt2
        q["area"].append(0.5 * cross)
        q["edge"] += [math.sqrt(x) for x in len2]
        q["alt2"].append(alt2)
        q["aspect2"].append(aspect2)
        q["ahist"][next((i for i, u in enumerate(ASPECT_UPPER) if aspect2 <= u * u), 15)] += 1
        for k in range(3):
            a, b, c = p[k], p[(k + 1) % 3], p[(k + 2) % 3]
            ux, uy, vx, vy = b[0] - a[0], b[1] - a[1], c[0] - a[0], c[1] - a[1]
            dot = ux * vx + uy * vy
            deg = 90.0 if dot == 0 else math.degrees(math.atan2(abs(ux * vy - uy * vx), dot))
            i = next((i for i in range(17) if deg <= 10 * (i + 1)), 17)
            i = min(i, 8) if dot >= 0 else max(i, 9)
            q["angle"].append(deg)
            q["thist"][i] += 1
    return q


def parse_block(text):
    """Figures and histograms of a printed "Mesh quality statistics" block."""
    start = text.index("Mesh quality statistics:")
    block = text[start:]
    num = r"([-+0-9.e]+|inf)"

    def figure(label):
        return float(re.search(re.escape(label) + r":\s+" + num, block).group(1))

    ahist, thist = [0] * 16, [0] * 18
    lines = block.splitlines()
    i = lines.index("  Triangle aspect ratio histogram:")
    for r in range(8):
        left, right = lines[i + 1 + r].split("|")
        ahist[r] = int(left.split(":")[1])
        ahist[r + 8] = int(right.split(":")[1])
    i = lines.index("  Angle histogram:")
    for r in range(9):
        left, right = lines[i + 1 + r].split("|")
        thist[r] = int(left.split(":")[1])
        thist[r + 9] = int(right.split(":")[1])
    return {
        "smallest_area": figure("Smallest area"), "largest_area": figure("Largest area"),
        "shortest_edge": figure("Shortest edge"), "longest_edge": figure("Longest edge"),
        "shortest_altitude": figure("Shortest altitude"),
        "largest_aspect": figure("Largest aspect ratio"),
        "smallest_angle": figure("Smallest angle"), "largest_angle": figure("Largest angle"),
        "ahist": ahist, "thist": thist,
    }


def g5(x):
    return float(f"{x:.5g}")


@pytest.mark.parametrize("name", ["spiral", "lattice", "random1000", "clusters"])
def test_verbose_quality_block_matches_the_mesh(gdr, tmp_path, name):
    shutil.copy(EXAMPLES / f"{name}.node", tmp_path)
    proc = run_gdr(["-V", f"{name}.node"], cwd=tmp_path, timeout=60)
    assert proc.returncode == 0, proc.stderr
    got = parse_block(proc.stdout + proc.stderr)   # -V writes to stderr today
    _, points, _, _ = read_node(tmp_path / f"{name}.1.node")
    tris = read_ele(tmp_path / f"{name}.1.ele")
    q = quality(points, tris)
    want = {
        "smallest_area": g5(min(q["area"])), "largest_area": g5(max(q["area"])),
        "shortest_edge": g5(min(q["edge"])), "longest_edge": g5(max(q["edge"])),
        "shortest_altitude": g5(math.sqrt(min(q["alt2"]))),
        "largest_aspect": g5(math.sqrt(max(q["aspect2"]))),
        "smallest_angle": g5(min(q["angle"])), "largest_angle": g5(max(q["angle"])),
        "ahist": q["ahist"], "thist": q["thist"],
    }
    assert got == want
    assert sum(got["thist"]) == 3 * len(tris)
