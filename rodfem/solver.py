"""Nonlinear solver: one object owning its petsc4py SNES, and load stepping with step cutting.

:class:`NewtonSolver` compiles the residual and tangent forms once, owns its PETSc objects (SNES,
matrix, vectors; options under a private prefix, removed from the global database after
``setFromOptions``; ``destroy()`` or use as a context manager) and solves with Newton's method
(SNES ``newtonls``) and a pivoting sparse LU that takes the non-symmetric tangents of dead and
follower moments and the zero diagonal blocks of Lagrange multipliers: KLU on one rank (1.2-1.5x
faster than MUMPS on rod tangents), with MUMPS as its fall-back, and MUMPS on several ranks.
The line search is a choice (:data:`LINE_SEARCHES`): ``basic`` (full Newton steps, the default)
or PETSc's ``bt`` (backtracking), ``l2`` (secant on the l2 norm of the residual) and ``nleqerr``
(Deuflhard's error-oriented damping).

STACK_NOTES followed: the divergence tolerance is set large (the default 1e4 aborts the first step
of a stiff rod); convergence by ``rtol`` or ``stol`` with a scaled ``atol``; line search ``basic``
by default (plain Newton with load-step cutting: a 3/4-turn roll-up in one load step takes 2
iterations with it, 17 with ``bt``). With a damping line search a short step means a stalled
search as often as a converged iterate, so the step test (``stol``) counts only once the residual
has fallen 1000-fold. PETSc's ``cp`` search is refused: it minimises a merit function that a
non-conservative (dead or follower moment) tangent does not have, and under a dead end moment it
stopped on a wrong state with a tiny step that met ``stol``.

:func:`solve_static` steps the load factor from 0 to 1; on divergence it restores the last
converged state and halves the step. It never raises on non-convergence: the result says
``converged=False`` with the reason, iterations and residuals, and keeps the last converged state.
"""

from __future__ import annotations

import dataclasses
import itertools
import logging
import sys
import time

import numpy as np
from mpi4py import MPI
from petsc4py import PETSc

import dolfinx
import dolfinx.fem.petsc as fpetsc

from crosssections.blas import single_threaded_blas

__all__ = ["NewtonSolver", "LINE_SEARCHES", "check_line_search", "SolveInfo", "StepRecord",
           "StaticResult", "solve_static", "ProgressBar", "REASONS"]

log = logging.getLogger("rodfem")

REASONS = {getattr(PETSc.SNES.ConvergedReason, k): k
           for k in dir(PETSc.SNES.ConvergedReason) if not k.startswith("_")}

_counter = itertools.count()

#: line searches offered (SNES ``snes_linesearch_type``) and what each does
LINE_SEARCHES = {
    "basic": "full Newton steps (no line search); load-step cutting handles divergence",
    "bt": "backtracking (cubic) on the residual norm",
    "l2": "secant line search on the l2 norm of the residual",
    "nleqerr": "Deuflhard's error-oriented affine-invariant damping",
}


def check_line_search(name) -> None:
    """Raise ValueError unless ``name`` is one of :data:`LINE_SEARCHES`."""
    if name not in LINE_SEARCHES:
        why = (" (PETSc's cp minimises a merit function that dead and follower moments do not "
               "have, and stops on wrong states)") if name == "cp" else ""
        raise ValueError(f"must be one of {', '.join(LINE_SEARCHES)}, got {name!r}{why}")


def _lu_options(lu: str) -> dict:
    """PETSc options of the direct solve (without prefix)."""
    opts = {"ksp_type": "preonly", "pc_type": "lu", "pc_factor_mat_solver_type": lu}
    if lu == "mumps":
        opts["mat_mumps_icntl_24"] = 1  # null-pivot detection: singular tangents fail cleanly
    return opts


@dataclasses.dataclass(frozen=True)
class SolveInfo:
    converged: bool
    reason: str
    iterations: int
    residuals: tuple[float, ...]


