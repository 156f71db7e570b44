"""Linear solvers of the Newton and eigen solves: pivoting sparse LU, or Krylov + algebraic
multigrid.

:class:`LinearSolver` is a value (frozen dataclass) that turns into PETSc options:

- ``kind="direct"``: LU, ``preonly``. ``lu`` picks the package: ``mumps`` (any number of ranks;
  null-pivot detection ``ICNTL(24) = 1`` so that a singular tangent fails cleanly), ``klu``
  (SuiteSparse's KLU, one rank only: 1.2-1.5x faster than MUMPS on rod tangents from 8 to 4096
  elements) or ``auto`` (``klu`` on one rank, ``mumps`` on several). Both pivot, so they take the
  zero diagonal blocks of Lagrange multipliers and the non-symmetric tangents of dead moments
  (STACK_NOTES).
- ``kind="iterative"``: CG for symmetric positive definite operators, GMRES (restart 200)
  otherwise, with ``pc="gamg"`` (PETSc's smoothed aggregation, Chebyshev/Jacobi smoothing, with
  the six rigid-body modes of a 3D solid as the near-nullspace: :func:`rigid_body_modes`) or
  ``pc="hypre"`` (BoomerAMG, scalar coarsening, strong threshold 0.7: on this stack its
  nodal/vector-interpolation variants either slowed it down 4-10x or failed inside hypre, so the
  near-nullspace is not used by it). Absolute tolerance 0, relative ``rtol``.

Validation raises :class:`rodfem.errors.SolverSettingsError` naming the setting; a model that
exposes these settings under its own keys subclasses and renames (``_error``, ``_keys``), as
:class:`rodfem.solid.solver.LinearSolver` does for the ``solid:`` block.
"""

from __future__ import annotations

from typing import ClassVar

from mpi4py import MPI
from petsc4py import PETSc

import dolfinx

from crosssections.lean import dataclass
from rodfem.errors import SolverSettingsError

__all__ = ["LinearSolver", "lu_options", "lu_package", "make_lu_ksp", "rigid_body_modes",
           "LU_PACKAGES"]

#: direct solver packages and what each is for
LU_PACKAGES = {
    "mumps": "MUMPS, any number of ranks (null-pivot detection on)",
    "klu": "SuiteSparse KLU, one rank (faster than MUMPS on banded rod tangents)",
    "auto": "klu on one rank, mumps on several",
}


def lu_package(lu: str, comm) -> str:
    """The LU package for ``lu`` (``auto`` resolved) on ``comm``; ValueError if impossible."""
    if lu == "auto":
        return "klu" if comm.size == 1 else "mumps"
    if lu not in ("mumps", "klu") or (lu == "klu" and comm.size > 1):
        raise SolverSettingsError(f"lu must be mumps, or klu on one rank (or auto), not {lu!r}")
    return lu


def lu_options(lu: str) -> dict:
    """PETSc options (without prefix) of a direct solve with package ``lu`` (mumps or klu)."""
    opts: dict = {"ksp_type": "preonly", "pc_type": "lu", "pc_factor_mat_solver_type": lu}
    if lu == "mumps":
        opts["mat_mumps_icntl_24"] = 1  # null-pivot detection: singular tangents fail cleanly
    return opts


def make_lu_ksp(A: PETSc.Mat, lu: str, comm, *, null_pivot_detection: bool = False) -> PETSc.KSP:
    """A ``preonly`` + LU KSP on ``A`` with package ``lu`` (``auto`` resolved on ``comm``).

    ``null_pivot_detection`` (MUMPS only) is off by default: shift-and-invert and bordered
    solves factorise nearly singular matrices on purpose. The caller destroys the KSP."""
    lu = lu_package(lu, comm)
    ksp = PETSc.KSP().create(comm)
    ksp.setOperators(A)
    ksp.setType("preonly")
    pc = ksp.getPC()
    pc.setType("lu")
    pc.setFactorSolverType(lu)
    if lu == "mumps" and null_pivot_detection:
        pc.setFactorSetUpSolverType()
        pc.getFactorMatrix().setMumpsIcntl(24, 1)
    return ksp


