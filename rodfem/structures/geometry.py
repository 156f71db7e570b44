"""Several rods as one reference configuration and one mesh.

**The structure parameter.** Rod k of a structure has its own arc length s in [0, L_k], its own
centreline and reference triad (source 001 (6.1): D_i = P0 E_i, built by
:class:`rodfem.geometry.ReferenceTriad`). The rods are laid end to end on one parameter

    sigma = o_k + s,    o_0 = 0,   o_{k+1} = o_k + L_k + g,

with a gap g > 0 between rods (g = 0 for the segments of one kinked ``points`` centreline,
whose sigma is then its arc length). :class:`PiecewiseTriad` maps sigma back to (k, s), so
every quantity of the single-rod code that is a function of the arc length (the reference
triad and intrinsic curvature at quadrature points, source 001 (6.2)-(6.3); the nodal triads;
the position of supports and point loads) is one of sigma here.

**One mesh.** :func:`build_structure_mesh` makes one dolfinx interval mesh embedded in 3D of
the union of the rods' meshes (each rod meshed as :func:`rodfem.geometry.build_rod_mesh`
meshes one: equal arc-length elements, every node on the curve, vertices moved onto the points
where loads, supports and joints act). Where rods meet at a joint they share the vertex, so
the displacement u and the rotation parameters (spatial components) are continuous there:
with Lambda = exp(skew theta) Lambda_n on both rods, a shared theta turns both rods' sections
by the same rotation and their relative orientation is kept, a rigid joint (source 001's
kinematics holds on each rod; the joint adds no energy). A shared vertex has a *canonical*
sigma, that of the first rod end named at the joint; the cells keep their own sigma
(:attr:`StructureMesh.cell_sigma`), so quadrature points never mix rods.

A vertex shared by three or more cells (branches, T-joints) works in dolfinx 0.9 for cell
integrals and function spaces, with two caveats found here: it is neither an interior nor an
exterior facet, so ``ds``/``dS`` measures over it integrate nothing (point terms therefore
use one-point cell integrals, :mod:`rodfem.structures.points`); and in parallel it is
duplicated when its cells are split between ranks, so the mesh is partitioned with every
such vertex's cells on one rank (:func:`_joint_partitioner`; a star of three rods then has
the same dofs, 330, on one and two ranks).

**Corners of a points centreline** (:func:`corner_indices`). A point i of a polyline whose
turning angle a_i (between the chords into and out of it) exceeds ``threshold`` degrees and
exceeds ``ratio`` times the discrete curvature of its neighbours (a_j / mean chord length) is
a corner: a spline through it would round it off (and be longer than the polyline). Uniformly
sampled smooth curves turn by equal angles at every point and have none.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np

from crosssections import lean
from rodfem.errors import GeometryError
from rodfem.geometry import PointsCurve, ReferenceTriad, RodMesh
from rodfem.numerics.rotations import rotation_matrix

__all__ = ["Part", "JointSpec", "PiecewiseTriad", "StructureMesh", "build_structure_mesh",
           "corner_indices", "split_at_corners", "part_breaks", "check_corners"]

#: a turning angle below this many degrees is never a corner
CORNER_DEGREES = 5.0
#: a corner turns this many times more sharply (per length) than its neighbours
CORNER_RATIO = 3.0


@lean.dataclass(frozen=True)
class Part:
    """One rod of a structure: name, reference triad, elements, and its sigma offset."""

    name: str
    triad: ReferenceTriad
    elements: int
    offset: float = 0.0

    @property
    def length(self) -> float:
        return float(self.triad.curve.length)


@lean.dataclass(frozen=True)
class JointSpec:
    """Rod points that meet: ``ends`` = ((part index, arc length on that part), ...)."""

    ends: tuple[tuple[int, float], ...]
    kind: str = "rigid"
    axis: tuple[float, float, float] | None = None
    label: str = ""


def lay_out(parts: Sequence[Part], gap: float | None = None) -> list[Part]:
    """The parts with their sigma offsets o_{k+1} = o_k + L_k + gap (default gap: the longest
    rod, so that sigma ranges are far apart compared with any tolerance)."""
    g = max(p.length for p in parts) if gap is None else float(gap)
    out, o = [], 0.0
    for p in parts:
        out.append(dataclasses.replace(p, offset=o))
        o += p.length + g
    return out


class _PiecewiseCurve:
    """The curve side of :class:`PiecewiseTriad` (what the single-rod code reads of a curve)."""

    def __init__(self, triad: PiecewiseTriad):
        self._t = triad

    @property
    def length(self) -> float:
        p = self._t.parts[-1]
        return p.offset + p.length

    def position(self, sigma):
        return self._t._per_part(sigma, lambda part, s: part.triad.curve.position(s), 3)

    def tangent(self, sigma):
        """The unit tangent of the rod at each sigma (at a shared vertex: the part's that
        :meth:`PiecewiseTriad._per_part` picks)."""
        return self._t._per_part(sigma, lambda part, s: part.triad.curve.tangent(s), 3)

    @property
    def planar_normal(self):
        """The normal of the one plane holding every rod, or None."""
        n = None
        pts = []
        for p in self._t.parts:
            m = p.triad.curve.planar_normal
            if m is None:
                return None
            m = np.asarray(m, float) / np.linalg.norm(m)
            if n is None:
                n = m
            elif abs(abs(n @ m) - 1) > 1e-12:
                return None
            pts.append(p.triad.curve.position(np.linspace(0, p.length, 5)))
        X = np.concatenate(pts)
        scale = max(float(np.abs(X).max()), self.length, 1e-300)
        if np.ptp(X @ n) > 1e-12 * scale:
            return None
        return n


class PiecewiseTriad:
    """The reference triad of a structure on the parameter sigma (module docstring): part k's
    :class:`~rodfem.geometry.ReferenceTriad` for sigma in [o_k, o_k + L_k]."""

    def __init__(self, parts: Sequence[Part]):
        self.parts = tuple(parts)
        self.curve = _PiecewiseCurve(self)
        tw = [abs(p.triad.twist0) + abs(p.triad.twist1) for p in self.parts]
        # the planar check reads these: zero only if no rod is pretwisted
        self.twist0 = float(max(tw))
        self.twist1 = float(max(tw))
        self._starts = np.array([p.offset for p in self.parts])

    def part_index(self, sigma) -> np.ndarray:
        """Index of the part each sigma belongs to (the last part whose offset is <= sigma)."""
        sig = np.atleast_1d(np.asarray(sigma, float))
        tol = 1e-12 * max(self.curve.length, 1.0)
        return np.clip(np.searchsorted(self._starts, sig + tol, side="right") - 1, 0,
                       len(self.parts) - 1)

    def _per_part(self, sigma, fn, *shape):
        sig = np.atleast_1d(np.asarray(sigma, float))
        k = self.part_index(sig)
        out = np.empty(sig.shape + tuple(shape))
        for i in np.unique(k):
            sel = k == i
            p = self.parts[i]
            s = np.clip(sig[sel] - p.offset, 0.0, p.length)
            out[sel] = fn(p, s)
        return out

    def frame(self, sigma) -> np.ndarray:
        return self._per_part(sigma, lambda p, s: p.triad.frame(s), 3, 3)

    def intrinsic_curvature(self, sigma) -> np.ndarray:
        return self._per_part(sigma, lambda p, s: p.triad.intrinsic_curvature(s), 3)

    def start_frames(self) -> list[np.ndarray]:
        """The reference triad at the start of every part (the planar check reads them)."""
        return [p.triad.frame(np.array([0.0]))[0] for p in self.parts]


@lean.dataclass
class StructureMesh(RodMesh):
    """A :class:`~rodfem.geometry.RodMesh` of several rods (module docstring).

    Beyond the single rod's fields (``vertex_s`` holds the canonical sigma of each local
    vertex, ``cell_sign`` the orientation of each local cell along its own rod):

    Attributes:
        parts: the rods, with their offsets.
        joints: the joints, as (canonical sigma, :class:`JointSpec`).
        cell_part: part index of each local cell (owned and ghost).
        cell_sigma: sigma of each local cell's geometry nodes in the cell's own rod (ncells,
            degree + 1), in the order of ``mesh.geometry.dofmap``.
        sigma_original: canonical sigma of every original node.
        point_cell: original vertex index -> (original cell index, position 0 or 1 of the
            vertex in that cell's input node list): the one cell that carries the point terms
            of that vertex (:mod:`rodfem.structures.points`).
        cell_tags: every local cell tagged with its original index + 1 (the subdomain data of
            every cell integral of the structure).
    """

    parts: tuple = ()
    joints: tuple = ()
    cell_part: np.ndarray | None = None
    cell_sigma: np.ndarray | None = None
    sigma_original: np.ndarray | None = None
    n_vertices: int = 0
    cell_tags: object = None
    #: hinges and ball joints: rodfem.structures.joints.Releases (None: every joint rigid)
    releases: object = None
    point_cell: dict = dataclasses.field(default_factory=dict)
    scale_length: float = 1.0

    def sigma(self, part: int, s: float) -> float:
        """The canonical sigma of arc length s on part ``part`` (a joint's shared vertex has
        one sigma whichever rod names it)."""
        p = self.parts[part]
        tol = 1e-9 * max(p.length, 1e-300)
        for sig, js in self.joints:
            for k, se in js.ends:
                if k == part and abs(se - s) <= tol:
                    return sig
        return p.offset + float(s)

    def node_sigma(self, V) -> np.ndarray:
        """Canonical sigma of the nodes of a Lagrange space V of the mesh's degree (owned and
        ghost nodes, in V's order; blocked spaces: one value per node)."""
        mesh = self.mesh
        dm = mesh.geometry.dofmap
        orig = np.asarray(mesh.geometry.input_global_indices, dtype=np.int64)
        bs = V.dofmap.index_map_bs
        n = V.dofmap.index_map.size_local + V.dofmap.index_map.num_ghosts
        out = np.full(n, np.nan)
        cd = V.dofmap.list
        if cd.shape[1] != dm.shape[1]:
            raise ValueError("node_sigma needs a Lagrange space of the mesh's degree")
        out[cd.reshape(-1)] = self.sigma_original[orig[dm.reshape(-1)]]
        assert np.isfinite(out).all() and bs >= 1
        return out

    def part_of_sigma(self, sigma) -> np.ndarray:
        return self.triad.part_index(sigma)

    def original_vertex(self, sigma: float) -> int:
        """The original index of the vertex at canonical sigma (every rank knows it)."""
        sv = self.sigma_original[:self.n_vertices]
        i = int(np.argmin(np.abs(sv - sigma)))
        if abs(sv[i] - sigma) > 1e-9 * max(self.length, 1.0):
            raise ValueError(f"no vertex at sigma = {sigma:g}")
        return i


def part_breaks(part: Part, points: Sequence[float]) -> np.ndarray:
    """Vertex arc lengths of one rod: equal elements, interior ``points`` moved onto the nearest
    vertex (as :func:`rodfem.geometry.build_rod_mesh`)."""
    n, L = int(part.elements), part.length
    sv = np.linspace(0.0, L, n + 1)
    for b in sorted({float(x) for x in points}):
        if 0.0 < b < L:
            i = int(np.argmin(np.abs(sv - b)))
            if 0 < i < n:
                sv[i] = b
    if np.any(np.diff(sv) <= 0):
        raise GeometryError(f"rod {part.name}: elements = {n} is too small for the points where "
                            "loads, supports and joints act; increase its elements")
    return sv


def _structure_input(parts, joints, degree, breaks):
    """The mesh in input numbering (the same on every rank): node sigma, positions, cells."""
    import basix.ufl
    p = int(degree)
    sv = [part_breaks(pt, breaks.get(k, ())) for k, pt in enumerate(parts)]
    # vertices: (part, j) -> global id, merged at joints
    base = np.cumsum([0] + [len(s) for s in sv])
    parent = list(range(int(base[-1])))

    def find(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    first_ids = []
    for js in joints:
        ids = []
        for k, s in js.ends:
            j = int(np.argmin(np.abs(sv[k] - s)))
            if abs(sv[k][j] - s) > 1e-9 * max(parts[k].length, 1e-300):
                raise GeometryError(f"joint {js.label}: rod {parts[k].name} has no vertex at s = "
                                    f"{s:g}")
            ids.append(int(base[k] + j))
        root = find(ids[0])
        for i in ids[1:]:
            r = find(i)
            if r != root:
                parent[r] = root
        first_ids.append(ids[0])
    nraw = int(base[-1])
    roots = np.array([find(i) for i in range(nraw)])
    uniq, vid = np.unique(roots, return_inverse=True)  # compact vertex ids
    nv = uniq.size
    sigma_v = np.empty(nv)
    x_v = np.empty((nv, 3))
    for k, pt in enumerate(parts):
        ids = vid[base[k]:base[k + 1]]
        sig = pt.offset + sv[k]
        X = pt.triad.curve.position(sv[k])
        # a merged vertex takes the sigma and position of its representative (the root)
        own = roots[base[k]:base[k + 1]] == np.arange(base[k], base[k + 1])
        sigma_v[ids[own]] = sig[own]
        x_v[ids[own]] = X[own]
    joint_sigma = [float(sigma_v[vid[i]]) for i in first_ids]
    xi = basix.ufl.element("Lagrange", "interval", p).basix_element.points[:, 0]
    interior = xi[2:]
    cells, cell_part, cell_sig, sig_nodes, x_nodes = [], [], [], [sigma_v], [x_v]
    nxt = nv
    for k, pt in enumerate(parts):
        s = sv[k]
        n = s.size - 1
        ids = vid[base[k]:base[k + 1]]
        c = np.empty((n, p + 1), dtype=np.int64)
        cs = np.empty((n, p + 1))
        c[:, 0], c[:, 1] = ids[:-1], ids[1:]
        cs[:, 0], cs[:, 1] = pt.offset + s[:-1], pt.offset + s[1:]
        for i, x in enumerate(interior):
            si = s[:-1] + x * np.diff(s)
            c[:, 2 + i] = nxt + np.arange(n)
            cs[:, 2 + i] = pt.offset + si
            sig_nodes.append(pt.offset + si)
            x_nodes.append(pt.triad.curve.position(si))
            nxt += n
        cells.append(c)
        cell_part.append(np.full(n, k, dtype=np.int32))
        cell_sig.append(cs)
    return (np.concatenate(cells), np.concatenate(cell_part), np.concatenate(cell_sig),
            np.concatenate(sig_nodes), np.concatenate(x_nodes), nv, joint_sigma)


def build_structure_mesh(parts: Sequence[Part], joints: Sequence[JointSpec], degree: int,
                         comm=None, breaks: dict | None = None) -> StructureMesh:
    """One interval mesh of all parts (module docstring); ``breaks``: part index -> arc lengths
    where vertices must be (loads, supports, joints). Nodes are created on rank 0."""
    from mpi4py import MPI

    import basix.ufl
    import dolfinx
    import ufl

    comm = MPI.COMM_WORLD if comm is None else comm
    parts = list(parts)
    breaks = dict(breaks or {})
    for js in joints:  # joints need vertices
        for k, s in js.ends:
            breaks.setdefault(k, [])
            breaks[k] = list(breaks[k]) + [s]
    cells, cell_part, cell_sig, sig_all, x_all, nv, joint_sigma = _structure_input(
        parts, joints, degree, breaks)
    # the cell that carries each vertex's point terms: the first input cell holding it
    point_cell = {}
    for ic in range(cells.shape[0]):
        for side in (0, 1):
            point_cell.setdefault(int(cells[ic, side]), (ic, side))
    p = int(degree)
    domain = ufl.Mesh(basix.ufl.element("Lagrange", "interval", p, shape=(3,)))
    part_fn = _joint_partitioner()
    if comm.rank == 0:
        mesh = dolfinx.mesh.create_mesh(comm, cells, x_all, domain, partitioner=part_fn)
    else:
        mesh = dolfinx.mesh.create_mesh(comm, np.empty((0, p + 1), dtype=np.int64),
                                        np.empty((0, 3)), domain, partitioner=part_fn)
    mesh.topology.create_connectivity(0, 1)
    mesh.topology.create_connectivity(1, 0)
    mesh.topology.create_connectivity(1, 1)
    tdim = 1
    nc = mesh.topology.index_map(tdim).size_local + mesh.topology.index_map(tdim).num_ghosts
    oc = np.asarray(mesh.topology.original_cell_index, dtype=np.int64)[:nc]
    orig = np.asarray(mesh.geometry.input_global_indices, dtype=np.int64)
    dm = mesh.geometry.dofmap
    lc_sig = np.empty((nc, p + 1))
    for c in range(nc):
        ic = oc[c]
        nodes = cells[ic]
        o = orig[dm[c]]
        pos = np.array([int(np.flatnonzero(nodes == oo)[0]) for oo in o])
        lc_sig[c] = cell_sig[ic][pos]
    sign = np.where(lc_sig[:, 1] > lc_sig[:, 0], 1.0, -1.0)
    nvl = mesh.topology.index_map(0).size_local + mesh.topology.index_map(0).num_ghosts
    g_of_v = dolfinx.mesh.entities_to_geometry(mesh, 0, np.arange(nvl, dtype=np.int32)).reshape(-1)
    vertex_s = sig_all[orig[g_of_v]]
    # every local cell tagged by its original index + 1: the one set of cell tags of every
    # form of the structure (rodfem.structures.points)
    cell_tags = dolfinx.mesh.meshtags(mesh, 1, np.arange(nc, dtype=np.int32),
                                      (oc + 1).astype(np.int32))
    triad = PiecewiseTriad(parts)
    js_sig = tuple((float(s), j) for s, j in zip(joint_sigma, joints))
    sm = StructureMesh(mesh=mesh, degree=p, triad=triad, s_vertices=sig_all[:nv],
                         vertex_s=vertex_s, cell_sign=sign, parts=tuple(parts), joints=js_sig,
                         cell_part=cell_part[oc], cell_sigma=lc_sig, sigma_original=sig_all,
                         n_vertices=int(nv), point_cell=point_cell, cell_tags=cell_tags,
                         scale_length=float(max(pt.length for pt in parts)))
    if any(j.kind != "rigid" for j in joints):  # rotation channels, joint multipliers
        from rodfem.structures.joints import Releases, assign_channels, constraints_of
        groups, verts = _vertex_classes(js_sig, len(parts))
        channel, ties = assign_channels(len(parts), groups)
        sm.releases = Releases(sm, channel, constraints_of(sm, verts, channel, ties))
    return sm


def _joint_partitioner():
    """A cell partitioner that keeps every cell around a vertex of three or more cells on one
    rank, and ghosts across shared vertices.

    dolfinx 0.9 finds the vertices a rank shares with others from the facets that appear once
    among its cells; a vertex of three cells split two and one between ranks appears twice on
    one of them and is taken for an interior vertex there, so the rank duplicates it and the
    rods come apart (measured: a star of three rods had 14 vertices on two ranks, 13 on one).
    Here the cells of such a vertex all go to the rank the graph partitioner gave the first of
    them, and each cell is ghosted on the ranks that own a cell sharing one of its vertices
    (what ``GhostMode.shared_facet`` does for two cells).
    """
    import dolfinx
    import dolfinx.graph
    base = dolfinx.mesh.create_cell_partitioner(dolfinx.mesh.GhostMode.none)

    def partition(comm, nparts, cell_types, cells):
        d = base(comm, nparts, cell_types, cells)
        cv = np.asarray(cells[0]).reshape(-1, 2)
        owner = np.asarray(d.array)[np.asarray(d.offsets)[:-1]].astype(np.int32).copy()
        v2c: dict[int, list[int]] = {}
        for i, (a, b) in enumerate(cv):
            v2c.setdefault(int(a), []).append(i)
            v2c.setdefault(int(b), []).append(i)
        changed = True
        while changed:  # a cell between two branches joins both groups
            changed = False
            for cs in v2c.values():
                if len(cs) >= 3 and np.any(owner[cs] != owner[cs[0]]):
                    owner[cs] = owner[cs[0]]
                    changed = True
        dest, off = [], [0]
        for i, (a, b) in enumerate(cv):
            ghosts = {int(owner[j]) for j in v2c[int(a)] + v2c[int(b)]} - {int(owner[i])}
            dest += [int(owner[i]), *sorted(ghosts)]
            off.append(len(dest))
        return dolfinx.graph.adjacencylist(np.asarray(dest, dtype=np.int32),
                                           np.asarray(off, dtype=np.int32))
    return partition


def _vertex_classes(joints, n_parts):
    """Per joint vertex (joints at one sigma are one vertex): the classes of parts joined
    rigidly there, and (sigma, joints) of each vertex."""
    by_sigma: dict[float, list] = {}
    for sig, js in joints:
        key = next((k for k in by_sigma if abs(k - sig) <= 1e-12 * max(abs(k), 1.0)), sig)
        by_sigma.setdefault(key, []).append(js)
    groups, verts = [], []
    for sig, jl in by_sigma.items():
        parts = sorted({k for js in jl for k, _ in js.ends})
        parent = {k: k for k in parts}

        def find(a, parent=parent):
            while parent[a] != a:
                a = parent[a]
            return a
        for js in jl:
            if js.kind == "rigid":
                ks = [k for k, _ in js.ends]
                for k in ks[1:]:
                    ra, rb = find(ks[0]), find(k)
                    if ra != rb:
                        parent[rb] = ra
        classes: dict[int, list] = {}
        for k in parts:
            classes.setdefault(find(k), []).append(k)
        groups.append(list(classes.values()))
        verts.append((sig, jl))
    return groups, verts


# -- corners of a points centreline --------------------------------------------------------------
def corner_indices(points, threshold: float = CORNER_DEGREES,
                   ratio: float = CORNER_RATIO) -> list[tuple[int, float]]:
    """(index, turning angle in degrees) of the corners of a polyline (module docstring)."""
    P = np.asarray(points, float)
    if P.shape[0] < 3:
        return []
    ch = np.diff(P, axis=0)
    h = np.linalg.norm(ch, axis=1)
    t = ch / np.maximum(h, 1e-300)[:, None]
    cosang = np.clip(np.einsum("ij,ij->i", t[:-1], t[1:]), -1.0, 1.0)
    ang = np.degrees(np.arccos(cosang))  # at interior points 1 .. n-2
    kappa = ang / (0.5 * (h[:-1] + h[1:]))
    out = []
    for j, a in enumerate(ang):
        if a <= threshold:
            continue
        nb = [kappa[i] for i in (j - 1, j + 1) if 0 <= i < ang.size]
        ref = max(nb) if nb else 0.0
        if kappa[j] > ratio * ref:
            out.append((j + 1, float(a)))
    return out


def split_at_corners(points, d1=None, twist: tuple[float, float] = (0.0, 0.0),
                     corners: Sequence[int] = ()) -> list[ReferenceTriad]:
    """The reference triads of the splines between corners of a points centreline.

    Each segment is a :class:`~rodfem.geometry.PointsCurve` (C2 spline with the parallel
    frame) through its points; the section axis d1 crosses a corner by the smallest rotation
    that takes the incoming tangent to the outgoing one (the parallel transport of the
    polyline), so the section is continuous through the joint. ``twist`` (radians, start and
    end of the whole centreline) stays linear in the total arc length.
    """
    P = np.asarray(points, float)
    cuts = [0, *sorted(int(c) for c in corners), P.shape[0] - 1]
    curves = []
    d = d1
    for a, b in zip(cuts[:-1], cuts[1:]):
        c = PointsCurve(P[a:b + 1], d1=d)
        curves.append(c)
        F_end = c.triad(np.array([c.length]))[0]
        if b < P.shape[0] - 1:
            t_out = P[b + 1] - P[b]
            t_out = t_out / np.linalg.norm(t_out)
            d = _transport(F_end[:, 0], F_end[:, 2], t_out)
    total = sum(c.length for c in curves)
    out, s0 = [], 0.0
    for c in curves:
        f0 = twist[0] + (twist[1] - twist[0]) * s0 / total
        s0 += c.length
        f1 = twist[0] + (twist[1] - twist[0]) * s0 / total
        out.append(ReferenceTriad(c, f0, f1))
    return out


def _transport(d1, t_in, t_out) -> np.ndarray:
    """d1 turned by the smallest rotation taking the unit tangent t_in to t_out."""
    ax = np.cross(t_in, t_out)
    sn = np.linalg.norm(ax)
    ang = float(np.arctan2(sn, float(t_in @ t_out)))
    if sn < 1e-14:
        if ang > 1.0:
            raise GeometryError("a points centreline folds back on itself (a corner of 180 "
                                "degrees)")
        return d1
    R = rotation_matrix(ax / sn, ang)
    return np.asarray(R @ d1).reshape(3)


def check_corners(rod, key: str) -> list[int]:
    """Corner indices of a scene rod's ``points`` centreline (none for other kinds); a corner
    without ``corners: true`` is refused, naming the point."""
    from rodfem.errors import SceneError
    from rodfem.schema.scene import PointsLine
    c = rod.centerline
    if not isinstance(c, PointsLine):
        return []
    found = corner_indices(c.points)
    if found and not c.corners:
        j, a = found[0]
        p = [float(x) for x in c.points[j]]
        raise SceneError(f"{key}.centerline.points[{j}] = {p} is a corner (the polyline turns "
                         f"by {a:.3g} degrees there): give corners: true to keep it as a rigid "
                         "joint, or points along a smooth curve (a spline would round it off)")
    return [j for j, _ in found]
