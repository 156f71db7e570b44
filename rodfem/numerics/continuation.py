"""Continuation drivers shared by the rods and the 3D solid: load control with step cutting, and
arc length through limit points.

**The problem protocol** (:class:`LoadProblem`). The drivers see a problem only through

============================  =====================================================================
member                        meaning
============================  =====================================================================
``state``                     the unknown Function (the Newton solver's ``u``)
``lam``                       the dolfinx Constant holding the load factor the forms read
``lam_n``                     the load factor of the committed state (the driver sets it at start)
``set_load(lam)``             set the load factor and every prescribed value that follows it
``commit(lam)``               after a converged step: update history (stored rotations, nodal
                              triads) and ``lam_n``
``snapshot()``, ``restore``   state beyond ``state`` that staggered updates change (follower
                              directions); None / no-op when there is none
============================  =====================================================================

implemented by :class:`rodfem.loads.RodProblem` and :class:`rodfem.solid.model.SolidModel`. Arc
length also needs :class:`ArcLengthProblem`: ``arc_length_weights()`` (the weight of each local
dof in the path norm) and ``check_arc_length()`` (raise if a support prescribes a value).

**Load control** (:func:`solve_load_steps`): the load factor goes from ``lam_start`` through the
targets with step cutting and growth (:func:`rodfem.numerics.timestepping.march`, whose rules
apply: ``max_cuts`` is the number of consecutive halvings of a failed step; the next failure in a
row gives up, keeping the last converged state). Each step starts from a secant predictor (the
last converged increment scaled to the new one; with the rod's incremental rotation the increment
of theta is the converged theta itself) unless ``predictor=False``. A *staggered* update
``inner(k) -> bool`` (the rod's nonlinear law: its contraction; the solid: follower directions)
runs after each converged solve: it updates lagged quantities from the converged state and returns
True once they have settled; otherwise the step is solved again (at most ``max_inner`` times, then
the attempt fails with ``DIVERGED_STAGGER``). ``atol`` is set to 1e-11 times the size of the
loads (the residual of the start state at full load minus at zero load).

**Arc length** (:func:`arc_length`; Riks 1979, Crisfield 1981's cylindrical constraint, and the
bordering algorithm of Crisfield, *Non-linear finite element analysis of solids and structures*
vol. 1, sec. 9.3). Unknowns (w, lam) with F(w, lam) = F_int(w) - lam q(w) (every load is
proportional to lam, so q = F(w, 0) - F(w, 1) exactly, also for follower loads) and the constraint
||w - w_n||_W^2 = dl^2, the weighted norm counting the dofs by ``arc_length_weights`` (the rod:
displacements 1, rotations L^2, multipliers 0). Each correction solves K a = -F and K b = q with
one LU (MUMPS) and borders them::

    dlam = -(g + 2 dw.W a) / (2 dw.W b),   delta w = a + dlam b,   g = ||dw||_W^2 - dl^2.

The predictor follows the tangent t = K^-1 q, its sign the previous increment (so the path turns
at limit points); the arc length adapts to the Newton iterations (factor sqrt(desired/its) in
[0.5, 1.5], at most twice the first), and is halved, the state restored, on failure. Near lam = 1
the last step is load-controlled onto lam = 1 exactly. ``limit_load_factor`` is the vertex of the
parabola through the steps around the first maximum of lam.

Results: one frozen :class:`ContinuationResult` (converged, steps, load factor, reason, message,
the failed attempt, cuts, Newton iterations, limit load factor).
"""

from __future__ import annotations

import dataclasses
import logging
from collections.abc import Callable, Sequence
from dataclasses import field
from typing import Any, Protocol, runtime_checkable

import numpy as np

from crosssections.blas import single_threaded_blas
from crosssections.lean import dataclass
from rodfem.numerics.linear import make_lu_ksp
from rodfem.numerics.newton import NewtonReport, NewtonSolver
from rodfem.numerics.timestepping import StepOutcome, StepPolicy, march

__all__ = ["LoadProblem", "ArcLengthProblem", "StepRecord", "ContinuationResult",
           "LoadStepper", "solve_load_steps", "arc_length", "limit_point"]

log = logging.getLogger(__name__)


