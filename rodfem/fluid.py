"""Fluid loads on a rod: drag by the cross-flow principle, buoyancy, towed bodies, and the steady
tow of a cable as a static problem in the frame that moves with the ship.

**The flow.** A uniform fluid of density rho moves with velocity U (``velocity``) in the frame of
the analysis; in a steady tow that frame moves with the ship, so U is minus the tow velocity and
the rod is at rest in it: the relative flow at every point is v = c U, c the fraction of the
flow reached by the continuation below (1 in the final state). Source 003 Sec. VII poses the
steady planar tow in exactly this frame: "all variables in Eqs. (58-65) are independent of time"
and V_i = Omega_i = 0 (66), the hydrodynamic forces entering as the external force f^(E) of
(67a)-(67b).

**Drag (cross-flow principle**, Hoerner, *Fluid-Dynamic Drag*, ch. 3: an inclined cylinder's
drag follows from the flow's component normal to its axis, plus a small skin friction along
it). With t = r'/|r'| the unit tangent of the deformed centreline
(r' = R' + u' by reference arc length), split v = v_t t + v_n, v_t = v . t, v_n = v - v_t t.
The force per unit *current* length is

    f_D = 1/2 rho d [C_n |v_n| v_n + pi C_t |v_t| v_t t]                                  (1)

(``normal_drag`` C_n on the projected area d, ``tangential_drag`` C_t on the wetted perimeter
pi d, d the ``diameter``), and per unit reference length |r'| f_D: the drag acts on the stretched
cable. It depends on the deformed tangent, so it is a follower load that is not the variation of
any potential. Its virtual work

    G_D = int lam |r'| f_D(r') . delta u ds                                                (2)

is linearised exactly: the tangent is ``ufl.derivative`` of (2) in the direction of the trial
function, through r' (d|r'| = t . delta u', dt = (I - t t^T) delta u'/|r'|). |v_n| is taken as
sqrt(v_n . v_n + eps^2) with eps = 1e-9 |U| (the derivative of |x| x is continuous at x = 0
but its UFL expression divides by |x|); the force changes by at most eps |v_n| < 1e-9 |U||v_n|.
|v_t| v_t uses ``abs``, whose derivative sign(v_t) is exact at 0.

**Buoyancy.** The displaced fluid pushes up with rho A (-g) per unit reference length (A the
displaced area: pi d^2 / 4 from ``diameter``, or the section's area; the volume of a stretched
cable is taken as conserved): a dead load with potential -lam (-rho A g) . u, acting at the
centreline (the centre of the displaced area), beside the weight mu g of :mod:`rodfem.loads`
at the mass centre. The submerged weight per length is w = (mu - rho A) |g|.

**A towed body** at a point of the rod (``body: {drag_area, lift_area, density}``): drag
D = 1/2 rho (C_D S) |U|^2 along U and lift L = 1/2 rho (C_L S) |U|^2 normal to U, positive
downward (gravity made normal to U, or ``lift_direction``): source 003 (69) applies exactly these
two forces, "drag and downward lift forces exerted on the lower cable terminus by the towed body",
N1(l) = L sin phi(l) - D cos phi(l), N3(l) = L cos phi(l) + D sin phi(l). The body is a point
load (:class:`rodfem.loads.PointLoad` with ``flow=True``) whose value follows c^2: it is dead
(a body aligned with the flow does not turn with the cable's end).

The tow is solved as a static problem in two stages, still water, then the flow
(:mod:`rodfem.cables`); these loads give it the fraction c of the flow through
``problem.flow_speed``.
"""

from __future__ import annotations

import dolfinx
import ufl

import numpy as np

from crosssections import lean

__all__ = ["FluidLoad", "body_force", "has_flow", "EPS_REL"]

#: regularisation of |v_n| relative to |U| (module docstring)
EPS_REL = 1e-9


