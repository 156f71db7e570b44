r"""Compliance, 6x6 stiffness and the derived quantities of the anisotropic section analysis.

**Stiffness.** The compliance F is the complementary energy per unit length at the section
where the resultants are theta0 (Giavotto et al. 1983's definition, also BECAS's and VABS's
Timoshenko model), with the Saint-Venant solutions of :mod:`.saint_venant`:

    1/2 theta0^T F theta0 = 1/2 int sigma^T C^-1 sigma dA,    eps0 = Z psi0 + B W0 + Bz W1,

so ``F_kl = int eps0_k^T C eps0_l dA`` (symmetric by construction), expanded with the section
matrices (:mod:`.assembly`) into W0^T E W0 + W0^T Cm^T W1 + W1^T Cm W0 + W1^T M W1 and the R, L
and A terms. The 6x6 stiffness is ``K6 = F^-1``, in the order (eta1, eta2, eta3, nu1, nu2, nu3)
and about the origin. The classical 4x4 (extension, bending 1, bending 2, torsion) is the
inverse of F's lower 4x4 block: the compliance of the central solutions with no shear force,
which is what a classical (Euler-Bernoulli with free warping) model implies.

**Centres** (all in the spec's axes): the tension (elastic) centre, where an axial force causes
no bending curvature; the shear centre, where transverse shear forces cause no twist
(x_S = (-F[5,1], F[5,0]) / F[5,5]); the mass centre.

**Mass** (source 003 (53), warping inertia neglected): the 6x6 mass matrix of
:func:`crosssections.analysis.matrices.mass_matrix` from int rho dA, the mass centre and
int rho x_a x_b dA.
"""

from __future__ import annotations

import math
import time
from dataclasses import field
from typing import Any

from mpi4py import MPI

import numpy as np

from crosssections.analysis.anisotropic.assembly import SectionMatrices
from crosssections.analysis.anisotropic.saint_venant import TR, UnitResultantSolutions
from crosssections.analysis.discretisation import SectionDiscretisation
from crosssections.analysis.matrices import check_spd, mass_matrix
from crosssections.analysis.weighted import principal
from crosssections.blas import single_threaded_blas
from crosssections.errors import NotPositiveDefiniteError
from crosssections.lean import dataclass


@dataclass(frozen=True)
class AnisotropicProperties:
    """Results of the anisotropic section analysis (spec axes, consistent units).

    Attributes:
        stiffness_matrix: 6x6 Timoshenko stiffness about the origin, order (eta1, eta2, eta3,
            nu1, nu2, nu3), forces (n1, n2, n3, m1, m2, m3).
        compliance_matrix: its inverse F (the energy-defined compliance).
        classical_stiffness_matrix: 4x4 (eta3, nu1, nu2, nu3) about the origin (no shear
            deformation, free warping).
        mass_matrix: 6x6 about the origin, order (v1, v2, v3, w1, w2, w3).
        tension_center: where an axial force causes no bending curvature (elastic centre).
        shear_center: where transverse shear forces cause no twist.
        mass_center: the mass centroid (the geometric centroid when there is no mass).
        area, centroid: geometric.
        EA: the classical 4x4's extension stiffness (other classical strains held at zero;
            the same at any reference point).
        EI: 2x2 bending stiffness about the tension centre in the foundation's convention
            EI[a][b] ~ int E y_a y_b: EI[1][1] couples (m1, nu1), EI[0][0] couples (m2, nu2).
        principal_angle: angle (rad) from s1 to the principal bending axis of EI.
        GJ: the classical 4x4's torsion stiffness (extension and bending held; the same at
            any reference point), VABS's GJ.
        GJ_effective: m3 / nu3 for a pure torque, all other resultants zero (1 / F[5,5]); less
            than GJ when extension or bending couple with twist.
        shear_stiffness: 2x2 shear stiffness at the shear centre (inverse of the shear block of
            the compliance about the shear centre).
        mass_per_length, mass_inertia: int rho dA and int rho x_a x_b dA about the origin.
        dofs: number of warping unknowns (3 per node).
        symmetry_defect: relative asymmetry of F before symmetrisation (a solve-quality check).
    """

    stiffness_matrix: np.ndarray
    compliance_matrix: np.ndarray
    classical_stiffness_matrix: np.ndarray
    mass_matrix: np.ndarray
    tension_center: tuple[float, float]
    shear_center: tuple[float, float]
    mass_center: tuple[float, float]
    area: float
    centroid: tuple[float, float]
    EA: float
    EI: tuple[tuple[float, float], tuple[float, float]]
    principal_angle: float
    GJ: float
    GJ_effective: float
    shear_stiffness: tuple[tuple[float, float], tuple[float, float]]
    mass_per_length: float
    mass_inertia: tuple[tuple[float, float], tuple[float, float]]
    dofs: int
    symmetry_defect: float = 0.0
    timings: dict = field(default_factory=dict)


