"""The section's cells gathered on one rank, with the exact geometry of their (curved) maps:
what the design properties (:mod:`.design`), the pictures and the results' ``plot()`` read.

:func:`gather_cells` collects every owned cell's geometry nodes (and the exterior facets'
nodes) on rank 0, in the coordinate element's node order, with the cells' material tags and
the global node numbers (so that connected parts and boundary loops can be found). On it:

* :func:`cell_moments` integrates 1, x1, x2 over every cell with a Gauss rule on the
  isoparametric map (exact for the polynomial Jacobians of P1-P3 cells);
* :func:`sub_triangles` splits every cell into straight triangles through a lattice of its
  reference cell mapped to the section (order ``k``: k^2 per triangle, 2 k^2 per quadrilateral);
  on curved cells they are a chordal approximation, used only where a cut line crosses a cell;
* :func:`facet_points` samples the exterior facets along their curves and
  :func:`facet_lengths` integrates their lengths (Gauss-Legendre on the Lagrange curve).
"""

from __future__ import annotations

import basix
import dolfinx

import numpy as np

from crosssections.lean import dataclass

__all__ = ["GatheredCells", "gather_cells", "cell_moments", "sub_triangles", "facet_points",
           "facet_lengths", "components"]


@dataclass(frozen=True)
class GatheredCells:
    """Every cell of a section mesh, on one rank (analysis coordinates).

    Attributes:
        nodes: (n_cells, n_nodes, 2) the geometry nodes of each cell (basix order).
        node_ids: (n_cells, n_nodes) their global (input) numbers.
        tags: (n_cells,) the cells' material tags.
        cell: basix cell type (triangle or quadrilateral).
        degree, variant: the coordinate element's degree and Lagrange variant.
        facets: (n_facets, n_fnodes, 2) the nodes of the exterior facets (ends first).
        facet_ids: (n_facets, n_fnodes) their global numbers.
    """

    nodes: np.ndarray
    node_ids: np.ndarray
    tags: np.ndarray
    cell: basix.CellType
    degree: int
    variant: int
    facets: np.ndarray
    facet_ids: np.ndarray

    def element(self) -> basix.finite_element.FiniteElement:
        return basix.create_element(basix.ElementFamily.P, self.cell, self.degree,
                                    basix.LagrangeVariant(self.variant))


def gather_cells(smesh, cell_tags: np.ndarray) -> GatheredCells | None:
    """Gather the mesh of ``smesh`` (a :class:`~crosssections.mesh.SectionMesh`) on rank 0
    (collective); None on the other ranks. ``cell_tags``: the tag of every local cell."""
    mesh = smesh.mesh
    comm = mesh.comm
    tdim = mesh.topology.dim
    nloc = mesh.topology.index_map(tdim).size_local
    dm = mesh.geometry.dofmap[:nloc]
    x = mesh.geometry.x[:, :2]
    gidx = np.asarray(mesh.geometry.input_global_indices, dtype=np.int64)
    mesh.topology.create_connectivity(tdim - 1, tdim)
    facets = dolfinx.mesh.exterior_facet_indices(mesh.topology)
    fg = (dolfinx.mesh.entities_to_geometry(mesh, tdim - 1, facets, False) if len(facets)
          else np.zeros((0, mesh.geometry.cmap.degree + 1), dtype=np.int32))
    mine = (x[dm], gidx[dm], np.asarray(cell_tags[:nloc]), x[fg], gidx[fg])
    allp = comm.gather(mine, root=0)
    if comm.rank != 0:
        return None
    cat = [np.concatenate([p[k] for p in allp]) for k in range(5)]
    cm = mesh.geometry.cmap
    return GatheredCells(nodes=cat[0], node_ids=cat[1], tags=cat[2], cell=mesh.basix_cell(),
                         degree=int(cm.degree), variant=int(cm.variant), facets=cat[3],
                         facet_ids=cat[4])


def cell_moments(g: GatheredCells) -> tuple[np.ndarray, np.ndarray]:
    """(areas (n,), first moments (n, 2) = int x dA) of every cell, on the curved map."""
    el = g.element()
    pts, wts = basix.make_quadrature(g.cell, 2 * g.degree + 2)
    tab = el.tabulate(1, pts)  # (3, q, ndofs, 1)
    N, dN = tab[0, :, :, 0], tab[1:, :, :, 0]  # (q, nd), (2, q, nd)
    X = np.einsum("qd,cdi->cqi", N, g.nodes)
    J = np.einsum("rqd,cdi->cqir", dN, g.nodes)  # J[c, q, i, r] = dx_i / dX_r
    det = np.abs(J[..., 0, 0] * J[..., 1, 1] - J[..., 0, 1] * J[..., 1, 0])
    w = det * wts[None, :]
    return w.sum(axis=1), np.einsum("cq,cqi->ci", w, X)


