"""Newton's method: one object owning its petsc4py SNES, used by the rods and the 3D solid.

dolfinx 0.9 has no SNES problem class (STACK_NOTES), so :class:`NewtonSolver` follows the shape of
0.10's ``NonlinearProblem``: it compiles the residual and tangent forms once, owns its PETSc
objects (SNES, matrix, vectors) under a unique options prefix, copies its options into PETSc's
database only for ``setFromOptions`` and removes them afterwards, and is freed by the collective
:meth:`~NewtonSolver.destroy` or a ``with`` block.

**Residual and tangent.** For the unknown u with Dirichlet values g, SNES iterates on the vector x
and the callbacks assemble (dolfinx lifting, "x0 = x, alpha = -1")::

    b = F(x) - J (x - g) on the free rows and  b = x - g  on the constrained rows,

so the constrained rows converge to g in one step and the free rows see the lifted load. Each
callback writes x into u first: the Jacobian callback does not assume the residual ran first
(STACK_NOTES). The initial guess carries the Dirichlet values (set into x before the solve), so the
first residual is the load.

**Convergence** (STACK_NOTES: round-off puts a floor under the residual of a slender rod or beam;
an ``atol`` of 1e-20 once ended a tiny-load case early): a solve converges when

- ``||F|| <= atol`` (callers scale ``atol`` with the load: :meth:`set_atol`), or
- ``||F|| <= rtol ||F_0||``, or
- the Newton step ``||dx|| <= stol ||x||`` -- with a damping line search only once
  ``||F|| <= 1e-3 ||F_0||`` (a stalled search takes short steps too), or
- the round-off floor: ``||F||`` no longer halves while already below ``1e-7 ||F_0||`` (strains
  are differences of O(1) numbers; more iterations cannot help).

It diverges on a non-finite norm, after ``max_it`` iterations, or when the linear solve fails.
The divergence tolerance is set to 1e30: PETSc's default 1e4 aborts the first Newton step of a
stiff rod, and ``-1`` does not switch it off (STACK_NOTES). A linear problem (``linear=True``)
is one ``ksponly`` step with PETSc's own test, converged when the Krylov solve converged.

**Line searches** (:data:`LINE_SEARCHES`): ``basic`` (full Newton steps, the default: plain Newton
with load-step cutting was fastest on rods, a 3/4-turn roll-up in one load step takes 2
iterations with it, 12 with ``l2``, 17 with ``bt``), ``bt``, ``l2``, ``nleqerr``. PETSc's ``cp``
is refused: it minimises a merit function that dead and follower moments (non-conservative
tangents) do not have, and under a dead end moment it stopped on a wrong state with a tiny step
that met ``stol`` (tests/test_rod_solver_options.py).

**Linear solvers** (:class:`rodfem.numerics.linear.LinearSolver`): sparse LU (KLU on one rank,
MUMPS on several; or MUMPS) or Krylov + AMG. *KLU -> MUMPS fall-back*: should a solve with KLU
fail (a failed factorisation, or iterates that do not converge), the solver switches to MUMPS
for good (a fresh KSP: a PC whose factorisation failed stays failed) and repeats the attempt from
the attempt's own start, before the caller cuts the step. History: the first version repeated
from the last iterate, which made a KLU failure and a MUMPS failure of the same attempt
incomparable; the repeat now starts where the KLU attempt started
(tests/test_rod_solver_options.py::test_a_failed_klu_solve_is_repeated_with_mumps).

**Failure.** A solve that does not converge restores nothing: u holds the last iterate, and the
:class:`NewtonReport` says so (reason name, iterations, residual norms, the Krylov reason). The
continuation driver (:mod:`rodfem.numerics.continuation`) restores the last converged state.
"""

from __future__ import annotations

import contextlib
import itertools
import logging
from collections.abc import Sequence
from dataclasses import field

from petsc4py import PETSc

import dolfinx
import dolfinx.fem.petsc as fpetsc
import ufl

import numpy as np

from crosssections.blas import single_threaded_blas
from crosssections.lean import dataclass
from rodfem.errors import SolverSettingsError
from rodfem.numerics.linear import LinearSolver, lu_options, lu_package, rigid_body_modes

__all__ = ["NewtonSolver", "NewtonReport", "LINE_SEARCHES", "check_line_search", "REASONS",
           "KSP_REASONS"]

log = logging.getLogger(__name__)

#: SNES converged-reason value -> name
REASONS = {getattr(PETSc.SNES.ConvergedReason, k): k
           for k in dir(PETSc.SNES.ConvergedReason) if not k.startswith("_")}
#: KSP converged-reason value -> name
KSP_REASONS = {getattr(PETSc.KSP.ConvergedReason, k): k
               for k in dir(PETSc.KSP.ConvergedReason) if not k.startswith("_")}

