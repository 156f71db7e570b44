"""Reference centrelines of the solid: the rod's curves and triads (:mod:`rodfem.geometry`) with
what the 3D sweep needs on top -- UFL frame and point, the gmsh sweep, and the arc-length inverse.

The section frame at arc length ``s`` is the rod's reference triad ``(D1, D2, D3)`` (DEVELOPERS.md:
the section axes s1, s2 are the rod's d1, d2 and d3 = s1 x s2 is the rod axis, the unit tangent),
taken from the rod's :class:`rodfem.geometry.ReferenceTriad` itself, so the solid's frame is the
rod's by construction (the same transport rules, default ``d1`` and pretwist). A point of the
section with section coordinates ``(s1, s2)`` at station ``s`` sits at
``X = R(s) + s1 D1(s) + s2 D2(s)``.

- :class:`StraightCenterline` (``{kind: straight, start, end}``) and :class:`ArcCenterline`
  (``{kind: arc, radius, angle_deg, start, tangent, normal}``, the arc turning about the binormal
  ``b = tangent x normal``, centre ``start + radius * normal``) without pretwist are exact OCC
  sweeps (an extrusion, a revolution), with closed-form UFL frames and arc-length inverses;
- :class:`MappedCenterline` (helix, points, and every pretwisted centreline): the section is swept
  along a straight reference prism and the mesh nodes are mapped onto the curve.

:func:`centerline_from_scene` builds the centreline of a scene's ``rod`` block through
:func:`rodfem.geometry.triad_from_rod_block` (the rods' parser; this module does not import the
scene module).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import field

import ufl

import numpy as np

from crosssections.lean import dataclass
from rodfem.errors import GeometryError
from rodfem.geometry import Arc, ReferenceTriad, Straight, triad_from_rod_block
from rodfem.geometry import Centerline as _Curve
from rodfem.rotations import skew
from rodfem.solid.errors import SolidInputError, SolidUnsupportedError

__all__ = ["Centerline", "StraightCenterline", "ArcCenterline", "MappedCenterline",
           "centerline_from_scene"]


def _solid_input(fn, *args, **kwargs):
    """Call ``fn``; the rod geometry's errors become :class:`SolidInputError`."""
    try:
        return fn(*args, **kwargs)
    except GeometryError as e:
        raise SolidInputError(str(e)) from e


def _straight_arclength(curve: Straight, x) -> np.ndarray:
    return (np.asarray(x)[:, :3] - np.asarray(curve.start, dtype=float)) @ curve._F0[:, 2]


def _arc_arclength(curve: Arc, x) -> np.ndarray:
    centre = np.asarray(curve.start, dtype=float) + curve.radius * curve._n0
    r = np.asarray(x)[:, :3] - centre
    phi = np.mod(np.arctan2(r @ curve._t0, -(r @ curve._n0)), 2.0 * math.pi)
    # the gap of the circle beyond the arc: split it between the two ends
    angle = curve.angle
    phi = np.where(phi > angle + 0.5 * (2.0 * math.pi - angle), phi - 2.0 * math.pi, phi)
    return curve.radius * phi


