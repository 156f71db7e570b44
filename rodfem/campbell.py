"""The Campbell diagram: rotating-frame modes across speeds, tracked by their shapes.

At each speed of ``rpm`` (increasing) the steady state in the frame is solved
(:mod:`rodfem.frame`; from the previous speed's steady state by steps in Omega^2, so the sweep
follows one branch of steady states), then the rotating modes about it
(:func:`rodfem.gyroscopic.rotating_modes`): ``modes + extra`` of them, so that a tracked mode
that has crossed others is still among those found.

**Tracking.** Sorting by frequency swaps modes where their curves cross (a lag mode falling
below a flap mode as the speed grows), so the modes are followed by shape instead: the modal
assurance criterion with the mass as the inner product (Allemang & Brown 1982, "A correlation
coefficient for modal vector analysis"; complex modes, x^H the conjugate transpose),

    MAC(x, y) = |x^H M y|^2 / ((x^H M x) (y^H M y)),

between every mode tracked at the previous speed and every mode found at this one, and the
assignment that maximises the sum of the MACs (the Hungarian method,
``scipy.optimize.linear_sum_assignment``) carries each tracked mode on. A tracked mode keeps the
label it got at the first speed from its shape (its kind, :func:`rodfem.modal._labels`, and its
rank among the modes of that kind: ``bending_about_d1 1``, ...). A MAC below
:data:`MAC_WARN` (a mode that changed shape between two speeds: refine the speeds) is logged and
kept in the result.
"""

from __future__ import annotations

import logging
import math

from mpi4py import MPI
from petsc4py import PETSc

import numpy as np

from crosssections import lean
from rodfem.gyroscopic import gyroscopic_forms, rotating_modes
from rodfem.solver import solve_static

__all__ = ["CampbellPointResult", "CampbellResult", "campbell_sweep", "mac_matrix", "MAC_WARN",
           "speed_step"]

log = logging.getLogger("rodfem")

#: a tracked mode whose MAC with its previous shape is below this is reported
MAC_WARN = 0.6


@lean.dataclass(frozen=True)
class CampbellPointResult:
    """One speed: the tracked modes' frequencies (Hz, rotating frame), in the order of the
    sweep's labels, their MAC with the previous speed, their kinds here, the steady tip."""

    rpm: float
    frequencies_hz: tuple[float, ...]
    mac: tuple[float, ...]
    kinds: tuple[str, ...]
    steady_tip: tuple[float, float, float]
    modes: tuple[dict, ...]
    unstable: tuple[float, ...] = ()


@lean.dataclass(frozen=True)
class CampbellResult:
    """A Campbell sweep: ``labels`` (one per tracked mode), ``points`` (one per speed reached),
    ``converged`` (every speed reached), ``message``, ``newton_iterations``."""

    labels: tuple[str, ...]
    points: tuple[CampbellPointResult, ...]
    converged: bool
    message: str = ""
    newton_iterations: int = 0
    steps: tuple = ()


class _Value:
    def __init__(self, v: float):
        self.value = v


class _SpeedPath:
    """The continuation protocol (:mod:`rodfem.numerics.continuation`) along a speed change:
    parameter p in [0, 1], Omega^2 = (1 - p) Omega_0^2 + p Omega_1^2 (the centrifugal loads are
    linear in p), the scene's loads held where they are."""

    def __init__(self, problem, spec0, spec1):
        self.problem = problem
        self.frame = problem.frame
        self.spec0, self.spec1 = spec0, spec1
        self.lam = _Value(0.0)
        self.lam_n = 0.0

    @property
    def state(self):
        return self.problem.state

    def set_load(self, p: float) -> None:
        self.lam.value = p
        w2 = (1.0 - p) * self.spec0.speed**2 + p * self.spec1.speed**2
        self.frame.set_spec(self.spec1.at_speed(math.sqrt(max(w2, 0.0))))

    def commit(self, p: float) -> None:
        self.problem.commit(float(self.problem.lam.value))
        self.lam_n = p

    def snapshot(self):
        return self.problem.snapshot()

    def restore(self, snap) -> None:
        self.problem.restore(snap)


def speed_step(problem, solver, spec0, spec1, *, steps: int = 1, max_cuts: int = 10):
    """From the steady state at ``spec0`` to the one at ``spec1`` (same axis and origin) by
    ``steps`` steps in Omega^2 with step cutting; returns the
    :class:`rodfem.numerics.continuation.ContinuationResult` (the frame left at ``spec1`` when
    it converged, at the last speed reached otherwise)."""
    path = _SpeedPath(problem, spec0, spec1)
    res = solve_static(path, solver, steps=steps, max_cuts=max_cuts)
    if not res.converged:
        path.set_load(res.load_factor)
    return res


def _vec(M: PETSc.Mat, arr: np.ndarray) -> PETSc.Vec:
    v = M.createVecRight()
    v.setArray(arr)
    return v


