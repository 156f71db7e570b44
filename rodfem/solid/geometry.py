"""The solid of a beam: a section swept along a centreline (gmsh OCC), meshed and distributed.

The section is a list of planar surfaces in the gmsh (x, y) plane = the section axes (s1, s2),
each tagged with a material region. It is placed at the start of the centreline with
``X = R(0) + s1 D1 + s2 D2`` and swept station by station: each interval between consecutive
stations is one extrusion (straight) or revolution (arc) of the previous interval's end faces,
so every station is a set of geometric faces that the mesh conforms to, and the mesh is extruded
in layers (tetrahedra, structured along the axis: ``axial_size`` sets the layer thickness
independently of the in-plane ``size``; within one section depth of either end, where the clamp
and the end tractions disturb the Saint-Venant field, the layers are ``size`` thick).

Tags of the distributed mesh:

- cells: ``region_index + 1``;
- facets: the start face ``START`` (1), the end face ``END`` (2), interior station ``k`` (the k-th
  of ``stations``, 0 < k < last) ``STATION0 + k``.

The model is built on rank 0 and distributed with ``gmshio.model_to_mesh(model, comm, 0)``
(ghost mode ``shared_facet``, which the interior-facet integrals at stations need).
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable, Sequence

from mpi4py import MPI

import dolfinx
from dolfinx.io import gmshio

import gmsh
import numpy as np

from crosssections.lean import dataclass
from rodfem.solid.centerline import Centerline
from rodfem.solid.errors import SolidError, SolidInputError

__all__ = ["START", "END", "STATION0", "GROWTH", "SolidMesh", "build_solid", "extrude_section",
           "graded_bounds", "interval_heights"]

log = logging.getLogger(__name__)

START = 1
END = 2
STATION0 = 1000


@dataclass(frozen=True)
class SolidMesh:
    """A meshed solid and what the solver needs to know about it.

    Attributes:
        mesh: the distributed dolfinx mesh (order ``order`` geometry).
        cell_tags: region index + 1 per cell.
        facet_tags: START, END, STATION0 + k at interior stations.
        centerline: the reference centreline.
        stations: arc lengths of the stations (first 0, last the length), each a mesh face.
        regions: the region indices present (sorted).
        order: geometric (and default field) order, 1 or 2.
        size: in-plane mesh size; axial_size: layer thickness along the centreline (length units).
        section_area, section_perimeter: of the section as built (rank 0's gmsh, broadcast).
    """

    mesh: dolfinx.mesh.Mesh
    cell_tags: dolfinx.mesh.MeshTags
    facet_tags: dolfinx.mesh.MeshTags
    centerline: Centerline
    stations: np.ndarray
    regions: tuple[int, ...]
    order: int
    size: float
    axial_size: float
    section_area: float
    section_perimeter: float

    def station_tag(self, k: int) -> int:
        """Facet tag of station ``k``."""
        if k == 0:
            return START
        if k == len(self.stations) - 1:
            return END
        return STATION0 + k


def layer_heights(s0: float, s1: float, length: float, axial_size: float, end_size: float,
                  end_zone: float) -> list[float]:
    """Cumulative layer heights (normalised to 1) of the sweep from s0 to s1.

    Layers are ``end_size`` thick within ``end_zone`` of either end of the beam (where the clamp
    and the end tractions disturb the Saint-Venant solution) and ``axial_size`` thick elsewhere.
    """
    gap = 0.5 * min(axial_size, end_size)  # no sliver layers at the zone boundaries
    cuts = sorted({s0, s1} | {z for z in (end_zone, length - end_zone)
                              if s0 + gap < z < s1 - gap})
    bounds: list[float] = []
    for a, b in zip(cuts[:-1], cuts[1:], strict=True):
        mid = 0.5 * (a + b)
        h = end_size if (mid < end_zone or mid > length - end_zone) else axial_size
        n = max(1, int(math.ceil((b - a) / h - 1e-9)))
        bounds += list(np.linspace(a, b, n + 1)[1:])
    heights = [(z - s0) / (s1 - s0) for z in bounds]
    heights[-1] = 1.0
    return heights


#: the thickness ratio of consecutive layers of a graded mesh (:func:`graded_bounds`)
GROWTH = 1.5


def graded_bounds(length: float, axial_size: float, end_size: float,
                  growth: float = GROWTH) -> np.ndarray:
    """Layer boundaries from 0 to ``length`` graded at both ends: the layers at each end are
    ``end_size`` thick, each next one ``growth`` times thicker, up to ``axial_size`` (the
    interior: equal layers of at most ``axial_size``)."""
    ramp, z, t = [0.0], 0.0, end_size
    while z + t < 0.5 * length and t < axial_size:
        z += t
        ramp.append(z)
        t *= growth
    z0 = ramp[-1]
    n = max(1, int(math.ceil((length - 2 * z0) / axial_size - 1e-9)))
    middle = list(np.linspace(z0, length - z0, n + 1)[1:-1])
    return np.array(ramp + middle + [length - r for r in reversed(ramp)])


def interval_heights(bounds: np.ndarray, s0: float, s1: float) -> list[float]:
    """Cumulative heights (normalised to 1) of the sweep from s0 to s1 through the global
    layer boundaries ``bounds`` (those too close to s0 or s1 dropped: no sliver layers)."""
    h = np.diff(bounds)
    inside = [z for z, dz in zip(bounds[1:-1], h[1:]) if s0 < z < s1]
    gap = 0.3 * float(h.min()) if h.size else 0.0
    cuts = [z for z in inside if z - s0 > gap and s1 - z > gap] + [s1]
    heights = [(z - s0) / (s1 - s0) for z in cuts]
    heights[-1] = 1.0
    return heights


def extrude_section(
    pairs: Sequence[tuple[int, int]],
    centerline: Centerline,
    stations: Sequence[float],
    axial_size: float,
    *,
    end_size: float | None = None,
    end_zone: float = 0.0,
    growth: float | None = None,
) -> tuple[dict[int, list[int]], list[list[int]]]:
    """Sweep section surfaces along the centreline in the current gmsh OCC model.

    Args:
        pairs: ``(surface_tag, region_index)`` in the (x, y) plane = (s1, s2), conforming.
        centerline: the reference centreline.
        stations: increasing arc lengths from 0 to the length; each becomes a set of faces.
        axial_size: target thickness of the mesh layers along the centreline.
        end_size, end_zone: layers of thickness ``end_size`` within ``end_zone`` of both ends;
            with ``growth``, graded layers instead (:func:`graded_bounds`: ``end_size`` at the
            ends, each next layer ``growth`` times thicker up to ``axial_size``).

    Returns:
        ``(volumes_by_region, faces_by_station)``.
    """
    occ = gmsh.model.occ
    surfaces = [(2, int(t)) for t, _ in pairs]
    regions = [int(r) for _, r in pairs]
    occ.affineTransform(surfaces, centerline.placement())
    faces = [[t for _, t in surfaces]]
    volumes: dict[int, list[int]] = {}
    current = surfaces
    length = float(stations[-1])
    bounds = None if growth is None else graded_bounds(
        length, axial_size, axial_size if end_size is None else end_size, growth)
    for s0, s1 in zip(stations[:-1], stations[1:], strict=True):
        if bounds is not None:
            heights = interval_heights(bounds, s0, s1)
        else:
            heights = layer_heights(s0, s1, length, axial_size,
                                    axial_size if end_size is None else end_size, end_zone)
        out = centerline.sweep(occ, current, s0, s1, heights)
        tops, vols = [], []
        for i, dt in enumerate(out):
            if dt[0] == 3:
                vols.append(dt[1])
                tops.append(out[i - 1])
        if len(vols) != len(current):
            raise SolidError(f"gmsh sweep returned {len(vols)} volumes for {len(current)} faces")
        for r, v in zip(regions, vols, strict=True):
            volumes.setdefault(r, []).append(v)
        current = tops
        faces.append([t for _, t in tops])
    occ.synchronize()
    return volumes, faces


def _section_measures(pairs) -> tuple[float, float]:
    """Area and outer perimeter (curves bounding exactly one surface) of the section."""
    area = sum(gmsh.model.occ.getMass(2, int(t)) for t, _ in pairs)
    perimeter = sum(gmsh.model.occ.getMass(1, c) for c in _outer_curves(pairs))
    return area, perimeter


def _outer_curves(pairs) -> list[int]:
    """The curves that bound exactly one of the section's surfaces (its outer boundary)."""
    count: dict[int, int] = {}
    for t, _ in pairs:
        for _, c in gmsh.model.getBoundary([(2, int(t))], oriented=False):
            count[abs(c)] = count.get(abs(c), 0) + 1
    return sorted(c for c, n in count.items() if n == 1)


def _bbox(pairs):
    boxes = np.array([gmsh.model.occ.getBoundingBox(2, int(t)) for t, _ in pairs])
    return (*boxes[:, :3].min(axis=0), *boxes[:, 3:].max(axis=0))


def default_size(area: float, perimeter: float, depth: float) -> float:
    """The default in-plane mesh size: ``max(A / P, D / 20)``.

    A / P is half the section's characteristic thickness 2 A / P (the wall thickness of a
    thin-walled section, b h / (b + h) for a b x h rectangle): two to four P2 elements through a
    compact section. D / 20 (D: the section's larger bounding-box side) caps the cost of
    thin-walled sections at about one P2 element through the wall, enough for their bending and
    torsion; refine ``size`` for stresses.
    """
    return max(area / perimeter, depth / 20.0)


def default_axial_size(size: float, depth: float) -> float:
    """The default layer thickness along the axis away from the ends: ``max(2 size, D / 4)``."""
    return max(2.0 * size, depth / 4.0)


def build_solid(
    section: Callable[[], Sequence[tuple[int, int]]],
    centerline: Centerline,
    *,
    size: float | None = None,
    axial_size: float | None = None,
    order: int = 2,
    stations: Sequence[float] | None = None,
    comm: MPI.Comm = MPI.COMM_WORLD,
    scale: float = 1.0,
    end_size: float | None = None,
    end_zone: float | None = None,
    grading: float = 1.0,
    edge_grading: float = 1.0,
) -> SolidMesh:
    """Build, mesh and distribute the solid of a beam.

    Args:
        section: called on rank 0 with a fresh current gmsh model; adds the section's surfaces in
            the (x, y) plane and returns ``(surface_tag, region_index)`` pairs (e.g.
            ``lambda: crosssections.geometry.occ_surfaces(spec)``).
        centerline: the reference centreline.
        size: in-plane mesh size (default :func:`default_size`).
        axial_size: mesh layer thickness along the axis away from the ends (default
            :func:`default_axial_size`); within one section depth of either end the layers are
            ``min(size, axial_size)`` thick.
        order: 1 or 2: the gmsh element order (curved faces and arcs need 2).
        stations: arc lengths of the faces to build (0 and the length are always included).
        comm: the communicator the mesh is distributed on.
        scale: a factor on ``size``, ``axial_size`` and ``end_size`` (given or default): the
            meshes of a refinement study (:mod:`rodfem.solid.accuracy`).
        end_size: the layer thickness within ``end_zone`` of either end (default
            ``min(size, axial_size)``).
        end_zone: the length of the end zones (default the section's depth D).
        grading: g > 1: graded layers (:func:`graded_bounds`): ``end_size / g`` thick at both
            ends, each next :data:`GROWTH` times thicker up to ``axial_size``
            (:mod:`rodfem.solid.accuracy`); 1: equal layers within ``end_zone`` of the ends.
        edge_grading: b > 1: the in-plane size falls to ``size / b`` at the section's boundary
            (linearly over a third of its depth), where a clamped face's edges are singular.
    """
    if order not in (1, 2):
        raise SolidInputError(f"solid.order must be 1 or 2, got {order!r}")
    if size is not None and not size > 0:
        raise SolidInputError(f"solid.size must be positive, got {size!r}")
    if axial_size is not None and not axial_size > 0:
        raise SolidInputError(f"solid.axial_size must be positive, got {axial_size!r}")
    if (not scale > 0 or not grading >= 1 or not edge_grading >= 1
            or (end_size is not None and not end_size > 0)):
        raise SolidInputError(f"mesh scale and end_size must be positive and grading >= 1, "
                              f"got {scale!r}, {end_size!r}, {grading!r}")
    length = centerline.length
    st = np.unique(np.clip(np.asarray([] if stations is None else stations, float), 0, length))
    st = np.unique(np.concatenate([[0.0], st, [length]]))
    st = st[np.concatenate([[True], np.diff(st) > 1e-9 * length])]
    st[-1] = length

    rank = comm.rank
    info = None
    error = None
    started_here = False
    if rank == 0:
        started_here = not gmsh.isInitialized()
        if started_here:
            gmsh.initialize()
        gmsh.option.setNumber("General.Terminal", 0)
        name = "rodfem_solid"
        gmsh.model.add(name)
        try:
            pairs = list(section())
            if not pairs:
                raise SolidInputError("the section has no surfaces")
            area, perimeter = _section_measures(pairs)
            xmin, ymin, _, xmax, ymax, _ = _bbox(pairs)
            zone = max(xmax - xmin, ymax - ymin)  # the section's depth D
            h = default_size(area, perimeter, zone) if size is None else float(size)
            ha = default_axial_size(h, zone) if axial_size is None else float(axial_size)
            he = (min(h, ha) if end_size is None else float(end_size)) / grading
            h, ha, he = h * scale, ha * scale, he * scale
            # layers as thin as the in-plane size within one section depth of both ends, or
            # graded from end_size / grading
            outer = _outer_curves(pairs)
            volumes, faces = extrude_section(pairs, centerline, st, ha, end_size=he,
                                             end_zone=zone if end_zone is None else end_zone,
                                             growth=GROWTH if grading > 1 else None)
            for r, vols in volumes.items():
                gmsh.model.addPhysicalGroup(3, vols, tag=r + 1)
            gmsh.model.addPhysicalGroup(2, faces[0], tag=START)
            gmsh.model.addPhysicalGroup(2, faces[-1], tag=END)
            for k in range(1, len(faces) - 1):
                gmsh.model.addPhysicalGroup(2, faces[k], tag=STATION0 + k)
            gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
            gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)
            gmsh.option.setNumber("Mesh.MeshSizeMax", h)
            gmsh.option.setNumber("Mesh.MeshSizeMin", 0.0)
            gmsh.option.setNumber("Mesh.Algorithm", 6)
            # resolve curved boundaries (circles, airfoil noses): >= 16 elements per 2 pi (fewer
            # on the coarser meshes of an error estimate: their boundaries must be coarser too)
            gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", max(16.0 / scale, 6.0))
            if edge_grading > 1:
                fld = gmsh.model.mesh.field
                dist = fld.add("Distance")
                fld.setNumbers(dist, "CurvesList", outer)
                fld.setNumber(dist, "Sampling", 200)
                thr = fld.add("Threshold")
                fld.setNumber(thr, "InField", dist)
                fld.setNumber(thr, "SizeMin", h / edge_grading)
                fld.setNumber(thr, "SizeMax", h)
                fld.setNumber(thr, "DistMin", 0.0)
                fld.setNumber(thr, "DistMax", zone / 3.0)
                fld.setAsBackgroundMesh(thr)
            gmsh.model.mesh.generate(3)
            gmsh.model.mesh.setOrder(order)
            info = dict(regions=tuple(sorted(volumes)), size=h, axial_size=ha, area=area,
                        perimeter=perimeter)
        except Exception as e:  # re-raised on every rank below
            error = e
    error = comm.bcast(None if error is None else (type(error), str(error)), root=0)
    if error is not None:
        if rank == 0:
            gmsh.model.remove()
            if started_here:
                gmsh.finalize()
        etype, msg = error
        if issubclass(etype, SolidError):
            raise etype(msg)
        raise SolidError(f"gmsh could not build or mesh the solid: {msg}; check the section and "
                         "the stations, or try another solid.size / solid.axial_size")
    info = comm.bcast(info, root=0)
    partitioner = dolfinx.mesh.create_cell_partitioner(dolfinx.mesh.GhostMode.shared_facet)
    mesh, cell_tags, facet_tags = gmshio.model_to_mesh(
        gmsh.model if rank == 0 else None, comm, 0, gdim=3, partitioner=partitioner
    )
    if rank == 0:
        gmsh.model.remove()
        if started_here:  # as the section mesher does: no options left behind for the next
            gmsh.finalize()
    if centerline.mapped:  # straight reference prism -> the curved / twisted solid
        x = mesh.geometry.x
        x[:] = centerline.map_points(x)
    mesh.topology.create_connectivity(2, 3)
    log.info("solid mesh: %d cells, order %d, size %.4g, axial size %.4g",
             mesh.topology.index_map(3).size_global, order, info["size"], info["axial_size"])
    return SolidMesh(mesh, cell_tags, facet_tags, centerline, st, info["regions"], order,
                     info["size"], info["axial_size"], info["area"], info["perimeter"])
