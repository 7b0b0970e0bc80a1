"""Property tests of gdr's Delaunay triangulation of point sets.

Every mesh gdr writes here is validated by the independent checker
(tools/meshcheck --points --convex: every distinct input point used, the mesh
covers exactly the convex hull, counter-clockwise, manifold, Delaunay), and
its output .node must hold the input's vertices, bit for bit, in input order.

Where the Delaunay triangulation is unique -- no four points of a Delaunay
circle cocircular, which is true of random doubles and is verified for each
input below, not assumed -- gdr's triangles must EQUAL Triangle's (the PyPI
`triangle` package, run as a black box; it numbers vertices like the input,
from 0).  Where it is not unique (lattices, circles) only the counts and the
checker's verdict are compared.
"""

import math
from fractions import Fraction

import numpy as np
import pytest

from conftest import (GDR, GDR_OTHER, describe, meshcheck, need, need_gdr, read_ele,
                      read_node, run_gdr, triangle_set, write_node)

BIG_TIMEOUT = 120.0


# -- helpers -------------------------------------------------------------------

def run(tmp_path, points, args=("-Q",), timeout=30.0, binary=None, **node_kw):
    """Write in.node in tmp_path and run gdr on it."""
    write_node(tmp_path / "in.node", points, **node_kw)
    return run_gdr(list(args) + ["in.node"], tmp_path, timeout=timeout, binary=binary)


def mesh(tmp_path, points, args=("-Q",), timeout=30.0, **node_kw):
    """Mesh `points`; assert success, validity and unchanged vertices.
    Returns the triangles (0-based vertex triples) and the process."""
    proc = run(tmp_path, points, args, timeout, **node_kw)
    assert proc.returncode == 0, describe(proc)
    meshcheck("in.1", "--convex", "--points", "in.node", cwd=tmp_path)
    first, out, _, _ = read_node(tmp_path / "in.1.node")
    assert first == 1
    assert len(out) == len(points), "the output .node must keep every input vertex"
    expected = [(float(x), float(y)) for x, y in points]
    bad = [i + 1 for i, (p, q) in enumerate(zip(out, expected)) if p != q]
    assert not bad, f"output vertices differ from the input's: {bad[:10]}"
    return read_ele(tmp_path / "in.1.ele"), proc


def triangle_reference(points):
    triangle = need("triangle", "the reference triangulator")
    result = triangle.triangulate({"vertices": np.asarray(points, dtype=float)}, "Q")
    return [tuple(t) for t in result["triangles"].tolist()]


def _incircle_exact(a, b, c, d):
    ax, ay, bx, by, cx, cy, dx, dy = (Fraction(v) for v in (*a, *b, *c, *d))
    adx, ady, bdx, bdy, cdx, cdy = ax - dx, ay - dy, bx - dx, by - dy, cx - dx, cy - dy
    return ((adx * adx + ady * ady) * (bdx * cdy - cdx * bdy)
            + (bdx * bdx + bdy * bdy) * (cdx * ady - adx * cdy)
            + (cdx * cdx + cdy * cdy) * (adx * bdy - bdx * ady))


def delaunay_is_unique(points, tris):
    """True when every interior edge of the triangulation `tris` is strictly
    locally Delaunay (the opposite vertex strictly outside the circle), which
    makes the Delaunay triangulation unique.  Floating-point with a generous
    error bound; exact rational arithmetic for the undecided edges."""
    pts = np.asarray(points, dtype=float)
    tris = np.asarray(tris, dtype=np.int64)
    opposite = {}
    quads = []
    for t, (a, b, c) in enumerate(tris.tolist()):
        for u, v, w in ((a, b, c), (b, c, a), (c, a, b)):
            other = opposite.pop((v, u), None)
            if other is None:
                opposite[(u, v)] = w
            else:
                quads.append((u, v, w, other))
    if not quads:
        return True
    q = np.asarray(quads, dtype=np.int64)
    a, b, c, d = (pts[q[:, i]] for i in range(4))
    ad, bd, cd = a - d, b - d, c - d
    alift, blift, clift = (ad ** 2).sum(1), (bd ** 2).sum(1), (cd ** 2).sum(1)
    det = (alift * (bd[:, 0] * cd[:, 1] - cd[:, 0] * bd[:, 1])
           + blift * (cd[:, 0] * ad[:, 1] - ad[:, 0] * cd[:, 1])
           + clift * (ad[:, 0] * bd[:, 1] - bd[:, 0] * ad[:, 1]))
    perm = (alift * (np.abs(bd[:, 0] * cd[:, 1]) + np.abs(cd[:, 0] * bd[:, 1]))
            + blift * (np.abs(cd[:, 0] * ad[:, 1]) + np.abs(ad[:, 0] * cd[:, 1]))
            + clift * (np.abs(ad[:, 0] * bd[:, 1]) + np.abs(bd[:, 0] * ad[:, 1])))
    undecided = ~(np.abs(det) > 1e-10 * perm) | ~np.isfinite(det)
    for i in np.nonzero(undecided)[0].tolist():
        u, v, w, x = quads[i]
        if _incircle_exact(points[u], points[v], points[w], points[x]) == 0:
            return False
    return True


