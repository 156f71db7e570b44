"""Scene schema, the rod: the value types every part of a scene uses (vectors, points of the
rod, histories of time), the centrelines and the `rod` block (:mod:`rodfem.schema.scene`
gathers the whole scene)."""

from __future__ import annotations

from typing import Literal

from crosssections.schema.core import Invalid, Schema, key, schema_class

__all__ = ["Vec2", "Vec3", "Matrix6", "DOFS", "Dof", "RodPoint", "At", "History",
           "StraightLine", "ArcLine", "HelixLine", "PointsLine", "Centerline", "RodBlock"]

Vec2 = tuple[float, float]
Vec3 = tuple[float, float, float]
Matrix6 = tuple[tuple[float, ...], ...]
DOFS = ("ux", "uy", "uz", "rx", "ry", "rz")
Dof = Literal["ux", "uy", "uz", "rx", "ry", "rz"]
_END = Literal["start", "end"]


@schema_class
class RodPoint(Schema):
    """A point of one rod of a structure (scenes with `rods`): `{rod: NAME, s: S}` or
    `{rod: NAME, point: [x, y, z]}`."""

    __schema_select__ = None
    __schema_name__ = "point of a named rod"

    rod: str = key(doc="the name of a rod of `rods`")
    s: _END | float | None = key(None, doc="`start`, `end` or an arc length in [0, L] along "
                                 "that rod", unit="length")
    point: Vec3 | None = key(None, doc="a point [x, y, z] on that rod's centreline",
                             unit="length")

    def __check__(self):
        if (self.s is None) == (self.point is None):
            raise Invalid("", f"names rod {self.rod!r} and needs one of s: (start, end or an arc "
                          "length) and point: [x, y, z]")


#: a point of the rod: an end, an arc length in [0, L], or a point [x, y, z] on the centreline;
#: in scenes with `rods`, {rod: NAME, s: S} or {rod: NAME, point: [x, y, z]}
At = Literal["start", "end"] | float | Vec3 | RodPoint
#: a piecewise-linear factor of time: [[t0, f0], [t1, f1], ...], times strictly increasing
History = tuple[tuple[float, float], ...]
_HISTORY_DOC = ("piecewise-linear factor of time [[t0, f0], [t1, f1], ...] (constant beyond "
                "the ends); dynamics only (statics: the load factor)")


def _check_history(h, key_name: str = "history") -> None:
    if h is None:
        return
    if not h:
        raise Invalid(key_name, "needs at least one [t, factor] pair")
    times = [t for t, _ in h]
    if any(b <= a for a, b in zip(times, times[1:])):
        raise Invalid(key_name, f"the times must increase strictly, got {times}")

_ORIGIN = (0.0, 0.0, 0.0)


# -- the rod: centreline, section orientation, discretisation -----------------------------------
@schema_class
class StraightLine(Schema):
    """A straight segment from ``start`` to ``end``."""

    __schema_name__ = "straight"

    kind: Literal["straight"] = key(doc="`straight`")
    start: Vec3 = key(doc="first end (s = 0)", unit="length")
    end: Vec3 = key(doc="second end (s = L)", unit="length")

    def __check__(self):
        if self.start == self.end:
            raise Invalid("end", f"= {list(self.end)} is the start point: a straight centreline "
                          "needs start != end")


@schema_class
class ArcLine(Schema):
    """A circular arc; the normal at the start points towards the centre."""

    __schema_name__ = "arc"

    kind: Literal["arc"] = key(doc="`arc`")
    radius: float = key(gt=0, doc="radius", unit="length")
    angle_deg: float = key(gt=0, le=3600, doc="opening angle", unit="degree")
    start: Vec3 = key(_ORIGIN, doc="start point", unit="length")
    tangent: Vec3 = key((1.0, 0.0, 0.0), doc="unit tangent at the start")
    normal: Vec3 = key((0.0, 1.0, 0.0), doc="in-plane normal at the start, towards the centre")


@schema_class
class HelixLine(Schema):
    """A circular helix about ``axis`` through ``center``, starting at center + radius*radial."""

    __schema_name__ = "helix"

    kind: Literal["helix"] = key(doc="`helix`")
    radius: float = key(gt=0, doc="radius of the cylinder", unit="length")
    pitch: float = key(doc="rise per turn (positive: right-handed)", unit="length")
    turns: float = key(gt=0, le=1e5, doc="number of turns")
    center: Vec3 = key(_ORIGIN, doc="a point of the axis", unit="length")
    axis: Vec3 = key((0.0, 0.0, 1.0), doc="direction of the axis")
    radial: Vec3 | None = key(None, doc="direction from the axis to the start point",
                              default_doc="global z (x for an axis along z) made normal to the "
                              "axis")
    frame: Literal["frenet", "parallel"] = key(
        "frenet", doc="`frenet`: the section is fixed to the principal normal; `parallel`: the "
        "rotation-minimising frame")


