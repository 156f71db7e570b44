"""Pictures of a section drawn with matplotlib: the section with its centres and principal axes,
and fields (warping, stresses) with colour bars, units and the load case.

* :func:`section_axes`: the cells coloured by material (a legend outside the drawing, never
  clipped), the outline, cell edges only when cells are large enough on the picture to read
  (about 8 pixels or more; thin and light), the centroid, the elastic centroid, the shear
  centre and the principal axes through the elastic centroid, axes in the spec's axes and
  units, the section's name as title. ``SectionResults.plot()`` draws this.
* :func:`field_axes`: a scalar field of a Lagrange or DG space on the sub-triangles of its
  nodes (P2: four per cell), diverging colours centred on zero for signed fields, a colour
  bar labelled with the quantity and its unit, the outline on top.
* :func:`save`: a figure to PNG (tight, so legends and colour bars are kept whole).

Coordinates: the analysis mesh plus the section's offset (:mod:`crosssections.frame`), so
every picture is in the spec's axes. Matplotlib's Agg backend draws without a display.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from crosssections.lean import dataclass

__all__ = ["SectionDrawing", "section_axes", "field_axes", "plies_axes", "save", "COLORS",
           "axis_label", "function_triangles"]

#: material colours (colour-blind friendly, from seaborn's "deep"), in the spec's order
COLORS = ("#4c72b0", "#dd8452", "#55a868", "#c44e52", "#8172b3", "#937860", "#da8bc3",
          "#8c8c8c", "#ccb974", "#64b5cd")
_EDGE_PIXELS = 8.0


@dataclass(frozen=True)
class SectionDrawing:
    """What a picture of a section needs (rank 0).

    Attributes:
        cells: the gathered cells (:class:`~crosssections.analysis.cellgeometry.GatheredCells`,
            analysis coordinates).
        tag_material: cell tag -> material name.
        materials: the spec's material names, in order (colours).
        offset: add to the analysis coordinates to get the spec's.
        name: the section's name (title).
        units: the spec's units (labels), or None.
    """

    cells: Any
    tag_material: dict
    materials: tuple[str, ...]
    offset: np.ndarray
    name: str = ""
    units: Any = None

    def triangles(self, k: int | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(straight sub-triangles (n, 3, 2) in the spec's axes, the tag of each)."""
        from crosssections.analysis.cellgeometry import sub_triangles

        T = sub_triangles(self.cells, k)
        tags = np.repeat(self.cells.tags, T.shape[1])
        return T.reshape(-1, 3, 2) + np.asarray(self.offset), tags

    def outline(self) -> np.ndarray:
        """(n, m, 2) points along every boundary facet, in the spec's axes."""
        from crosssections.analysis.cellgeometry import facet_points

        return facet_points(self.cells, 2 * self.cells.degree + 1) + np.asarray(self.offset)


def axis_label(axis: str, units: Any) -> str:
    from crosssections.units import label

    u = label("length", _units(units))
    return f"{axis} [{u}]" if u else f"{axis} (spec units)"


def _units(units: Any):
    from crosssections.units import Units

    return units if isinstance(units, Units) else None


def _new_axes(ax, drawing: SectionDrawing | None = None, aspect: float | None = None):
    """``ax``, or the Axes of a new figure shaped like the section (the Agg backend when no
    display is set)."""
    if ax is not None:
        return ax
    import os

    import matplotlib

    if not os.environ.get("DISPLAY") and not os.environ.get("MPLBACKEND"):
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    size = (8.0, 6.0)
    if drawing is not None or aspect is not None:
        if aspect is None:
            P = drawing.cells.nodes.reshape(-1, 2)
            w, h = np.ptp(P, axis=0)
            aspect = float(h / w) if w > 0 else 1.0
        size = (8.0, float(np.clip(6.4 * aspect + 1.6, 3.6, 8.0)))
    _, ax = plt.subplots(figsize=size, dpi=120)
    return ax


def _frame(ax, drawing: SectionDrawing, title: str) -> None:
    ax.set_aspect("equal")
    ax.set_xlabel(axis_label("s1", drawing.units))
    ax.set_ylabel(axis_label("s2", drawing.units))
    ax.set_title(title)
    ax.grid(True, color="#dddddd", linewidth=0.5, zorder=0)
    ax.set_axisbelow(True)


def _outline(ax, drawing: SectionDrawing, **kw) -> None:
    from matplotlib.collections import LineCollection

    P = drawing.outline()
    ax.add_collection(LineCollection(P, colors=kw.get("color", "black"),
                                     linewidths=kw.get("linewidth", 0.8), zorder=3))


