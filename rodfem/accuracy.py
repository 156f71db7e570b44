"""Error estimates and accuracy on demand (issue 14), for the rods and the 3D solid.

**What is estimated.** The discretisation error of the results a run reports, each relative to
its own scale, mirroring the OUT keys (``error_estimate.tip.position``, ``.tip.rotation``,
``.reactions``, ``.frequencies_hz``, ``.critical_load_factors``, ``.limit_load_factor``):

==========================  ===================================================================
key                         relative to
==========================  ===================================================================
``tip.position``            |tip.displacement|; the largest displacement u_max of the run if the
                            tip moves less than STILL_TIP u_max (held, or a centroid that only
                            turns: a shaft in torsion), at least 1e-12 L
``tip.rotation``            the tip's rotation angle, at least |tip.displacement| / L
``reactions``               the stacked vector of every support's force / F_s and moment / M_s,
                            F_s = max(|F_i|, |M_i| / L), M_s = max(|M_i|, |F_i| L): one norm
``frequencies_hz``          the norm of the vector of frequencies (``each``: per mode)
``critical_load_factors``   the norm of the vector of factors (``each``: per factor)
==========================  ===================================================================

Rotations are compared as rotation vectors relative to the reported run's rotation
(log(R R_reported^T)), so two turns of a roll-up compare as well as a few degrees.

**Structures** (``rods:``): the same h/2 on every rod at once (each rod on twice its elements;
the factor of the lowest degree), the top-level ``reactions``, frequencies and critical load
factors as for one rod, and each rod's ``tip`` under ``error_estimate.rods.NAME`` (position and
rotation, scaled by the structure's length and largest displacement, so that a rod cut in two
and joined rigidly has the estimates of the uncut rod: tests/test_accuracy.py). Their
``accuracy`` loop (``rods[*].accuracy``) refines every rod by the same factor to the smallest
tol given (:func:`refine_rod`).

**Rods: h/2.** The same scene on twice the elements and the same degree; the error of the
reported result q_h is estimated by Richardson's extrapolation with the rate of the rod's
elements, r = 2p (nodal values, eigenvalues and reactions of degree-p elements with p Gauss
points converge as h^2p: measured 2.09, 4.18, 5.87 for p = 1, 2, 3 in benchmarks/rods.py)::

    e_h = |q_h - q_h/2| 2^r / (2^r - 1)

Measured on the 13 closed forms of tests/test_accuracy.py whose discrete answer is not exact
(cantilever, roll-up, propped cantilever, Euler column, elastica, cantilever frequencies, arc
cantilever; P1 to P3): true error / estimate 0.994 to 1.004. Why h/2 and not p+1 (both
measured, benchmarks/rods.py: p+1 gives 0.999-1.02 without a factor; h/2 gives 1.31-1.34,
1.07, 1.016 before the factor, which is exactly 2^r / (2^r - 1) for p = 1, 2, 3): the h/2 solve
uses the same compiled forms (a p+1 solve compiles a new set on a cold cache: 14-19 s per model
and degree), it works at the highest degree (4), and in the accuracy loop each level's
reference solve can be the next level. A rate below 2p (a kink the mesh does not resolve)
makes the factor too small: the estimate stays within 2x of the truth down to r = 1 for p = 2.

**Solid: Richardson, observed order** (:func:`richardson_estimate`, the meshes chosen by
:mod:`rodfem.solid.accuracy`): with q(h) = q* + C h^p through three meshes h0 > h1 > h2, the
order p from |d1| / |d2| = (h0^p - h1^p) / (h1^p - h2^p) (d1 = q0 - q1, d2 = q1 - q2),
clamped to [1, p_max] (a ratio outside gives the bound: a larger estimate below 1, never a
smaller one above p_max; order 1 is reported as pre-asymptotic in ``note``), and
e = |d2| / ((h1 / h2)^p - 1).

**Accuracy on demand** (:func:`refine_rod`; the solid's loop is in
:mod:`rodfem.solid.accuracy`): the estimate of each level is compared with ``tol``; the next
level's elements are predicted from the rate, n (e / (tol / 2))^(1/r), at least doubled (then the
reference solve of this level is the next level's solve).
"""

from __future__ import annotations

import dataclasses
import logging
import math
import time
from collections.abc import Callable, Sequence

import numpy as np

from crosssections import lean
from rodfem.numerics.rotations import log_so3
from rodfem.schema import out as O

__all__ = ["quantities", "pair_estimate", "richardson_estimate", "observed_order",
           "rod_factor", "run_rod", "refine_rod", "MAX_ROD_ELEMENTS", "MAX_LEVELS",
           "ESTIMABLE", "rod_blocks"]

