"""Section meshes: generated with gmsh from a spec's regions, or read from a file.

A :class:`SectionMesh` holds the dolfinx mesh (gdim 2, in the section axes), its cell tags and the
map from tag to material. Generated meshes tag each cell with ``region index + 1``; read meshes
keep the file's tags, which the spec maps to materials.

gmsh builds on rank 0 and the mesh is distributed (``gmshio.model_to_mesh``); files are read on
rank 0 and distributed the same way, so the result does not depend on the number of ranks.
"""

from __future__ import annotations

import dataclasses
import logging
import os
import xml.etree.ElementTree as ET
from collections.abc import Mapping
from pathlib import Path

from mpi4py import MPI

import basix.ufl
import dolfinx
import ufl

import numpy as np

from crosssections.errors import CrossSectionError, MeshError, SpecError
from crosssections.lean import dataclass
from crosssections.spec import SectionSpec

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class SectionMesh:
    """A section mesh and how its cells map to materials.

    Attributes:
        mesh: dolfinx mesh of the section (gdim 2).
        cell_tags: dolfinx MeshTags on the cells (dim 2).
        tag_material: cell tag -> material name.
        tag_region: cell tag -> region index (generated meshes) or -1 (read meshes).
        geometry_order: polynomial order of the mesh geometry.
    """

    mesh: dolfinx.mesh.Mesh
    cell_tags: dolfinx.mesh.MeshTags
    tag_material: Mapping[int, str]
    tag_region: Mapping[int, int]
    geometry_order: int

    @property
    def comm(self) -> MPI.Comm:
        return self.mesh.comm

    @property
    def anchors(self) -> np.ndarray:
        """One mesh node per connected part of the section, (n_parts, 2), the same on every
        rank and for any partition (the lowest input node number of each part)."""
        return self.parts[0]

    @property
    def parts(self) -> tuple[np.ndarray, np.ndarray]:
        """(anchors, part index of each local cell) of the connected parts."""
        if not hasattr(self, "_parts"):
            object.__setattr__(self, "_parts", connected_parts(self.mesh))
        return self._parts

    @property
    def num_parts(self) -> int:
        return len(self.anchors)

    def num_cells_global(self) -> int:
        return self.mesh.topology.index_map(self.mesh.topology.dim).size_global


def _corner_fields(spec: SectionSpec, size: float) -> None:
    """Grade the mesh towards the shapes' re-entrant corners (gmsh Distance + Threshold)."""
    import gmsh

    r = spec.mesh.corner_refinement
    if r >= 1.0:
        return
    corners = [c for reg in spec.regions for c in reg.shape.reentrant_corners()]
    if not corners:
        return
    pts = []
    L = spec.characteristic_length()
    for _dim, tag in gmsh.model.getEntities(0):
        x = gmsh.model.getValue(0, tag, [])
        if any(abs(x[0] - c[0]) + abs(x[1] - c[1]) <= 1e-9 * L for c in corners):
            pts.append(tag)
    if not pts:
        return
    f = gmsh.model.mesh.field
    d = f.add("Distance")
    f.setNumbers(d, "PointsList", pts)
    t = f.add("Threshold")
    f.setNumber(t, "InField", d)
    f.setNumber(t, "SizeMin", r * size)
    f.setNumber(t, "SizeMax", size)
    f.setNumber(t, "DistMin", 0.5 * r * size)
    f.setNumber(t, "DistMax", 4.0 * size)
    f.setAsBackgroundMesh(t)
    gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)
    gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)


def default_size(spec: SectionSpec) -> float:
    """Default mesh size: a twentieth of the section, at most half its thinnest feature."""
    L = spec.characteristic_length()
    feat = min(r.shape.min_feature() for r in spec.regions)
    return min(L / 20.0, feat / 2.0)


def build_mesh(spec: SectionSpec, comm: MPI.Comm = MPI.COMM_WORLD) -> SectionMesh:
    """Mesh the spec: from its regions with gmsh or in layers (``mesh.mesher``), or from its
    mesh file."""
    if spec.mesh.file is not None:
        return read_mesh(spec.mesh.file, spec.mesh.tags, comm)
    if spec.mesh.mesher == "layered":
        return layered_mesh(spec, comm)
    return generate_mesh(spec, comm)