def mac_matrix(M: PETSc.Mat, A, B) -> np.ndarray:
    """MAC(a_i, b_j) (module docstring) for lists of complex vectors given as (real, imaginary)
    pairs of this rank's owned entries; the same matrix on every rank."""
    comm = M.getComm().tompi4py()

    def mult(x):
        out = []
        for part in x:
            v, y = _vec(M, part), M.createVecLeft()
            M.mult(v, y)
            out.append(y.getArray(readonly=True).copy())
            v.destroy()
            y.destroy()
        return out[0] + 1j * out[1]

    def conj(x):
        return x[0] - 1j * x[1]

    MB = [mult(b) for b in B]
    MA = [mult(a) for a in A]
    cross = np.array([[conj(a) @ mb for mb in MB] for a in A], dtype=complex).reshape(
        len(A), len(B))
    na = np.array([(conj(a) @ ma).real for a, ma in zip(A, MA)])
    nb = np.array([(conj(b) @ mb).real for b, mb in zip(B, MB)])
    cross = comm.allreduce(cross, op=MPI.SUM)
    na, nb = comm.allreduce(na, op=MPI.SUM), comm.allreduce(nb, op=MPI.SUM)
    return np.abs(cross) ** 2 / np.maximum(np.outer(na, nb), 1e-300)


def _labels_of(kinds) -> list[str]:
    seen: dict[str, int] = {}
    out = []
    for k in kinds:
        seen[k] = seen.get(k, 0) + 1
        out.append(f"{k} {seen[k]}")
    return out


def _tip(problem) -> tuple[float, float, float]:
    from rodfem.post import gather_nodes, tip_state
    return tuple(float(x) for x in tip_state(gather_nodes(problem.model))["position"])


def campbell_sweep(problem, solver, spec, rpms, *, modes: int = 6, extra: int = 4,
                   load_factor: float = 0.0, steps: int = 1, max_cuts: int = 10,
                   progress=None) -> CampbellResult:
    """The Campbell sweep of the module docstring.

    Args:
        problem: a :class:`rodfem.loads.RodProblem` with a frame (in its reference state).
        solver: its Newton solver.
        spec: the :class:`rodfem.frame.FrameSpec` whose axis and origin the speeds turn about.
        rpms: increasing speeds (revolutions per minute).
        modes, extra: tracked modes, and how many more to compute at each speed.
        load_factor: the scene's loads at every speed (the centrifugal ones at full speed).
        steps, max_cuts: load steps to each steady state, halvings of a failed step.
        progress: ``progress(fraction, k, iterations, note)``.
    """
    from scipy.optimize import linear_sum_assignment
    rpms = [float(r) for r in rpms]
    problem.set_load_scale(load_factor)
    forms = gyroscopic_forms(problem)
    points, labels, tracked = [], (), None
    its, recs = 0, []
    prev = None
    for k, rpm in enumerate(rpms):
        new = spec.at_rpm(rpm)
        if prev is None:
            problem.frame.set_spec(new)
            res = solve_static(problem, solver, steps=steps, max_cuts=max_cuts)
        else:
            res = speed_step(problem, solver, prev, new, steps=steps, max_cuts=max_cuts)
        its += int(res.newton_iterations)
        recs += [(rpm, s.load_factor, s.newton_iterations) for s in res.steps]
        if not res.converged:
            msg = f"the steady state at {rpm:g} rpm did not converge: {res.message}"
            log.warning(msg)
            return CampbellResult(labels, tuple(points), False, msg, its, tuple(recs))
        prev = new
        rm = rotating_modes(problem, solver, modes=modes + extra, keep_vectors=True)
        if len(rm.modes) < modes:
            msg = (f"at {rpm:g} rpm SLEPc found {len(rm.modes)} rotating modes, fewer than the "
                   f"{modes} tracked")
            return CampbellResult(labels, tuple(points), False, msg, its, tuple(recs))
        if tracked is None:
            pick = list(range(modes))
            labels = tuple(_labels_of([rm.modes[i]["kind"] for i in pick]))
            macs = [1.0] * modes
        else:
            M, _G = forms.assemble(solver.bcs)
            _G.destroy()
            mac = mac_matrix(M, tracked, list(rm.vectors))
            M.destroy()
            rows, cols = linear_sum_assignment(-mac)
            pick = [int(c) for _, c in sorted(zip(rows, cols))]
            macs = [float(mac[i, j]) for i, j in enumerate(pick)]
            for lab, v in zip(labels, macs):
                if v < MAC_WARN:
                    log.warning("Campbell: %s at %g rpm has MAC %.3f with its shape at the "
                                "previous speed (refine the speeds)", lab, rpm, v)
        tracked = [rm.vectors[i] for i in pick]
        points.append(CampbellPointResult(
            rpm, tuple(float(rm.frequencies_hz[i]) for i in pick), tuple(macs),
            tuple(rm.modes[i]["kind"] for i in pick), _tip(problem),
            tuple(rm.modes[i] for i in pick), rm.unstable))
        log.info("Campbell %g rpm: %s Hz", rpm,
                 ", ".join(f"{f:.5g}" for f in points[-1].frequencies_hz))
        if progress is not None:
            progress((k + 1) / len(rpms), k + 1, int(res.newton_iterations), "")
    return CampbellResult(labels, tuple(points), True, "", its, tuple(recs))
