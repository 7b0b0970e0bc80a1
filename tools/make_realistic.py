#!/usr/bin/env python3
"""Write the generated realistic PSLGs in examples/realistic/ (Triangle's .poly).

    python3 tools/make_realistic.py [--out DIR] [--no-check] [--summary]

Families (issue 13's corpus): shorelines with 150, 500 and 1500 islands as
holes, fractal fjord coasts with deep narrow inlets, lakes with islands, and
contour maps (nested closed level lines, meshed between them, inside a box).
Every file is a pure function of this script and its seed: the random
choices come from random.Random (whose sequence Python keeps stable), the
geometry from plain float arithmetic and math's functions, and every
coordinate is printed with six decimals (%.6f), so a last-ulp difference of
a platform's libm cannot change the text except in a 10^-7 tie.
tests/test_corpus.py regenerates the files into a temporary folder and
compares them byte for byte with the committed ones.

Validity is by construction (islands are star-shaped about their hole point
and kept apart by their bounding circles; level lines are star-shaped and
nested) and then checked on the printed coordinates with shapely (--no-check
skips it): no duplicate vertices, every ring simple, islands disjoint from
each other and strictly inside the coast, every hole point strictly inside its
own island, contour rings pairwise disjoint.  --summary prints, per file, the
counts and the input angles on the domain's side (smallest, below 30 and 10
degrees), as in examples/realistic/README.md.
"""

import argparse
import math
import random
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
OUT = REPO / "examples" / "realistic"
TAU = 2.0 * math.pi


def num(x):
    text = f"{x:.6f}"
    return "0.000000" if text == "-0.000000" else text


# -- a PSLG made of closed rings ------------------------------------------------

class Rings:
    """Closed rings, each a list of (x, y) and the side the domain lies on
    when the ring is walked in order: 'left', 'right' or 'both'."""

    def __init__(self, comment):
        self.comment = comment
        self.rings = []     # (points, side, kind)
        self.holes = []

    def add(self, points, side, kind):
        # round now: every later check sees the printed coordinates
        pts = [(float(num(x)), float(num(y))) for x, y in points]
        self.rings.append((pts, side, kind))

    def text(self):
        lines = [f"# {self.comment}"]
        nv = sum(len(p) for p, _, _ in self.rings)
        lines.append(f"{nv} 2 0 0")
        i = 1
        for pts, _, _ in self.rings:
            for x, y in pts:
                lines.append(f"{i} {num(x)} {num(y)}")
                i += 1
        lines.append(f"{nv} 1")
        base, s = 1, 1
        for pts, _, kind in self.rings:
            n = len(pts)
            mark = {"coast": 1, "box": 1, "island": 2, "contour": 3}[kind]
            for k in range(n):
                lines.append(f"{s} {base + k} {base + (k + 1) % n} {mark}")
                s += 1
            base += n
        lines.append(f"{len(self.holes)}")
        for k, (x, y) in enumerate(self.holes):
            lines.append(f"{k + 1} {num(x)} {num(y)}")
        return "\n".join(lines) + "\n"

    def domain_angles(self, sides=False):
        """Input angles (degrees) on the domain's side of every ring vertex
        (with sides: the smaller of the two angles, whichever side)."""
        out = []
        for pts, side, _ in self.rings:
            n = len(pts)
            for k in range(n):
                (px, py), (cx, cy), (nx, ny) = pts[k - 1], pts[k], pts[(k + 1) % n]
                a = (math.atan2(py - cy, px - cx) - math.atan2(ny - cy, nx - cx)) % TAU
                left = math.degrees(a)
                if sides:
                    out.append(min(left, 360.0 - left))
                elif side == "left":
                    out.append(left)
                elif side == "right":
                    out.append(360.0 - left)
                else:
                    out.append(min(left, 360.0 - left))
        return out


def ccw(points):
    area = 0.0
    for (x0, y0), (x1, y1) in zip(points, points[1:] + points[:1]):
        area += x0 * y1 - x1 * y0
    return area > 0


# -- shapes -----------------------------------------------------------------------

def midpoint_1d(rng, n_levels, y0, y1, amp, hurst):
    """Fractal heights at 2^n_levels + 1 equally spaced points (midpoint
    displacement, amplitude shrinking by 2^-hurst per level)."""
    ys = [y0, y1]
    a = amp
    for _ in range(n_levels):
        new = []
        for u, v in zip(ys, ys[1:]):
            new += [u, 0.5 * (u + v) + rng.uniform(-a, a)]
        new.append(ys[-1])
        ys = new
        a *= 2.0 ** -hurst
    return ys


