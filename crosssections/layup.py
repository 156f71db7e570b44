"""Ply layups of thin-walled composite regions: stacking, per-cell ply axes, mitred corners.

A layup is a list of plies ``[{"material", "thickness", "angle"}, ...]`` stacked from a wall's
outer surface inward (issue 4). In each ply, with t the wall tangent along a contour that runs
counterclockwise about d3 in the (s1, s2) plane,

    axis 1 = cos(a) d3 + sin(a) t,   axis 2 = -sin(a) d3 + cos(a) t,   axis 3 = d3 x t,

(:func:`crosssections.materials.fibre_axes`), so axis 3 is the inward normal. A ``wall`` polyline
is its own contour: t runs along its points and its plies stack from that line towards d3 x t.

Every ply of every wall becomes one meshed region (a :class:`~crosssections.spec.Region` with
the ply's material, its angle as ``fibre_angle`` and a ``tangent`` field giving t at any point),
so the mesh tags, materials and plots of the foundation apply unchanged.

Corners. Where two walls meet (the corners of a box, the vertices of a wall polyline), their
plies meet on the mitre: the line from the outer corner to the inner corner (the corner's
diagonal), each side keeping its own wall's axes, as VABS models the corners of a box. A ply at
depth d of a wall from corner a to corner b is the quadrilateral between the points at depth d
and d + t_ply on the two mitres.

Shapes that take a layup: ``box`` (``center``, outer ``width`` along s1 and ``height`` along s2,
optional ``angle_deg``; one ``layup`` or ``layups`` per wall ``top``, ``bottom``, ``left``,
``right``), ``hollow_circle`` (``center``, outer ``radius``), ``wall`` (``points``, optional
``closed``) and the blade sections of :mod:`crosssections.blade`. A layup is given inline or as
the name of an entry of the spec's top-level ``layups`` mapping.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import field
from typing import Any

import numpy as np

from crosssections.errors import GeometryError
from crosssections.geometry import Ellipse, Polygon, Shape, _pos, _pt, check_simple_polygon
from crosssections.lean import dataclass


# ------------------------------------------------------------------------------------ plies
@dataclass(frozen=True)
class Ply:
    """One ply: material name, thickness (length) and fibre angle (degrees)."""

    material: str
    thickness: float
    angle: float = 0.0


Layup = tuple[Ply, ...]


def plies_of(plies: Sequence[Any]) -> Layup:
    """The plies of a parsed layup (:class:`crosssections.schema.spec_layups.Ply` values)."""
    return tuple(Ply(material=p.material, thickness=p.thickness, angle=p.angle_deg)
                 for p in plies)


def resolve_layup(value: Any, named: Mapping[str, Layup]) -> Layup:
    """A parsed layup: the name of an entry of the spec's ``layups`` (checked by the schema),
    or its plies."""
    return named[value] if isinstance(value, str) else plies_of(value)


def depths(layup: Layup) -> np.ndarray:
    """Ply boundaries measured from the outer surface: (0, t1, t1 + t2, ..., total)."""
    return np.concatenate([[0.0], np.cumsum([p.thickness for p in layup])])


# --------------------------------------------------------------------------- tangent fields
@dataclass(frozen=True)
class ConstantTangent:
    """A straight wall: the same tangent everywhere."""

    t: tuple[float, float]
    #: whether t varies inside a mesh cell (then the analysis samples the ply axes at the
    #: quadrature points instead of the cell midpoints)
    varies_within_cells = False

    def __call__(self, pts: np.ndarray) -> np.ndarray:
        return np.tile(np.asarray(self.t, dtype=float), (len(pts), 1))


@dataclass(frozen=True)
class CircularTangent:
    """A circular wall about ``center``: t runs counterclockwise."""

    center: tuple[float, float]
    varies_within_cells = True

    def __call__(self, pts: np.ndarray) -> np.ndarray:
        r = np.asarray(pts, dtype=float) - np.asarray(self.center)
        t = np.c_[-r[:, 1], r[:, 0]]
        return t / np.linalg.norm(t, axis=1)[:, None]


@dataclass(frozen=True)
class PolylineTangent:
    """A wall following a polyline contour: t of the contour's segment nearest to the point.

    ``points`` run counterclockwise (closed contours) or along the wall (open ones). The
    nearest segment is found among those owning the 8 nearest of 8 samples per segment (a
    k-d tree): exact for points within a wall thickness of the contour, which ply cells are.
    """

    points: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    closed: bool = True
    #: piecewise constant along the contour: a cell's midpoint gives its segment's tangent
    #: (sampling at quadrature points changes only the few cells across segment ends)
    varies_within_cells = False

    def __call__(self, pts: np.ndarray) -> np.ndarray:
        P = np.asarray(self.points, dtype=float)
        A = P if self.closed else P[:-1]
        B = np.roll(P, -1, axis=0) if self.closed else P[1:]
        d = B - A
        L2 = (d**2).sum(axis=1)
        q = np.asarray(pts, dtype=float)
        from scipy.spatial import cKDTree

        # candidates: the segments owning the 8 nearest of 8 samples per segment, then the
        # exact point-segment distance among them
        k = 8
        sam = (A[:, None, :] + np.linspace(0.0, 1.0, k)[None, :, None] * d[:, None, :])
        owner = np.repeat(np.arange(len(A)), k)
        _, idx = cKDTree(sam.reshape(-1, 2)).query(q, k=min(8, len(owner)))
        cand = owner[np.atleast_2d(idx).reshape(len(q), -1)]
        Ac, dc, Lc = A[cand], d[cand], L2[cand]
        s_ = np.clip(((q[:, None, :] - Ac) * dc).sum(-1) / Lc, 0.0, 1.0)
        dist = ((q[:, None, :] - (Ac + s_[..., None] * dc)) ** 2).sum(-1)
        j = cand[np.arange(len(q)), np.argmin(dist, axis=1)]
        return d[j] / np.sqrt(L2[j])[:, None]


# ------------------------------------------------------------------------------ ply pieces
@dataclass(frozen=True)
class PlyPiece:
    """One meshed piece of one ply: its shape, ply, wall tangent field and a label."""

    shape: Shape
    ply: Ply
    tangent: Any
    label: str


@dataclass(frozen=True)
class PlyPolygon(Polygon):
    """A ply piece of a wall: a polygon that knows the wall's re-entrant corners among its
    vertices (the mesh grades towards them, where the warping is singular)."""

    corners: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))

    def reentrant_corners(self) -> np.ndarray:
        return self.corners


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def _normal(t: np.ndarray) -> np.ndarray:
    """d3 x t (in-plane)."""
    return np.array([-t[1], t[0]])


def mitre_vectors(points: np.ndarray, closed: bool) -> np.ndarray:
    """At each vertex, m with m . n = 1 for the normals n = d3 x t of the adjacent segments:
    the point at depth d on the mitre is p + d m. Open ends get the segment's normal."""
    P = np.asarray(points, dtype=float)
    n = len(P)
    segs = (np.roll(P, -1, axis=0) - P) if closed else (P[1:] - P[:-1])
    N = np.array([_normal(_unit(s)) for s in segs])
    M = np.empty((n, 2))
    for i in range(n):
        if closed:
            na, nb = N[i - 1], N[i]
        else:
            na = N[i - 1] if i > 0 else N[0]
            nb = N[i] if i < n - 1 else N[-1]
        c = 1.0 + float(na @ nb)
        if c < 1e-6:
            raise GeometryError(f"the wall turns back on itself at vertex {i} ({P[i].tolist()})")
        M[i] = (na + nb) / c
    return M


