"""Layered meshes of blade sections (``mesh: {mesher: layered}``): plies as strips between
inset curves, meshed directly, without OCC booleans or gmsh.

The geometry is the one :mod:`crosssections.blade` gives OCC, built here without it:

- Levels. Every ply boundary of every skin segment is a depth d, and the curve at depth d is
  the airfoil offset inward by d (:func:`crosssections.geometry.airfoil_inset`, the same
  construction the OCC plies use), split at its trailing-edge tip (where the offset surfaces
  cross) and its leading edge (its corners farthest aft and forward) into an upper chain
  (tip -> leading edge) and a lower chain (leading edge -> tip). Between each two of its
  corners a chain is the interpolating cubic spline through its points, parametrised by chord
  length, as OCC's splines between the same corners
  (:func:`crosssections.geometry._occ_ring_surface`); d = 0 is the airfoil itself, a spline
  through each surface (:func:`crosssections.geometry.occ_airfoil_surface`). The depths of all
  segments together make the levels, and each layer between two levels is divided into
  ceil(thickness / size) sub-layers.
- Cuts. A skin segment ends on a line normal to the chord at its x/c (PreComp's and NuMAD's
  definition, as the OCC sector); a web's ply boundaries are lines normal to the chord too. Each
  cut line meets every level it crosses in one point (found on the spline), an *anchor*; the
  corners are anchors as well. Between two anchors a chain carries ceil(length / size) equal
  arcs (a web's ply: ceil(width / size) on both surfaces alike, so that its columns pair).
- Strips. The band between two neighbouring levels is triangulated chain by chain, between
  the anchors the two levels share: the two node rows of a strip are merged in the order of
  their position along the outer row (each inner node projected onto the outer spline), so a
  strip is a row of triangles however much the two rows' lengths differ, as at the
  trailing-edge tip, where the deeper level's tip lies aft of the outer one's by
  d / sin(half the trailing-edge angle) and its last triangles fan out. A strip belongs to the
  segment it lies in, and to the ply of that segment whose depths contain the band; a band
  deeper than the segment's skin is the hollow and has no cells.
- Webs. Between the lower and the upper inner skin surface, a web is a structured grid: its
  columns are the skin's nodes on those surfaces inside the web (paired by order), its rows
  ceil(height / size) equal parts; the skin takes the overlap, as in the OCC model.

The mesh has straight-sided cells (``order: 1``) or quadratic ones (``order: 2``), whose edges
along a level have their midpoints on its spline; every cut edge is straight, as the cuts are.
The cells' areas are checked (all positive) before the mesh is made.

What it meshes: the plies of one ``airfoil`` region and nothing else, with skin segments that
meet at the leading and trailing edges as one segment (``side: both`` across x/c = 0 and 1),
and webs that lie inside one segment on each surface. Anything else is refused with the key
to change (``mesh.mesher: gmsh`` meshes every section).

Why: a blade station's OCC geometry (11 cuts and 14 intersections for the example's plies,
a fragment of 38 pieces) and gmsh's 2D mesher took 1.5 s of its 2.2 s on average over the
50-station blade of benchmarks/throughput.py (8k-18k cells); this mesher takes 0.21 s, and the
blade 43 s instead of 110 s. BECAS's shellexpander and PreVABS mesh their layups in the same
layered way.

Known limit: the levels are shared by all segments, so a ply boundary of one segment at a depth
the neighbouring segments' plies do not have adds a layer there too (thin where two segments'
depths are close: cells as long as ``size`` and as thick as the depths' difference).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from crosssections.errors import MeshError

__all__ = ["layered_cells"]


def _refuse(what: str) -> MeshError:
    return MeshError(f"mesh.mesher: layered cannot mesh this section: {what}; use "
                     "mesher: gmsh (the default), which meshes any section")


# ----------------------------------------------------------------------------- one chain
class _Chain:
    """The curve through points from one corner to the next: a cubic spline between each two
    of its corners (OCC's splines, :func:`crosssections.geometry._occ_ring_surface`), each
    parametrised by chord length u, the whole by arc length s in [0, length] (through a dense
    table of g = the pieces' u laid end to end)."""

    def __init__(self, P: np.ndarray, h: float, corners: np.ndarray | None = None):
        from scipy.interpolate import make_interp_spline

        P = np.asarray(P, dtype=float)
        c = np.zeros(len(P), dtype=bool) if corners is None else np.asarray(corners, bool)
        step = np.linalg.norm(np.diff(P, axis=0), axis=1)
        keep = np.r_[True, step > 1e-14 * max(float(step.sum()), 1e-300)]
        P, c = P[keep], c[keep]
        if len(P) < 2:
            raise _refuse("a level of the skin has fewer than two points")
        ends = [0] + [i for i in range(1, len(P) - 1) if c[i]] + [len(P) - 1]
        self.splines, offsets = [], [0.0]
        gs, Xs = [np.zeros(1)], [P[:1]]
        for a, b in zip(ends[:-1], ends[1:]):
            Q = P[a:b + 1]
            u = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(Q, axis=0), axis=1))]
            sp = make_interp_spline(u, Q, k=min(3, len(Q) - 1))
            m = max(8 * (len(Q) - 1), int(math.ceil(8.0 * u[-1] / h)) + 1, 16)
            uu = np.linspace(0.0, u[-1], m)[1:]
            self.splines.append(sp)
            gs.append(offsets[-1] + uu)
            Xs.append(sp(uu))
            offsets.append(offsets[-1] + float(u[-1]))
        self.offsets = np.asarray(offsets)
        self.g = np.concatenate(gs)
        self.X = np.vstack(Xs)
        self.s = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(self.X, axis=0), axis=1))]
        self.length = float(self.s[-1])
        self._tree = None

    def _eval(self, g: np.ndarray | float) -> np.ndarray:
        g = np.asarray(g, dtype=float)
        flat = g.reshape(-1)
        p = np.clip(np.searchsorted(self.offsets[1:], flat, side="right"), 0,
                    len(self.splines) - 1)
        out = np.empty((len(flat), 2))
        for k in np.unique(p):
            sel = p == k
            out[sel] = self.splines[k](flat[sel] - self.offsets[k])
        return out.reshape(g.shape + (2,))

    def at(self, s: np.ndarray | float) -> np.ndarray:
        return self._eval(np.interp(s, self.s, self.g))

    def cross(self, c0: np.ndarray, e: np.ndarray) -> float | None:
        """Arc length where the chain crosses the line c0 + t e; None if it does not, an error
        if it crosses more than once."""
        from scipy.optimize import brentq

        f = e[0] * (self.X[:, 1] - c0[1]) - e[1] * (self.X[:, 0] - c0[0])
        idx = np.flatnonzero(np.sign(f[:-1]) * np.sign(f[1:]) <= 0)
        idx = idx[~((f[idx] == 0) & (idx > 0))]  # a zero sample counts once
        if len(idx) == 0:
            return None
        if len(idx) > 1:
            raise _refuse("a segment's or web's cut line crosses a ply boundary more than once")
        i = int(idx[0])
        if f[i] == 0:
            return float(self.s[i])

        def f_at(g: float) -> float:
            x = self._eval(g)
            return float(e[0] * (x[1] - c0[1]) - e[1] * (x[0] - c0[0]))

        g = brentq(f_at, self.g[i], self.g[i + 1], xtol=1e-15 * max(1.0, self.g[-1]))
        return float(np.interp(g, self.g, self.s))

    def project(self, P: np.ndarray) -> np.ndarray:
        """Arc length of the nearest point of the chain's dense table to each point."""
        from scipy.spatial import cKDTree

        if self._tree is None:
            self._tree = cKDTree(self.X)
        _, i = self._tree.query(P)
        return self.s[i]


