"""Scene schema, `supports` and `loads`: kinematic conditions, point, distributed, gravity,
pressure, fluid and towed-body loads (:mod:`rodfem.schema.scene` gathers the whole scene)."""

from __future__ import annotations

from typing import Literal

from crosssections.schema.core import Invalid, Schema, key, schema_class
from rodfem.schema.rod import (
    _HISTORY_DOC,
    _ORIGIN,
    DOFS,
    At,
    Dof,
    History,
    Vec2,
    Vec3,
    _check_history,
)

__all__ = ["Support", "PointLoad", "DistributedLoad", "PressureLoad", "FluidBlock", "FluidLoad",
           "BodyBlock", "BodyLoad", "GravityLoad", "Load", "Profile"]

# -- supports and loads -------------------------------------------------------------------------
@schema_class
class Support(Schema):
    """A kinematic condition at one point of the rod."""

    at: At = key(doc="`start`, `end`, an arc length in [0, L], or a point [x, y, z] on the rod")
    clamp: bool = key(False, doc="all six components held (ux, uy, uz, rx, ry, rz)")
    pin: bool = key(False, doc="ux, uy, uz held")
    fix: tuple[Dof, ...] = key((), doc="components held: any of ux, uy, uz, rx, ry, rz "
                               "(rotation components are spatial increments)")
    displacement: Vec3 | None = key(None, doc="prescribed displacement reached at load factor "
                                    "1 (holds ux, uy, uz)", unit="length")
    rotation_rad: Vec3 | None = key(None, doc="prescribed rotation vector about a fixed axis, "
                                    "reached at load factor 1 (holds rx, ry, rz)", unit="radian",
                                    aliases=("rotation",))
    rotation_deg: Vec3 | None = key(None, doc="the same in degrees", unit="degree")
    warping: Literal["fixed", "free", "auto"] = key(
        "auto", doc="`fixed`: the section cannot warp there; `free`; `auto`: fixed at clamps of "
        "open thin-walled sections (GJ / GJ_unwarped < 0.1), else free")
    label: str | None = key(None, doc="name used in OUT", default_doc="`at` when it is start or "
                            "end, else the index")
    history: History | None = key(None, doc="prescribed displacement and rotation: "
                                  + _HISTORY_DOC, default_doc="constant 1 in dynamics")

    def __check__(self):
        _check_history(self.history)
        if self.rotation_rad is not None and self.rotation_deg is not None:
            raise Invalid("", "gives rotation (rotation_rad) and rotation_deg: give one of them")
        if not self.held:
            raise Invalid("", "fixes nothing: use clamp: true, pin: true, fix: [...], "
                          "displacement: [...] or rotation: [...]")
        if len(set(self.fix)) < len(self.fix):
            raise Invalid("fix", f"repeats a component: {list(self.fix)}")

    @property
    def held(self) -> tuple[str, ...]:
        """The components this support holds, in the order ux .. rz."""
        fixed: set[str] = set(self.fix)
        if self.clamp:
            fixed |= set(DOFS)
        if self.pin or self.displacement is not None:
            fixed |= {"ux", "uy", "uz"}
        if self.rotation_rad is not None or self.rotation_deg is not None:
            fixed |= {"rx", "ry", "rz"}
        return tuple(d for d in DOFS if d in fixed)

    @property
    def rotation(self) -> Vec3:
        """The prescribed rotation vector in radians (zero if none)."""
        import math
        if self.rotation_deg is not None:
            return tuple(math.radians(x) for x in self.rotation_deg)  # type: ignore[return-value]
        return self.rotation_rad if self.rotation_rad is not None else (0.0, 0.0, 0.0)


_OFFSET_DOC = ("[x1, x2] in the section axes: the force acts at r + x1 d1 + x2 d2, so its "
               "moment about the centreline turns with the section")


