#!/usr/bin/env python3
"""meshcheck - an independent checker for triangle meshes in Triangle's formats.

It shares no code with gdr (which is C) and uses only Python's standard
library.  Every geometric decision is exact: a coordinate is the IEEE double
that its decimal text denotes (what any mesher reading the file sees), every
double is a dyadic rational, and all coordinates are scaled by one common
power of two into Python ints, so orient2d, incircle, areas and hulls are
computed in exact integer arithmetic.  Floating point is used only for the
figures that are reported (angles, ratios) and as a *certified* filter in the
--min-angle test (see min_angle_check).

Why the checks below prove "this is a triangulation of the domain"
--------------------------------------------------------------------
Let count(p) be the number of triangles containing a point p that lies on
no edge.  Every triangle is counter-clockwise (exact orient2d > 0), so its
boundary winds once around its interior points: count(p) = sum over the
triangles of wind(boundary of t, p).  As 1-chains, the interior half-edges
cancel in pairs, so that sum equals wind(B, p), where B is the chain of
boundary half-edges (edges used by one triangle).  Hence
        count(p) = wind(B, p)   for every p off the edges.          (*)
(The same cancellation is why "total area == shoelace area of the
boundary" is an identity - Green's theorem - and proves nothing on its own;
it is kept only as a self-check of this program.)

The triangles tile a region without overlap exactly when count(p) <= 1
everywhere, and by (*) that is a property of B alone:

 * convex domains (--convex, --points): B must be ONE loop, convex (no
   reflex vertex, no 180-degree reversal; collinear vertices allowed) whose
   edge directions turn around exactly once.  Such a loop is a simple convex
   polygon P, so wind(B, .) is 1 inside P and 0 outside: the triangles cover
   P exactly once.  P's vertices are mesh vertices, so P lies in the hull of
   the vertices; equal areas (the hull is computed here independently, exact
   monotone chain) then make P the hull.
 * general domains (default): the boundary loops must be simple and pairwise
   disjoint (checked by exact segment intersection tests, bucketed in an
   integer grid), and correctly nested: for each loop L, wind(B) just to the
   left of L must be 1, i.e. wind(other loops, a vertex of L) +
   [L is counter-clockwise] == 1 (exact ray crossing).  Every region of the
   plane cut by disjoint simple loops is beside some loop or unbounded, so
   wind(B) is 0 or 1 everywhere.

Edge-to-edge-ness follows: a vertex v inside a triangle t, or inside an edge
of t, or at the position of another vertex, makes v's own triangles overlap
t (or its twin across that edge, or the outside), or makes the boundary touch
itself - all excluded above.  Combinatorial preconditions checked first:
indices in range, three distinct corners, and each directed edge used at
most once (equivalently: an undirected edge is used by at most two
triangles, in opposite directions).  A vertex may lie on the boundary
several times (a pinch: two squares sharing a corner, a hole outline
crossing itself; in-degree = out-degree there, automatic since each vertex's
link is a union of paths and cycles and every path has one start and one
end).  Each path is a fan; the loops pair each fan's incoming boundary edge
with the same fan's outgoing one, so the region just left of a loop stays
inside one fan at a pinch, and the fans there must sweep disjoint angles
(exact angular order), which also rules out loops crossing at the vertex.
Nesting is then decided just left of the middle of each loop's first edge:
wind(B) there must be 1; the loops are simple but may touch at pinches.

Fans.  For every vertex the incident triangles must form ONE fan that turns
once (interior vertex: a cycle through 360 degrees; boundary vertex: a path
through less than 360).  This is implied by the above, but it localises
faults ("vertex 17's triangles wrap twice around it").  It is exact and
cheap: a corner (v, w, x) sweeps the angle from v->w to v->x counter-clockwise
(less than 180 degrees); it is counted when the half-open sweep contains the
+x direction from v, which is exactly "y(w) < y(v) <= y(x)".  An interior
vertex must be counted exactly once.  A boundary vertex must be counted once
if the sweep from its outgoing to its incoming boundary edge contains +x,
else never (one exact angle comparison per boundary vertex); an extra cycle
or a second turn adds at least one.  At a pinched vertex the corners, sorted
by the direction they start at, must each end no later than the next starts
(only the last may wrap past +x, ending no later than the first starts).

Delaunay.  Each interior edge's opposite apex must not be strictly inside the
circumcircle (exact incircle <= 0).  On a valid triangulation of a convex
domain, locally Delaunay everywhere implies globally Delaunay; on a
non-convex domain it means constrained Delaunay with respect to the boundary.

PSLG checks (--poly FILE.poly, the input the mesh was made from)
-----------------------------------------------------------------
Triangle's .poly format: vertices (or, when it lists none, BASE.node next
to it), segments, hole points, then optional regional attributes and areas
(a region line with four fields has no area bound).  Plain "delaunay" is
replaced by "constrained-delaunay".  Each check below except "vertices"
needs the structure above (orientation, manifold edges, fans) and is
skipped without it.

 * vertices: every input vertex is a mesh vertex with identical coordinates
   (an input vertex repeating another is a note).  One that no triangle uses
   (in a hole, outside the domain) must not lie in any closed triangle.
 * segments: zero-length and repeated segments are ignored (a note).  A
   vertex p "lies on" segment ab when its relative distance from the line,
   dist(p, ab) / |ab| = |orient(a, b, p)| / |ab|^2, is at most 1e-12,
   or its distance at most 1e-12 |ab| plus 4 units in the last place of the
   largest coordinate of a and b (decided exactly), with 0 < (p-a).(b-a) <
   |ab|^2; an input vertex p only within the 4 units (rounding may leave an
   input vertex a unit or two beside a segment that runs through it, not
   1e-12 of the segment's length).  Exactly-on vertices are the rule; the band admits the Steiner
   points a mesher rounds onto a segment -- split points and, at two
   crossing segments, their intersection, which is rarely representable:
   the segment is then the union of pieces a..x..b that are collinear up to
   that rounding.  (A split point is off by about 1e-16 of the coordinates'
   size, so 1e-12 alone is ample unless a segment is 10^4 times shorter than
   its coordinates; the ulp term admits the rounding of a split point on a
   shorter segment, which no double can place closer.)  The number of such vertices and the worst relative
   distance are a note.  The segment must be a chain of mesh edges from a
   to b through the vertices lying on it, in order: walking from a, the
   next vertex is always the nearest neighbour ahead (strictly larger
   position along ab) that lies on the segment.
   Where the chain stops at a vertex c short of b, the segment must leave
   the mesh there -- the direction from c towards b lies in no triangle's
   corner at c -- and the open piece from c to the next used vertex on the
   segment must meet no closed triangle (exact: a separating line among the
   piece's own and the triangle's edges, the piece's line only where the
   triangle touches it outside the piece); then it runs through a hole or
   outside the domain (a note: Triangle and gdr eat the triangles on both
   sides of a segment dangling into a hole) and the chain resumes there.
   Anything else is a missing segment.  (A vertex on the segment that is
   no neighbour of the chain is not looked for: in a valid triangulation it
   could only sit in a sliver thinner than the band beside a chain edge.)
 * constrained-delaunay: every interior edge that is not on a segment
   chain has exact incircle <= 0 (segment edges are exempt; how many of
   them are not Delaunay is a statistic).
 * holes (unless --ignore-holes): no hole point lies inside a triangle or
   on an edge between two triangles that is on no segment.
 * attributes (--attributes): the .ele's first attribute is equal across
   every interior edge on no segment, so it changes only across segments.
 * regions (--attributes) and region-areas (--region-areas): the mesh is
   cut into pieces connected across non-segment edges (one flood); a
   region's piece is the one whose closed triangles hold its point (exact
   orientation; a point on a segment between two pieces is ambiguous and
   ignored, with a note, as is one outside the mesh); later regions
   override earlier ones.  Each triangle's attribute must be its region's
   (0 in no region: Triangle's rule for -A), and its exact area at most the
   region's maximum area (the double the mesher reads; <= 0 means none).

Small input angles and --min-angle.  An apex is a mesh vertex on two or
more segments: a shared endpoint, an input vertex inside another segment,
or a crossing vertex.  Each segment through it gives one arm (endpoint) or
two (inside it), pointing along the exact input direction.  Two arms of
different segments form a small input angle when the angle between them is
below 60 degrees (--small-angle DEG changes the limit), decided exactly:
d1.d2 > 0 and 4 (d1.d2)^2 > |d1|^2 |d2|^2.  Arms that point the same way
(overlapping collinear segments) are no angle.  A mesh vertex lies on an arm
when it is on that segment's chain (so up to the rounding band), on the
apex's side.  A triangle below the --min-angle bound is exempted (counted in
stats "min_angle_exempted") when
   (1) a shortest edge of it joins a point of one arm to a point of the
       other arm of one small angle (the apex counts as a point of both, so
       an edge from the apex to either arm qualifies), or
   (2) its smallest angle is at an apex and is no larger than one of the
       small input angles there (exact: cos^2 with signs compared).
An edge along a single arm never qualifies: such a triangle can be split.
Exempted triangles still have positive area (the orientation check).  Small
angles are notes and the JSON list "small_angles" (apex, vertex, the two
segment numbers, angle in degrees).

Exit status: 0 valid, 1 the mesh violates something, 2 usage error or an
unreadable / malformed file (reported as file:line: message).

Speed.  Pure Python, so every per-triangle pass is a bulk C-level operation
(map, zip, slicing, dict construction) or one tight comprehension.  The
cyclic garbage collector is switched off during a run: its passes over the
millions of token lists tripled the time.  Measured on this project's
2-core machine, Delaunay mesh of 10^6 random points (1,999,963 triangles):
about 20 s and 2 GB for the default or --convex run (read 3.7 s, edge
pairing 5 s, incircle 5 s); about 27 s with --points --neigh --min-angle
--max-area, 37 s and 3.2 GB adding --edge --edge-markers; 10^5 triangles in
0.9 s (1.4 s with every option).
Coordinates that need very long integers (a subnormal next to 1.0 makes
~1100-bit ints) stay exact but run about 6 times slower.

With --poly, 10^5 triangles take about 1 s and 10^6 about 11 s (13 s with
--attributes, whose flood is a Python loop).

Second-order meshes (-o2: six nodes per triangle).  Every check above
uses the three corners.  The "second-order" check adds: node 4, 5, 6 of a
triangle is the midpoint of the edge opposite corner 1, 2, 3, to within
rounding (exact test on the scaled integers: |2m - a - b| <= 2^-49 max(|a|,
|b|) per coordinate, i.e. 4 units in the last place of a correctly rounded
midpoint); both triangles of an edge name the same node; a node is the
midpoint of one edge only, and never a corner.

Not checked: vertex boundary markers in .node, and segment markers.
"""

import argparse
import gc
import json
import math
import operator
import sys
import time
from bisect import bisect_left, bisect_right
from decimal import Decimal, getcontext, localcontext
from fractions import Fraction
from functools import cmp_to_key
from itertools import chain, compress, repeat

PROG = "meshcheck"
MAX_LISTED = 20        # messages kept per check (the count is always exact)

EXIT_OK, EXIT_INVALID, EXIT_USAGE = 0, 1, 2


# ----------------------------------------------------------------------------
# Reading Triangle's files
# ----------------------------------------------------------------------------

class InputError(Exception):
    """A file that cannot be read or does not follow its format (exit 2)."""

    def __init__(self, path, line, msg):
        super().__init__(msg)
        self.path, self.line, self.msg = path, line, msg

    def __str__(self):
        if self.line:
            return "%s:%d: %s" % (self.path, self.line, self.msg)
        return "%s: %s" % (self.path, self.msg)


