"""Where a time integrator plugs in: the :class:`Stepper` contract, and :func:`march`, the
step-cutting loop shared by load stepping and time stepping.

A *stepper* advances a state along a scalar parameter t -- time for an integrator, the load
factor for load control (:class:`rodfem.numerics.continuation.LoadStepper`) -- one attempted
step at a time, and keeps the last *committed* (accepted) state to fall back on:

=================  ==============================================================================
member             contract
=================  ==============================================================================
``t``              the parameter of the committed state (read only for the driver)
``state``          the unknown the nonlinear solver updates in place (a dolfinx Function)
``step(dt)``       attempt t -> t + dt from the committed state; returns the attempt's
                   :class:`rodfem.numerics.newton.NewtonReport`; does not commit. It may be called
                   again after :meth:`rollback` with a smaller dt.
``commit()``       accept the last attempt: it becomes the committed state (history variables
                   -- velocities, accelerations, stored rotations -- are updated here, never in
                   ``step``); ``t`` moves to t + dt
``rollback()``     discard the last attempt: state and every history variable back to the
                   committed state (``step`` must leave the committed data untouched)
=================  ==============================================================================

An integrator (generalized-alpha, energy-momentum, ...) for a rod model implements these four
members over its own state (displacement, velocity, acceleration, stored rotations) and its own
:class:`rodfem.numerics.newton.NewtonSolver`; :func:`march` then gives it step cutting and
growth, per-step records and one result, with the same rules as the static load stepping.

:func:`march` rules (:class:`StepPolicy`), with ``nominal`` the increment asked for in the
current segment (the span to the next target by default):

- targets are reached exactly (a step is shortened to land on the next one);
- a failed step is rolled back and halved. ``max_cuts`` is the number of *consecutive* halvings
  allowed: the (max_cuts + 1)-th failure in a row ends the march (not converged; the committed
  state is kept). Starting from a nominal step, the smallest step tried is nominal / 2^max_cuts.
  ``max_total_cuts`` bounds the failures of the whole march (None: no bound);
- after a converged step shorter than nominal that took at most ``recover_its`` iterations the
  step doubles back (never beyond nominal); with ``grow`` a step of at most ``grow_its``
  iterations grows 1.5x, up to ``max_growth`` x nominal;
- on reaching a target, the next segment starts with its nominal step (or the current one if
  larger), unless the last step took ``slow_its`` iterations or more: then the current step is
  kept.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Sequence
from dataclasses import field
from typing import Any, Protocol, runtime_checkable

from crosssections.lean import dataclass
from rodfem.numerics.newton import NewtonReport

__all__ = ["Stepper", "StepPolicy", "StepOutcome", "MarchResult", "march"]

log = logging.getLogger(__name__)


@runtime_checkable
class Stepper(Protocol):
    """The contract of the module docstring (a structural type: no base class needed)."""

    @property
    def t(self) -> float: ...

    @property
    def state(self) -> Any: ...

    def step(self, dt: float) -> NewtonReport: ...

    def commit(self) -> None: ...

    def rollback(self) -> None: ...


@dataclass(frozen=True)
class StepPolicy:
    """Step-size rules of :func:`march` (module docstring)."""

    max_cuts: int = 10
    max_total_cuts: int | None = None
    grow: bool = False
    grow_its: int = 4
    grow_factor: float = 1.5
    max_growth: float = 4.0
    recover_its: int = 6
    slow_its: int = 8

    def __post_init__(self):
        if self.max_cuts < 0:
            raise ValueError(f"max_cuts must be >= 0, got {self.max_cuts}")


@dataclass(frozen=True)
class StepOutcome:
    """One converged step: the parameter reached, the attempt's report (iterations summed over
    staggered re-solves) and what ``record`` returned before the commit."""

    t: float
    report: NewtonReport
    data: dict = field(default_factory=dict)


@dataclass(frozen=True)
class MarchResult:
    """Outcome of :func:`march`.

    Attributes:
        converged: the last target was reached.
        t: the committed parameter at the end (the last converged step's, or the start's).
        steps: the converged steps in order.
        failure: the failed attempt that ended the march (None when converged).
        cuts: failed attempts over the whole march.
        iterations: Newton iterations of every attempt, failed ones included.
        reason: ``CONVERGED``, ``MAX_CUTS`` (consecutive failures), ``MAX_TOTAL_CUTS``.
    """

    converged: bool
    t: float
    steps: tuple[StepOutcome, ...]
    failure: NewtonReport | None
    cuts: int
    iterations: int
    reason: str


def march(stepper: Stepper, targets: Sequence[float], *, increment: float | None = None,
          policy: StepPolicy = StepPolicy(),
          record: Callable[[], dict] | None = None,
          on_step: Callable[[StepOutcome, int], None] | None = None,
          on_cut: Callable[[float, NewtonReport], None] | None = None,
          on_attempt: Callable[[float, NewtonReport], None] | None = None) -> MarchResult:
    """Advance ``stepper`` through ``targets`` (monotone, away from ``stepper.t``).

    Args:
        increment: the nominal step (default: each segment's span).
        policy: the step-size rules.
        record: called after each converged step, before the commit (so that it sees the
            state in the parametrisation that converged); its dict goes into the step.
        on_step: called with each converged step and its number (1, 2, ...) after the commit.
        on_cut: called with the committed t and the failed report after each failed attempt.
        on_attempt: called with the attempted t and its report after every attempt.
    """
    targets = [float(x) for x in targets]
    t_start = float(stepper.t)
    if not targets:
        raise ValueError("march needs at least one target")
    direction = 1.0 if targets[-1] >= t_start else -1.0
    prev = t_start
    for x in targets:
        if direction * (x - prev) <= 0:
            raise ValueError(f"targets must move monotonically away from {t_start}: {targets}")
        prev = x
    span = abs(targets[-1] - t_start)
    tol = 1e-12 * span

    def nominal_of(k, t_from):
        return float(increment) if increment else abs(targets[k] - t_from)

    k = 0
    nominal = nominal_of(0, t_start)
    dt = nominal
    steps: list[StepOutcome] = []
    cuts = consecutive = total_its = 0
    while True:
        t = float(stepper.t)
        remaining = direction * (targets[k] - t)
        if remaining <= tol:
            k += 1
            if k == len(targets):
                return MarchResult(True, t, tuple(steps), None, cuts, total_its, "CONVERGED")
            nxt = nominal_of(k, t)
            last_its = steps[-1].report.iterations if steps else 0
            if last_its < policy.slow_its:
                dt = max(dt, nxt)
            nominal = nxt
            continue
        h = min(dt, remaining)
        rep = stepper.step(direction * h)
        total_its += rep.iterations
        if on_attempt is not None:
            on_attempt(t + direction * h, rep)
        if rep.converged:
            data = record() if record is not None else {}
            stepper.commit()
            consecutive = 0
            out = StepOutcome(float(stepper.t), rep, data)
            steps.append(out)
            if on_step is not None:
                on_step(out, len(steps))
            its = rep.iterations
            if policy.grow and its <= policy.grow_its:
                dt = min(dt * policy.grow_factor, policy.max_growth * nominal)
            elif dt < nominal and its <= policy.recover_its:
                dt = min(2 * dt, nominal)
            continue
        stepper.rollback()
        cuts += 1
        consecutive += 1
        if on_cut is not None:
            on_cut(float(stepper.t), rep)
        if consecutive > policy.max_cuts:
            return MarchResult(False, float(stepper.t), tuple(steps), rep, cuts, total_its,
                               "MAX_CUTS")
        if policy.max_total_cuts is not None and cuts > policy.max_total_cuts:
            return MarchResult(False, float(stepper.t), tuple(steps), rep, cuts, total_its,
                               "MAX_TOTAL_CUTS")
        dt = h / 2
        log.info("t = %.6g: %s; halving the step to %.3g", stepper.t, rep.reason, dt)