@schema_class
class PointLoad(Schema):
    """A force and/or moment at a point (dead unless `follower: true`)."""

    __schema_select__ = None
    __schema_name__ = "point load"

    at: At = key(doc="where: as for supports")
    force: Vec3 | None = key(None, doc="force [fx, fy, fz]", unit="force")
    moment: Vec3 | None = key(None, doc="moment [mx, my, mz]", unit="force*length")
    follower: bool = key(False, doc="turn force and moment with the section (given in the "
                         "reference configuration); dead by default")
    offset: Vec2 | None = key(None, doc=_OFFSET_DOC, unit="length")
    label: str | None = key(None, doc="name used in OUT")
    history: History | None = key(None, doc=_HISTORY_DOC, default_doc="constant 1 in dynamics")

    def __check__(self):
        _check_history(self.history)
        if self.force is None and self.moment is None:
            raise Invalid("", "needs force: [fx, fy, fz] and/or moment: [mx, my, mz]")
        if self.offset is not None and self.force is None:
            raise Invalid("offset", "moves the point where the force acts: give force too")


#: a piecewise-linear profile along the rod: [[s0, [fx, fy, fz]], [s1, [...]], ...]
Profile = tuple[tuple[float, Vec3], ...]
_PROFILE_DOC = ("; or a table [[s0, [fx, fy, fz]], [s1, [...]], ...] of arc lengths "
                "(increasing) and values, linear between rows and zero outside [s0, s_last]")


def _check_part(obj) -> None:
    a, b = obj.from_, obj.to
    if a is not None and b is not None and b <= a:
        raise Invalid("to", f"= {b:g} must be greater than from = {a:g}")


def _check_profile(value, name: str) -> None:
    if value is None or not value or not isinstance(value[0], tuple):
        return
    s = [row[0] for row in value]
    if len(s) < 2:
        raise Invalid(name, "a table needs at least two rows [s, [fx, fy, fz]]")
    if any(b <= a for a, b in zip(s, s[1:])):
        raise Invalid(name, f"the table's arc lengths must increase strictly, got {s}")


@schema_class
class DistributedLoad(Schema):
    """A force and/or moment per unit reference length: uniform or varying linearly, along the
    whole rod or a part [from, to] of it."""

    __schema_select__ = ("distributed", "distributed_moment")
    __schema_name__ = "distributed load"

    distributed: Vec3 | Profile | None = key(None, doc="force per length [fx, fy, fz]"
                                             + _PROFILE_DOC, unit="force/length")
    distributed_moment: Vec3 | Profile | None = key(None, doc="moment per length [mx, my, mz]"
                                                    + _PROFILE_DOC, unit="force")
    from_: float | None = key(None, ge=0, doc="the part of the rod loaded starts at this arc "
                              "length", default_doc="0", unit="length")
    to: float | None = key(None, ge=0, doc="... and ends at this arc length",
                           default_doc="L", unit="length")
    offset: Vec2 | None = key(None, doc=_OFFSET_DOC, unit="length")
    follower: bool = key(False, doc="turn with the section")
    rods: tuple[str, ...] | None = key(None, min_items=1, doc="scenes with `rods`: the names "
                                       "of the rods it acts on", default_doc="every rod")
    label: str | None = key(None, doc="name used in OUT")
    history: History | None = key(None, doc=_HISTORY_DOC, default_doc="constant 1 in dynamics")

    def __check__(self):
        _check_history(self.history)
        _check_part(self)
        _check_profile(self.distributed, "distributed")
        _check_profile(self.distributed_moment, "distributed_moment")
        if self.offset is not None and self.distributed is None:
            raise Invalid("offset", "moves the line where the force acts: give distributed too")


@schema_class
class PressureLoad(Schema):
    """A follower force per unit current length normal to the deformed rod in a plane (the
    hydrostatic pressure on a ring or an arch)."""

    __schema_select__ = "pressure"
    __schema_name__ = "pressure"

    pressure: float = key(doc="p: the force per unit current length p n x t (t the deformed "
                          "tangent, n the plane's normal); along a curve running anticlockwise "
                          "about n, p > 0 pushes towards the centre of curvature",
                          unit="force/length")
    plane: Vec3 = key(doc="normal n of the plane the pressure acts in")
    from_: float | None = key(None, ge=0, doc="the part loaded starts at this arc length",
                              default_doc="0", unit="length")
    to: float | None = key(None, ge=0, doc="... and ends at this arc length", default_doc="L",
                           unit="length")
    label: str | None = key(None, doc="name used in OUT")
    history: History | None = key(None, doc=_HISTORY_DOC, default_doc="constant 1 in dynamics")

    def __check__(self):
        _check_history(self.history)
        _check_part(self)
        if not any(self.plane):
            raise Invalid("plane", "must be a non-zero vector (the plane's normal)")


