"""Benchmark: the anisotropic section analysis on composite sections (issue 4).

    .venv/bin/python benchmarks/composite_sections.py [--quick]

For each case and mesh size: cells, warping dofs (3 per node, P2 on order-2 geometry), mesh
time, analysis time (forms compiled in an earlier run, i.e. a warm cache: assembly,
factorisation, solves, matrices), and the change of the stiffness entries against the next finer
mesh: the largest relative change |dK_ij| / |K_ij| over the significant entries (|K_ij| >= 1e-3
sqrt(K_ii K_jj), with the worst entry named, 1-based), and the largest change of any entry
relative to its diagonal scale sqrt(K_ii K_jj). Cases:

- ``cus_box``: the CUS box [15]6 of Yu, Hodges & Ho (2012), with the reference's nine entries
  and our agreement (tests/test_aniso_benchmarks.py);
- ``pipe``: the PreVABS pipe with VABS's [YU2005] entries;
- ``blade``: a realistic wind-turbine blade section: NACA 4418, chord 1.5 m, leading-edge and
  trailing-edge skins of biax FRP with a balsa core aft, two unidirectional spar caps of 16 mm,
  one sandwich shear web; the target of the issue is its 6x6 at about 20,000 quadratic cells in
  under 5 s with every entry converged to 0.1 %. The material constants are those of a
  published wind-turbine blade example (glass/epoxy UD and biax, balsa).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

UNI = {"E1": 37.0e9, "E2": 9.0e9, "E3": 9.0e9, "G12": 4.0e9, "G13": 4.0e9, "G23": 4.0e9,
       "nu12": 0.28, "nu13": 0.28, "nu23": 0.28}
BIAX = {"E1": 10.3e9, "E2": 10.3e9, "E3": 10.3e9, "G12": 8.0e9, "G13": 8.0e9, "G23": 8.0e9,
        "nu12": 0.30, "nu13": 0.30, "nu23": 0.30}
BALSA = {"E1": 0.01e9, "E2": 0.01e9, "E3": 0.01e9, "G12": 2e5, "G13": 2e5, "G23": 2e5,
         "nu12": 0.30, "nu13": 0.30, "nu23": 0.30}


def blade_spec(size: float) -> dict:
    from crosssections.blade import blade_section

    def ply(m, t, a=0.0):
        return {"material": m, "thickness": t, "angle": a}

    lay = {
        "le": [ply("biax", 0.0026, 20.0), ply("biax", 0.0026, -20.0)],
        "cap": [ply("biax", 0.0026, 20.0), ply("uni", 0.016, 0.0), ply("biax", 0.0026, -20.0)],
        "te": [ply("biax", 0.0026, 20.0), ply("balsa", 0.01, 0.0), ply("biax", 0.0026, -20.0)],
        "web": [ply("biax", 0.002, 45.0), ply("balsa", 0.012, 0.0), ply("biax", 0.002, -45.0)],
    }
    r = blade_section("4418", chord=1.5, pitch_axis=0.3, skin=[
        {"from": 0.0, "to": 0.15, "side": "both", "layup": "le"},
        {"from": 0.15, "to": 0.45, "side": "upper", "layup": "cap"},
        {"from": 0.15, "to": 0.45, "side": "lower", "layup": "cap"},
        {"from": 0.45, "to": 1.0, "side": "both", "layup": "te"}],
        webs=[{"at": 0.3, "layup": "web"}], points=160)
    return {"name": "blade NACA 4418",
            "materials": {"uni": {"orthotropic": UNI, "rho": 1860.0},
                          "biax": {"orthotropic": BIAX, "rho": 1830.0},
                          "balsa": {"orthotropic": BALSA, "rho": 128.0}},
            "layups": lay, "regions": [r], "mesh": {"size": size, "order": 2}}


def cus_spec(size: float) -> dict:
    from test_aniso_benchmarks import AS4_VABS

    lay = [{"material": "gr", "thickness": 0.005, "angle": 15.0}] * 6
    return {"name": "CUS box", "materials": {"gr": {"orthotropic": AS4_VABS, "rho": 1.353e-4}},
            "regions": [{"shape": "box", "width": 0.953, "height": 0.53, "layup": lay}],
            "mesh": {"size": size, "order": 2}}


def pipe_spec(size: float) -> dict:
    from test_aniso_benchmarks import _pipe_spec

    return _pipe_spec(size)


REFS = {
    "cus_box": {(2, 2): 1.437e6, (0, 0): 9.027e4, (1, 1): 3.943e4, (2, 5): 1.074e5,
                (0, 3): -5.201e4, (1, 4): -5.635e4, (5, 5): 1.679e4, (3, 3): 6.621e4,
                (4, 4): 1.725e5},
    "pipe": {(2, 2): 1.03890e7, (0, 0): 7.84299e5, (1, 1): 3.29002e5, (2, 5): 9.82878e4,
             (0, 3): -8.18782e3, (1, 4): -5.18541e4, (5, 5): 6.86973e5, (3, 3): 1.88236e6,
             (4, 4): 5.38972e6},
}


def run(spec: dict):
    from crosssections.analysis.anisotropic import AnisotropicSection
    from crosssections.mesh import build_mesh
    from crosssections.spec import parse_spec

    t0 = time.perf_counter()
    sp = parse_spec(spec)
    sm = build_mesh(sp)
    t_mesh = time.perf_counter() - t0
    t0 = time.perf_counter()
    with AnisotropicSection(sp, sm) as a:
        p = a.properties()
    t_an = time.perf_counter() - t0
    return sm.num_cells_global(), p, t_mesh, t_an


def change(K, Kref):
    """(largest relative change of the entries with |K_ij| >= 1e-3 sqrt(K_ii K_jj), its entry,
    largest change of any entry relative to sqrt(K_ii K_jj))."""
    scale = np.sqrt(np.outer(np.abs(np.diag(Kref)), np.abs(np.diag(Kref))))
    sig = np.abs(Kref) >= 1e-3 * scale
    rel = np.where(sig, np.abs(K - Kref) / np.where(sig, np.abs(Kref), 1.0), 0.0)
    ij = np.unravel_index(int(np.argmax(rel)), rel.shape)
    return float(rel[ij]), (int(ij[0]), int(ij[1])), float(np.max(np.abs(K - Kref) / scale))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="two coarse levels per case")
    ap.add_argument("--docs", action="store_true",
                    help="also write this output as the docs page "
                         "docs/benchmarks/composite_sections.md")
    args = ap.parse_args(argv)
    cases = [("cus_box", cus_spec, [0.02, 0.01, 0.005, 0.0025]),
             ("pipe", pipe_spec, [0.08, 0.04, 0.02]),
             ("blade", blade_spec, [0.005, 0.0035, 0.0025, 0.00175])]
    if args.quick:
        cases = [(n, f, s[:2]) for n, f, s in cases]
    run(cus_spec(0.05))  # compile the forms (warm cache for the timed runs)
    panels = []
    print(f"{'case':8s} {'size':>8s} {'cells':>7s} {'dofs':>8s} {'mesh s':>7s} {'analysis s':>10s}"
          f" {'change vs next finer: significant entries (worst), all/scale':>44s}  "
          "reference agreement")
    for name, make, sizes in cases:
        rows = [run(make(h)) for h in sizes]
        for i, (h, (cells, p, tm, ta)) in enumerate(zip(sizes, rows)):
            K = p.stiffness_matrix
            if i + 1 < len(rows):
                c1, ij, c2 = change(K, rows[i + 1][1].stiffness_matrix)
                ch = f"{100 * c1:12.3f}% K{ij[0] + 1}{ij[1] + 1} {100 * c2:12.4f}%{'':8s}"
            else:
                ch = f"{'(finest)':>44s}"
            ref = ""
            if name in REFS:
                errs = [abs(K[ij] / v - 1) for ij, v in REFS[name].items()]
                ref = f"max {100 * max(errs):.2f}% over {len(errs)} entries"
            print(f"{name:8s} {h:8.4g} {cells:7d} {p.dofs:8d} {tm:7.2f} {ta:10.2f} {ch}  {ref}")
        Kf = rows[-1][1].stiffness_matrix
        t = [r[2] + r[3] for r in rows[:-1]]
        series = [{"label": "rodfem: change against the finest mesh (all entries / scale)",
                   "times": t, "errors": [change(r[1].stiffness_matrix, Kf)[2] for r in rows[:-1]],
                   "color": "tab:green", "annotate": [f"{r[0]} cells" for r in rows[:-1]]}]
        if name in REFS:
            series.append({"label": "rodfem: against VABS's published entries (largest; 4 digits)",
                           "times": [r[2] + r[3] for r in rows],
                           "errors": [max(abs(r[1].stiffness_matrix[ij] / v - 1)
                                          for ij, v in REFS[name].items()) for r in rows],
                           "color": "tab:red", "marker": "s"})
        panels.append((f"{name}: 6x6 stiffness", series))
        if name == "blade":
            K = rows[-2][1].stiffness_matrix  # the ~20,000-cell row
            np.set_printoptions(precision=4, linewidth=140)
            print(f"blade 6x6 at {rows[-2][0]} cells (about the pitch axis, N, N m, N m^2):")
            print(K)
            a = rows[-2][1]
            print(f"tension centre {a.tension_center}, shear centre {a.shear_center}, mass "
                  f"centre {a.mass_center}, mass {a.mass_per_length:.4g} kg/m")
    from _plots import figure_path, time_error_figure

    time_error_figure(figure_path("composite_sections", args.docs), panels,
                      "Composite sections: mesh + analysis time against the error of the 6x6 "
                      "(VABS's published entries: the same section's converged values)",
                      xlabel="mesh + analysis time [s]", ylabel="relative error / change")
    return 0


if __name__ == "__main__":
    from _docs_page import docs_page

    with docs_page("composite_sections", __doc__):
        rc = main()
    sys.exit(rc)