# ------------------------------------------------------------------------ the section
class _Blade:
    """What the layered mesher needs of a spec's regions: the airfoil, its segments (per side,
    in chordwise order) and webs, the region index of every ply, and the map of the regions'
    coordinates (a far or tiny section is moved or scaled, crosssections.placement)."""

    def __init__(self, regions: Sequence[Any]):
        from crosssections.blade import ClippedPolygon, SkinPly

        self.geo = None
        self.k, self.d = 1.0, np.zeros(2)
        segs: dict[tuple, dict] = {}
        webs: dict[int, list] = {}
        moves = set()
        for pos, r in enumerate(regions):
            shape, k, d = r.shape, 1.0, np.zeros(2)
            while hasattr(shape, "inner") and hasattr(shape, "d") and hasattr(shape, "k"):
                k, d = k * shape.k, k * np.asarray(shape.d, dtype=float) + d
                shape = shape.inner
            moves.add((round(k, 15), round(float(d[0]), 12), round(float(d[1]), 12)))
            if not isinstance(shape, SkinPly | ClippedPolygon):
                raise _refuse(f"{r.label} is not a ply of an airfoil region (it meshes the "
                              "plies of one shape: airfoil and nothing else)")
            if self.geo is None:
                self.geo = shape.geo
            elif shape.geo is not self.geo:
                raise _refuse("the section has more than one airfoil region")
            if isinstance(shape, SkinPly):
                key = (shape.x_from, shape.x_to, shape.side)
                segs.setdefault(key, {"plies": []})["plies"].append(
                    (shape.d_out, shape.d_in, pos))
            else:
                webs.setdefault(shape.web, []).append((shape.x_range, pos))
        if len(moves) > 1:
            raise _refuse("its plies are moved differently")
        if moves:
            k, dx, dy = moves.pop()
            self.k, self.d = float(k), np.array([dx, dy])
        self.segments = []
        for (a, b, side), s in segs.items():
            pl = sorted(s["plies"])
            self.segments.append({"from": a, "to": b, "side": side, "plies": pl,
                                  "depths": np.r_[pl[0][0], [p[1] for p in pl]],
                                  "total": pl[-1][1]})
        self.webs = []
        for w in sorted(webs):
            plies = sorted(webs[w])  # by x
            lines = np.r_[plies[0][0][0], [p[0][1] for p in plies]]
            self.webs.append({"lines": lines, "plies": plies})
        self.sides = {}
        for side in ("upper", "lower"):
            on = sorted((s for s in self.segments if s["side"] in (side, "both")),
                        key=lambda s: s["from"])
            self.sides[side] = on
        for end, x in (("leading", 0.0), ("trailing", 1.0)):
            u = self.segment_at("upper", x)
            lo = self.segment_at("lower", x)
            if u is not lo:
                raise _refuse(f"the {end} edge lies between two skin segments (an upper and a "
                              "lower one); give the segment across it side: both")

    def segment_at(self, side: str, x: float) -> dict:
        on = self.sides[side]
        for s in on:
            if s["from"] - 1e-12 <= x <= s["to"] + 1e-12:
                return s
        return on[0] if x < on[0]["from"] else on[-1]

    def unit_x(self, P: np.ndarray) -> np.ndarray:
        """x/c of points in the section axes (the inverse of BladeGeometry.xy)."""
        g = self.geo
        a = math.radians(g.angle_deg)
        return (np.cos(a) * P[..., 0] + np.sin(a) * P[..., 1]) / g.chord + g.pitch_axis

    def cut_line(self, x: float) -> tuple[np.ndarray, np.ndarray]:
        """The line normal to the chord at x/c, in the section axes: (point, direction)."""
        g = self.geo
        p = g.xy(np.array([[x, 0.0], [x, 1.0]]))
        e = p[1] - p[0]
        return p[0], e / np.linalg.norm(e)


