"""Size before cost: what a scene will need, estimated before anything is meshed or solved.

A scene with a million rod elements, a billion load steps or a 3D mesh finer than the machine's
memory used to hang or crash after minutes. :func:`estimate` gives cells, degrees of freedom,
memory, steps and an order of magnitude of the run time from the parsed scene alone;
:func:`check` refuses (exit 2) a scene whose memory estimate exceeds what this machine holds or
whose time estimate exceeds :data:`TIME_LIMIT`, naming the key to change, unless ``--force``.
``rodfem run -v`` logs the estimate of every run.

The constants are measured on this project's benchmarks (2-core machine, 2026-12):
rod Newton iterations cost about 1.5 us per degree of freedom (``benchmarks/rods.py``, 294 to
73,734 dofs) and a rod needs well under 2 kB per degree of freedom; a 3D P2 solve with MUMPS
took 24 GB at 1.4 M dofs and about 1 GB at 100 k (``benchmarks/solid.py``), growing as dofs^1.3;
CG + GAMG took 3 GB at 1.4 M dofs.
"""

from __future__ import annotations

import math
import os

import numpy as np

from crosssections import lean
from rodfem.errors import SceneError

__all__ = ["Estimate", "estimate", "check", "machine_memory", "TIME_LIMIT"]

#: seconds: a run estimated longer than this is refused without --force
TIME_LIMIT = 6 * 3600.0
_ROD_SECONDS_PER_DOF_ITERATION = 1.5e-6
_ROD_BYTES_PER_DOF = 2.0e3
_NEWTON_PER_STEP = 5
_BASE_BYTES = 4e8  # the Python process with dolfinx, PETSc and the form cache loaded


@lean.dataclass(frozen=True)
class Estimate:
    """What a scene will take (orders of magnitude)."""

    model: str
    cells: int
    dofs: int
    steps: int
    memory_bytes: float
    seconds: float
    #: the scene key that sets the size, for messages
    size_key: str
    steps_key: str

    def describe(self) -> str:
        return (f"{self.model}: about {self.cells:,} cells, {self.dofs:,} dofs, {self.steps:,} "
                f"steps, {self.memory_bytes / 2**30:.2g} GiB, {_duration(self.seconds)}")


def _duration(s: float) -> str:
    if s < 120:
        return f"{s:.2g} s"
    if s < 7200:
        return f"{s / 60:.2g} min"
    if s < 3 * 86400:
        return f"{s / 3600:.2g} h"
    return f"{s / 86400:.3g} days"


def machine_memory() -> float:
    """Physical memory of this machine in bytes (the per-process share under MPI is the
    caller's concern)."""
    try:
        return float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):  # pragma: no cover - non-POSIX
        return 8.0 * 2**30


def _rod_dofs(scene) -> int:
    return sum(_one_rod_dofs(scene, rod) for rod in (scene.rods or (scene.rod,)))


def _one_rod_dofs(scene, rod) -> int:
    n, p = rod.elements, rod.degree
    nodes = n * p + 1
    dofs = 6 * nodes
    if (getattr(rod, "model", None) or scene.model) == "kirchhoff":
        dofs += 4 * p * n  # contact force (3) and axial strain (1), DG P_{p-1}
    elif rod.formulation != "displacement":
        dofs += 3 * p * n  # the mixed Cosserat rod's force field
    return dofs


def _steps(scene) -> tuple[int, str]:
    a = scene.analysis
    kind = getattr(a, "kind", "static")
    if kind == "static":
        if getattr(a, "continuation", "load") == "arclength":
            return (a.max_steps or 50 * a.steps), "analysis.max_steps"
        if getattr(a, "load_factors", None):
            return len(a.load_factors), "analysis.load_factors"
        return a.steps, "analysis.steps"
    steps = getattr(a, "steps", 1)
    if kind == "dynamic" and getattr(a, "dt", None):
        return int(math.ceil(float(a.t_end) / float(a.dt))), "analysis.dt"
    return int(steps or 1), "analysis.steps"