class NewtonSolver:
    """Newton's method on F(w) = 0 for a dolfinx Function w, with SNES and direct LU.

    Args:
        F, J: UFL residual and its Gateaux derivative.
        w: the unknown Function (updated in place).
        bcs: Dirichlet conditions (their values are read at each solve).
        line_search: one of :data:`LINE_SEARCHES`.
        lu: the sparse direct solver: ``mumps`` (any number of ranks), ``klu`` (SuiteSparse's
            KLU, one rank: 1.2-1.5x faster than MUMPS on rod tangents from 8 to 4096 elements)
            or ``auto`` (``klu`` on one rank, ``mumps`` on several). Both pivot, so they take
            the zero diagonal blocks of Lagrange multipliers. Should a solve with ``klu`` fail,
            the solver switches to MUMPS for good and repeats it before the caller cuts the step.
        options: extra PETSc options (without prefix).
    """

    def __init__(self, F, J, w, bcs, *, rtol=1e-9, atol=1e-12, stol=1e-10, max_it=25,
                 line_search: str = "basic", lu: str = "mumps",
                 options: dict | None = None, jit_options: dict | None = None):
        check_line_search(line_search)
        self.line_search = line_search
        self.w = w
        self.bcs = list(bcs)
        comm = w.function_space.mesh.comm
        if lu == "auto":
            lu = "klu" if comm.size == 1 else "mumps"
        if lu not in ("mumps", "klu") or (lu == "klu" and comm.size > 1):
            raise ValueError(f"lu must be mumps, or klu on one rank (or auto), not {lu!r}")
        self.lu = lu
        self._comm = comm
        self._F = dolfinx.fem.form(F, jit_options=jit_options)
        self._J = dolfinx.fem.form(J, jit_options=jit_options)
        self.A = fpetsc.create_matrix(self._J)
        self.b = fpetsc.create_vector(self._F)
        self.x = w.x.petsc_vec.duplicate()
        self.prefix = f"rodfem_newton_{next(_counter)}_"
        self.snes = PETSc.SNES().create(comm)
        self.snes.setOptionsPrefix(self.prefix)
        opts = {
            "snes_type": "newtonls", "snes_linesearch_type": line_search,
            "snes_divergence_tolerance": 1e30, "snes_max_funcs": 100000, **_lu_options(lu),
            **(options or {}),
        }
        self.snes.setFunction(self._eval_F, self.b)
        self.snes.setJacobian(self._eval_J, self.A)
        self.snes.setTolerances(rtol=rtol, atol=atol, stol=stol, max_it=max_it)
        self._from_options(opts, self.snes, self.snes.getKSP(), self.snes.getKSP().getPC())
        self.snes.setConvergenceHistory(length=max_it + 1, reset=True)
        self.atol = atol
        self.rtol, self.stol, self.max_it = rtol, stol, max_it
        self.snes.setConvergenceTest(self._test)

    def _test(self, snes, it, norms):
        """PETSc's tests (atol, rtol, stol, max_it) plus the round-off floor: once Newton stops
        converging (||F|| no longer halves) with ||F|| already below 1e-7 ||F0||, the residual is
        round-off (strains are differences of O(1) numbers) and more iterations cannot help."""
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
            # a damped search may take a tiny step because it stalled: not convergence
            return R.CONVERGED_SNORM_RELATIVE
        if fnorm > 0.5 * prev and fnorm <= 1e-7 * self._f0:
            return R.CONVERGED_SNORM_RELATIVE  # the round-off floor
        if it >= self.max_it:
            return R.DIVERGED_MAX_IT
        return R.ITERATING

    def set_atol(self, atol: float):
        self.atol = atol

    def _sync(self, x):
        x.copy(self.w.x.petsc_vec)
        self.w.x.scatter_forward()

    def _eval_F(self, snes, x, b):
        self._sync(x)
        with b.localForm() as bl:
            bl.set(0.0)
        fpetsc.assemble_vector(b, self._F)
        fpetsc.apply_lifting(b, [self._J], bcs=[self.bcs], x0=[x], alpha=-1.0)
        b.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
        fpetsc.set_bc(b, self.bcs, x, -1.0)

    def _eval_J(self, snes, x, A, P):
        self._sync(x)  # do not assume F ran first (STACK_NOTES)
        A.zeroEntries()
        fpetsc.assemble_matrix(A, self._J, bcs=self.bcs)
        A.assemble()

    def residual_norm(self) -> float:
        """||F(w)|| with the Dirichlet rows (for atol scaling)."""
        self.w.x.petsc_vec.copy(self.x)
        self._eval_F(self.snes, self.x, self.b)
        return self.b.norm()

    def _from_options(self, opts: dict, *objs):
        """Configure PETSc objects from ``opts`` under the private prefix, then remove them
        from the global options database."""
        db = PETSc.Options()
        for k, v in opts.items():
            db[self.prefix + k] = v
        for obj in objs:
            obj.setFromOptions()
        for k in opts:
            del db[self.prefix + k]

    def _use_mumps(self):
        """Switch the LU to MUMPS (null-pivot detection) for good: a fresh KSP (a PC whose
        factorisation failed stays failed)."""
        log.info("KLU failed on this tangent: switching to MUMPS")
        ksp = PETSc.KSP().create(self._comm)
        ksp.setOptionsPrefix(self.prefix)
        ksp.setOperators(self.A)
        self._from_options(_lu_options("mumps"), ksp, ksp.getPC())
        self.snes.setKSP(ksp)
        ksp.destroy()  # the SNES holds its reference
        self.lu = "mumps"

    def solve(self) -> SolveInfo:
        start = self.w.x.array.copy() if self.lu == "klu" else None
        info = self._solve()
        if not info.converged and self.lu == "klu":
            # a failed factorisation, or steps that did not converge: MUMPS decides before the
            # step is cut, from the same start (the residual callbacks wrote the iterates to w)
            self.w.x.array[:] = start
            self.w.x.scatter_forward()
            self._use_mumps()
            info = self._solve()
        return info

    def _solve(self) -> SolveInfo:
        self.w.x.petsc_vec.copy(self.x)
        # the Dirichlet values go into the initial guess, so the first residual is the load
        fpetsc.set_bc(self.x, self.bcs)
        self.x.ghostUpdate(addv=PETSc.InsertMode.INSERT, mode=PETSc.ScatterMode.FORWARD)
        self.snes.setConvergenceHistory(length=self.snes.getTolerances()[3] + 1, reset=True)
        try:
            # MUMPS on a rod's banded tangent: OpenBLAS threads only compete for the cores
            # (2x slower at 18,000 dofs on a loaded 2-core machine)
            with single_threaded_blas():
                self.snes.solve(None, self.x)
            reason = self.snes.getConvergedReason()
        except PETSc.Error as exc:  # a factorisation failure inside the solve
            log.debug("SNES raised %s", exc)
            reason = PETSc.SNES.ConvergedReason.DIVERGED_LINEAR_SOLVE
        its = self.snes.getIterationNumber()
        hist = self.snes.getConvergenceHistory()[0]
        res = tuple(float(r) for r in hist[: its + 1])
        ok = reason > 0 and all(np.isfinite(res))
        if ok:
            self._sync(self.x)
        if reason < 0 or not np.all(np.isfinite(res)):
            ok = False
        return SolveInfo(ok, REASONS.get(reason, str(reason)), its, res)

    def destroy(self):
        for obj in (self.snes, self.A, self.b, self.x):
            obj.destroy()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.destroy()