_counter = itertools.count()

#: line searches offered (SNES ``snes_linesearch_type``) and what each does
LINE_SEARCHES = {
    "basic": "full Newton steps (no line search); load-step cutting handles divergence",
    "bt": "backtracking (cubic) on the residual norm",
    "l2": "secant line search on the l2 norm of the residual",
    "nleqerr": "Deuflhard's error-oriented affine-invariant damping",
}


def check_line_search(name) -> None:
    """Raise :class:`rodfem.errors.SolverSettingsError` (a ValueError) unless ``name`` is one
    of :data:`LINE_SEARCHES`."""
    if name not in LINE_SEARCHES:
        why = (" (PETSc's cp minimises a merit function that dead and follower moments do not "
               "have, and stops on wrong states)") if name == "cp" else ""
        raise SolverSettingsError(f"must be one of {', '.join(LINE_SEARCHES)}, got {name!r}{why}")


@dataclass(frozen=True)
class NewtonReport:
    """Outcome of one Newton solve (rod and solid alike).

    Attributes:
        converged: the solve converged (and every residual norm is finite).
        reason: SNES converged/diverged reason name (``CONVERGED_FNORM_RELATIVE``,
            ``DIVERGED_MAX_IT``, ...; ``DIVERGED_STAGGER`` from the continuation driver when
            staggered updates do not settle).
        iterations: Newton iterations (1 for a linear solve).
        linear_iterations: Krylov iterations summed over the solve (1 per Newton step for LU).
        residual_norms: ||F|| at each iteration, the first being the initial residual.
        ksp_reason: the last linear solve's reason name.
    """

    converged: bool
    reason: str
    iterations: int
    linear_iterations: int = 0
    residual_norms: tuple[float, ...] = field(default_factory=tuple)
    ksp_reason: str = ""

    @property
    def residuals(self) -> tuple[float, ...]:
        """Alias of :attr:`residual_norms` (the rod's name)."""
        return self.residual_norms

    def as_dict(self) -> dict:
        return {"converged": self.converged, "reason": self.reason,
                "iterations": self.iterations, "linear_iterations": self.linear_iterations,
                "residual_norms": list(self.residual_norms), "ksp_reason": self.ksp_reason}

    def summary(self) -> str:
        """One line: reason, iterations and the last residual norms."""
        res = ", ".join(f"{r:.3e}" for r in self.residual_norms[-4:])
        return f"{self.reason} after {self.iterations} Newton iterations, residuals {res}"


