"""Draw the blade example's two meshes side by side (docs/_static/blade_meshers.png): gmsh's
mesh of the OCC model (``mesh.mesher: gmsh``, the default) above, the layered mesh
(``mesher: layered``, crosssections.layered) below, at the example's own size (0.005 m), in
three close-ups: the trailing edge, the web's upper junction with the spar cap, and the cut
between the leading-edge skin and the upper spar cap at x/c = 0.15.

    .venv/bin/python docs/examples/layered_mesh_picture.py
"""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np

STATIC = Path(__file__).resolve().parents[1] / "_static"


def cells_of(spec: dict, mesher: str):
    """Vertices, corner cells and region index of every cell of the spec's mesh."""
    from crosssections.mesh import build_mesh
    from crosssections.spec import parse_spec

    s = copy.deepcopy(spec)
    s["mesh"] = dict(s.get("mesh", {}), mesher=mesher)
    sm = build_mesh(parse_spec(s))
    m = sm.mesh
    x = m.geometry.x[:, :2]
    dm = m.geometry.dofmap[:, :3]
    tags = np.zeros(len(dm), dtype=int)
    tags[sm.cell_tags.indices] = sm.cell_tags.values
    return x, dm, tags - 1, sm.num_cells_global()


def main() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import PolyCollection

    from crosssections.cli import example_path
    from crosssections.schema import load_yaml

    spec = load_yaml(example_path("blade").read_text())
    reg = spec["regions"][0]
    c, pa = reg["chord"], reg["pitch_axis"]
    # the close-ups, in the section axes (origin at the pitch axis, 30 % chord)
    te = (1.0 - pa) * c
    views = [("trailing edge", (te - 0.09, te + 0.004), (-0.012, 0.03)),
             ("web and spar cap", (-0.03, 0.03), (0.135, 0.185)),
             ("leading-edge skin | spar cap, x/c = 0.15", ((0.15 - pa) * c - 0.03,
                                                           (0.15 - pa) * c + 0.03),
              (0.125, 0.175))]
    palette = {"uni": "#d9a441", "biax": "#7fa7c9", "balsa": "#b5d69c"}
    from crosssections.spec import parse_spec

    materials = [r.material for r in parse_spec(spec).regions]
    fig, axs = plt.subplots(2, 3, figsize=(13.5, 7.2))
    for row, mesher in enumerate(("gmsh", "layered")):
        x, dm, reg_of, n = cells_of(spec, mesher)
        colours = [palette.get(materials[r], "#cccccc") for r in reg_of]
        for col, (title, xl, yl) in enumerate(views):
            ax = axs[row, col]
            ax.add_collection(PolyCollection(x[dm], facecolors=colours, edgecolors="k",
                                             linewidths=0.35))
            ax.set_xlim(*xl)
            ax.set_ylim(*yl)
            ax.set_aspect("equal")
            ax.set_xticks([])
            ax.set_yticks([])
            if row == 0:
                ax.set_title(title, fontsize=11)
            if col == 0:
                ax.set_ylabel(f"mesher: {mesher}\n({n} cells)", fontsize=11)
    handles = [plt.Rectangle((0, 0), 1, 1, color=v) for v in palette.values()]
    fig.legend(handles, list(palette), loc="lower center", ncol=3, frameon=False)
    fig.suptitle("The blade example (NACA 4418, chord 1.5 m, mesh size 5 mm): gmsh's mesh of "
                 "the OCC plies and the layered mesh", fontsize=12)
    fig.tight_layout(rect=(0, 0.05, 1, 0.96))
    out = STATIC / "blade_meshers.png"
    fig.savefig(out, dpi=80)
    print("wrote", out, f"{out.stat().st_size // 1024} kB")


if __name__ == "__main__":
    main()
