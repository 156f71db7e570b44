"""Composite blade sections: an airfoil skin with layups by region, shear webs, and box beams.

The spec region (issue 4)::

    {"shape": "airfoil",
     "airfoil": "0012" | "23012" | {"file": "airfoil.dat"} | {"points": [[x, y], ...]},
     "chord": 1.0, "pitch_axis": 0.25, "angle_deg": 0.0, "points": 120,
     "skin": [{"from": 0.0, "to": 0.15, "side": "both", "layup": "le"},
              {"from": 0.15, "to": 0.5, "side": "upper", "layup": "cap"},
              {"from": 0.15, "to": 0.5, "side": "lower", "layup": "cap"},
              {"from": 0.5, "to": 1.0, "side": "both", "layup": "te"}],
     "webs": [{"at": 0.15, "layup": "web"}, {"at": 0.5, "layup": "web"}]}

- ``airfoil``: a NACA 4-digit or 5-digit (non-reflexed) code, or coordinates in Selig order
  (trailing edge over the upper surface to the leading edge and back) or Lednicer format, read
  from a file or given inline; normalised to unit chord with the leading edge at (0, 0).
- The section axes: the chord runs along +s1 from the leading edge, the upper surface towards
  +s2; the origin is the point ``pitch_axis`` (x/c) on the chord line; the section is then
  turned by ``angle_deg`` (counterclockwise, about the origin).
- ``skin``: segments of the outer surface by chordwise position x/c (cut normal to the chord,
  as PreComp and NuMAD define them), each on the ``upper`` or ``lower`` surface (split by the
  camber line) or on ``both``, with its layup stacked from the outer surface inward. The
  segments must cover 0 <= x/c <= 1 on both surfaces exactly once. Ply axes follow the skin:
  t is the tangent of the counterclockwise outer contour at the nearest point.
- ``webs``: straight shear webs normal to the chord, centred at x/c = ``at``, their plies
  stacked across the web (t = the web's direction from the lower to the upper surface); a web
  ends at the skin's inner surface (the skin takes the overlap).

The ply pieces are OCC surfaces: the skin ply between depths d and d' of a segment is
(inset(d) - inset(d')) n sector, where inset(d) is the airfoil offset inward by d
(:func:`crosssections.geometry.airfoil_inset`: each point along its bisector, the two surfaces
cut where they cross before the trailing edge; OCC's ``offsetCurve`` failed for some chords and
angles) and the sector the segment's chordwise strip.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import field
from pathlib import Path
from typing import Any

import numpy as np

from crosssections.errors import GeometryError, SpecError
from crosssections.geometry import (
    Shape,
    _occ_ring_surface,
    airfoil_inset,
    naca4_coordinates,
    occ_airfoil_surface,
)
from crosssections.layup import (
    Layup,
    PlyPiece,
    PolylineTangent,
    depths,
    polyline_wall_pieces,
    resolve_layup,
)
from crosssections.lean import dataclass

# Abbott & von Doenhoff, Theory of Wing Sections (1959), sec. 6.6: NACA 5-digit mean lines
# (non-reflexed) for design lift coefficient 0.3: P -> (m, k1)
_FIVE_DIGIT = {1: (0.0580, 361.400), 2: (0.1260, 51.640), 3: (0.2025, 15.957),
               4: (0.2900, 6.643), 5: (0.3910, 3.230)}


def naca5_coordinates(code: str, n: int = 80) -> tuple[np.ndarray, np.ndarray]:
    """Upper and lower surfaces of a NACA 5-digit airfoil LPQTT (Q = 0), unit chord, leading
    edge first, closed trailing edge, cosine spacing (Abbott & von Doenhoff sec. 6.6)."""
    L, P, Q, t = int(code[0]), int(code[1]), int(code[2]), int(code[3:]) / 100.0
    if Q != 0:
        raise GeometryError(f"NACA {code}: reflexed 5-digit mean lines (third digit 1) are not "
                            "supported; use coordinates from a file")
    if P not in _FIVE_DIGIT:
        raise GeometryError(f"NACA {code}: the second digit (camber position) must be 1..5")
    m, k1 = _FIVE_DIGIT[P]
    k1 *= L / 2.0  # the design lift coefficient is 0.15 L; the table is for 0.3
    beta = np.linspace(0.0, np.pi, n)
    x = 0.5 * (1.0 - np.cos(beta))
    yt = 5 * t * (0.2969 * np.sqrt(x) - 0.1260 * x - 0.3516 * x**2 + 0.2843 * x**3
                  - 0.1036 * x**4)
    yc = np.where(x < m, k1 / 6 * (x**3 - 3 * m * x**2 + m**2 * (3 - m) * x),
                  k1 * m**3 / 6 * (1 - x))
    dyc = np.where(x < m, k1 / 6 * (3 * x**2 - 6 * m * x + m**2 * (3 - m)), -k1 * m**3 / 6)
    th = np.arctan(dyc)
    upper = np.c_[x - yt * np.sin(th), yc + yt * np.cos(th)]
    lower = np.c_[x + yt * np.sin(th), yc - yt * np.cos(th)]
    lower[-1] = upper[-1]
    return upper, lower


def read_airfoil_file(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """Airfoil coordinates from a Selig (one loop TE -> upper -> LE -> lower -> TE) or
    Lednicer (counts, then upper and lower from the LE) file; returns unit-chord upper and
    lower surfaces, leading edge first."""
    p = Path(path)
    if not p.is_file():
        raise GeometryError(f"airfoil file not found: {p}")
    rows = []
    for line in p.read_text().splitlines():
        parts = line.replace(",", " ").split()
        try:
            vals = [float(v) for v in parts]
        except ValueError:
            continue  # the name line
        if len(vals) == 2:
            rows.append(vals)
    if len(rows) < 6:
        raise GeometryError(f"{p}: fewer than 6 coordinate pairs")
    P = np.array(rows)
    if P[0, 0] > 1.5 and P[0, 1] > 1.5:  # Lednicer: "n_upper n_lower"
        nu, nl = int(P[0, 0]), int(P[0, 1])
        U, Lw = P[1:1 + nu], P[1 + nu:1 + nu + nl]
    else:
        i = int(np.argmin(P[:, 0]))
        U, Lw = P[: i + 1][::-1], P[i:]
    return normalise_airfoil(U, Lw, str(p))


def normalise_airfoil(U: np.ndarray, L: np.ndarray, owner: str = "airfoil"):
    """Scale to unit chord with the leading edge at the origin; close an open trailing edge at
    its midpoint; leading edge first on both surfaces."""
    U, L = np.asarray(U, float), np.asarray(L, float)
    if U[0, 0] > U[-1, 0]:
        U = U[::-1]
    if L[0, 0] > L[-1, 0]:
        L = L[::-1]
    le = U[0] if U[0, 0] <= L[0, 0] else L[0]
    te = 0.5 * (U[-1] + L[-1])
    c = float(np.linalg.norm(te - le))
    if c <= 0:
        raise GeometryError(f"{owner}: degenerate airfoil coordinates")
    a = math.atan2(te[1] - le[1], te[0] - le[0])
    R = np.array([[math.cos(a), math.sin(a)], [-math.sin(a), math.cos(a)]])
    U = (U - le) @ R.T / c
    L = (L - le) @ R.T / c
    L[0] = U[0]
    U[-1] = L[-1] = 0.5 * (U[-1] + L[-1])
    return U, L


# ----------------------------------------------------------------------------- geometry
@dataclass(eq=False)
class BladeGeometry:
    """The outer airfoil of a blade section in place (section axes), with the OCC insets that
    its ply pieces share while the model is built."""

    upper: np.ndarray
    lower: np.ndarray
    chord: float
    pitch_axis: float
    angle_deg: float
    cache: dict = field(default_factory=dict)
    users: int = 0

    def xy(self, P: np.ndarray) -> np.ndarray:
        """Unit-chord points to the section axes."""
        Q = (np.asarray(P, float) - np.array([self.pitch_axis, 0.0])) * self.chord
        a = math.radians(self.angle_deg)
        R = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
        return Q @ R.T

    def contour(self) -> np.ndarray:
        """Counterclockwise outer contour in the section axes: TE -> upper -> LE -> lower."""
        return self.xy(np.vstack([self.upper[::-1], self.lower[1:-1]]))

    def camber(self, x: np.ndarray) -> np.ndarray:
        """Mean line y(x) (unit chord) by interpolation of the two surfaces."""
        xc = np.clip(x, 0.0, 1.0)
        return 0.5 * (np.interp(xc, self.upper[:, 0], self.upper[:, 1])
                      + np.interp(xc, self.lower[:, 0], self.lower[:, 1]))

    def _surface(self, occ, d: float) -> int:
        """The OCC surface of the airfoil offset inward by d (d = 0: the airfoil itself),
        by :func:`crosssections.geometry.airfoil_inset` for every depth alike."""
        U, L = self.xy(self.upper), self.xy(self.lower)
        if d == 0.0:
            return occ_airfoil_surface(occ, U, L)
        return _occ_ring_surface(occ, *airfoil_inset(U, L, d))

    def inset(self, occ, d: float) -> int:
        """The OCC surface of the airfoil offset inward by d (built once per model)."""
        key = round(float(d), 15)
        if 0.0 not in self.cache:  # the airfoil itself first (the webs clip to it)
            self.cache[0.0] = self._surface(occ, 0.0)
        if key not in self.cache:  # airfoil_inset refuses a depth that leaves no hollow
            self.cache[key] = self._surface(occ, float(d))
        return self.cache[key]

    def release(self, occ) -> None:
        """Called by each piece after building; the last one removes the shared insets."""
        self.users -= 1
        if self.users <= 0 and self.cache:
            tags = [(2, t) for t in self.cache.values()]
            occ.remove(tags, recursive=True)
            self.cache.clear()


def _occ_polygon_surface(occ, P: np.ndarray) -> int:
    pts = [occ.addPoint(float(x), float(y), 0.0) for x, y in P]
    lines = [occ.addLine(pts[i], pts[(i + 1) % len(pts)]) for i in range(len(pts))]
    return occ.addPlaneSurface([occ.addCurveLoop(lines)])


@dataclass(frozen=True, eq=False)
class SkinPly(Shape):
    """One ply of one skin segment: (inset(d_out) - inset(d_in)) n sector."""

    geo: BladeGeometry
    d_out: float
    d_in: float
    sector: np.ndarray
    #: the segment's chordwise range (x/c) and side, for the layered mesher
    #: (:mod:`crosssections.layered`)
    x_from: float = 0.0
    x_to: float = 1.0
    side: str = "both"

    def build(self, occ) -> list[int]:
        a = occ.copy([(2, self.geo.inset(occ, self.d_out))])
        b = occ.copy([(2, self.geo.inset(occ, self.d_in))])
        ring, _ = occ.cut(a, b)
        sec = _occ_polygon_surface(occ, self.sector)
        out, _ = occ.intersect(ring, [(2, sec)])
        self.geo.release(occ)
        surfs = [t for d, t in out if d == 2]
        if not surfs:
            raise GeometryError("a skin ply has no area: check the segment's chordwise range")
        return surfs

    def outline(self) -> np.ndarray:
        return self.geo.contour()

    def min_feature(self) -> float:
        return self.d_in - self.d_out

    def area_estimate(self) -> float:
        """About the ply's area, for the mesh-size check (crosssections.checks): its thickness
        times the length of the outer contour inside the sector (the bounding box of the
        contour, the default, counts the whole airfoil for every ply: 58 times the cells of
        the blade example)."""
        C = self.geo.contour()
        mid = 0.5 * (C + np.roll(C, -1, axis=0))
        seg = np.linalg.norm(np.roll(C, -1, axis=0) - C, axis=1)
        return float((self.d_in - self.d_out) * seg[_inside(mid, self.sector)].sum())


def _inside(pts: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Points inside a polygon (even-odd rule, ray casting along +x)."""
    x, y = pts[:, 0][:, None], pts[:, 1][:, None]
    a, b = poly, np.roll(poly, -1, axis=0)
    crosses = (a[:, 1] > y) != (b[:, 1] > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        xi = a[:, 0] + (y - a[:, 1]) * (b[:, 0] - a[:, 0]) / (b[:, 1] - a[:, 1])
    return (np.count_nonzero(crosses & (x < xi), axis=1) % 2) == 1


@dataclass(frozen=True, eq=False)
class ClippedPolygon(Shape):
    """A polygon (a web ply) clipped to the airfoil."""

    geo: BladeGeometry
    points: np.ndarray
    #: the web it is a ply of and its chordwise range (x/c), for the layered mesher
    #: (:mod:`crosssections.layered`)
    web: int = -1
    x_range: tuple[float, float] = (0.0, 0.0)

    def build(self, occ) -> list[int]:
        a = occ.copy([(2, self.geo.inset(occ, 0.0))])
        p = _occ_polygon_surface(occ, self.points)
        out, _ = occ.intersect([(2, p)], a)
        self.geo.release(occ)
        return [t for d, t in out if d == 2]

    def outline(self) -> np.ndarray:
        return self.points

    def min_feature(self) -> float:
        P = self.points
        return float(min(np.linalg.norm(P[1] - P[0]), np.linalg.norm(P[2] - P[1])))


# ----------------------------------------------------------------------------- the spec
def _airfoil_coords(owner: str, a: Any, n: int, base_dir: Path | None = None):
    """Unit-chord surfaces of a parsed ``airfoil``: a NACA code (a string, or a number of at
    least 4 digits), an :class:`~crosssections.schema.spec_layups.AirfoilFile` or
    :class:`~crosssections.schema.spec_layups.AirfoilPoints`."""
    if isinstance(a, int) and not isinstance(a, bool):
        a = f"{a:04d}"
    if isinstance(a, str):
        code = a.strip().upper().removeprefix("NACA").strip()
        if code.isdigit() and len(code) == 4:
            if int(code[2:]) == 0:
                raise GeometryError(f"{owner}: NACA {code} has zero thickness")
            return naca4_coordinates(code, n)
        if code.isdigit() and len(code) == 5:
            return naca5_coordinates(code, n)
        raise GeometryError(f"{owner}: airfoil {a!r} is not a NACA 4- or 5-digit code; give "
                            "{\"file\": path} or {\"points\": [[x, y], ...]} for others")
    if hasattr(a, "file"):
        p = Path(a.file)
        if not p.is_absolute() and base_dir is not None:
            p = base_dir / p
        return read_airfoil_file(p)
    if hasattr(a, "points"):
        P = np.asarray(a.points, dtype=float)
        if P.ndim != 2 or P.shape[1] != 2 or len(P) < 6:
            raise GeometryError(f"{owner}: airfoil points must be at least 6 pairs [x, y]")
        i = int(np.argmin(P[:, 0]))
        return normalise_airfoil(P[: i + 1][::-1], P[i:], owner)
    raise GeometryError(f"{owner}: 'airfoil' must be a NACA code, {{file}} or {{points}}")


def blade_pieces(owner: str, r: Any, named: Mapping[str, Layup],
                 base_dir: str | Path | None = None) -> list[PlyPiece]:
    """Ply pieces of a parsed airfoil region (:class:`crosssections.schema.spec_layups.
    AirfoilRegion`: types, ranges and the skin's cover of 0 <= x/c <= 1 are checked there),
    webs first, then the skin, which takes the overlap with the webs. ``named``: the spec's
    layups by name (for segments and webs that name one)."""

    def layup_of(v: Any) -> Layup:
        return resolve_layup(v, named)

    U, L = _airfoil_coords(owner, r.airfoil, r.points,
                           None if base_dir is None else Path(base_dir))
    chord = r.chord
    geo = BladeGeometry(upper=U, lower=L, chord=chord, pitch_axis=r.pitch_axis,
                        angle_deg=r.angle_deg)
    segs = [{"from": s.from_, "to": s.to, "side": s.side,
             "name": s.name if s.name is not None else f"segment {j}",
             "layup": layup_of(s.layup)} for j, s in enumerate(r.skin)]
    half_t = 0.5 * float(np.max(U[:, 1] - np.interp(U[:, 0], L[:, 0], L[:, 1]))) * chord
    pieces: list[PlyPiece] = []
    # webs first: the skin (a later region) takes the overlap
    for k, w in enumerate(r.webs):
        xw = w.at
        lay = layup_of(w.layup)
        T = depths(lay)[-1] / chord
        yl = float(np.interp(xw, L[:, 0], L[:, 1])) - 0.05
        yu = float(np.interp(xw, U[:, 0], U[:, 1])) + 0.05
        line = geo.xy(np.array([[xw + T / 2, yl], [xw + T / 2, yu]]))
        dw = depths(lay) / chord
        for j, pp in enumerate(polyline_wall_pieces(f"{owner} web {k}", line, lay)):
            quad = np.asarray(pp.shape.points)
            xr = (float(xw + T / 2 - dw[j + 1]), float(xw + T / 2 - dw[j]))
            pieces.append(PlyPiece(shape=ClippedPolygon(geo=geo, points=quad, web=k,
                                                        x_range=xr),
                                   ply=pp.ply, tangent=pp.tangent, label=pp.label))
    tangent = PolylineTangent(points=geo.contour(), closed=True)
    big = 1.0
    for s in segs:
        xa = s["from"] if s["from"] > 0 else -0.5
        xb = s["to"] if s["to"] < 1 else 1.5
        xs = np.linspace(xa, xb, 25)
        yc = geo.camber(xs)
        if s["side"] == "both":
            sec = np.array([[xa, -big], [xb, -big], [xb, big], [xa, big]])
        elif s["side"] == "upper":
            sec = np.vstack([np.c_[xs, yc], [[xb, big], [xa, big]]])
        else:
            sec = np.vstack([[[xa, -big], [xb, -big]], np.c_[xs, yc][::-1]])
        sec = geo.xy(sec)
        d = depths(s["layup"])
        if d[-1] >= half_t:
            raise GeometryError(f"{owner}: skin {s['name']} ({d[-1]:g} thick) must be thinner "
                                f"than half the airfoil's thickness ({half_t:g})")
        for k, ply in enumerate(s["layup"]):
            label = (f"{owner} skin {s['name']} ({s['side']} {s['from']:g}-{s['to']:g}) ply {k} "
                     f"({ply.material}, {ply.angle:g} deg)")
            pieces.append(PlyPiece(shape=SkinPly(geo=geo, d_out=float(d[k]),
                                                 d_in=float(d[k + 1]), sector=sec,
                                                 x_from=float(s["from"]), x_to=float(s["to"]),
                                                 side=str(s["side"])),
                                   ply=ply, tangent=tangent, label=label))
    geo.users = len(pieces)
    return pieces


# ------------------------------------------------------------------------- Python builders
def blade_section(airfoil, *, chord: float = 1.0, pitch_axis: float = 0.25,
                  angle_deg: float = 0.0, skin: list[dict], webs: list[dict] | None = None,
                  points: int = 120) -> dict:
    """The spec region of an airfoil blade section (see the module docstring)."""
    r = {"shape": "airfoil", "airfoil": airfoil, "chord": chord, "pitch_axis": pitch_axis,
         "angle_deg": angle_deg, "skin": skin, "points": points}
    if webs:
        r["webs"] = webs
    return r


def box_beam(*, width: float, height: float, layups: Mapping[str, Any] | None = None,
             layup: Any = None, center=(0.0, 0.0), angle_deg: float = 0.0) -> dict:
    """The spec region of a box beam with one layup, or a layup per wall (top, bottom, left,
    right), mitred corners."""
    if (layup is None) == (layups is None):
        raise SpecError("box_beam takes one of layup, layups")
    r = {"shape": "box", "width": width, "height": height, "center": list(center),
         "angle_deg": angle_deg}
    r["layup" if layup is not None else "layups"] = layup if layup is not None else dict(layups)
    return r