def polyline_wall_pieces(owner: str, points: np.ndarray, layup: Layup, closed: bool = False,
                         segment_layups: Sequence[Layup] | None = None,
                         segment_names: Sequence[str] | None = None) -> list[PlyPiece]:
    """Ply pieces of a wall along a polyline (outer surface), plies stacked towards d3 x t.

    With ``segment_layups`` each segment has its own layup (its own thickness), and the mitre
    at a vertex runs from the outer corner to the inner corner of the two adjacent walls.
    """
    P = np.asarray(points, dtype=float)
    nseg = len(P) if closed else len(P) - 1
    lay = list(segment_layups) if segment_layups is not None else [layup] * nseg
    names = list(segment_names) if segment_names is not None else [f"segment {j}"
                                                                    for j in range(nseg)]
    T = np.array([depths(L)[-1] for L in lay])
    segs = [(P[j], P[(j + 1) % len(P)]) for j in range(nseg)]
    tang = [_unit(b - a) for a, b in segs]
    nrm = [_normal(t) for t in tang]

    def inner_corner(i: int) -> np.ndarray:
        """The inner corner at vertex i: offset lines of the adjacent segments at their own
        thicknesses intersect there (an open end: the segment's own normal offset)."""
        a = (i - 1) % nseg if (closed or i > 0) else None
        b = i if (closed or i < nseg) else None
        if a is None:
            return P[i] + T[b] * nrm[b]
        if b is None:
            return P[i] + T[a] * nrm[a]
        na, nb = nrm[a], nrm[b]
        Mtx = np.array([na, nb])
        if abs(np.linalg.det(Mtx)) < 1e-9:  # collinear segments: no corner
            if abs(T[a] - T[b]) > 1e-12 * max(T[a], T[b]):
                raise GeometryError(f"{owner}: collinear walls of different thickness meet at "
                                    f"{P[i].tolist()}; merge them or add a corner")
            return P[i] + T[a] * na
        rhs = np.array([na @ P[i] + T[a], nb @ P[i] + T[b]])
        return np.linalg.solve(Mtx, rhs)

    nv = len(P)
    inner = [inner_corner(i) for i in range(nv)]
    # re-entrant corners of the wall: where it turns by more than 20 degrees, the inner corner
    # when it turns towards its plies, else the outer one
    reent = []
    for i in range(nv):
        a = (i - 1) % nseg if (closed or i > 0) else None
        b = i if (closed or i < nseg) else None
        if a is None or b is None:
            continue
        turn = math.atan2(tang[a][0] * tang[b][1] - tang[a][1] * tang[b][0],
                          float(tang[a] @ tang[b]))
        if abs(turn) > math.radians(20.0):
            reent.append(inner[i] if turn > 0 else P[i])
    reent = np.array(reent).reshape(-1, 2)
    pieces: list[PlyPiece] = []
    for j, (a, b) in enumerate(segs):
        ia, ib = j, (j + 1) % nv
        d = depths(lay[j])
        Ta = T[j]
        for k, ply in enumerate(lay[j]):
            def at(v, p, dd, Ta=Ta):
                return p + (dd / Ta) * (inner[v] - p)

            quad = np.array([at(ia, a, d[k]), at(ib, b, d[k]), at(ib, b, d[k + 1]),
                             at(ia, a, d[k + 1])])
            label = f"{owner} {names[j]} ply {k} ({ply.material}, {ply.angle:g} deg)"
            try:
                pg = Polygon.make(label, quad)
                mine = [c for c in reent if np.min(np.abs(pg.points - c).sum(axis=1))
                        <= 1e-12 * (1.0 + np.abs(c).sum())]
                shape = PlyPolygon(points=pg.points, holes=(),
                                   corners=np.array(mine).reshape(-1, 2))
            except GeometryError as e:
                raise GeometryError(f"{owner}: the plies of {names[j]} do not fit between its "
                                    f"corners (the walls are too thick for its length): {e}") from e
            pieces.append(PlyPiece(shape=shape, ply=ply, tangent=ConstantTangent(
                (float(tang[j][0]), float(tang[j][1]))), label=label))
    return pieces


