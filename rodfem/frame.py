"""Rods in a frame rotating steadily: centrifugal and Coriolis terms from the kinetic energy.

The scene's ``frame: {angular_velocity: [wx, wy, wz], origin: [x, y, z]}`` (or ``rpm`` with
``axis``) says that every position, direction, load and support of the scene is written in a
frame turning at the constant angular velocity Omega about the point O (the components of Omega
are the same in the frame and in the inertial axes, since the frame turns about Omega).

**Absolute velocities.** With the centreline x = X + u, the triad Lambda (frame components),
the relative velocity v = x_t and angular velocity W (section components, Lambda^T Lambda_t =
skew W), the absolute velocity and angular velocity in section components are (source 003
(74)-(75): with the inertial triad e_i fixed, the blade triad's angular velocity has the section
components Omega_i of the frame's spin)

    V_I = Lambda^T (v + Omega x (x - O)),        W_I = W + Lambda^T Omega.

**Kinetic energy** per unit length with the section's 6x6 mass M (order (v1, v2, v3, w1, w2,
w3), DEVELOPERS.md; source 003 (52)-(53): m, the mass centre x^(g), I_ab)

    T = 1/2 [V_I; W_I]^T M [V_I; W_I] = T_rel + T_gyr + T_0,
    v_f = [Lambda^T (Omega x (x - O)); Lambda^T Omega]   (the frame's velocity of the section),
    T_0 = 1/2 v_f^T M v_f,     T_gyr = [V; W]^T M v_f,     T_rel = 1/2 [V; W]^T M [V; W].

T_0 depends on the configuration only: -T_0 is the **centrifugal potential**. A steady state in
the frame (q_t = 0) is a stationary point of the rod's energy minus int T_0 ds (Lagrange's
equations with q_t = 0; this is source 003 Sec. VIII's steady blade, (75)-(79), whose inertial
terms (78) are the centrifugal forces of (65) at constant Omega), so a static analysis in the frame
adds -lam int T_0 ds to the potential (:meth:`RotatingFrame.centrifugal_energy`; lam the load
factor: the steady state is reached by load steps in Omega^2). T_0 is written with the current
x and Lambda, so its second variation holds the geometric effects: centrifugal stiffening (the
tension rho A Omega^2 (L^2 - x^2)/2 of a blade resists flap and lag) and the trapeze and
propeller moments (Lambda^T Omega against the rotary inertia M_WW).

**Small vibrations** about a steady state q0 (rotation parameters the incremental theta, zero
at the committed state; q_t = (u_t, theta_t), w = spin(theta, theta_t)). Lagrange's equations
d/dt dT/dq_t - dT/dq + dPi/dq = 0 linearised about (q0, q_t = 0) give

    M q_tt + G q_t + K q = 0,    M = d2T/dq_t2,   G = B - B^T,   B = d2T/(dq_t dq),
    K = d2 (Pi - int T_0)/dq2 (the static tangent of the steady state),

because T_gyr = q_t . g(q) contributes d/dt g - (dg/dq)^T q_t = (B - B^T) q_t. G is skew
(gyroscopic: the Coriolis forces), K holds the centrifugal softening and stiffening. With
q = x e^{lambda t}, (K + lambda G + lambda^2 M) x = 0: a quadratic eigenproblem (SLEPc PEP,
:func:`rodfem.numerics.eigen.quadratic_eigenpairs`), lambda = i omega with omega the frequencies
in the rotating frame (:mod:`rodfem.gyroscopic`). UFL takes the derivatives of T written once
(:meth:`RotatingFrame.kinetic_energy`).

**Inertial forces in the frame** (dynamics). With P_I = M_vv V_I + M_vW W_I and
Pi_I = M_Wv V_I + M_WW W_I the section components of the absolute momenta, the balance laws of
:mod:`rodfem.dynamics.inertia` (source 001 (6.13); source 003 (56), (65)) read, with absolute
velocities,

    F = d/dt P_I + W_I x P_I,     M = d/dt Pi_I + W_I x Pi_I + V_I x P_I,
    d/dt V_I = Lambda^T (v_t + Omega x v) - W x V_I,    d/dt W_I = W_t - W x Lambda^T Omega,

(for a point mass: mu (a + 2 Omega x v + Omega x (Omega x r)), Coriolis and centrifugal). At rest
(v = W = v_t = W_t = 0) they reduce to the centrifugal force, the variation of -T_0, which the
static residual already carries; :meth:`RotatingFrame.inertia` returns the rest (Coriolis and the
relative inertia), for the time integrators.
"""