@schema_class
class FluidBlock(Schema):
    """A uniform flow around the rod (steady tow: in the ship's frame, the flow is minus the
    tow velocity)."""

    density: float = key(gt=0, doc="rho, the fluid's density", unit="mass/length^3")
    velocity: Vec3 = key(_ORIGIN, doc="U, the flow's velocity in the frame of the analysis "
                         "(steady tow: minus the tow velocity)", unit="length/time")
    normal_drag: float = key(0.0, ge=0, doc="C_n: normal drag 1/2 rho C_n d |v_n| v_n per unit "
                             "current length (cross-flow principle)")
    tangential_drag: float = key(0.0, ge=0, doc="C_t: tangential drag 1/2 rho C_t pi d |v_t| "
                                 "v_t per unit current length")
    diameter: float | None = key(None, gt=0, doc="d: the drag diameter, and the displaced area "
                                 "pi d^2/4 of the buoyancy", unit="length",
                                 default_doc="none: no drag; buoyancy from the section's area")
    buoyancy: bool = key(True, doc="rho A g upward per unit length with `gravity` (A: pi d^2/4 "
                         "from `diameter`, or the section's area); nothing without gravity")

    def __check__(self):
        if (self.normal_drag or self.tangential_drag) and self.diameter is None:
            raise Invalid("diameter", "is needed by the drag (normal_drag, tangential_drag)")


@schema_class
class FluidLoad(Schema):
    """Drag by the cross-flow principle and buoyancy of a uniform flow, on the whole rod."""

    __schema_select__ = "fluid"
    __schema_name__ = "fluid"

    fluid: FluidBlock = key(doc="density, velocity, normal_drag, tangential_drag, diameter, "
                            "buoyancy")
    label: str | None = key(None, doc="name used in OUT")


@schema_class
class BodyBlock(Schema):
    """A towed body: drag along the flow and downward lift (source 003 (69))."""

    drag_area: float = key(ge=0, doc="C_D S: drag 1/2 rho C_D S |U|^2 along the flow",
                           unit="length^2")
    lift_area: float = key(0.0, doc="C_L S: lift 1/2 rho C_L S |U|^2 normal to the flow, "
                           "positive downward (a depressor)", unit="length^2")
    density: float | None = key(None, gt=0, doc="the fluid's density",
                                default_doc="the `fluid` load's", unit="mass/length^3")
    lift_direction: Vec3 | None = key(None, doc="direction of positive lift",
                                      default_doc="gravity made normal to the flow (downward)")


@schema_class
class BodyLoad(Schema):
    """A towed body at a point: its drag and lift in the scene's `fluid` flow (a dead force
    that grows with the square of the flow's speed)."""

    __schema_select__ = "body"
    __schema_name__ = "towed body"

    at: At = key(doc="where: as for supports (a towed body: `end`)")
    body: BodyBlock = key(doc="drag_area, lift_area, density, lift_direction")
    label: str | None = key(None, doc="name used in OUT")


@schema_class
class GravityLoad(Schema):
    """Gravity: force per length = mass per length x g, at the section's mass centre."""

    __schema_select__ = "gravity"
    __schema_name__ = "gravity"

    gravity: Vec3 = key(doc="acceleration [gx, gy, gz]", unit="length/time^2")
    label: str | None = key(None, doc="name used in OUT")
    history: History | None = key(None, doc=_HISTORY_DOC, default_doc="constant 1 in dynamics")

    def __check__(self):
        _check_history(self.history)


Load = GravityLoad | DistributedLoad | PressureLoad | FluidLoad | BodyLoad | PointLoad