def _extent(T: np.ndarray) -> float:
    P = T.reshape(-1, 2)
    return float(np.max(P.max(axis=0) - P.min(axis=0))) or 1.0


def _edges_visible(ax, T: np.ndarray, ncells: int) -> bool:
    """Cells large enough on the picture to show their edges (about 8 pixels or more)."""
    fig = ax.figure
    w_px = fig.get_figwidth() * fig.dpi * ax.get_position().width
    P = T.reshape(-1, 2)
    span = P.max(axis=0) - P.min(axis=0)
    u, v = T[:, 1] - T[:, 0], T[:, 2] - T[:, 0]
    area = float(0.5 * np.abs(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]).sum())
    h = math.sqrt(2.0 * area / max(ncells, 1))
    return h * w_px / max(float(span.max()), 1e-300) >= _EDGE_PIXELS


def section_axes(drawing: SectionDrawing, d: dict, ax=None, *, mesh: bool | None = None):
    """The section, its materials, centres and principal axes (module docstring); returns the
    Axes. ``d``: the calculator's JSON of the section (for the centres); ``mesh``: draw the
    cell edges (None: when they are large enough to read)."""
    from matplotlib.collections import PolyCollection
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    ax = _new_axes(ax, drawing)
    T, tags = drawing.triangles()
    names = list(drawing.materials)
    mat = np.array([names.index(drawing.tag_material[int(t)]) for t in tags])
    colors = np.array([COLORS[i % len(COLORS)] for i in mat])
    _frame(ax, drawing, drawing.name or "section")
    ax.add_collection(PolyCollection(T, facecolors=colors, edgecolors="face", linewidths=0.2,
                                     zorder=1))
    ax.autoscale_view()
    ncells = len(drawing.cells.tags)
    if mesh or (mesh is None and _edges_visible(ax, T, ncells)):
        from matplotlib.collections import LineCollection

        edges = _cell_edges(drawing)  # curved: through each cell's lattice
        ax.add_collection(LineCollection(edges, colors="#202020", linewidths=0.3, alpha=0.6,
                                         zorder=2))
    _outline(ax, drawing)
    handles = [Patch(facecolor=COLORS[names.index(m) % len(COLORS)], label=m)
               for m in names if m in set(drawing.tag_material.values())]
    L = _extent(T)
    marks = [("centroid", "centroid", dict(marker="x", color="black", ms=9, mew=2)),
             ("elastic_centroid", "elastic centroid", dict(marker="o", mfc="white",
                                                           mec="black", ms=8, mew=1.5)),
             ("shear_center", "shear centre", dict(marker="^", mfc="#ffd700", mec="black",
                                                   ms=9, mew=1.2)),
             ("mass_centroid", "mass centroid", dict(marker="s", mfc="none", mec="#555555",
                                                     ms=8, mew=1.0))]
    e = d.get("elastic_centroid")
    angle = d.get("principal_angle")
    if e is not None and angle is not None:
        P = T.reshape(-1, 2) - np.asarray(e)
        for k, (name, ls) in enumerate((("p1", "--"), ("p2", ":"))):
            a = angle + k * math.pi / 2
            u = np.array([math.cos(a), math.sin(a)])
            u = u * min(1.08 * float(np.abs(P @ u).max()), 0.6 * L)
            ax.plot([e[0] - u[0], e[0] + u[0]], [e[1] - u[1], e[1] + u[1]], ls, color="#b22222",
                    linewidth=1.2, zorder=4)
            ax.annotate(name, (e[0] + u[0], e[1] + u[1]), color="#b22222", fontsize=9,
                        xytext=(3, 3), textcoords="offset points", zorder=5)
        handles.append(Line2D([], [], color="#b22222", ls="--",
                              label=f"principal axes ({round(math.degrees(angle), 2) + 0.0:g}°)"))
    for key, label, style in marks:
        p = d.get(key)
        if p is None or (key == "mass_centroid" and not d.get("mass_per_length")):
            continue
        ax.plot([p[0]], [p[1]], linestyle="none", zorder=6, **style)
        handles.append(Line2D([], [], linestyle="none", label=label, **style))
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0,
              frameon=False, fontsize=9)
    ax.margins(0.06)
    return ax