def generate_mesh(spec: SectionSpec, comm: MPI.Comm = MPI.COMM_WORLD) -> SectionMesh:
    """Mesh the spec's regions with gmsh (OCC fragments, one physical group per region).

    A section much smaller or larger than 1 is meshed scaled to unit size and its nodes scaled
    back (:func:`crosssections.placement.meshing_scale`): gmsh's tolerances are absolute."""
    from crosssections.placement import meshing_scale, scaled_spec

    k = meshing_scale(spec)
    if k == 1.0:
        return _generate_mesh(spec, comm)
    size = spec.mesh.size or default_size(spec)
    sm = _generate_mesh(scaled_spec(dataclasses.replace(
        spec, mesh=dataclasses.replace(spec.mesh, size=size)), k), comm)
    sm.mesh.geometry.x[:, :2] /= k
    return sm


def layered_mesh(spec: SectionSpec, comm: MPI.Comm = MPI.COMM_WORLD) -> SectionMesh:
    """The :class:`SectionMesh` of a blade section meshed in layers
    (:func:`crosssections.layered.layered_cells`; rank 0 meshes, dolfinx distributes), tagged
    as gmsh's: region position + 1."""
    from crosssections.layered import layered_cells

    order = spec.mesh.order
    size = spec.mesh.size or default_size(spec)
    error = None
    if comm.rank == 0:
        try:
            x, cells, own = layered_cells(spec.regions, size, order)
        except CrossSectionError as e:  # ours, with the key and the fix
            error = str(e)
        except Exception as e:  # every rank must hear of it (no hang)
            error = (f"mesh.mesher: the layered mesher failed ({type(e).__name__}: {e}); use "
                     "mesher: gmsh (the default)")
    error = comm.bcast(error, root=0)
    if error is not None:
        raise MeshError(error)
    if comm.rank != 0:
        x = np.empty((0, 2))
        cells = np.empty((0, 3 if order == 1 else 6), dtype=np.int64)
        own = np.empty(0, dtype=np.int32)
    element = basix.ufl.element("Lagrange", "triangle", order, shape=(2,))
    mesh = dolfinx.mesh.create_mesh(comm, cells, np.ascontiguousarray(x), ufl.Mesh(element))
    present = sorted({int(t) + 1 for t in comm.bcast(np.unique(own) if comm.rank == 0 else None,
                                                      root=0)})
    values = comm.bcast(own + 1 if comm.rank == 0 else None, root=0)
    tdim = mesh.topology.dim
    orig = np.asarray(mesh.topology.original_cell_index, dtype=np.int64)
    nloc = mesh.topology.index_map(tdim).size_local
    ct = dolfinx.mesh.meshtags(mesh, tdim, np.arange(nloc, dtype=np.int32),
                               values[orig[:nloc]].astype(np.int32))
    mesh.name = "section"
    return SectionMesh(mesh=mesh, cell_tags=ct,
                       tag_material={t: spec.regions[t - 1].material for t in present},
                       tag_region={t: t - 1 for t in present}, geometry_order=order)


def _mesh_threads(comm: MPI.Comm) -> int:
    """Threads for gmsh's 2D mesher: the cores this process may use on a serial run (capped at
    4), one under MPI (the other ranks' cores are theirs, also when this rank meshes a section of
    its own on COMM_SELF)."""
    if comm.size > 1 or MPI.COMM_WORLD.size > 1:
        return 1
    try:
        cores = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        cores = os.cpu_count() or 1
    return max(1, min(cores, 4))