class ProgressBar:
    """A one-line progress bar on stderr (for long runs of the command line)."""

    def __init__(self, stream=None, width=30, enabled=True):
        self.stream = sys.stderr if stream is None else stream
        self.width = width
        self.enabled = enabled and MPI.COMM_WORLD.rank == 0
        self.t0 = time.perf_counter()

    def __call__(self, lam: float, step: int, its: int, note: str = ""):
        if not self.enabled:
            return
        n = int(round(self.width * min(max(lam, 0.0), 1.0)))
        bar = "#" * n + "." * (self.width - n)
        self.stream.write(f"\rrodfem [{bar}] load {lam:7.4f}  step {step:3d}  newton {its:2d}  "
                          f"{time.perf_counter() - self.t0:6.1f} s {note:12s}")
        self.stream.flush()

    def close(self):
        if self.enabled:
            self.stream.write("\n")
            self.stream.flush()


@dataclasses.dataclass
class StepRecord:
    load_factor: float
    newton_iterations: int
    residuals: tuple[float, ...]
    data: dict


@dataclasses.dataclass
class StaticResult:
    converged: bool
    steps: list
    load_factor: float
    reason: str = ""
    message: str = ""
    failed_attempt: SolveInfo | None = None
    cuts: int = 0
    newton_iterations: int = 0
    #: arc length only: the first maximum of the load factor along the path (parabola through
    #: the three steps around it), None if the path did not turn
    limit_load_factor: float | None = None


