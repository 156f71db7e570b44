"""Scene schema, `analysis` and `frame`: static, buckling, modal, Campbell and dynamic
analyses, and the rotating frame (:mod:`rodfem.schema.scene` gathers the whole scene)."""

from __future__ import annotations

from typing import Literal

from crosssections.schema.core import Invalid, Schema, key, schema_class
from rodfem.schema.rod import _ORIGIN, Vec3

__all__ = ["StaticAnalysis", "BucklingAnalysis", "ModalAnalysis", "CampbellAnalysis",
           "DynamicInitial", "DampingBlock", "DynamicAnalysis", "FrameBlock"]

# -- analyses -----------------------------------------------------------------------------------
@schema_class
class StaticAnalysis(Schema):
    """Load factor 0 -> 1 in steps (a failed step is halved), or arc-length continuation."""

    __schema_select__ = None  # the default analysis

    kind: Literal["static"] = key("static", doc="`static`")
    steps: int = key(1, ge=1, doc="equal load increments (arc length: sets the first length)")
    max_cuts: int | None = key(None, ge=0, le=60, doc="consecutive halvings of a failed step "
                               "before giving up", default_doc="`solver.max_cuts`")
    grow: bool = key(False, doc="let easy steps grow beyond the nominal increment")
    continuation: Literal["load", "arclength"] = key(
        "load", doc="`load`: load stepping; `arclength`: Crisfield's cylindrical arc length "
        "through limit points")
    arc_length: float | None = key(None, gt=0, doc="arc length: the first length",
                                   default_doc="that of a 1/steps load step along the tangent")
    max_steps: int | None = key(None, ge=1, doc="arc length: the step limit (then not "
                                "converged)", default_doc="50 x steps")
    stop_at_limit: bool = key(False, doc="arc length: stop (converged) two steps past the first "
                              "limit point; OUT `limit_load_factor`")
    load_factors: tuple[float, ...] | None = key(
        None, min_items=1, doc="the 3D solid: the load factors of the steps, increasing",
        default_doc="`steps` equal increments")
    flow_steps: int | None = key(None, ge=1, doc="a `fluid` flow or a towed `body`: the loads "
                                 "first reach load factor 1 in still water, then the flow's "
                                 "speed goes from 0 to its value in this many equal steps",
                                 default_doc="`steps`")
    stiff_start: Literal["auto"] | bool = key(
        "auto", doc="start with the bending stiffness raised so that the rod carries the loads "
        "as a beam, then release it in steps (a cable from an unstressed reference); `auto`: "
        "for a cable (EI/(EA L^2) <= 1e-8) whose loads would bend it by more than L/80")

    def __check__(self):
        lf = self.load_factors
        if lf is not None and any(b <= a for a, b in zip(lf, lf[1:])):
            raise Invalid("load_factors", f"must increase, got {list(lf)}")


@schema_class
class BucklingAnalysis(Schema):
    """A static solve to a reference load, then linearised buckling about that state."""

    kind: Literal["buckling"] = key(doc="`buckling`")
    load_factor: float = key(1e-3, gt=0, doc="reference state of the buckling analysis")
    steps: int = key(1, ge=1, doc="load steps to the reference state")
    modes: int = key(3, ge=1, le=200, doc="critical load factors and modes wanted")
    refine: int = key(0, ge=0, le=100, doc="move the state to the estimate n times (converges "
                      "to the critical load of the nonlinear model)")


@schema_class
class ModalAnalysis(Schema):
    """Natural frequencies and mode shapes about the state at `load_factor`."""

    kind: Literal["modal"] = key(doc="`modal`")
    modes: int = key(6, ge=1, le=500, doc="number of modes (a rod without supports: of elastic "
                     "modes, after its six rigid-body modes, kind `rigid_body`)")
    load_factor: float = key(0.0, doc="prestress state (0: the reference)")
    steps: int = key(1, ge=1, doc="load steps to the prestress state")
    shift: float = key(0.0, ge=0, doc="shift-and-invert target omega^2",
                       unit="1/time^2")