def _cell_edges(drawing: SectionDrawing) -> np.ndarray:
    """Polylines of every cell's boundary (curved: through its lattice), spec axes."""
    from crosssections.analysis.cellgeometry import _lattice

    g = drawing.cells
    k = max(g.degree, 4)
    pts, _ = _lattice(g.cell, k)
    import basix

    N = g.element().tabulate(0, pts)[0, :, :, 0]
    X = np.einsum("pd,cdi->cpi", N, g.nodes) + np.asarray(drawing.offset)
    if g.cell == basix.CellType.triangle:
        e0 = sorted([i for i in range(len(pts)) if abs(pts[i, 1]) < 1e-12],
                    key=lambda i: pts[i, 0])
        e1 = sorted([i for i in range(len(pts)) if abs(pts[i].sum() - 1) < 1e-12],
                    key=lambda i: pts[i, 1])
        e2 = sorted([i for i in range(len(pts)) if abs(pts[i, 0]) < 1e-12],
                    key=lambda i: -pts[i, 1])
        ring = e0 + e1[1:] + e2[1:]
    else:
        e0 = sorted([i for i in range(len(pts)) if abs(pts[i, 1]) < 1e-12], key=lambda i: pts[i, 0])
        e1 = sorted([i for i in range(len(pts)) if abs(pts[i, 0] - 1) < 1e-12],
                    key=lambda i: pts[i, 1])
        e2 = sorted([i for i in range(len(pts)) if abs(pts[i, 1] - 1) < 1e-12],
                    key=lambda i: -pts[i, 0])
        e3 = sorted([i for i in range(len(pts)) if abs(pts[i, 0]) < 1e-12],
                    key=lambda i: -pts[i, 1])
        ring = e0 + e1[1:] + e2[1:] + e3[1:]
    return X[:, ring]


def _tag_boundaries(drawing: SectionDrawing) -> np.ndarray:
    """Segments (n, 2, 2) between cells of different tags (ply and region boundaries), from
    the cells' corners, in the spec's axes."""
    g = drawing.cells
    nc = 3 if g.nodes.shape[1] in (3, 6, 10) and g.cell.name == "triangle" else 4
    ids, X = g.node_ids[:, :nc], g.nodes[:, :nc] + np.asarray(drawing.offset)
    e = np.stack([np.c_[ids[:, i], ids[:, (i + 1) % nc]] for i in range(nc)], axis=1)
    P = np.stack([np.stack([X[:, i], X[:, (i + 1) % nc]], axis=1) for i in range(nc)], axis=1)
    e = np.sort(e.reshape(-1, 2), axis=1)
    P = P.reshape(-1, 2, 2)
    tags = np.repeat(g.tags, nc)
    order = np.lexsort((e[:, 1], e[:, 0]))
    e, P, tags = e[order], P[order], tags[order]
    same = np.all(e[1:] == e[:-1], axis=1)
    keep = np.zeros(len(e), dtype=bool)
    pair = np.flatnonzero(same)
    diff = pair[tags[pair] != tags[pair + 1]]
    keep[diff] = True
    return P[keep]


def function_triangles(f, component: int | None = None) -> tuple[np.ndarray, np.ndarray,
                                                                np.ndarray]:
    """(points (n, 2), triangles (m, 3), values (n,)) of a Lagrange or DG function (serial),
    its higher-order cells split at their nodes."""
    import dolfinx.plot

    V = f.function_space
    vals = f.x.array.real
    if component is not None:
        V0, dofs = V.sub(component).collapse()
        vals, V = vals[dofs], V0
    elif V.dofmap.index_map_bs > 1:
        raise ValueError("a vector field: give the component")
    topo, types, geom = dolfinx.plot.vtk_mesh(V)
    cells = _vtk_cells(topo, types)
    tris = np.vstack([c[:, s] for c, s in cells])
    return np.asarray(geom[:, :2]), tris.reshape(-1, 3), np.asarray(vals)


#: (VTK cell type or its family, nodes) -> sub-triangles through the nodes, VTK node order
_SPLIT = {
    ("triangle", 3): [(0, 1, 2)],
    ("triangle", 6): [(0, 3, 5), (3, 1, 4), (5, 4, 2), (3, 4, 5)],
    ("triangle", 10): [(0, 3, 8), (3, 4, 9), (3, 9, 8), (4, 1, 5), (4, 5, 9), (8, 9, 7),
                       (9, 5, 6), (9, 6, 7), (7, 6, 2)],
    ("quad", 4): [(0, 1, 2), (0, 2, 3)],
    ("quad", 9): [(0, 4, 8), (0, 8, 7), (4, 1, 5), (4, 5, 8), (8, 5, 2), (8, 2, 6), (7, 8, 6),
                  (7, 6, 3)],
}
#: VTK cell types: linear, quadratic and Lagrange triangles and quadrilaterals
VTK_FAMILY = {5: "triangle", 22: "triangle", 69: "triangle", 9: "quad", 28: "quad", 70: "quad"}


