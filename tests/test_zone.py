"""The boundary-zone strategy (-Mz, --zone=SPEC) and its two zone readers.

The measurement (tools/zone_figures.py, computed independently of gdr's zone
code) meshes examples/mri/head.poly with -Mc and with -Mz at the same angle and
area bounds and checks the direction the paper's Fig. 1.1 promises: more
vertices inside the zone, and fewer mesh edges that cross the zone's centre
line (band.zone's polyline, from which slice.pgm was drawn).  Every mesh is
validated with tools/meshcheck.  Then the readers' error messages, the P2 / P5 /
16-bit equivalence, segments touching a zone, and determinism.
"""

import sys
from pathlib import Path

import pytest

from conftest import REPO, describe, meshcheck, need_gdr, run_gdr

sys.path.insert(0, str(REPO / "tools"))
import zone_figures as zf  # noqa: E402

NINPUT = 96   # head.poly's vertices
AREA = 0.004


@pytest.fixture
def mri(tmp_path):
    zf.copy_example(tmp_path)
    return tmp_path


@pytest.fixture(scope="module")
def measured(tmp_path_factory):
    """figures(angle, strategy, kind), each mesh made and validated once (an
    -Mc mesh serves both kinds of zone)."""
    work = tmp_path_factory.mktemp("mri")
    zf.copy_example(work)
    cache = {}

    def figures(angle, strategy, kind):
        key = (angle, strategy, kind if strategy == "z" else "")
        if key not in cache:
            proc, base = zf.run(need_gdr(), work, angle, AREA, strategy, kind)
            assert proc.returncode == 0, describe(proc)
            meshcheck(base, "--poly", work / "head.poly", "--min-angle", angle, "-q")
            mesh = work / f"{angle}{strategy}{key[2]}"
            for ext in ("node", "ele"):
                (work / f"head.1.{ext}").replace(f"{mesh}.{ext}")
            cache[key] = (mesh, {})
        mesh, done = cache[key]
        if kind not in done:
            done[kind] = zf.figures(mesh, NINPUT, kind)
        return done[kind]
    return figures


# Which count of crossings each kind is judged by (tools/zone_figures.py):
# "crossings" counts an edge whose interior meets the centre line farther than
# 1e-9 of the domain's size from both its ends (nearer is rounding: the edge
# ends on the line, it does not cut across it); "crossings_pixel" the same
# with half a pixel of slice.pgm (0.0025), as the image knows the line only
# to its pixels: gdr finds the image's ridge to within ~0.16 pixel (median),
# not to within rounding.  Both counts are the same metric for -Mc and -Mz.
METRIC = {"line": "crossings", "pgm": "crossings_pixel"}

# Measured, -Mc -> -Mz at -a0.004 (tools/zone_figures.py; with the
# shortest-edge-first refinement queue of session 3):
#   share of Steiner vertices in the zone (pgm / line), crossings (pgm pixel / line):
#   q10: 3.1 -> 7.2% / 2.9 -> 6.9%,  114 -> 48 / 118 -> 31
#   q15: 2.8 -> 6.7% / 2.5 -> 6.2%,  111 -> 72 / 118 -> 58
#   q25: 2.5 -> 7.3% / 2.5 -> 7.0%,  104 -> 44 / 114 -> 33
#   q30: 2.4 -> 7.1% / 2.4 -> 7.2%,  112 -> 57 / 118 -> 28
# so shares at least 2.3x and crossings at most 0.65x (pgm) / 0.49x (line).
@pytest.mark.parametrize("kind,crossing_factor", [("pgm", 0.75), ("line", 0.6)])
@pytest.mark.parametrize("angle", [10, 15, 25, 30])
def test_more_vertices_in_the_zone_fewer_edges_across_the_line(measured, kind, angle,
                                                              crossing_factor):
    c = measured(angle, "c", kind)
    z = measured(angle, "z", kind)
    report = f"-Mc {c}\n-Mz {z}"
    assert z["share_steiner"] >= 1.5 * c["share_steiner"], report
    metric = METRIC[kind]
    assert z[metric] <= crossing_factor * c[metric], report
    if kind == "line":
        # -Mz's points on a polyline are its vertices, exactly: the raw count
        # (no tolerance at all) falls as much
        assert z["raw"] <= crossing_factor * c["raw"], report
    # the mesh does not grow for it
    assert z["steiner"] <= 1.1 * c["steiner"], report


