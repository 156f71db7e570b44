"""Constitutive laws of the rod: strain energy per unit reference length psi(eta, nu).

Strains in section components (source 001 (6.7), (6.16)): eta = (eta1, eta2, eta3) (shear along d1,
shear along d2, extension), nu = (nu1, nu2, nu3) (bending about d1, bending about d2, torsion), the
order of the 6x6 (DEVELOPERS.md). Resultants follow by differentiation, n_i = dpsi/deta_i,
m_i = dpsi/dnu_i (source 001 (6.26)), done by UFL.

Laws:

* :class:`QuadraticLaw`: psi = 1/2 g^T K g with the full 6x6 K (source 001 (6.28)-(6.32), every
  coupling allowed, e.g. stretch-twist c33 of (6.50)).
* :class:`OffsetLaw`: the axial/bending part about a tension centre and the shear/torsion part about
  a shear centre, both offset from the centreline (source 003 (43a)-(45a), (49)):
  N3 = EA (eta3 + x2n nu1 - x1n nu2), M3 = GJ nu3 + x1s n2 - x2s n1. Quadratic, with an explicit
  6x6 (:meth:`OffsetLaw.stiffness_matrix`).
* :class:`NonlinearLaw`: source 002's energy W(e, k; alpha) of a Kirchhoff-hypothesis rod of an
  isotropic material, with the lateral contraction alpha fixed by the traction-free condition
  (58)-(59). See the class docstring for the re-derivation.
"""

from __future__ import annotations

import copy
from typing import ClassVar

import ufl

import numpy as np

from crosssections import lean
from rodfem.errors import SectionError

__all__ = ["ConstitutiveLaw", "QuadraticLaw", "OffsetLaw", "NonlinearLaw", "check_stiffness",
           "shear_center_from_stiffness", "bending_scaled"]


def check_stiffness(K: np.ndarray, *, rows=range(6), what="section stiffness") -> np.ndarray:
    """Validate a 6x6 stiffness: finite, symmetric, positive definite on ``rows``."""
    K = np.asarray(K, dtype=float)
    if K.shape != (6, 6) or not np.all(np.isfinite(K)):
        raise SectionError(f"{what} must be a finite 6x6 matrix in the order "
                           "(eta1, eta2, eta3, nu1, nu2, nu3)")
    if not np.allclose(K, K.T, rtol=1e-8, atol=1e-12 * np.abs(K).max()):
        raise SectionError(f"{what} must be symmetric")
    idx = list(rows)
    sub = K[np.ix_(idx, idx)]
    names = ["GA1", "GA2", "EA", "EI1", "EI2", "GJ"]
    for i in idx:
        if not K[i, i] > 0:
            raise SectionError(f"{what}: {names[i]} (diagonal entry {i}) = {K[i, i]!r} must be "
                               "positive")
    if np.linalg.eigvalsh(sub).min() <= 0:
        raise SectionError(f"{what} is not positive definite (check the couplings)")
    return K


def shear_center_from_stiffness(K: np.ndarray) -> tuple[float, tuple[float, float]]:
    """Torsional stiffness about the shear centre, and the shear centre S = (x1s, x2s), of a 6x6.

    With the compliance F = K^-1, a shear force through S causes no twist:
    F[5,0] - x2s F[5,5] = 0 and F[5,1] + x1s F[5,5] = 0 (exact for :class:`OffsetLaw`, whose
    torsion row of T^-1 is e6: source 003 (45a)); 1 / F[5,5] is the torsional stiffness with
    every other resultant zero (GJ of the offset law).
    """
    F = np.linalg.inv(np.asarray(K, dtype=float))
    return 1.0 / F[5, 5], (float(-F[5, 1] / F[5, 5]), float(F[5, 0] / F[5, 5]))