def _generate_mesh(spec: SectionSpec, comm: MPI.Comm = MPI.COMM_WORLD) -> SectionMesh:
    import gmsh

    from crosssections.geometry import occ_surfaces

    order = spec.mesh.order
    size = spec.mesh.size or default_size(spec)
    own_init = not gmsh.isInitialized()
    error: str | None = None
    tags_present: list[int] = []
    if comm.rank == 0:
        if own_init:
            gmsh.initialize(interruptible=False)
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.model.add("section")
        try:
            pieces = occ_surfaces([r.shape for r in spec.regions])
            by_region: dict[int, list[int]] = {}
            for s, r in pieces:
                by_region.setdefault(r, []).append(s)
            for r, surfs in sorted(by_region.items()):
                gmsh.model.addPhysicalGroup(2, surfs, tag=r + 1)
            tags_present = [r + 1 for r in sorted(by_region)]
            # every option this mesh depends on is set here (gmsh's defaults where no field
            # changes them): options are global and outlive a model, and a 3D solid meshed in
            # a gmsh the caller started leaves its own (tests/test_gmsh_state.py)
            gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 1)
            gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 1)
            _corner_fields(spec, size)
            gmsh.option.setNumber("Mesh.MeshSizeMax", size)
            gmsh.option.setNumber("Mesh.MeshSizeMin", 0.0)
            gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 0)
            gmsh.option.setNumber("Mesh.Algorithm", spec.mesh.algorithm)
            gmsh.option.setNumber("Mesh.ElementOrder", order)
            gmsh.option.setNumber("Mesh.HighOrderOptimize", 0)
            # the surfaces (a blade's 38 ply pieces) meshed in parallel on a serial run's free
            # cores: the same mesh, node for node (tests/test_mesh_threads.py); a blade
            # station's generate() 0.63 s -> 0.41 s on 2 cores
            threads = _mesh_threads(comm)
            old_threads = gmsh.option.getNumber("Mesh.MaxNumThreads2D")
            gmsh.option.setNumber("Mesh.MaxNumThreads2D", threads)
            try:
                gmsh.model.mesh.generate(2)
            finally:
                gmsh.option.setNumber("Mesh.MaxNumThreads2D", old_threads)
        except SpecError as e:
            error = str(e)
        except Exception as e:  # gmsh raises plain Exceptions
            error = f"gmsh could not mesh the section: {e}"
    error = comm.bcast(error, root=0)
    if error is not None:
        if comm.rank == 0:
            gmsh.model.remove()
            if own_init:
                gmsh.finalize()
        raise MeshError(error)
    tags_present = comm.bcast(tags_present, root=0)
    try:
        mesh, cell_tags, _ = dolfinx.io.gmshio.model_to_mesh(gmsh.model, comm, 0, gdim=2)
    finally:
        if comm.rank == 0:
            gmsh.model.remove()
            if own_init:
                gmsh.finalize()
    covered = {spec.regions[t - 1].index for t in tags_present}
    for r in spec.regions:
        if r.index not in covered:
            log.warning("%s is entirely covered by later regions and has no cells", r.label)
    mesh.name = "section"
    return SectionMesh(
        mesh=mesh, cell_tags=cell_tags,
        tag_material={t: spec.regions[t - 1].material for t in tags_present},
        tag_region={t: t - 1 for t in tags_present}, geometry_order=order,
    )


_MESHIO_CELLS = {  # meshio name -> (dolfinx cell, geometry order)
    "triangle": ("triangle", 1),
    "triangle6": ("triangle", 2),
    "quad": ("quadrilateral", 1),
    "quad9": ("quadrilateral", 2),
}


def _is_dolfinx_xdmf(path: Path) -> list[str] | None:
    """Grid names of an XDMF file written by dolfinx (mesh + meshtags grids), else None."""
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        raise MeshError(f"mesh.file: {path} is not a readable XDMF file ({e})") from e
    grids = [g for g in root.iter()
             if g.tag.endswith("Grid") and g.get("GridType", "Uniform") == "Uniform"]
    names = [g.get("Name", "") for g in grids]
    has_attr = any(a.tag.endswith("Attribute") for g in grids for a in g)
    return names if len(grids) >= 2 and has_attr else None