def compare_with_triangle(points, tris):
    """gdr's triangles must equal Triangle's (the input must be in general
    position: checked, so a bad test input cannot pass as a comparison)."""
    ref = triangle_reference(points)
    assert delaunay_is_unique(points, ref), \
        "test input has four cocircular points on a Delaunay circle: choose another"
    mine, theirs = triangle_set(tris), triangle_set(ref)
    assert mine == theirs, (
        f"gdr and Triangle differ: {len(mine - theirs)} triangles only in gdr's "
        f"(e.g. {sorted(mine - theirs)[:3]}), {len(theirs - mine)} only in Triangle's "
        f"(e.g. {sorted(theirs - mine)[:3]})")


def uniform(n, seed):
    return np.random.default_rng(seed).random((n, 2)).tolist()


# -- random points ---------------------------------------------------------------

@pytest.mark.parametrize("n,seed", [(3, 0), (3, 1), (4, 0), (4, 1), (4, 2), (10, 0),
                                    (10, 1), (10, 2), (100, 0), (100, 1), (100, 2),
                                    (10_000, 0)])
def test_random_uniform_equals_triangle(n, seed, tmp_path):
    points = uniform(n, seed)
    tris, _ = mesh(tmp_path, points)
    assert len(tris) >= n - 2
    compare_with_triangle(points, tris)


def test_random_uniform_100000(tmp_path):
    points = uniform(100_000, 7)
    tris, _ = mesh(tmp_path, points, timeout=BIG_TIMEOUT)
    compare_with_triangle(points, tris)


def test_random_small_integers_many_degeneracies(tmp_path):
    # 400 points on a 16 x 16 grid: duplicates, collinear and cocircular
    # sets everywhere.  Validity only: the triangulation is not unique.
    rng = np.random.default_rng(3)
    points = rng.integers(0, 16, size=(400, 2)).tolist()
    proc = run(tmp_path, points, args=())
    assert proc.returncode == 0, describe(proc)
    assert "duplicates vertex" in proc.stderr
    meshcheck("in.1", "--convex", "--points", "in.node", cwd=tmp_path)


# -- cocircular points ------------------------------------------------------------

def circle_points(radius, shift=(0, 0)):
    """Every integer point on x^2 + y^2 = radius^2, in angular order (exact)."""
    r2 = radius * radius
    pts = set()
    for x in range(-radius, radius + 1):
        y = math.isqrt(r2 - x * x)
        if y * y + x * x == r2:
            pts.update({(x, y), (x, -y)})
    ordered = sorted(pts, key=lambda p: math.atan2(p[1], p[0]))
    return [(x + shift[0], y + shift[1]) for x, y in ordered]


@pytest.mark.parametrize("radius,shift,count", [
    (5, (0, 0), 12),                    # 5^2: 12 points
    (25, (0, 0), 20),                   # 5^4
    (1105, (0, 0), 108),                # (5 13 17)^2
    (32045, (0, 0), 324),               # (5 13 17 29)^2
    (1105, (1_000_000, -3_000_000), 108),
])
def test_exactly_cocircular_points(radius, shift, count, tmp_path):
    points = circle_points(radius, shift)
    assert len(points) == count
    # shuffled, so the input order is not the angular order
    order = np.random.default_rng(radius).permutation(len(points)).tolist()
    points = [points[i] for i in order]
    tris, _ = mesh(tmp_path, points)
    assert len(tris) == len(points) - 2


@pytest.mark.parametrize("seed", range(6))
def test_rectangle_corners_are_cocircular(seed, tmp_path):
    rng = np.random.default_rng(seed)
    x0, y0 = rng.normal(size=2) * 10.0 ** rng.integers(-3, 4)
    w, h = (rng.random(2) + 0.01) * 10.0 ** rng.integers(-6, 7, size=2)
    x1, y1 = x0 + w, y0 + h
    points = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
    tris, _ = mesh(tmp_path, points)
    assert len(tris) == 2