log = logging.getLogger("rodfem")

#: a tip moving less than this fraction of the run's largest displacement is still: its position
#: error is relative to that largest displacement, not to its own (discretisation noise: the
#: solid shaft in torsion of E = 1, whose tip centroid moved 6e-11 while its surface moved 0.066)
STILL_TIP = 1e-3
#: the analyses whose results are estimated (dynamic runs have no estimate)
ESTIMABLE = ("static", "buckling", "modal")
#: the rod accuracy loop stops (not reached) beyond this many elements ...
MAX_ROD_ELEMENTS = 20000
#: ... or this many levels
MAX_LEVELS = 10


# -- the quantities of one run ---------------------------------------------------------------------
@lean.dataclass(frozen=True)
class Quantity:
    """One estimated key of a run: its value as a vector and the scale of its relative error.

    ``each``: the per-entry scales (frequencies, critical load factors), or None.
    """

    value: np.ndarray
    scale: float
    each: np.ndarray | None = None


def _norm(x) -> float:
    return float(np.linalg.norm(np.asarray(x, dtype=float)))


def quantities(out: dict, *, length: float, u_max: float,
               rotation_reference: np.ndarray | None = None,
               rod_references: dict | None = None) -> dict[str, Quantity]:
    """The estimated keys of an OUT dict (``tip.position``, ``tip.rotation``, ``reactions``,
    ``frequencies_hz``, ``critical_load_factors``, ``limit_load_factor``), those it has.

    Args:
        length: the rod's length (the scale between forces and moments, displacements and
            rotations).
        u_max: the largest displacement of the run (the position scale of a tip that moves less
            than :data:`STILL_TIP` of it).
        rotation_reference: the tip rotation the rotation vectors are taken relative to (default:
            this run's).
        rod_references: a structure's: {rod name: its tip rotation} to take each rod's tip
            rotation relative to (default: this run's).
    """
    q: dict[str, Quantity] = {}
    tip = out.get("tip")
    if tip is not None and u_max > 0:
        u = _norm(tip["displacement"])
        scale = max(u if u >= STILL_TIP * u_max else u_max, 1e-12 * length)
        q["tip.position"] = Quantity(np.asarray(tip["position"], dtype=float), scale)
        P = np.asarray(tip["rotation"], dtype=float)
        R0 = P if rotation_reference is None else np.asarray(rotation_reference, dtype=float)
        angle = _norm(log_so3(P))
        q["tip.rotation"] = Quantity(log_so3(P @ R0.T), max(angle, u / length))
    for name, rod in (out.get("rods") or {}).items():  # a structure: each rod's own end
        t = rod.get("tip")
        if t is None:
            continue
        # the structure's length and largest displacement scale every rod's tip alike
        qr = quantities({"tip": t}, length=length, u_max=u_max,
                        rotation_reference=(rod_references or {}).get(name))
        for k, v in qr.items():
            q[f"rods.{name}.{k}"] = v
    reactions = out.get("reactions") or []
    if reactions:
        F = np.array([r["force"] for r in reactions], dtype=float)
        M = np.array([r["moment"] for r in reactions], dtype=float)
        fmax, mmax = float(np.linalg.norm(F, axis=1).max()), float(np.linalg.norm(M, axis=1).max())
        fs, ms = max(fmax, mmax / length), max(mmax, fmax * length)
        if fs > 0:
            v = np.concatenate([F / fs, M / ms], axis=1).ravel()
            q["reactions"] = Quantity(v, _norm(v))
    freqs = out.get("frequencies_hz")
    if freqs:
        f = np.asarray(freqs, dtype=float)
        q["frequencies_hz"] = Quantity(f, _norm(f), np.abs(f))
    buck = out.get("buckling")
    if buck and buck.get("critical_load_factors"):
        c = np.asarray(buck["critical_load_factors"], dtype=float)
        q["critical_load_factors"] = Quantity(c, _norm(c), np.abs(c))
    lim = out.get("limit_load_factor")
    if lim is not None:
        q["limit_load_factor"] = Quantity(np.array([float(lim)]), abs(float(lim)))
    return q


def _common(a: Quantity, b: Quantity) -> tuple[np.ndarray, np.ndarray]:
    """The values of two runs on their common entries (modes found by both)."""
    n = min(a.value.size, b.value.size)
    return a.value[:n], b.value[:n]


def _rel(diff: np.ndarray, q: Quantity) -> float:
    return _norm(diff) / q.scale if q.scale > 0 else 0.0


