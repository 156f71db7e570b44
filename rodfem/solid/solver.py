"""The 3D solid's Newton and linear solvers: the shared layer (:mod:`rodfem.numerics`) with the
solid's settings and names.

- :class:`LinearSolver`: :class:`rodfem.numerics.linear.LinearSolver` whose errors are
  :class:`rodfem.solid.errors.SolidInputError` naming the ``solid:`` keys (``solid.solver``,
  ``solid.pc``, ``solid.ksp_rtol``). ``direct`` is MUMPS LU; ``iterative`` is CG (linear law) or
  GMRES (nonlinear laws: a hyperelastic tangent may be indefinite) with GAMG (rigid-body
  near-nullspace) or hypre BoomerAMG.
- :class:`NewtonSolver`: :class:`rodfem.numerics.newton.NewtonSolver` with the solid's defaults
  (rtol 1e-10, stol 1e-14, 30 iterations, symmetric tangent, BLAS threads kept: 3D
  factorisations gain from them) and ``petsc_options``.
- :func:`rigid_body_modes`, :class:`NewtonReport`: from the shared layer.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import ClassVar

from petsc4py import PETSc

import dolfinx
import ufl

from crosssections.lean import dataclass
from rodfem.numerics import linear as _linear
from rodfem.numerics import newton as _newton
from rodfem.numerics.linear import rigid_body_modes
from rodfem.numerics.newton import NewtonReport
from rodfem.solid.errors import SolidInputError

__all__ = ["LinearSolver", "NewtonReport", "NewtonSolver", "rigid_body_modes"]


@dataclass(frozen=True)
class LinearSolver(_linear.LinearSolver):
    """Choice of linear solver (``solid.solver``, ``solid.pc``, ``solid.ksp_rtol``).

    Attributes:
        kind: ``"direct"`` (MUMPS LU) or ``"iterative"`` (Krylov + AMG).
        pc: for iterative: ``"gamg"`` or ``"hypre"`` (BoomerAMG).
        rtol: relative tolerance of the Krylov solver (iterative only).
        max_it: iteration limit of the Krylov solver.
    """

    _error: ClassVar[type[Exception]] = SolidInputError
    _keys: ClassVar[dict[str, str]] = {"kind": "solid.solver", "pc": "solid.pc",
                                       "rtol": "solid.ksp_rtol", "lu": "solid.lu"}


class NewtonSolver(_newton.NewtonSolver):
    """Newton (SNES) for F(u; v) = 0 with Jacobian J (the solid's defaults; see
    :class:`rodfem.numerics.newton.NewtonSolver` for every argument)."""

    def __init__(self, F: ufl.Form, J: ufl.Form, u: dolfinx.fem.Function,
                 bcs: Sequence[dolfinx.fem.DirichletBC] = (), *,
                 linear_solver: LinearSolver | None = None, linear: bool = False,
                 symmetric: bool = True, rtol: float = 1e-10, atol: float = 1e-12,
                 stol: float = 1e-14, max_it: int = 30,
                 near_nullspace: PETSc.NullSpace | None = None,
                 petsc_options: dict | None = None, form_compiler_options: dict | None = None,
                 jit_options: dict | None = None):
        super().__init__(F, J, u, bcs, linear_solver=linear_solver or LinearSolver(),
                         linear=linear, symmetric=symmetric, rtol=rtol, atol=atol, stol=stol,
                         max_it=max_it, near_nullspace=near_nullspace,
                         petsc_options=petsc_options, serial_blas=False,
                         prefix="rodfem_solid_newton", jit_options=jit_options,
                         form_compiler_options=form_compiler_options)