def island(rng, cx, cy, radius, n, spiky=0.15):
    """A star-shaped polygon about (cx, cy) inside the circle of `radius`,
    counter-clockwise, with sharp corners where a vertex reaches out."""
    jitter = 0.5
    phase = rng.uniform(0.0, TAU)
    pts = []
    for i in range(n):
        t = phase + TAU * (i + jitter * (rng.random() - 0.5)) / n
        if rng.random() < spiky:
            r = radius * rng.uniform(0.9, 1.0)
        else:
            r = radius * rng.uniform(0.3, 0.85)
        pts.append((cx + r * math.cos(t), cy + r * math.sin(t)))
    return pts


def wavy(rng, cx, cy, radius, n, modes, amp, noise):
    """A star-shaped closed curve r(t) = radius (1 + sum of sines + noise)."""
    terms = [(k, rng.uniform(-1, 1) * amp / k ** 0.8, rng.uniform(0, TAU))
             for k in range(2, modes + 1)]
    rough = midpoint_1d(rng, max(1, int(math.log2(n))), 0.0, 0.0, noise, 0.7)
    pts = []
    for i in range(n):
        t = TAU * i / n
        f = 1.0 + sum(a * math.sin(k * t + p) for k, a, p in terms)
        f += rough[int(i * (len(rough) - 1) / n)]
        pts.append((cx + radius * f * math.cos(t), cy + radius * f * math.sin(t)))
    return pts


def seg_distance(px, py, segs):
    """Distance from (px, py) to the nearest of segs [(x0, y0, x1, y1)]."""
    import numpy as np
    x0, y0, x1, y1 = segs
    dx, dy = x1 - x0, y1 - y0
    ll = dx * dx + dy * dy
    t = np.clip(((px - x0) * dx + (py - y0) * dy) / np.where(ll > 0, ll, 1.0), 0.0, 1.0)
    ex, ey = x0 + t * dx - px, y0 + t * dy - py
    return float(np.sqrt((ex * ex + ey * ey).min()))


def as_segs(points):
    import numpy as np
    p = np.asarray(points, dtype=float)
    q = np.roll(p, -1, axis=0)
    return p[:, 0], p[:, 1], q[:, 0], q[:, 1]


def place_islands(rng, count, domain_pts, inside, box, rmin, rmax, nverts,
                  near=0.15, gmin=0.02):
    """Up to `count` islands (points, centre) inside the ring domain_pts,
    their bounding circles apart from each other and from the ring by at
    least gmin; a share `near` of them placed on purpose close (0.02..0.3)
    to a neighbour or to the shore."""
    import numpy as np
    segs = as_segs(domain_pts)
    cs = np.zeros((0, 2))
    rs = np.zeros(0)
    out = []
    tries = 0
    x0, y0, x1, y1 = box
    while len(out) < count and tries < 400 * count:
        tries += 1
        r = math.exp(rng.uniform(math.log(rmin), math.log(rmax)))
        if rng.random() < near and out:
            g = rng.uniform(gmin, 0.3)
            if rng.random() < 0.5:
                j = rng.randrange(len(out))
                t = rng.uniform(0, TAU)
                d = rs[j] + r + g
                cx, cy = cs[j, 0] + d * math.cos(t), cs[j, 1] + d * math.sin(t)
            else:
                k = rng.randrange(len(domain_pts))
                (ax, ay), (bx, by) = domain_pts[k], domain_pts[(k + 1) % len(domain_pts)]
                u = rng.random()
                px, py = ax + u * (bx - ax), ay + u * (by - ay)
                ln = math.hypot(bx - ax, by - ay) or 1.0
                nx, ny = -(by - ay) / ln, (bx - ax) / ln   # left of a ccw ring: inward
                cx, cy = px + (r + g) * nx, py + (r + g) * ny
        else:
            cx, cy = rng.uniform(x0, x1), rng.uniform(y0, y1)
        if not inside(cx, cy):
            continue
        if seg_distance(cx, cy, segs) < r + gmin:
            continue
        if len(rs):
            d = np.hypot(cs[:, 0] - cx, cs[:, 1] - cy) - rs - r
            if d.min() < gmin:
                continue
        pts = island(rng, cx, cy, r, nverts(r))
        out.append((pts, (cx, cy)))
        cs = np.vstack([cs, [[cx, cy]]])
        rs = np.append(rs, r)
    if len(out) < count:
        raise SystemExit(f"placed only {len(out)} of {count} islands")
    return out