# -- building the OUT value ------------------------------------------------------------------------
def _estimate_value(rel: dict[str, float], each: dict[str, tuple], *, method: str,
                    meshes: Sequence[O.EstimateMesh], seconds: float, note: str = "",
                    factor: float | None = None, order: dict | None = None) -> O.ErrorEstimate:
    tip = None
    if "tip.position" in rel:
        tip = O.TipEstimate(rel["tip.position"], rel["tip.rotation"])
    rods: dict[str, dict[str, float]] = {}
    for k, v in rel.items():
        if k.startswith("rods."):
            name, what = k[len("rods."):].rsplit(".tip.", 1)
            rods.setdefault(name, {})[what] = v
    eachv = None
    if each:
        eachv = O.EstimateEach(each.get("frequencies_hz"), each.get("critical_load_factors"))
    return O.ErrorEstimate(
        max=max(rel.values()) if rel else 0.0, method=method, tip=tip,
        reactions=rel.get("reactions"), frequencies_hz=rel.get("frequencies_hz"),
        critical_load_factors=rel.get("critical_load_factors"),
        limit_load_factor=rel.get("limit_load_factor"), rods=rods or None, each=eachv,
        order=order,
        factor=factor, meshes=tuple(meshes), time=float(seconds), note=note)


def rod_factor(degree: int) -> float:
    """Richardson's factor 2^r / (2^r - 1) of the h/2 comparison, r = 2 degree."""
    r = 2.0 * degree
    return 2.0**r / (2.0**r - 1.0)


def pair_estimate(qa: dict[str, Quantity], qb: dict[str, Quantity], *, factor: float,
                  method: str = "h/2", meshes: Sequence[O.EstimateMesh] = (),
                  seconds: float = 0.0, note: str = "") -> O.ErrorEstimate:
    """The estimate of run a from a more accurate run b: factor |q_a - q_b| / scale_a."""
    rel, each = {}, {}
    for k, a in qa.items():
        b = qb.get(k)
        if b is None:
            continue
        va, vb = _common(a, b)
        rel[k] = factor * _rel(va - vb, a)
        if a.each is not None:
            sc = np.where(a.each[:va.size] > 0, a.each[:va.size], 1.0)
            each[k] = tuple(float(x) for x in factor * np.abs(va - vb) / sc)
    return _estimate_value(rel, each, method=method, meshes=meshes, seconds=seconds, note=note,
                           factor=factor)


def observed_order(h: Sequence[float], d1: float, d2: float, *, p_min: float = 1.0,
                   p_max: float = 4.0) -> float:
    """The order p with |d1| / |d2| = (h0^p - h1^p) / (h1^p - h2^p) (h0 > h1 > h2), clamped to
    [p_min, p_max]: a ratio too small for p_min gives p_min, one too large gives p_max, and
    differences that do not decrease (or a zero d2) give p_min and p_max respectively."""
    h0, h1, h2 = (float(x) for x in h)
    if d2 <= 0:
        return p_max if d1 > 0 else p_min

    def g(p):
        return (h0**p - h1**p) / (h1**p - h2**p)

    ratio = d1 / d2
    if ratio <= g(p_min):
        return p_min
    if ratio >= g(p_max):
        return p_max
    lo, hi = p_min, p_max
    for _ in range(200):  # g increases with p: bisection
        mid = 0.5 * (lo + hi)
        if g(mid) < ratio:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-12:
            break
    return 0.5 * (lo + hi)


def richardson_estimate(qs: Sequence[dict[str, Quantity]], h: Sequence[float], *,
                        p_max: float, meshes: Sequence[O.EstimateMesh] = (),
                        seconds: float = 0.0, note: str = "") -> O.ErrorEstimate:
    """The estimate of the last of three runs (sizes h0 > h1 > h2) by Richardson's
    extrapolation with the order observed per key (:func:`observed_order`)."""
    q0, q1, q2 = qs
    rel, each, order, bounds = {}, {}, {}, []
    r = float(h[1]) / float(h[2])
    for k, c in q2.items():
        if k not in q0 or k not in q1:
            continue
        n = min(q0[k].value.size, q1[k].value.size, c.value.size)
        v0, v1, v2 = q0[k].value[:n], q1[k].value[:n], c.value[:n]
        d1, d2 = v0 - v1, v1 - v2
        p = observed_order(h, _norm(d1), _norm(d2), p_max=p_max)
        order[k] = round(p, 3)
        denom = r**p - 1.0
        rel[k] = _rel(d2, c) / denom
        if p <= 1.0 and rel[k] > 1e-10:  # round-off differences have no order to observe
            bounds.append(k)
        if c.each is not None:
            sc = np.where(c.each[:n] > 0, c.each[:n], 1.0)
            each[k] = tuple(float(x) for x in np.abs(d2) / denom / sc)
    if bounds and not note:
        note = (f"pre-asymptotic: the order of {', '.join(bounds)} is not observable on these "
                "meshes (the differences do not fall as a power of h): the estimate takes order "
                "1, a bound")
    return _estimate_value(rel, each, method="richardson", meshes=meshes, seconds=seconds,
                           note=note, order=order)