def _levels(blade: _Blade, h: float) -> np.ndarray:
    """Depths of the levels: the ply boundaries of every segment, and the sub-layers between."""
    chord = blade.geo.chord
    tol = 1e-9 * chord
    D = np.unique(np.concatenate([s["depths"] for s in blade.segments]))
    merged = [D[0]]
    for d in D[1:]:
        if d - merged[-1] > tol:
            merged.append(d)
    out = [merged[0]]
    for a, b in zip(merged[:-1], merged[1:]):
        n = max(1, int(math.ceil((b - a) / h - 1e-9)))
        out.extend(a + (b - a) * np.arange(1, n + 1) / n)
    out_a = np.asarray(out)
    out_a[0] = 0.0
    return out_a


def _level_chains(blade: _Blade, d: float, h: float) -> tuple[_Chain, _Chain]:
    """The upper (tip -> leading edge) and lower (leading edge -> tip) chains at depth d."""
    from crosssections.geometry import airfoil_inset

    g = blade.geo
    U, L = g.xy(g.upper), g.xy(g.lower)
    if d == 0.0:
        return _Chain(U[::-1], h), _Chain(L, h)
    R, corner = airfoil_inset(U, L, d)
    ks = np.flatnonzero(corner)
    if len(ks) < 2:
        raise _refuse(f"the skin's surface at depth {d:g} has {len(ks)} corners (it needs its "
                      "trailing-edge tip and its leading edge)")
    x = blade.unit_x(R[ks])
    tip, le = int(ks[np.argmax(x)]), int(ks[np.argmin(x)])
    n = len(R)
    R, corner = np.roll(R, -tip, axis=0), np.roll(corner, -tip)
    j = (le - tip) % n
    up, cu = R[: j + 1], corner[: j + 1]
    lo, cl = np.vstack([R[j:], R[:1]]), np.r_[corner[j:], corner[:1]]
    return _Chain(up, h, cu), _Chain(lo, h, cl)


