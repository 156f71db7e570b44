"""Benchmark: rods in motion, run time against error.

    .venv/bin/python benchmarks/dynamics.py [--quick] [--json OUT] [--docs]

Cases (times: the stepping alone, forms compiled before the clock starts; dofs: global):

* flying spaghetti (Simo & Vu-Quoc 1988; Simo, Tarnow & Doblare 1995; data as in
  tests/dynamics_fixtures.py) to t = 30: energy drift max |E(t) - E(5)| / E(5) over t = 5..30
  (after the loads), and the state error: the tip at t = 30 against a run with dt/2
  (|x - x_{dt/2}| / L);
* a cantilever's free vibration in its first bending mode over 4 periods: the frequency from the
  tip's zero crossings against the modal frequency of the same rod (rodfem.modal);
* cost per time step and per Newton iteration per dof, beside the static Newton iteration of the
  same rod (a tip load in 4 load steps), from 16 to 256 elements.
"""

from __future__ import annotations

import argparse
import copy
import json
import pathlib
import sys
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from mpi4py import MPI  # noqa: E402

import rodfem.dynamics  # noqa: E402,F401
from rodfem.analyses import make_solver  # noqa: E402
from rodfem.dynamics import integrate, make_integrator, parse_dynamic  # noqa: E402
from rodfem.post import gather_nodes  # noqa: E402
from rodfem.scene import MODEL_BUILDERS, run_scene  # noqa: E402
from rodfem.solver import solve_static  # noqa: E402

SPAGHETTI = {
    "rod": {"centerline": {"kind": "straight", "start": [6, 0, 0], "end": [0, 0, 8]},
            "d1": [0, 1, 0], "elements": 10, "degree": 2},
    "section": {"EA": 1e4, "GA1": 1e4, "GA2": 1e4, "GJ": 500.0, "EI1": 500.0, "EI2": 500.0,
                "mass_per_length": 1.0, "rotary_inertia": [10.0, 10.0, 20.0]},
    "loads": [{"at": "start", "force": [20, 0, 0], "moment": [0, -200, 100],
               "history": [[0, 0], [2.5, 1], [5, 0]]}],
    "analysis": {"kind": "dynamic", "t_end": 30.0, "dt": 0.1, "scheme": "energy_momentum"},
}

CANTILEVER = {
    "rod": {"centerline": {"kind": "straight", "start": [0, 0, 0], "end": [1, 0, 0]},
            "d1": [0, 1, 0], "elements": 8, "degree": 2},
    "section": {"EA": 1e5, "GA1": 1e5, "GA2": 1e5, "GJ": 50.0, "EI1": 1.0, "EI2": 4.0,
                "mass_per_length": 1.0, "rotary_inertia": [1e-3, 1e-3, 2e-3]},
    "supports": [{"at": "start", "clamp": True}],
    "analysis": {"kind": "dynamic", "t_end": 1.0, "dt": 0.1},
}


def ctx_of(scene):
    return {"comm": MPI.COMM_WORLD, "base_dir": ROOT, "analysis": scene["analysis"],
            "solver": {}, "progress": None, "output": {}}


def build(scene):
    return MODEL_BUILDERS[scene.get("model", "cosserat")].build(scene, ctx_of(scene))


def dofs_of(built):
    W = built.model.W
    return W.dofmap.index_map.size_global * W.dofmap.index_map_bs


def timed_run(scene, velocity_of=None, probe=None):
    """Build, compile (the integrator's constructor), then time the stepping alone.
    Returns (records, wall, steps, newton iterations, dofs)."""
    built = build(scene)
    s = parse_dynamic(scene["analysis"])
    integ = make_integrator(built.problem, built.section.mass_matrix, s)
    if velocity_of is not None:
        integ.set_initial_velocity(*velocity_of(built.model))
    integ.start()
    recs = []

    def record():
        nodes = gather_nodes(built.model)
        recs.append({"t": integ.t, "x": nodes["x"][-1].copy(),
                     "E": integ.energies()["total"], "K": integ.energies()["kinetic"],
                     "U": integ.energies()["strain"]})
        return {"t": integ.t}

    t0 = time.perf_counter()
    res = integrate(integ, t_end=s.t_end, dt=s.dt, output_every=s.output_every, record=record)
    wall = time.perf_counter() - t0
    integ.destroy()
    assert res.converged, res.message
    return recs, wall, res.steps, res.newton_iterations, dofs_of(built)


