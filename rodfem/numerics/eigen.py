"""Eigenproblems by SLEPc shift-and-invert: the generalised linear one (rod modes, rod buckling,
solid modes) and the quadratic one (rotating-frame / gyroscopic modes).

**Linear** (:func:`generalized_eigenpairs`): A x = lambda B x by Krylov-Schur on the
shift-and-invert operator (A - sigma B)^-1 B, whose eigenvalues 1 / (lambda - sigma) are largest
for the lambda nearest the target sigma (SLEPc users' manual, sec. 3.2 "Spectral
Transformation"), so a few eigenpairs near sigma converge in a few restarts. The factorisation of
A - sigma B is a pivoting LU -- KLU on one rank, MUMPS on several (``lu="auto"``), or MUMPS --
because the shifted operator is indefinite, and the mixed rod models' tangents are indefinite
anyway. ``hermitian=True`` (GHEP: A symmetric, B symmetric positive semi-definite, e.g. the
solid's K and M) uses the B-inner product; otherwise GNHEP. Dirichlet rows carry a unit diagonal
in A and zero in B: their eigenvalues are infinite and never found near a finite target.

**Quadratic** (:func:`quadratic_eigenpairs`): (K + lambda C + lambda^2 M) x = 0 by SLEPc's PEP
(TOAR on the linearisation, shift-and-invert about the target; SLEPc users' manual ch. 5). For
the small vibrations of a rotating rod about a steady state, u(t) = x e^{lambda t} with the
stiffness K (centrifugal softening included), the gyroscopic matrix C = G (skew) and the mass M,
``problem_type="gyroscopic"`` tells SLEPc about the Hamiltonian symmetry (eigenvalues in
quadruples +-lambda, +-conj(lambda); purely imaginary, lambda = i omega, for a stable system).

Both return :class:`EigenPairs`: the eigenvalues as SLEPc found them (complex), and the real (and
for PEP the imaginary) parts of the eigenvectors as PETSc vectors that the caller owns. Choosing
and sorting (positive, real, nearest...) is the caller's, as is what a vector means.
"""

from __future__ import annotations

import contextlib
import logging

from petsc4py import PETSc

import numpy as np

from crosssections.blas import single_threaded_blas
from crosssections.lean import dataclass
from rodfem.numerics.linear import lu_package

__all__ = ["EigenPairs", "generalized_eigenpairs", "quadratic_eigenpairs", "WHICH"]

log = logging.getLogger(__name__)

#: which eigenpairs, relative to the target
WHICH = ("target_real", "target_magnitude", "target_imaginary")


@dataclass(frozen=True)
class EigenPairs:
    """Eigenpairs found by SLEPc.

    Attributes:
        values: (nconv,) complex eigenvalues, in SLEPc's order (nearest the target first).
        vectors: the real parts of the eigenvectors (PETSc Vecs owned by the caller).
        vectors_imag: the imaginary parts (quadratic problems; None for the linear one, where
            real problems give real vectors for the real eigenvalues).
        iterations: SLEPc's restarts.
        requested: how many were asked for.
    """

    values: np.ndarray
    vectors: tuple
    vectors_imag: tuple | None
    iterations: int
    requested: int

    @property
    def converged(self) -> int:
        return int(self.values.size)

    def destroy(self) -> None:
        """Free the vectors."""
        for v in self.vectors + (self.vectors_imag or ()):
            v.destroy()


def _which(slepc_cls, which: str):
    if which not in WHICH:
        raise ValueError(f"which must be one of {', '.join(WHICH)}, got {which!r}")
    return getattr(slepc_cls.Which, which.upper())


def _setup_st(st, lu: str, comm) -> None:
    from slepc4py import SLEPc
    st.setType(SLEPc.ST.Type.SINVERT)
    ksp = st.getKSP()
    ksp.setType("preonly")
    ksp.getPC().setType("lu")
    ksp.getPC().setFactorSolverType(lu_package(lu, comm))


