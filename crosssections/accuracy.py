"""Error estimates and accuracy on demand for sections (issue 14, the sections part).

**What is estimated.** The discretisation error of the results the calculator reports, each
one relative number under the JSON's own key (``error_estimate.GJ``, ``.J``,
``.shear_center``, ...):

====================================  ==========================================================
key                                   relative to
====================================  ==========================================================
``GJ``, ``J``, ``area``, ``EA``,      its own value
``mass_per_length``
``EGamma``, ``warping_constant``      itself, at least 1e-4 (EI1 + EI2) L^2
                                      (:data:`WARPING_FLOOR`: a circle's warping is zero)
``shear_center``                      the section's characteristic length L (its larger
                                      bounding-box side: the shear centre may be at the origin)
``shear_stiffness``, ``EI``           the matrix's Frobenius norm
``stiffness_matrix``,                 the norm of D (K_h - K_h/2) D over that of D K_h D, D =
``classical_stiffness_matrix``,       diag(1, 1, 1, 1/L, 1/L, 1/L) (4x4: diag(1, 1/L, 1/L,
``mass_matrix``                       1/L)): force, force*length, force*length^2 weigh alike
``stresses`` (``--stress``)           the largest error of the extremes (sigma33 max/min, tau
                                      max, von Mises max; ply stresses and strains) relative to
                                      the largest extreme of its kind
====================================  ==========================================================

``max`` is the largest of them (what ``mesh.accuracy`` compares with its tolerance). On a
section whose regions are all polygons, the cells are straight-sided and their integrals of
polynomials are exact: ``area``, ``EA``, ``EI``, ``mass_per_length`` and ``mass_matrix`` are
exact on any mesh and reported as 0 exactly (but EA and EI of an anisotropic section, the
classical 4x4's entries, come from the warping solution and are estimated); with curved
boundaries (circles, ellipses, arcs of P2/P3 geometry) they are estimated like the rest. An
h/2 mesh that would not fit in memory gives ``max: null`` and the reason in ``note``.

**A mesh read from** ``mesh.file``: **p+1.** There is no finer mesh of its geometry, but the
geometry is the mesh itself (its cells are the section: no boundary to approximate), which is
what makes p+1 fail on generated curved sections (below) and work here: the same mesh at degree
p + 1 (up to P4), the difference taken as the estimate of degree p's error without a factor
(``method: "p+1"``, ``factor`` 1; the geometric keys are 0: the cells integrate exactly).
Measured on the 1 x 0.5 two-material rectangle of tests/test_sections_io.py read from a .msh
file (true errors against the generated section at a quarter of the size, P3): see
tests/test_section_accuracy.py.

**How: h/2.** The same section meshed at half the size (``mesh.size / 2``, same degree, same
corner grading); the error of the reported q_h is Richardson's extrapolation with the rate r of
the quantity::

    e_h = |q_h - q_h/2| rho^r / (rho^r - 1),    rho = sqrt(cells_h/2 / cells_h)

(rho: the measured size ratio of the two meshes, about 2; gmsh does not halve the cells of a
small curved section exactly; where gmsh meshes finer than asked, so that half the size does
not at least double the cells, the size is halved again, up to three more times), r =
min(2 p, 4) for the stiffnesses and centres (energy quantities of degree-p fields), r = p for
the stresses' extremes (gradients).

**Why h/2 and not p+1 on the same mesh** (both measured on the closed forms of
tests/test_section_accuracy.py, J at mesh sizes 0.2 and 0.1, P1-P3; ratio = true error /
estimate without the factor): p+1 does not see the error of the geometry, the P1/P2/P3 polygon
that stands for a curved boundary, which dominates J on curved sections: circle ratios 9e4 to
1.7e14 (the warping of a circle is zero: P2 and P3 agree to 1e-10 while J is 6e-6 off), ellipse
2.6-30; on the polygonal rectangle p+1 is good (1.00-1.12). h/2 gives circle 1.07-1.37 (p = 2,
3; 1.35-2.05 for p = 1), ellipse 1.06-1.34, rectangle 1.00-1.36, which the factor above brings
to 0.89-1.02 (16/15 for p >= 2, 4/3 for p = 1: the measured convergence rates are 2 for P1
and 4 for P2 and P3, the latter limited by the boundary's polygon and the corners). With the
factor, true error / estimate (tests/test_section_accuracy.py): J 0.89-1.02 (circle, ellipse,
rectangle, P1-P3, sizes 0.2, 0.1, 0.05); shear stiffness 0.75-0.99 (circle, Love's flexure);
an open channel against a P3 mesh of a quarter the size (re-entrant corners): shear centre
1.17-2.35 (P1 the highest: the corners slow it below its rate), GJ 0.78-1.06, shear stiffness
1.07-1.23; the anisotropic analysis's GJ (an isotropic rectangle given as orthotropic) 1.01;
the largest torsion stress 0.53-1.17 with rate p (0.12 on the coarsest P2 ellipse, where the
maximum moves between nodes: the estimate errs on the safe side).

**Cost**: the h/2 section is a new mesh and every analysis again at two to four times the
cells: 1.7-2.0x the main run's time (mesh and all analyses; the 2 x 1 rectangle and the circle
at their default sizes, the composite and cus_box examples: 484 -> 1866 cells, 0.86 s -> +1.72
s; cus_box 5098 -> 10602 cells, 3.31 s -> +5.76 s, on a shared two-core machine). A p+1 space
would have reused the mesh and geometry but, as above, misses the geometry's error.

**Accuracy on demand** (``mesh.accuracy: tol``, :func:`refine`): level 0 is the spec's mesh; the
estimate of each level is compared with ``tol``; the next level's size is predicted from the
rate, h (tol / 2 / e)^(1/r), rounded down to h 2^(-k/4) with k = 4 ... 12 (at most half the
size, at least an eighth of it; the ladder keeps the round-off of the estimate, which differs
with the number of ranks, from changing the mesh); a size of exactly half is the h/2 mesh of
this level, reused (each level then costs one new solve). A level whose estimate is not at
least :data:`MIN_DECREASE` times below the previous one's stops the loop (not converging). h, not
p: a higher degree on the same mesh keeps the geometry's error (above). The loop stops, not
reached, after :data:`MAX_LEVELS` levels or when the next mesh would not fit in memory
(:func:`crosssections.checks.check_mesh_size`). With resultants (``--stress``;
``Section.results(..., resultants=)``) the stresses' estimate is part of every level's
criterion, with its own rate p when it is the largest. Measured: the 2 x 1 rectangle from size
0.2, P2, tol 1e-6: 128 cells (estimate 2.7e-4), then 3814 cells at size 0.0354 (estimate
4.5e-7; true error of J from the Saint-Venant series 4.5e-7), 6 s.

**MPI**: every estimated quantity is an MPI-reduced result, and the accuracy loop's sizes lie
on the ladder above, so 1 and 2 ranks mesh the same levels; the estimates, relative differences
of two solves, agree to round-off of about 1e-13 in absolute terms (tests/test_sections_mpi.py).
"""