@schema_class
class CampbellAnalysis(Schema):
    """In a rotating frame: the steady state and the rotating modes at each speed, modes
    tracked across speeds by their shapes (MAC): the Campbell diagram."""

    kind: Literal["campbell"] = key(doc="`campbell`")
    rpm: tuple[float, ...] = key(min_items=2, ge=0, doc="the speeds, increasing (frame.axis "
                                 "and frame.origin give the axis; the time unit is the second)",
                                 unit="1/minute")
    modes: int = key(6, ge=1, le=100, doc="modes tracked")
    extra_modes: int = key(4, ge=0, le=100, doc="modes computed beyond `modes` at each speed, "
                           "so that a tracked mode that crosses others is still found")
    load_factor: float = key(0.0, doc="factor on the scene's loads at every speed (0: the "
                             "centrifugal loads only)")
    steps: int = key(1, ge=1, doc="load steps to the steady state at the first speed (and "
                     "between speeds)")
    harmonics: int = key(4, ge=0, le=50, doc="per-revolution lines 1P .. nP drawn on the "
                         "picture (`output.plot`)")

    def __check__(self):
        r = list(self.rpm)
        if any(b <= a for a, b in zip(r, r[1:])):
            raise Invalid("rpm", f"must increase strictly, got {r}")


@schema_class
class DynamicInitial(Schema):
    """The state at t = 0: the reference, or a static state, with a uniform velocity."""

    velocity: Vec3 = key(_ORIGIN, doc="uniform velocity (spatial)", unit="length/time")
    angular_velocity: Vec3 = key(_ORIGIN, doc="uniform angular velocity (spatial)",
                                 unit="radian/time")
    load_factor: float = key(0.0, doc="start from the static state at this load factor (0: the "
                             "reference)")
    steps: int = key(1, ge=1, doc="load steps to that static state")


@schema_class
class DampingBlock(Schema):
    """Rayleigh damping."""

    mass: float = key(0.0, ge=0, doc="alpha: times the momenta", unit="1/time")
    stiffness: float = key(0.0, ge=0, doc="beta: times the section stiffness on the strain "
                           "rates", unit="time")


@schema_class
class DynamicAnalysis(Schema):
    """Implicit time integration from t = 0 to t_end (rodfem.dynamics)."""

    kind: Literal["dynamic"] = key(doc="`dynamic`")
    t_end: float = key(gt=0, doc="end time", unit="time")
    dt: float = key(gt=0, doc="nominal time step (a step that does not converge is halved)",
                    unit="time")
    scheme: Literal["generalized_alpha", "energy_momentum"] = key(
        "generalized_alpha", doc="`generalized_alpha` (Chung-Hulbert on the rod's Lie group, "
        "spectral radius `rho_inf`) or `energy_momentum` (conserves energy and momenta of the "
        "free rod)")
    rho_inf: float = key(1.0, ge=0, le=1, doc="generalized-alpha: spectral radius at infinite "
                         "frequency (1: no numerical dissipation)")
    output_every: int = key(1, ge=1, doc="a history record every this many nominal steps")
    max_cuts: int = key(10, ge=0, le=60, doc="consecutive halvings of a failing step")
    initial: DynamicInitial = key(default_factory=DynamicInitial, doc="the state at t = 0")
    damping: DampingBlock = key(default_factory=DampingBlock, doc="Rayleigh damping")

    def __check__(self):
        from crosssections.schema.core import given
        if self.scheme == "energy_momentum" and "rho_inf" in given(self):
            raise Invalid("rho_inf", "is a setting of scheme: generalized_alpha; the "
                          "energy-momentum scheme has no numerical dissipation")
        if self.dt > self.t_end:
            raise Invalid("dt", f"= {self.dt:g} is longer than t_end = {self.t_end:g}")


# -- the rotating frame -------------------------------------------------------------------------
@schema_class
class FrameBlock(Schema):
    """The scene is written in a frame rotating steadily about `origin` (rodfem.frame):
    static analyses find the steady state under the centrifugal loads, dynamic ones add the
    Coriolis forces, modal ones linearise about the steady state with the gyroscopic matrix."""

    angular_velocity: Vec3 | None = key(None, doc="Omega [wx, wy, wz] (same components in the "
                                        "frame and inertially)", unit="radian/time")
    rpm: float | None = key(None, ge=0, doc="the speed in revolutions per minute, about "
                            "`axis` (time unit: the second)", unit="1/minute")
    axis: Vec3 | None = key(None, doc="direction of the rotation axis (with `rpm`, or alone "
                            "for `analysis: {kind: campbell}`)")
    origin: Vec3 = key(_ORIGIN, doc="a point of the rotation axis", unit="length")

    def __check__(self):
        if self.angular_velocity is not None:
            if self.rpm is not None or self.axis is not None:
                raise Invalid("", "gives angular_velocity and rpm/axis: give one of them")
            return
        if self.axis is None:
            raise Invalid("", "needs angular_velocity: [wx, wy, wz] (rad/time) or axis: "
                          "[ax, ay, az] with rpm: N")
        if not any(self.axis):
            raise Invalid("axis", "must be a non-zero vector")