@pytest.mark.parametrize("kind", ["pgm", "line"])
def test_at_20_degrees_the_extended_region_reaches_the_line(measured, kind):
    """At -q20 the paper's selection circle is 2% of the circumradius, too
    small for -Mz to matter (gdr 0.1: crossings 99 -> 106 for the image, 99 ->
    102 for the polylines); the extended region E(t) reaches most of the way
    to the shortest edge, and -Mz now puts edges on the line instead of across
    it: fewer crossings than -Mc (measured 99 -> 93 pixel crossings, 120 ->
    108 crossings), with a few more Steiner points.  The share of Steiner
    points in the zone falls a little (4.0 -> 3.5%, 3.5 -> 3.0%): documented,
    not hidden."""
    c = measured(20, "c", kind)
    z = measured(20, "z", kind)
    assert z[METRIC[kind]] < c[METRIC[kind]], f"{c}\n{z}"
    assert z["steiner"] <= 1.05 * c["steiner"], f"{c}\n{z}"
    assert z["share_steiner"] >= 0.8 * c["share_steiner"], f"{c}\n{z}"


@pytest.mark.parametrize("spec", [zf.PGM_SPEC, zf.LINE_SPEC])
def test_deterministic(mri, spec):
    outs = []
    for k in range(2):
        proc = run_gdr(["-Qpq15a0.006Mz", "--zone=" + spec, "head.poly"], mri)
        assert proc.returncode == 0, describe(proc)
        outs.append(((mri / "head.1.node").read_bytes(), (mri / "head.1.ele").read_bytes()))
    assert outs[0] == outs[1]
    meshcheck(mri / "head.1", "--poly", mri / "head.poly", "--min-angle", 15, "-q")


def test_example_files_are_what_the_generator_writes(tmp_path):
    import subprocess
    subprocess.run([sys.executable, str(REPO / "tools" / "make_mri.py"), "--out", str(tmp_path)],
                   check=True, timeout=120)
    for name in ("head.poly", "slice.pgm", "band.zone"):
        assert (tmp_path / name).read_bytes() == (zf.MRI / name).read_bytes(), name
    assert (zf.MRI / "slice.pgm").stat().st_size <= 300_000


# -- small inputs for the readers ------------------------------------------------

SQUARE = """4 2 0 0
1 0 0
2 1 0
3 1 1
4 0 1
4 0
1 1 2
2 2 3
3 3 4
4 4 1
0
"""


def band_pixels(w=16, h=16, maxval=255):
    """A vertical dark band at columns 5-6 of a 16 x 16 image: x in [5/16, 7/16]
    of the unit square, off the square's symmetry lines."""
    return [[0 if 5 <= i <= 6 else maxval for i in range(w)] for _ in range(h)]


def write_p5(path, rows, maxval=255, comment=True):
    h, w = len(rows), len(rows[0])
    head = "P5\n" + ("# a comment\n" if comment else "") + f"{w} {h}\n{maxval}\n"
    if maxval > 255:
        body = b"".join(v.to_bytes(2, "big") for r in rows for v in r)
    else:
        body = bytes(v for r in rows for v in r)
    Path(path).write_bytes(head.encode() + body)


def write_p2(path, rows, maxval=255):
    h, w = len(rows), len(rows[0])
    lines = ["P2", "# ascii", f"{w} {h}", str(maxval)] + [" ".join(map(str, r)) for r in rows]
    Path(path).write_text("\n".join(lines) + "\n")


def mesh_square(tmp_path, spec, switches="-Qpq10a0.01Mz"):
    (tmp_path / "sq.poly").write_text(SQUARE)
    return run_gdr([switches, "--zone=" + spec, "sq.poly"], tmp_path)