from __future__ import annotations

import dataclasses
import logging
import math
import time
from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np

from crosssections.checks import MeshSizeError

#: a crosssections.api.Section (not imported: api imports this module)
Section = Any

__all__ = ["estimate", "stress_estimate", "refine", "factor", "size_ratio", "rate",
           "MAX_LEVELS", "METHOD", "P_METHOD"]

log = logging.getLogger(__name__)

#: the accuracy loop stops (not reached) after this many levels
MAX_LEVELS = 6
#: the warping constant's estimate is relative to at least this fraction of (EI1 + EI2) L^2
#: (a circle's is zero; a solid rectangle's 6e-3, an I-beam's about 2e-2 of it)
WARPING_FLOOR = 1e-4
#: the loop stops (not reached) when a level's estimate is not at least this much smaller
#: than the previous one's (a result the refinement does not converge)
MIN_DECREASE = 2.0
#: the estimate's method (``error_estimate.method``)
METHOD = "h/2"
#: the estimate of a section read from ``mesh.file``: degree p + 1 on the same mesh
P_METHOD = "p+1"

#: keys estimated from the JSON: kind (scalar, point, matrix, K6, K4)
_KEYS = (("GJ", "scalar"), ("J", "scalar"), ("shear_center", "point"),
         ("shear_stiffness", "matrix"), ("stiffness_matrix", "K6"),
         ("classical_stiffness_matrix", "K4"), ("EGamma", "scalar"),
         ("warping_constant", "scalar"))
#: keys exact on straight-sided cells (0 exactly for polygons), estimated on curved sections
_GEOMETRIC = (("area", "scalar"), ("EA", "scalar"), ("EI", "matrix"),
              ("mass_per_length", "scalar"), ("mass_matrix", "K6"))


def rate(degree: int, *, stresses: bool = False) -> float:
    """The convergence rate assumed in the factor: min(2 p, 4); p for the stresses."""
    return float(degree) if stresses else float(min(2 * degree, 4))