# ----------------------------------------------------------------------------- the mesh
def layered_cells(regions: Sequence[Any], size: float, order: int = 2):
    """The layered mesh of a blade section's ply regions (see the module docstring).

    Returns (x (n, 2), cells (m, 3) or (m, 6) in DOLFINx's node order, region position of
    each cell) in the regions' coordinates."""
    if order not in (1, 2):
        raise MeshError(f"mesh.order is {order}: the layered mesher makes meshes of order 1 "
                        "or 2; give order: 2 (and degree: 3 for cubic elements), or mesher: "
                        "gmsh")
    blade = _Blade(regions)
    h = float(size)
    depths = _levels(blade, h)
    chord = blade.geo.chord
    tol = 1e-9 * chord
    nlev = len(depths)

    # cut lines: (x/c, side, deepest level it bounds, kind)
    cuts: list[tuple[float, str, float, Any]] = []
    for side in ("upper", "lower"):
        on = blade.sides[side]
        for a, b in zip(on[:-1], on[1:]):
            if abs(a["to"] - b["from"]) > 1e-12:
                raise _refuse(f"the {side} skin's segments leave a gap or overlap at x/c = "
                              f"{a['to']:g}")
            cuts.append((a["to"], side, max(a["total"], b["total"]), ("cut", side, a["to"])))
    web_seg = {}
    for w, web in enumerate(blade.webs):
        lo_x, hi_x = float(web["lines"].min()), float(web["lines"].max())
        for side in ("upper", "lower"):
            s = blade.segment_at(side, 0.5 * (lo_x + hi_x))
            if not (s["from"] < lo_x and hi_x < s["to"]):
                raise _refuse(f"web {w} (x/c {lo_x:g} to {hi_x:g}) is not inside one skin "
                              f"segment of the {side} surface")
            web_seg[(w, side)] = s
            for i, x in enumerate(web["lines"]):
                cuts.append((float(x), side, s["total"], ("web", w, i)))
    lines = {c[3]: blade.cut_line(c[0]) for c in cuts}

    # nodes of every level and chain: arc lengths, anchors
    X: list[np.ndarray] = []
    count = 0
    chains: list[dict[str, dict]] = []  # per level: side -> {chain, s, ids, anchors}
    for d in depths:
        up, lo = _level_chains(blade, float(d), h)
        lev: dict[str, dict] = {}
        for side, ch in (("upper", up), ("lower", lo)):
            anchors = {("corner", "start"): 0.0, ("corner", "end"): ch.length}
            for x, cs, dmax, kind in cuts:
                if cs != side or d > dmax + tol:
                    continue
                c0, e = lines[kind]
                s = ch.cross(c0, e)
                if s is None:
                    raise _refuse(f"the cut at x/c = {x:g} does not reach the skin's surface at "
                                  f"depth {d:g} on the {side} side")
                anchors[kind] = s
            order_ = sorted(anchors.items(), key=lambda kv: kv[1])
            svals = [order_[0][1]]
            at = {order_[0][0]: 0}  # anchor -> its node's position in the chain
            for (ka, sa), (kb, sb) in zip(order_[:-1], order_[1:]):
                if sb - sa <= 1e-9 * chord:
                    raise _refuse(f"two cuts meet the {side} skin at depth {d:g} in one point "
                                  f"({ka[0]} and {kb[0]})")
                if ka[0] == "web" and kb[0] == "web" and ka[1] == kb[1]:
                    web = blade.webs[ka[1]]
                    width = abs(web["lines"][ka[2]] - web["lines"][kb[2]]) * chord
                    n = max(1, int(math.ceil(width / h - 1e-9)))
                else:
                    n = max(1, int(math.ceil((sb - sa) / h - 1e-9)))
                svals.extend(sa + (sb - sa) * np.arange(1, n) / n)
                svals.append(sb)
                at[kb] = len(svals) - 1
            lev[side] = {"chain": ch, "s": np.asarray(svals), "anchors": dict(order_),
                         "at": at}
        # node ids: the corners are shared by the two chains
        su, sl = lev["upper"]["s"], lev["lower"]["s"]
        Pu, Pl = up.at(su), lo.at(sl)
        tip = 0.5 * (Pu[0] + Pl[-1])
        le = 0.5 * (Pu[-1] + Pl[0])
        Pu[0], Pl[-1], Pu[-1], Pl[0] = tip, tip, le, le
        nu, nl = len(su), len(sl)
        ids_u = count + np.arange(nu)
        ids_l = np.r_[ids_u[-1], count + nu + np.arange(nl - 2), ids_u[0]]
        X.append(Pu)
        X.append(Pl[1:-1])
        count += nu + nl - 2
        lev["upper"]["ids"], lev["lower"]["ids"] = ids_u, ids_l
        lev["upper"]["X"], lev["lower"]["X"] = Pu, Pl
        chains.append(lev)

    tris: list[tuple[int, int, int]] = []
    owner: list[int] = []
    curved: dict[tuple[int, int], tuple[_Chain, float]] = {}  # chain edges: their midpoints

    def chain_edges(c: dict) -> None:
        ids, s = c["ids"], c["s"]
        for a in range(len(ids) - 1):
            key = (min(ids[a], ids[a + 1]), max(ids[a], ids[a + 1]))
            curved[key] = (c["chain"], 0.5 * (s[a] + s[a + 1]))

    for k in range(nlev):
        for side in ("upper", "lower"):
            chain_edges(chains[k][side])

    def ply_of(seg: dict, d0: float, d1: float) -> int | None:
        if d1 > seg["total"] + tol:
            return None
        for dout, din, pos in seg["plies"]:
            if dout - tol <= d0 and d1 <= din + tol:
                return pos
        raise AssertionError("a band between two levels crosses a ply boundary")

    def zipper(ida: np.ndarray, ta: np.ndarray, idb: np.ndarray, tb: np.ndarray,
               pos: int) -> None:
        """Triangles between an outer row (ids ida at positions ta along it) and an inner row
        (idb, tb: projected on the outer), both from one anchor to the next."""
        i = j = 0
        p, q = len(ida) - 1, len(idb) - 1
        while i < p or j < q:
            if j == q or (i < p and ta[i + 1] <= tb[j + 1]):
                tris.append((ida[i], ida[i + 1], idb[j]))
                i += 1
            else:
                tris.append((ida[i], idb[j + 1], idb[j]))
                j += 1
            owner.append(pos)

    # the skin: strips between neighbouring levels
    extra: list[np.ndarray] = []
    for k in range(nlev - 1):
        d0, d1 = float(depths[k]), float(depths[k + 1])
        # the edge from the outer level's trailing-edge tip to the inner one's, with nodes
        # about a size apart: the two strips on either side zip their rows onto it (a fan from
        # the inner tip alone makes slivers as long as the tips are apart)
        pk = chains[k]["upper"]["X"][0]
        pk1 = chains[k + 1]["upper"]["X"][0]
        nm = max(0, int(math.ceil(np.linalg.norm(pk1 - pk) / h - 1e-9)) - 1)
        medial_ids = count + np.arange(nm)  # from the outer tip towards the inner
        medial_x = pk + (pk1 - pk) * (np.arange(1, nm + 1) / (nm + 1))[:, None]
        medial_used = False
        for side in ("upper", "lower"):
            A, B = chains[k][side], chains[k + 1][side]
            common = [kind for kind in A["anchors"] if kind in B["anchors"]]
            oa = sorted(common, key=lambda q: A["anchors"][q])
            ob = sorted(common, key=lambda q: B["anchors"][q])
            if oa != ob:
                raise _refuse(f"the cuts cross between depths {d0:g} and {d1:g}")
            ia = [A["at"][q] for q in oa]
            ib = [B["at"][q] for q in oa]
            tau_b = A["chain"].project(B["X"])
            tau_m = A["chain"].project(medial_x) if nm else np.zeros(0)
            for t in range(len(oa) - 1):
                a0, a1, b0, b1 = ia[t], ia[t + 1], ib[t], ib[t + 1]
                smid = 0.5 * (A["s"][a0] + A["s"][a1])
                xm = float(blade.unit_x(A["chain"].at(smid)))
                pos = ply_of(blade.segment_at(side, xm), d0, d1)
                if pos is None:
                    continue
                ida, ta = A["ids"][a0:a1 + 1], A["s"][a0:a1 + 1]
                idb, tb = B["ids"][b0:b1 + 1], tau_b[b0:b1 + 1].copy()
                tb[0], tb[-1] = ta[0], ta[-1]
                if nm and side == "upper" and a0 == 0:  # the strip starts at the tip
                    # (p_k, a_1, q_1) first: the tip p_k is on the line of the medial nodes
                    tris.append((ida[0], ida[1], medial_ids[0]))
                    owner.append(pos)
                    idb = np.r_[medial_ids, idb]
                    tb = np.r_[tau_m, tau_b[b0:b1 + 1]]
                    tb[-1] = ta[-1]
                    ida, ta = ida[1:], ta[1:]
                    medial_used = True
                elif nm and side == "lower" and a1 == len(A["s"]) - 1:  # it ends at the tip
                    idb = np.r_[idb, medial_ids[::-1]]
                    tb = np.r_[tau_b[b0:b1 + 1], tau_m[::-1]]
                    tb[0], tb[-1] = ta[0], ta[-2]
                    zipper(ida[:-1], ta[:-1], idb, tb, pos)
                    tris.append((ida[-2], ida[-1], medial_ids[0]))
                    owner.append(pos)
                    medial_used = True
                    continue
                zipper(ida, ta, idb, tb, pos)
        if nm and medial_used:
            extra.append(medial_x)
            count += nm

    # the webs: a grid between the inner skin surfaces
    for w, web in enumerate(blade.webs):
        ends = {}
        for side in ("upper", "lower"):
            dk = web_seg[(w, side)]["total"]
            k = int(np.argmin(np.abs(depths - dk)))
            c = chains[k][side]
            m = len(web["lines"]) - 1
            i0, i1 = c["at"][("web", w, 0)], c["at"][("web", w, m)]
            lo_i, hi_i = min(i0, i1), max(i0, i1)
            ids = c["ids"][lo_i:hi_i + 1]
            P = c["X"][lo_i:hi_i + 1]
            o = np.argsort(blade.unit_x(P))
            ends[side] = (ids[o], P[o])
        (il, Pl), (iu, Pu) = ends["lower"], ends["upper"]
        if len(il) != len(iu):
            raise _refuse(f"web {w}'s columns do not pair")
        height = float(np.max(np.linalg.norm(Pu - Pl, axis=1)))
        nh = max(1, int(math.ceil(height / h - 1e-9)))
        t = np.arange(1, nh) / nh
        inner = Pl[:, None, :] + t[None, :, None] * (Pu - Pl)[:, None, :]  # (cols, nh-1, 2)
        grid = np.empty((len(il), nh + 1), dtype=np.int64)
        grid[:, 0], grid[:, -1] = il, iu
        grid[:, 1:-1] = count + np.arange(len(il) * (nh - 1)).reshape(len(il), nh - 1)
        count += len(il) * (nh - 1)
        extra.append(inner.reshape(-1, 2))
        xm = blade.unit_x(0.5 * (Pl[:-1] + Pl[1:]))
        for jc in range(len(il) - 1):
            pos = next(p for (xa, xb), p in web["plies"] if xa - 1e-12 <= xm[jc] <= xb + 1e-12)
            for r in range(nh):
                a, b = grid[jc, r], grid[jc + 1, r]
                c_, d_ = grid[jc + 1, r + 1], grid[jc, r + 1]
                tris.append((a, b, c_))
                tris.append((a, c_, d_))
                owner.extend([pos, pos])

    x = np.vstack(X + extra)
    cells = np.asarray(tris, dtype=np.int64)
    own = np.asarray(owner, dtype=np.int32)
    # every cell is counterclockwise by construction: none may be folded or degenerate
    p0, p1, p2 = x[cells[:, 0]], x[cells[:, 1]], x[cells[:, 2]]
    area = 0.5 * ((p1[:, 0] - p0[:, 0]) * (p2[:, 1] - p0[:, 1])
                  - (p1[:, 1] - p0[:, 1]) * (p2[:, 0] - p0[:, 0]))
    bad = area <= 1e-10 * h * h
    if np.any(bad):
        raise _refuse(f"{int(np.count_nonzero(bad))} of its {len(cells)} cells would be folded "
                      "or degenerate")
    used = np.unique(cells)
    remap = -np.ones(len(x), dtype=np.int64)
    remap[used] = np.arange(len(used))
    x = x[used]
    cells = remap[cells]
    if order == 2:
        cells, x = _quadratic(cells, x, remap, curved)
    return blade.k * x + blade.d, cells, own


