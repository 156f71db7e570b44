"""Section geometry: shape builders and their gmsh OpenCASCADE (OCC) surfaces.

Every shape lives in the section plane (s1, s2) = (x, y) of gmsh; d3 = s1 x s2 is the rod axis.
A shape validates its parameters when made (positive sizes, walls thinner than the shape,
polygons that are simple and not degenerate) and raises
:class:`~crosssections.errors.GeometryError` naming the region.

Shapes with straight edges are kept as polygons; curved ones (circle, ellipse, hollow circle,
NACA airfoils) are built from OCC's exact curves and splines so that a second-order mesh places
its edge nodes on the true boundary (needed for P2's accuracy on curved sections).

``occ_surfaces(regions)`` adds every region to the current gmsh model, fragments them into one
conforming set of surfaces and gives each piece to the *last* region that covers it (later regions
take the overlap).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import field
from typing import Any

import numpy as np

from crosssections.errors import GeometryError
from crosssections.lean import dataclass

Point = tuple[float, float]


def _num(owner: str, what: str, value: Any) -> float:
    """A finite number (not a string or a boolean: Python callers get the spec's rules)."""
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise GeometryError(f"{owner}: {what} must be a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise GeometryError(f"{owner}: {what} must be finite, got {value!r}")
    return v


def _pos(owner: str, what: str, value: Any) -> float:
    v = _num(owner, what, value)
    if v <= 0.0:
        raise GeometryError(f"{owner}: {what} must be positive, got {value!r}")
    return v


def _points(owner: str, what: str, value: Any) -> np.ndarray:
    """An array of finite numbers (integers or floats only: no strings, no booleans)."""
    try:
        a = np.asarray(value)
    except (TypeError, ValueError) as e:  # ragged
        raise GeometryError(f"{owner}: {what} must be a list of [x, y] points") from e
    if a.dtype.kind not in "iuf" or not np.all(np.isfinite(a)):
        raise GeometryError(f"{owner}: {what} must be finite numbers [x, y], got {value!r}")
    return a.astype(float)


def _pt(owner: str, what: str, value: Any) -> Point:
    a = _points(owner, what, value).reshape(-1)
    if a.shape != (2,):
        raise GeometryError(f"{owner}: {what} must be a point [x, y], got {value!r}")
    return float(a[0]), float(a[1])


def _rotate(points: np.ndarray, angle_deg: float, about: Point) -> np.ndarray:
    if angle_deg == 0.0:
        return points
    a = math.radians(angle_deg)
    R = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
    c = np.asarray(about)
    return (points - c) @ R.T + c


def polygon_area(points: np.ndarray) -> float:
    """Signed area (positive when counterclockwise), computed about the polygon's own centre
    (the shoelace sum about a far origin cancels catastrophically)."""
    points = np.asarray(points, dtype=float)
    points = points - 0.5 * (points.min(axis=0) + points.max(axis=0))
    x, y = points[:, 0], points[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def _crossings(P: np.ndarray, tol: float) -> tuple[int, int] | None:
    """The first pair (i, j) of non-adjacent edges of the closed polygon P that cross or touch
    (closer than ``tol``), or None. Vectorised: each block of edges is tested against all later
    ones, after a bounding-box filter (hundreds of points take milliseconds)."""
    n = len(P)
    A, B = P, np.roll(P, -1, axis=0)
    lo, hi = np.minimum(A, B) - tol, np.maximum(A, B) + tol
    D = B - A
    L2 = np.maximum((D**2).sum(axis=1), tol * tol)

    def cross(u, v):
        return u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]

    def dist(pts, a, d, l2):  # point-segment distances (broadcast)
        t = np.clip(((pts - a) * d).sum(-1) / l2, 0.0, 1.0)
        return np.sqrt(((pts - a - t[..., None] * d) ** 2).sum(-1))

    block = max(1, 2_000_000 // max(n, 1))
    for i0 in range(0, n, block):
        i = np.arange(i0, min(n, i0 + block))
        j = np.arange(n)
        cand = ((j[None, :] >= i[:, None] + 2) & ~((i[:, None] == 0) & (j[None, :] == n - 1))
                & np.all(lo[i][:, None, :] <= hi[None, :, :], axis=-1)
                & np.all(lo[None, :, :] <= hi[i][:, None, :], axis=-1))
        ii, jj = np.nonzero(cand)
        if not len(ii):
            continue
        ii = i[ii]
        a, b, c, e = A[ii], B[ii], A[jj], B[jj]
        # a proper crossing: each segment's ends strictly on both sides of the other's line
        # (the sides judged against the distance tolerance, so nearly collinear neighbours of
        # a dense, smooth point list are not taken for crossings)
        s1, s2 = cross(D[ii], c - a), cross(D[ii], e - a)
        s3, s4 = cross(D[jj], a - c), cross(D[jj], b - c)
        la, lc = np.sqrt(L2[ii]), np.sqrt(L2[jj])
        proper = ((s1 * s2 < 0) & (np.abs(s1) > tol * la) & (np.abs(s2) > tol * la)
                  & (s3 * s4 < 0) & (np.abs(s3) > tol * lc) & (np.abs(s4) > tol * lc))
        touch = np.minimum.reduce([dist(c, a, D[ii], L2[ii]), dist(e, a, D[ii], L2[ii]),
                                   dist(a, c, D[jj], L2[jj]), dist(b, c, D[jj], L2[jj])]) <= tol
        hit = np.flatnonzero(proper | touch)
        if len(hit):
            k = hit[0]
            return int(ii[k]), int(jj[k])
    return None


def check_simple_polygon(owner: str, pts: Any, what: str = "polygon") -> np.ndarray:
    """Validate a polygon given by its vertices in order; returns them as an (n, 2) array.

    Raises GeometryError for fewer than 3 distinct points, repeated consecutive points, zero
    area, or any two non-adjacent edges that touch or cross (self-intersection). Every test is
    relative to the polygon's own size and done about its own centre, so a polygon far from
    the origin (1e9 away) or one given by hundreds of points clustered at a trailing edge is
    judged as the same polygon at the origin would be: points closer than 1e-12 of the
    polygon's extent count as touching.
    """
    P = _points(owner, what, pts)
    if P.ndim != 2 or P.shape[1] != 2:
        raise GeometryError(f"{owner}: {what} must be a list of [x, y] points, got {pts!r}")
    if len(P) > 1 and np.allclose(P[0], P[-1], rtol=0.0,
                                  atol=1e-12 * max(float(np.ptp(P, axis=0).max()), 1e-300)):
        P = P[:-1]  # an explicitly closed ring
    if len(P) < 3:
        raise GeometryError(f"{owner}: {what} needs at least 3 points, got {len(P)}")
    scale = float(np.ptp(P, axis=0).max())
    if scale == 0.0:
        raise GeometryError(f"{owner}: {what} is degenerate: all points coincide")
    Q = P - 0.5 * (P.min(axis=0) + P.max(axis=0))  # about its own centre
    tol = 1e-12 * scale
    d = np.linalg.norm(Q - np.roll(Q, -1, axis=0), axis=1)
    if np.any(d <= tol):
        i = int(np.argmax(d <= tol))
        raise GeometryError(f"{owner}: {what} repeats the point {P[i].tolist()} (vertex {i})")
    n = len(P)
    hit = _crossings(Q, tol) if n > 3 else None
    if hit is not None:
        i, j = hit
        a, b, c, e = P[i], P[(i + 1) % n], P[j], P[(j + 1) % n]
        raise GeometryError(
            f"{owner}: {what} is self-intersecting: edge {i} ({a.tolist()} -> "
            f"{b.tolist()}) meets edge {j} ({c.tolist()} -> {e.tolist()}); give the "
            "points in order around the boundary"
        )
    area = polygon_area(Q)
    if abs(area) <= 1e-10 * scale**2:
        raise GeometryError(f"{owner}: {what} is degenerate: its area is zero")
    return P


# --------------------------------------------------------------------------------------------
# Shapes
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Shape:
    """Base class of region shapes. ``build(occ)`` returns the OCC surface tags it made."""

    def build(self, occ) -> list[int]:  # pragma: no cover - interface
        raise NotImplementedError

    def outline(self) -> np.ndarray:
        """A polygonal outline (for plots and checks), counterclockwise."""
        raise NotImplementedError

    def min_feature(self) -> float:
        """A length no larger than the shape's thinnest part (for default mesh sizes)."""
        o = self.outline()
        return float(np.linalg.norm(o - np.roll(o, -1, axis=0), axis=1).min())

    def reentrant_corners(self) -> np.ndarray:
        """Vertices where the material's interior angle exceeds 180 degrees (the warping and
        shear stresses are singular there), as an (n, 2) array."""
        return np.zeros((0, 2))

    def bbox(self) -> tuple[float, float, float, float]:
        o = self.outline()
        return (float(o[:, 0].min()), float(o[:, 1].min()), float(o[:, 0].max()),
                float(o[:, 1].max()))


def _occ_polygon(occ, P: np.ndarray) -> int:
    tags = [occ.addPoint(float(x), float(y), 0.0) for x, y in P]
    lines = [occ.addLine(tags[i], tags[(i + 1) % len(tags)]) for i in range(len(tags))]
    return occ.addCurveLoop(lines)


@dataclass(frozen=True)
class Polygon(Shape):
    """A simple polygon (points in order, either orientation) with optional polygonal holes."""

    points: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    holes: tuple[np.ndarray, ...] = ()

    def build(self, occ) -> list[int]:
        outer = _occ_polygon(occ, self.points)
        s = occ.addPlaneSurface([outer])
        if not self.holes:
            return [s]
        hs = [occ.addPlaneSurface([_occ_polygon(occ, h)]) for h in self.holes]
        out, _ = occ.cut([(2, s)], [(2, h) for h in hs])
        return [t for d, t in out if d == 2]

    def outline(self) -> np.ndarray:
        P = self.points
        return P if polygon_area(P) > 0 else P[::-1]

    def reentrant_corners(self) -> np.ndarray:
        out = [_reflex(self.outline(), material_inside=True)]
        for h in self.holes:
            hc = h if polygon_area(h) > 0 else h[::-1]
            out.append(_reflex(hc, material_inside=False))
        return np.vstack(out)

    @staticmethod
    def make(owner: str, points: Any, holes: Sequence[Any] = ()) -> Polygon:
        P = check_simple_polygon(owner, points)
        if isinstance(holes, str | bytes | Mapping) or not isinstance(holes, Sequence | np.ndarray):
            raise GeometryError(f"{owner}: holes must be a list of polygons, got {holes!r}")
        H = tuple(check_simple_polygon(owner, h, f"hole {k}") for k, h in enumerate(holes))
        for k, h in enumerate(H):
            for q in h:
                if not _point_in_polygon(q, P):
                    raise GeometryError(
                        f"{owner}: hole {k} is not inside the polygon (its point {q.tolist()} "
                        "lies outside)"
                    )
        return Polygon(points=P, holes=H)


def _reflex(P: np.ndarray, material_inside: bool) -> np.ndarray:
    """Vertices of a counterclockwise polygon that are re-entrant for the material: concave
    vertices when the material is inside, convex ones when it is a hole."""
    a = P - np.roll(P, 1, axis=0)
    b = np.roll(P, -1, axis=0) - P
    cross = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    tol = 1e-12 * float(np.ptp(P, axis=0).max()) ** 2
    mask = cross < -tol if material_inside else cross > tol
    return P[mask]


def _point_in_polygon(q: np.ndarray, P: np.ndarray) -> bool:
    x, y = q
    inside = False
    n = len(P)
    for i in range(n):
        x1, y1 = P[i]
        x2, y2 = P[(i + 1) % n]
        if (y1 > y) != (y2 > y):
            xi = x1 + (y - y1) * (x2 - x1) / (y2 - y1)
            if xi > x:
                inside = not inside
    return inside


def rectangle(owner: str, width, height, center=(0.0, 0.0), angle_deg=0.0) -> Polygon:
    """Rectangle of ``width`` along s1 and ``height`` along s2 about ``center``, turned by angle."""
    w, h = _pos(owner, "width", width), _pos(owner, "height", height)
    c = _pt(owner, "center", center)
    P = np.array([[-w / 2, -h / 2], [w / 2, -h / 2], [w / 2, h / 2], [-w / 2, h / 2]]) + c
    return Polygon.make(owner, _rotate(P, _num(owner, "angle_deg", angle_deg), c))


@dataclass(frozen=True)
class Ellipse(Shape):
    """Ellipse (circle when a = b) with semi-axis ``a`` along the direction ``angle_deg``."""

    center: Point = (0.0, 0.0)
    a: float = 1.0
    b: float = 1.0
    angle_deg: float = 0.0
    inner: tuple[float, float] | None = None  # semi-axes of a concentric hole

    def build(self, occ) -> list[int]:
        def disk(a, b):
            if a >= b:
                t = occ.addDisk(self.center[0], self.center[1], 0.0, a, b)
                ang = self.angle_deg
            else:  # OCC wants rx >= ry
                t = occ.addDisk(self.center[0], self.center[1], 0.0, b, a)
                ang = self.angle_deg + 90.0
            if ang:
                occ.rotate([(2, t)], self.center[0], self.center[1], 0.0, 0, 0, 1,
                           math.radians(ang))
            return t

        s = disk(self.a, self.b)
        if self.inner is None:
            return [s]
        h = disk(*self.inner)
        out, _ = occ.cut([(2, s)], [(2, h)])
        return [t for d, t in out if d == 2]

    def min_feature(self) -> float:
        f = min(self.a, self.b)
        return f if self.inner is None else min(f, self.a - self.inner[0], self.b - self.inner[1])

    def outline(self) -> np.ndarray:
        t = np.linspace(0, 2 * np.pi, 73)[:-1]
        P = np.c_[self.a * np.cos(t), self.b * np.sin(t)] + np.asarray(self.center)
        return _rotate(P, self.angle_deg, self.center)


def circle(owner: str, radius, center=(0.0, 0.0)) -> Ellipse:
    r = _pos(owner, "radius", radius)
    return Ellipse(center=_pt(owner, "center", center), a=r, b=r)


def ellipse(owner: str, a, b, center=(0.0, 0.0), angle_deg=0.0) -> Ellipse:
    return Ellipse(center=_pt(owner, "center", center), a=_pos(owner, "a", a),
                   b=_pos(owner, "b", b), angle_deg=_num(owner, "angle_deg", angle_deg))


def hollow_circle(owner: str, radius, thickness=None, inner_radius=None,
                  center=(0.0, 0.0)) -> Ellipse:
    """Tube of outer ``radius`` with a wall ``thickness`` (or an ``inner_radius``)."""
    R = _pos(owner, "radius", radius)
    if (thickness is None) == (inner_radius is None):
        raise GeometryError(f"{owner}: a hollow_circle takes exactly one of thickness, "
                            "inner_radius")
    r = R - _pos(owner, "thickness", thickness) if thickness is not None else _pos(
        owner, "inner_radius", inner_radius)
    if not 0.0 < r < R:
        raise GeometryError(
            f"{owner}: the wall must be thinner than the radius (radius {R}, inner radius {r})"
        )
    return Ellipse(center=_pt(owner, "center", center), a=R, b=R, inner=(r, r))


def _thin(owner: str, what: str, t: float, limit: float, limit_name: str) -> None:
    if t >= limit:
        raise GeometryError(f"{owner}: {what} ({t:g}) must be less than {limit_name} ({limit:g})")


def i_section(owner: str, depth, width, flange_thickness, web_thickness, center=(0.0, 0.0),
              angle_deg=0.0) -> Polygon:
    """Doubly symmetric I: overall ``depth`` along s2, flange ``width`` along s1, centred."""
    d, b = _pos(owner, "depth", depth), _pos(owner, "width", width)
    tf = _pos(owner, "flange_thickness", flange_thickness)
    tw = _pos(owner, "web_thickness", web_thickness)
    _thin(owner, "twice the flange_thickness", 2 * tf, d, "the depth")
    _thin(owner, "web_thickness", tw, b, "the width")
    c = _pt(owner, "center", center)
    x, y = b / 2, d / 2
    P = np.array([[-x, -y], [x, -y], [x, -y + tf], [tw / 2, -y + tf], [tw / 2, y - tf], [x, y - tf],
                  [x, y], [-x, y], [-x, y - tf], [-tw / 2, y - tf], [-tw / 2, -y + tf],
                  [-x, -y + tf]]) + c
    return Polygon.make(owner, _rotate(P, _num(owner, "angle_deg", angle_deg), c))


def channel(owner: str, depth, width, flange_thickness, web_thickness, center=(0.0, 0.0),
            angle_deg=0.0) -> Polygon:
    """Channel (C): web along s2 on the -s1 side, flanges towards +s1; ``center`` = the centre
    of its bounding box (overall ``width`` along s1, ``depth`` along s2)."""
    d, b = _pos(owner, "depth", depth), _pos(owner, "width", width)
    tf = _pos(owner, "flange_thickness", flange_thickness)
    tw = _pos(owner, "web_thickness", web_thickness)
    _thin(owner, "twice the flange_thickness", 2 * tf, d, "the depth")
    _thin(owner, "web_thickness", tw, b, "the width")
    c = _pt(owner, "center", center)
    x, y = b / 2, d / 2
    P = np.array([[-x, -y], [x, -y], [x, -y + tf], [-x + tw, -y + tf], [-x + tw, y - tf],
                  [x, y - tf], [x, y], [-x, y]]) + c
    return Polygon.make(owner, _rotate(P, _num(owner, "angle_deg", angle_deg), c))


def angle(owner: str, width, height, thickness, center=(0.0, 0.0), angle_deg=0.0) -> Polygon:
    """Equal-thickness angle (L): legs along +s1 (``width``) and +s2 (``height``) from the
    corner at the bounding box's lower left; ``center`` = the bounding box centre."""
    b, h = _pos(owner, "width", width), _pos(owner, "height", height)
    t = _pos(owner, "thickness", thickness)
    _thin(owner, "thickness", t, min(b, h), "the shorter leg")
    c = _pt(owner, "center", center)
    P = np.array([[0, 0], [b, 0], [b, t], [t, t], [t, h], [0, h]]) - np.array([b / 2, h / 2]) + c
    return Polygon.make(owner, _rotate(P, _num(owner, "angle_deg", angle_deg), c))


def box(owner: str, width, height, thickness, center=(0.0, 0.0), angle_deg=0.0) -> Polygon:
    """Rectangular tube: outer ``width`` (s1) and ``height`` (s2), uniform wall ``thickness``."""
    w, h = _pos(owner, "width", width), _pos(owner, "height", height)
    t = _pos(owner, "thickness", thickness)
    _thin(owner, "twice the thickness", 2 * t, min(w, h), "the smaller outer side")
    c = _pt(owner, "center", center)
    o = np.array([[-w / 2, -h / 2], [w / 2, -h / 2], [w / 2, h / 2], [-w / 2, h / 2]])
    i = np.array([[-w / 2 + t, -h / 2 + t], [w / 2 - t, -h / 2 + t], [w / 2 - t, h / 2 - t],
                  [-w / 2 + t, h / 2 - t]])
    a = _num(owner, "angle_deg", angle_deg)
    return Polygon.make(owner, _rotate(o + c, a, c), [_rotate(i + c, a, c)])


def naca4_coordinates(code: str, n: int = 80) -> tuple[np.ndarray, np.ndarray]:
    """Upper and lower surfaces of a NACA 4-digit airfoil of unit chord, leading edge first.

    Closed trailing edge (thickness coefficient -0.1036), cosine spacing; Abbott & von Doenhoff,
    Theory of Wing Sections (1959), sec. 6.4.
    """
    m, p, t = int(code[0]) / 100.0, int(code[1]) / 10.0, int(code[2:]) / 100.0
    beta = np.linspace(0.0, np.pi, n)
    x = 0.5 * (1.0 - np.cos(beta))
    yt = 5 * t * (0.2969 * np.sqrt(x) - 0.1260 * x - 0.3516 * x**2 + 0.2843 * x**3 - 0.1036 * x**4)
    if m > 0 and p > 0:
        yc = np.where(x < p, m / p**2 * (2 * p * x - x**2),
                      m / (1 - p) ** 2 * ((1 - 2 * p) + 2 * p * x - x**2))
        dyc = np.where(x < p, 2 * m / p**2 * (p - x), 2 * m / (1 - p) ** 2 * (p - x))
    else:
        yc = np.zeros_like(x)
        dyc = np.zeros_like(x)
    th = np.arctan(dyc)
    upper = np.c_[x - yt * np.sin(th), yc + yt * np.cos(th)]
    lower = np.c_[x + yt * np.sin(th), yc - yt * np.cos(th)]
    lower[-1] = upper[-1]  # closed trailing edge
    return upper, lower


def _edge_crossing(R: np.ndarray, i: int, j: int) -> np.ndarray:
    """The point where edges i and j of the closed polygon R cross (or, when they only touch,
    the middle of their closest approach)."""
    n = len(R)
    a, b = R[i], R[(i + 1) % n]
    c, e = R[j], R[(j + 1) % n]
    r, q = b - a, e - c
    den = r[0] * q[1] - r[1] * q[0]
    if abs(den) > 1e-300:
        t = ((c - a)[0] * q[1] - (c - a)[1] * q[0]) / den
        if -1e-9 <= t <= 1 + 1e-9:
            return a + min(max(t, 0.0), 1.0) * r
    pts = [a, b, c, e]
    return 0.5 * (min(pts, key=lambda p: float(np.linalg.norm(p - 0.5 * (c + e))))
                  + min(pts[2:], key=lambda p: float(np.linalg.norm(p - 0.5 * (a + b)))))


def _remove_loops(R: np.ndarray, corner: np.ndarray, tol: float):
    """The closed polygon R without the small loops an inward offset makes where it passes a
    centre of curvature (a sharp trailing edge, a tight leading edge): at each self-crossing
    the polygon splits in two and the one of larger signed area stays, the crossing point a
    corner. Returns (R, corner)."""
    for _ in range(len(R)):
        c = _crossings(R, tol)
        if c is None:
            break
        i, j = c
        P = _edge_crossing(R, i, j)
        A = np.vstack([P, R[i + 1:j + 1]])
        cA = np.r_[True, corner[i + 1:j + 1]]
        B = np.vstack([R[j + 1:], R[:i + 1], P])
        cB = np.r_[corner[j + 1:], corner[:i + 1], True]
        R, corner = (A, cA) if polygon_area(A) > polygon_area(B) else (B, cB)
    return R, corner


def airfoil_inset(upper: np.ndarray, lower: np.ndarray, d: float,
                  owner: str = "") -> tuple[np.ndarray, np.ndarray]:
    """The airfoil of surfaces ``upper``, ``lower`` (points in place, leading edge first, both
    ending at the trailing edge) offset inward by ``d``, as a closed counterclockwise polygon
    and its corners: (points (n, 2), corner flags (n,)). Each point moves along the bisector of
    its two edges' inward normals by d / cos(half the turning angle); where the offset passes a
    centre of curvature (a sharp trailing edge; a leading edge whose radius is below d) the
    loop it makes is cut off at the crossing, which becomes a corner (as are the turns of more
    than 45 degrees, a blunt trailing edge's, and the leading edge, where the airfoil's own two
    splines meet).

    Computed here rather than with OCC's ``offsetCurve``, which fails ("Could not compute offset
    curve") for some airfoils and depths and not for their neighbours (the blade example at
    chord 2.0 m at 0 and 5 degrees but not at 3; at 1.5 m and 8.57 degrees), which made a valid
    blade a "no hollow" error. Every depth of a section uses this one construction, so that
    plies between two depths meet without slivers."""
    scale = max(1.0, float(np.abs(upper).max()), float(np.abs(lower).max()))
    sharp = np.linalg.norm(upper[-1] - lower[-1]) <= 1e-12 * scale
    C = np.vstack([upper[::-1], lower[1:-1] if sharp else lower[1:]])  # TE, upper, LE, lower
    e = np.roll(C, -1, axis=0) - C  # edge i: C[i] -> C[i+1]
    e /= np.linalg.norm(e, axis=1)[:, None]
    nrm = np.c_[-e[:, 1], e[:, 0]]  # left of a counterclockwise edge: inward
    prev = np.roll(nrm, 1, axis=0)
    bis = nrm + prev
    bis /= np.linalg.norm(bis, axis=1)[:, None]
    cos_half = np.clip(np.einsum("ij,ij->i", bis, nrm), 0.05, 1.0)
    corner = np.einsum("ij,ij->i", nrm, prev) < math.cos(math.radians(45.0))
    corner[len(upper) - 1] = True  # the leading edge joins two splines, as on the airfoil
    R, corner = _remove_loops(C + (d / cos_half)[:, None] * bis, corner, 1e-10 * scale)
    if not polygon_area(R) > 0 or not polygon_area(R) < polygon_area(C):
        raise GeometryError(f"{owner + ': ' if owner else ''}the skin ({d:g} thick) leaves no "
                            "hollow in the airfoil; make it thinner than half the airfoil's "
                            "thickness")
    return R, corner


def occ_airfoil_surface(occ, U: np.ndarray, L: np.ndarray) -> int:
    """The OCC plane surface of an airfoil in place: a spline through the upper surface U and
    one through the lower L (both leading edge first), meeting at the leading edge and at U's
    trailing-edge point."""
    up = [occ.addPoint(float(x), float(y), 0.0) for x, y in U[::-1]]  # TE -> LE
    lo = [up[-1]] + [occ.addPoint(float(x), float(y), 0.0) for x, y in L[1:-1]] + [up[0]]
    return occ.addPlaneSurface([occ.addCurveLoop([occ.addSpline(up), occ.addSpline(lo)])])


def _occ_ring_surface(occ, R: np.ndarray, corner: np.ndarray) -> int:
    """An OCC plane surface bounded by the closed polygon R: splines between its corners
    (lines where two corners are neighbours), one closed spline if it has none."""
    tags = [occ.addPoint(float(x), float(y), 0.0) for x, y in R]
    ks = list(np.flatnonzero(corner))
    if not ks:
        return occ.addPlaneSurface([occ.addCurveLoop([occ.addSpline(tags + [tags[0]])])])
    n = len(R)
    curves = []
    for a, b in zip(ks, ks[1:] + [ks[0] + n]):
        chain = [tags[k % n] for k in range(a, b + 1)]
        curves.append(occ.addLine(*chain) if len(chain) == 2 else occ.addSpline(chain))
    return occ.addPlaneSurface([occ.addCurveLoop(curves)])


@dataclass(frozen=True)
class Airfoil(Shape):
    """A solid or hollow airfoil from upper/lower surface points (leading edge first, unit chord
    scaled by ``chord``), leading edge at ``leading_edge``, turned by ``angle_deg`` about it
    (positive counterclockwise, i.e. nose up is negative)."""

    upper: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    lower: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    chord: float = 1.0
    leading_edge: Point = (0.0, 0.0)
    angle_deg: float = 0.0
    wall_thickness: float | None = None

    def _xy(self, P: np.ndarray) -> np.ndarray:
        Q = P * self.chord + np.asarray(self.leading_edge)
        return _rotate(Q, self.angle_deg, self.leading_edge)

    def min_feature(self) -> float:
        t = float(np.max(self.upper[:, 1] - self.lower[:, 1])) * self.chord
        return t if self.wall_thickness is None else min(t, self.wall_thickness)

    def outline(self) -> np.ndarray:
        # counterclockwise: trailing edge -> upper -> leading edge -> lower
        return np.vstack([self._xy(self.upper[::-1]), self._xy(self.lower[1:-1])])

    def build(self, occ) -> list[int]:
        U, L = self._xy(self.upper), self._xy(self.lower)
        s = occ_airfoil_surface(occ, U, L)
        if self.wall_thickness is None:
            return [s]
        try:
            ring = airfoil_inset(U, L, self.wall_thickness)
        except GeometryError:
            raise GeometryError(
                f"airfoil: the wall thickness {self.wall_thickness} leaves no hollow; make it "
                "thinner than half the airfoil's thickness") from None
        inner = _occ_ring_surface(occ, *ring)
        out, _ = occ.cut([(2, s)], [(2, inner)])
        return [t for d, t in out if d == 2]


def naca4(owner: str, code, chord=1.0, leading_edge=(0.0, 0.0), angle_deg=0.0,
          wall_thickness=None, points: int = 80) -> Airfoil:
    if isinstance(code, bool) or not isinstance(code, str | int):
        raise GeometryError(f"{owner}: code must be a string of 4 digits, got {code!r}")
    code = str(code).strip()
    if len(code) != 4 or not code.isdigit() or int(code[2:]) == 0:
        raise GeometryError(f"{owner}: a NACA 4-digit code has 4 digits with non-zero thickness, "
                            f"got {code!r}")
    if (int(code[0]) == 0) != (int(code[1]) == 0):
        raise GeometryError(f"{owner}: NACA {code}: camber and its position must be both zero or "
                            "both non-zero")
    c = _pos(owner, "chord", chord)
    wt = None if wall_thickness is None else _pos(owner, "wall_thickness", wall_thickness)
    if wt is not None and wt >= 0.5 * int(code[2:]) / 100.0 * c:
        raise GeometryError(
            f"{owner}: wall_thickness {wt} must be less than half the airfoil's thickness "
            f"({0.5 * int(code[2:]) / 100.0 * c:g})"
        )
    n = _num(owner, "points", points)
    if n != int(n):
        raise GeometryError(f"{owner}: points must be an integer, got {points!r}")
    n = int(n)
    if n < 10:
        raise GeometryError(f"{owner}: points must be at least 10, got {points}")
    U, L = naca4_coordinates(code, n)
    return Airfoil(upper=U, lower=L, chord=c, leading_edge=_pt(owner, "leading_edge", leading_edge),
                   angle_deg=_num(owner, "angle_deg", angle_deg), wall_thickness=wt)


#: shape name -> builder(owner, **params)
SHAPES = {
    "rectangle": rectangle,
    "circle": circle,
    "ellipse": ellipse,
    "hollow_circle": hollow_circle,
    "polygon": lambda owner, points, holes=(): Polygon.make(owner, points, holes),
    "i_section": i_section,
    "channel": channel,
    "angle": angle,
    "box": box,
    "naca4": naca4,
}


def shape_from(owner: str, params: Any) -> Shape:
    """The shape of parsed parameters: a shape or filled region of the spec schema
    (:mod:`crosssections.schema.spec_shapes`; types and signs are checked there, the geometry
    here). ``owner`` names it in errors."""
    from crosssections.schema.core import fields_of
    from crosssections.schema.spec_shapes import SHAPE_SCHEMAS, PolygonRegion

    if isinstance(params, PolygonRegion):
        return Polygon.make(owner, params.polygon, params.holes)
    kw = {f.name: getattr(params, f.name) for f, _, _ in fields_of(SHAPE_SCHEMAS[params.shape])
          if f.name != "shape"}
    return SHAPES[params.shape](owner, **kw)


def make_shape(owner: str, name: str, params: dict[str, Any]) -> Shape:
    """Build a shape by name from plain parameters, checked against the shape's schema
    (:data:`crosssections.schema.spec_shapes.SHAPE_SCHEMAS`); errors are GeometryErrors naming
    ``owner.KEY``."""
    from crosssections.schema.core import parse
    from crosssections.schema.spec import GeometrySchemaError
    from crosssections.schema.spec_shapes import SHAPE_SCHEMAS

    if name not in SHAPE_SCHEMAS:
        raise GeometryError(f"{owner}: unknown shape {name!r}; known shapes: "
                            f"{sorted(SHAPE_SCHEMAS)}")
    typed = parse(SHAPE_SCHEMAS[name], {**params, "shape": name}, owner,
                  error=GeometrySchemaError)
    return shape_from(owner, typed)


# --------------------------------------------------------------------------------------------
# gmsh
# --------------------------------------------------------------------------------------------
def occ_surfaces(shapes: Sequence[Shape], model=None) -> list[tuple[int, int]]:
    """Add the shapes (one per region, in order) to the current gmsh OCC model, fragmented.

    Returns (surface tag, region index) for every resulting piece; a piece covered by several
    regions goes to the last of them. The model is synchronized on return.
    """
    import gmsh

    occ = (model or gmsh.model).occ
    inputs: list[tuple[int, int]] = []  # (surface tag, region)
    for r, shape in enumerate(shapes):
        for s in shape.build(occ):
            inputs.append((s, r))
    if not inputs:
        raise GeometryError("the section has no regions")
    if len(inputs) == 1:
        occ.synchronize()
        return inputs
    _, out_map = occ.fragment([(2, s) for s, _ in inputs], [])
    owner: dict[int, int] = {}
    for (_s, r), pieces in zip(inputs, out_map):
        for d, t in pieces:
            if d == 2:
                owner[t] = max(owner.get(t, -1), r)
    occ.synchronize()
    return sorted(owner.items())