# -- the rods -------------------------------------------------------------------------------------
@lean.dataclass(frozen=True)
class RodRun:
    """One solve of a rod scene: OUT, the scales of its quantities, its cost."""

    out: dict
    length: float
    u_max: float
    dofs: int
    elements: int
    degree: int
    seconds: float

    def quantities(self, rotation_reference=None, rod_references=None) -> dict[str, Quantity]:
        return quantities(self.out, length=self.length, u_max=self.u_max,
                          rotation_reference=rotation_reference, rod_references=rod_references)

    def mesh(self) -> O.EstimateMesh:
        return O.EstimateMesh(dofs=self.dofs, time=self.seconds, elements=self.elements,
                              degree=self.degree)


def _tip_rotation(out: dict):
    tip = out.get("tip")
    return None if tip is None else np.asarray(tip["rotation"], dtype=float)


def _rod_rotations(out: dict) -> dict:
    """A structure's tip rotation of each rod (none for one rod)."""
    return {name: np.asarray(r["tip"]["rotation"], dtype=float)
            for name, r in (out.get("rods") or {}).items() if r.get("tip") is not None}


def _comparable(a: dict, b: dict) -> str:
    """Why runs a and b cannot be compared ('' if they can)."""
    if not (a.get("converged") and b.get("converged")):
        return "no estimate: the run (or its refined solve) did not converge"
    la, lb = a.get("load_factor"), b.get("load_factor")
    if la is not None and lb is not None and abs(float(la) - float(lb)) > 1e-9 * max(
            1.0, abs(float(la))):
        return (f"tip and reactions not estimated: the refined solve ended at load factor "
                f"{float(lb):.6g}, this run at {float(la):.6g}")
    return ""


def _drop_state(q: dict[str, Quantity]) -> dict[str, Quantity]:
    """The keys that do not depend on the load state (frequencies, critical factors)."""
    return {k: v for k, v in q.items() if k in ("frequencies_hz", "critical_load_factors",
                                                 "limit_load_factor")}


def compare_rod_runs(a: RodRun, b: RodRun, *, seconds: float | None = None) -> O.ErrorEstimate:
    """The h/2 estimate of run a from run b (twice the elements, same degree)."""
    why = _comparable(a.out, b.out)
    R0, Rr = _tip_rotation(a.out), _rod_rotations(a.out)
    qa, qb = a.quantities(R0, Rr), b.quantities(R0, Rr)
    if why.startswith("no estimate"):
        qa = qb = {}
    elif why:
        qa, qb = _drop_state(qa), _drop_state(qb)
    return pair_estimate(qa, qb, factor=rod_factor(a.degree), method="h/2",
                         meshes=(b.mesh(),), seconds=b.seconds if seconds is None else seconds,
                         note=why)


def rod_blocks(scene) -> tuple:
    """The scene's rod blocks: its one ``rod``, or every rod of a structure (``rods:``)."""
    return (scene.rod,) if scene.rod is not None else tuple(scene.rods)


def _accuracy_key(scene) -> str:
    if scene.rod is not None:
        return "rod.accuracy"
    i = next(i for i, r in enumerate(scene.rods) if r.accuracy is not None)
    return f"rods[{i}].accuracy"


def run_rod(scene, solve: Callable[..., RodRun]) -> dict:
    """A rod scene with its error estimate (or its accuracy loop): OUT.

    ``solve(scene, files=True)`` runs one discretisation (:class:`RodRun`); the estimate's
    solves run with ``files=False`` (no output files, no progress bar) and the section solved
    once.
    """
    kind = scene.analysis.kind
    estimable = kind in ESTIMABLE and getattr(scene.analysis, "continuation", "load") == "load"
    rods = rod_blocks(scene)  # a structure (rods:): every rod at once
    if any(r.accuracy is not None for r in rods):
        if not estimable:
            from rodfem.errors import SceneError
            raise SceneError(f"{_accuracy_key(scene)}: the {kind} analysis has no error "
                             "estimate (static with continuation: load, buckling and modal do)")
        return refine_rod(scene, solve)
    main = solve(scene, files=True)
    if not (estimable and all(r.error_estimate for r in rods)):
        return main.out
    ref = solve(_doubled(scene), files=False)
    est = compare_rod_runs(main, ref)
    _log_estimate(est)
    main.out["error_estimate"] = O.plain(est)
    return main.out


