"""Checks before the work, relative to the section's own size: magnitudes double precision can
hold, and a mesh this machine can hold.

* :func:`check_magnitudes`: every modulus and density times the section's size to the fourth
  power (the largest products the analyses form: E L^4 is a bending stiffness; its square
  appears in the principal axes) must lie within [1e-150, 1e150], so that nothing overflows or
  underflows. ``E: 1e308`` is refused with that cause, naming the key, instead of surfacing as
  a singular operator or "disconnected parts" after the solve.
* :func:`estimate_cells` and :func:`check_mesh_size`: the number of cells a generated mesh
  will have (area over the area of an equilateral triangle of side ``mesh.size``; within a few
  per cent of gmsh's counts on rectangles, 2/(0.433 h^2) = 184,800 against 185,018 cells at
  h = 0.005) and the memory that takes, measured on this machine kind (2026-12, P2: about
  4.2 kB per cell, P1 1.4 kB, with gmsh, the LU factorisation and the fields; a
  185,000-cell P2 rectangle took 0.93 GB and 20 s). A mesh estimated above 80 % of this
  machine's memory is refused before meshing, naming ``mesh.size``, unless ``force``.
"""

from __future__ import annotations

import logging
import math
from typing import Any

import numpy as np

from crosssections.errors import SpecError

log = logging.getLogger(__name__)

__all__ = ["MAGNITUDE", "check_magnitudes", "estimate_cells", "check_mesh_size",
           "MeshSizeError", "machine_memory"]

#: E L^4 (and rho L^4) must lie within [1 / MAGNITUDE, MAGNITUDE]
MAGNITUDE = 1e150
_BASE_BYTES = 3.0e8
#: bytes per cell (scalar analyses) by element degree, measured (module docstring)
_BYTES_PER_CELL = {1: 1.5e3, 2: 4.5e3, 3: 9.5e3}
#: the anisotropic analysis has three unknowns per node and a Cholesky factorisation
_ANISOTROPIC_FACTOR = 3.0


class MeshSizeError(SpecError):
    """The mesh asked for would not fit in this machine's memory (``--force`` runs it)."""


def machine_memory() -> float:
    """Physical memory of this machine in bytes."""
    try:
        import os
        return float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):  # pragma: no cover - non-POSIX
        return 8.0 * 2**30


def _constants(m: Any) -> list[tuple[str, float]]:
    """(key, value) of a material's moduli and density."""
    out = []
    for k, v in m.to_dict().items():
        if k in ("type",) or k.startswith("nu"):
            continue
        if k == "C":
            out.append(("anisotropic", float(np.abs(np.asarray(v, dtype=float)).max())))
        elif isinstance(v, int | float):
            out.append((k, float(v)))
    return out


def check_magnitudes(materials: Any, length: float) -> None:
    """Refuse moduli and densities whose products with the section's size ``length`` to the
    fourth power leave [1e-150, 1e150] (see the module docstring)."""
    L4 = float(length) ** 4
    for name, m in materials.items():
        for k, v in _constants(m):
            if v == 0.0:
                continue
            p = v * L4
            if not (1.0 / MAGNITUDE <= p <= MAGNITUDE) or not math.isfinite(p):
                big = not (p < MAGNITUDE) or not math.isfinite(p)
                raise SpecError(
                    f"materials.{name}.{k} = {v:.6g} is too {'large' if big else 'small'} for "
                    f"double precision with this section's size {length:.6g}: the stiffnesses "
                    f"({k} L^4 = {p:.3g}) would {'overflow' if big else 'underflow'}; give the "
                    "numbers in other units (e.g. MPa and mm instead of Pa and m)")


def _area(shape: Any) -> float:
    """A shape's area (exact for polygons and ellipses; the bounding box otherwise)."""
    from crosssections.geometry import Ellipse, Polygon, polygon_area

    if isinstance(shape, Polygon):
        return abs(polygon_area(shape.points)) - sum(abs(polygon_area(h)) for h in shape.holes)
    if isinstance(shape, Ellipse):
        a = math.pi * shape.a * shape.b
        return a - (math.pi * shape.inner[0] * shape.inner[1] if shape.inner else 0.0)
    area = getattr(shape, "area_estimate", None)
    if area is not None:
        return float(area())
    b = shape.bbox()
    return abs((b[2] - b[0]) * (b[3] - b[1]))


def estimate_cells(spec: Any, size: float) -> int:
    """Cells of the generated mesh of ``spec`` at mesh size ``size`` (module docstring):
    the regions' area over that of an equilateral triangle of side ``size``, plus the graded
    refinement at re-entrant corners."""
    area = sum(_area(r.shape) for r in spec.regions)
    cells = area / (math.sqrt(3.0) / 4.0 * size * size)
    r = spec.mesh.corner_refinement
    if r < 1.0:
        corners = sum(len(reg.shape.reentrant_corners()) for reg in spec.regions)
        # each corner: a disc of radius 4 size graded down to r size (order of magnitude)
        cells += corners * 60.0 * (1.0 + math.log(1.0 / r)) / r
    return int(cells)


def check_mesh_size(spec: Any, size: float, *, anisotropic: bool = False,
                    force: bool = False, ranks: int = 1,
                    measured: tuple[int, float] | None = None) -> int:
    """Refuse a generated mesh that would not fit in memory (unless ``force``); returns the
    estimated cells. ``measured`` = (cells, size) of a mesh of the same section already made
    (the error estimate's and the accuracy loop's finer meshes): the estimate then scales its
    count, cells (size_m / size)^2, instead of the a priori area estimate (which takes the
    bounding box of shapes it cannot measure)."""
    if measured is not None and measured[0] > 0 and measured[1] > 0:
        cells = int(measured[0] * (measured[1] / size) ** 2)
    else:
        cells = estimate_cells(spec, size)
    per = _BYTES_PER_CELL.get(spec.mesh.order, _BYTES_PER_CELL[3])
    if anisotropic:
        per *= _ANISOTROPIC_FACTOR
    need = _BASE_BYTES * ranks + per * cells
    avail = machine_memory()
    log.info("mesh estimate: about %s cells, %.2g GiB", f"{cells:,}", need / 2**30)
    if need > 0.8 * avail and not force:
        fit = int(max(0.8 * avail - _BASE_BYTES * ranks, 0.0) / per)
        suggest = size * math.sqrt(max(cells, 1) / max(fit, 1)) * 1.05
        raise MeshSizeError(
            f"mesh.size = {size:.6g} would give about {cells:.3g} cells, which need about "
            f"{need / 2**30:.3g} GiB, more than this machine's {avail / 2**30:.3g} GiB; make "
            f"mesh.size larger (about {suggest:.2g} gives {fit:.2g} cells), or run with --force")
    return cells
