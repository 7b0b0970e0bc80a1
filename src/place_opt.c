/*
 * place_opt.c - -Mg, optimisation-based point placement (the paper's
 * Section 7 and Fig. 8.1, left): with one insertion, destroy as many bad
 * triangles as possible (the paper also asks to destroy few good ones;
 * counting those measured worse here, see the score below).
 *
 * For a bad triangle with circumcentre c the candidates are its off-centre
 * o (exactly -Mo's point), c itself, points between them, the
 * circumcentres and off-centres of the bad triangles around it (points
 * that also destroy those), points between those and o, up to eight
 * points on the rim of the selection disk (when the proof applies) or,
 * above 20.7 degrees where the disk is not enforced, points on the
 * shortest edge's bisector: nearly up to the exact off-centre (-Mo keeps
 * a 5% margin there, these 0.5% to 2.5%) and nearer to the edge than o
 * (60% to 90% of the exact off-centre's distance).  Each candidate but o
 * is confined as the core would confine it (into the selection disk when
 * the proof applies, else strictly inside the circumdisk; o needs no
 * confining there, and confining it made -Mg's "o" differ from -Mo's for
 * triangles thinner than about 11 degrees) and scored by the cavity it
 * would create (strategy_cavity: read-only): the bad triangles it
 * destroys minus the bad ones it would create.  Only a strictly higher
 * score displaces o, which comes first, so -Mg inserts -Mo's point unless
 * another one is strictly better; once o is beaten, with the proof an
 * equal score also displaces the best so far if its new triangles are
 * better shaped (a rule below).  The choice is deterministic, and where
 * no candidate beats o (often at low bounds, where few Steiner points are
 * needed, and near 20 degrees, where the selection disks are tiny: 1.6%
 * of the circumradius at 20 degrees, next to nothing from 20.5 to 20.7)
 * the mesh is -Mo's.
 *
 * Rules, each measured on whole runs.  "The table" is
 * tools/strategy_table.py's 138 cells (23 inputs, 5 to 30 degrees);
 * "other bounds" the same inputs at 27 more bounds (6 to 29, 7.5, 12.5,
 * ..., 27.5, 20.5 and 20.7: 621 cells, --angles); "random inputs" 14
 * seeded random polygons and point sets made for the measurement (not in
 * the tree; 11 bounds from 5 to 30 each: 154 cells); "area runs"
 * examples/brain, lake, mri/head, gear, random1000 and spiral with an
 * area bound, 5 to 30 degrees (36 runs of 1,700 to 19,000 triangles).
 * Counts are cells where -Mg needs more triangles than -Mo; means are of
 * -Mg / -Mo.  The core's queue changed under these rules (refine.c:
 * shortest shortest-edge first, where it was worst angle first); the
 * numbers in [brackets] were measured with the old queue and not redone.
 * With the new queue and the rules before the last two below (and
 * OPT_REACH 1.5): table 3 cells (mean 0.9757: examples/pslg/rings.poly
 * -q30, examples/circle.node -q10 and -q15), other bounds 14 (0.9763),
 * random inputs 5 (0.9842), area runs 0 (0.9449).  With all of them:
 * table 0 (0.9745), other bounds 10 (0.9761), random inputs 4 (0.9817),
 * area runs 0 (0.9448).  ["Before these rules": table 5 cells (mean
 * 0.986), other bounds 30 (0.986).]
 *
 *   - Without the proof, a candidate other than o must keep new edges a
 *     margin longer than the bad triangle's shortest (squared lengths at
 *     least OPT_EDGE_MARGIN times): o's promise of no shorter edge, with a
 *     margin like -Mo's.  Candidates at the limit won single decisions and
 *     lost whole runs (examples/pslg/collinear.poly -q30: 67 triangles
 *     against -Mo's 51; [60]).
 *   - Without the proof, a candidate other than o may be at most
 *     OPT_REACH times as far from the shortest edge's midpoint as o is:
 *     the off-centre's locality.  Points further in (c, far circumcentres
 *     of neighbours) destroy more bad triangles now but put vertices into
 *     coarse regions that the grading did not need ([without the rule:
 *     table 1 cell, examples/circle.node -q25 500 against -Mo's 396;
 *     other bounds 17]; re-measured for OPT_REACH below).
 *   - Without the proof, points on the bisector nearer to the shortest
 *     edge than o (60% to 90% of the exact off-centre's distance): new
 *     triangles a little better than the bound there destroy more bad
 *     ones and need far fewer insertions at 25 and 30 degrees ([without
 *     them: table 1, other bounds 14 (0.981), random inputs 14 (0.983),
 *     examples/brain.poly -q25 -3.9% against -14.8%].  [A step of 5%
 *     instead of 10% measured the same except on the table's one cell
 *     that swings by several per cent with any change
 *     (examples/circle.node -q25, all of whose first 106 triangles share
 *     one circumcircle: 450 against 396).]
 *   - Without the proof, a neighbour's circumcentre is a candidate only
 *     strictly inside the circumdisk: moved onto its rim it is just an
 *     arbitrary point ([without the rule: table 1, other bounds 14, random
 *     inputs 7 (0.974)]).  With the proof the nearest point of the
 *     selection disk stays a candidate ([skipping it there cost 0.6% on
 *     the area runs]).
 *   - A candidate other than o that encroaches upon a segment is skipped:
 *     the core would split the segment instead, so its score would not
 *     happen (without the rule: table 2, examples/pslg/areas.poly -q15 9
 *     against -Mo's 7 and examples/pslg/tjunction.poly -q25 29 against
 *     26; other bounds 17 (0.9787); random inputs 6).
 *   - With the proof, a candidate other than o must not be worse than o
 *     on either count: it destroys at least as many bad triangles and
 *     creates no more.  A higher score reached by trading one for the
 *     other lost runs (without the rule: table 2 cells,
 *     examples/circle.node -q5 162 against -Mo's 160 and -q10 202 against
 *     201; other bounds 13); it costs 0.1% on the area runs (0.9448
 *     against 0.9437).  [Above 20.7 degrees the same rule lost
 *     (examples/lake.poly -q30).]
 *   - With the proof, rim points are tried only within 60 degrees of o's
 *     direction from c (all eight when o is c): the far side of the disk
 *     moves away from the shortest edge, whose new triangle then gets
 *     worse ([without the rule: table 2, examples/circle.node -q5 164
 *     against -Mo's 160; with it 156].  Elsewhere it changes next to
 *     nothing.)
 *   - With the proof, a candidate other than o may be at most
 *     OPT_NEAR_SLACK times (squared) as far from the nearest vertex it
 *     would join as o is.  In the selection disk o is the point nearest
 *     the shortest edge, so its insertion radius is the one the local
 *     grading asks for; points deep in the disk, far from every vertex,
 *     made the same score and a coarser neighbourhood whose triangles
 *     came back bad (without the rule: table 1, examples/circle.node -q10
 *     204 against -Mo's 201; other bounds 12).
 *   - With the proof, once a candidate has beaten o, a later one with the
 *     same score replaces it if the worst angle of its new triangles is
 *     larger: of the points that do equally well now, the one whose new
 *     triangles are furthest from the bound.  Never against o itself: a
 *     tie with o keeps o (letting ties displace o: table 5 cells, among
 *     them examples/circle.node -q10 and -q15).  Breaking the ties by
 *     nearness to the vertices also gave table 0, but other bounds 13 and
 *     area runs 0.9509; by farness, the cavity's size either way or how
 *     bad the destroyed triangles are: circle.node -q15 lost (298 to
 *     300).  Without the rule: table 1,
 *     examples/circle.node -q15 300 against -Mo's 296, and
 *     examples/brain.poly -q20 742 as -Mo (738 with it); other bounds 13,
 *     random inputs 5, area runs 0.9455.
 *
 * Tried and dropped (tools/strategy_table.py, every time worse or no
 * better): among equal scores, preferring the candidate nearest to the
 * existing vertices ([examples/lake.poly -q30: 338 against 326]), or
 * farthest, or with the best new angles (letting ties displace o), or the
 * largest or smallest cavity; weighting the good triangles destroyed, the
 * new bad ones (0.5 to 1.5 each), the new bad ones on segments, or how
 * bad the destroyed ones are; counting the new bad ones that one later
 * off-centre would fix together as one; asking a margin of 2 or 3, or of
 * a share of the cavity, over o's score; sixteen rim points and a
 * half-radius ring.  With the new queue, again: rim points in directions
 * relative to o (6 to 24 of them, within 30 to 180 degrees; one or two
 * rings), points between o and the neighbours' circumcentres projected
 * into the disk, keeping o whenever it encroaches, skipping candidates
 * that come within 5 to 30 degrees of encroaching, and insertion radii
 * at least o's; at 20 degrees, where the disk is 1.6% of the radius,
 * examples/brain.poly stayed between 736 and 748 triangles (-Mr's seeds:
 * 740 to 754), so a win there is a few insertions.
 *
 * Greedy choices interact: one better-scoring point can cost a few
 * triangles twenty insertions later, so a change of any weight here must be
 * judged on whole runs (tools/strategy_table.py over every example, and at
 * other bounds), not on single decisions.
 */