@dataclass(frozen=True)
class Centerline:
    """Base of the solid's centrelines: a rod reference triad, and the sweep of a section along it.

    Subclasses set :attr:`reference` (the rod's :class:`rodfem.geometry.ReferenceTriad`).
    """

    reference: ReferenceTriad = field(init=False, repr=False)

    #: the sweep is a straight reference prism whose mesh nodes are mapped onto the curve
    mapped = False

    @property
    def curve(self) -> _Curve:
        """The rod's curve."""
        return self.reference.curve

    @property
    def length(self) -> float:
        return float(self.reference.curve.length)

    def point(self, s: float) -> np.ndarray:
        """Reference position R(s) (3,)."""
        return self.curve.position(np.atleast_1d(float(s)))[0]

    def frame(self, s: float) -> np.ndarray:
        """Reference triad at s: 3x3 with columns D1, D2, D3."""
        return self.frames(np.atleast_1d(float(s)))[0]

    def points(self, s) -> np.ndarray:
        """R(s) at each of ``s``: (n, 3)."""
        return self.curve.position(np.atleast_1d(np.asarray(s, dtype=float)))

    def frames(self, s) -> np.ndarray:
        """Triads at each of ``s``: (n, 3, 3), columns D1, D2, D3."""
        return self.reference.frame(np.atleast_1d(np.asarray(s, dtype=float)))

    def darboux(self, s) -> np.ndarray:
        """The spatial Darboux vector of the triad, D_i' = omega x D_i: the curve's plus the
        pretwist rate about D3 (source 000 10.2.3, 10.2.7): (n, 3)."""
        s = np.atleast_1d(np.asarray(s, dtype=float))
        return np.einsum("nij,nj->ni", self.frames(s), self.reference.intrinsic_curvature(s))

    def intrinsic_curvature(self, s) -> np.ndarray:
        """nu0 of the triad in section components (the rod's Darboux vector plus the pretwist
        rate, source 001 (6.2)-(6.3)): (n, 3)."""
        return self.reference.intrinsic_curvature(s)

    def arclength(self, x: np.ndarray) -> np.ndarray:
        """Arc length s of the section plane through each point of ``x`` (n, 3)."""
        raise NotImplementedError

    def ufl_frame(self, x) -> ufl.core.expr.Expr:
        """The triad of the section through the spatial coordinate ``x`` as a UFL 3x3 matrix."""
        raise NotImplementedError

    def ufl_point(self, x) -> ufl.core.expr.Expr:
        """The centreline point R(s) of the section through ``x`` (UFL 3-vector)."""
        raise NotImplementedError

    def sweep(self, occ, dim_tags, s0: float, s1: float, heights: list[float]):
        """Extrude the surfaces ``dim_tags`` lying in the section plane at s0 to s1 (gmsh OCC),
        with mesh layers ending at the cumulative normalised ``heights``."""
        raise NotImplementedError

    def placement(self) -> list[float]:
        """The gmsh affine map (12 entries, by row) from section coordinates (x, y) to s = 0."""
        frame = self.frame(0.0)
        origin = self.point(0.0)
        rows = []
        for i in range(3):
            rows += [frame[i, 0], frame[i, 1], frame[i, 2], origin[i]]
        return rows


@dataclass(frozen=True)
class StraightCenterline(Centerline):
    """A straight centreline from ``start`` to ``end`` with section axis ``d1`` (the rod's
    :class:`rodfem.geometry.Straight`)."""

    start: tuple[float, float, float]
    end: tuple[float, float, float]
    d1: tuple[float, float, float] | None = None

    def __post_init__(self):
        a, b = np.asarray(self.start, dtype=float), np.asarray(self.end, dtype=float)
        if a.shape != (3,) or b.shape != (3,):
            raise SolidInputError("rod.centerline start and end must be lists of 3 numbers")
        curve = _solid_input(Straight, tuple(a), tuple(b), self.d1)
        object.__setattr__(self, "reference", ReferenceTriad(curve))

    def frames(self, s):
        return self.curve.triad(np.atleast_1d(np.asarray(s, dtype=float)))

    def arclength(self, x):
        return _straight_arclength(self.curve, x)

    def ufl_frame(self, x):
        return ufl.as_matrix(self.curve._F0.tolist())

    def ufl_point(self, x):
        a = ufl.as_vector(list(map(float, self.start)))
        t = ufl.as_vector(self.curve._F0[:, 2].tolist())
        return a + ufl.dot(x - a, t) * t

    def sweep(self, occ, dim_tags, s0, s1, heights):
        d = (s1 - s0) * self.curve._F0[:, 2]
        return occ.extrude(dim_tags, *d, numElements=[1] * len(heights), heights=heights,
                           recombine=False)