from __future__ import annotations

import math

import dolfinx
import ufl

import numpy as np

from crosssections import lean
from rodfem.errors import SceneError

__all__ = ["FrameSpec", "RotatingFrame", "frame_of_scene", "rpm_to_rad_s"]


def rpm_to_rad_s(rpm: float) -> float:
    """Revolutions per minute to rad per second (the time unit of rpm is the second)."""
    return float(rpm) * 2.0 * math.pi / 60.0


@lean.dataclass(frozen=True)
class FrameSpec:
    """A steadily rotating frame.

    Attributes:
        angular_velocity: Omega (radian/time), the same components in the frame and inertially.
        origin: a point O of the rotation axis (length).
        axis: the unit direction of the axis (Omega's direction, or the scene's ``axis`` when
            the speed is zero).
    """

    angular_velocity: tuple[float, float, float]
    origin: tuple[float, float, float] = (0.0, 0.0, 0.0)
    axis: tuple[float, float, float] = (0.0, 0.0, 1.0)

    def __post_init__(self):
        w = np.asarray(self.angular_velocity, dtype=float).reshape(3)
        o = np.asarray(self.origin, dtype=float).reshape(3)
        a = np.asarray(self.axis, dtype=float).reshape(3)
        if not (np.all(np.isfinite(w)) and np.all(np.isfinite(o)) and np.all(np.isfinite(a))):
            raise SceneError("frame: angular_velocity, origin and axis must be finite")
        if np.linalg.norm(w) > 0:
            a = w / np.linalg.norm(w)
        elif np.linalg.norm(a) == 0:
            raise SceneError("frame.axis must be a non-zero vector")
        else:
            a = a / np.linalg.norm(a)
        object.__setattr__(self, "angular_velocity", tuple(float(x) for x in w))
        object.__setattr__(self, "origin", tuple(float(x) for x in o))
        object.__setattr__(self, "axis", tuple(float(x) for x in a))

    @property
    def speed(self) -> float:
        """|Omega| in radian/time."""
        return float(np.linalg.norm(self.angular_velocity))

    @property
    def rpm(self) -> float:
        """|Omega| in revolutions per minute (time in seconds)."""
        return self.speed * 60.0 / (2.0 * math.pi)

    def summary(self) -> dict:
        """OUT ``frame``: angular velocity, origin, axis, and the speed in rpm."""
        return {"angular_velocity": list(self.angular_velocity), "origin": list(self.origin),
                "axis": list(self.axis), "rpm": self.rpm}

    def at_speed(self, omega: float) -> FrameSpec:
        """The same axis and origin at |Omega| = omega (radian/time)."""
        return FrameSpec(tuple(omega * np.asarray(self.axis)), self.origin, self.axis)

    def at_rpm(self, rpm: float) -> FrameSpec:
        return self.at_speed(rpm_to_rad_s(rpm))


def frame_of_scene(block) -> FrameSpec | None:
    """The :class:`FrameSpec` of a scene's ``frame`` block (None: no frame)."""
    if block is None:
        return None
    if block.angular_velocity is not None:
        return FrameSpec(tuple(block.angular_velocity), tuple(block.origin))
    axis = np.asarray(block.axis, dtype=float)
    axis = axis / np.linalg.norm(axis)
    w = rpm_to_rad_s(block.rpm or 0.0) * axis
    return FrameSpec(tuple(w), tuple(block.origin), tuple(axis))