def spaghetti_case(scheme, dt, extra=None):
    sc = copy.deepcopy(SPAGHETTI)
    sc["analysis"].update(scheme=scheme, dt=dt, **(extra or {}))
    return sc


def spaghetti_table(dts, schemes):
    rows = []
    for scheme, extra in schemes:
        for dt in dts:
            recs, wall, steps, its, dofs = timed_run(spaghetti_case(scheme, dt, extra))
            half, *_ = timed_run(spaghetti_case(scheme, dt / 2, extra))
            after = [r for r in recs if r["t"] >= 5 - 1e-9]
            E5 = after[0]["K"] + after[0]["U"]
            drift = max(abs(r["E"] - after[0]["E"]) for r in after) / E5
            err = np.linalg.norm(recs[-1]["x"] - half[-1]["x"]) / 10.0
            name = scheme + ("" if not extra else f" rho={extra['rho_inf']}")
            rows.append({"case": f"spaghetti {name}", "dt": dt, "dofs": dofs, "steps": steps,
                         "newton": its, "wall_s": wall, "energy_drift": drift,
                         "state_err_vs_dt/2": err})
    return rows


def cantilever_table(steps_per_period, schemes):
    from rodfem.dynamics import DynamicSettings  # noqa: F401
    sc = copy.deepcopy(CANTILEVER)
    msc = copy.deepcopy(sc)
    msc["analysis"] = {"kind": "modal", "modes": 1}
    mode = run_scene(msc)["modes"][0]
    f0 = mode["frequency_hz"]
    T = 1.0 / f0
    rows = []

    def velocity_of(model):
        import dolfinx
        s = np.asarray(mode["s"])
        out = []
        for V, A in ((model.V_u, mode["displacement"]), (model.V_t, mode["rotation"])):
            A = np.asarray(A)
            f = dolfinx.fem.Function(V)
            f.x.array[:] = 1e-5 * np.stack([np.interp(model.node_s, s, A[:, c])
                                            for c in range(3)], 1).reshape(-1)
            out.append(f)
        return out

    for scheme in schemes:
        for n in steps_per_period:
            c = copy.deepcopy(sc)
            c["analysis"].update(t_end=4.1 * T, dt=T / n, scheme=scheme)
            recs, wall, steps, its, dofs = timed_run(c, velocity_of)
            t = np.array([r["t"] for r in recs])
            z = np.array([r["x"][2] for r in recs])
            z = -z if mode["displacement"][-1][2] > 0 else z
            i = np.flatnonzero((z[:-1] < 0) & (z[1:] >= 0))
            tc = t[i] - z[i] * (t[i + 1] - t[i]) / (z[i + 1] - z[i])
            f = (len(tc) - 1) / (tc[-1] - tc[0])
            rows.append({"case": f"cantilever {scheme}", "dt": T / n, "dofs": dofs,
                         "steps": steps, "newton": its, "wall_s": wall,
                         "freq_err": abs(f - f0) / f0})
    return rows


def cost_table(elements):
    rows = []
    for ne in elements:
        sc = copy.deepcopy(CANTILEVER)
        sc["rod"]["elements"] = ne
        st = copy.deepcopy(sc)
        st["loads"] = [{"at": "end", "force": [0, 0, 1.0]}]
        st["analysis"] = {"kind": "static", "steps": 4}
        built = build(st)
        solver = make_solver(built, ctx_of(st))
        t0 = time.perf_counter()
        res = solve_static(built.problem, solver, steps=4)
        ws = time.perf_counter() - t0
        solver.destroy()
        dofs = dofs_of(built)
        dy = copy.deepcopy(st)
        dy["loads"][0]["history"] = [[0, 0], [1, 0]]  # released at t = 0
        dy["analysis"] = {"kind": "dynamic", "t_end": 0.5, "dt": 0.01,
                          "initial": {"load_factor": 1.0, "steps": 4}}
        built = build(dy)
        s = parse_dynamic(dy["analysis"])
        ssolver = make_solver(built, ctx_of(dy))
        solve_static(built.problem, ssolver, steps=4, lam_end=1.0)
        ssolver.destroy()
        integ = make_integrator(built.problem, built.section.mass_matrix, s)
        integ.start()
        t0 = time.perf_counter()
        tr = integrate(integ, t_end=s.t_end, dt=s.dt)
        wd = time.perf_counter() - t0
        integ.destroy()
        rows.append({"elements": ne, "dofs": dofs,
                     "static_us_per_newton_dof": 1e6 * ws / res.newton_iterations / dofs,
                     "dynamic_us_per_step_dof": 1e6 * wd / tr.steps / dofs,
                     "dynamic_us_per_newton_dof": 1e6 * wd / tr.newton_iterations / dofs,
                     "newton_per_step": tr.newton_iterations / tr.steps})
    return rows