@dataclass(frozen=True)
class ArcCenterline(Centerline):
    """A circular arc: ``radius``, ``angle_deg`` (below 360: a revolution), ``start``, unit
    ``tangent`` and ``normal`` (the rod's :class:`rodfem.geometry.Arc`)."""

    radius: float
    angle_deg: float
    start: tuple[float, float, float] = (0.0, 0.0, 0.0)
    tangent: tuple[float, float, float] = (1.0, 0.0, 0.0)
    normal: tuple[float, float, float] = (0.0, 1.0, 0.0)
    d1: tuple[float, float, float] | None = None

    def __post_init__(self):
        if not (self.radius > 0.0):
            raise SolidInputError(f"arc radius must be positive, got {self.radius}")
        _check_arc_angle(self.angle_deg)
        curve = _solid_input(Arc, float(self.radius), math.radians(self.angle_deg),
                             tuple(map(float, self.start)), tuple(map(float, self.tangent)),
                             tuple(map(float, self.normal)), self.d1)
        object.__setattr__(self, "reference", ReferenceTriad(curve))

    @property
    def _centre(self) -> np.ndarray:
        return np.asarray(self.curve.start, dtype=float) + self.radius * self.curve._n0

    def frames(self, s):
        return self.curve.triad(np.atleast_1d(np.asarray(s, dtype=float)))

    def arclength(self, x):
        return _arc_arclength(self.curve, x)

    def _ufl_radial(self, x):
        centre = ufl.as_vector(self._centre.tolist())
        a = ufl.as_vector(self.curve._b.tolist())
        r = x - centre
        rp = r - ufl.dot(r, a) * a
        return rp / ufl.sqrt(ufl.dot(rp, rp))

    def ufl_point(self, x):
        return ufl.as_vector(self._centre.tolist()) + self.radius * self._ufl_radial(x)

    def ufl_frame(self, x):
        # the start frame turned about the binormal a by the angle of the radial direction:
        # cos I + sin skew(a) + (1 - cos) a a^T (Rodrigues)
        a = ufl.as_vector(self.curve._b.tolist())
        e0 = ufl.as_vector((-self.curve._n0).tolist())
        er = self._ufl_radial(x)
        cos = ufl.dot(er, e0)
        sin = ufl.dot(ufl.cross(e0, er), a)
        rot = cos * ufl.Identity(3) + sin * skew(a) + (1.0 - cos) * ufl.outer(a, a)
        return rot * ufl.as_matrix(self.curve._F0.tolist())

    def sweep(self, occ, dim_tags, s0, s1, heights):
        return occ.revolve(dim_tags, *self._centre, *self.curve._b, (s1 - s0) / self.radius,
                           numElements=[1] * len(heights), heights=heights, recombine=False)


def _check_arc_angle(angle_deg: float) -> None:
    if not (0.0 < angle_deg < 360.0):
        raise SolidInputError(f"arc angle_deg must lie in (0, 360) for the solid, got {angle_deg}")