#include "place.h"
#include "selection.h"
#include "strategy.h"

#include <math.h>

#define OPT_MAX 48
/* Above 20.7 degrees, a candidate other than o needs every new edge's
 * squared length >= this times the shortest edge's (about 5% longer).
 * Measured over the examples (before the rules on reach and near points):
 * no cell worse than -Mo for values from 1.03 to 1.18, but brain.poly
 * -q30 at least 3% below -Mo only from about 1.06 to 1.14; with them,
 * 1.05, 1.1, 1.15 and 1.2 all give table 0, other bounds 13 cells, and
 * brain.poly -q30 5.0% to 8.1% below -Mo (1.1: 8.1%). */
#define OPT_EDGE_MARGIN 1.1
/* Above 20.7 degrees, how much farther from the shortest edge's midpoint
 * than o a candidate may be (the bisector points beyond o, at most 0.995 /
 * 0.95 = 1.047 times as far, stay in reach).  Re-measured with the
 * shortest-edge-first queue (refine.c), over the 437 cells above 20.7
 * degrees of the table and the other bounds, the random inputs and the
 * area runs: 1.5 (the value measured with the old queue) 12 cells worse
 * than -Mo, mean 0.9502, random 0.9842, area 0.9449, and
 * examples/pslg/rings.poly -q30 163 triangles against -Mo's 150; 1.25,
 * 1.3 and 1.4 all 12 cells and rings.poly -q30 won; 1.4: mean 0.9500,
 * random 0.9819, area 0.9453; 1.25: 0.9495, 0.9808 but area 0.9458;
 * 1.35 and 1.45: 13 cells; 1.6: rings.poly -q30 lost again. */