class ConstitutiveLaw:
    """Interface: ``energy(eta, nu, state)`` returns psi as UFL."""

    name = "base"
    #: whether the law gives shear stiffness (needed by the Cosserat model)
    has_shear = True

    def energy(self, eta, nu, state):  # pragma: no cover - interface
        raise NotImplementedError

    def stiffness_matrix(self) -> np.ndarray:  # pragma: no cover - interface
        """The 6x6 tangent at zero strain."""
        raise NotImplementedError

    def stiffness_ufl(self, state):
        """The 6x6 tangent at zero strain for forms on ``state`` (a Constant here; a quadrature
        Function where the section varies along the rod, :mod:`rodfem.stations`)."""
        import dolfinx
        return dolfinx.fem.Constant(state.mesh, np.ascontiguousarray(self.stiffness_matrix()))

    def update(self, model) -> float:
        """Update internal state after a converged solve; return the relative change (0: none)."""
        return 0.0

    def constants(self):
        return []

    #: attributes that hold objects of one mesh (constants, fields), built on first use
    _mesh_state: ClassVar[tuple[str, ...]] = ("_c",)

    def unbound(self) -> ConstitutiveLaw:
        """A copy of this law with none of its mesh-bound state (the same section on another
        mesh: rodfem.accuracy's second discretisation)."""
        new = copy.copy(self)
        for name in self._mesh_state:
            if hasattr(new, name):
                setattr(new, name, None)
        return new
    def set_bending_factor(self, beta: float) -> None:
        """Scale the bending and torsion stiffness by ``beta`` in the compiled forms (the
        stiffened start of a cable, :mod:`rodfem.cables`); 1 restores the law."""
        raise NotImplementedError(f"the {self.name} law cannot scale its bending stiffness")


def bending_scaled(K: np.ndarray, beta: float) -> np.ndarray:
    """D K D with D = diag(1, 1, 1, sqrt(beta) x 3): the bending/torsion block times beta, its
    coupling with the forces times sqrt(beta) (positive definite for every beta > 0)."""
    d = np.array([1.0, 1.0, 1.0] + [np.sqrt(beta)] * 3)
    return np.asarray(K, float) * np.outer(d, d)


class QuadraticLaw(ConstitutiveLaw):
    """psi = 1/2 [eta; nu]^T K [eta; nu], source 001 (6.28); K held in a dolfinx Constant.

    Forms depend on K only through a Constant, so one compiled form serves every section.
    """

    name = "quadratic"

    def __init__(self, K: np.ndarray):
        self.K = check_stiffness(K)
        self._c = None

    def _const(self, state):
        if self._c is None:
            import dolfinx
            self._c = dolfinx.fem.Constant(state.mesh, np.asarray(self.K, dtype=float))
        return self._c

    def energy(self, eta, nu, state):
        K = self._const(state)
        g = ufl.as_vector([eta[0], eta[1], eta[2], nu[0], nu[1], nu[2]])
        return 0.5 * ufl.dot(g, K * g)

    def stiffness_matrix(self):
        return self.K.copy()

    def set_bending_factor(self, beta: float) -> None:
        if self._c is not None:
            self._c.value[:] = bending_scaled(self.K, beta)


@lean.dataclass
class OffsetLaw(ConstitutiveLaw):
    """Tension centre (x1n, x2n) and shear centre (x1s, x2s) offset from the centreline.

    Source 003 (43a), (45a) in our notation (m1 = int x2 sigma33, m2 = -int x1 sigma33): the axial
    strain of a fibre is eta3 + x2 nu1 - x1 nu2; the shear strains of the section at the shear
    centre are gamma1 = eta1 - x2s nu3, gamma2 = eta2 + x1s nu3 (rigid section: P^T(r + x_a d_a)'
    = P^T r' + nu x x). Energy
    psi = 1/2 EA e_c^2 + 1/2 [nu1 nu2] EI_c [nu1 nu2]^T + 1/2 GA1 g1^2 + 1/2 GA2 g2^2 + 1/2 GJ nu3^2
    with e_c = eta3 + x2n nu1 - x1n nu2 and EI_c, GJ about the tension and shear centres; then
    N3 = EA e_c, M1 = EI11c nu1 + EI12c nu2 + x2n N3, M3 = GJ nu3 + x1s n2 - x2s n1 ((45a)).
    """

    EA: float
    GA1: float
    GA2: float
    GJ: float
    EI1: float
    EI2: float
    EI12: float = 0.0
    tension_center: tuple[float, float] = (0.0, 0.0)
    shear_center: tuple[float, float] = (0.0, 0.0)
    name = "offset"

    def __post_init__(self):
        for k in ("EA", "GA1", "GA2", "GJ", "EI1", "EI2"):
            v = getattr(self, k)
            if not (np.isfinite(v) and v > 0):
                raise SectionError(f"section.{k} = {v!r} must be positive")
        if self.EI1 * self.EI2 - self.EI12**2 <= 0:
            raise SectionError("section: EI1 EI2 - EI12^2 must be positive")
        self._c = None

    def _matrix_T(self):
        x1n, x2n = self.tension_center
        x1s, x2s = self.shear_center
        # offset strains (g1, g2, e_c, nu1, nu2, nu3) = T (eta1, eta2, eta3, nu1, nu2, nu3)
        T = np.eye(6)
        T[0, 5] = -x2s
        T[1, 5] = x1s
        T[2, 3] = x2n
        T[2, 4] = -x1n
        D = np.diag([self.GA1, self.GA2, self.EA, self.EI1, self.EI2, self.GJ])
        D[3, 4] = D[4, 3] = self.EI12
        return T, D

    def stiffness_matrix(self):
        T, D = self._matrix_T()
        return T.T @ D @ T

    def set_bending_factor(self, beta: float) -> None:
        if self._c is not None:
            for i, k in ((3, "GJ"), (4, "EI1"), (5, "EI2"), (6, "EI12")):
                self._c.value[i] = beta * getattr(self, k)

    def energy(self, eta, nu, state):
        import dolfinx
        if self._c is None:
            vals = [self.EA, self.GA1, self.GA2, self.GJ, self.EI1, self.EI2, self.EI12,
                    *self.tension_center, *self.shear_center]
            self._c = dolfinx.fem.Constant(state.mesh, np.asarray(vals, dtype=float))
        c = self._c
        EA, GA1, GA2, GJ, EI1, EI2, EI12 = (c[i] for i in range(7))  # set_bending_factor: 3-6
        x1n, x2n, x1s, x2s = c[7], c[8], c[9], c[10]
        e_c = eta[2] + x2n * nu[0] - x1n * nu[1]
        g1 = eta[0] - x2s * nu[2]
        g2 = eta[1] + x1s * nu[2]
        return 0.5 * (EA * e_c**2 + EI1 * nu[0]**2 + 2 * EI12 * nu[0] * nu[1] + EI2 * nu[1]**2
                      + GA1 * g1**2 + GA2 * g2**2 + GJ * nu[2]**2)