@dataclass(frozen=True)
class LinearSolver:
    """Choice of linear solver (see the module docstring).

    Attributes:
        kind: ``"direct"`` (sparse LU) or ``"iterative"`` (Krylov + AMG).
        pc: iterative only: ``"gamg"`` or ``"hypre"`` (BoomerAMG).
        rtol: relative tolerance of the Krylov solver (iterative only).
        max_it: iteration limit of the Krylov solver.
        lu: direct only: ``"mumps"``, ``"klu"`` or ``"auto"``. With ``klu`` a failed Newton
            solve is repeated with MUMPS (:class:`rodfem.numerics.newton.NewtonSolver`).
    """

    kind: str = "direct"
    pc: str = "gamg"
    rtol: float = 1e-10
    max_it: int = 2000
    lu: str = "mumps"

    #: the exception raised on bad settings, and the name of each setting in messages
    _error: ClassVar[type[Exception]] = SolverSettingsError
    _keys: ClassVar[dict[str, str]] = {"kind": "linear_solver.kind", "pc": "linear_solver.pc",
                                       "rtol": "linear_solver.rtol", "lu": "linear_solver.lu"}

    def __post_init__(self):
        k = self._keys
        if self.kind not in ("direct", "iterative"):
            raise self._error(f"{k['kind']} must be 'direct' or 'iterative', got {self.kind!r}")
        if self.pc not in ("gamg", "hypre"):
            raise self._error(f"{k['pc']} must be 'gamg' or 'hypre', got {self.pc!r}")
        if not (0 < self.rtol < 1):
            raise self._error(f"{k['rtol']} must lie in (0, 1), got {self.rtol}")
        if self.lu not in LU_PACKAGES:
            raise self._error(f"{k['lu']} must be mumps, or klu on one rank (or auto), not "
                              f"{self.lu!r}")

    def options(self, symmetric: bool, comm=MPI.COMM_WORLD) -> dict[str, object]:
        """PETSc options (without prefix). ``symmetric``: the operator is symmetric positive
        definite (the iterative solver then uses CG)."""
        if self.kind == "direct":
            return lu_options(lu_package(self.lu, comm))
        opts: dict[str, object] = {
            "ksp_type": "cg" if symmetric else "gmres",
            "ksp_rtol": self.rtol,
            "ksp_atol": 0.0,
            "ksp_max_it": self.max_it,
        }
        if not symmetric:
            opts["ksp_gmres_restart"] = 200
        if self.pc == "gamg":
            opts.update({
                "pc_type": "gamg",
                "pc_gamg_type": "agg",
                "pc_gamg_agg_nsmooths": 1,
                "pc_gamg_threshold": 0.02,
                "pc_gamg_coarse_eq_limit": 1000,
                "pc_gamg_square_graph": 1,
                "mg_levels_ksp_type": "chebyshev",
                "mg_levels_pc_type": "jacobi",
                "mg_levels_ksp_chebyshev_esteig_steps": 20,
            })
        else:
            opts.update({
                "pc_type": "hypre",
                "pc_hypre_type": "boomeramg",
                "pc_hypre_boomeramg_strong_threshold": 0.7,
            })
        return opts


def rigid_body_modes(V: dolfinx.fem.FunctionSpace) -> PETSc.NullSpace:
    """The six rigid-body modes of a 3D vector space as an orthonormal PETSc null space
    (translations, and rotations about the dofs' centroid). The caller destroys it."""
    index_map = V.dofmap.index_map
    bs = V.dofmap.index_map_bs
    n = index_map.size_local
    x = V.tabulate_dof_coordinates()[:n]
    x = x - V.mesh.comm.allreduce(x.sum(axis=0), MPI.SUM) / max(index_map.size_global, 1)
    basis = [dolfinx.la.vector(index_map, bs=bs, dtype=PETSc.ScalarType) for _ in range(6)]
    b = [v.array.reshape(-1, 3) for v in basis]
    for i in range(3):
        b[i][:n, i] = 1.0
    b[3][:n, 0], b[3][:n, 1] = -x[:, 1], x[:, 0]
    b[4][:n, 0], b[4][:n, 2] = x[:, 2], -x[:, 0]
    b[5][:n, 2], b[5][:n, 1] = x[:, 1], -x[:, 2]
    dolfinx.la.orthonormalize(basis)
    vecs = [dolfinx.la.create_petsc_vector_wrap(v) for v in basis]
    return PETSc.NullSpace().create(vectors=vecs, comm=V.mesh.comm)