def read_mesh(path: str | Path, tags: Mapping[int, str], comm: MPI.Comm = MPI.COMM_WORLD,
              cell_data: str | None = None) -> SectionMesh:
    """Read a 2D section mesh (gmsh .msh, XDMF, VTU, ...) with its cell tags.

    Args:
        path: mesh file. XDMF files written by dolfinx (a mesh grid plus a meshtags grid) are read
            with dolfinx; everything else with meshio.
        tags: cell tag -> material name; every cell's tag must appear in it.
        comm: communicator; the file is read on rank 0 and the mesh distributed.
        cell_data: name of the cell-data array holding the tags (default: gmsh:physical, or the
            only one present).
    """
    p = Path(path)
    if not p.is_file():
        raise MeshError(f"mesh.file: mesh file not found: {p}")
    if p.suffix.lower() == ".xdmf":
        names = _is_dolfinx_xdmf(p)
        if names is not None:
            return _read_dolfinx_xdmf(p, names, tags, comm)
    error = None
    cells = x = values = None
    cell_name, gorder = "triangle", 1
    if comm.rank == 0:
        try:
            cells, x, values, cell_name, gorder = _meshio_arrays(p, cell_data)
            _check_tags(p, values, tags)
        except MeshError as e:
            error = str(e)
    error = comm.bcast(error, root=0)
    if error is not None:
        raise MeshError(error)
    cell_name, gorder = comm.bcast((cell_name, gorder), root=0)
    values = comm.bcast(values, root=0)
    element = basix.ufl.element("Lagrange", cell_name, gorder, shape=(2,))
    domain = ufl.Mesh(element)
    if comm.rank != 0:
        nn = {("triangle", 1): 3, ("triangle", 2): 6, ("quadrilateral", 1): 4,
              ("quadrilateral", 2): 9}[(cell_name, gorder)]
        cells = np.empty((0, nn), dtype=np.int64)
        x = np.empty((0, 2), dtype=np.float64)
    mesh = dolfinx.mesh.create_mesh(comm, cells, x, domain)
    return _finish(mesh, values, tags, gorder)


def _finish(mesh, values_by_input_cell: np.ndarray, tags: Mapping[int, str],
            gorder: int) -> SectionMesh:
    tdim = mesh.topology.dim
    orig = np.asarray(mesh.topology.original_cell_index, dtype=np.int64)
    nloc = mesh.topology.index_map(tdim).size_local
    local_vals = values_by_input_cell[orig[:nloc]].astype(np.int32)
    ct = dolfinx.mesh.meshtags(mesh, tdim, np.arange(nloc, dtype=np.int32), local_vals)
    mesh.name = "section"
    present = sorted({int(v) for v in np.unique(values_by_input_cell)})
    return SectionMesh(mesh=mesh, cell_tags=ct, tag_material={t: tags[t] for t in present},
                       tag_region=dict.fromkeys(present, -1), geometry_order=gorder)


def _check_tags(p: Path, values: np.ndarray, tags: Mapping[int, str]) -> None:
    present = {int(v) for v in np.unique(values)}
    unmapped = sorted(present - set(tags))
    if unmapped:
        n = int(np.isin(values, unmapped).sum())
        raise MeshError(
            f"{p}: {n} cells carry tags {unmapped} that 'mesh.tags' does not map to a material "
            f"(it maps {sorted(tags)}); add them, or tag every cell in the mesh"
        )