@lean.dataclass
class NonlinearLaw(ConstitutiveLaw):
    """Source 002's strain energy W(e, k; alpha) of an isotropic rod under Kirchhoff's hypothesis.

    Kinematics (002 (42)-(49)): r = x + alpha (y1 e1 + y2 e2), e = |x'| - 1, curvatures per
    reference length k = nu + K (K: intrinsic curvature, 002's K_i of the unstrained rod),
    Green strains eps11 = eps22 = (alpha^2 - 1)/2, eps13 = (K3 - alpha^2 k3) y2 / 2,
    eps23 = (alpha^2 k3 - K3) y1 / 2 and eps33 of (49) (alpha' = 0: slowly varying contraction);
    St Venant-Kirchhoff stresses (50). Integrating w = lambda/2 (tr eps)^2 + G eps:eps over the
    section about its centroid and principal axes (I1 = int y2^2, I2 = int y1^2, J = I1 + I2, 002
    (15)) and dropping terms of fourth order in the section coordinates, as 002 does, gives

        W = (lambda/2 + G) [A e0^2 + I1 a1^2 + I2 a2^2 + 2 e0 Q] + 2 lambda beta (A e0 + Q)
            + 2 (lambda + G) A beta^2 + G/2 J (alpha^2 k3 - K3)^2,

    e0 = e + e^2/2, beta = (alpha^2 - 1)/2, a_i = (1 + e) alpha k_i - K_i,
    Q = 1/2 [alpha^2 (I1 k1^2 + I2 k2^2 + J k3^2) - (I1 K1^2 + I2 K2^2 + J K3^2)].

    We re-derived W (THEORY.md asks for it where the text disagrees): the extracted (57) gives a
    bending coefficient of 3/4 (lambda + 2G) I1 at e = 0, alpha = 1, while 002's own moment (53)
    gives (lambda + 2G) I1, as does the expression above; for alpha = 1, K = 0 this W agrees with
    (52)-(55) to first order in e. The traction-free condition int sigma11 dA = 0 (58) gives
    alpha^2 = (A/nu - 2 A e (1 + e/2) + I1 K1^2 + I2 K2^2 + J K3^2) /
              (A/nu + I1 k1^2 + I2 k2^2 + J k3^2),
    which is 002's (59) with alpha' = 0. As in 002, alpha is held fixed while the equilibrium
    equations are solved and updated from (59) between solves until it settles (``update``);
    ``contraction=False`` keeps alpha = 1 (a laterally fixed rod, 002 after (57)).

    For the Cosserat model, shear energy 1/2 GA_a eta_a^2 is added (``GA1``, ``GA2``; default
    5/6 G A, the shear factor being outside source 002's Kirchhoff hypothesis).
    """

    _mesh_state: ClassVar[tuple[str, ...]] = ("_c", "_alpha", "_alpha_expr")

    E: float
    nu: float
    A: float
    I1: float
    I2: float
    J: float | None = None
    GA1: float | None = None
    GA2: float | None = None
    contraction: bool = True
    name = "nonlinear"

    def __post_init__(self):
        for k in ("E", "A", "I1", "I2"):
            v = getattr(self, k)
            if not (np.isfinite(v) and v > 0):
                raise SectionError(f"section.{k} = {v!r} must be positive")
        if not 0.0 < self.nu < 0.5:
            raise SectionError(f"section.nu = {self.nu!r} must lie in (0, 0.5)")
        if self.J is None:
            self.J = self.I1 + self.I2
        G = self.E / (2 * (1 + self.nu))
        if self.GA1 is None:
            self.GA1 = 5.0 / 6.0 * G * self.A
        if self.GA2 is None:
            self.GA2 = 5.0 / 6.0 * G * self.A
        self.G = G
        self.lam = self.E * self.nu / ((1 + self.nu) * (1 - 2 * self.nu))
        self._c = None
        self._alpha = None
        self._alpha_expr = None

    def stiffness_matrix(self):
        """Tangent at zero strain: alpha is uniform over the section, so bending keeps the
        constrained modulus lambda + 2G; extension has E when the contraction is free
        (eliminating beta from W at small strain gives E A / 2 e^2), lambda + 2G when alpha = 1."""
        Cb = self.lam + 2 * self.G
        Ca = self.E if self.contraction else Cb
        return np.diag([self.GA1, self.GA2, Ca * self.A, Cb * self.I1, Cb * self.I2,
                        self.G * self.J])

    def energy(self, eta, nu, state):
        import dolfinx
        if self._c is None:
            self._c = dolfinx.fem.Constant(state.mesh, np.asarray(
                [self.lam, self.G, self.A, self.I1, self.I2, self.J, self.GA1, self.GA2,
                 self.nu], dtype=float))
            self._alpha = dolfinx.fem.Function(state.Qs, name="alpha")
            self._alpha.x.array[:] = 1.0
        c = self._c
        lam, G, A, I1, I2, J, GA1, GA2 = (c[i] for i in range(8))
        K = state.nu0
        k = nu + K
        e = eta[2]
        al = self._alpha
        W = self._W(e, k, K, al, lam, G, A, I1, I2, J)
        self._k, self._e, self._K = k, e, K
        return W + 0.5 * (GA1 * eta[0]**2 + GA2 * eta[1]**2)

    @staticmethod
    def _W(e, k, K, al, lam, G, A, I1, I2, J):
        e0 = e + e**2 / 2
        beta = (al**2 - 1) / 2
        a1 = (1 + e) * al * k[0] - K[0]
        a2 = (1 + e) * al * k[1] - K[1]
        Q = 0.5 * (al**2 * (I1 * k[0]**2 + I2 * k[1]**2 + J * k[2]**2)
                   - (I1 * K[0]**2 + I2 * K[1]**2 + J * K[2]**2))
        return ((lam / 2 + G) * (A * e0**2 + I1 * a1**2 + I2 * a2**2 + 2 * e0 * Q)
                + 2 * lam * beta * (A * e0 + Q) + 2 * (lam + G) * A * beta**2
                + G / 2 * J * (al**2 * k[2] - K[2])**2)

    def alpha_squared(self, e, k, K):
        """alpha^2 from the traction-free condition, source 002 (58)-(59) with alpha' = 0."""
        c = self._c
        A, I1, I2, J, nu = c[2], c[3], c[4], c[5], c[8]
        Sk = I1 * k[0]**2 + I2 * k[1]**2 + J * k[2]**2
        SK = I1 * K[0]**2 + I2 * K[1]**2 + J * K[2]**2
        return (A / nu - 2 * A * e * (1 + e / 2) + SK) / (A / nu + Sk)

    def update(self, model) -> float:
        if not self.contraction:
            return 0.0
        import dolfinx
        if self._alpha_expr is None:
            self._alpha_expr = dolfinx.fem.Expression(
                ufl.sqrt(self.alpha_squared(self._e, self._k, self._K)),
                model.state.Qs.element.interpolation_points())
        old = self._alpha.x.array.copy()
        self._alpha.interpolate(self._alpha_expr)
        new = self._alpha.x.array
        from mpi4py import MPI
        comm = model.state.mesh.comm
        num = comm.allreduce(float(np.max(np.abs(new - old), initial=0.0)), op=MPI.MAX)
        return num
