r"""The Saint-Venant solutions of the anisotropic section for the six unit resultants.

With the section equations of :mod:`.assembly`, the solutions whose stresses are at most linear
in z are ``theta(z) = theta0 + z Tr theta0``, ``W = W0 + z W1``, ``psi = psi0 + z psi1``
(Giavotto et al. 1983). Order z and order 1 give two bordered systems with one and the same
matrix K:

    K [W1; psi1; l1] = [0; Tr theta0; 0],
    K [W0; psi0; l0] = [(Cm - Cm^T) W1 + L psi1; theta0 - L^T W1; 0].

They are solved for the six unit resultants theta0 = e_k (order (n1, n2, n3, m1, m2, m3);
the first system is non-zero only for the two shear forces) with the one factorisation of
:class:`~.bordered.BorderedSolver`. Any resultants theta0 then have the warping
``W0 = sum_k theta0_k W0_k`` and the strains ``eps0 = B W0 + Bz W1 + Z psi0`` at the section
where they act; :mod:`.compliance` turns these into the 6x6 and :mod:`.stresses` into ply
stresses.
"""

from __future__ import annotations

import time
from dataclasses import field

import numpy as np

from crosssections.analysis.anisotropic.operators import RESULTANTS
from crosssections.analysis.discretisation import SectionDiscretisation
from crosssections.blas import single_threaded_blas
from crosssections.lean import dataclass

#: the beam equilibrium theta' = Tr theta: m1' = n2, m2' = -n1
TR = np.zeros((6, 6))
TR[3, 1] = 1.0
TR[4, 0] = -1.0


def _readonly(a: np.ndarray) -> np.ndarray:
    a = np.ascontiguousarray(a)
    a.setflags(write=False)
    return a


@dataclass(frozen=True)
class UnitResultantSolutions:
    """The Saint-Venant solutions for the six unit resultants theta0 = e_k.

    Warping fields are the owned dofs of this rank (the layout of the warping space's PETSc
    vectors), row k for resultant k in the order (n1, n2, n3, m1, m2, m3).

    Attributes:
        W0: (6, n) warping at the section where theta0 acts.
        W1: (6, n) its axial derivative (non-zero for the two shear forces).
        psi0, psi1: (6, 6) beam strains and their axial derivative, row k for e_k.
        lam: (6, 6) the multipliers of the rigid-mode constraints (zero for the exact solution).
        CmT_W1: (6, n) Cm^T W1 (assembled once here, needed by the compliance).
        timings: seconds of the solves.
    """

    W0: np.ndarray
    W1: np.ndarray
    psi0: np.ndarray
    psi1: np.ndarray
    lam: np.ndarray
    CmT_W1: np.ndarray
    timings: dict = field(default_factory=dict)

    def superpose(self, theta) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(W0, W1, psi0) of the resultants theta (n1, n2, n3, m1, m2, m3)."""
        th = np.asarray(theta, dtype=float)
        return (sum(th[k] * self.W0[k] for k in range(6)),
                sum(th[k] * self.W1[k] for k in range(6)), self.psi0.T @ th)


def solve_unit_resultants(disc: SectionDiscretisation) -> UnitResultantSolutions:
    """The two bordered systems (module docstring) for each of the six unit resultants, with
    the section's assembled equations and their one factorisation."""
    with single_threaded_blas():
        matrices = disc.anisotropic_matrices
        solver = disc.bordered_solver
        t0 = time.perf_counter()
        n = matrices.local_size
        W1, P1, W0, P0, lam, CmTW1 = [], [], [], [], [], []
        for k in range(6):
            th0 = np.eye(6)[k]
            th1 = TR @ th0
            if np.any(th1):
                # order z: K [W1; psi1; l1] = [0; Tr theta0; 0]
                w1, p1, _ = solver.solve(None, th1, f"load {RESULTANTS[k]} (z-derivative)")
                w1a = w1.getArray(readonly=True)[:n].copy()
                # order 1: rhs_w = (Cm - Cm^T) W1 + L psi1, rhs_psi = theta0 - L^T W1
                rw, ct = matrices.axial_couplings(w1a)
                rw.axpy(-1.0, ct)
                for j in range(6):
                    if p1[j] != 0.0:
                        rw.axpy(p1[j], matrices.L[j])
                rp = th0 - np.array([matrices.L[j].dot(w1) for j in range(6)])
                w1.destroy()
                w0, p0, l0 = solver.solve(rw, rp, f"load {RESULTANTS[k]}")
                rw.destroy()
                CmTW1.append(ct.getArray(readonly=True)[:n].copy())
                ct.destroy()
            else:
                w1a, p1 = np.zeros(n), np.zeros(6)
                w0, p0, l0 = solver.solve(None, th0, f"load {RESULTANTS[k]}")
                CmTW1.append(np.zeros(n))
            W0.append(w0.getArray(readonly=True)[:n].copy())
            w0.destroy()
            W1.append(w1a)
            P1.append(p1)
            P0.append(p0)
            lam.append(l0)
    return UnitResultantSolutions(
        W0=_readonly(np.array(W0).reshape(6, n)), W1=_readonly(np.array(W1).reshape(6, n)),
        psi0=_readonly(np.array(P0)), psi1=_readonly(np.array(P1)), lam=_readonly(np.array(lam)),
        CmT_W1=_readonly(np.array(CmTW1).reshape(6, n)),
        timings={"solves": time.perf_counter() - t0})