@runtime_checkable
class LoadProblem(Protocol):
    """What the continuation drivers need from a problem (module docstring)."""

    lam: Any
    lam_n: float

    @property
    def state(self) -> Any: ...

    def set_load(self, lam: float) -> None: ...

    def commit(self, lam: float) -> None: ...

    def snapshot(self) -> Any: ...

    def restore(self, snapshot: Any) -> None: ...


@runtime_checkable
class ArcLengthProblem(LoadProblem, Protocol):
    """A :class:`LoadProblem` that arc-length continuation can follow."""

    def arc_length_weights(self) -> np.ndarray: ...

    def check_arc_length(self) -> None: ...


@dataclass(frozen=True)
class StepRecord:
    """One converged step.

    Attributes:
        load_factor: lambda reached. newton_iterations: of the step (staggered re-solves
            included). residuals: ||F|| of its last Newton solve. data: what ``record``
            returned. linear_iterations: Krylov iterations of the step.
    """

    load_factor: float
    newton_iterations: int
    residuals: tuple[float, ...] = ()
    data: dict = field(default_factory=dict)
    linear_iterations: int = 0


@dataclass(frozen=True)
class ContinuationResult:
    """Outcome of a continuation (load control or arc length).

    Attributes:
        converged: the last load factor was reached (or, arc length with ``stop_at_limit``, the
            path passed its first limit point).
        steps: the converged steps (the problem's state holds the last one).
        load_factor: the last converged load factor.
        reason: ``CONVERGED``, ``CONVERGED_LIMIT_POINT``, the failed attempt's SNES reason, or
            ``ARC_LENGTH_STOPPED``.
        message: why not, in a sentence ("no convergence beyond load factor ...").
        failed_attempt: the Newton report of the attempt that ended the run.
        cuts: failed attempts in total. newton_iterations: all attempts' iterations.
        limit_load_factor: arc length: the first maximum of the load factor along the path
            (parabola through the three steps around it), None if the path did not turn.
    """

    converged: bool
    steps: tuple[StepRecord, ...]
    load_factor: float
    reason: str = ""
    message: str = ""
    failed_attempt: NewtonReport | None = None
    cuts: int = 0
    newton_iterations: int = 0
    limit_load_factor: float | None = None


class LoadStepper:
    """A :class:`rodfem.numerics.timestepping.Stepper` whose parameter is the load factor.

    Args:
        problem: a :class:`LoadProblem`.
        solver: the Newton solver of the problem's residual (its ``u`` is ``problem.state``).
        lam_start: the load factor of the current (committed) state.
        predictor: start each attempt from the secant predictor.
        inner: the staggered update ``inner(k) -> bool`` (module docstring), or None.
        max_inner: staggered re-solves allowed per step.
    """

    def __init__(self, problem: LoadProblem, solver: NewtonSolver, *, lam_start: float = 0.0,
                 predictor: bool = True, inner: Callable[[int], bool] | None = None,
                 max_inner: int = 50):
        self.problem, self.solver = problem, solver
        self.predictor, self.inner, self.max_inner = predictor, inner, int(max_inner)
        self._t = float(lam_start)
        problem.lam_n = self._t
        self._inc = self._dl_inc = None  # last converged increment (secant predictor)
        self._saved = self._snap = self._lam = None

    @property
    def t(self) -> float:
        return self._t

    @property
    def state(self):
        return self.problem.state

    def step(self, dt: float) -> NewtonReport:
        w = self.problem.state
        lam = self._t + dt
        self._saved = w.x.array.copy()
        self._snap = self.problem.snapshot()
        if self.predictor and self._inc is not None:
            w.x.array[:] += ((lam - self._t) / self._dl_inc) * self._inc
            w.x.scatter_forward()
        self.problem.set_load(lam)
        rep = self.solver.solve()
        if rep.converged and self.inner is not None:
            rep = self._stagger(rep)
        self._lam = lam
        return rep

    def _stagger(self, rep: NewtonReport) -> NewtonReport:
        its, lits = rep.iterations, rep.linear_iterations
        for k in range(self.max_inner):
            if self.inner(k):
                return dataclasses.replace(rep, iterations=its, linear_iterations=lits)
            rep = self.solver.solve()
            its += rep.iterations
            lits += rep.linear_iterations
            if not rep.converged:
                return dataclasses.replace(rep, iterations=its, linear_iterations=lits)
        log.info("staggered updates did not settle in %d re-solves", self.max_inner)
        return NewtonReport(False, "DIVERGED_STAGGER", its, lits, rep.residual_norms,
                            rep.ksp_reason)

    def commit(self) -> None:
        w = self.problem.state
        self._inc, self._dl_inc = w.x.array - self._saved, self._lam - self._t
        self.problem.commit(self._lam)
        self._t = self._lam

    def rollback(self) -> None:
        w = self.problem.state
        w.x.array[:] = self._saved
        w.x.scatter_forward()
        self.problem.restore(self._snap)
        self.problem.set_load(self._t)