def _with_elements(scene, counts: Sequence[int]):
    """The scene with its rods on these numbers of elements (one per rod, in order)."""
    if scene.rod is not None:
        return dataclasses.replace(scene, rod=dataclasses.replace(scene.rod,
                                                                  elements=int(counts[0])))
    return dataclasses.replace(scene, rods=tuple(
        dataclasses.replace(r, elements=int(n)) for r, n in zip(scene.rods, counts,
                                                                 strict=True)))


def _doubled(scene):
    """The scene on twice the elements: its rod's, or every rod's of a structure (``rods:``)."""
    return _with_elements(scene, [2 * r.elements for r in rod_blocks(scene)])


def _log_estimate(est: O.ErrorEstimate) -> None:
    log.info("error estimate (%s): max %.3g%s", est.method, est.max,
             f" ({est.note})" if est.note else "")


def refine_rod(scene, solve: Callable[..., RodRun]) -> dict:
    """``rod.accuracy: tol``: elements refined (degree kept) until the h/2 estimate of every
    key is below tol (module docstring); OUT of the level reached, with ``accuracy``.

    A structure (``rods[*].accuracy``): the smallest tol given on its rods, every rod refined
    by the same factor (the rods' errors meet in the joints and in the structure's reactions
    and frequencies), the rate of the lowest degree; a level's ``elements`` are the structure's
    total.
    """
    rods = rod_blocks(scene)
    tol = min(float(r.accuracy) for r in rods if r.accuracy is not None)
    p = min(r.degree for r in rods)
    rate = 2.0 * p
    t0 = time.perf_counter()
    runs: dict[tuple[int, ...], RodRun] = {}

    def get(counts: tuple[int, ...]) -> RodRun:
        if counts not in runs:
            runs[counts] = solve(_with_elements(scene, counts), files=False)
        return runs[counts]

    n = tuple(r.elements for r in rods)
    levels: list[O.AccuracyLevel] = []
    reached, message, est = False, "", None
    previous = math.inf
    while True:
        a, b = get(n), get(tuple(2 * k for k in n))
        est = compare_rod_runs(a, b)
        levels.append(O.AccuracyLevel(dofs=a.dofs, time=a.seconds, estimate=est.max,
                                      elements=sum(n), degree=p))
        log.info("accuracy: %d elements (P%d, %d dofs): estimate %.3g (tol %.3g)", sum(n), p,
                 a.dofs, est.max, tol)
        if est.note.startswith("no estimate"):
            message = est.note
            break
        if est.max <= tol:
            reached = True
            break
        if len(levels) >= MAX_LEVELS or 2 * sum(n) > MAX_ROD_ELEMENTS:
            message = (f"tol {tol:g} not reached within {len(levels)} levels / "
                       f"{MAX_ROD_ELEMENTS} elements: the estimate is {est.max:.3g} at "
                       f"{sum(n)} elements")
            break
        if est.max > 0.5 * previous and len(levels) > 1:
            message = (f"tol {tol:g} not reached: the estimate stopped decreasing at "
                       f"{est.max:.3g} ({sum(n)} elements: round-off, or the rate is not 2p)")
            break
        previous = est.max
        factor = (est.max / (0.5 * tol)) ** (1.0 / rate)
        grown = [max(2 * k, math.ceil(k * factor)) for k in n]
        if sum(grown) > MAX_ROD_ELEMENTS:  # the largest level the limit allows
            grown = [max(1, k * MAX_ROD_ELEMENTS // sum(grown)) for k in grown]
        n = tuple(grown)
    final = runs[n]
    if any(getattr(scene.output, k) for k in ("png", "plot", "diagrams", "xdmf", "vtx")):
        final = solve(_with_elements(scene, n), files=True)  # the files need every step
    out = final.out
    if not reached and message:
        key = _accuracy_key(scene)
        log.warning("%s: %s", key, message)
        out.setdefault("warnings", []).append(f"{key}: {message}")
    out["error_estimate"] = O.plain(est)
    out["accuracy"] = O.plain(O.Accuracy(
        tol=tol, reached=reached, levels=tuple(levels),
        strategy=f"h: elements predicted from the rate h^{2 * p} (at least doubled), degree "
                 f"{p} kept" + ("" if scene.rod is not None else
                                "; every rod of the structure by the same factor"),
        time=time.perf_counter() - t0, message=message))
    return out