def crosses(ax, ay, bx, by, segs):
    """Which of segs [(x0, y0, x1, y1) arrays] the segment a-b meets
    (proper crossings and touchings, by orientation signs)."""
    import numpy as np
    x0, y0, x1, y1 = segs

    def orient(px, py, qx, qy, rx, ry):
        return np.sign((qx - px) * (ry - py) - (qy - py) * (rx - px))
    d1 = orient(x0, y0, x1, y1, ax, ay)
    d2 = orient(x0, y0, x1, y1, bx, by)
    d3 = orient(ax, ay, bx, by, x0, y0)
    d4 = orient(ax, ay, bx, by, x1, y1)
    return (d1 * d2 <= 0) & (d3 * d4 <= 0)


def notch(rng, line, prob, dmin, dmax, gap=0.3):
    """Creeks: some vertices of the open polyline `line` pushed to its left
    by dmin..dmax times the local spacing, where the two new segments meet
    nothing and keep `gap` from everything else: each a small input angle
    on the right-hand side."""
    import numpy as np
    pts = list(line)
    for i in range(1, len(pts) - 1):
        if rng.random() >= prob:
            continue
        (ax, ay), (cx, cy), (bx, by) = pts[i - 1], pts[i], pts[i + 1]
        tx, ty = bx - ax, by - ay
        ln = math.hypot(tx, ty)
        if ln == 0:
            continue
        d = rng.uniform(dmin, dmax) * 0.5 * ln
        px, py = cx - ty / ln * d, cy + tx / ln * d
        keep = [j for j in range(len(pts) - 1) if j not in (i - 2, i - 1, i, i + 1)]
        p = np.asarray(pts, dtype=float)
        segs = (p[keep, 0], p[keep, 1], p[[j + 1 for j in keep], 0], p[[j + 1 for j in keep], 1])
        if crosses(ax, ay, px, py, segs).any() or crosses(px, py, bx, by, segs).any():
            continue
        if seg_distance(px, py, segs) < gap:
            continue
        pts[i] = (px, py)
    return pts