def _lattice(cell: basix.CellType, k: int) -> tuple[np.ndarray, np.ndarray]:
    """Points of an order-k lattice of the reference cell and its triangles."""
    if cell == basix.CellType.triangle:
        idx = {}
        pts = []
        for j in range(k + 1):
            for i in range(k + 1 - j):
                idx[i, j] = len(pts)
                pts.append((i / k, j / k))
        tris = []
        for j in range(k):
            for i in range(k - j):
                tris.append((idx[i, j], idx[i + 1, j], idx[i, j + 1]))
                if i + j < k - 1:
                    tris.append((idx[i + 1, j], idx[i + 1, j + 1], idx[i, j + 1]))
    else:
        idx = {(i, j): j * (k + 1) + i for j in range(k + 1) for i in range(k + 1)}
        pts = [(i / k, j / k) for j in range(k + 1) for i in range(k + 1)]
        tris = []
        for j in range(k):
            for i in range(k):
                a, b, c, d = idx[i, j], idx[i + 1, j], idx[i + 1, j + 1], idx[i, j + 1]
                tris += [(a, b, c), (a, c, d)]
    return np.array(pts, dtype=float), np.array(tris, dtype=np.int64)


def sub_triangles(g: GatheredCells, k: int | None = None,
                  cells: np.ndarray | None = None) -> np.ndarray:
    """(n_cells, n_sub, 3, 2): straight triangles through an order-``k`` lattice of each cell
    (default: the geometry degree, so that a straight P2 cell gives its 4 node triangles)."""
    k = k or g.degree
    pts, tris = _lattice(g.cell, k)
    N = g.element().tabulate(0, pts)[0, :, :, 0]
    nodes = g.nodes if cells is None else g.nodes[cells]
    X = np.einsum("pd,cdi->cpi", N, nodes)
    return X[:, tris]


def facet_points(g: GatheredCells, n: int = 17) -> np.ndarray:
    """(n_facets, n, 2): points along every exterior facet's curve."""
    t = np.linspace(0.0, 1.0, n)
    return np.einsum("pd,fdi->fpi", _facet_basis(g.degree, t), g.facets)


def facet_lengths(g: GatheredCells) -> np.ndarray:
    """The length of every exterior facet (Gauss-Legendre on its Lagrange curve)."""
    t, w = np.polynomial.legendre.leggauss(max(2, 2 * g.degree))
    t, w = 0.5 * (t + 1.0), 0.5 * w
    dB = _facet_basis(g.degree, t, derivative=True)
    d = np.einsum("pd,fdi->fpi", dB, g.facets)
    return (np.sqrt((d**2).sum(axis=-1)) * w[None, :]).sum(axis=1)


def _facet_basis(degree: int, t: np.ndarray, derivative: bool = False) -> np.ndarray:
    """Lagrange basis on [0, 1] with the nodes in dolfinx's facet order: the two ends, then
    the interior nodes (equispaced)."""
    nodes = np.r_[0.0, 1.0, np.linspace(0.0, 1.0, degree + 1)[1:-1]]
    out = np.empty((len(t), len(nodes)))
    for j, xj in enumerate(nodes):
        others = np.delete(nodes, j)
        den = np.prod(xj - others)
        if not derivative:
            out[:, j] = np.prod(t[:, None] - others[None, :], axis=1) / den
        else:
            s = np.zeros(len(t))
            for m in range(len(others)):
                rest = np.delete(others, m)
                s += np.prod(t[:, None] - rest[None, :], axis=1) if len(rest) else 1.0
            out[:, j] = s / den
    return out


def components(g: GatheredCells) -> tuple[np.ndarray, np.ndarray]:
    """The connected part of every cell and of every exterior facet (parts numbered 0, 1, ...
    by their lowest node number, as :func:`crosssections.mesh.connected_parts` numbers them)."""
    from crosssections.mesh import _components

    ids = np.unique(g.node_ids)
    pos = np.searchsorted(ids, g.node_ids)
    _, labels = _components(pos, len(ids))
    first = {}
    for lab, node in zip(labels[pos[:, 0]], ids[pos[:, 0]]):
        first[lab] = min(first.get(lab, node), node)
    order = {lab: k for k, lab in enumerate(sorted(first, key=first.get))}
    relabel = np.array([order[lab] for lab in range(len(order))])
    cells = relabel[labels[pos[:, 0]]]
    facets = relabel[labels[np.searchsorted(ids, g.facet_ids[:, 0])]] if len(g.facet_ids) \
        else np.zeros(0, dtype=np.int64)
    return cells, facets