def _vtk_cells(topo: np.ndarray, types: np.ndarray):
    out, i = [], 0
    rows: dict[tuple[str, int], list] = {}
    for t in types:
        n = int(topo[i])
        fam = VTK_FAMILY.get(int(t))
        key = (fam, n) if (fam, n) in _SPLIT else (fam, 3 if fam == "triangle" else 4)
        if fam is None:
            raise ValueError(f"cannot draw VTK cells of type {t}")
        rows.setdefault(key, []).append(topo[i + 1:i + 1 + n])
        i += n + 1
    for key, r in rows.items():
        out.append((np.asarray(r), np.asarray(_SPLIT[key]).reshape(-1)))
    return out


def field_axes(drawing: SectionDrawing, f, *, label: str, dimension: str | None,
               title: str, component: int | None = None, signed: bool | None = None,
               cmap: str | None = None, ax=None):
    """A scalar field (module docstring) with its colour bar ``label [unit]``; returns the
    Axes."""
    import matplotlib.colors as mcolors
    import matplotlib.tri as mtri

    from crosssections.units import label as unit_label

    ax = _new_axes(ax, drawing)
    X, tris, v = function_triangles(f, component)
    X = X + np.asarray(drawing.offset)
    tri = mtri.Triangulation(X[:, 0], X[:, 1], tris)
    vmin, vmax = float(np.min(v)), float(np.max(v))
    if signed is None:
        signed = vmin < 0 < vmax
    if signed:
        m = max(abs(vmin), abs(vmax)) or 1.0
        norm = mcolors.TwoSlopeNorm(vcenter=0.0, vmin=-m, vmax=m)
        cmap = cmap or "RdBu_r"
    else:
        norm = mcolors.Normalize(vmin=vmin, vmax=vmax if vmax > vmin else vmin + 1.0)
        cmap = cmap or "viridis"
    _frame(ax, drawing, title)
    pc = ax.tripcolor(tri, v, shading="gouraud", cmap=cmap, norm=norm, zorder=1)
    _outline(ax, drawing, linewidth=0.6)
    u = unit_label(dimension, _units(drawing.units)) if dimension else ""
    cb = _colorbar(ax, pc)
    cb.set_label(f"{label} [{u}]" if u else label)
    ax.margins(0.04)
    return ax


def plies_axes(drawing: SectionDrawing, angles: np.ndarray, *, title: str, ax=None,
               zoom: tuple[np.ndarray, float] | None = None):
    """Cells coloured by their fibre angle (degrees, one value per cell) with a colour bar;
    ``zoom`` = (centre, half width): a close-up with the cell edges."""
    import matplotlib.colors as mcolors
    from matplotlib.collections import LineCollection, PolyCollection

    ax = _new_axes(ax, drawing, aspect=0.75 if zoom is not None else None)
    T, _ = drawing.triangles()
    nsub = T.shape[0] // len(drawing.cells.tags)
    a = np.repeat(np.asarray(angles, dtype=float), nsub)
    m = max(float(np.abs(a).max()), 1.0)
    norm = mcolors.Normalize(-m, m)
    _frame(ax, drawing, title)
    pc = PolyCollection(T, array=a, cmap="coolwarm", norm=norm, edgecolors="face",
                        linewidths=0.2, zorder=1)
    ax.add_collection(pc)
    ax.autoscale_view()
    if zoom is not None:
        c, w = zoom
        ax.add_collection(LineCollection(_tag_boundaries(drawing), colors="black",
                                         linewidths=1.2, zorder=3))
        ax.add_collection(LineCollection(_cell_edges(drawing), colors="#202020",
                                         linewidths=0.4, alpha=0.7, zorder=2))
        ax.set_xlim(c[0] - w, c[0] + w)
        ax.set_ylim(c[1] - 0.75 * w, c[1] + 0.75 * w)
    _outline(ax, drawing)
    cb = _colorbar(ax, pc)
    cb.set_label("fibre angle [°]")
    if zoom is None:
        ax.margins(0.04)
    return ax


def _colorbar(ax, mappable):
    """A colour bar as tall as the (equal-aspect) drawing, beside it."""
    from matplotlib.ticker import FuncFormatter
    from mpl_toolkits.axes_grid1 import make_axes_locatable

    cax = make_axes_locatable(ax).append_axes("right", size="4%", pad=0.12)
    cb = ax.figure.colorbar(mappable, cax=cax)
    cb.ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:.3g}"))  # no offset text
    return cb


def save(ax, path: str | Path) -> Path:
    """Write the Axes' figure to a PNG (tight bounding box: legends and colour bars whole) and
    close it."""
    import matplotlib.pyplot as plt

    p = Path(path)
    ax.figure.savefig(p, bbox_inches="tight", dpi=ax.figure.dpi, facecolor="white")
    plt.close(ax.figure)
    return p