class NewtonSolver:
    """Newton's method on F(u) = 0 for a dolfinx Function u (see the module docstring).

    Args:
        F: residual form (UFL, linear in the test function).
        J: its Gateaux derivative (UFL bilinear form).
        u: the unknown Function (initial guess in, last iterate out).
        bcs: Dirichlet conditions (their values are read at each solve).
        linear_solver: :class:`LinearSolver` (default: direct, KLU on one rank / MUMPS on
            several, with the KLU -> MUMPS fall-back).
        line_search: one of :data:`LINE_SEARCHES`.
        rtol, atol, stol, max_it: convergence settings (module docstring).
        linear: a linear problem: one ``ksponly`` step.
        symmetric: the tangent is symmetric positive definite (the iterative solver then uses
            CG, else GMRES; a linear problem is taken as symmetric positive definite).
        near_nullspace: set on the matrix for AMG (default for the iterative solver: the
            rigid-body modes of ``u``'s space, a 3D vector space).
        petsc_options: extra PETSc options (without prefix), applied last.
        serial_blas: run the solve with one OpenBLAS thread (rod tangents are banded: BLAS
            threads only compete for the cores, 2x slower at 18,000 dofs on a loaded 2-core
            machine; 3D solid factorisations gain from threads).
        prefix: start of the unique options prefix.
        jit_options, form_compiler_options: passed to :func:`dolfinx.fem.form`.
    """

    def __init__(self, F: ufl.Form, J: ufl.Form, u: dolfinx.fem.Function,
                 bcs: Sequence[dolfinx.fem.DirichletBC] = (), *,
                 linear_solver: LinearSolver | None = None, line_search: str = "basic",
                 rtol: float = 1e-9, atol: float = 1e-12, stol: float = 1e-10, max_it: int = 25,
                 linear: bool = False, symmetric: bool = False,
                 near_nullspace: PETSc.NullSpace | None = None,
                 petsc_options: dict | None = None, serial_blas: bool = False,
                 prefix: str = "rodfem_newton", jit_options: dict | None = None,
                 form_compiler_options: dict | None = None):
        check_line_search(line_search)
        self.linear_solver = LinearSolver(lu="auto") if linear_solver is None else linear_solver
        self.line_search = line_search
        self.u = u
        self.bcs = list(bcs)
        self.linear = bool(linear)
        self.serial_blas = bool(serial_blas)
        comm = self._comm = u.function_space.mesh.comm
        ls = self.linear_solver
        #: the LU package in use (``klu`` until a fall-back, ``mumps``), None for Krylov
        self.lu = lu_package(ls.lu, comm) if ls.kind == "direct" else None
        self._F = dolfinx.fem.form(F, form_compiler_options=form_compiler_options,
                                   jit_options=jit_options)
        self._J = dolfinx.fem.form(J, form_compiler_options=form_compiler_options,
                                   jit_options=jit_options)
        self.A = fpetsc.create_matrix(self._J)
        self.b = fpetsc.create_vector(self._F)
        self.x = u.x.petsc_vec.duplicate()
        self._locked: list = []  # solution vectors left locked by a failed solve
        self._own_nullspace = None
        if near_nullspace is None and ls.kind == "iterative":
            near_nullspace = self._own_nullspace = rigid_body_modes(u.function_space)
        if near_nullspace is not None:
            self.A.setNearNullSpace(near_nullspace)
        self.prefix = f"{prefix}_{next(_counter)}_"
        self.snes = PETSc.SNES().create(comm)
        self.snes.setOptionsPrefix(self.prefix)
        opts = {"snes_type": "ksponly" if linear else "newtonls",
                "snes_linesearch_type": line_search,
                "snes_divergence_tolerance": 1e30, "snes_max_funcs": 100000,
                **ls.options(symmetric=symmetric or linear, comm=comm)}
        if linear and ls.kind == "iterative":
            opts["ksp_type"] = "cg"
        opts.update(petsc_options or {})
        #: the PETSc options (without prefix) the solver was configured with
        self.options = dict(opts)
        self.snes.setFunction(self._eval_F, self.b)
        self.snes.setJacobian(self._eval_J, self.A)
        self.snes.setTolerances(rtol=rtol, atol=atol, stol=stol, max_it=max_it)
        self._from_options(opts, self.snes, self.snes.getKSP(), self.snes.getKSP().getPC())
        self.rtol, self.atol, self.stol, self.max_it = rtol, atol, stol, max_it
        if not linear:
            self.snes.setConvergenceTest(self._test)
        self._norms: list[float] = []
        self.snes.setMonitor(lambda _snes, _it, norm: self._norms.append(float(norm)))

    # -- settings ------------------------------------------------------------------------
    @property
    def w(self) -> dolfinx.fem.Function:
        """The unknown (the rod's name for :attr:`u`)."""
        return self.u

    @property
    def residual_form(self):
        """The compiled residual form."""
        return self._F

    @property
    def jacobian_form(self):
        """The compiled tangent form."""
        return self._J

    def set_atol(self, atol: float) -> None:
        """Set the absolute residual tolerance (scale it with the load)."""
        self.atol = float(atol)
        self.snes.setTolerances(atol=self.atol)

    def _from_options(self, opts: dict, *objs) -> None:
        """Configure PETSc objects from ``opts`` under the private prefix, then remove the
        options from the global database."""
        db = PETSc.Options()
        for k, v in opts.items():
            db[self.prefix + k] = v
        try:
            for obj in objs:
                obj.setFromOptions()
        finally:
            for k in opts:
                del db[self.prefix + k]

    # -- convergence test --------------------------------------------------------------------
    def _test(self, snes, it, norms):
        """The convergence test of the module docstring."""
        R = PETSc.SNES.ConvergedReason
        xnorm, ynorm, fnorm = norms
        if not np.isfinite(fnorm):
            return R.DIVERGED_FNORM_NAN
        if it == 0:
            self._f0 = self._prev = fnorm
            return R.CONVERGED_FNORM_ABS if fnorm <= self.atol else R.ITERATING
        prev, self._prev = self._prev, fnorm
        if fnorm <= self.atol:
            return R.CONVERGED_FNORM_ABS
        if fnorm <= self.rtol * self._f0:
            return R.CONVERGED_FNORM_RELATIVE
        if ynorm <= self.stol * xnorm and (self.line_search == "basic"
                                           or fnorm <= 1e-3 * self._f0):
            return R.CONVERGED_SNORM_RELATIVE
        if fnorm > 0.5 * prev and fnorm <= 1e-7 * self._f0:
            return R.CONVERGED_SNORM_RELATIVE  # the round-off floor
        if it >= self.max_it:
            return R.DIVERGED_MAX_IT
        return R.ITERATING

    # -- callbacks ---------------------------------------------------------------------------
    def _sync(self, x: PETSc.Vec) -> None:
        x.copy(self.u.x.petsc_vec)
        self.u.x.scatter_forward()

    def _eval_F(self, snes, x, b) -> None:
        self._sync(x)
        with b.localForm() as bl:
            bl.set(0.0)
        fpetsc.assemble_vector(b, self._F)
        fpetsc.apply_lifting(b, [self._J], bcs=[self.bcs], x0=[x], alpha=-1.0)
        b.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
        fpetsc.set_bc(b, self.bcs, x, -1.0)

    def _eval_J(self, snes, x, A, P) -> None:
        self._sync(x)  # do not assume the residual ran first (STACK_NOTES)
        A.zeroEntries()
        fpetsc.assemble_matrix(A, self._J, bcs=self.bcs)
        A.assemble()

    def residual(self) -> PETSc.Vec:
        """The residual vector at the current u (the solver's own vector: copy to keep it)."""
        self.u.x.petsc_vec.copy(self.x)
        self._eval_F(None, self.x, self.b)
        return self.b

    def jacobian(self) -> PETSc.Mat:
        """The tangent matrix at the current u (the solver's own matrix)."""
        self.u.x.petsc_vec.copy(self.x)
        self._eval_J(None, self.x, self.A, self.A)
        return self.A

    def residual_norm(self) -> float:
        """||F(u)|| with the Dirichlet rows (for scaling atol)."""
        return self.residual().norm()

    # -- solve -------------------------------------------------------------------------------
    def switch_to_mumps(self) -> None:
        """Use MUMPS (null-pivot detection) from now on: a fresh KSP (a PC whose factorisation
        failed stays failed)."""
        log.info("KLU failed on this tangent: switching to MUMPS")
        ksp = PETSc.KSP().create(self._comm)
        ksp.setOptionsPrefix(self.prefix)
        ksp.setOperators(self.A)
        self._from_options(lu_options("mumps"), ksp, ksp.getPC())
        self.snes.setKSP(ksp)
        ksp.destroy()  # the SNES holds its reference
        self.lu = "mumps"

    _use_mumps = switch_to_mumps

    def solve(self) -> NewtonReport:
        """Solve from the current u; u holds the last iterate afterwards (module docstring)."""
        start = self.u.x.array.copy() if self.lu == "klu" else None
        rep = self._solve()
        if not rep.converged and self.lu == "klu":
            # a failed factorisation, or iterates that did not converge: MUMPS decides before
            # the step is cut, from the attempt's own start
            log.info("Newton with KLU: %s; repeating with MUMPS", rep.summary())
            self.u.x.array[:] = start
            self.u.x.scatter_forward()
            self.switch_to_mumps()
            rep = self._solve()
        if rep.converged:
            log.debug("Newton: %s", rep)
        else:
            log.info("Newton did not converge: %s", rep.summary())
        return rep

    def _solve(self) -> NewtonReport:
        self._norms = []
        self.u.x.petsc_vec.copy(self.x)
        fpetsc.set_bc(self.x, self.bcs)  # the Dirichlet values go into the initial guess
        self.x.ghostUpdate(addv=PETSc.InsertMode.INSERT, mode=PETSc.ScatterMode.FORWARD)
        blas = single_threaded_blas() if self.serial_blas else contextlib.nullcontext()
        try:
            with blas:
                self.snes.solve(None, self.x)
            reason = self.snes.getConvergedReason()
        except PETSc.Error as exc:  # a factorisation failure inside the solve
            log.debug("SNES raised %s", exc)
            reason = PETSc.SNES.ConvergedReason.DIVERGED_LINEAR_SOLVE
            raised = True
        else:
            raised = False
        self._sync(self.x)
        if raised:
            # an error inside a callback leaves the solution vector locked read-only (PETSc
            # pops the lock only on a normal return; petsc4py 3.22 has no way to pop it): the
            # next attempt gets a fresh vector, the locked one is freed with the solver
            self._locked.append(self.x)
            self.x = self.x.duplicate()
        ksp = self.snes.getKSP()
        kreason = ksp.getConvergedReason()
        its = int(self.snes.getIterationNumber())
        finite = bool(np.isfinite(self.u.x.array).all()) and all(np.isfinite(self._norms))
        if self.linear:
            converged, its = kreason > 0 and finite, 1
        else:
            converged = reason > 0 and finite
        return NewtonReport(bool(converged), REASONS.get(reason, str(reason)), its,
                            int(self.snes.getLinearSolveIterations()), tuple(self._norms),
                            KSP_REASONS.get(kreason, str(kreason)))

    def destroy(self) -> None:
        """Free the PETSc objects (collective)."""
        for obj in (self.snes, self.A, self.b, self.x, self._own_nullspace, *self._locked):
            if obj is not None:
                obj.destroy()
        self._locked = []

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.destroy()