class RotatingFrame:
    """The frame on a rod mesh: Omega and O in Constants, so that one compiled form serves
    every speed (a Campbell sweep changes :attr:`omega` only); the UFL of the module docstring.

    Args:
        mesh: the rod's mesh.
        spec: the frame.
    """

    def __init__(self, mesh, spec: FrameSpec):
        self.spec = spec
        self.omega = dolfinx.fem.Constant(mesh, np.asarray(spec.angular_velocity, dtype=float))
        self.origin = dolfinx.fem.Constant(mesh, np.asarray(spec.origin, dtype=float))
        self.mesh = mesh

    def set_spec(self, spec: FrameSpec) -> None:
        """Another speed (and axis) about the same origin (the forms read the Constants)."""
        if np.any(np.asarray(spec.origin) != np.asarray(self.spec.origin)):
            raise SceneError("a frame keeps its origin; build a new problem for another one")
        self.spec = spec
        self.omega.value[:] = spec.angular_velocity

    def position(self, model):
        """r = x - O: the centreline point from the axis point (UFL)."""
        return ufl.SpatialCoordinate(model.mesh) + model.u - self.origin

    def velocity(self, model, Lam=None):
        """v_f = (Lambda^T (Omega x r), Lambda^T Omega): the frame's velocity of the section in
        section components (UFL 3-vectors)."""
        Lam = model.triad() if Lam is None else Lam
        Om = self.omega
        return Lam.T * ufl.cross(Om, self.position(model)), Lam.T * Om

    def centrifugal_energy(self, model, M):
        """T_0 = 1/2 v_f^T M v_f per length (UFL; M the 6x6 mass as UFL): the centrifugal
        potential is its negative (module docstring)."""
        Vf, Wf = self.velocity(model)
        g = ufl.as_vector([Vf[0], Vf[1], Vf[2], Wf[0], Wf[1], Wf[2]])
        return 0.5 * ufl.dot(g, M * g)

    def kinetic_energy(self, model, M, rate):
        """T(q, q_t) per length with the relative rates ``rate`` (a Function of the model's
        space W whose (u, theta) parts are (u_t, theta_t)): the full kinetic energy of the
        module docstring, for the second derivatives M, B of the small vibrations."""
        Lam = model.triad()
        ut, tht = ufl.split(rate)[0], ufl.split(rate)[1]
        w = model.rotation.spin(model.theta, tht)
        Vf, Wf = self.velocity(model, Lam)
        V, W = Lam.T * ut + Vf, Lam.T * w + Wf
        g = ufl.as_vector([V[0], V[1], V[2], W[0], W[1], W[2]])
        return 0.5 * ufl.dot(g, M * g)

    def inertia(self, model, mass, Lam, v, W, vt, Wt):
        """Spatial inertial force and moment per length in the frame, minus their value at rest
        (module docstring): v, vt the relative velocity and acceleration (frame components), W,
        Wt the relative angular velocity and its rate (section components); ``mass`` a
        :class:`rodfem.dynamics.inertia.MassMatrix`."""
        Om = self.omega
        r = self.position(model)
        Vf, Wf = Lam.T * ufl.cross(Om, r), Lam.T * Om
        VI, WI = Lam.T * v + Vf, W + Wf
        PI = mass.vv * VI + mass.vW * WI
        PiI = mass.Wv * VI + mass.WW * WI
        VIt = Lam.T * (vt + ufl.cross(Om, v)) - ufl.cross(W, VI)
        WIt = Wt - ufl.cross(W, Wf)
        F = mass.vv * VIt + mass.vW * WIt + ufl.cross(WI, PI)
        Mo = mass.Wv * VIt + mass.WW * WIt + ufl.cross(WI, PiI) + ufl.cross(VI, PI)
        Pf = mass.vv * Vf + mass.vW * Wf
        Pif = mass.Wv * Vf + mass.WW * Wf
        F0 = ufl.cross(Wf, Pf)
        M0 = ufl.cross(Wf, Pif) + ufl.cross(Vf, Pf)
        return Lam * (F - F0), Lam * (Mo - M0)