def point_in_ring(pts):
    import numpy as np
    p = np.asarray(pts, dtype=float)
    q = np.roll(p, -1, axis=0)

    def inside(x, y):
        c = (p[:, 1] > y) != (q[:, 1] > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            xs = p[:, 0] + (y - p[:, 1]) * (q[:, 0] - p[:, 0]) / (q[:, 1] - p[:, 1])
        return bool(np.count_nonzero(c & (x < xs)) % 2)
    return inside


# -- families -----------------------------------------------------------------------

def shoreline(name, seed, islands, levels, rmin, rmax, nverts):
    """Sea in a 1000 x 600 box below a fractal coast, islands as holes."""
    rng = random.Random(seed)
    w, h = 1000.0, 600.0
    ys = midpoint_1d(rng, levels, rng.uniform(420, 480), rng.uniform(420, 480), 110.0, 0.75)
    n = len(ys) - 1
    coast = [(w * i / n, y) for i, y in enumerate(ys)]
    coast = notch(rng, coast, 0.04, 1.0, 5.0)
    ring = [(0.0, 0.0), (w, 0.0)] + coast[::-1][:-1] + [coast[0]]
    # ring: (0,0) (w,0) (w,y_n) ... (0,y_0): counter-clockwise, the sea inside
    assert ccw(ring)
    g = Rings(f"{name}.poly: sea below a fractal coast (seed {seed}), {islands} islands as "
              f"holes; tools/make_realistic.py")
    g.add(ring, "left", "coast")
    for pts, c in place_islands(rng, islands, ring, point_in_ring(ring), (0, 0, w, h),
                                rmin, rmax, nverts):
        g.add(pts, "right", "island")
        g.holes.append(c)
    return g


def inlet(rng, x0, ybase, width, depth, step):
    """Left and right banks (from mouth to tip) of a meandering inlet going
    up into the land, narrowing to a sharp tip."""
    heading = math.pi / 2
    cx, cy = x0, ybase
    centre = [(cx, cy, heading)]
    m = max(4, int(depth / step))
    for i in range(m):
        if i >= 4:          # the mouth goes straight in, clear of the coast
            # turn no sharper than the banks' offset allows (radius > width)
            turn = min(0.25, step / width)
            heading += rng.uniform(-turn, turn)
        heading = min(max(heading, math.pi / 2 - 0.45), math.pi / 2 + 0.45)
        cx += step * math.cos(heading)
        cy += step * math.sin(heading)
        centre.append((cx, cy, heading))
    left, right = [], []
    nl = midpoint_1d(rng, max(1, int(math.log2(m)) + 1), 0, 0, 0.35, 0.6)
    nr = midpoint_1d(rng, max(1, int(math.log2(m)) + 1), 0, 0, 0.35, 0.6)
    for i, (px, py, hd) in enumerate(centre[:-1]):
        t = i / m
        hw = 0.5 * width * (1.0 - t) ** 0.8
        ex, ey = -math.sin(hd), math.cos(hd)          # left normal
        a = min(0.6, max(-0.6, nl[int(i * (len(nl) - 1) / m)]))
        b = min(0.6, max(-0.6, nr[int(i * (len(nr) - 1) / m)]))
        left.append((px + ex * hw * (1 + a), py + ey * hw * (1 + a)))
        right.append((px - ex * hw * (1 + b), py - ey * hw * (1 + b)))
    tip = centre[-1][:2]
    return left, right, tip


def fjord(name, seed, n_inlets, widths, depths, step, creeks, creek_depth):
    """Water of a fjord coast in a 500 x 420 box: a rough coast at y ~ 250
    with deep narrow meandering inlets (sharp tips, rough banks) and creeks
    (small input angles).  A coast that is not simple is drawn again."""
    from shapely.geometry import LinearRing
    rng = random.Random(seed)
    for _ in range(100):
        g = fjord_try(rng, name, seed, n_inlets, widths, depths, step, creeks, creek_depth)
        if LinearRing(g.rings[0][0]).is_simple:
            return g
    raise SystemExit(f"{name}: no simple coast in 100 draws")


def fjord_try(rng, name, seed, n_inlets, widths, depths, step, creeks, creek_depth):
    from shapely.geometry import LineString
    w = 500.0
    ybase = 250.0
    xs = sorted(rng.uniform(30, w - 30) for _ in range(n_inlets))
    # keep inlets apart
    mouths = []
    for x in xs:
        if not mouths or x - mouths[-1] > 28:
            mouths.append(x)
    coast = []          # from x = 0 to x = w
    x_prev = 0.0
    done = []
    for x in mouths:
        wd = rng.uniform(*widths)
        dp = rng.uniform(*depths)
        for attempt in range(20):
            left, right, tip = inlet(rng, x, ybase, wd, dp, step)
            line = LineString(left + [tip] + right[::-1])
            if line.is_simple and all(line.distance(o) > 3.0 for o in done):
                break
        else:
            continue
        done.append(line)
        # rough bank from x_prev to the inlet's right bank mouth
        xa, xb = x_prev, left[0][0]
        if xb - xa > 2.0:
            k = max(1, int(math.log2(max(2.0, (xb - xa) / step))))
            ys = midpoint_1d(rng, k, ybase, ybase, 0.12 * (xb - xa) ** 0.8, 0.55)
            nseg = len(ys) - 1
            coast += [(xa + (xb - xa) * i / nseg, y) for i, y in enumerate(ys)][1 if coast else 0:-1]
        coast += left + [tip] + right[::-1]
        x_prev = right[0][0]
    xa, xb = x_prev, w
    k = max(1, int(math.log2(max(2.0, (xb - xa) / step))))
    ys = midpoint_1d(rng, k, ybase, ybase, 0.12 * (xb - xa) ** 0.8, 0.55)
    nseg = len(ys) - 1
    coast += [(xa + (xb - xa) * i / nseg, y) for i, y in enumerate(ys)][1:]
    coast = notch(rng, coast, creeks, 1.5, creek_depth)
    ring = [(0.0, 0.0), (w, 0.0)] + coast[::-1]
    assert ccw(ring)
    g = Rings(f"{name}.poly: water of a fractal fjord coast (seed {seed}), {len(done)} deep "
              f"narrow inlets; tools/make_realistic.py")
    g.add(ring, "left", "coast")
    return g


def lake(name, seed, islands, n_outline, radius, rmin, rmax, nverts):
    """A wavy lake outline with islands as holes."""
    rng = random.Random(seed)
    cx = cy = 500.0
    outline = wavy(rng, cx, cy, radius, n_outline, 9, 0.22, 0.03)
    assert ccw(outline)
    g = Rings(f"{name}.poly: a wavy lake (seed {seed}) with {islands} islands as holes; "
              f"tools/make_realistic.py")
    g.add(outline, "left", "coast")
    box = (cx - 1.6 * radius, cy - 1.6 * radius, cx + 1.6 * radius, cy + 1.6 * radius)
    for pts, c in place_islands(rng, islands, outline, point_in_ring(outline), box,
                                rmin, rmax, nverts, near=0.25):
        g.add(pts, "right", "island")
        g.holes.append(c)
    return g


def ray_hull(hull, mx, my, t):
    """Distance from (mx, my) (inside the convex hull) along direction t to
    the hull's boundary."""
    dx, dy = math.cos(t), math.sin(t)
    best = math.inf
    for (ax, ay), (bx, by) in zip(hull, hull[1:] + hull[:1]):
        ex, ey = bx - ax, by - ay
        den = dx * ey - dy * ex
        if abs(den) < 1e-15:
            continue
        s = ((ax - mx) * ey - (ay - my) * ex) / den
        u = ((ax - mx) * dy - (ay - my) * dx) / den
        if s > 0 and -1e-12 <= u <= 1 + 1e-12:
            best = min(best, s)
    return best


def convex_hull(points):
    pts = sorted(set(points))

    def half(seq):
        out = []
        for p in seq:
            while len(out) >= 2 and ((out[-1][0] - out[-2][0]) * (p[1] - out[-2][1]) -
                                     (out[-1][1] - out[-2][1]) * (p[0] - out[-2][0])) <= 0:
                out.pop()
            out.append(p)
        return out
    lower, upper = half(pts), half(pts[::-1])
    return lower[:-1] + upper[:-1]


def contours(name, seed, hills, rings_per_hill, pair):
    """Level lines of a few hills (nested star-shaped rings) in a 1000 x 1000
    box; with `pair`, the first two hills share extra enclosing rings, as
    level lines below a saddle.  No holes: every region is meshed."""
    rng = random.Random(seed)
    size = 1000.0
    g = Rings(f"{name}.poly: contour map (seed {seed}), {hills} hills with nested level lines "
              f"inside a box, no holes; tools/make_realistic.py")
    g.add([(0.0, 0.0), (size, 0.0), (size, size), (0.0, size)], "left", "box")
    centres = []
    while len(centres) < hills:
        c = (rng.uniform(180, 820), rng.uniform(180, 820))
        if all(math.hypot(c[0] - d[0], c[1] - d[1]) > 330 for d in centres):
            centres.append(c)
        if pair and len(centres) == 2 and math.hypot(centres[0][0] - centres[1][0],
                                                     centres[0][1] - centres[1][1]) > 420:
            centres.pop()
    outers = []
    for hx, hy in centres:
        terms = [(k, rng.uniform(-1, 1) * 0.3 / k, rng.uniform(0, TAU)) for k in range(1, 6)]
        top = rng.uniform(110, 150)
        for j in range(rings_per_hill):
            c = top * (j + 1) / rings_per_hill
            n = int(40 + 1.3 * c)
            rough = midpoint_1d(rng, 6, 0, 0, 0.05, 0.7)

            def f(t):
                v = 1.0 + sum(a * math.cos(k * t + p) for k, a, p in terms)
                return v * (1.0 + rough[int((t % TAU) / TAU * (len(rough) - 1))])
            pts = [(hx + c * f(TAU * i / n) * math.cos(TAU * i / n),
                    hy + c * f(TAU * i / n) * math.sin(TAU * i / n)) for i in range(n)]
            g.add(pts, "both", "contour")
        outers.append(g.rings[-1][0])
    if pair:
        hull = convex_hull(outers[0] + outers[1])
        mx = (centres[0][0] + centres[1][0]) / 2
        my = (centres[0][1] + centres[1][1]) / 2
        for j, margin in enumerate((12.0, 30.0)):
            n = 260
            rough = midpoint_1d(rng, 7, 0, 0, 4.0, 0.7)
            pts = []
            for i in range(n):
                t = TAU * i / n
                r = ray_hull(hull, mx, my, t) + margin + rough[int(i * (len(rough) - 1) / n)]
                pts.append((mx + r * math.cos(t), my + r * math.sin(t)))
            g.add(pts, "both", "contour")
    return g


def nv_island(lo, hi, scale):
    return lambda r: max(lo, min(hi, int(lo + scale * r ** 0.6)))


FILES = {
    "shore_150": lambda: shoreline("shore_150", 1501, 150, 10, 1.0, 22.0, nv_island(5, 30, 3.0)),
    "shore_500": lambda: shoreline("shore_500", 5002, 500, 10, 0.6, 12.0, nv_island(4, 16, 1.6)),
    "shore_1500": lambda: shoreline("shore_1500", 15003, 1500, 10, 0.4, 6.0,
                                    nv_island(3, 8, 1.0)),
    "fjord_a": lambda: fjord("fjord_a", 4101, 10, (8.0, 22.0), (90.0, 150.0), 1.0, 0.08, 12.0),
    "fjord_b": lambda: fjord("fjord_b", 4202, 14, (5.0, 14.0), (60.0, 160.0), 0.8, 0.12, 20.0),
    "fjord_c": lambda: fjord("fjord_c", 4303, 7, (12.0, 30.0), (120.0, 165.0), 1.2, 0.05, 8.0),
    "lake_islands": lambda: lake("lake_islands", 7101, 30, 1200, 380.0, 4.0, 45.0,
                                 nv_island(6, 40, 3.0)),
    "lake_islands_b": lambda: lake("lake_islands_b", 7202, 8, 1600, 400.0, 10.0, 60.0,
                                   nv_island(12, 60, 4.0)),
    "contours_a": lambda: contours("contours_a", 9101, 3, 8, True),
    "contours_b": lambda: contours("contours_b", 9202, 4, 10, False),
}


# -- checks ---------------------------------------------------------------------------

def check(g, name):
    """Raise SystemExit unless g is a valid PSLG (see the module comment)."""
    from shapely import STRtree
    from shapely.geometry import LinearRing, Point, Polygon
    seen = set()
    for pts, _, _ in g.rings:
        for p in pts:
            if p in seen:
                raise SystemExit(f"{name}: duplicate vertex {p}")
            seen.add(p)
    lrs = []
    for k, (pts, _, _) in enumerate(g.rings):
        lr = LinearRing(pts)
        if not lr.is_simple:
            raise SystemExit(f"{name}: ring {k} is not simple")
        lrs.append(lr)
    tree = STRtree(lrs)
    for k, lr in enumerate(lrs):
        for j in tree.query(lr, predicate="intersects"):
            if j != k:
                raise SystemExit(f"{name}: rings {k} and {int(j)} meet")
    outer = Polygon(g.rings[0][0])
    islands = [Polygon(p) for p, _, kind in g.rings if kind == "island"]
    if len(islands) != len(g.holes):
        raise SystemExit(f"{name}: {len(islands)} islands, {len(g.holes)} hole points")
    for k, (poly, h) in enumerate(zip(islands, g.holes)):
        if not outer.contains(poly):
            raise SystemExit(f"{name}: island {k} not inside the coast")
        hp = Point(float(num(h[0])), float(num(h[1])))
        if not poly.contains(hp) or poly.exterior.distance(hp) <= 0:
            raise SystemExit(f"{name}: hole point {k} not strictly inside its island")
    for pts, _, kind in g.rings[1:]:
        if not outer.contains(Polygon(pts)):
            raise SystemExit(f"{name}: a {kind} ring leaves the outer boundary")


def summary(g):
    ang = g.domain_angles()
    nv = sum(len(p) for p, _, _ in g.rings)
    return {"vertices": nv, "segments": nv, "holes": len(g.holes),
            "min_angle": min(ang), "below30": sum(a < 30 for a in ang),
            "below10": sum(a < 10 for a in ang),
            "min_any": min(g.domain_angles(sides=True))}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", type=Path, default=OUT)
    ap.add_argument("--no-check", action="store_true")
    ap.add_argument("--summary", action="store_true",
                    help="print a markdown row per file (counts and input angles)")
    ap.add_argument("names", nargs="*", help="only these files (default: all)")
    a = ap.parse_args()
    a.out.mkdir(parents=True, exist_ok=True)
    if a.summary:
        print("| File | Vertices | Segments | Holes | Smallest input angle | "
              "Angles < 30° | Angles < 10° | Smallest angle, either side |")
        print("|---|---:|---:|---:|---:|---:|---:|---:|")
    for name in a.names or FILES:
        g = FILES[name]()
        if not a.no_check:
            check(g, name)
        (a.out / f"{name}.poly").write_text(g.text())
        if a.summary:
            s = summary(g)
            print(f"| `{name}.poly` | {s['vertices']} | {s['segments']} | {s['holes']} | "
                  f"{s['min_angle']:.2f}° | {s['below30']} | {s['below10']} | "
                  f"{s['min_any']:.2f}° |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