def _meshio_arrays(p: Path, cell_data: str | None):
    import contextlib
    import io

    import meshio

    said = io.StringIO()  # meshio prints its own errors (and exits on some): keep them
    try:
        with contextlib.redirect_stdout(said), contextlib.redirect_stderr(said):
            m = meshio.read(str(p))
    except (Exception, SystemExit) as e:  # meshio raises many types, or exits
        why = " ".join(str(e).split()) if not isinstance(e, SystemExit) else ""
        lines = [ln.strip() for ln in said.getvalue().splitlines() if ln.strip()]
        why = why or (lines[0] if lines else "unreadable")
        raise MeshError(f"mesh.file: {p} is not a mesh file that can be read ({why[:160]}); "
                        "give a gmsh .msh, an XDMF, a VTU or another format meshio reads, with "
                        "its cells tagged") from None
    blocks = [(i, b) for i, b in enumerate(m.cells) if b.type in _MESHIO_CELLS]
    if not blocks or sum(len(b.data) for _, b in blocks) == 0:
        raise MeshError(f"{p}: the mesh has no 2D cells (triangle, triangle6, quad, quad9)")
    kinds = {b.type for _, b in blocks}
    if len(kinds) > 1:
        raise MeshError(f"{p}: mixed cell types {sorted(kinds)}; use one type of cell")
    kind = kinds.pop()
    cell_name, gorder = _MESHIO_CELLS[kind]
    names = list(m.cell_data)
    if cell_data is None:
        cell_data = ("gmsh:physical" if "gmsh:physical" in names
                     else (names[0] if len(names) == 1 else None))
    if cell_data is None or cell_data not in m.cell_data:
        raise MeshError(
            f"{p}: the mesh has no cell tags to map to materials (cell data arrays: {names}); "
            "tag the cells (gmsh physical groups) or name the array"
        )
    data = m.cell_data[cell_data]
    cells = np.vstack([b.data for _, b in blocks]).astype(np.int64)
    values = np.concatenate([np.asarray(data[i]).reshape(-1) for i, _ in blocks]).astype(np.int64)
    x = np.asarray(m.points, dtype=np.float64)
    if x.shape[1] == 3:
        if np.abs(x[:, 2]).max() > 1e-12 * max(1.0, np.abs(x[:, :2]).max()):
            raise MeshError(f"{p}: the mesh is not planar (z varies); a section lies in z = 0")
        x = x[:, :2]
    if not np.all(np.isfinite(x)):
        raise MeshError(f"mesh.file: {p} has {int((~np.isfinite(x)).any(axis=1).sum())} nodes "
                        "with non-finite coordinates")
    if cells.min() < 0 or cells.max() >= len(x):
        raise MeshError(f"mesh.file: {p} has cells that name nodes it does not have")
    _check_cell_areas(p, cells, x)
    used = np.unique(cells)
    if len(used) != len(x):  # drop points no 2D cell uses (e.g. gmsh geometry points)
        remap = -np.ones(len(x), dtype=np.int64)
        remap[used] = np.arange(len(used))
        x = x[used]
        cells = remap[cells]
    perm = dolfinx.io.gmshio.cell_perm_array(
        dolfinx.mesh.to_type(cell_name), cells.shape[1])
    cells = cells[:, perm]
    return np.ascontiguousarray(cells), np.ascontiguousarray(x), values, cell_name, gorder


def _check_cell_areas(p: Path, cells: np.ndarray, x: np.ndarray) -> None:
    """Refuse cells of zero area, relative to the mesh's own size (a cell whose corners are
    closer to a line than 1e-12 of the mesh's extent)."""
    c = x[cells[:, :3]]
    c = c - 0.5 * (x.min(axis=0) + x.max(axis=0))
    a = 0.5 * np.abs((c[:, 1, 0] - c[:, 0, 0]) * (c[:, 2, 1] - c[:, 0, 1])
                     - (c[:, 2, 0] - c[:, 0, 0]) * (c[:, 1, 1] - c[:, 0, 1]))
    L = float(np.max(np.ptp(x, axis=0))) if len(x) else 0.0
    bad = int((a <= 1e-24 * L * L).sum()) if L > 0 else len(a)
    if bad:
        raise MeshError(f"mesh.file: {p} has {bad} cells of zero area (their corners on a line "
                        "or coincident); remesh it")


def _read_dolfinx_xdmf(p: Path, names: list[str], tags: Mapping[int, str], comm) -> SectionMesh:
    try:
        return _read_dolfinx_xdmf_file(p, names, tags, comm)
    except RuntimeError as e:  # dolfinx/HDF5: a broken or incomplete file
        raise MeshError(f"mesh.file: {p} is an XDMF file that cannot be read ("
                        f"{' '.join(str(e).split())[:160]}); write it again with its .h5 beside "
                        "it") from None