def _solid(scene) -> tuple[int, int, float]:
    """(cells, dofs, bytes) of the 3D solid, from the section's bounding box and the sizes."""
    rod = scene.rod
    length = _length(rod)
    extent, area = _section_extent(scene)
    sol = scene.solid
    size = sol.size or max(area / max(4 * extent, 1e-300), extent / 20.0)
    axial = sol.axial_size or max(2 * size, extent / 4.0)
    tri = area / (size * size * math.sqrt(3) / 4)
    layers = length / axial + 4 * extent / size
    cells = int(3 * tri * layers)
    nodes = cells * (1.4 if sol.order == 2 else 0.2)
    dofs = int(3 * nodes)
    from rodfem.solid.runs import ITERATIVE_FROM
    if sol.solver == "iterative" or (sol.solver == "auto" and dofs >= ITERATIVE_FROM):
        mem = 2.2e3 * dofs
    else:
        mem = 24e9 * (dofs / 1.4e6) ** 1.3
    return cells, dofs, mem + _BASE_BYTES


def _length(rod) -> float:
    from rodfem.build import build_triad
    try:
        return float(build_triad(rod).curve.length)
    except SceneError:
        return 1.0


def _section_extent(scene) -> tuple[float, float]:
    """(largest extent, area) of the section's regions (an inline or file spec; 1, 1 when the
    section has no geometry)."""
    from crosssections.geometry import polygon_area
    from crosssections.schema.core import to_data
    sec = scene.section
    spec = getattr(sec, "spec", None)
    try:
        import crosssections
        if spec is not None:
            parsed = crosssections.parse_spec(spec if isinstance(spec, dict) else to_data(spec))
        elif getattr(sec, "file", None):
            parsed = crosssections.parse_spec(sec.file)
        else:
            return 1.0, 1.0
    except Exception:  # the section's own errors are reported by its builder
        return 1.0, 1.0
    boxes, area = [], 0.0
    for r in parsed.regions:
        shape = r.shape
        boxes.append(shape.bbox())
        a = abs(polygon_area(shape.outline()))
        for h in getattr(shape, "holes", ()) or ():
            a -= abs(polygon_area(h))
        area += max(a, 0.0)
    if not boxes:
        return 1.0, 1.0
    b = np.asarray(boxes, dtype=float)
    extent = max(b[:, 2].max() - b[:, 0].min(), b[:, 3].max() - b[:, 1].min())
    return max(float(extent), 1e-300), max(float(area), 1e-300)


def estimate(scene) -> Estimate:
    """The size and cost of a parsed scene."""
    steps, steps_key = _steps(scene)
    if scene.model == "solid" and scene.rod is not None:
        try:
            cells, dofs, mem = _solid(scene)
        except (TypeError, ValueError, KeyError, AttributeError):
            cells, dofs, mem = 0, 0, _BASE_BYTES
        seconds = 2e-6 * dofs ** 1.2 * max(steps, 1) * _NEWTON_PER_STEP / 5
        return Estimate("solid", cells, dofs, steps, mem, seconds, "solid.size", steps_key)
    dofs = _rod_dofs(scene)
    mem = _BASE_BYTES + _ROD_BYTES_PER_DOF * dofs
    its = steps * (_NEWTON_PER_STEP if getattr(scene.analysis, "kind", "") != "modal" else 1)
    seconds = _ROD_SECONDS_PER_DOF_ITERATION * dofs * its
    if scene.rods:
        cells, size_key = sum(r.elements for r in scene.rods), "rods[*].elements"
    else:
        cells, size_key = scene.rod.elements, "rod.elements"
    return Estimate(scene.model, cells, dofs, steps, mem, seconds, size_key, steps_key)


def check(scene, *, force: bool = False, comm=None) -> Estimate:
    """Refuse a scene above this machine's memory or :data:`TIME_LIMIT` (unless ``force``);
    returns the estimate."""
    est = estimate(scene)
    if force:
        return est
    ranks = 1 if comm is None else comm.size
    avail = machine_memory()
    if est.memory_bytes / max(ranks, 1) * ranks > 0.8 * avail:
        remedy = "make solid.size larger" if est.model == "solid" else "reduce " + est.size_key
        raise SceneError(f"{est.size_key}: this scene needs about {est.memory_bytes / 2**30:.3g} "
                         f"GiB ({est.describe()}), more than this machine's "
                         f"{avail / 2**30:.3g} GiB; {remedy}, or run with "
                         "--force")
    if est.seconds > TIME_LIMIT:
        key = est.steps_key if est.steps > 1000 else est.size_key
        raise SceneError(f"{key}: this scene would take about {_duration(est.seconds)} "
                         f"({est.describe()}); reduce {key}, or run with --force")
    return est