def test_lattice_200_by_200(tmp_path):
    points = [(i, j) for j in range(200) for i in range(200)]
    tris, _ = mesh(tmp_path, points, timeout=BIG_TIMEOUT)
    assert len(tris) == 2 * 199 * 199


@pytest.mark.parametrize("jitter,seed", [(0.3, 0), (1e-6, 1), (1e-9, 2)])
def test_jittered_lattice_equals_triangle(jitter, seed, tmp_path):
    # Nearly cocircular everywhere at small jitter: a test of exact predicates.
    rng = np.random.default_rng(seed)
    base = np.array([(i, j) for j in range(60) for i in range(60)], dtype=float)
    points = (base + rng.uniform(-jitter, jitter, size=base.shape)).tolist()
    tris, _ = mesh(tmp_path, points)
    compare_with_triangle(points, tris)


# -- clusters and lines -----------------------------------------------------------

@pytest.mark.parametrize("sigma", [1e-3, 1e-7, 1e-11])
def test_clustered_points_equal_triangle(sigma, tmp_path):
    rng = np.random.default_rng(11)
    centres = rng.random((8, 2))
    points = np.concatenate([c + rng.normal(scale=sigma, size=(250, 2)) for c in centres]
                            + [rng.random((50, 2)) * 3 - 1])
    points = points.tolist()
    tris, _ = mesh(tmp_path, points)
    compare_with_triangle(points, tris)


def test_points_on_a_few_lines(tmp_path):
    # Exactly collinear subsets: horizontal, vertical and diagonal lines, plus
    # scattered points.  Compared with Triangle when the answer is unique.
    rng = np.random.default_rng(5)
    t = rng.random(150)
    lines = ([(x, 0.5) for x in t] + [(0.25, y) for y in rng.random(150)]
             + [(x, x) for x in rng.random(150)] + [(x, 1.0 - x) for x in (t[:40] / 2)])
    points = lines + rng.random((100, 2)).tolist()
    tris, _ = mesh(tmp_path, points)
    if delaunay_is_unique(points, triangle_reference(points)):
        compare_with_triangle(points, tris)


def test_collinear_points_on_the_hull(tmp_path):
    # 50 points on each side of a square: the hull edges hold many vertices,
    # which must all be used (the checker's --points) and lie on the boundary.
    side = [i / 50 for i in range(50)]
    points = ([(s, 0.0) for s in side] + [(1.0, s) for s in side]
              + [(1.0 - s, 1.0) for s in side] + [(0.0, 1.0 - s) for s in side]
              + [(0.3, 0.4), (0.6, 0.55), (0.45, 0.8)])
    mesh(tmp_path, points)


# -- duplicates, collinear and too few points ---------------------------------------

def test_exact_duplicates_are_merged_and_named(tmp_path):
    points = uniform(200, 9)
    copies = [(200, 5), (201, 17), (202, 5), (203, 199)]   # (new index, original)
    for _, original in copies:
        points.append(points[original])
    # -V lists every duplicate; by default one line says how many there are
    # (tests/cli/delaunay.cases pins what -Q does).
    tris, proc = mesh(tmp_path, points, args=("-V",))
    for new, original in copies:
        expected = f"vertex {new + 1} duplicates vertex {original + 1}"
        assert expected in proc.stderr, describe(proc)
    _, proc = mesh(tmp_path, points, args=())
    warnings = [ln for ln in proc.stderr.splitlines() if ln.startswith("gdr: warning:")]
    assert len(warnings) == 1 and warnings[0].startswith(
        f"gdr: warning: {len(copies)} input vertices duplicate others"), describe(proc)
    used = {v for t in tris for v in t}
    assert not used & {new for new, _ in copies}, "a merged duplicate is used by a triangle"
    compare_with_triangle(points[:200], tris)


@pytest.mark.parametrize("points", [
    [(0, 0), (1, 1), (2, 2)],
    [(k, 2 * k + 1) for k in range(-500, 500)],
    [(k * 0.5, k * 0.25) for k in range(10)],
    [(3.0, y) for y in np.random.default_rng(1).random(20).tolist()],
], ids=["3", "1000-integer", "10-binary-fractions", "20-vertical"])
def test_all_collinear_is_an_error(points, tmp_path):
    proc = run(tmp_path, points)
    assert proc.returncode == 2, describe(proc)
    assert proc.stderr.startswith("gdr: "), describe(proc)
    assert f"all {len(points)} vertices are collinear" in proc.stderr, describe(proc)
    assert not list(tmp_path.glob("in.1.*")), "a failed run left output behind"