def box_pieces(owner: str, width, height, layups: Mapping[str, Layup], center=(0.0, 0.0),
               angle_deg: float = 0.0) -> list[PlyPiece]:
    """A box of outer ``width`` (s1) x ``height`` (s2) with a layup per wall (mitred corners)."""
    w, h = _pos(owner, "width", width), _pos(owner, "height", height)
    c = np.asarray(_pt(owner, "center", center))
    T = {k: depths(v)[-1] for k, v in layups.items()}
    if T["left"] + T["right"] >= w:
        raise GeometryError(f"{owner}: the left and right walls ({T['left']:g} + {T['right']:g})"
                            f" must be thinner than the width {w:g}")
    if T["top"] + T["bottom"] >= h:
        raise GeometryError(f"{owner}: the top and bottom walls ({T['top']:g} + {T['bottom']:g})"
                            f" must be thinner than the height {h:g}")
    a = math.radians(float(angle_deg))
    R = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
    corners = np.array([[-w / 2, -h / 2], [w / 2, -h / 2], [w / 2, h / 2], [-w / 2, h / 2]])
    P = corners @ R.T + c
    order = ("bottom", "right", "top", "left")  # counterclockwise from the lower left corner
    return polyline_wall_pieces(owner, P, layups["bottom"], closed=True,
                                segment_layups=[layups[k] for k in order],
                                segment_names=[f"{k} wall" for k in order])