@lean.dataclass(frozen=True)
class FluidLoad:
    """A uniform flow's drag (1) and buoyancy on the whole rod (module docstring).

    Attributes:
        density: rho (mass/length^3). velocity: U (spatial, length/time).
        normal_drag, tangential_drag: C_n, C_t (dimensionless).
        diameter: d (length; None: no drag).
        buoyancy_area: A (length^2; 0: no buoyancy; None: the section's area, set by
            :func:`rodfem.build.with_section_area`). gravity: g (length/time^2), None without
            gravity (then no buoyancy).
    """

    density: float
    velocity: tuple[float, float, float]
    normal_drag: float = 0.0
    tangential_drag: float = 0.0
    diameter: float | None = None
    buoyancy_area: float | None = 0.0
    gravity: tuple[float, float, float] | None = None
    label: str = "fluid"
    history: None = None

    def __post_init__(self):
        if not self.density > 0:
            raise ValueError(f"fluid.density = {self.density!r} must be positive")
        if (self.normal_drag or self.tangential_drag) and self.diameter is None:
            raise ValueError("fluid drag needs the diameter: add fluid.diameter")

    breaks: tuple[float, ...] = ()

    @property
    def speed(self) -> float:
        return float(np.linalg.norm(self.velocity))

    @property
    def drags(self) -> bool:
        return self.speed > 0 and bool(self.normal_drag or self.tangential_drag)

    @property
    def buoyancy(self) -> np.ndarray | None:
        """-rho A g per unit reference length (None: none)."""
        if self.gravity is None or self.buoyancy_area == 0:
            return None
        return -self.density * self.buoyancy_area * np.asarray(self.gravity, float)

    def in_plane(self, axis: int) -> bool:
        return abs(self.velocity[axis]) == 0

    def drag_per_length(self, tangent) -> np.ndarray:
        """(1) per unit current length at unit tangents ``tangent`` (n, 3), full flow (numpy)."""
        t = np.atleast_2d(np.asarray(tangent, float))
        t = t / np.linalg.norm(t, axis=1, keepdims=True)
        v = np.asarray(self.velocity, float)
        vt = t @ v
        vn = v - vt[:, None] * t
        d = self.diameter or 0.0
        return 0.5 * self.density * d * (self.normal_drag * np.linalg.norm(vn, axis=1)[:, None]
                                          * vn + np.pi * self.tangential_drag
                                          * (np.abs(vt) * vt)[:, None] * t)

    def terms(self, problem, spin, lam):
        """(potential of the buoyancy, virtual work (2) of the drag), scaled by ``lam`` (UFL)."""
        m = problem.model
        du = m.tests[0]
        Pi, work = 0, 0
        b = self.buoyancy
        if b is not None:
            Pi = -lam * ufl.dot(dolfinx.fem.Constant(m.mesh, b), m.u) * m.state.dx
        if self.drags:
            d = float(self.diameter)
            k = dolfinx.fem.Constant(m.mesh, np.array([
                0.5 * self.density * d * self.normal_drag,
                0.5 * self.density * d * np.pi * self.tangential_drag,
                (EPS_REL * self.speed) ** 2]))
            v = problem.flow_speed * dolfinx.fem.Constant(m.mesh, np.asarray(self.velocity,
                                                                             float))
            rp = m.tangent()
            J = ufl.sqrt(ufl.dot(rp, rp))
            t = rp / J
            vt = ufl.dot(v, t)
            vn = v - vt * t
            vn_abs = ufl.sqrt(ufl.dot(vn, vn) + k[2])
            f = J * (k[0] * vn_abs * vn + k[1] * abs(vt) * vt * t)
            work = lam * ufl.dot(f, du) * m.state.dx
        return Pi, work


def body_force(velocity, density: float, drag_area: float, lift_area: float,
               gravity=None, lift_direction=None) -> np.ndarray:
    """The force of a towed body at the full flow U: D U/|U| + L e_L (module docstring), with
    D = 1/2 rho C_D S |U|^2, L = 1/2 rho C_L S |U|^2 and e_L the unit ``lift_direction``, or
    gravity's direction made normal to U (downward lift, source 003 (69))."""
    U = np.asarray(velocity, float)
    speed = float(np.linalg.norm(U))
    if speed == 0:
        return np.zeros(3)
    e_u = U / speed
    q = 0.5 * density * speed**2
    F = q * drag_area * e_u
    if lift_area:
        if lift_direction is not None:
            e = np.asarray(lift_direction, float)
        elif gravity is not None:
            e = np.asarray(gravity, float)
        else:
            raise ValueError("a towed body's lift needs a direction: give body.lift_direction "
                             "or a gravity load (lift is positive downward)")
        e = e - (e @ e_u) * e_u
        if np.linalg.norm(e) <= 1e-12 * max(np.linalg.norm(np.asarray(e, float)), 1.0):
            raise ValueError("the lift direction is along the flow: give body.lift_direction "
                             "normal to the flow")
        F = F + q * lift_area * e / np.linalg.norm(e)
    return F


def has_flow(problem) -> bool:
    """Whether a problem carries loads that follow the flow (drag, towed bodies)."""
    return (any(isinstance(d, FluidLoad) and d.drags for d in problem.distributed)
            or any(getattr(p, "flow", False) and any(p.force) for p in problem.point_loads))