@dataclass(frozen=True, eq=False)
class MappedCenterline(Centerline):
    """A centreline given by a rod reference triad (helix, points, any pretwisted curve).

    The section is swept along a straight reference prism (section in the (x, y) plane, arc
    length along z) and the mesh nodes are then mapped to ``X = R(z) + x D1(z) + y D2(z)``: every
    node, P2 nodes included, lies on the true solid, and every station face stays planar.

    Args:
        triad: the rod's reference triad.
        inverse: ``x (n, 3) -> s (n,)``, the arc length of the section plane through each point
            (default: closed forms for straight and arc curves, else Newton on
            ``(X - R(s)) . D3(s) = 0``).
    """

    triad: ReferenceTriad
    inverse: Callable | None = None
    mapped = True

    def __post_init__(self):
        if not self.triad.curve.length > 0:
            raise SolidInputError(f"centreline {self.name}: the length must be positive")
        object.__setattr__(self, "reference", self.triad)

    @property
    def name(self) -> str:
        return type(self.triad.curve).__name__.lower()

    def placement(self):
        return [1.0, 0, 0, 0, 0, 1.0, 0, 0, 0, 0, 1.0, 0]

    def sweep(self, occ, dim_tags, s0, s1, heights):
        return occ.extrude(dim_tags, 0.0, 0.0, s1 - s0, numElements=[1] * len(heights),
                           heights=heights, recombine=False)

    def map_points(self, x: np.ndarray) -> np.ndarray:
        """Reference-prism coordinates (x, y, s) -> points of the solid."""
        x = np.asarray(x, dtype=float)
        F = self.frames(x[:, 2])
        return self.points(x[:, 2]) + F[:, :, 0] * x[:, :1] + F[:, :, 1] * x[:, 1:2]

    def arclength(self, x):
        """Arc length of the section plane through each point (see ``inverse``)."""
        if self.inverse is not None:
            return self.inverse(x)
        if isinstance(self.curve, Straight):
            return _straight_arclength(self.curve, x)
        if isinstance(self.curve, Arc):
            return _arc_arclength(self.curve, x)
        X = np.asarray(x, dtype=float)[:, :3]
        L = self.length
        ns = 400
        grid = np.linspace(0.0, L, ns + 1)
        P = self.points(grid)
        s = np.empty(len(X))
        for i in range(0, len(X), 4096):
            d = ((X[i:i + 4096, None, :] - P[None, :, :]) ** 2).sum(axis=2)
            s[i:i + 4096] = grid[np.argmin(d, axis=1)]
        h = 1e-5 * L
        for _ in range(30):
            R = self.points(s)
            T = self.frames(s)[:, :, 2]
            dT = (self.frames(np.minimum(s + h, L))[:, :, 2]
                  - self.frames(np.maximum(s - h, 0.0))[:, :, 2]) / (
                      np.minimum(s + h, L) - np.maximum(s - h, 0.0))[:, None]
            g = np.einsum("ij,ij->i", X - R, T)
            dg = -1.0 + np.einsum("ij,ij->i", X - R, dT)
            step = g / dg
            s = np.clip(s - step, 0.0, L)
            if np.abs(step).max() < 1e-14 * L:
                break
        return s

    def ufl_frame(self, x):
        raise SolidUnsupportedError("a mapped centreline's frame is a mesh field: use "
                                    "rodfem.solid.model.frame_fields")

    def ufl_point(self, x):
        raise SolidUnsupportedError("a mapped centreline's point is a mesh field: use "
                                    "rodfem.solid.model.frame_fields")


def centerline_from_scene(rod: dict) -> Centerline:
    """Build the centreline of a scene's ``rod`` block (issue 3 keys), with its pretwist.

    The rod's triad (:func:`rodfem.geometry.triad_from_rod_block`; its errors become
    :class:`SolidInputError`). Straight and arc centrelines without pretwist are exact OCC
    sweeps; helix and points centrelines and every pretwisted one are mapped sweeps along that
    triad, so the solid's frame is the rod's. Arcs must turn by less than 360 degrees.
    """
    if not isinstance(rod, dict) or "centerline" not in rod:
        raise SolidInputError("scene: rod.centerline is required")
    triad = _solid_input(triad_from_rod_block, rod)
    curve = triad.curve
    if isinstance(curve, Arc):
        _check_arc_angle(math.degrees(curve.angle))
    twisted = triad.twist0 != 0.0 or triad.twist1 != 0.0
    if isinstance(curve, Straight) and not twisted:
        return StraightCenterline(curve.start, curve.end, curve.d1)
    if isinstance(curve, Arc) and not twisted:
        c = rod["centerline"]
        return ArcCenterline(curve.radius, float(c["angle_deg"]), curve.start, curve.tangent0,
                             curve.normal0, curve.d1)
    return MappedCenterline(triad)