def external_scale(problem: LoadProblem, solver: NewtonSolver, lam_end: float) -> float:
    """The size of the loads: | ||F(w, lam_end)|| - ||F(w, 0)|| | at the current state w
    (||F(w, lam_end)|| if that is zero, 1 if both are), the state and load factor left as found."""
    w = problem.state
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


def solve_load_steps(problem: LoadProblem, solver: NewtonSolver, *, steps: int = 1,
                     load_factors: Sequence[float] | None = None, lam_start: float = 0.0,
                     lam_end: float = 1.0, max_cuts: int = 10,
                     max_total_cuts: int | None = -1, grow: bool = False,
                     predictor: bool = True, inner: Callable[[int], bool] | None = None,
                     max_inner: int = 50, record: Callable[[], dict] | None = None,
                     progress=None, on_step: Callable[[StepRecord], None] | None = None,
                     on_attempt: Callable[[float, NewtonReport], None] | None = None,
                     scale_atol: bool = True) -> ContinuationResult:
    """Load control from ``lam_start`` (module docstring); never raises on non-convergence.

    Args:
        steps: ``lam_start`` -> ``lam_end`` in ``steps`` equal nominal increments (the rod's
            stepping: after a cut the steps need not fall on the nominal grid).
        load_factors: instead, load factors to reach exactly, each in one nominal step (the
            solid's stepping).
        max_cuts: consecutive halvings of a failed step before giving up.
        max_total_cuts: failed attempts allowed in all; -1: 10 * max_cuts; None: no limit.
        grow: let easy steps grow (up to 4 nominal increments).
        predictor, inner, max_inner: see :class:`LoadStepper`.
        record: () -> dict after each converged step, before the commit (e.g. the tip).
        progress: ``progress(lam, step, iterations, note="")`` (the command line's bar).
        on_step: called with each :class:`StepRecord`.
        on_attempt: called with the attempted load factor and the report of every attempt.
        scale_atol: set the solver's atol to 1e-11 times :func:`external_scale`.
    """
    if load_factors is not None:
        targets, increment = [float(x) for x in load_factors], None
    else:
        targets = [float(lam_end)]
        increment = abs(float(lam_end) - lam_start) / max(int(steps), 1)
    if max_total_cuts == -1:
        max_total_cuts = 10 * max_cuts
    stepper = LoadStepper(problem, solver, lam_start=lam_start, predictor=predictor,
                          inner=inner, max_inner=max_inner)
    if scale_atol:
        solver.set_atol(1e-11 * max(external_scale(problem, solver, targets[-1]), 1e-300))
    if abs(targets[-1] - lam_start) == 0.0:
        return ContinuationResult(True, (), float(lam_start), "CONVERGED")

    done = [0]  # converged steps so far (for the progress bar on a cut)

    def stepped(out: StepOutcome, k: int):
        done[0] = k
        log.info("step %d: load factor %.6g converged in %d iterations", k, out.t,
                 out.report.iterations)
        if progress is not None:
            progress(out.t, k, out.report.iterations)
        if on_step is not None:
            on_step(_record_of(out))

    def cut(t: float, rep: NewtonReport):
        log.info("load factor %.6g: failed (%s); cutting the step", t, rep.summary())
        if progress is not None:
            progress(t, done[0], rep.iterations, note="cut")

    res = march(stepper, targets, increment=increment,
                policy=StepPolicy(max_cuts=max_cuts, max_total_cuts=max_total_cuts, grow=grow),
                record=record, on_step=stepped, on_cut=cut, on_attempt=on_attempt)
    recs = tuple(_record_of(s) for s in res.steps)
    if res.converged:
        return ContinuationResult(True, recs, res.t, "CONVERGED", "", None, res.cuts,
                                  res.iterations)
    rep = res.failure
    msg = (f"no convergence beyond load factor {res.t:.6g} ({rep.summary()}); the last "
           "converged state is kept")
    _warn(problem, msg)
    return ContinuationResult(False, recs, res.t, rep.reason, msg, rep, res.cuts, res.iterations)