def translation_transform(c) -> np.ndarray:
    """T with psi_P = T psi_O for the reference point P = O + c: eta_P = eta_O + nu x c.

    Forces transform as theta_P = T^-T theta_O (m_P = m_O - c x n), stiffness as
    K_P = T^-T K_O T^-1 and compliance as F_P = T F_O T^T.
    """
    c1, c2 = float(c[0]), float(c[1])
    T = np.eye(6)
    # (nu x c) = (nu2*0 - nu3*c2, nu3*c1 - nu1*0, nu1*c2 - nu2*c1)
    T[0, 5] = -c2
    T[1, 5] = c1
    T[2, 3] = c2
    T[2, 4] = -c1
    return T


def rotation_transform(angle_deg: float) -> np.ndarray:
    """R with psi' = R psi for axes turned by angle about d3 (components in the new axes)."""
    a = math.radians(angle_deg)
    c, s = math.cos(a), math.sin(a)
    r = np.array([[c, s], [-s, c]])
    R = np.eye(6)
    R[:2, :2] = r
    R[3:5, 3:5] = r
    return R


def stiffness_about(K: np.ndarray, point) -> np.ndarray:
    """The 6x6 stiffness K (about the origin) moved to the reference point ``point``."""
    Ti = np.linalg.inv(translation_transform(point))
    return Ti.T @ K @ Ti


def derived_properties(F: np.ndarray) -> dict[str, Any]:
    """Centres and the foundation-style scalars from a 6x6 compliance about the origin."""
    F4 = F[2:, 2:]
    # axial force n3 at point x: m1 = x2 n3, m2 = -x1 n3; no bending: F4[1:3] (1, x2, -x1, 0) = 0
    sol = np.linalg.solve(F4[1:3, 1:3], -F4[1:3, 0])
    tc = (float(-sol[1]), float(sol[0]))
    sc = (float(-F[5, 1] / F[5, 5]), float(F[5, 0] / F[5, 5]))
    K4 = np.linalg.inv(F4)
    K4 = 0.5 * (K4 + K4.T)
    # classical 4x4 about the tension centre
    T = translation_transform(tc)[2:, 2:]
    Ti = np.linalg.inv(T)
    K4c = Ti.T @ K4 @ Ti
    B = K4c[1:3, 1:3]  # (m1, m2) = B (nu1, nu2)
    EI = np.array([[B[1, 1], -B[0, 1]], [-B[0, 1], B[0, 0]]])
    theta, _ = principal(EI)
    Ts = translation_transform(sc)
    Fs = Ts @ F @ Ts.T
    Ks = np.linalg.inv(Fs[:2, :2])
    Ks = 0.5 * (Ks + Ks.T)
    return dict(tension_center=tc, shear_center=sc, classical=K4, EA=float(K4[0, 0]),
                EI=((float(EI[0, 0]), float(EI[0, 1])), (float(EI[1, 0]), float(EI[1, 1]))),
                principal_angle=float(theta), GJ=float(K4[3, 3]),
                GJ_effective=float(1.0 / F[5, 5]),
                shear_stiffness=((float(Ks[0, 0]), float(Ks[0, 1])),
                                 (float(Ks[1, 0]), float(Ks[1, 1]))))