def read_text(path):
    """The whole file as text; InputError if it cannot be read or is not UTF-8."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise InputError(path, 0, "cannot read: %s" % (e.strerror or e))
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise InputError(path, data.count(b"\n", 0, e.start) + 1,
                         "not a text file (invalid UTF-8)")


class _Table:
    """The comment-stripped lines of a file, tokenised.

    Only two bulk passes run on the fast path: one text.split() for all the
    tokens, and a per-line token count (its lists die at once, so this is
    cheap) to prove that every record line has the right number of fields.
    Line numbers are only worked out when an error is reported."""

    def __init__(self, path):
        self.path = path
        text = read_text(path)
        lines = text.split("\n")
        if "#" in text:
            lines = [ln.partition("#")[0] if "#" in ln else ln for ln in lines]
            text = "\n".join(lines)
        # Python's int() and float() accept '1_000' and non-ASCII digits;
        # the C readers of these formats do not, so neither do we.
        if not text.isascii() or "_" in text:
            for i, ln in enumerate(lines):
                if not ln.isascii() or "_" in ln:
                    raise InputError(path, i + 1, "unexpected character in %r"
                                     % ln.strip()[:40])
        self.lines = lines
        self.counts = list(map(len, map(str.split, lines)))
        self.tokens = text.split()
        self.hline = next((i for i, c in enumerate(self.counts) if c), None)
        self._linenos = None

    def lineno(self, r):
        """Line number of record r (0 = header; r may be one past the end)."""
        if self._linenos is None:
            self._linenos = [i + 1 for i, c in enumerate(self.counts) if c]
        if r < len(self._linenos):
            return self._linenos[r]
        return len(self.lines)

    def fail(self, r, msg):
        raise InputError(self.path, self.lineno(r), msg)

    def header(self, names):
        """The header's integer fields, exactly len(names) of them."""
        if self.hline is None:
            raise InputError(self.path, 0, "empty file: no header line (%s)"
                             % " ".join(names))
        h = self.lines[self.hline].split()
        if len(h) != len(names):
            self.fail(0, "header must have %d fields (%s), found %d"
                      % (len(names), " ".join(names), len(h)))
        vals = []
        for name, tok in zip(names, h):
            try:
                v = int(tok)
            except ValueError:
                self.fail(0, "header field <%s> must be an integer, found %r"
                          % (name, tok))
            if v < 0:
                self.fail(0, "header field <%s> is negative (%d)" % (name, v))
            vals.append(v)
        self.hwidth = len(h)
        return vals

    def body(self, count, width, what, layout):
        """The `count` records after the header, each exactly `width`
        tokens, flattened into one list (record r is flat[r*width:...])."""
        rest = self.counts[self.hline + 1:]
        if any(c != width and c != 0 for c in set(rest)):
            for i, c in enumerate(rest):
                if c != width and c != 0:
                    raise InputError(self.path, self.hline + 2 + i,
                                     "expected %d fields (%s), found %d"
                                     % (width, layout, c))
        have = len(rest) - rest.count(0)
        if have < count:
            self.fail(have + 1, "the header announces %d %s, but the file "
                      "ends after %d" % (count, what, have))
        if have > count:
            self.fail(count + 1, "unexpected line after the %d %s announced "
                      "by the header" % (count, what))
        flat = self.tokens[self.hwidth:]
        self.tokens = None
        return flat

    def column(self, flat, width, col, conv, what):
        """Column `col` of the records, converted by conv (int or float)."""
        try:
            vals = list(map(conv, flat[col::width]))
        except ValueError:
            for r in range(len(flat) // width):
                tok = flat[r * width + col]
                try:
                    conv(tok)
                except ValueError:
                    self.fail(r + 1, "%s must be %s, found %r"
                              % (what, "an integer" if conv is int
                                 else "a number", tok))
            raise                                  # not reached
        if conv is float and not all(map(math.isfinite, vals)):
            for r, v in enumerate(vals):
                if not math.isfinite(v):
                    self.fail(r + 1, "%s is not a finite number (%r)"
                              % (what, flat[r * width + col]))
        return vals

    def numbering(self, idx, base, what):
        """Record numbers must run base, base+1, ... ."""
        if idx != list(range(base, base + len(idx))):
            for r, v in enumerate(idx):
                if v != base + r:
                    self.fail(r + 1, "%s is numbered %d, expected %d (records "
                              "are numbered consecutively from %d)"
                              % (what, v, base + r, base))


class Node:
    """A .node file: n vertices, coordinates as doubles, numbering base."""

    def __init__(self, path):
        tb = _Table(path)
        n, dim, nattr, nmark = tb.header(
            ["npoints", "dimension", "nattributes", "nmarkers"])
        if dim != 2:
            tb.fail(0, "dimension must be 2, found %d" % dim)
        if nmark > 1:
            tb.fail(0, "<nmarkers> must be 0 or 1, found %d" % nmark)
        width = 3 + nattr + nmark
        layout = "index x y" + (" +%d attributes" % nattr if nattr else "") \
            + (" marker" if nmark else "")
        flat = tb.body(n, width, "vertices", layout)
        idx = tb.column(flat, width, 0, int, "vertex number")
        self.base = idx[0] if idx else 0
        if self.base not in (0, 1):
            tb.fail(1, "the first vertex must be numbered 0 or 1, found %d"
                    % self.base)
        tb.numbering(idx, self.base, "vertex")
        self.path, self.n = path, n
        self.xs = tb.column(flat, width, 1, float, "x coordinate")
        self.ys = tb.column(flat, width, 2, float, "y coordinate")
        for a in range(nattr):
            tb.column(flat, width, 3 + a, float, "attribute %d" % (a + 1))
        self.markers = (tb.column(flat, width, width - 1, int, "boundary marker")
                        if nmark else None)


class Ele:
    """An .ele file: corners A, B, C (0-based, not yet range-checked)."""

    def __init__(self, path, base):
        tb = _Table(path)
        t, nodes, nattr = tb.header(
            ["ntriangles", "nodes_per_triangle", "nattributes"])
        if nodes < 3:
            tb.fail(0, "<nodes_per_triangle> must be at least 3, found %d"
                    % nodes)
        width = 1 + nodes + nattr
        layout = "index v1 v2 v3" + (" +%d nodes" % (nodes - 3) if nodes > 3
                                     else "") \
            + (" +%d attributes" % nattr if nattr else "")
        flat = tb.body(t, width, "triangles", layout)
        idx = tb.column(flat, width, 0, int, "triangle number")
        tb.numbering(idx, base, "triangle")
        cols = [tb.column(flat, width, 1 + j, int, "vertex number")
                for j in range(nodes)]
        if base:
            cols = [list(map(operator.sub, c, repeat(base))) for c in cols]
        attrs = [tb.column(flat, width, 1 + nodes + a, float,
                           "attribute %d" % (a + 1)) for a in range(nattr)]
        self.attr = attrs[0] if attrs else None     # first attribute (-A)
        self.path, self.t, self.nodes = path, t, nodes
        self.A, self.B, self.C = cols[0], cols[1], cols[2]
        self.extra = cols[3:]          # second-order nodes (-o2), if any


class Neigh:
    """A .neigh file: flat list, entry 3t+i = neighbour opposite corner i,
    in the file's own numbering."""

    def __init__(self, path, base):
        tb = _Table(path)
        t, per = tb.header(["ntriangles", "neighbours_per_triangle"])
        if per != 3:
            tb.fail(0, "<neighbours_per_triangle> must be 3, found %d" % per)
        flat = tb.body(t, 4, "triangles", "index n1 n2 n3")
        idx = tb.column(flat, 4, 0, int, "triangle number")
        tb.numbering(idx, base, "triangle")
        out = [0] * (3 * t)
        for j in range(3):
            out[j::3] = tb.column(flat, 4, 1 + j, int, "neighbour")
        # kept in the file's numbering (-1 = none); compared as such
        self.path, self.t, self.flat, self.base = path, t, out, base


class Edge:
    """An .edge file: endpoints (0-based) and optional markers."""

    def __init__(self, path, base):
        tb = _Table(path)
        m, nmark = tb.header(["nedges", "nmarkers"])
        if nmark > 1:
            tb.fail(0, "<nmarkers> must be 0 or 1, found %d" % nmark)
        width = 3 + nmark
        flat = tb.body(m, width, "edges",
                       "index v1 v2" + (" marker" if nmark else ""))
        idx = tb.column(flat, width, 0, int, "edge number")
        tb.numbering(idx, base, "edge")
        v1 = tb.column(flat, width, 1, int, "vertex number")
        v2 = tb.column(flat, width, 2, int, "vertex number")
        if base:
            v1 = list(map(operator.sub, v1, repeat(base)))
            v2 = list(map(operator.sub, v2, repeat(base)))
        self.path, self.m, self.v1, self.v2 = path, m, v1, v2
        self.markers = tb.column(flat, width, 3, int, "marker") if nmark \
            else None


class Poly:
    """A .poly file (the input PSLG): vertices (or the .node beside it when
    it lists none), segments, hole points and regional attributes / areas.

    Record numbers of segments, holes and regions are not checked (the
    endpoints are); vertex numbers must run consecutively from 0 or 1."""

    def __init__(self, path):
        self.path = path
        text = read_text(path)
        recs = []                                  # (line number, tokens)
        for i, ln in enumerate(text.split("\n")):
            ln = ln.partition("#")[0]
            if not ln.isascii() or "_" in ln:
                raise InputError(path, i + 1, "unexpected character in %r"
                                 % ln.strip()[:40])
            tok = ln.split()
            if tok:
                recs.append((i + 1, tok))
        self._recs, self._at = recs, 0

        n, dim, nattr, nmark = self._header(
            ["nvertices", "dimension", "nattributes", "nmarkers"], "vertex")
        if dim != 2:
            self._fail(self._last, "dimension must be 2, found %d" % dim)
        if nmark > 1:
            self._fail(self._last, "<nmarkers> must be 0 or 1, found %d"
                       % nmark)
        self.node_path = None
        if n == 0:
            # Triangle's rule: no vertices here means they are in BASE.node
            b = path[:-5] if path.endswith(".poly") else path
            self.node_path = b + ".node"
            node = Node(self.node_path)
            self.n, self.base = node.n, node.base
            self.xs, self.ys = node.xs, node.ys
        else:
            rows = self._rows(n, 3 + nattr + nmark, "vertices",
                              "index x y" + (" +%d attributes" % nattr
                                             if nattr else "")
                              + (" marker" if nmark else ""))
            idx = [self._int(r, 0, "vertex number") for r in rows]
            self.base = idx[0]
            if self.base not in (0, 1):
                self._fail(rows[0][0], "the first vertex must be numbered 0 "
                           "or 1, found %d" % self.base)
            for k, (r, v) in enumerate(zip(rows, idx)):
                if v != self.base + k:
                    self._fail(r[0], "vertex is numbered %d, expected %d "
                               "(vertices are numbered consecutively from %d)"
                               % (v, self.base + k, self.base))
            self.n = n
            self.xs = [self._float(r, 1, "x coordinate") for r in rows]
            self.ys = [self._float(r, 2, "y coordinate") for r in rows]

        m, smark = self._header(["nsegments", "nmarkers"], "segment")
        if smark > 1:
            self._fail(self._last, "<nmarkers> must be 0 or 1, found %d"
                       % smark)
        rows = self._rows(m, 3 + smark, "segments",
                          "index v1 v2" + (" marker" if smark else ""))
        self.seg_id = [self._int(r, 0, "segment number") for r in rows]
        self.seg_line = [r[0] for r in rows]
        ends = []
        for r in rows:
            for c in (1, 2):
                v = self._int(r, c, "vertex number")
                if not self.base <= v < self.base + self.n:
                    self._fail(r[0], "segment %s refers to vertex %d, but the "
                               "vertices are numbered %d..%d"
                               % (r[1][0], v, self.base,
                                  self.base + self.n - 1))
                ends.append(v - self.base)
        self.sa, self.sb = ends[0::2], ends[1::2]

        self.hole_xs, self.hole_ys, self.hole_id = [], [], []
        if self._at < len(self._recs):            # the hole count is optional
            (h,) = self._header(["nholes"], "hole")
            rows = self._rows(h, 3, "holes", "index x y")
            self.hole_id = [r[1][0] for r in rows]
            self.hole_xs = [self._float(r, 1, "x coordinate") for r in rows]
            self.hole_ys = [self._float(r, 2, "y coordinate") for r in rows]

        # regions: (x, y, attribute, maximum area as written or None)
        self.regions, self.region_id = [], []
        self.short_regions = 0
        if self._at < len(self._recs):
            (g,) = self._header(["nregions"], "region")
            # Triangle's sample la.poly omits the maximum area (4 fields):
            # accepted, as a region without an area bound
            rows = self._rows(g, (4, 5), "regions",
                              "index x y attribute [maximum_area]")
            for r in rows:
                x = self._float(r, 1, "x coordinate")
                y = self._float(r, 2, "y coordinate")
                at = self._float(r, 3, "regional attribute")
                if len(r[1]) == 5:
                    self._float(r, 4, "maximum area")
                    area = r[1][4]
                else:
                    area = None
                    self.short_regions += 1
                self.regions.append((x, y, at, area))
                self.region_id.append(r[1][0])
        if self._at < len(self._recs):
            self._fail(self._recs[self._at][0], "unexpected line after the "
                       "regional attributes")
        del self._recs

    def _fail(self, line, msg):
        raise InputError(self.path, line, msg)

    def _header(self, names, what):
        if self._at >= len(self._recs):
            last = self._recs[-1][0] if self._recs else 0
            self._fail(last, "the file ends before the %s header (%s)"
                       % (what, " ".join(names)))
        line, tok = self._recs[self._at]
        self._at += 1
        self._last = line
        if len(tok) != len(names):
            self._fail(line, "%s header must have %d field%s (%s), found %d"
                       % (what, len(names), "" if len(names) == 1 else "s",
                          " ".join(names), len(tok)))
        vals = []
        for name, t in zip(names, tok):
            try:
                v = int(t)
            except ValueError:
                self._fail(line, "header field <%s> must be an integer, "
                           "found %r" % (name, t))
            if v < 0:
                self._fail(line, "header field <%s> is negative (%d)"
                           % (name, v))
            vals.append(v)
        return vals

    def _rows(self, count, width, what, layout):
        rows = self._recs[self._at:self._at + count]
        if len(rows) < count:
            last = self._recs[-1][0] if self._recs else 0
            self._fail(last, "the header announces %d %s, but the file ends "
                       "after %d" % (count, what, len(rows)))
        widths = width if isinstance(width, tuple) else (width,)
        for line, tok in rows:
            if len(tok) not in widths:
                self._fail(line, "expected %s fields (%s), found %d"
                           % (" or ".join(map(str, widths)), layout,
                              len(tok)))
        self._at += count
        return rows

    def _int(self, row, col, what):
        try:
            return int(row[1][col])
        except ValueError:
            self._fail(row[0], "%s must be an integer, found %r"
                       % (what, row[1][col]))

    def _float(self, row, col, what):
        try:
            v = float(row[1][col])
        except ValueError:
            self._fail(row[0], "%s must be a number, found %r"
                       % (what, row[1][col]))
        if not math.isfinite(v):
            self._fail(row[0], "%s is not a finite number (%r)"
                       % (what, row[1][col]))
        return v


# ----------------------------------------------------------------------------
# Exact arithmetic helpers
# ----------------------------------------------------------------------------

def common_scale(*coord_lists):
    """Smallest S such that x * 2**S is an integer for every coordinate x.

    A nonzero double x = m * 2**(e-53) with frexp exponent e and integer m,
    and e is at least the exponent of the smallest nonzero |x|."""
    smallest = [min(map(abs, filter(None, c)), default=0.0)
                for c in coord_lists]
    smallest = [s for s in smallest if s]
    if not smallest:
        return 0
    return max(0, 53 - math.frexp(min(smallest))[1])


def to_ints(vals, scale):
    """The exact integers vals[i] * 2**scale."""
    biggest = max(map(abs, vals), default=0.0)
    if biggest == 0.0 or math.frexp(biggest)[1] + scale < 1020:
        return list(map(int, map(math.ldexp, vals, repeat(scale))))
    out = []                                  # huge dynamic range: slow path
    for v in vals:
        num, den = v.as_integer_ratio()       # den is a power of two
        out.append(num << (scale - den.bit_length() + 1))
    return out


def orient(ax, ay, bx, by, cx, cy):
    """Twice the signed area of abc (exact for ints)."""
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)


def to_float(num, den=1):
    """num/den as a float; +-inf when it is beyond the float range."""
    try:
        return num / den if den != 1 else float(num)
    except OverflowError:
        return math.inf if (num > 0) == (den > 0) else -math.inf


def _half(x, y):
    """0 for directions with angle in [0, pi), 1 for [pi, 2pi)."""
    return 0 if (y > 0 or (y == 0 and x > 0)) else 1


def angle_less(ax, ay, bx, by):
    """Exact: angle of direction a < angle of direction b, angles in [0,2pi)."""
    ha, hb = _half(ax, ay), _half(bx, by)
    if ha != hb:
        return ha < hb
    return ax * by - ay * bx > 0