def _read_dolfinx_xdmf_file(p: Path, names: list[str], tags: Mapping[int, str],
                            comm) -> SectionMesh:
    last: Exception | None = None
    with dolfinx.io.XDMFFile(comm, str(p), "r") as f:
        for mname in names:
            try:
                mesh = f.read_mesh(name=mname)
                break
            except RuntimeError as e:
                last = e
        else:
            raise MeshError(f"{p}: no mesh grid could be read ({last})")
        mesh.topology.create_connectivity(mesh.topology.dim, 0)
        ct = None
        for tname in names:
            if tname == mname:
                continue
            try:
                ct = f.read_meshtags(mesh, name=tname)
                break
            except RuntimeError:
                continue
    if ct is None or ct.dim != mesh.topology.dim:
        raise MeshError(f"{p}: no cell tags found beside the mesh (grids {names})")
    tdim = mesh.topology.dim
    nloc = mesh.topology.index_map(tdim).size_local
    vals = np.full(nloc, -1, dtype=np.int64)
    idx = ct.indices[ct.indices < nloc]
    vals[idx] = (ct.values[: len(idx)] if len(idx) == len(ct.values)
                 else ct.values[ct.indices < nloc])
    err = None
    if np.any(vals < 0):
        err = f"{p}: {int((vals < 0).sum())} cells have no tag; tag every cell"
    else:
        present = {int(v) for v in np.unique(vals)}
        allp = set()
        for s in comm.allgather(present):
            allp |= s
        unmapped = sorted(allp - set(tags))
        if unmapped:
            err = f"{p}: cells carry tags {unmapped} that 'mesh.tags' does not map to a material"
    errs = [e for e in comm.allgather(err) if e]
    if errs:
        raise MeshError(errs[0])
    allp = set()
    for s in comm.allgather({int(v) for v in np.unique(vals)}):
        allp |= s
    ct2 = dolfinx.mesh.meshtags(mesh, tdim, np.arange(nloc, dtype=np.int32), vals.astype(np.int32))
    gorder = mesh.geometry.cmap.degree
    return SectionMesh(mesh=mesh, cell_tags=ct2, tag_material={t: tags[t] for t in sorted(allp)},
                       tag_region=dict.fromkeys(sorted(allp), -1), geometry_order=gorder)


def _components(cells: np.ndarray, n: int) -> tuple[int, np.ndarray]:
    """Connected components of nodes 0..n-1 joined by cells (rows of node indices): min-label
    propagation with pointer jumping (numpy only; scipy.sparse would cost 0.3 s to import)."""
    lab = np.arange(n)
    while True:
        m = lab[cells].min(axis=1)
        new = lab.copy()
        np.minimum.at(new, cells, m[:, None])
        np.minimum.at(new, lab, new)   # a root takes the smallest label that reached its node
        while True:                    # pointer jumping to the roots
            nxt = new[new]
            if np.array_equal(nxt, new):
                break
            new = nxt
        if np.array_equal(new, lab):
            break
        lab = new
    roots, labels = np.unique(lab, return_inverse=True)
    return len(roots), labels


def connected_parts(mesh: dolfinx.mesh.Mesh) -> tuple[np.ndarray, np.ndarray]:
    """Connected parts of the mesh: a node of each (the lowest input node number, so the same
    for any partition) and the part of each local cell."""
    comm = mesh.comm
    gidx = np.asarray(mesh.geometry.input_global_indices, dtype=np.int64)
    nloc = mesh.topology.index_map(mesh.topology.dim).size_local
    cells = gidx[mesh.geometry.dofmap[:nloc]]
    allc = comm.gather(cells, root=0)
    allx = comm.gather((gidx, mesh.geometry.x[:, :2]), root=0)
    anchors = None
    cell_parts = None
    if comm.rank == 0:
        C = np.vstack(allc)
        ids = np.unique(C)
        pos = np.searchsorted(ids, C)
        n = len(ids)
        ncomp, labels = _components(pos, n)
        # number the parts by their lowest input node so the order does not depend on ranks
        first = np.array([np.flatnonzero(labels == c)[0] for c in range(ncomp)])
        order = np.argsort(ids[first])
        relabel = np.empty(ncomp, dtype=np.int64)
        relabel[order] = np.arange(ncomp)
        first = first[order]
        coords = np.empty((n, 2))
        for gi, x in allx:
            keep = np.isin(gi, ids)
            coords[np.searchsorted(ids, gi[keep])] = x[keep]
        anchors = coords[first]
        cl = relabel[labels[pos[:, 0]]]
        splits = np.cumsum([len(c) for c in allc])[:-1]
        cell_parts = np.split(cl, splits)
    anchors = comm.bcast(anchors, root=0)
    mine = comm.scatter(cell_parts, root=0)
    return anchors, mine