def size_ratio(cells_coarse: int, cells_fine: int) -> float:
    """rho = sqrt(cells_fine / cells_coarse), clamped to [1.2, 4]."""
    return float(min(max(math.sqrt(max(cells_fine, 1) / max(cells_coarse, 1)), 1.2), 4.0))


def factor(rho: float, r: float) -> float:
    """Richardson's factor rho^r / (rho^r - 1)."""
    return rho**r / (rho**r - 1.0)


def _relative(kind: str, a: Any, b: Any, length: float, floor: float = 0.0) -> float:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if floor > 0:
        return float(np.linalg.norm(a - b)) / max(float(np.linalg.norm(a)), floor)
    if kind == "point":
        return float(np.linalg.norm(a - b)) / length
    if kind in ("K6", "K4"):
        n = a.shape[0]
        d = np.ones(n)
        d[n - 3:] = 1.0 / length
        a, b = a * np.outer(d, d), b * np.outer(d, d)
    scale = float(np.linalg.norm(a))
    return float(np.linalg.norm(a - b)) / scale if scale > 0 else 0.0


def estimate(coarse: Mapping[str, Any], fine: Mapping[str, Any], *, degree: int,
             length: float, exact_geometry: bool, anisotropic: bool = False,
             seconds: float = 0.0, method: str = METHOD) -> dict[str, Any]:
    """The ``error_estimate`` object of a result (``coarse``, the calculator's JSON) from the
    same section meshed at half the size (``fine``; ``method`` "p+1": at degree p + 1 on the
    same mesh, the difference taken as it is, :data:`P_METHOD`): one relative number per key
    both have (module docstring), ``max``, ``method``, the factor, the other mesh, the time.

    ``exact_geometry``: straight-sided cells (every region a polygon): the geometric keys are
    0 exactly, but for an ``anisotropic`` section EA and EI, which come from the warping
    solution (the classical 4x4), are estimated."""
    exact = {k for k, _ in _GEOMETRIC} if exact_geometry else set()
    if anisotropic:
        exact -= {"EA", "EI"}
    hierarchical = method == P_METHOD
    rho = None if hierarchical else size_ratio(coarse["mesh"]["cells"], fine["mesh"]["cells"])
    f = 1.0 if rho is None else factor(rho, rate(degree))
    out: dict[str, Any] = {}
    for k, kind in _KEYS + _GEOMETRIC:
        if coarse.get(k) is None or fine.get(k) is None:
            continue
        if k in exact:
            out[k] = 0.0
        elif k in ("EGamma", "warping_constant"):
            ei = (coarse.get("EI1") or 0.0) + (coarse.get("EI2") or 0.0)
            floor = WARPING_FLOOR * ei * length**2
            a, b = coarse["EGamma"], fine["EGamma"]  # Gamma = EGamma / E: the same estimate
            out[k] = f * _relative("scalar", a, b, length, floor) if floor > 0 else \
                f * _relative("scalar", a, b, length)
        else:
            out[k] = f * _relative(kind, coarse[k], fine[k], length)
    m = fine["mesh"]
    return {"max": max(out.values(), default=0.0), "method": method, **out,
            "factor": f, "rate": None if hierarchical else rate(degree), "size_ratio": rho,
            "mesh": {k: m[k] for k in ("cells", "dofs", "degree", "size")},
            "time": float(seconds), "note": ""}


def _stress_vectors(s: Mapping[str, Any]) -> tuple[np.ndarray, np.ndarray]:
    """(values, their scales) of the extremes of a stresses object."""
    if "extremes" in s:
        ex = s["extremes"]
        keys = sorted(ex)
        v = np.array([float(ex[k][0]) for k in keys])
        scale = np.zeros(len(keys))
        for kind in ("stress", "strain"):
            sel = np.array([k.startswith(kind) for k in keys])
            if sel.any():
                scale[sel] = np.abs(v[sel]).max()
        return v, scale
    keys = ("sigma33_max", "sigma33_min", "tau_max", "von_mises_max")
    v = np.array([float(s[k]) for k in keys])
    return v, np.full(len(keys), np.abs(v).max())