def _quadratic(cells: np.ndarray, x: np.ndarray, remap: np.ndarray,
               curved: dict[tuple[int, int], tuple[_Chain, float]]):
    """Six-node cells (DOLFINx order: the vertices, then the midpoints of the edges opposite
    vertex 0, 1, 2); an edge along a level gets its midpoint on the level's spline."""
    n0 = len(x)
    edges = np.vstack([cells[:, [1, 2]], cells[:, [0, 2]], cells[:, [0, 1]]])
    edges.sort(axis=1)
    code = edges[:, 0] * n0 + edges[:, 1]
    uniq, inv = np.unique(code, return_inverse=True)
    inv = inv.reshape(-1)
    mid = 0.5 * (x[uniq // n0] + x[uniq % n0])
    by_chain: dict[int, tuple[_Chain, list, list]] = {}
    for (a, b), (ch, s) in curved.items():
        ra, rb = remap[a], remap[b]
        if ra >= 0 and rb >= 0:
            e = by_chain.setdefault(id(ch), (ch, [], []))
            e[1].append(min(ra, rb) * n0 + max(ra, rb))
            e[2].append(s)
    for ch, codes, svals in by_chain.values():
        i = np.searchsorted(uniq, codes)
        ok = (i < len(uniq)) & (uniq[np.minimum(i, len(uniq) - 1)] == codes)
        mid[i[ok]] = ch.at(np.asarray(svals)[ok])
    n = len(cells)
    m = inv.reshape(3, n).T + len(x)
    return np.hstack([cells, m]), np.vstack([x, mid])