def convex_hull_area2(xs, ys, X, Y):
    """Twice the area of the convex hull of the points, exactly.

    Points certainly inside the quadrilateral of the four extreme points are
    dropped first (a float test with a margin far above its rounding error,
    so only points that are surely interior go); the rest are sorted and run
    through Andrew's monotone chain with exact integer orientation."""
    n = len(xs)
    if n < 3:
        return 0
    cand = range(n)
    span = max(max(xs) - min(xs), max(ys) - min(ys))
    if 1e-100 < span < 1e100 and n > 64:
        ext = [min(cand, key=xs.__getitem__), min(cand, key=ys.__getitem__),
               max(cand, key=xs.__getitem__), max(cand, key=ys.__getitem__)]
        # counter-clockwise: leftmost, bottom, rightmost, top
        margin = 1e-12 * span * span
        q = [(xs[i], ys[i]) for i in ext]
        (x0, y0), (x1, y1), (x2, y2), (x3, y3) = q
        cand = [i for i, px, py in zip(range(n), xs, ys)
                if not ((x1 - x0) * (py - y0) - (y1 - y0) * (px - x0) > margin
                        and (x2 - x1) * (py - y1) - (y2 - y1) * (px - x1) > margin
                        and (x3 - x2) * (py - y2) - (y3 - y2) * (px - x2) > margin
                        and (x0 - x3) * (py - y3) - (y0 - y3) * (px - x3) > margin)]
    pts = sorted(set((X[i], Y[i]) for i in cand))
    if len(pts) < 3:
        return 0

    def chain_(seq):
        h = []
        for p in seq:
            while len(h) >= 2 and orient(h[-2][0], h[-2][1], h[-1][0],
                                         h[-1][1], p[0], p[1]) <= 0:
                h.pop()
            h.append(p)
        return h

    hull = chain_(pts)[:-1] + chain_(reversed(pts))[:-1]
    area2 = 0
    for i in range(len(hull)):
        (ax, ay), (bx, by) = hull[i - 1], hull[i]
        area2 += ax * by - ay * bx
    return area2


# --- exact angle threshold (cos^2 of a rational number of degrees) ---

def _dec_pi():
    """pi at the current decimal precision (Machin's formula)."""
    def atan_inv(k):
        x = Decimal(1) / k
        x2, term, total, n = x * x, x, x, 1
        while True:
            term = -term * x2
            n += 2
            d = term / n
            if d == 0 or abs(d) < Decimal(10) ** (-getcontext().prec - 5):
                return total
            total += d
    return 16 * atan_inv(5) - 4 * atan_inv(239)


def _dec_cos(x):
    """cos x by its Taylor series at the current decimal precision."""
    x2, term, total, n = x * x, Decimal(1), Decimal(1), 0
    eps = Decimal(10) ** (-getcontext().prec - 2)
    while True:
        n += 2
        term = -term * x2 / (n * (n - 1))
        if abs(term) < eps:
            return total
        total += term


def cos2_bounds(deg, digits):
    """Rationals lo < cos^2(deg degrees) < hi, hi - lo = 2*10**-digits.

    Computed in decimal with `digits`+20 significant digits; for angles in
    [0, 90] every quantity is below 4 in size and the few hundred roundings
    cost far less than the 10**-digits margin."""
    with localcontext() as ctx:
        ctx.prec = digits + 20
        theta = Decimal(deg.numerator) * _dec_pi() / (Decimal(deg.denominator)
                                                     * 180)
        c = _dec_cos(theta)
        c2 = Fraction(c * c)
    err = Fraction(1, 10 ** digits)
    return c2 - err, c2 + err


# cos^2 is rational at a rational number of degrees in [0, 90] only here
# (Niven's theorem applied to cos 2*theta = 2 cos^2 theta - 1).
_RATIONAL_COS2 = {Fraction(0): Fraction(1), Fraction(30): Fraction(3, 4),
                  Fraction(45): Fraction(1, 2), Fraction(60): Fraction(1, 4),
                  Fraction(90): Fraction(0)}


def angle_at_least(dot, l1, l2, deg, cache):
    """Exactly: is the angle between vectors with dot product `dot` and
    squared lengths l1, l2 (ints) at least `deg` degrees (0 < deg < 90)?

    theta >= deg  <=>  cos theta <= cos deg  <=>  dot <= 0 or
    dot^2 <= cos^2(deg) * l1 * l2.  For an irrational cos^2(deg) equality is
    impossible (the left side is rational), so narrowing the interval always
    ends."""
    if dot <= 0:
        return True
    c = _RATIONAL_COS2.get(deg)
    lhs, prod = dot * dot, l1 * l2
    if c is not None:
        return lhs * c.denominator <= c.numerator * prod
    digits = 40
    while True:
        if digits not in cache:
            cache[digits] = cos2_bounds(deg, digits)
        lo, hi = cache[digits]
        if lhs * lo.denominator <= lo.numerator * prod:
            return True
        if lhs * hi.denominator > hi.numerator * prod:
            return False
        digits *= 2


# ----------------------------------------------------------------------------
# The report
# ----------------------------------------------------------------------------

CHECK_ORDER = [
    "index", "repeated-vertex", "degenerate", "orientation",
    "non-manifold-edge", "edge-direction", "second-order", "boundary-pinch",
    "fan", "boundary-simple", "nesting", "convex", "hull-area", "area-sum",
    "unused-vertex", "duplicate-vertex", "points-missing", "delaunay",
    "vertices", "segments", "constrained-delaunay", "holes", "attributes",
    "regions", "region-areas",
    "neigh", "edge", "edge-markers", "min-angle", "max-area"]


class Report:
    def __init__(self):
        self.errors = []            # {"check", "message"} (capped per check)
        self.counts = {}            # check -> number of violations found
        self.warnings = []
        self.notes = []
        self.checks = {}            # check -> "ok" | "FAIL" | "skipped: ..."
        self.stats = {}
        self.timings = {}
        self.small_angles = []      # with --poly: {"apex", "vertex", ...}

    def fail(self, check, message):
        self.counts[check] = self.counts.get(check, 0) + 1
        self.checks[check] = "FAIL"
        if self.counts[check] <= MAX_LISTED:
            self.errors.append({"check": check, "message": message})

    def passed(self, check, detail=None):
        if check not in self.counts:
            self.checks[check] = "ok" + (" (%s)" % detail if detail else "")

    def skip(self, check, why):
        if check not in self.checks:
            self.checks[check] = "skipped: " + why

    def warn(self, check, message):
        if len(self.warnings) < 5 * MAX_LISTED:
            self.warnings.append({"check": check, "message": message})

    @property
    def valid(self):
        return not self.counts


class Options:
    def __init__(self, **kw):
        self.convex = False
        self.points = None          # Node of the original input points
        self.neigh = None           # Neigh
        self.edge = None            # Edge
        self.edge_markers = False
        self.min_angle = None       # Fraction (degrees)
        self.max_area = None        # Fraction
        self.delaunay = True
        self.poly = None            # Poly: the input PSLG
        self.ignore_holes = False
        self.attributes = False     # check the first triangle attribute
        self.region_areas = False   # check the regions' maximum areas
        self.small_angle = Fraction(60)  # input angles below it are small
        self.__dict__.update(kw)


# ----------------------------------------------------------------------------
# The checker
# ----------------------------------------------------------------------------