@pytest.mark.parametrize("points", [[], [(0.5, 0.5)], [(0, 0), (1, 0)],
                                    [(0, 0), (1, 1), (0, 0)]],
                         ids=["0", "1", "2", "2-distinct"])
def test_fewer_than_three_points_is_an_error(points, tmp_path):
    proc = run(tmp_path, points)
    assert proc.returncode == 2, describe(proc)
    assert proc.stderr.startswith("gdr: "), describe(proc)
    assert not list(tmp_path.glob("in.1.*")), "a failed run left output behind"


# -- extreme coordinates --------------------------------------------------------

def correct_or_refuse(tmp_path, points):
    """gdr may refuse coordinates it cannot handle exactly (status 2, a clear
    message, no output) but must never write a wrong mesh.  Returns the
    triangles, or None when gdr refused."""
    proc = run(tmp_path, points)
    if proc.returncode != 0:
        assert proc.returncode == 2, describe(proc)
        assert proc.stderr.startswith("gdr: "), describe(proc)
        assert not list(tmp_path.glob("in.1.*")), "a refused input left output behind"
        print(f"gdr refused: {proc.stderr.strip()}")
        return None
    return mesh(tmp_path, points)[0]


@pytest.mark.parametrize("exponent", [-1000, -660, 660, 1000])
def test_power_of_two_scales_give_the_same_mesh(exponent, tmp_path):
    # Points in [1, 2) scaled by 2^k stay exact (all normal numbers), so the
    # Delaunay triangulation is combinatorially the same as unscaled.
    unit = (np.random.default_rng(4).random((300, 2)) + 1.0)
    points = (unit * 2.0 ** exponent).tolist()
    tris = correct_or_refuse(tmp_path, points)
    if tris is not None:
        ref = triangle_reference(unit.tolist())
        assert delaunay_is_unique(unit.tolist(), ref)
        assert triangle_set(tris) == triangle_set(ref)


@pytest.mark.parametrize("scale", [1e-200, 1e200, 1e-300, 1e300, 1e-310])
def test_huge_and_tiny_scales(scale, tmp_path):
    points = (np.random.default_rng(6).random((300, 2)) * scale).tolist()
    correct_or_refuse(tmp_path, points)


def test_mixed_scales(tmp_path):
    # A cluster of size 1e-200 next to points of size 1: differences of the
    # cluster's coordinates underflow when squared in floating point.
    rng = np.random.default_rng(8)
    points = (rng.random((100, 2)) * 1e-200).tolist() + (rng.random((100, 2)) + 0.5).tolist()
    correct_or_refuse(tmp_path, points)


# -- determinism -----------------------------------------------------------------

def _inputs():
    rng = np.random.default_rng(12)
    return {
        "random": rng.random((2000, 2)).tolist(),
        "lattice": [(i, j) for j in range(30) for i in range(30)],
        "circle": circle_points(1105),
        "duplicates": [(0, 0), (1, 0), (0, 1), (1, 1), (0, 0), (0.5, 0.5), (1, 1)],
    }


@pytest.mark.parametrize("name", sorted(_inputs()))
def test_outputs_are_deterministic(name, tmp_path):
    """Two runs give identical bytes; so does $GDR_OTHER (another build, e.g.
    with clang) when it is set -- CI sets it."""
    points = _inputs()[name]
    binaries = [need_gdr(GDR)] + ([need_gdr(GDR_OTHER)] if GDR_OTHER else [])
    runs = []
    for k, binary in enumerate([binaries[0]] + binaries):
        folder = tmp_path / f"run{k}"
        folder.mkdir()
        proc = run(folder, points, args=("-Q", "-e", "-n"), binary=binary)
        assert proc.returncode == 0, describe(proc)
        outputs = {p.name: p.read_bytes() for p in sorted(folder.glob("in.1.*"))}
        assert set(outputs) == {"in.1.node", "in.1.ele", "in.1.edge", "in.1.neigh"}
        runs.append((binary, proc.stderr, outputs))
    meshcheck("in.1", "--convex", "--points", "in.node", "--edge", "in.1.edge",
              "--neigh", "in.1.neigh", cwd=tmp_path / "run0")
    first_binary, first_stderr, first = runs[0]
    for binary, stderr, outputs in runs[1:]:
        for file in first:
            assert outputs[file] == first[file], \
                f"{file} differs between {first_binary} and {binary}"
        assert stderr == first_stderr, f"stderr differs between {first_binary} and {binary}"