#define OPT_REACH 1.4
/* With the proof, a candidate other than o may be at most this much
 * farther (squared) from the nearest vertex it would join than o is (the
 * top comment).  1.3, 1.4 and 1.5 measured alike (table 0 cells worse
 * than -Mo; 483 cells at 5 to 20.5 degrees: 2, 2 and 1); 1.05 to 1.2: 3
 * or 4 cells (1.1: examples/circle.node -q15); 1.0: circle.node -q15 300
 * against -Mo's 296; 1.6 and more: circle.node -q10 lost again. */
#define OPT_NEAR_SLACK 1.4

struct opt_best {
    double lmin2;               /* the bad triangle's shortest edge, squared */
    double mid[2];              /* the shortest edge's midpoint */
    double reach2;              /* no proof: farthest from mid, squared */
    double score;
    double p[2];
    int have;
    int rest;                   /* past the first candidate (o) */
    int ohave;                  /* o was scored: then onbad, onewbad are */
    int onbad, onewbad;         /* o's counts: bad destroyed, bad created */
    double onear2;              /* o's squared insertion radius */
    int won;                    /* the best so far is not o */
    double worst;               /* the best's worst new angle (sin^2) */
};

static double opt_dist2(const double *a, const double *b)
{
    double dx = a[0] - b[0], dy = a[1] - b[1];
    return dx * dx + dy * dy;
}

/* Move p where the core would accept it: into the selection region in
 * theory, inside the circumdisk (shrunk a little) otherwise. */