def generalized_eigenpairs(A: PETSc.Mat, B: PETSc.Mat, *, nev: int, target: float = 0.0,
                           which: str = "target_real", hermitian: bool = False,
                           lu: str = "auto", tol: float = 1e-12, max_it: int = 1000,
                           ncv: int | None = None, serial_blas: bool = True) -> EigenPairs:
    """Eigenpairs of A x = lambda B x nearest ``target`` (module docstring).

    Args:
        nev: eigenpairs wanted. ncv: Krylov subspace size (None: SLEPc's default).
        which: ``target_real`` (nearest by real part) or ``target_magnitude``.
        hermitian: GHEP instead of GNHEP.
        lu: ``auto`` (KLU on one rank, MUMPS on several), ``mumps`` or ``klu``.
        tol, max_it: SLEPc's tolerance and restart limit.
        serial_blas: one OpenBLAS thread (banded rod matrices); False for 3D solids.
    """
    from slepc4py import SLEPc
    comm = A.getComm().tompi4py()
    eps = SLEPc.EPS().create(comm)
    try:
        eps.setOperators(A, B)
        eps.setProblemType(SLEPc.EPS.ProblemType.GHEP if hermitian
                           else SLEPc.EPS.ProblemType.GNHEP)
        eps.setType(SLEPc.EPS.Type.KRYLOVSCHUR)
        if ncv is None:
            eps.setDimensions(nev=nev)
        else:
            eps.setDimensions(nev=nev, ncv=ncv)
        eps.setTolerances(tol=tol, max_it=max_it)
        _setup_st(eps.getST(), lu, comm)
        eps.setTarget(target)
        eps.setWhichEigenpairs(_which(SLEPc.EPS, which))
        with single_threaded_blas() if serial_blas else contextlib.nullcontext():
            eps.solve()
        vr, vi = A.createVecRight(), A.createVecRight()
        vals, vecs = [], []
        for i in range(eps.getConverged()):
            vals.append(complex(eps.getEigenpair(i, vr, vi)))
            vecs.append(vr.copy())
        vr.destroy()
        vi.destroy()
        its = int(eps.getIterationNumber())
    finally:
        eps.destroy()
    if len(vals) < nev:
        log.info("SLEPc found %d of %d eigenpairs", len(vals), nev)
    return EigenPairs(np.array(vals, dtype=complex), tuple(vecs), None, its, int(nev))


def quadratic_eigenpairs(K: PETSc.Mat, C: PETSc.Mat, M: PETSc.Mat, *, nev: int,
                         target: float = 0.0, which: str = "target_magnitude",
                         problem_type: str = "general", lu: str = "auto", tol: float = 1e-10,
                         max_it: int = 1000, ncv: int | None = None,
                         serial_blas: bool = True, scale: str = "none") -> EigenPairs:
    """Eigenpairs of (K + lambda C + lambda^2 M) x = 0 nearest ``target`` (module docstring).

    Args:
        problem_type: ``general``, ``hermitian`` (K, C, M symmetric) or ``gyroscopic`` (K, M
            symmetric, C skew-symmetric).
        which: ``target_magnitude`` (default), ``target_real`` or ``target_imaginary``.
        scale: ``none``, ``scalar`` (lambda scaled so that the three matrices have comparable
            norms), ``diagonal`` (two-sided diagonal scaling of the rows and columns) or
            ``both`` (SLEPc users' manual, sec. 5.5, "Scaling"): operators whose entries span
            many orders (a mixed rod's compliance 1/EA beside its bending stiffness) need
            ``both`` for the eigenvalues to reach the tolerance.
        Other arguments as :func:`generalized_eigenpairs`.
    """
    from slepc4py import SLEPc
    types = {"general": SLEPc.PEP.ProblemType.GENERAL,
             "hermitian": SLEPc.PEP.ProblemType.HERMITIAN,
             "gyroscopic": SLEPc.PEP.ProblemType.GYROSCOPIC}
    if problem_type not in types:
        raise ValueError(f"problem_type must be one of {', '.join(types)}, got {problem_type!r}")
    scales = {"none": SLEPc.PEP.Scale.NONE, "scalar": SLEPc.PEP.Scale.SCALAR,
              "diagonal": SLEPc.PEP.Scale.DIAGONAL, "both": SLEPc.PEP.Scale.BOTH}
    if scale not in scales:
        raise ValueError(f"scale must be one of {', '.join(scales)}, got {scale!r}")
    comm = K.getComm().tompi4py()
    pep = SLEPc.PEP().create(comm)
    try:
        pep.setOperators([K, C, M])
        pep.setProblemType(types[problem_type])
        pep.setType(SLEPc.PEP.Type.TOAR)
        if ncv is None:
            pep.setDimensions(nev=nev)
        else:
            pep.setDimensions(nev=nev, ncv=ncv)
        pep.setTolerances(tol=tol, max_it=max_it)
        _setup_st(pep.getST(), lu, comm)
        pep.setTarget(target)
        pep.setWhichEigenpairs(_which(SLEPc.PEP, which))
        if scale != "none":
            pep.setScale(scales[scale])
        with single_threaded_blas() if serial_blas else contextlib.nullcontext():
            pep.solve()
        vals, vre, vim = [], [], []
        for i in range(pep.getConverged()):
            vr, vi = K.createVecRight(), K.createVecRight()
            vals.append(complex(pep.getEigenpair(i, vr, vi)))
            vre.append(vr)
            vim.append(vi)
        its = int(pep.getIterationNumber())
    finally:
        pep.destroy()
    if len(vals) < nev:
        log.info("SLEPc (PEP) found %d of %d eigenpairs", len(vals), nev)
    return EigenPairs(np.array(vals, dtype=complex), tuple(vre), tuple(vim), its, int(nev))