def test_p2_p5_and_16_bit_give_the_same_mesh(tmp_path):
    rows = band_pixels()
    write_p5(tmp_path / "a.pgm", rows)
    write_p2(tmp_path / "b.pgm", rows)
    write_p5(tmp_path / "c.pgm", [[v * 257 for v in r] for r in rows], maxval=65535)
    meshes = []
    for name in ("a", "b", "c"):
        proc = mesh_square(tmp_path, f"{name}.pgm@0,0,1,1")
        assert proc.returncode == 0, describe(proc)
        meshcheck(tmp_path / "sq.1", "--poly", tmp_path / "sq.poly", "--min-angle", 10, "-q")
        text = (tmp_path / "sq.1.node").read_text()
        meshes.append([ln for ln in text.splitlines() if not ln.startswith("#")])
    assert meshes[0] == meshes[1] == meshes[2]
    # the band is x in [5/16, 7/16]: -Mz puts Steiner points there
    pts = zf.read_node(tmp_path / "sq.1.node")[4:]
    inside = ((pts[:, 0] >= 5 / 16) & (pts[:, 0] <= 7 / 16)).mean()
    proc = run_gdr(["-Qpq10a0.01Mc", "sq.poly"], tmp_path)
    assert proc.returncode == 0, describe(proc)
    cpts = zf.read_node(tmp_path / "sq.1.node")[4:]
    cinside = ((cpts[:, 0] >= 5 / 16) & (cpts[:, 0] <= 7 / 16)).mean()
    assert inside > 1.3 * cinside, (inside, cinside)


def test_zone_across_the_boundary_segments(tmp_path):
    """A zone polyline that crosses the domain's boundary: segment splits
    (the strategy's segment callback) stay valid, at 10 and at 20 degrees."""
    (tmp_path / "z.zone").write_text("# a slanted line through the square\nzone 0.03\n"
                                     "2\n-0.5 0.2\n1.5 0.9\n")
    for switches in ("-Qpq10a0.005Mz", "-Qpq20a0.005Mz", "-QpYq30Mz"):
        proc = mesh_square(tmp_path, "z.zone", switches)
        assert proc.returncode == 0, describe(proc)  # every bound met, no guard or cap
        angle = switches.split("q")[1].split("a")[0].split("M")[0]
        meshcheck(tmp_path / "sq.1", "--poly", tmp_path / "sq.poly", "--min-angle",
                  angle, "-q")


# -- errors ------------------------------------------------------------------------

def expect_error(tmp_path, spec, status, *texts, switches="-Qpq10Mz"):
    proc = mesh_square(tmp_path, spec, switches)
    assert proc.returncode == status, describe(proc)
    assert proc.stderr.startswith("gdr: "), describe(proc)
    for t in texts:
        assert t in proc.stderr, describe(proc)
    assert not (tmp_path / "sq.1.ele").exists()


def test_mz_without_a_zone_says_how_to_give_one(tmp_path):
    (tmp_path / "sq.poly").write_text(SQUARE)
    proc = run_gdr(["-Qpq10Mz", "sq.poly"], tmp_path)
    assert proc.returncode == 1, describe(proc)
    assert ("gdr: -Mz needs a boundary zone: --zone=IMAGE.pgm@x0,y0,x1,y1 or "
            "--zone=FILE.zone (see gdr(1))") in proc.stderr