def stress_estimate(coarse: Mapping[str, Any], fine: Mapping[str, Any], *, degree: int,
                    rho: float | None) -> float:
    """The relative error estimate of the stresses' extremes (module docstring; ``rho`` None:
    ``fine`` is the p+1 solution on the same mesh, no factor)."""
    a, sa = _stress_vectors(coarse)
    b, _ = _stress_vectors(fine)
    if a.shape != b.shape or not np.all(np.isfinite(a)) or not np.all(np.isfinite(b)):
        return math.inf
    sa = np.where(sa > 0, sa, 1.0)
    f = 1.0 if rho is None else factor(rho, rate(degree, stresses=True))
    return float(f * np.max(np.abs(a - b) / sa))


def refine(section: Section, analyses: Iterable[str] | None, tol: float,
           resultants: Mapping[str, float] | None = None) -> dict[str, Any]:
    """The accuracy loop (module docstring) for ``section``, which ends up holding the level
    reported (its mesh, discretisation, solutions and the h/2 section of its estimate); returns
    the ``accuracy`` object (tol, reached, levels, strategy, time, message) and leaves the
    estimate of the reported level in ``section``. ``resultants`` (``--stress``): the
    stresses' estimate under them is part of each level's criterion too."""
    from crosssections.checks import check_mesh_size

    t0 = time.perf_counter()
    levels: list[dict[str, Any]] = []
    cur = section
    message = ""
    reached = False
    while True:
        cur.results(analyses, estimate=False)
        est = cur.estimate(analyses)
        info = cur.mesh_info()
        e = est["max"]
        r = float(est.get("rate") or rate(cur.discretisation.degree))
        if resultants and e is not None:
            se = cur.stress_estimate(resultants)
            if se is not None and se > e:  # the stresses govern: their rate is p
                e, r = se, rate(cur.discretisation.degree, stresses=True)
        if e is None:  # the h/2 mesh does not fit
            message = f"not reached: {est['note']}"
            levels.append({"cells": info.cells, "dofs": info.dofs, "degree": info.degree,
                           "size": cur.mesh_size, "estimate": None, "time": 0.0})
            break
        levels.append({"cells": info.cells, "dofs": info.dofs, "degree": info.degree,
                       "size": cur.mesh_size, "estimate": e,
                       "time": sum(v for k, v in cur.timings.items() if k != "error_estimate"
                                   and not k.startswith("anisotropic_"))})
        if cur.comm.rank == 0:
            log.info("accuracy level %d: size %.4g, %d cells, estimate %.3g (tol %.3g)",
                     len(levels) - 1, cur.mesh_size, info.cells, e, tol)
        if e <= tol:
            reached = True
            break
        if len(levels) >= MAX_LEVELS:
            message = (f"not reached after {MAX_LEVELS} levels (the last estimate is {e:.3g}): "
                       "give a smaller mesh.size to start from, or a larger mesh.accuracy")
            break
        if len(levels) >= 2 and e > levels[-2]["estimate"] / MIN_DECREASE:
            message = (f"not reached: the estimate went from {levels[-2]['estimate']:.3g} to "
                       f"{e:.3g}, not converging (a result the mesh does not resolve: see "
                       "error_estimate for which)")
            break
        h = cur.mesh_size
        predicted = h * (0.5 * tol / e) ** (1.0 / r) if e > 0 else 0.5 * h
        # on the ladder h 2^(-k/4), k = 4 ... 12: round-off in the estimate (which differs with
        # the number of ranks) does not change the mesh
        k = 4 if predicted <= 0 else math.ceil(4 * math.log2(h / predicted) - 1e-6)
        nxt_size = h * 2.0 ** (-min(max(k, 4), 12) / 4)
        try:
            check_mesh_size(cur.spec, 0.5 * nxt_size, anisotropic=cur.anisotropic,
                            force=cur.force, ranks=cur.comm.size,
                            measured=(cur.smesh.num_cells_global(), cur.mesh_size))
        except MeshSizeError as err:
            message = f"not reached: the next level would not fit in memory ({err})"
            break
        if nxt_size == 0.5 * h:
            nxt = cur.detach_finer()
        else:
            nxt = cur.with_size(nxt_size)
        if cur is not section:
            cur.destroy()
        cur = nxt
    if cur is not section:
        section.adopt(cur)
    strategy = (f"h: mesh.size from the estimate's rate (min(2 degree, 4)), at most halved per "
                f"level, degree {levels[-1]['degree']} kept")
    return {"tol": float(tol), "reached": reached, "levels": levels, "strategy": strategy,
            "time": time.perf_counter() - t0, "message": message}


def with_mesh_size(spec, size: float):
    """The spec with another ``mesh.size``."""
    return dataclasses.replace(spec, mesh=dataclasses.replace(spec.mesh, size=float(size)))