static void opt_confine(const struct place_triangle *t, double p[2])
{
    if (t->in_theory) {
        selection_pull(t->sel, p);
        return;
    }
    double lim = 0.98 * t->radius;
    double dx = p[0] - t->centre[0], dy = p[1] - t->centre[1];
    double d = sqrt(dx * dx + dy * dy);
    if (d > lim) {
        double k = d > 0 ? lim / d : 0;
        p[0] = t->centre[0] + dx * k, p[1] = t->centre[1] + dy * k;
    }
}

static void opt_try(struct gdr_view *v, const struct place_triangle *t, const double *q,
                    struct opt_best *best)
{
    double p[2] = {q[0], q[1]};
    /* without the proof o is strictly inside the circumdisk as it is */
    if (t->in_theory || best->rest)
        opt_confine(t, p);
    /* without the proof, stay near the shortest edge (the top comment) */
    if (!t->in_theory && best->rest && opt_dist2(p, best->mid) > best->reach2)
        return;
    struct strategy_eval e;
    if (strategy_cavity(v, p, &e))
        return;
    /* Without the proof, keep the off-centre's promise: no new edge shorter
     * than the bad triangle's shortest, or refinement may cascade; with a
     * margin for all but o (see the top comment). */
    if (!t->in_theory && e.nearest2 < best->lmin2 * (best->rest ? OPT_EDGE_MARGIN : 1.0))
        return;
    if (!best->rest) {
        best->ohave = 1, best->onbad = e.nbad, best->onewbad = e.newbad;
        best->onear2 = e.nearest2;
    } else {
        /* the core would split the segment instead: the score would not
         * happen */
        if (e.encroached)
            return;
        /* with the proof, not worse than o on either count */
        if (t->in_theory && best->ohave && (e.nbad < best->onbad || e.newbad > best->onewbad))
            return;
        /* with the proof, not much farther from the vertices than o */
        if (t->in_theory && best->ohave && e.nearest2 > OPT_NEAR_SLACK * best->onear2)
            return;
    }
    /* Each insertion adds two triangles whatever it destroys, so the count
     * is set by the insertions still to come: a bad triangle destroyed is
     * one fewer, a bad one created one more.  Weighting the good triangles
     * destroyed, the new ones' angles, or the distance to the existing
     * vertices measured worse (tools/strategy_table.py). */
    double score = (double)e.nbad - (double)e.newbad;
    /* With the proof, among candidates that already beat o, an equal score
     * goes to the best-shaped new triangles (never displacing o itself). */
    if (!best->have || score > best->score ||
        (t->in_theory && best->won && score == best->score && e.worst_sin2 > best->worst)) {
        best->have = 1;
        best->won = best->rest;
        best->worst = e.worst_sin2;
        best->score = score;
        best->p[0] = p[0], best->p[1] = p[1];
    }
}

static void opt_mix(const double *a, const double *b, double f, double out[2])
{
    out[0] = a[0] + f * (b[0] - a[0]);
    out[1] = a[1] + f * (b[1] - a[1]);
}