def print_rows(rows, keys):
    w = [36 if k == "case" else 18 for k in keys]
    print("  ".join(f"{k:>{n}s}" for k, n in zip(keys, w)))
    for r in rows:
        cells = []
        for k, n in zip(keys, w):
            v = r.get(k, "")
            cells.append(f"{v:>{n}s}" if isinstance(v, str) else
                         f"{v:{n}d}" if isinstance(v, (int, np.integer)) else f"{v:{n}.4g}")
        print("  ".join(cells))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--json")
    ap.add_argument("--docs", action="store_true",
                    help="also write this output as the docs page docs/benchmarks/dynamics.md")
    a = ap.parse_args()
    # warm the form cache (compilation is not what is measured)
    for scheme in ("energy_momentum", "generalized_alpha"):
        timed_run(spaghetti_case(scheme, 1.0, {"t_end": 1.0}))
    dts = (0.1,) if a.quick else (0.2, 0.1, 0.05)
    out = {}
    out["spaghetti"] = spaghetti_table(dts, [("energy_momentum", None),
                                             ("generalized_alpha", {"rho_inf": 1.0}),
                                             ("generalized_alpha", {"rho_inf": 0.8})])
    print("\nflying spaghetti to t = 30 (wall: stepping only)")
    print_rows(out["spaghetti"], ["case", "dt", "dofs", "steps", "newton", "wall_s",
                                  "energy_drift", "state_err_vs_dt/2"])
    spp = (50, 100) if a.quick else (25, 50, 100, 200)
    out["cantilever"] = cantilever_table(spp, ("generalized_alpha", "energy_momentum"))
    print("\ncantilever free vibration in mode 1, 4 periods: frequency against rodfem.modal")
    print_rows(out["cantilever"], ["case", "dt", "dofs", "steps", "newton", "wall_s",
                                   "freq_err"])
    out["cost"] = cost_table((16, 64) if a.quick else (16, 64, 256))
    print("\ncost per dof: static Newton iteration against a time step (generalized-alpha, "
          "released cantilever)")
    print_rows(out["cost"], ["elements", "dofs", "static_us_per_newton_dof",
                             "dynamic_us_per_step_dof", "dynamic_us_per_newton_dof",
                             "newton_per_step"])
    plot(out, a.docs)
    if a.json:
        pathlib.Path(a.json).write_text(json.dumps(out, indent=1, default=float))


def plot(out, docs: bool) -> None:
    """Stepping time against error per scheme: the spaghetti's state against dt/2, the
    cantilever's frequency against rodfem.modal."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from _plots import figure_path, time_error_figure

    panels = []
    for key, err, title in (("spaghetti", "state_err_vs_dt/2",
                             "flying spaghetti, tip at t = 30 against dt/2"),
                            ("cantilever", "freq_err",
                             "cantilever mode 1: frequency against the modal one")):
        series = []
        for case in dict.fromkeys(r["case"] for r in out[key]):
            rs = [r for r in out[key] if r["case"] == case and r[err] == r[err]]
            if rs:
                series.append({"label": case.split(" ", 1)[1], "times": [r["wall_s"] for r in rs],
                               "errors": [r[err] for r in rs],
                               "annotate": [f"dt {r['dt']:.3g}" for r in rs]})
        panels.append((title, series))
    time_error_figure(figure_path("dynamics", docs), panels,
                      "Rods in motion: stepping time against error", columns=2,
                      xlabel="stepping wall time [s]")


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from _docs_page import docs_page

    with docs_page("dynamics", __doc__):
        main()
