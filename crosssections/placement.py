"""Where a section is meshed: moved to its own centre when it lies far from the origin, scaled
to unit size for gmsh when it is much smaller or larger than 1 (the geometric half of
:mod:`crosssections.frame`, which moves the results back; this module needs no analysis).

Notation: spec coordinates X = x + o, x the coordinates of the analysis.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from crosssections import lean

__all__ = ["FAR", "MESH_SCALE", "frame_offset", "spec_offset", "translated_shape",
           "translated_spec", "shift_mesh", "meshing_scale", "scaled_spec"]

#: a section is analysed about its own centre when that centre lies farther from the origin
#: than FAR times the section's extent
FAR = 100.0


def frame_offset(lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """The centre of the bounding box [lo, hi] when it is far from the origin (see
    :data:`FAR`), else (0, 0)."""
    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    c = 0.5 * (lo + hi)
    extent = float(np.max(hi - lo))
    if extent > 0 and float(np.max(np.abs(c))) > FAR * extent:
        return c
    return np.zeros(2)


def spec_offset(spec) -> np.ndarray:
    """:func:`frame_offset` of a spec's regions (zero for a mesh read from a file: its nodes
    are checked when read, :func:`shift_mesh`)."""
    if spec.mesh.file is not None or not spec.regions:
        return np.zeros(2)
    b = np.array([r.shape.bbox() for r in spec.regions])
    return frame_offset(b[:, :2].min(axis=0), b[:, 2:].max(axis=0))


# -- moving the geometry ---------------------------------------------------------------------
@lean.dataclass(frozen=True, eq=False)
class _Moved:
    """A shape mapped by x -> k x + d (built where it is, then scaled and translated by OCC):
    for shapes that do not hold their coordinates as plain arrays (blade plies)."""

    inner: Any
    d: np.ndarray
    k: float = 1.0

    def build(self, occ) -> list[int]:
        tags = self.inner.build(occ)
        dims = [(2, t) for t in tags]
        if self.k != 1.0:
            occ.dilate(dims, 0.0, 0.0, 0.0, self.k, self.k, 1.0)
        occ.translate(dims, float(self.d[0]), float(self.d[1]), 0.0)
        return tags

    def outline(self) -> np.ndarray:
        return self.k * self.inner.outline() + self.d

    def min_feature(self) -> float:
        return self.k * self.inner.min_feature()

    def reentrant_corners(self) -> np.ndarray:
        return self.k * np.asarray(self.inner.reentrant_corners()).reshape(-1, 2) + self.d

    def bbox(self) -> tuple[float, float, float, float]:
        b = self.inner.bbox()
        k, d = self.k, self.d
        return (k * b[0] + d[0], k * b[1] + d[1], k * b[2] + d[0], k * b[3] + d[1])


def translated_shape(shape: Any, d: np.ndarray, k: float = 1.0) -> Any:
    """``shape`` mapped by x -> k x + d: its coordinates changed where it holds them
    (polygons, ellipses, airfoils), so the far (or tiny) coordinates never reach OCC."""
    from crosssections.geometry import Airfoil, Ellipse, Polygon

    d = np.asarray(d, dtype=float)
    if isinstance(shape, Polygon):
        kw = {"points": k * shape.points + d, "holes": tuple(k * h + d for h in shape.holes)}
        if hasattr(shape, "corners"):
            kw["corners"] = k * np.asarray(shape.corners).reshape(-1, 2) + d
        return dataclasses.replace(shape, **kw)
    if isinstance(shape, Ellipse):
        return dataclasses.replace(
            shape, center=tuple(k * np.asarray(shape.center) + d), a=k * shape.a, b=k * shape.b,
            inner=None if shape.inner is None else (k * shape.inner[0], k * shape.inner[1]))
    if isinstance(shape, Airfoil):
        return dataclasses.replace(
            shape, leading_edge=tuple(k * np.asarray(shape.leading_edge) + d),
            chord=k * shape.chord,
            wall_thickness=None if shape.wall_thickness is None else k * shape.wall_thickness)
    return _Moved(shape, d, k)


@lean.dataclass(frozen=True, eq=False)
class _MovedTangent:
    """A ply's tangent field in moved coordinates: t(x) = inner(x - d)."""

    inner: Any
    d: np.ndarray

    @property
    def varies_within_cells(self) -> bool:
        return bool(getattr(self.inner, "varies_within_cells", True))

    def __call__(self, pts: np.ndarray) -> np.ndarray:
        return self.inner(np.asarray(pts, dtype=float) - self.d)


def translated_spec(spec, d: np.ndarray):
    """The :class:`~crosssections.spec.SectionSpec` with every region moved by ``d``."""
    d = np.asarray(d, dtype=float)
    regions = tuple(dataclasses.replace(
        r, shape=translated_shape(r.shape, d),
        tangent=None if r.tangent is None else _MovedTangent(r.tangent, d))
        for r in spec.regions)
    return dataclasses.replace(spec, regions=regions)


#: gmsh meshes sections of a size within [MESH_SCALE[0], MESH_SCALE[1]] as they are, others
#: scaled to unit size (OCC merges points closer than 1e-7, whatever the section's size)
MESH_SCALE = (1e-3, 1e6)


def meshing_scale(spec) -> float:
    """The factor k by which gmsh sees the section (1 unless its size leaves MESH_SCALE): the
    mesh is generated for the regions scaled by k and its nodes scaled back by 1 / k, so
    gmsh's absolute tolerances act relative to the section's size."""
    L = spec.characteristic_length()
    if L <= 0 or MESH_SCALE[0] <= L <= MESH_SCALE[1]:
        return 1.0
    return 1.0 / L


def scaled_spec(spec, k: float):
    """The spec as gmsh meshes it: regions and mesh size scaled by k (tangents are not read
    by the mesher)."""
    regions = tuple(dataclasses.replace(r, shape=translated_shape(r.shape, np.zeros(2), k))
                    for r in spec.regions)
    size = spec.mesh.size
    mesh = dataclasses.replace(spec.mesh, size=None if size is None else k * size)
    return dataclasses.replace(spec, regions=regions, mesh=mesh)


def shift_mesh(smesh) -> np.ndarray:
    """Move a mesh read from a file to its own centre when it lies far from the origin; the
    offset o (zero when it stays)."""
    from mpi4py import MPI

    x = smesh.mesh.geometry.x
    comm = smesh.mesh.comm
    lo = comm.allreduce(x[:, :2].min(axis=0) if len(x) else np.full(2, np.inf), op=MPI.MIN)
    hi = comm.allreduce(x[:, :2].max(axis=0) if len(x) else np.full(2, -np.inf), op=MPI.MAX)
    o = frame_offset(lo, hi)
    if np.any(o):
        x[:, :2] -= o
    return o