void place_opt_triangle(struct place_state *st, const struct place_triangle *t, double out[2])
{
    (void)st;
    double o[2];
    place_offcentre_in_region(t, o);
    out[0] = o[0], out[1] = o[1];
    struct gdr_view *v = t->view;
    if (!v)
        return;
    const double *sp = t->corner[(t->shortest + 1) % 3], *sq = t->corner[(t->shortest + 2) % 3];
    struct opt_best best = {opt_dist2(sp, sq), {0.5 * (sp[0] + sq[0]), 0.5 * (sp[1] + sq[1])},
                            0, 0, {0, 0}, 0, 0, 0, 0, 0, 0, 0, 0};
    best.reach2 = OPT_REACH * OPT_REACH * opt_dist2(o, best.mid);
    double q[2];
    opt_try(v, t, o, &best);
    best.rest = 1;
    opt_try(v, t, t->centre, &best);
    for (int k = 1; k < 4; k++) {
        opt_mix(o, t->centre, 0.25 * k, q);
        opt_try(v, t, q, &best);
    }
    /* the circumcentres of the bad triangles around: one point for two */
    const struct mesh *m = v->m;
    double reach = t->in_theory ? selection_radius(t->sel) : 0.98 * t->radius;
    double lim2 = reach * reach;
    for (int k = 1; k < v->nnear && k < OPT_MAX; k++) {
        const int *tv = m->tv + 3 * v->near[k];
        const double *a = mesh_point(m, tv[0]), *b = mesh_point(m, tv[1]),
                     *c = mesh_point(m, tv[2]);
        if (!v->bad(v->ctx, a, b, c, m->treg[v->near[k]]))
            continue;
        double bx = b[0] - a[0], by = b[1] - a[1], cx = c[0] - a[0], cy = c[1] - a[1];
        double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy, d = 2 * (bx * cy - by * cx);
        double cc[2] = {a[0] + (cy * b2 - by * c2) / d, a[1] + (bx * c2 - cx * b2) / d};
        if (!isfinite(cc[0]) || !isfinite(cc[1]))
            continue;
        /* cc, or (with the proof) the nearest point to it that this
         * triangle may use; without the proof only cc itself */
        if (t->in_theory || opt_dist2(cc, t->centre) < lim2)
            opt_try(v, t, cc, &best);
        /* the neighbour's own off-centre: if it is in our circumdisk, one
         * off-centre-quality point serves both */
        struct place_triangle nt = *t;
        nt.corner[0] = a, nt.corner[1] = b, nt.corner[2] = c;
        double l0 = opt_dist2(b, c), l1 = opt_dist2(c, a), l2 = opt_dist2(a, b);
        nt.shortest = l0 <= l1 ? (l0 <= l2 ? 0 : 2) : (l1 <= l2 ? 1 : 2);
        nt.centre[0] = cc[0], nt.centre[1] = cc[1];
        double no[2];
        place_offcentre(&nt, no);
        if (opt_dist2(no, t->centre) < lim2)
            opt_try(v, t, no, &best);
        /* halfway between our off-centre and a usable cc */
        if (opt_dist2(cc, t->centre) <= lim2) {
            opt_mix(o, cc, 0.5, q);
            opt_try(v, t, q, &best);
        }
    }
    {
        /* further along the bisector of the shortest edge than -Mo goes,
         * nearly to the exact off-centre.  Not to it: there the new
         * triangle on that edge meets the bound with no margin, and the
         * core's floating-point test can pass a triangle that the exact
         * checker finds a rounding error below the bound (examples/gear.poly
         * -q30: "smallest angle 30 degrees < 30"). */
        double mx = 0.5 * (sp[0] + sq[0]), my = 0.5 * (sp[1] + sq[1]);
        double dx = t->centre[0] - mx, dy = t->centre[1] - my, dc = sqrt(dx * dx + dy * dy);
        double half = 0.5 * sqrt(opt_dist2(sp, sq));
        /* beyond o, then nearer to the edge than o (the top comment) */
        static const double f[] = {0.995, 0.99, 0.975, 0.9, 0.8, 0.7, 0.6};
        for (int k = 0; k < 7; k++) {
            double d = f[k] * half * t->offcentre_cot;
            if (dc > 0 && d < dc) {
                q[0] = mx + dx * (d / dc), q[1] = my + dy * (d / dc);
                opt_try(v, t, q, &best);
            }
        }
    }
    if (t->in_theory && selection_radius(t->sel) > 0) {
        static const double dirs[8][2] = {{1, 0}, {0.70710678118654752, 0.70710678118654752},
                                          {0, 1}, {-0.70710678118654752, 0.70710678118654752},
                                          {-1, 0}, {-0.70710678118654752, -0.70710678118654752},
                                          {0, -1}, {0.70710678118654752, -0.70710678118654752}};
        /* only towards o: within 60 degrees of its direction from c */
        double ox = o[0] - t->centre[0], oy = o[1] - t->centre[1];
        double half = 0.5 * sqrt(ox * ox + oy * oy);
        for (int k = 0; k < 8; k++) {
            if (dirs[k][0] * ox + dirs[k][1] * oy < half)
                continue;
            /* the disk that holds the region: opt_try pulls the point in */
            double rr = selection_radius(t->sel);
            q[0] = t->centre[0] + dirs[k][0] * rr;
            q[1] = t->centre[1] + dirs[k][1] * rr;
            opt_try(v, t, q, &best);
        }
    }
    if (best.have)
        out[0] = best.p[0], out[1] = best.p[1];
}