def compliance_matrix(matrices: SectionMatrices,
                      solutions: UnitResultantSolutions) -> tuple[np.ndarray, float]:
    """F_kl = int eps0_k^T C eps0_l dA (module docstring) and its relative asymmetry before
    symmetrisation (a solve-quality check)."""
    comm = matrices.comm
    n = matrices.local_size
    E = matrices.E
    W0a, W1a = solutions.W0.T, solutions.W1.T  # (n, 6)
    EW0a = np.zeros((n, 6))
    w, y = E.createVecRight(), E.createVecLeft()
    for k in range(6):
        w.getArray()[:] = solutions.W0[k]
        E.mult(w, y)
        EW0a[:, k] = y.getArray(readonly=True)[:n]
    w.destroy()
    y.destroy()

    def cols(vs):
        return np.column_stack([v.getArray(readonly=True)[:n] for v in vs]) if n else \
            np.zeros((0, len(vs)))

    Ra, La = cols(matrices.R), cols(matrices.L)
    Ya = solutions.CmT_W1.T
    red = lambda a: comm.allreduce(a, op=MPI.SUM)  # noqa: E731
    WEW = red(W0a.T @ EW0a)
    WCW = red(W0a.T @ Ya)           # [k, m] = W0_k . Cm^T W1_m
    RtW0 = red(W0a.T @ Ra)          # [k, j] = R_j . W0_k
    LtW1 = red(W1a.T @ La)          # [k, j] = L_j . W1_k
    MM = np.zeros((6, 6))
    # only the shear forces have an axial derivative W1 of their warping
    nz = [k for k in range(6) if np.any(TR[:, k]) or np.any(solutions.psi1[k])]
    for i in nz:
        for j in nz:
            if j < i:
                continue
            MM[i, j] = MM[j, i] = matrices.axial_energy(solutions.W1[i], solutions.W1[j])
    Ps = solutions.psi0
    F = (WEW + WCW + WCW.T + MM + RtW0 @ Ps.T + Ps @ RtW0.T + LtW1 @ Ps.T + Ps @ LtW1.T
         + Ps @ matrices.A @ Ps.T)
    asym = float(np.abs(F - F.T).max() / np.abs(F).max())
    return F, asym


def _readonly(a) -> np.ndarray:
    a = np.array(a)
    a.setflags(write=False)
    return a


def anisotropic_properties(disc: SectionDiscretisation,
                           solutions: UnitResultantSolutions) -> AnisotropicProperties:
    """The 6x6 stiffness, 4x4, mass matrix and centres from the unit-resultant solutions."""
    t0 = time.perf_counter()
    matrices = disc.anisotropic_matrices
    with single_threaded_blas():
        F, asym = compliance_matrix(matrices, solutions)
    t_compliance = time.perf_counter() - t0
    if not np.all(np.isfinite(F)):
        raise NotPositiveDefiniteError("the section compliance has non-finite entries: "
                                       "check the materials and the mesh")
    F = 0.5 * (F + F.T)
    try:
        check_spd(F, "section compliance matrix")
        K = np.linalg.inv(F)
        K = 0.5 * (K + K.T)
        check_spd(K, "6x6 section stiffness matrix")
    except NotPositiveDefiniteError as e:
        raise NotPositiveDefiniteError(
            f"{e}; materials in this section: {sorted(set(disc.smesh.tag_material.values()))}"
        ) from e
    d = derived_properties(F)
    x = disc.x
    one = 1.0 + 0.0 * x[0]
    rho = disc.rho
    ints = disc.integrate_many([one, x[0], x[1], rho, rho * x[0], rho * x[1],
                                rho * x[0] * x[0], rho * x[0] * x[1], rho * x[1] * x[1]],
                               dx=disc.dx_anisotropic)
    A, m = ints[0], ints[3]
    c = (float(ints[1] / A), float(ints[2] / A))
    xg = (float(ints[4] / m), float(ints[5] / m)) if m > 0 else c
    mI = np.array([[ints[6], ints[7]], [ints[7], ints[8]]])
    Mm = mass_matrix(m=m, mass_centroid=xg, mass_inertia=mI)
    timings = {"materials": disc.stiffness.seconds, **matrices.timings,
               **disc.bordered_solver.timings, **solutions.timings, "compliance": t_compliance}
    return AnisotropicProperties(
        stiffness_matrix=_readonly(K), compliance_matrix=_readonly(F),
        classical_stiffness_matrix=_readonly(d["classical"]), mass_matrix=_readonly(Mm),
        tension_center=d["tension_center"], shear_center=d["shear_center"],
        mass_center=xg, area=float(A), centroid=c, EA=d["EA"], EI=d["EI"],
        principal_angle=d["principal_angle"], GJ=d["GJ"], GJ_effective=d["GJ_effective"],
        shear_stiffness=d["shear_stiffness"],
        mass_per_length=float(m),
        mass_inertia=((float(mI[0, 0]), float(mI[0, 1])), (float(mI[1, 0]), float(mI[1, 1]))),
        dofs=int(disc.V3.dofmap.index_map.size_global * 3), symmetry_defect=asym,
        timings=timings,
    )