def solve_static(problem, solver: NewtonSolver, *, steps: int = 1, max_cuts: int = 10,
                 min_step: float | None = None, grow: bool = False, record=None,
                 progress=None, inner=None, lam_start: float = 0.0,
                 lam_end: float = 1.0, predictor: bool = True) -> StaticResult:
    """Load stepping from lam_start to lam_end in ``steps`` equal increments, with step cutting.

    Args:
        record: callable() -> dict, evaluated after each converged step (e.g. the tip).
        inner: callable() -> float: a staggered update after each converged solve (e.g. the
            contraction of source 002's law); the step is re-solved until it returns < 1e-10.
        grow: allow increments larger than the nominal one after easy steps.
        predictor: start each step from the last converged increment scaled to the new one
            (a secant predictor; with the incremental rotation the increment of theta is the
            converged theta itself).
    """
    direction = 1.0 if lam_end >= lam_start else -1.0
    nominal = abs(lam_end - lam_start) / max(int(steps), 1)
    dl = nominal
    min_step = nominal / 2**max_cuts if min_step is None else min_step
    lam_n = lam_start
    problem.lam_n = lam_start
    out: list[StepRecord] = []
    cuts = 0
    total_its = 0
    ext = max(_external_scale(problem, solver, lam_end), 1e-300)
    solver.set_atol(1e-11 * ext)
    k = 0
    w = problem.model.w
    inc, dl_inc = None, None  # last converged increment (secant predictor)
    while direction * (lam_end - lam_n) > 1e-12 * abs(lam_end - lam_start):
        lam = lam_n + direction * min(dl, abs(lam_end - lam_n))
        saved = w.x.array.copy()
        if predictor and inc is not None:
            w.x.array[:] += ((lam - lam_n) / dl_inc) * inc
            w.x.scatter_forward()
        problem.set_load(lam)
        info = solver.solve()
        its = info.iterations
        if info.converged and inner is not None:
            for _ in range(50):
                change = inner()
                if change < 1e-10:
                    break
                info2 = solver.solve()
                its += info2.iterations
                if not info2.converged:
                    info = info2
                    break
        total_its += its
        if info.converged:
            # record before the commit: the incremental update changes the parametrisation of
            # the virtual rotations, so reactions are evaluated in the one that converged
            rec = record() if record is not None else {}
            inc, dl_inc = w.x.array - saved, lam - lam_n
            problem.commit(lam)
            k += 1
            out.append(StepRecord(lam, its, info.residuals, rec))
            if progress is not None:
                progress(lam, k, its)
            lam_n = lam
            log.info("step %d: load factor %.6g converged in %d iterations", k, lam, its)
            if grow and its <= 4:
                dl = min(dl * 1.5, 4 * nominal)
            elif dl < nominal and its <= 6:
                dl = min(2 * dl, nominal)
        else:
            problem.model.w.x.array[:] = saved
            problem.model.w.x.scatter_forward()
            problem.set_load(lam_n)
            cuts += 1
            log.info("load factor %.6g: %s after %d iterations; cutting the step", lam,
                     info.reason, info.iterations)
            if progress is not None:
                progress(lam_n, k, info.iterations, note="cut")
            dl /= 2
            if dl < min_step or cuts > 10 * max_cuts:
                msg = (f"no convergence beyond load factor {lam_n:.6g} ({info.reason} after "
                       f"{info.iterations} Newton iterations, residuals "
                       f"{', '.join(f'{r:.3e}' for r in info.residuals[-4:])}); the last "
                       "converged state is kept")
                return StaticResult(False, out, lam_n, info.reason, msg, info, cuts, total_its)
    return StaticResult(True, out, lam_n, "CONVERGED", "", None, cuts, total_its)


def _external_scale(problem, solver, lam_end):
    """Norm of the residual of the reference state at full load (the size of the loads)."""
    w = problem.model.w
    saved = w.x.array.copy()
    lam0 = float(problem.lam.value)
    problem.set_load(lam_end)
    r1 = solver.residual_norm()
    problem.set_load(0.0)
    r0 = solver.residual_norm()
    w.x.array[:] = saved
    w.x.scatter_forward()
    problem.set_load(lam0)
    val = abs(r1 - r0) if r1 != r0 else r1
    return val if val > 0 else 1.0