@schema_class
class PointsLine(Schema):
    """A C2 cubic spline through the points (rotation-minimising frame)."""

    __schema_name__ = "points"

    kind: Literal["points"] = key(doc="`points`")
    points: tuple[Vec3, ...] = key(min_items=2, doc="points [x, y, z] in order along the rod",
                                   unit="length")
    corners: bool = key(False, doc="`true`: a point where the polyline turns sharply (more "
                        "than a few degrees, and three times more than at its neighbours) is a "
                        "corner, a rigid joint between splines; `false`: such a point is "
                        "refused, naming it (a spline through it would round the corner off)")


Centerline = StraightLine | ArcLine | HelixLine | PointsLine


@schema_class
class RodBlock(Schema):
    """The rod: centreline, section orientation and discretisation."""

    centerline: Centerline = key(doc="the reference centreline: kind `straight`, `arc`, "
                                 "`helix` or `points`")
    d1: Vec3 | None = key(None, doc="the section axis s1 = d1 at the start (made normal to the "
                          "tangent); d2 = d3 x d1, d3 the tangent",
                          default_doc="the principal normal for `arc` and `helix`; for "
                          "`straight` and `points` the d1 that puts d2 as close to global +z as "
                          "the tangent allows (a rod along x: d1 = +y, d2 = +z; a vertical rod: "
                          "d1 = +x), so a section keeps its drawn up")
    twist_deg: Vec2 = key((0.0, 0.0), doc="pretwist of the section about the centreline at the "
                          "start and the end, linear in arc length", unit="degree")
    elements: int = key(8, ge=1, doc="number of elements (equal in arc length; vertices move "
                        "onto points where loads and supports act)")
    degree: int = key(2, ge=1, le=4, doc="polynomial degree of geometry and fields (1-4); the "
                      "nodes lie on the curve")
    rotation: Literal["incremental", "total", "euler", "cayley"] | None = key(
        None, doc="rotation parametrisation: `incremental` (unlimited rotations), `total` (total "
        "rotation vector; fails past 2 pi in 3D), `euler` (source 002 (27); singular at 90 "
        "degrees of the middle angle), `cayley` (incremental with the Cayley map: the "
        "energy-momentum scheme's)",
        default_doc="`incremental` (`total` for buckling)")
    formulation: Literal["mixed", "displacement"] | None = key(
        None, doc="Cosserat only: `mixed` (the contact force as a field, Hellinger-Reissner) or "
        "`displacement` (the classical (u, theta) form; the only one for `law: nonlinear`)",
        default_doc="`mixed` for a quadratic law, else `displacement`")
    quadrature_degree: int | None = key(None, ge=1, le=40, doc="quadrature degree of the rod's "
                                        "energy", default_doc="2 degree - 1 (p Gauss points: no "
                                        "shear locking)")
    planar: Literal["auto"] | bool = key(
        "auto", doc="`auto`: a static scene lying in a coordinate plane uses the planar model "
        "(out-of-plane components held at zero), and OUT says so; `false` never; `true` insists")
    warping_model: Literal["vlasov", "benscoter"] = key(
        "vlasov", doc="restrained warping, where a support holds the warping: `vlasov` (warping "
        "amplitude = twist rate) or `benscoter` (shear-deformable warping; needs the warping "
        "shear stiffness)")
    error_estimate: bool = key(
        True, doc="estimate the discretisation error of the results (tip position and rotation, "
        "reactions, frequencies, critical load factors) from a second solve on twice the "
        "elements (Richardson, rate 2 degree; OUT `error_estimate`); `false` skips that solve. "
        "Static (load control), buckling and modal analyses")
    accuracy: float | None = key(
        None, gt=0, lt=1, doc="relative tolerance: refine the mesh (more elements, the same "
        "degree) until every error estimate is below it; OUT `accuracy` lists the levels. In a "
        "structure (`rods[*]`): every rod refined by the same factor, to the smallest "
        "`accuracy` given on its rods",
        default_doc="none: the mesh of `elements` and `degree`")

    def __check__(self):
        if self.accuracy is not None and not self.error_estimate:
            raise Invalid("accuracy", "refines until the error estimate is below it: it needs "
                          "error_estimate (remove error_estimate: false)")