def _warn(problem: LoadProblem, msg: str) -> None:
    """A warning on rank 0 (every rank has the same message)."""
    if problem.state.function_space.mesh.comm.rank == 0:
        log.warning(msg)


def _record_of(out: StepOutcome) -> StepRecord:
    r = out.report
    return StepRecord(out.t, r.iterations, r.residual_norms, out.data, r.linear_iterations)


def limit_point(lams) -> float | None:
    """First maximum of a sequence of load factors: the vertex of the parabola through the step
    before it, it and the step after (None while the path has not turned)."""
    lam = np.asarray(lams, dtype=float)
    for i in range(1, lam.size - 1):
        if lam[i] >= lam[i - 1] and lam[i + 1] < lam[i]:
            c = np.polyfit([-1.0, 0.0, 1.0], lam[i - 1:i + 2], 2)
            return float(np.polyval(c, -c[1] / (2 * c[0]))) if c[0] < 0 else float(lam[i])
    return None


def arc_length(problem: ArcLengthProblem, solver: NewtonSolver, *, steps: int = 10,
               length: float | None = None, record: Callable[[], dict] | None = None,
               max_steps: int = 500, max_it: int = 15, tol: float = 1e-9, progress=None,
               lam_end: float = 1.0, desired_its: int = 5, stop_at_limit: bool = False,
               max_cuts: int = 40) -> ContinuationResult:
    """Arc-length continuation from the committed state at load factor 0 (module docstring).

    Args:
        steps: the first arc length is the tangent step of a 1/steps load increment (unless
            ``length`` gives it).
        max_steps: converged steps allowed before stopping (not converged).
        max_it, tol: corrections per step; convergence at ||F|| <= tol ||q|| with the
            constraint met to 1e-8 dl^2.
        desired_its: the arc length adapts towards this many corrections per step.
        stop_at_limit: stop (converged) two steps after the first limit point.
        max_cuts: failed steps (halvings of the arc length) allowed in all.
    """
    problem.check_arc_length()
    w = problem.state
    weight = np.asarray(problem.arc_length_weights(), dtype=float)
    comm = w.function_space.mesh.comm
    imap = w.function_space.dofmap.index_map
    nown = imap.size_local * w.function_space.dofmap.index_map_bs
    weight_own = weight[:nown]

    def dot_w(a, b):
        return comm.allreduce(float(np.dot(weight_own * a[:nown], b[:nown])))

    A = solver.A
    ksp = make_lu_ksp(A, "mumps", comm)
    va, vb, vq = (solver.x.duplicate() for _ in range(3))

    def residual(lam):
        problem.set_load(lam)
        return solver.residual()

    def load_vector():
        lam_now = float(problem.lam.value)
        r0 = residual(0.0).copy()
        r1 = residual(1.0)
        r0.axpy(-1.0, r1)  # q = F(w, 0) - F(w, 1)
        # back to the current load: the tangent that follows must be K(w, lam), not K(w, 1)
        # (with follower loads or dead moments K depends on lam; K(w, 1) made Newton take 8-9
        # corrections a step on Lee's frame under a follower load instead of 2-3)
        problem.set_load(lam_now)
        return r0

    def tangent():
        solver.jacobian()
        ksp.setOperators(A)

    ext = None
    out: list[StepRecord] = []
    lam_n = 0.0
    prev = None  # previous converged increment (w, lam)
    total_its, cuts, k = 0, 0, 0
    dl = dl0 = length
    try:
        with single_threaded_blas():
            while k < max_steps:
                saved = w.x.array.copy()
                problem.set_load(lam_n)
                tangent()
                q = load_vector()
                if ext is None:
                    ext = q.norm() or 1.0
                ksp.solve(q, vq)
                t = vq.getArray().copy()
                nt = np.sqrt(max(dot_w(t, t), 1e-300))
                if dl is None:  # first arc length: the tangent step of a 1/steps increment
                    dl = nt * (lam_end / steps)
                if dl0 is None:
                    dl0 = dl
                sign = 1.0
                if prev is not None:
                    sign = 1.0 if dot_w(t, prev[0]) >= 0 else -1.0
                dlam = sign * dl / nt
                last = lam_n + dlam >= lam_end and sign > 0
                if last:
                    dlam = lam_end - lam_n
                w.x.petsc_vec.axpy(dlam, vq)
                w.x.scatter_forward()
                lam = lam_n + dlam
                ok = False
                its = 0
                res_hist = []
                for its in range(1, max_it + 1):
                    F = residual(lam)
                    fn = F.norm()
                    dw = w.x.array - saved
                    g = dot_w(dw, dw) - dl**2
                    res_hist.append(fn)
                    log.debug("arc-length its %d |F| %.3e g %.3e lam %.6g", its, fn, g, lam)
                    if not np.isfinite(fn):
                        break
                    if fn <= tol * ext and (last or abs(g) <= 1e-8 * dl**2):
                        ok = True
                        its -= 1
                        break
                    tangent()
                    F.scale(-1.0)
                    ksp.solve(F, va)
                    if ksp.getConvergedReason() < 0:
                        break
                    if last:
                        w.x.petsc_vec.axpy(1.0, va)
                    else:
                        q = load_vector()
                        tangent()
                        ksp.solve(q, vb)
                        a = va.getArray()
                        bb = vb.getArray()
                        den = 2 * dot_w(dw, bb)
                        if abs(den) < 1e-300:
                            break
                        dlam_c = -(g + 2 * dot_w(dw, a)) / den
                        w.x.petsc_vec.axpy(1.0, va)
                        w.x.petsc_vec.axpy(dlam_c, vb)
                        lam += dlam_c
                    w.x.scatter_forward()
                total_its += its
                if ok:
                    problem.set_load(lam)
                    rec = record() if record is not None else {}
                    prev = (w.x.array - saved, lam - lam_n)
                    problem.commit(lam)
                    k += 1
                    out.append(StepRecord(lam, its, tuple(res_hist), rec))
                    if progress is not None:
                        progress(min(max(lam, 0.0), lam_end), k, its)
                    log.info("arc-length step %d: load factor %.6g in %d iterations", k, lam,
                             its)
                    lam_n = lam
                    lim = limit_point([r.load_factor for r in out])
                    if last:
                        return ContinuationResult(True, tuple(out), lam_n, "CONVERGED", "", None,
                                                  cuts, total_its, lim)
                    if stop_at_limit and lim is not None and len(out) >= 2 and \
                            out[-1].load_factor < out[-2].load_factor:
                        return ContinuationResult(True, tuple(out), lam_n,
                                                  "CONVERGED_LIMIT_POINT",
                                                  f"limit point at load factor {lim:.8g}", None,
                                                  cuts, total_its, lim)
                    dl = min(dl * float(np.clip(np.sqrt(desired_its / max(its, 1)), 0.5, 1.5)),
                             2.0 * dl0)
                else:
                    w.x.array[:] = saved
                    w.x.scatter_forward()
                    problem.set_load(lam_n)
                    cuts += 1
                    dl /= 2
                    if cuts > max_cuts:
                        break
        msg = (f"arc-length continuation stopped at load factor {lam_n:.6g} after {k} steps "
               f"({cuts} cuts); the last converged state is kept")
        _warn(problem, msg)
        return ContinuationResult(False, tuple(out), lam_n, "ARC_LENGTH_STOPPED", msg, None, cuts,
                                  total_its, limit_point([r.load_factor for r in out]))
    finally:
        for v in (va, vb, vq):
            v.destroy()
        ksp.destroy()
        problem.set_load(lam_n)