def hollow_circle_pieces(owner: str, radius, layup: Layup, center=(0.0, 0.0)) -> list[PlyPiece]:
    """Concentric annular plies of a tube of outer ``radius``; t runs counterclockwise."""
    R = _pos(owner, "radius", radius)
    c = _pt(owner, "center", center)
    d = depths(layup)
    if d[-1] >= R:
        raise GeometryError(f"{owner}: the layup ({d[-1]:g} thick) must be thinner than the "
                            f"radius {R:g}")
    out = []
    for k, ply in enumerate(layup):
        ro, ri = R - d[k], R - d[k + 1]
        label = f"{owner} ply {k} ({ply.material}, {ply.angle:g} deg)"
        out.append(PlyPiece(shape=Ellipse(center=c, a=ro, b=ro, inner=(ri, ri)), ply=ply,
                            tangent=CircularTangent(c), label=label))
    return out


# ------------------------------------------------------------------------ spec expansion
_WALLS = ("top", "bottom", "left", "right")


def region_pieces(owner: str, r: Any, named: Mapping[str, Layup]) -> list[PlyPiece]:
    """The ply pieces of a parsed box, tube or wall region of the spec (with a layup, or a
    wall of one material: :mod:`crosssections.schema.spec_layups`; airfoils are
    :func:`crosssections.blade.blade_pieces`). ``named``: the spec's layups by name; ``owner``
    names the region in the pieces' labels and in errors."""
    from crosssections.schema import spec_layups as sl

    def lay(v: Any) -> Layup:
        return resolve_layup(v, named)

    if isinstance(r, sl.BoxLayupRegion):
        if r.layups is not None:
            per = {k: lay(getattr(r.layups, k)) for k in _WALLS}
        else:
            one = lay(r.layup)
            per = dict.fromkeys(_WALLS, one)
        return box_pieces(owner, r.width, r.height, per, r.center, r.angle_deg)
    if isinstance(r, sl.HollowCircleLayupRegion):
        return hollow_circle_pieces(owner, r.radius, lay(r.layup), r.center)
    if not isinstance(r, sl.WallRegion | sl.WallLayupRegion):
        raise TypeError(f"region_pieces: not a layup region: {r!r}")
    per_segment = None
    if isinstance(r, sl.WallRegion):
        layup = (Ply(material=r.material, thickness=r.thickness, angle=r.fibre_angle_deg),)
    elif r.layups is not None:
        per_segment = [lay(v) for v in r.layups]
        layup = per_segment[0]
    else:
        layup = lay(r.layup)
    P = np.asarray(r.points, dtype=float)
    if r.closed:
        P = check_simple_polygon(owner, P, "wall")
    elif np.any(np.linalg.norm(np.diff(P, axis=0), axis=1) <= 1e-12 * np.ptp(P, axis=0).max()):
        raise GeometryError(f"{owner}: wall points repeat a point")
    if r.closed and len(P) != len(r.points) and per_segment:
        per_segment = per_segment[: len(P)]  # an explicitly closed ring lost its last point
    return polyline_wall_pieces(owner, P, layup, closed=r.closed, segment_layups=per_segment)