@pytest.mark.parametrize("content,texts", [
    (b"P6\n2 2\n255\n" + bytes(12), ["bad.pgm:1:", "P6", "greyscale"]),
    (b"GIF89a", ["bad.pgm:1:", "not a PGM"]),
    (b"P5\n# huge\n100000 100000\n255\n", ["bad.pgm:3:", "10000000000 pixels",
                                         "at most 67108864"]),
    (b"P5\n4 4\n255\n" + bytes(10), ["bad.pgm:", "10 of the 16 pixels", "truncated"]),
    (b"P5\n2 1\n0\n\x00\x00", ["maxval", "less than 1"]),
    (b"P5\n2 1\n70000\n" + bytes(4), ["maxval", "at most 65535"]),
    (b"P5\n2 1\n100\n\x00\xc8", ["pixel (row 0, column 1) is 200", "maxval 100"]),
    (b"P5\n2 1\n255\n\x00\x00extra", ["data follows the last pixel"]),
    (b"P5\nx 1\n255\n", ["bad.pgm:2:", "width is not a whole number"]),
    (b"P2\n2 2\n255\n0 1\n2\n", ["bad.pgm:5:", "3 of the 4 pixels", "truncated"]),
    (b"P2\n2 1\n255\n0 300\n", ["value of pixel (row 0, column 1)", "at most 255"]),
    (b"P2\n2 1\n255\n0 9x\n", ["bad.pgm:4:", "followed by 'x'"]),
    (b"P2\n2 1\n255\n200 200\n", ["no pixel is darker", "zone is empty"]),
])
def test_bad_pgm(tmp_path, content, texts):
    (tmp_path / "bad.pgm").write_bytes(content)
    expect_error(tmp_path, "bad.pgm@0,0,1,1", 2, *texts)


@pytest.mark.parametrize("content,texts", [
    ("", ["bad.zone:1:", "no header line"]),
    ("zone\n", ["bad.zone:1:", "zone <half-width>"]),
    ("zone -1\n2\n0 0\n1 1\n", ["bad.zone:1:", "half-width \"-1\" is not a positive number"]),
    ("zone 0.1\n", ["bad.zone:1:", "lists no polyline"]),
    ("# c\nzone 0.1\n3\n0 0\n1 1\n", ["bad.zone:5:", "ends after 2 of the 3 points"]),
    ("zone 0.1\n2\n0 0 0\n1 1\n", ["bad.zone:3:", "3 fields"]),
    ("zone 0.1\n2 open\n0 0\n1 1\n", ["bad.zone:2:", "\"<points> closed\""]),
    ("zone 0.1\n2\n0 zero\n1 1\n", ["bad.zone:3:", "y coordinate \"zero\" is not a number"]),
    ("zone 0.1\n0\n", ["bad.zone:2:", "no points"]),
    ("P2\n2 2\n255\n0 0 0 0\n", ["bad.zone:1:", "--zone=IMAGE.pgm@x0,y0,x1,y1"]),
])
def test_bad_zone_file(tmp_path, content, texts):
    (tmp_path / "bad.zone").write_text(content)
    expect_error(tmp_path, "bad.zone", 2, *texts)


@pytest.mark.parametrize("spec,texts", [
    ("img.pgm@0,0,1", ["world rectangle as four numbers"]),
    ("img.pgm@0,0,1,1,2", ["world rectangle as four numbers"]),
    ("img.pgm@1,0,0,1", ["x1 > x0"]),
    ("img.pgm@0,0,1,1@t=2", ["threshold t= must be a number in (0, 1]"]),
    ("img.pgm@t=0.5", ["needs its world rectangle"]),
    ("@0,0,1,1", ["no image file name"]),
])
def test_bad_spec(tmp_path, spec, texts):
    write_p5(tmp_path / "img.pgm", band_pixels())
    expect_error(tmp_path, spec, 1, *texts, "--zone=IMAGE.pgm@x0,y0,x1,y1")


def test_missing_files(tmp_path):
    expect_error(tmp_path, "none.pgm@0,0,1,1", 4, "cannot open none.pgm")
    expect_error(tmp_path, "none.zone", 4, "cannot open none.zone")


def test_threshold(tmp_path):
    """@t= moves the threshold: pixels of value 100 (of 255) are dark at t=0.5,
    not at t=0.3 (then nothing is dark: an error)."""
    rows = [[100 if 5 <= i <= 6 else 255 for i in range(16)] for _ in range(16)]
    write_p5(tmp_path / "img.pgm", rows)
    proc = mesh_square(tmp_path, "img.pgm@0,0,1,1@t=0.5")
    assert proc.returncode == 0, describe(proc)
    meshcheck(tmp_path / "sq.1", "--poly", tmp_path / "sq.poly", "--min-angle", 10, "-q")
    for out in tmp_path.glob("sq.1.*"):
        out.unlink()
    expect_error(tmp_path, "img.pgm@0,0,1,1@t=0.3", 2, "no pixel is darker")
