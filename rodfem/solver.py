"""The rods' Newton solver and load stepping: the shared layer (:mod:`rodfem.numerics`) with the
rods' settings, and the command line's progress bar.

:class:`NewtonSolver` is :class:`rodfem.numerics.newton.NewtonSolver` with the rods' arguments
(``lu``: ``mumps``, ``klu`` or ``auto`` = KLU on one rank, MUMPS on several, with the KLU -> MUMPS
fall-back; ``options``: extra PETSc options) and one OpenBLAS thread during solves (rod tangents
are banded). :func:`solve_static` is :func:`rodfem.numerics.continuation.solve_load_steps` with
the rods' stepping: ``steps`` equal nominal increments, ``max_cuts`` consecutive halvings of a
failed step (at most 10 * max_cuts failures in all), a secant predictor, and ``inner`` returning
the relative change of a staggered update (converged below 1e-10).
"""

from __future__ import annotations

import os
import sys
import time

from mpi4py import MPI

from rodfem.numerics import newton as _newton
from rodfem.numerics.continuation import ContinuationResult, StepRecord, solve_load_steps
from rodfem.numerics.linear import LinearSolver
from rodfem.numerics.newton import LINE_SEARCHES, REASONS, NewtonReport, check_line_search

__all__ = ["NewtonSolver", "LINE_SEARCHES", "check_line_search", "SolveInfo", "StepRecord",
           "StaticResult", "solve_static", "ProgressBar", "REASONS"]

#: the outcome of one Newton solve (``residuals`` = ``residual_norms``)
SolveInfo = NewtonReport
#: the outcome of :func:`solve_static` and :func:`rodfem.continuation.arc_length`
StaticResult = ContinuationResult

#: a staggered update has settled when its relative change is below this
INNER_TOL = 1e-10


class NewtonSolver(_newton.NewtonSolver):
    """Newton's method on F(w) = 0 for the rod's Function w (SNES + pivoting sparse LU).

    Args:
        F, J: UFL residual and its Gateaux derivative.
        w: the unknown Function (updated in place).
        bcs: Dirichlet conditions (their values are read at each solve).
        line_search: one of :data:`LINE_SEARCHES`.
        lu: ``mumps``, ``klu`` (one rank) or ``auto``; should a solve with ``klu`` fail, the
            solver switches to MUMPS for good and repeats it from its start before the caller
            cuts the step.
        options: extra PETSc options (without prefix).
    """

    def __init__(self, F, J, w, bcs, *, rtol=1e-9, atol=1e-12, stol=1e-10, max_it=25,
                 line_search: str = "basic", lu: str = "mumps",
                 options: dict | None = None, jit_options: dict | None = None):
        super().__init__(F, J, w, bcs, linear_solver=LinearSolver("direct", lu=lu),
                         line_search=line_search, rtol=rtol, atol=atol, stol=stol,
                         max_it=max_it, petsc_options=options, serial_blas=True,
                         jit_options=jit_options)


def solve_static(problem, solver, *, steps: int = 1, max_cuts: int = 10,
                 grow: bool = False, record=None,
                 progress=None, inner=None, lam_start: float = 0.0,
                 lam_end: float = 1.0, predictor: bool = True) -> ContinuationResult:
    """Load stepping from lam_start to lam_end in ``steps`` equal increments, with step cutting.

    Args:
        max_cuts: consecutive halvings of a failed step before giving up (README: analysis).
        record: callable() -> dict, evaluated after each converged step (e.g. the tip).
        inner: callable() -> float: a staggered update after each converged solve (e.g. the
            contraction of source 002's law); the step is re-solved until it returns < 1e-10.
        grow: allow increments larger than the nominal one after easy steps.
        predictor: start each step from the last converged increment scaled to the new one.
    """
    hook = None if inner is None else (lambda _k: inner() < INNER_TOL)
    return solve_load_steps(problem, solver, steps=steps, lam_start=lam_start, lam_end=lam_end,
                            max_cuts=max_cuts, grow=grow, predictor=predictor, inner=hook,
                            record=record, progress=progress)


class ProgressBar:
    """A one-line progress bar on stderr (for long runs of the command line)."""

    def __init__(self, stream=None, width=30, enabled=True):
        self.stream = sys.stderr if stream is None else stream
        self.width = width
        self.enabled = enabled and MPI.COMM_WORLD.rank == 0
        self.t0 = time.perf_counter()
        # under mpirun a line redrawn with "\r" stays unterminated, and Open MPI 5 puts such a
        # rest in front of the next output on either stream (crosssections.clikit.to_stderr):
        # there each update is a whole line of its own
        self.whole_lines = stream is None and "PMIX_RANK" in os.environ

    def __call__(self, lam: float, step: int, its: int, note: str = ""):
        if not self.enabled:
            return
        n = int(round(self.width * min(max(lam, 0.0), 1.0)))
        bar = "#" * n + "." * (self.width - n)
        text = (f"rodfem [{bar}] load {lam:7.4f}  step {step:3d}  newton {its:2d}  "
                f"{time.perf_counter() - self.t0:6.1f} s {note:12s}")
        if self.whole_lines:
            from crosssections.clikit import to_stderr
            to_stderr(text.rstrip())
            return
        self.stream.write("\r" + text)
        self.stream.flush()

    def close(self):
        if self.enabled and not self.whole_lines:
            self.stream.write("\n")
            self.stream.flush()