def check_mesh(node, ele, opt):
    """Run every check on the mesh; return a Report."""
    rep = Report()
    clock = [time.perf_counter()]

    def lap(name):
        now = time.perf_counter()
        rep.timings[name] = round(now - clock[0], 3)
        clock[0] = now

    n, T, base = node.n, ele.t, node.base
    A, B, C = ele.A, ele.B, ele.C
    rep.stats.update(vertices=n, triangles=T)

    def tri(t):
        return "triangle %d (%d %d %d)" % (t + base, A[t] + base, B[t] + base,
                                          C[t] + base)

    # --- indices ------------------------------------------------------------
    cols = [A, B, C] + ele.extra
    if T and any(min(c) < 0 or max(c) >= n for c in cols):
        for t in range(T):
            for c in cols:
                if not 0 <= c[t] < n:
                    rep.fail("index", "%s refers to vertex %d, but the "
                             "vertices are numbered %d..%d"
                             % ("triangle %d" % (t + base), c[t] + base, base,
                                n - 1 + base))
        rep.notes.append("all other checks skipped: invalid vertex indices")
        return rep
    rep.passed("index")

    # --- exact coordinates --------------------------------------------------
    xs, ys = node.xs, node.ys
    pts, poly = opt.points, opt.poly
    extra = []
    if pts:
        extra += [pts.xs, pts.ys]
    if poly:
        extra += [poly.xs, poly.ys, poly.hole_xs, poly.hole_ys,
                  [r[0] for r in poly.regions], [r[1] for r in poly.regions]]
    scale = common_scale(xs, ys, *extra)
    X, Y = to_ints(xs, scale), to_ints(ys, scale)
    lap("convert")

    # --- orientation: exact orient2d of every triangle ----------------------
    gx, gy = X.__getitem__, Y.__getitem__
    XA, YA = list(map(gx, A)), list(map(gy, A))
    XB, YB = list(map(gx, B)), list(map(gy, B))
    XC, YC = list(map(gx, C)), list(map(gy, C))
    dets = [(xb - xa) * (yc - ya) - (yb - ya) * (xc - xa)
            for xa, ya, xb, yb, xc, yc in zip(XA, YA, XB, YB, XC, YC)]
    oriented = True
    if T and min(dets) <= 0:
        oriented = False
        for t, d in enumerate(dets):
            if d > 0:
                continue
            a, b, c = A[t], B[t], C[t]
            if a == b or b == c or a == c:
                rep.fail("repeated-vertex", "%s repeats a vertex" % tri(t))
            elif d == 0:
                rep.fail("degenerate", "%s is degenerate: its corners are "
                         "collinear (orient2d = 0)" % tri(t))
            else:
                rep.fail("orientation", "%s is clockwise (orient2d < 0); "
                         "corners must be counter-clockwise" % tri(t))
    for k in ("repeated-vertex", "degenerate", "orientation"):
        rep.passed(k)
    area2 = sum(dets)                    # twice the total area, scaled
    lap("orientation")

    # --- edges: each directed edge at most once -----------------------------
    # Half-edge slot 3t+j is triangle t's edge opposite corner j:
    # j=0: B->C, j=1: C->A, j=2: A->B (the .neigh convention).
    N = max(n, 1)
    keys = [0] * (3 * T)
    keys[0::3] = [b * N + c for b, c in zip(B, C)]
    keys[1::3] = [c * N + a for c, a in zip(C, A)]
    keys[2::3] = [a * N + b for a, b in zip(A, B)]
    slot_of = dict(zip(keys, range(3 * T)))
    manifold = len(slot_of) == 3 * T
    corner = [0] * (3 * T)               # corner[3t+j] = corner j of t
    corner[0::3], corner[1::3], corner[2::3] = A, B, C
    if not manifold:
        _report_edge_multiplicity(rep, keys, N, base)
    rep.passed("non-manifold-edge")
    rep.passed("edge-direction")
    rkeys = [0] * (3 * T)
    rkeys[0::3] = [c * N + b for b, c in zip(B, C)]
    rkeys[1::3] = [a * N + c for c, a in zip(C, A)]
    rkeys[2::3] = [b * N + a for a, b in zip(A, B)]
    twin = list(map(slot_of.get, rkeys, repeat(-1)))
    del slot_of
    # undirected key of a half-edge u->v: min(u*N+v, v*N+u)
    ukeys = list(map(min, keys, rkeys)) if opt.edge is not None else None
    del rkeys
    bslots = list(compress(range(3 * T), map((-1).__eq__, twin)))
    nb = len(bslots)
    n_edges = nb + (3 * T - nb) // 2
    rep.stats.update(edges=n_edges, boundary_edges=nb,
                     interior_edges=(3 * T - nb) // 2)
    lap("edges")

    def origin(s):
        return corner[s - s % 3 + (s % 3 + 1) % 3]

    def dest(s):
        return corner[s - s % 3 + (s % 3 + 2) % 3]

    used = set(A)
    used.update(B)
    used.update(C)
    rep.stats["used_vertices"] = len(used)

    # --- second-order nodes (-o2) -------------------------------------------
    if ele.nodes == 6:
        _check_second_order(rep, ele, corner, twin, used, X, Y, xs, ys, base)
    lap("second-order")

    # --- boundary loops -----------------------------------------------------
    loops = None
    pinch_out = {}                       # pinched vertex -> its out slots
    if manifold:
        borig = [origin(s) for s in bslots]
        bdest = [dest(s) for s in bslots]
        out_of = dict(zip(borig, bslots))
        if len(out_of) != nb:
            for s, v in zip(bslots, borig):
                if out_of[v] != s:
                    pinch_out.setdefault(v, [out_of[v]]).append(s)
        if sorted(bdest) != sorted(borig):
            rep.fail("boundary-pinch", "internal: boundary half-edges do not "
                     "close up into loops")
        else:
            rep.passed("boundary-pinch", "%d pinched vertices (the boundary "
                       "touches itself there)" % len(pinch_out)
                       if pinch_out else None)
            rep.stats["pinched_vertices"] = len(pinch_out)

            def nxt(s):
                v = dest(s)
                if v not in pinch_out:
                    return out_of[v]
                # turn clockwise through s's fan to its outgoing edge
                q = s - s % 3 + (s % 3 + 1) % 3
                while twin[q] >= 0:
                    w = twin[q]
                    q = w - w % 3 + (w % 3 + 1) % 3
                return q
            loops, seen = [], set()
            for s0 in bslots:
                if s0 in seen:
                    continue
                loop, s = [], s0
                while s not in seen:
                    seen.add(s)
                    loop.append(s)
                    s = nxt(s)
                loops.append(loop)
            rep.stats["boundary_loops"] = len(loops)
    else:
        rep.skip("boundary-pinch", "edges are not manifold")

    # --- fans ---------------------------------------------------------------
    if loops is not None and oriented:      # corners must sweep ccw
        _check_fans(rep, A, B, C, YA, YB, YC, X, Y, used, bslots, origin,
                    dest, base, pinch_out)
    else:
        rep.skip("fan", "orientation, edges or boundary failed")
    lap("fans")

    # --- self-check: total area equals the boundary's shoelace area ---------
    if manifold:
        shoe = 0
        for s in bslots:
            u, v = origin(s), dest(s)
            shoe += X[u] * Y[v] - X[v] * Y[u]
        if shoe != area2:
            rep.fail("area-sum", "internal: total area %r differs from the "
                     "boundary's enclosed area %r" % (area2, shoe))
        rep.passed("area-sum")

    # --- the domain -----------------------------------------------------------
    convex_mode = bool(opt.convex or pts is not None)
    if loops is not None and oriented:
        if convex_mode:
            _check_convex_boundary(rep, loops, origin, X, Y, base)
            rep.skip("boundary-simple", "implied by the convex boundary")
            rep.skip("nesting", "implied by the convex boundary")
        else:
            _check_boundary_simple(rep, loops, origin, dest, X, Y, base)
    else:
        why = "orientation or edges failed"
        for k in ("boundary-simple", "nesting", "convex"):
            rep.skip(k, why)
    lap("boundary")

    area_f = to_float(area2, 2 << (2 * scale))
    rep.stats["area"] = area_f
    if convex_mode:
        if pts is not None:
            px, py = to_ints(pts.xs, scale), to_ints(pts.ys, scale)
            hull2 = convex_hull_area2(pts.xs, pts.ys, px, py)
            what = "the input points"
        else:
            # second-order (-o2) nodes are float-rounded edge midpoints and
            # may lie a rounding outside the hull: they are not corners
            mids = set(chain.from_iterable(ele.extra)).difference(used)
            if mids:
                keep = [v for v in range(n) if v not in mids]
                hull2 = convex_hull_area2([xs[v] for v in keep],
                                          [ys[v] for v in keep],
                                          [X[v] for v in keep],
                                          [Y[v] for v in keep])
                rep.stats["second_order_nodes"] = len(mids)
            else:
                hull2 = convex_hull_area2(xs, ys, X, Y)
            what = "the mesh vertices"
        rep.stats["hull_area"] = to_float(hull2, 2 << (2 * scale))
        if hull2 != area2:
            rep.fail("hull-area", "the triangles' total area %.17g differs "
                     "from the area %.17g of the convex hull of %s (exactly: "
                     "%s)" % (area_f, rep.stats["hull_area"], what,
                              Fraction(area2 - hull2, 2 << (2 * scale))))
        rep.passed("hull-area")
        lap("hull")

    # --- vertices: used, duplicated, input points present -------------------
    where = _check_vertices(rep, node, ele, used, convex_mode, pts, base)
    lap("vertices")

    # --- PSLG: segments, constrained Delaunay, holes, regions -----------------
    pslg = None
    if poly is not None:
        rep.skip("delaunay", "--poly: constrained-delaunay instead")
        m = _MeshView(T=T, base=base, A=A, B=B, C=C, XA=XA, YA=YA, XB=XB,
                      YB=YB, XC=XC, YC=YC, X=X, Y=Y, xs=xs, ys=ys,
                      corner=corner, twin=twin, origin=origin, dest=dest,
                      tri=tri, used=used, where=where, dets=dets, scale=scale,
                      attr=ele.attr, ele_path=ele.path, pinch_out=pinch_out)
        if manifold and oriented:
            m.CX, m.CY = [0] * (3 * T), [0] * (3 * T)
            m.CX[0::3], m.CX[1::3], m.CX[2::3] = XA, XB, XC
            m.CY[0::3], m.CY[1::3], m.CY[2::3] = YA, YB, YC
            m.pairs = list(compress(range(3 * T), map(operator.gt, twin,
                                                      range(3 * T))))
        pslg = _Pslg(rep, poly, opt, m, manifold and oriented and
                     loops is not None)
        pslg.run()
        m.CX = m.CY = m.pairs = None
        lap("pslg")

    # --- Delaunay -----------------------------------------------------------
    if poly is not None:
        pass
    elif not opt.delaunay:
        rep.skip("delaunay", "--no-delaunay")
    elif not (manifold and oriented):
        rep.skip("delaunay", "orientation or edges failed")
    else:
        CX, CY = [0] * (3 * T), [0] * (3 * T)
        CX[0::3], CX[1::3], CX[2::3] = XA, XB, XC
        CY[0::3], CY[1::3], CY[2::3] = YA, YB, YC
        pairs = list(compress(range(3 * T), map(operator.gt, twin,
                                                range(3 * T))))
        bad, cocircular = _delaunay(pairs, twin, CX, CY)
        del CX, CY
        for s in bad:
            t, w = s // 3, twin[s]
            rep.fail("delaunay", "edge %d-%d (between triangles %d and %d) is "
                     "not locally Delaunay: vertex %d lies strictly inside the "
                     "circumcircle of %s" % (origin(s) + base, dest(s) + base,
                                             t + base, w // 3 + base,
                                             corner[w] + base, tri(t)))
        rep.stats["cocircular_edges"] = cocircular
        rep.passed("delaunay", "%d cocircular edge%s" % (
            cocircular, "" if cocircular == 1 else "s") if cocircular else None)
    lap("delaunay")

    # --- .neigh and .edge -----------------------------------------------------
    if opt.neigh is not None:
        if manifold:
            _check_neigh(rep, opt.neigh, twin, T, base)
        else:
            rep.skip("neigh", "edges are not manifold")
    if opt.edge is not None:
        _check_edge(rep, opt.edge, ukeys, twin, n, N, base, opt.edge_markers)
    lap("neigh/edge")

    # --- quality figures and thresholds ---------------------------------------
    _quality(rep, node, ele, dets, scale, opt, X, Y, tri,
             pslg.exempt if pslg is not None and pslg.pairs else None)
    lap("quality")
    return rep


def _check_second_order(rep, ele, corner, twin, used, X, Y, xs, ys, base):
    """Six-node triangles: node 3+j of triangle t at the midpoint of the
    edge opposite corner j, one node per edge, shared by its triangles."""
    extra = ele.extra
    T = ele.t
    node_edge = {}
    mids = set()
    for t in range(T):
        for j in range(3):
            w = extra[j][t]
            a, b = corner[3 * t + (j + 1) % 3], corner[3 * t + (j + 2) % 3]
            what = "node %d of triangle %d (vertex %d)" % (4 + j, t + base,
                                                           w + base)
            mids.add(w)
            key = (min(a, b), max(a, b))
            if node_edge.setdefault(w, key) != key:
                rep.fail("second-order", "%s is the midpoint node of edges "
                         "%d-%d and %d-%d" % (what, node_edge[w][0] + base,
                                              node_edge[w][1] + base,
                                              key[0] + base, key[1] + base))
            s = twin[3 * t + j]
            if s > 3 * t + j and extra[s % 3][s // 3] != w:
                rep.fail("second-order", "triangles %d and %d give edge %d-%d "
                         "different midpoint nodes (%d and %d)"
                         % (t + base, s // 3 + base, a + base, b + base,
                            w + base, extra[s % 3][s // 3] + base))
            for P in (X, Y):
                bound = max(abs(P[a]), abs(P[b]))
                if abs(2 * P[w] - P[a] - P[b]) << 49 > bound:
                    rep.fail("second-order", "%s at (%.17g, %.17g) is not the "
                             "midpoint of edge %d-%d" % (what, xs[w], ys[w],
                                                         a + base, b + base))
                    break
    both = mids & used
    for w in sorted(both)[:MAX_LISTED]:
        rep.fail("second-order", "vertex %d is both a corner and a midpoint "
                 "node" % (w + base))
    rep.stats["second_order_nodes"] = len(mids)
    rep.passed("second-order")


class _MeshView:
    """The mesh as check_mesh holds it, handed to the PSLG checks."""

    def __init__(self, **kw):
        self.__dict__.update(kw)


def _report_edge_multiplicity(rep, keys, N, base):
    """Slow path: explain which undirected edges are used wrongly."""
    uses = {}
    for s, k in enumerate(keys):
        u, v = divmod(k, N)
        uses.setdefault((min(u, v), max(u, v)), []).append((s // 3, u, v))
    for (u, v), lst in sorted(uses.items()):
        if len(lst) > 2:
            rep.fail("non-manifold-edge", "edge %d-%d is used by %d triangles "
                     "(%s); at most two may share an edge"
                     % (u + base, v + base, len(lst),
                        ", ".join(str(t + base) for t, _, _ in lst)))
        elif len(lst) == 2 and lst[0][1:] == lst[1][1:]:
            (t1, a, b), (t2, _, _) = lst
            rep.fail("edge-direction", "triangles %d and %d both traverse edge "
                     "%d->%d in the same direction (they overlap, or one is "
                     "listed twice)" % (t1 + base, t2 + base, a + base, b + base))


def _check_pinches(rep, A, B, C, X, Y, pinch_out, base):
    """The corners at each pinched vertex sweep disjoint angles."""
    arcs = {v: [] for v in pinch_out}
    for a, b, c in zip(A, B, C):
        for v, s, e in ((a, b, c), (b, c, a), (c, a, b)):
            if v in arcs:
                arcs[v].append((s, e))
    for v in sorted(arcs):
        vx, vy = X[v], Y[v]

        def before(p, q):       # direction v->p before v->q, from +x
            return angle_less(X[p] - vx, Y[p] - vy, X[q] - vx, Y[q] - vy)
        lst = sorted(arcs[v], key=cmp_to_key(
            lambda x, y: -1 if before(x[0], y[0]) else
            (1 if before(y[0], x[0]) else 0)))
        k = len(lst)
        for i, (s, e) in enumerate(lst):
            last = i + 1 == k
            wraps = before(e, s)
            if last and not wraps:
                continue
            s2 = lst[0 if last else i + 1][0]
            if (wraps and not last) or before(s2, e) or (
                    s2 != e and not before(e, s2)):
                rep.fail("fan", "the triangles around pinched vertex %d "
                         "overlap (the boundary touches itself there, but its "
                         "fans are not disjoint)" % (v + base))
                break


def _check_fans(rep, A, B, C, YA, YB, YC, X, Y, used, bslots, origin, dest,
                base, pinch_out=None):
    """Each vertex's triangles form one fan turning once (see the top);
    at a pinched vertex, fans sweeping disjoint angles."""
    pinch_out = pinch_out or {}
    hits = [a for a, ya, yb, yc in zip(A, YA, YB, YC) if yb < ya <= yc]
    hits += [b for b, ya, yb, yc in zip(B, YA, YB, YC) if yc < yb <= ya]
    hits += [c for c, ya, yb, yc in zip(C, YA, YB, YC) if ya < yc <= yb]
    if pinch_out:
        _check_pinches(rep, A, B, C, X, Y, pinch_out, base)
        hits = [v for v in hits if v not in pinch_out]
        used = used.difference(pinch_out)
    out_edge = {origin(s): s for s in bslots if origin(s) not in pinch_out}
    in_edge = {dest(s): s for s in bslots if dest(s) not in pinch_out}
    expect = used.difference(out_edge)          # interior vertices: once
    expected_of = {}
    for v, s in out_edge.items():
        w, u = dest(s), origin(in_edge[v])      # v->w leaves, u->v arrives
        px, py = X[w] - X[v], Y[w] - Y[v]
        qx, qy = X[u] - X[v], Y[u] - Y[v]
        if px * qy - py * qx == 0 and px * qx + py * qy > 0:
            rep.fail("fan", "boundary vertex %d: its two boundary edges (to %d "
                     "and from %d) leave in the same direction (the boundary "
                     "folds onto itself)" % (v + base, w + base, u + base))
            continue
        e = 1 if angle_less(qx, qy, px, py) else 0
        expected_of[v] = e
        if e:
            expect.add(v)
    if len(hits) == len(expect) and set(hits) == expect:
        rep.passed("fan")
        return
    count = {}
    for v in hits:
        count[v] = count.get(v, 0) + 1
    for v in sorted(used):
        k = count.get(v, 0)
        if v not in out_edge:
            if k != 1:
                rep.fail("fan", "the triangles around interior vertex %d turn "
                         "%d times around it (must be exactly once: they "
                         "overlap, or form more than one fan)" % (v + base, k))
        elif v in expected_of and k != expected_of[v]:
            rep.fail("fan", "the triangles around boundary vertex %d overlap: "
                     "they turn through 360 degrees or more, or form more than "
                     "one fan" % (v + base))


def _check_convex_boundary(rep, loops, origin, X, Y, base):
    """One loop, no reflex vertex, no reversal, turning exactly once."""
    if len(loops) != 1:
        rep.fail("convex", "the boundary has %d loops; a convex domain has "
                 "exactly one (holes or separate pieces?)" % len(loops))
        return
    vs = [origin(s) for s in loops[0]]
    m = len(vs)
    d = [(X[vs[(i + 1) % m]] - X[vs[i]], Y[vs[(i + 1) % m]] - Y[vs[i]])
         for i in range(m)]
    wraps, bad = 0, False
    for i in range(m):
        (ux, uy), (wx, wy) = d[i - 1], d[i]      # edges into / out of vs[i]
        cr = ux * wy - uy * wx
        if cr < 0:
            rep.fail("convex", "boundary vertex %d is reflex: the boundary "
                     "turns clockwise there, so the domain is not convex"
                     % (vs[i] + base))
            bad = True
        elif cr == 0 and ux * wx + uy * wy < 0:
            rep.fail("convex", "the boundary doubles back at vertex %d"
                     % (vs[i] + base))
            bad = True
        if angle_less(wx, wy, ux, uy):
            wraps += 1
    if not bad and wraps != 1:
        rep.fail("convex", "the boundary turns %d times around the domain; a "
                 "convex boundary turns exactly once" % wraps)
    rep.passed("convex", "%d boundary vertices" % m)


def _check_boundary_simple(rep, loops, origin, dest, X, Y, base):
    """General domains: boundary loops simple, disjoint and well nested."""
    segs = []                    # (u, v, loop index)
    for li, loop in enumerate(loops):
        for s in loop:
            segs.append((origin(s), dest(s), li))
    m = len(segs)
    if m == 0:
        rep.passed("boundary-simple")
        rep.passed("nesting")
        return
    vx = [X[u] for u, _, _ in segs]
    vy = [Y[u] for u, _, _ in segs]
    x0, x1, y0, y1 = min(vx), max(vx), min(vy), max(vy)
    # Cells about the size of a typical edge.  (Splitting the bounding box
    # sqrt(m) ways put every edge of a thin diagonal boundary into the same
    # few cells: m^1.5 pair tests, minutes on a near-collinear cloud.)
    # Any cell size finds every crossing: each edge is filed in every cell
    # it passes through, exactly.
    ext = sorted(max(abs(X[v] - X[u]), abs(Y[v] - Y[u])) for u, v, _ in segs)
    hx = hy = max(ext[m // 2], max(x1 - x0, y1 - y0) // (4 * m), 1)
    cells, rows = {}, {}
    for i, (u, v, _) in enumerate(segs):
        ax, ay, bx, by = X[u], Y[u], X[v], Y[v]
        if ay > by:
            ax, ay, bx, by = bx, by, ax, ay
        r0, r1 = (ay - y0) // hy, (by - y0) // hy
        for r in range(r0, r1 + 1):
            rows.setdefault(r, []).append(i)
            if ay == by:
                xa, xb = ax, bx
                ca, cb = (xa - x0) // hx, (xb - x0) // hx
            else:
                # x along the segment at the row's y limits (clamped), floored
                # exactly: x(y) = ax + (y - ay)(bx - ax)/(by - ay)
                den = by - ay
                ya_, yb_ = max(ay, y0 + r * hy), min(by, y0 + (r + 1) * hy)
                na = ax * den + (ya_ - ay) * (bx - ax)
                nb_ = ax * den + (yb_ - ay) * (bx - ax)
                ca = (na - x0 * den) // (hx * den)
                cb = (nb_ - x0 * den) // (hx * den)
            if ca > cb:
                ca, cb = cb, ca
            for c in range(ca, cb + 1):
                cells.setdefault((c, r), []).append(i)
    tested = set()
    found = 0
    for lst in cells.values():
        for a in range(len(lst)):
            for b in range(a + 1, len(lst)):
                i, j = lst[a], lst[b]
                if (i, j) in tested:
                    continue
                tested.add((i, j))
                if _segments_meet(segs[i], segs[j], X, Y):
                    found += 1
                    (p, q, _), (r_, s_, _) = segs[i], segs[j]
                    rep.fail("boundary-simple", "boundary edges %d-%d and "
                             "%d-%d intersect: the boundary touches or crosses "
                             "itself (overlapping triangles?)"
                             % (p + base, q + base, r_ + base, s_ + base))
    rep.passed("boundary-simple")
    if found:
        rep.skip("nesting", "boundary is not simple")
        return
    # nesting: wind(B) just left of the middle m of each loop's first edge
    # e, in doubled coordinates.  The half-open ray rule counts as if from
    # m + (eps, delta), delta << eps, and skips e itself (orient 0, or
    # horizontal): that point is left of e iff e points down, or right.
    for li, loop in enumerate(loops):
        q, r = origin(loop[0]), dest(loop[0])
        qx, qy = X[q] + X[r], Y[q] + Y[r]
        w = 0
        for i in rows.get((qy - 2 * y0) // (2 * hy), ()):
            u, v, lj = segs[i]
            ax, ay, bx, by = 2 * X[u], 2 * Y[u], 2 * X[v], 2 * Y[v]
            if ay <= qy < by and orient(ax, ay, bx, by, qx, qy) > 0:
                w += 1
            elif by <= qy < ay and orient(ax, ay, bx, by, qx, qy) < 0:
                w -= 1
        ex, ey = X[r] - X[q], Y[r] - Y[q]
        left = w + (0 if ey < 0 or (ey == 0 and ex > 0) else 1)
        if left != 1:
            rep.fail("nesting", "boundary loop through vertex %d (%d edges) is "
                     "wrongly nested: the region beside it would be covered "
                     "%d times" % (q + base, len(loop), left))
    rep.passed("nesting", "%d loop%s" % (len(loops),
                                          "" if len(loops) == 1 else "s"))


def _segments_meet(s1, s2, X, Y):
    """Exact: do two boundary segments share a point they should not?
    Segments that share an endpoint index are consecutive on a loop; they
    may only meet at that endpoint."""
    a, b, _ = s1
    c, d, _ = s2
    if a == d:                       # make the shared vertex b == c
        a, b, c, d = c, d, a, b
    if b == c:
        if a == d:                   # two-edge loop: cannot happen
            return True
        o = orient(X[a], Y[a], X[b], Y[b], X[d], Y[d])
        return o == 0 and ((X[b] - X[a]) * (X[d] - X[b])
                           + (Y[b] - Y[a]) * (Y[d] - Y[b])) < 0
    if a == c or b == d:             # a pinch: both leave (or enter) one
        if b == d:                   # vertex; they meet only there unless
            a, b, c, d = b, a, d, c  # they leave it in the same direction
        return (orient(X[a], Y[a], X[b], Y[b], X[d], Y[d]) == 0 and
                (X[b] - X[a]) * (X[d] - X[a]) + (Y[b] - Y[a]) * (Y[d] - Y[a])
                > 0)
    ax, ay, bx, by = X[a], Y[a], X[b], Y[b]
    cx, cy, dx, dy = X[c], Y[c], X[d], Y[d]
    o1 = orient(ax, ay, bx, by, cx, cy)
    o2 = orient(ax, ay, bx, by, dx, dy)
    o3 = orient(cx, cy, dx, dy, ax, ay)
    o4 = orient(cx, cy, dx, dy, bx, by)
    if o1 == o2 == 0:                # collinear: overlap of projections
        if ax == bx:
            return max(min(ay, by), min(cy, dy)) <= min(max(ay, by),
                                                        max(cy, dy))
        return max(min(ax, bx), min(cx, dx)) <= min(max(ax, bx), max(cx, dx))
    return ((o1 <= 0 <= o2 or o2 <= 0 <= o1) and
            (o3 <= 0 <= o4 or o4 <= 0 <= o3))


def _delaunay(pairs, twin, CX, CY):
    """Slots s whose apex across the edge is strictly inside the
    circumcircle of s's triangle (exact incircle > 0), and the number of
    exactly cocircular pairs."""
    bad, cocirc = [], 0
    for s in pairs:
        t = s - s % 3
        w = twin[s]
        dx, dy = CX[w], CY[w]
        adx, ady = CX[t] - dx, CY[t] - dy
        bdx, bdy = CX[t + 1] - dx, CY[t + 1] - dy
        cdx, cdy = CX[t + 2] - dx, CY[t + 2] - dy
        det = ((adx * adx + ady * ady) * (bdx * cdy - cdx * bdy)
               + (bdx * bdx + bdy * bdy) * (cdx * ady - adx * cdy)
               + (cdx * cdx + cdy * cdy) * (adx * bdy - bdx * ady))
        if det > 0:
            bad.append(s)
        elif det == 0:
            cocirc += 1
    return bad, cocirc


def _check_vertices(rep, node, ele, used, convex_mode, pts, base):
    """Unused and duplicated vertices; with --points, the input is present.
    Returns a dict position -> vertex (a used one where there are copies)."""
    n, xs, ys = node.n, node.xs, node.ys
    for c in ele.extra:                          # second-order nodes
        used = used.union(c)
    where = dict(zip(zip(xs, ys), range(n)))     # last vertex at a position
    if len(where) != n:
        first = {}
        for v, p in enumerate(zip(xs, ys)):
            if p in first:
                w = first[p]
                if v in used and w in used:
                    rep.fail("duplicate-vertex", "vertices %d and %d are both "
                             "used and have the same coordinates (%.17g, %.17g)"
                             % (w + base, v + base, xs[v], ys[v]))
                else:
                    rep.warn("duplicate-vertex", "vertex %d duplicates vertex "
                             "%d (%.17g, %.17g)" % (v + base, w + base, xs[v],
                                                    ys[v]))
                if v in used and w not in used:
                    first[p] = v
            else:
                first[p] = v
        where = first
    rep.passed("duplicate-vertex")
    unused = n - len(used)
    if unused:
        dup_unused = 0
        for v in range(n):
            if v in used:
                continue
            p = (xs[v], ys[v])
            owner = where.get(p)
            if owner is not None and owner != v:
                dup_unused += 1          # a duplicate: already warned above
            elif convex_mode:
                rep.fail("unused-vertex", "vertex %d (%.17g, %.17g) is used "
                         "by no triangle" % (v + base, xs[v], ys[v]))
            else:
                rep.warn("unused-vertex", "vertex %d (%.17g, %.17g) is used by "
                         "no triangle" % (v + base, xs[v], ys[v]))
        rep.stats["unused_vertices"] = unused
    rep.passed("unused-vertex")
    if pts is None:
        return where
    seen, dups = {}, 0
    pbase = pts.base
    for i, p in enumerate(zip(pts.xs, pts.ys)):
        if p in seen:
            dups += 1
            if dups <= MAX_LISTED:
                rep.notes.append("input point %d duplicates input point %d"
                                 % (i + pbase, seen[p] + pbase))
            continue
        seen[p] = i
        v = where.get(p)
        if v is None:
            rep.fail("points-missing", "input point %d (%.17g, %.17g) is not "
                     "a vertex of the mesh" % (i + pbase, p[0], p[1]))
        elif v not in used:
            rep.fail("points-missing", "input point %d is mesh vertex %d, but "
                     "no triangle uses it" % (i + pbase, v + base))
    rep.stats["input_points"] = pts.n
    rep.stats["duplicate_input_points"] = dups
    rep.passed("points-missing")
    return where


def _check_neigh(rep, nb, twin, T, base):
    """.neigh entry 3t+i must be the triangle across the edge opposite
    corner i, or -1 on the boundary."""
    if nb.t != T:
        rep.fail("neigh", "%s lists %d triangles, the mesh has %d"
                 % (nb.path, nb.t, T))
        return
    expect = [w // 3 + base if w >= 0 else -1 for w in twin]
    if nb.flat == expect:
        rep.passed("neigh")
        return
    for s, (got, want) in enumerate(zip(nb.flat, expect)):
        if got != want:
            g = "-1 (none)" if got == -1 else str(got)
            w = "-1 (none)" if want == -1 else str(want)
            rep.fail("neigh", "%s: triangle %d, neighbour %d (opposite corner "
                     "%d) is %s, expected %s" % (nb.path, s // 3 + base,
                                                 s % 3 + 1, s % 3 + 1, g, w))


def _check_edge(rep, ed, ukeys, twin, n, N, base, want_markers):
    """.edge must list every mesh edge exactly once and nothing else."""
    mesh = set(ukeys)
    boundary = set(compress(ukeys, map((-1).__eq__, twin)))
    v1, v2, m = ed.v1, ed.v2, ed.m
    if m and (min(min(v1), min(v2)) < 0 or max(max(v1), max(v2)) >= n):
        for e, (u, v) in enumerate(zip(v1, v2)):
            for w in (u, v):
                if not 0 <= w < n:
                    rep.fail("edge", "%s: edge %d refers to vertex %d, but the "
                             "vertices are numbered %d..%d"
                             % (ed.path, e + base, w + base, base,
                                n - 1 + base))
        return
    fkeys = list(map(min, [u * N + v for u, v in zip(v1, v2)],
                     [v * N + u for u, v in zip(v1, v2)]))

    def name(e):
        return "edge %d (%d-%d)" % (e + base, v1[e] + base, v2[e] + base)
    listed = dict(zip(reversed(fkeys), range(m - 1, -1, -1)))  # first wins
    if len(listed) != m:
        for e, k in enumerate(fkeys):
            if listed[k] != e:
                rep.fail("edge", "%s: %s repeats edge %d"
                         % (ed.path, name(e), listed[k] + base))
    extra = set(listed).difference(mesh)
    for k in sorted(extra, key=listed.get):
        rep.fail("edge", "%s: %s is not an edge of the mesh"
                 % (ed.path, name(listed[k])))
    missing = sorted(mesh.difference(listed))
    for k in missing:
        u, v = divmod(k, N)
        rep.fail("edge", "%s: mesh edge %d-%d is missing"
                 % (ed.path, u + base, v + base))
    rep.passed("edge")
    if not want_markers:
        return
    if ed.markers is None:
        rep.fail("edge-markers", "%s has no markers, but --edge-markers was "
                 "given" % ed.path)
        return
    want = list(map(boundary.__contains__, fkeys))        # True: boundary
    have = list(map(bool, ed.markers))
    if want != have:
        for e, (k, w, mk) in enumerate(zip(fkeys, want, ed.markers)):
            if k not in mesh or w == bool(mk):
                continue
            if w:
                rep.fail("edge-markers", "%s: boundary %s has marker 0"
                         % (ed.path, name(e)))
            else:
                rep.fail("edge-markers", "%s: interior %s has marker %d, "
                         "expected 0" % (ed.path, name(e), mk))
    rep.passed("edge-markers")


def _quality(rep, node, ele, dets, scale, opt, X, Y, tri, exempt=None):
    """Reported figures (floating point) and the --min-angle / --max-area
    thresholds (exact)."""
    T = ele.t
    if T == 0:
        return
    A, B, C = ele.A, ele.B, ele.C
    # Floats scaled by a power of two so that every |coordinate| < 1: exact
    # (unless the coordinates span more than ~2^1000, when the filter below
    # is not trusted at all), and no product can overflow.
    big = max(max(map(abs, node.xs), default=0.0),
              max(map(abs, node.ys), default=0.0))
    k = -math.frexp(big)[1] if big else 0
    xs = list(map(math.ldexp, node.xs, repeat(k)))
    ys = list(map(math.ldexp, node.ys, repeat(k)))
    tiny = math.ldexp(1.0, -899)
    small = min(min(map(abs, filter(None, xs)), default=1.0),
                min(map(abs, filter(None, ys)), default=1.0))
    trusted = small >= math.ldexp(1.0, -1000)
    # cot of a corner's angle = dot / cross; the smallest angle of a triangle
    # has the largest cot, the largest angle the smallest.  Where the cross
    # product is below 2^-899 (or under no float: untrusted) every corner's
    # |u||v| >= cross may have lost bits to underflow: those triangles are
    # "unsure", their figures come from exact arithmetic and --min-angle
    # decides them exactly.
    cmax, unsure = [], []
    app = cmax.append
    lo_cot, lo_t = math.inf, 0
    for t, a, b, c in zip(range(T), A, B, C):
        # every edge vector straight from the coordinates, so each is within
        # one rounding of the true one (min_angle_check relies on this)
        ax, ay, bx, by, cx, cy = xs[a], ys[a], xs[b], ys[b], xs[c], ys[c]
        ux, uy = bx - ax, by - ay
        vx, vy = cx - ax, cy - ay
        wx, wy = cx - bx, cy - by
        cr = ux * vy - uy * vx
        da = ux * vx + uy * vy
        db = -(ux * wx + uy * wy)
        dc = vx * wx + vy * wy
        if cr > tiny:
            hi = max(da, db, dc) / cr
            lo = min(da, db, dc) / cr
        else:
            unsure.append(t)
            hi, lo = math.inf, -math.inf
        app(hi)
        if lo < lo_cot:
            lo_cot, lo_t = lo, t
    if not trusted:
        unsure = list(range(T))
    for t in unsure:                        # exact figures, rounded at the end
        a, b, c = A[t], B[t], C[t]
        ax, ay, bx, by, cx, cy = X[a], Y[a], X[b], Y[b], X[c], Y[c]
        cr = dets[t]
        if cr <= 0:
            cmax[t], lo = math.inf, -math.inf
        else:
            ds = [(bx - ax) * (cx - ax) + (by - ay) * (cy - ay),
                  (ax - bx) * (cx - bx) + (ay - by) * (cy - by),
                  (ax - cx) * (bx - cx) + (ay - cy) * (by - cy)]
            cmax[t], lo = to_float(max(ds), cr), to_float(min(ds), cr)
        if lo < lo_cot:
            lo_cot, lo_t = lo, t
    hi_cot = max(cmax)
    hi_t = cmax.index(hi_cot)
    min_angle = math.degrees(math.atan2(1.0, hi_cot)) if hi_cot < math.inf \
        else 0.0
    max_angle = math.degrees(math.atan2(1.0, lo_cot)) if lo_cot > -math.inf \
        else 180.0
    rep.stats.update(
        min_angle=min_angle, min_angle_triangle=hi_t + node.base,
        max_angle=max_angle, max_angle_triangle=lo_t + node.base,
        max_radius_edge=(1.0 / (2.0 * math.sin(math.radians(min_angle)))
                         if min_angle > 0 else math.inf),
        min_area=to_float(min(dets), 2 << (2 * scale)),
        max_area=to_float(max(dets), 2 << (2 * scale)))

    if opt.max_area is not None:
        # area = det / (2 * 4**scale) <= p/q  <=>  det*q <= 2*p*4**scale
        p, q = opt.max_area.numerator, opt.max_area.denominator
        limit = (2 * p) << (2 * scale)
        if max(dets) * q > limit:
            for t, d in enumerate(dets):
                if d * q > limit:
                    rep.fail("max-area", "%s has area %.17g > %s"
                             % (tri(t), to_float(d, 2 << (2 * scale)),
                                _fmt_frac(opt.max_area)))
        rep.passed("max-area")

    if opt.min_angle is not None:
        min_angle_check(rep, opt.min_angle, cmax, set(unsure), A, B, C, X, Y,
                        tri, exempt)


def _fmt_frac(f):
    """A threshold as the user wrote it (Fraction(str) keeps no text, and
    float() would round 0.4999999999999999999 to 0.5)."""
    return getattr(f, "text", None) or str(f)


def min_angle_check(rep, deg, cmax, unsure, A, B, C, X, Y, tri, exempt=None):
    """Every triangle's smallest angle >= deg, decided exactly.

    Certified float filter: the float cot of a triangle's smallest angle,
    cmax[t], comes from float edge vectors (each component within one
    rounding of the exact difference, so each direction is off by < 2 ulps),
    a dot and a cross product (each within a few ulps of |u||v|) and one
    division; the corner angles it denotes are within about 1e-14 radians of
    the true ones, whatever the triangle's shape (_quality sends the
    triangles where underflow could spoil this to `unsure`, which are always
    decided exactly).  Triangles whose float
    angle is more than 1e-7 degrees away from the threshold are decided by
    it; the rest are decided exactly: smallest angle opposite the shortest
    edge (exact squared lengths), then angle_at_least().  A triangle that
    fails is forgiven when exempt(t) says a small input angle forces it."""
    T = len(cmax)
    forgiven = 0
    if deg <= 0:
        rep.passed("min-angle")
        return
    if deg >= 90:
        for t in range(T):
            if exempt is not None and exempt(t):
                continue
            rep.fail("min-angle", "%s: smallest angle < %s degrees (every "
                     "triangle has an angle below 90)" % (tri(t), deg))
        return
    m = 1e-7
    pass_cot = 1.0 / math.tan(math.radians(float(deg) + m))
    fail_cot = 1.0 / math.tan(math.radians(float(deg) - m)) \
        if float(deg) > m else math.inf
    cache = {}
    for t in compress(range(T), map(operator.lt, repeat(pass_cot), cmax)):
        c = cmax[t]
        if c > fail_cot and t not in unsure:
            ok = False
        else:
            a, b, cc = A[t], B[t], C[t]
            ax, ay, bx, by, cx, cy = X[a], Y[a], X[b], Y[b], X[cc], Y[cc]
            la = (bx - cx) ** 2 + (by - cy) ** 2       # opposite a
            lb = (cx - ax) ** 2 + (cy - ay) ** 2
            lc = (ax - bx) ** 2 + (ay - by) ** 2
            if la <= lb and la <= lc:                  # angle at a
                dot = (bx - ax) * (cx - ax) + (by - ay) * (cy - ay)
                ok = angle_at_least(dot, lb, lc, deg, cache)
            elif lb <= lc:                             # angle at b
                dot = (ax - bx) * (cx - bx) + (ay - by) * (cy - by)
                ok = angle_at_least(dot, la, lc, deg, cache)
            else:                                      # angle at c
                dot = (ax - cx) * (bx - cx) + (ay - cy) * (by - cy)
                ok = angle_at_least(dot, la, lb, deg, cache)
        if not ok:
            if exempt is not None and exempt(t):
                forgiven += 1
                continue
            ang = math.degrees(math.atan2(1.0, c)) if c < math.inf else 0.0
            rep.fail("min-angle", "%s has smallest angle %.6g degrees < %s"
                     % (tri(t), ang, _fmt_frac(deg)))
    if exempt is not None:
        rep.stats["min_angle_exempted"] = forgiven
    rep.passed("min-angle", "%d triangle%s exempted at small input angles"
               % (forgiven, "" if forgiven == 1 else "s") if forgiven
               else None)


# ----------------------------------------------------------------------------
# PSLG checks (--poly)
# ----------------------------------------------------------------------------

# A vertex counts as lying on an input segment ab when its distance from the
# line is at most 1e-12 |ab| + 4 ulp, ulp the unit in the last place of a's
# and b's largest coordinate: a point rounded onto a segment is off its line
# by a few ulp, which is more than 1e-12 of the segment's length once the
# segment is some 10^4 times shorter than its coordinates.  Decided
# exactly (_in_band) with dist = |orient(a, b, p)| / |ab|.
TOL_INV = 10 ** 12
BAND_ULPS = 4


def _band_ulps2(*coords):
    """(BAND_ULPS ulp * TOL_INV)^2 in the exact integer units, for a segment
    whose ends have these coordinates (an ulp of an integer of b bits that
    came from a double is 2^(b - 53), and at least 1)."""
    bits = max(abs(c) for c in coords).bit_length()
    ulp = 1 << max(0, bits - 53)
    return (BAND_ULPS * ulp * TOL_INV) ** 2


def _in_band(o, L2, ub2):
    """Is |o| / sqrt(L2) <= 1e-12 sqrt(L2) + 4 ulp, that is |o| 10^12 - L2 <=
    4 ulp 10^12 sqrt(L2) (ub2 from _band_ulps2), exactly?"""
    d = abs(o) * TOL_INV - L2
    return d <= 0 or d * d <= ub2 * L2


class _Pslg:
    """The checks of a mesh against its input PSLG (see the module's top).

    `m` carries the mesh in exact integers and its half-edge structure from
    check_mesh; `adjacent` says whether that structure is trustworthy
    (manifold, counter-clockwise, no pinched vertex), which the walks along
    segments and the floods need."""

    def __init__(self, rep, poly, opt, m, adjacent):
        self.rep, self.P, self.opt, self.m = rep, poly, opt, m
        self.adjacent = adjacent
        self.base = m.base
        self._bbox = None
        self._out = None
        # per checked segment (internal index k): input record, mesh
        # endpoints, exact endpoint coordinates
        self.segs = []
        self.seg_slots = set()          # half-edges lying on input segments
        self.segvert = []               # k -> {mesh vertex: position}
        self.vsegs = {}                 # mesh vertex -> [k, ...]
        self.pairs = []                 # small input angles
        self._cos_cache = {}

    # -- helpers -------------------------------------------------------------

    def seg_name(self, k):
        r = self.segs[k][0]
        P = self.P
        return "segment %d (%d-%d)" % (P.seg_id[r], P.sa[r] + P.base,
                                       P.sb[r] + P.base)

    def pt(self, v):
        return "vertex %d (%.17g, %.17g)" % (v + self.base, self.m.xs[v],
                                             self.m.ys[v])

    def out_slot(self, v):
        """A half-edge leaving v, or None (v used by no triangle)."""
        if self._out is None:
            m, T = self.m, self.m.T
            out = dict(zip(m.A, range(2, 3 * T, 3)))    # A->B is slot 3t+2
            out.update(zip(m.B, range(0, 3 * T, 3)))    # B->C
            out.update(zip(m.C, range(1, 3 * T, 3)))    # C->A
            self._out = out
        return self._out.get(v)

    def around(self, v):
        """(neighbour, half-edge of that edge) for every edge at v, by
        turning around v through the twins (each fan at a pinch)."""
        corner, twin = self.m.corner, self.m.twin
        if v in self.m.pinch_out:
            res = []
            for s in self.m.pinch_out[v]:      # from each fan's first edge
                while True:
                    t = s - s % 3
                    res.append((corner[t + (s % 3 + 2) % 3], s))
                    p = t + (s % 3 + 2) % 3
                    if twin[p] < 0:
                        res.append((corner[t + (p % 3 + 1) % 3], p))
                        break
                    s = twin[p]
            return res
        s0 = self.out_slot(v)
        if s0 is None:
            return []
        res, s = [], s0
        while True:
            t = s - s % 3
            res.append((corner[t + (s % 3 + 2) % 3], s))
            p = t + (s % 3 + 2) % 3            # the half-edge ending at v
            w = twin[p]
            if w < 0:
                res.append((corner[t + (p % 3 + 1) % 3], p))
                break
            s = w
            if s == s0:
                return res
        s = s0                                 # boundary: the other way
        while True:
            w = twin[s]
            if w < 0:
                return res
            t = w - w % 3
            s = t + (w % 3 + 1) % 3
            res.append((corner[t + (s % 3 + 2) % 3], s))

    def bbox(self):
        if self._bbox is None:
            m = self.m
            self._bbox = (list(map(min, m.XA, m.XB, m.XC)),
                          list(map(max, m.XA, m.XB, m.XC)),
                          list(map(min, m.YA, m.YB, m.YC)),
                          list(map(max, m.YA, m.YB, m.YC)))
        return self._bbox

    def locate(self, pts):
        """For each exact point (x, y): the triangles whose closure holds it,
        as (t, z), z = how many of t's edge lines pass through it (0: inside,
        1: on an edge, 2: at a corner)."""
        m = self.m
        out = [[] for _ in pts]
        if not pts or not m.T:
            return out
        minx, maxx, miny, maxy = self.bbox()
        X, Y, A, B, C = m.X, m.Y, m.A, m.B, m.C

        def test(t, px, py):
            a, b, c = A[t], B[t], C[t]
            o = (orient(X[a], Y[a], X[b], Y[b], px, py),
                 orient(X[b], Y[b], X[c], Y[c], px, py),
                 orient(X[c], Y[c], X[a], Y[a], px, py))
            if min(o) >= 0:
                return o.count(0)
            return None

        if len(pts) <= 32:                 # a few C-level passes per point
            for i, (px, py) in enumerate(pts):
                cand = compress(range(m.T), map(operator.and_,
                                                map(operator.le, minx,
                                                    repeat(px)),
                                                map(operator.ge, maxx,
                                                    repeat(px))))
                for t in cand:
                    if miny[t] <= py <= maxy[t]:
                        z = test(t, px, py)
                        if z is not None:
                            out[i].append((t, z))
            return out
        order = sorted(range(len(pts)), key=lambda i: pts[i][0])
        sx = [pts[i][0] for i in order]
        for t in range(m.T):              # many points: one pass, bisected
            lo = bisect_left(sx, minx[t])
            hi = bisect_right(sx, maxx[t])
            for j in range(lo, hi):
                i = order[j]
                px, py = pts[i]
                if miny[t] <= py <= maxy[t]:
                    z = test(t, px, py)
                    if z is not None:
                        out[i].append((t, z))
        return out

    def meets(self, p, q):
        """The first triangle whose closure meets the open segment pq, or
        None.  Exact: the triangle lies on one side of pq's line (touching
        it only outside the open segment), or pq lies on the outer side of
        one of the triangle's edge lines."""
        m = self.m
        minx, maxx, miny, maxy = self.bbox()
        (px, py), (qx, qy) = p, q
        x0, x1, y0, y1 = min(px, qx), max(px, qx), min(py, qy), max(py, qy)
        X, Y, A, B, C = m.X, m.Y, m.A, m.B, m.C
        dx, dy = qx - px, qy - py
        L2 = dx * dx + dy * dy
        cand = compress(range(m.T), map(operator.and_,
                                        map(operator.le, minx, repeat(x1)),
                                        map(operator.ge, maxx, repeat(x0))))
        for t in cand:
            if miny[t] > y1 or maxy[t] < y0:
                continue
            cs = [(X[v], Y[v]) for v in (A[t], B[t], C[t])]
            o = [orient(px, py, qx, qy, x, y) for x, y in cs]
            if min(o) > 0 or max(o) < 0:
                continue
            if min(o) >= 0 or max(o) <= 0:
                # the triangle touches the line in a corner or an edge
                ts = [dx * (x - px) + dy * (y - py)
                      for (x, y), oo in zip(cs, o) if oo == 0]
                if max(ts) > 0 and min(ts) < L2:
                    return t
                continue
            for i in range(3):
                (ux, uy), (vx, vy) = cs[i], cs[(i + 1) % 3]
                if orient(ux, uy, vx, vy, px, py) <= 0 and \
                        orient(ux, uy, vx, vy, qx, qy) <= 0:
                    break
            else:
                return t
        return None

    # -- the checks ----------------------------------------------------------

    def run(self):
        opt, rep = self.opt, self.rep
        self.scale_pts()
        self.check_vertices()
        self.collect_segments()
        if not self.adjacent:
            why = "orientation, edges or boundary failed"
            for k in ("segments", "constrained-delaunay", "holes",
                      "attributes", "regions", "region-areas"):
                rep.skip(k, why)
            self.find_small_angles()
            return
        self.check_segments()
        if opt.delaunay:
            self.check_constrained_delaunay()
        else:
            rep.skip("constrained-delaunay", "--no-delaunay")
        if opt.ignore_holes:
            rep.skip("holes", "--ignore-holes")
        else:
            self.check_holes()
        if opt.attributes or opt.region_areas:
            self.check_regions()
        self.find_small_angles()

    def scale_pts(self):
        P, s = self.P, self.m.scale
        self.PX, self.PY = to_ints(P.xs, s), to_ints(P.ys, s)
        self.HX, self.HY = to_ints(P.hole_xs, s), to_ints(P.hole_ys, s)
        self.RX = to_ints([r[0] for r in P.regions], s)
        self.RY = to_ints([r[1] for r in P.regions], s)

    def check_vertices(self):
        """Every input vertex is a mesh vertex with the same coordinates; one
        that no triangle uses must lie outside every triangle."""
        P, m, rep = self.P, self.m, self.rep
        first, dups = {}, 0
        self.vmap = [None] * P.n
        self.input_mesh = set()
        lonely = []
        for i, p in enumerate(zip(P.xs, P.ys)):
            if p in first:
                dups += 1
                if dups <= MAX_LISTED:
                    rep.notes.append("input vertex %d duplicates input vertex "
                                     "%d" % (i + P.base, first[p] + P.base))
                self.vmap[i] = self.vmap[first[p]]
                continue
            first[p] = i
            v = m.where.get(p)
            if v is None:
                rep.fail("vertices", "input vertex %d (%.17g, %.17g) is not a "
                         "mesh vertex" % (i + P.base, p[0], p[1]))
                continue
            self.vmap[i] = v
            self.input_mesh.add(v)
            if v not in m.used:
                lonely.append((i, v))
        if lonely and self.adjacent:
            hits = self.locate([(m.X[v], m.Y[v]) for _, v in lonely])
            for (i, v), h in zip(lonely, hits):
                if h:
                    rep.fail("vertices", "input vertex %d is mesh %s, which "
                             "no triangle uses, but it lies in %s"
                             % (i + P.base, self.pt(v), m.tri(h[0][0])))
        rep.stats["input_vertices"] = P.n
        rep.stats["duplicate_input_vertices"] = dups
        rep.stats["unused_input_vertices"] = len(lonely)
        rep.passed("vertices")

    def collect_segments(self):
        """Drop zero-length and repeated input segments (with a note)."""
        P, rep = self.P, self.rep
        seen, zero, dup = {}, 0, 0
        for r in range(len(P.sa)):
            i, j = P.sa[r], P.sb[r]
            p, q = (P.xs[i], P.ys[i]), (P.xs[j], P.ys[j])
            name = "input segment %d (%d-%d)" % (P.seg_id[r], i + P.base,
                                                  j + P.base)
            if p == q:
                zero += 1
                if zero <= MAX_LISTED:
                    rep.notes.append("%s has length zero: ignored" % name)
                continue
            key = (min(p, q), max(p, q))
            if key in seen:
                dup += 1
                if dup <= MAX_LISTED:
                    rep.notes.append("%s repeats input segment %d: ignored"
                                     % (name, P.seg_id[seen[key]]))
                continue
            seen[key] = r
            ax, ay, bx, by = self.PX[i], self.PY[i], self.PX[j], self.PY[j]
            k = len(self.segs)
            u, v = self.vmap[i], self.vmap[j]
            self.segs.append((r, u, v, ax, ay, bx - ax, by - ay,
                              (bx - ax) ** 2 + (by - ay) ** 2,
                              _band_ulps2(ax, ay, bx, by)))
            sv = {}
            if u is not None:
                sv[u] = 0
            if v is not None:
                sv[v] = self.segs[k][7]
            self.segvert.append(sv)
        rep.stats.update(input_segments=len(P.sa), segments=len(self.segs),
                         zero_length_segments=zero, duplicate_segments=dup)

    def check_segments(self):
        """Each segment is a chain of mesh edges through vertices on it (up
        to rounding), except where it runs outside the mesh."""
        rep, m = self.rep, self.m
        X, Y, twin = m.X, m.Y, m.twin
        rounded, worst, outside = 0, 0.0, 0
        for k, (r, u, v, ax, ay, dx, dy, L2, ub2) in enumerate(self.segs):
            if u is None or v is None:
                rep.fail("segments", "%s: an endpoint is not a mesh vertex "
                         "(see the vertices check)" % self.seg_name(k))
                continue
            sv = self.segvert[k]
            cur = u
            while True:
                path, far = self._walk(cur, v, sv, ax, ay, dx, dy, L2, ub2)
                for w, s in path:
                    self.seg_slots.add(s)
                    if twin[s] >= 0:
                        self.seg_slots.add(twin[s])
                if far == v:
                    break
                # The chain stops at `far`.  If the segment runs on into a
                # triangle there, the mesh lacks it.  Otherwise it leaves the
                # mesh: the open part up to the next vertex on it must miss
                # every closed triangle (a hole, or outside the domain).
                t = self._enters(far, v)
                if t is not None:
                    rep.fail("segments", "%s is not a union of mesh edges: "
                             "after %s it runs into the interior of %s"
                             % (self.seg_name(k), self.pt(far), m.tri(t)))
                    break
                nxt = self._next_on(k, sv[far])
                t = self.meets((X[far], Y[far]), (X[nxt], Y[nxt]))
                if t is not None:
                    rep.fail("segments", "%s is not a union of mesh edges: "
                             "between %s and %s it meets %s"
                             % (self.seg_name(k), self.pt(far), self.pt(nxt),
                                m.tri(t)))
                    break
                outside += 1
                if outside <= MAX_LISTED:
                    rep.notes.append("%s runs outside the mesh (in a hole or "
                                     "beyond the domain) between %s and %s"
                                     % (self.seg_name(k), self.pt(far),
                                        self.pt(nxt)))
                cur = nxt
            for w in sv:
                if w != u and w != v:
                    o = dx * (Y[w] - ay) - dy * (X[w] - ax)
                    if o:
                        rounded += 1
                        worst = max(worst, abs(to_float(o, L2)))
        rep.stats.update(segment_edges=len(self.seg_slots) - sum(
            1 for s in self.seg_slots if twin[s] >= 0) // 2,
            segment_vertices_rounded=rounded, segment_parts_outside=outside)
        if rounded:
            rep.notes.append("%d vert%s on input segments lie%s off the "
                             "segment's line by rounding (relative distance "
                             "at most %.3g, accepted up to 1e-12 plus 4 ulp)"
                             % (rounded, "ex" if rounded == 1 else "ices",
                                "s" if rounded == 1 else "", worst))
        rep.passed("segments", "%d segments" % len(self.segs))

    def _walk(self, start, end, sv, ax, ay, dx, dy, L2, ub2):
        """Walk from `start` towards `end` along mesh edges, always to the
        nearest neighbour ahead that lies on the segment (exactly or within
        the rounding band): consecutive vertices on the segment must be
        joined by edges.  Returns (the edges (vertex, half-edge) walked, the
        last vertex reached) and records positions along the segment in sv."""
        X, Y = self.m.X, self.m.Y
        c = start
        pc = dx * (X[c] - ax) + dy * (Y[c] - ay)
        sv[c] = pc
        path = []
        while c != end:
            best = None
            for w, s in self.around(c):
                if w == end:
                    pr = L2
                else:
                    wx, wy = X[w] - ax, Y[w] - ay
                    pr = dx * wx + dy * wy
                    if pr <= pc or pr >= L2:
                        continue
                    o = dx * wy - dy * wx
                    if o and not self._on(w, o, L2, ub2):
                        continue
                if best is None or pr < best[0]:
                    best = (pr, w, s)
            if best is None:
                break
            pc, c, s = best
            path.append((c, s))
            sv[c] = pc
        return path, c

    def _on(self, w, o, L2, ub2):
        """Does mesh vertex w, orient o from the segment, lie on it?  A
        Steiner point within the band; an input vertex only within its ulp
        term (rounding may leave an input vertex beside a segment that runs
        through it; one 1e-12 of the length away is another vertex)."""
        if w in self.input_mesh:
            return (abs(o) * TOL_INV) ** 2 <= ub2 * L2
        return _in_band(o, L2, ub2)

    def _enters(self, c, end):
        """A triangle at vertex c whose interior contains the points just
        after c on the way to `end`, or None (the way leaves the mesh)."""
        m = self.m
        X, Y, corner = m.X, m.Y, m.corner
        dx, dy = X[end] - X[c], Y[end] - Y[c]
        for w, s in self.around(c):
            t = s - s % 3
            if corner[t + (s % 3 + 1) % 3] != c:
                continue                   # an in-edge: its triangle is seen
            # triangle t has the corner (c, w1, w2) counter-clockwise
            i = [corner[t], corner[t + 1], corner[t + 2]].index(c)
            w1, w2 = corner[t + (i + 1) % 3], corner[t + (i + 2) % 3]
            ux, uy = X[w1] - X[c], Y[w1] - Y[c]
            vx, vy = X[w2] - X[c], Y[w2] - Y[c]
            if ux * dy - uy * dx > 0 and dx * vy - dy * vx > 0:
                return t // 3
        return None

    def _next_on(self, k, after):
        """The used mesh vertex on segment k (up to rounding) nearest after
        position `after`, or its far end."""
        r, u, v, ax, ay, dx, dy, L2, ub2 = self.segs[k]
        m = self.m
        best, bp = v, L2
        for w in m.used:
            wx, wy = m.X[w] - ax, m.Y[w] - ay
            pr = dx * wx + dy * wy
            if after < pr < bp:
                o = dx * wy - dy * wx
                if not o or self._on(w, o, L2, ub2):
                    best, bp = w, pr
        return best

    def check_constrained_delaunay(self):
        m, rep = self.m, self.rep
        seg = self.seg_slots
        pairs = [s for s in m.pairs if s not in seg]
        bad, cocircular = _delaunay(pairs, m.twin, m.CX, m.CY)
        for s in bad:
            t, w = s // 3, m.twin[s]
            rep.fail("constrained-delaunay", "edge %d-%d (between triangles "
                     "%d and %d) is no segment edge and is not locally "
                     "Delaunay: vertex %d lies strictly inside the "
                     "circumcircle of %s"
                     % (m.origin(s) + self.base, m.dest(s) + self.base,
                        t + self.base, w // 3 + self.base,
                        m.corner[w] + self.base, m.tri(t)))
        segpairs = [s for s in m.pairs if s in seg]
        nd, _ = _delaunay(segpairs, m.twin, m.CX, m.CY)
        rep.stats["cocircular_edges"] = cocircular
        rep.stats["segment_edges_not_delaunay"] = len(nd)
        rep.passed("constrained-delaunay", "%d interior segment edge%s exempt"
                   % (len(segpairs), "" if len(segpairs) == 1 else "s"))

    def check_holes(self):
        """No hole point in the interior of the meshed domain."""
        P, m, rep = self.P, self.m, self.rep
        hits = self.locate(list(zip(self.HX, self.HY)))
        for h, found in enumerate(hits):
            name = "hole point %s (%.17g, %.17g)" % (P.hole_id[h],
                                                     P.hole_xs[h],
                                                     P.hole_ys[h])
            inside = [t for t, z in found if z == 0]
            if inside:
                rep.fail("holes", "%s lies inside %s" % (name,
                                                         m.tri(inside[0])))
                continue
            edge = [t for t, z in found if z == 1]
            if len(edge) == 2:
                # on an edge shared by two triangles: inside the domain,
                # unless that edge is a segment (then it is ambiguous)
                t1, t2 = edge
                s = [3 * t1 + j for j in range(3) if m.twin[3 * t1 + j] >= 0
                     and m.twin[3 * t1 + j] // 3 == t2][0]
                if s in self.seg_slots:
                    rep.notes.append("%s lies on an input segment: not "
                                     "decided" % name)
                else:
                    rep.fail("holes", "%s lies on the edge between %s and "
                             "triangle %d, inside the mesh"
                             % (name, m.tri(t1), t2 + self.base))
            elif found and not edge:
                rep.notes.append("%s lies at a mesh vertex: not decided"
                                 % name)
        rep.stats["holes"] = len(P.hole_xs)
        rep.passed("holes")

    def components(self):
        """Triangle -> number of its piece of the mesh, the pieces being
        connected across edges that are on no input segment."""
        m = self.m
        tw = list(m.twin)
        for s in self.seg_slots:
            tw[s] = -1
        comp = [-1] * m.T
        c = 0
        for t0 in range(m.T):
            if comp[t0] >= 0:
                continue
            comp[t0] = c
            stack = [t0]
            while stack:
                t = stack.pop()
                for w in tw[3 * t:3 * t + 3]:
                    if w >= 0:
                        u = w // 3
                        if comp[u] < 0:
                            comp[u] = c
                            stack.append(u)
            c += 1
        return comp, c

    def check_regions(self):
        """Attributes constant across non-segment edges; region attributes
        and area bounds, each region found by flooding from its point."""
        P, m, rep, opt = self.P, self.m, self.rep, self.opt
        base = self.base
        if opt.attributes:
            at = m.attr
            if at is None:
                rep.fail("attributes", "%s has no triangle attributes, but "
                         "--attributes was given" % m.ele_path)
            else:
                seg = self.seg_slots
                twin = m.twin
                for s in m.pairs:
                    if s in seg:
                        continue
                    t, u = s // 3, twin[s] // 3
                    if at[t] != at[u]:
                        rep.fail("attributes", "triangles %d and %d have "
                                 "attributes %.17g and %.17g, but the edge "
                                 "%d-%d between them is on no input segment"
                                 % (t + base, u + base, at[t], at[u],
                                    m.origin(s) + base, m.dest(s) + base))
                rep.passed("attributes")
        if not P.regions and not (opt.attributes and m.attr is not None):
            if opt.region_areas:
                rep.passed("region-areas", "no regions")
            return
        comp, ncomp = self.components()
        rep.stats["mesh_pieces"] = ncomp
        region_of = {}                      # piece -> region index (last wins)
        hits = self.locate(list(zip(self.RX, self.RY)))
        for g, found in enumerate(hits):
            x, y = P.regions[g][0], P.regions[g][1]
            name = "region point %s (%.17g, %.17g)" % (P.region_id[g], x, y)
            pieces = set(comp[t] for t, _ in found)
            if not pieces:
                rep.notes.append("%s lies outside the mesh: ignored" % name)
            elif len(pieces) > 1:
                rep.notes.append("%s lies on an input segment: its region is "
                                 "ambiguous; ignored" % name)
            else:
                region_of[pieces.pop()] = g
        if opt.attributes and m.attr is not None:
            at = m.attr
            want = [P.regions[g][2] for g in range(len(P.regions))] + [0.0]
            none = len(P.regions)
            for t in range(m.T):
                g = region_of.get(comp[t], none)
                if at[t] != want[g]:
                    rep.fail("regions", "%s has attribute %.17g, but %s"
                             % (m.tri(t), at[t],
                                "it lies in no region with a region point, so "
                                "it must be 0" if g == none else
                                "it lies in the region of region point %s "
                                "(attribute %.17g)" % (P.region_id[g],
                                                       want[g])))
            rep.passed("regions", "%d region point%s" % (
                len(P.regions), "" if len(P.regions) == 1 else "s"))
        if opt.region_areas:
            limits = []
            for g, reg in enumerate(P.regions):
                a = reg[3]
                f = Fraction(float(a)) if a is not None else Fraction(0)
                limits.append(f if f > 0 else None)
            if P.short_regions:
                rep.notes.append("%d region line%s without a maximum area: no "
                                 "bound there" % (P.short_regions, "" if
                                                  P.short_regions == 1
                                                  else "s"))
            sc = 2 << (2 * m.scale)
            bounded = 0
            for t in range(m.T):
                g = region_of.get(comp[t])
                if g is None or limits[g] is None:
                    continue
                bounded += 1
                f = limits[g]
                if m.dets[t] * f.denominator > f.numerator * sc:
                    rep.fail("region-areas", "%s has area %.17g, above the "
                             "maximum area %s of the region of region point %s"
                             % (m.tri(t), to_float(m.dets[t], sc),
                                P.regions[g][3], P.region_id[g]))
            rep.stats["triangles_with_region_area"] = bounded
            rep.passed("region-areas")

    # -- small input angles --------------------------------------------------

    def find_small_angles(self):
        """Pairs of input segments meeting at a common vertex (an endpoint of
        either, or an input vertex or crossing inside it) at an angle below
        the limit (60 degrees: d1.d2 > 0 and 4 (d1.d2)^2 > |d1|^2 |d2|^2,
        exactly) for the two directions away from the apex."""
        rep, m = self.rep, self.m
        overlaps = 0
        by_seg = {}
        by_apex = {}
        # apexes: vertices on two or more segments (endpoints are always
        # known; interior vertices only from segments whose chains were found)
        on = {}
        for k, sv in enumerate(self.segvert):
            for w in sv:
                on.setdefault(w, []).append(k)
        for w in sorted(on):
            ks = on[w]
            if len(ks) < 2:
                continue
            arms = []
            for k in ks:
                r, u, v, ax, ay, dx, dy, L2, ub2 = self.segs[k]
                pr = self.segvert[k][w]
                if pr > 0:
                    arms.append((k, -1, -dx, -dy))
                if pr < L2:
                    arms.append((k, 1, dx, dy))
            for i in range(len(arms)):
                k1, s1, x1, y1 = arms[i]
                for j in range(i + 1, len(arms)):
                    k2, s2, x2, y2 = arms[j]
                    if k1 == k2:
                        continue
                    dot = x1 * x2 + y1 * y2
                    if dot <= 0:
                        continue
                    cr = x1 * y2 - y1 * x2
                    l12 = (x1 * x1 + y1 * y1) * (x2 * x2 + y2 * y2)
                    if cr == 0:
                        overlaps += 1
                        continue
                    if not self._small(dot, l12):
                        continue
                    idx = len(self.pairs)
                    self.pairs.append((w, k1, s1, k2, s2, dot, l12))
                    by_seg.setdefault(k1, []).append(idx)
                    by_seg.setdefault(k2, []).append(idx)
                    by_apex.setdefault(w, []).append(idx)
                    deg = _angle_deg(cr, dot)
                    P = self.P
                    rec = {"apex": [m.xs[w], m.ys[w]], "vertex": w + self.base,
                           "segments": [P.seg_id[self.segs[k1][0]],
                                        P.seg_id[self.segs[k2][0]]],
                           "angle": deg}
                    rep.small_angles.append(rec)
                    if idx < MAX_LISTED:
                        rep.notes.append("small input angle %.6g degrees at "
                                         "(%.17g, %.17g) between %s and %s"
                                         % (deg, m.xs[w], m.ys[w],
                                            self.seg_name(k1),
                                            self.seg_name(k2)))
        if len(self.pairs) > MAX_LISTED:
            rep.notes.append("... %d more small input angles"
                             % (len(self.pairs) - MAX_LISTED))
        if overlaps:
            rep.notes.append("%d pair%s of input segments overlap along a "
                             "common line (not counted as angles)"
                             % (overlaps, "" if overlaps == 1 else "s"))
        self.pairs_by_seg, self.pairs_by_apex = by_seg, by_apex
        self.vsegs = on
        rep.stats["small_angles"] = len(self.pairs)

    def _small(self, dot, l12):
        """Exactly: is the angle with cosine dot/sqrt(l12) (dot > 0) below
        the small-angle limit (default 60 degrees: 4 dot^2 > l12)?"""
        lim = self.opt.small_angle
        if lim == 60:
            return 4 * dot * dot > l12
        if lim >= 90:
            return True
        # angle < lim  <=>  not (angle >= lim): cos^2 bounds as --min-angle
        return not _angle_at_least_prod(dot, l12, lim, self._cos_cache)

    def exempt(self, t):
        """Is triangle t's small angle forced by a small input angle?  (The
        rule is in the module's top comment.)"""
        if not self.pairs:
            return False
        m = self.m
        X, Y = m.X, m.Y
        a, b, c = m.A[t], m.B[t], m.C[t]

        def l2(p, q):
            return (X[p] - X[q]) ** 2 + (Y[p] - Y[q]) ** 2
        edges = [(l2(b, c), b, c, a), (l2(c, a), c, a, b), (l2(a, b), a, b, c)]
        short = min(e[0] for e in edges)
        for ln, p, q, opp in edges:
            if ln != short:
                continue
            for k in self.vsegs.get(p, ()):
                for i in self.pairs_by_seg.get(k, ()):
                    w, k1, s1, k2, s2, _, _ = self.pairs[i]
                    if (self._on_arm(p, w, k1, s1) and
                            self._on_arm(q, w, k2, s2)) or \
                            (self._on_arm(p, w, k2, s2) and
                             self._on_arm(q, w, k1, s1)):
                        return True
            for i in self.pairs_by_apex.get(opp, ()):
                _, _, _, _, _, dot, l12 = self.pairs[i]
                ux, uy = X[p] - X[opp], Y[p] - Y[opp]
                vx, vy = X[q] - X[opp], Y[q] - Y[opp]
                dc = ux * vx + uy * vy
                lc = (ux * ux + uy * uy) * (vx * vx + vy * vy)
                # corner angle <= input angle  <=>  cos >= cos (both acute)
                if dc > 0 and dc * dc * l12 >= dot * dot * lc:
                    return True
        return False

    def _on_arm(self, v, w, k, sgn):
        sv = self.segvert[k]
        pv = sv.get(v)
        return pv is not None and sgn * (pv - sv[w]) >= 0


def _angle_at_least_prod(dot, prod, deg, cache):
    """angle_at_least() for a product of squared lengths already formed."""
    return angle_at_least(dot, prod, 1, deg, cache)


def _angle_deg(cr, dot):
    """The angle atan2(|cr|, dot) in degrees, from huge ints safely."""
    cr = abs(cr)
    sh = max(cr.bit_length(), abs(dot).bit_length()) - 60
    if sh > 0:                       # keep the top 60 bits: floats suffice
        cr = cr >> sh
        dot = dot >> sh if dot >= 0 else -((-dot) >> sh)
    return math.degrees(math.atan2(cr, dot))


# ----------------------------------------------------------------------------
# Command line
# ----------------------------------------------------------------------------

class _UsageError(Exception):
    pass


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise _UsageError(message)


def _parser():
    p = _Parser(prog=PROG, description="Check a triangle mesh in Triangle's "
                ".node/.ele format, with exact arithmetic.",
                epilog="Exit status: 0 valid, 1 the mesh violates something, "
                "2 usage error or unreadable/malformed file.")
    p.add_argument("files", nargs="+", metavar="FILE",
                   help="BASE (reads BASE.node and BASE.ele) or FILE.node "
                   "FILE.ele")
    p.add_argument("--neigh", metavar="FILE", help="also verify a .neigh file")
    p.add_argument("--edge", metavar="FILE", help="also verify an .edge file")
    p.add_argument("--edge-markers", action="store_true",
                   help="with --edge: boundary edges need a nonzero marker, "
                   "interior edges marker 0")
    p.add_argument("--points", metavar="FILE.node",
                   help="the original input points: each must be a mesh "
                   "vertex, and the domain is their convex hull")
    p.add_argument("--convex", action="store_true",
                   help="the domain is the convex hull of the mesh vertices")
    p.add_argument("--min-angle", metavar="DEG",
                   help="every triangle's smallest angle must be >= DEG")
    p.add_argument("--max-area", metavar="A",
                   help="every triangle's area must be <= A")
    p.add_argument("--no-delaunay", action="store_true",
                   help="skip the (constrained) Delaunay test")
    p.add_argument("--poly", metavar="FILE.poly",
                   help="the input PSLG: its vertices must be mesh vertices, "
                   "its segments unions of mesh edges, the mesh constrained "
                   "Delaunay (segment edges exempt), no triangle over a hole "
                   "point; --min-angle exempts triangles forced by small "
                   "input angles")
    p.add_argument("--small-angle", metavar="DEG", default=None,
                   help="with --poly: input angles below DEG (default 60, at "
                   "most 90) count as small for the --min-angle exemption")
    p.add_argument("--ignore-holes", action="store_true",
                   help="with --poly: do not test the hole points")
    p.add_argument("--attributes", action="store_true",
                   help="with --poly: the first triangle attribute changes "
                   "only across segments and equals the region's (0 outside "
                   "every region)")
    p.add_argument("--region-areas", action="store_true",
                   help="with --poly: no triangle is larger than the maximum "
                   "area of its region")
    p.add_argument("--json", action="store_true",
                   help="print the report as one JSON object")
    p.add_argument("-q", "--quiet", action="store_true",
                   help="print only failures")
    return p


class _Threshold(Fraction):
    """An exact decimal threshold that remembers how it was written."""
    text = None


def _decimal_arg(name, text):
    try:
        v = _Threshold(text)
    except (ValueError, ZeroDivisionError):
        raise _UsageError("%s expects a decimal number, not %r" % (name, text))
    if v < 0:
        raise _UsageError("%s must not be negative" % name)
    v.text = text
    return v


def _format_text(rep, title, quiet):
    lines = []
    if quiet:
        for e in rep.errors:
            lines.append("%s: %s: %s" % (PROG, e["check"], e["message"]))
        for k, c in rep.counts.items():
            if c > MAX_LISTED:
                lines.append("%s: %s: ... %d more" % (PROG, k, c - MAX_LISTED))
        return "\n".join(lines)
    nerr = sum(rep.counts.values())
    lines.append("%s: %s: %s" % (PROG, title, "valid" if rep.valid else
                                 "INVALID (%d problem%s)"
                                 % (nerr, "" if nerr == 1 else "s")))
    s = rep.stats
    if "edges" in s:
        lines.append("  vertices %d (%d used), triangles %d, edges %d "
                     "(%d boundary%s)"
                     % (s["vertices"], s["used_vertices"], s["triangles"],
                        s["edges"], s["boundary_edges"],
                        ", %d loop%s" % (s["boundary_loops"], "" if
                                         s["boundary_loops"] == 1 else "s")
                        if "boundary_loops" in s else ""))
    if "area" in s:
        lines.append("  area %.17g%s" % (s["area"], " (convex hull %.17g)"
                                         % s["hull_area"]
                                         if "hull_area" in s else ""))
    if "min_angle" in s:
        lines.append("  angles %.6g..%.6g degrees, max radius-edge ratio "
                     "%.6g, triangle areas %.6g..%.6g"
                     % (s["min_angle"], s["max_angle"], s["max_radius_edge"],
                        s["min_area"], s["max_area"]))
    ok = [k + rep.checks[k][2:] for k in CHECK_ORDER
          if rep.checks.get(k, "").startswith("ok")]
    if ok:
        lines.append("  ok: " + ", ".join(ok))
    skipped = ["%s (%s)" % (k, rep.checks[k][9:]) for k in CHECK_ORDER
               if rep.checks.get(k, "").startswith("skipped")]
    if skipped:
        lines.append("  skipped: " + "; ".join(skipped))
    for e in rep.errors:
        lines.append("  FAIL %s: %s" % (e["check"], e["message"]))
    for k, c in rep.counts.items():
        if c > MAX_LISTED:
            lines.append("  FAIL %s: ... %d more" % (k, c - MAX_LISTED))
    for w in rep.warnings:
        lines.append("  warning %s: %s" % (w["check"], w["message"]))
    for nt in rep.notes:
        lines.append("  note: %s" % nt)
    return "\n".join(lines)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    want_json = "--json" in argv

    def fatal(msg):
        if want_json:
            print(json.dumps({"valid": False, "fatal": msg}))
        print("%s: %s" % (PROG, msg), file=sys.stderr)
        return EXIT_USAGE

    try:
        a = _parser().parse_args(argv)
        if len(a.files) == 1:
            b = a.files[0]
            for ext in (".node", ".ele"):
                if b.endswith(ext):
                    b = b[:-len(ext)]
            node_path, ele_path = b + ".node", b + ".ele"
        elif len(a.files) == 2:
            node_path, ele_path = a.files
        else:
            raise _UsageError("expected BASE or FILE.node FILE.ele, got %d "
                              "file names" % len(a.files))
        if a.edge_markers and not a.edge:
            raise _UsageError("--edge-markers needs --edge FILE")
        for flag, name in ((a.ignore_holes, "--ignore-holes"),
                           (a.attributes, "--attributes"),
                           (a.region_areas, "--region-areas")):
            if flag and not a.poly:
                raise _UsageError("%s needs --poly FILE.poly" % name)
        opt = Options(convex=a.convex, edge_markers=a.edge_markers,
                      delaunay=not a.no_delaunay, ignore_holes=a.ignore_holes,
                      attributes=a.attributes, region_areas=a.region_areas)
        if a.min_angle is not None:
            opt.min_angle = _decimal_arg("--min-angle", a.min_angle)
        if a.small_angle is not None:
            if not a.poly:
                raise _UsageError("--small-angle needs --poly FILE.poly")
            opt.small_angle = _decimal_arg("--small-angle", a.small_angle)
            if not 0 < opt.small_angle <= 90:
                raise _UsageError("--small-angle must lie in (0, 90]")
        if a.max_area is not None:
            opt.max_area = _decimal_arg("--max-area", a.max_area)
    except _UsageError as e:
        return fatal("%s (try --help)" % e)

    # Nothing here makes reference cycles, and the collector's passes over
    # millions of token lists and tuples tripled the run time: switch it off.
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        return _run(a, opt, node_path, ele_path, fatal)
    finally:
        if was_enabled:
            gc.enable()


def _run(a, opt, node_path, ele_path, fatal):
    t0 = time.perf_counter()
    try:
        node = Node(node_path)
        ele = Ele(ele_path, node.base)
        if a.neigh:
            opt.neigh = Neigh(a.neigh, node.base)
        if a.edge:
            opt.edge = Edge(a.edge, node.base)
        if a.points:
            opt.points = Node(a.points)
        if a.poly:
            opt.poly = Poly(a.poly)
    except InputError as e:
        return fatal(str(e))
    t_read = time.perf_counter() - t0
    rep = check_mesh(node, ele, opt)
    rep.timings = dict(read=round(t_read, 3), **rep.timings)
    rep.timings["total"] = round(time.perf_counter() - t0, 3)
    title = "%s, %s" % (node_path, ele_path)
    if a.json:
        stats = {k: (v if not isinstance(v, float) or math.isfinite(v)
                     else str(v)) for k, v in rep.stats.items()}
        print(json.dumps({
            "valid": rep.valid, "node": node_path, "ele": ele_path,
            "errors": rep.errors, "counts": rep.counts,
            "warnings": rep.warnings, "notes": rep.notes,
            "checks": rep.checks, "stats": stats,
            "small_angles": rep.small_angles, "timings": rep.timings}))
    else:
        out = _format_text(rep, title, a.quiet)
        if out:
            print(out)
    return EXIT_OK if rep.valid else EXIT_INVALID


if __name__ == "__main__":
    sys.exit(main())
