"""Benchmark: rotating frames, run time against error.

    .venv/bin/python benchmarks/rotating.py [--quick] [--docs] [--json OUT]

Cases (wall times with the forms compiled before the clock starts; dofs global):

* the uniform cantilever spinning about an axis normal to it (L = EI = rho A = 1, EA = GA =
  1e8, no rotary inertia: Euler-Bernoulli's assumptions), one Campbell sweep at
  lambda = Omega sqrt(rho A L^4/EI) = 0, 2, ..., 12: the largest relative error of the first
  three flap and the first three lead-lag frequencies over the sweep against the rotating
  Euler-Bernoulli eigenproblem EI w'''' - (T w')' + rho A w_tt = 0,
  T = rho A Omega^2 (L^2 - x^2)/2, solved by Chebyshev collocation (tests/reference_rotating.py;
  lead-lag: omega_lag^2 = omega_flap^2 - Omega^2 with EI_lag = 2 EI_flap); P2 and P3 elements;
* the cost of a Campbell sweep of a coned, pretwisted blade whose section varies along the
  span (two stations, an offset mass centre, a lift load): 9 speeds, 6 tracked modes; per
  speed the steady state (Newton from the previous speed's; with the MAC tracking) and the
  quadratic eigensolve (SLEPc PEP, 2 x (6 + 4) + 4 eigenvalues), against the number of
  elements;
* a time step in the rotating frame (Coriolis terms) against the same motion computed
  inertially (the hub turned, tests/test_rotating.py [HUB]): cost per step.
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
sys.path.insert(0, str(ROOT / "tests"))

from mpi4py import MPI  # noqa: E402

import rodfem.campbell as C  # noqa: E402
from benchmarks._docs_page import docs_page  # noqa: E402
from reference_rotating import rotating_euler_bernoulli_converged  # noqa: E402
from rodfem.analyses import make_solver  # noqa: E402
from rodfem.campbell import campbell_sweep  # noqa: E402
from rodfem.gyroscopic import rotating_modes  # noqa: E402
from rodfem.scene import MODEL_BUILDERS, run_scene  # noqa: E402

RPM = 60.0 / (2.0 * np.pi)


def cantilever(elements, degree, lams):
    return {"rod": {"centerline": {"kind": "straight", "start": [0, 0, 0], "end": [1, 0, 0]},
                    "d1": [0, 1, 0], "elements": elements, "degree": degree},
            "section": {"EA": 1e8, "GA1": 1e8, "GA2": 1e8, "GJ": 1e2, "EI1": 1.0, "EI2": 2.0,
                        "mass_per_length": 1.0},
            "supports": [{"at": "start", "clamp": True}], "frame": {"axis": [0, 0, 1]},
            "analysis": {"kind": "campbell", "rpm": (np.asarray(lams) * RPM).tolist(),
                         "modes": 6}}


def reference(lam):
    flap = rotating_euler_bernoulli_converged(lam)
    lag = np.sqrt(2.0 * rotating_euler_bernoulli_converged(lam / np.sqrt(2.0)) ** 2 - lam**2)
    return {**{f"bending_about_d1 {k + 1}": flap[k] for k in range(3)},
            **{f"bending_about_d2 {k + 1}": lag[k] for k in range(3)}}


def cantilever_table(cases, lams):
    rows = []
    refs = [reference(lam) for lam in lams]
    for ne, p in cases:
        run_scene(cantilever(ne, p, lams[:2]))  # compile
        r = run_scene(cantilever(ne, p, lams))
        err = {1: 0.0, 2: 0.0, 3: 0.0}
        for ref, pt in zip(refs, r["campbell"]):
            for lab, f in zip(pt["labels"], pt["frequencies_hz"]):
                k = int(lab.split()[1])
                err[k] = max(err[k], abs(2 * np.pi * f / ref[lab] - 1))
        rows.append({"elements": ne, "degree": p, "dofs": r["dofs"], "err_mode1": err[1],
                     "err_mode2": err[2], "err_mode3": err[3], "wall_s": r["wall_time"],
                     "per_speed_s": r["wall_time"] / len(lams)})
    return rows


def blade(elements):
    def K(s):
        return np.diag([5e7 * s, 5e7 * s, 2e8 * s, 4e4 * s, 8e5 * s, 2e4 * s]).tolist()

    def M(s):
        m = 6.0 * s
        A = np.diag([m] * 3 + [1e-3, 5e-2 * s, 5.1e-2 * s])
        A[2, 4] = A[4, 2] = -m * 0.02  # the mass centre 2 cm along d1
        A[1, 5] = A[5, 1] = m * 0.02
        return A.tolist()
    L = 4.0
    a = np.radians(2.5)
    return {"rod": {"centerline": {"kind": "straight", "start": [0.5, 0, 0],
                                   "end": [0.5 + L * np.cos(a), 0, L * np.sin(a)]},
                    "d1": [0, 1, 0], "twist_deg": [-10, -2], "elements": elements},
            "section": {"stations": [{"s": 0.0, "stiffness": K(1.0), "mass": M(1.0)},
                                     {"s": L, "stiffness": K(0.6), "mass": M(0.6)}]},
            "supports": [{"at": "start", "clamp": True}],
            "loads": [{"distributed": [0, 0, 1500.0]}],
            "frame": {"axis": [0, 0, -1]}}


def build(sc):
    return MODEL_BUILDERS["cosserat"].build(sc, {"comm": MPI.COMM_WORLD, "base_dir": ROOT})


def campbell_table(element_counts, speeds):
    rows = []
    for ne in element_counts:
        sc = blade(ne)
        sc["analysis"] = {"kind": "campbell", "rpm": speeds.tolist(), "modes": 6}
        run_scene(copy.deepcopy({**sc, "analysis": {**sc["analysis"], "rpm": [0, 100]}}))
        b = build(sc)
        solver = make_solver(b)
        spec = b.problem.frame.spec
        eig = [0.0]

        def timed(*args, _eig=eig, **kw):
            t = time.perf_counter()
            try:
                return rotating_modes(*args, **kw)
            finally:
                _eig[0] += time.perf_counter() - t
        C.rotating_modes = timed  # the eigensolves' share of the sweep
        try:
            t0 = time.perf_counter()
            sweep = campbell_sweep(b.problem, solver, spec, speeds, modes=6, extra=4,
                                   load_factor=1.0)
            wall = time.perf_counter() - t0
        finally:
            C.rotating_modes = rotating_modes
        W = b.model.W
        n = len(speeds)
        rows.append({"elements": ne, "dofs": W.dofmap.index_map.size_global
                     * W.dofmap.index_map_bs, "speeds": n, "wall_s": wall,
                     "per_speed_s": wall / n, "eigen_per_speed_s": eig[0] / n,
                     "steady_per_speed_s": (wall - eig[0]) / n, "newton": sweep.newton_iterations,
                     "min_mac": min(min(p.mac) for p in sweep.points)})
        solver.destroy()
    return rows


def step_table(dt=0.01, T=0.5):
    sys.path.insert(0, str(ROOT / "tests"))
    from test_rotating import _tip_history
    base = {"rod": {"centerline": {"kind": "straight", "start": [0, 0, 0], "end": [1, 0, 0]},
                    "d1": [0, 1, 0], "elements": 16, "degree": 2},
            "section": {"EA": 400.0, "GA1": 400.0, "GA2": 400.0, "GJ": 1.0, "EI1": 1.0,
                        "EI2": 2.0, "mass_per_length": 1.0,
                        "rotary_inertia": [1e-3, 1e-3, 2e-3]},
            "loads": [{"distributed": [0, 0, 2.0]}],
            "analysis": {"kind": "dynamic", "t_end": T, "dt": dt}}
    rot = copy.deepcopy(base)
    rot["supports"] = [{"at": "start", "clamp": True}]
    rot["frame"] = {"angular_velocity": [0, 0, 3.0]}
    ine = copy.deepcopy(base)
    ine["supports"] = [{"at": "start", "clamp": True, "rotation_deg": [0, 0, np.degrees(1.0)],
                        "history": [[0, 0], [10, 30.0]]}]
    rows = []
    for name, sc, spin in (("rotating frame (Coriolis)", rot, None),
                           ("inertial, hub turned", ine, (0.0, 0.0, 3.0))):
        _tip_history(sc, 2 * dt, dt, rigid_spin=spin)  # compile
        t0 = time.perf_counter()
        _tip_history(sc, T, dt, rigid_spin=spin)
        wall = time.perf_counter() - t0
        rows.append({"case": name, "steps": int(round(T / dt)), "wall_s": wall,
                     "ms_per_step": 1e3 * wall / round(T / dt)})
    return rows


def table(rows, keys):
    print("| " + " | ".join(keys) + " |")
    print("|" + "---|" * len(keys))
    for r in rows:
        cells = []
        for k in keys:
            v = r[k]
            cells.append(v if isinstance(v, str) else f"{v:d}" if isinstance(v, int | np.integer)
                         else f"{v:.3g}")
        print("| " + " | ".join(cells) + " |")
    print()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--docs", action="store_true")
    ap.add_argument("--json")
    a = ap.parse_args()
    lams = np.arange(0.0, 13.0, 2.0)
    cases = [(8, 2), (16, 2)] if a.quick else [(4, 2), (8, 2), (16, 2), (32, 2), (5, 3), (10, 3)]
    out = {"cantilever": cantilever_table(cases, lams)}
    print("### Rotating cantilever: flap and lead-lag frequencies, lambda = 0..12 (7 speeds)\n")
    table(out["cantilever"], ["elements", "degree", "dofs", "err_mode1", "err_mode2",
                              "err_mode3", "wall_s", "per_speed_s"])
    speeds = np.linspace(0.0, 480.0, 9)
    out["campbell"] = campbell_table((8, 32) if a.quick else (8, 32, 128), speeds)
    print("### Campbell sweep of a coned, pretwisted, tapered blade (9 speeds, 6 tracked modes)\n")
    table(out["campbell"], ["elements", "dofs", "speeds", "wall_s", "per_speed_s",
                            "steady_per_speed_s", "eigen_per_speed_s", "newton", "min_mac"])
    out["steps"] = step_table()
    print("### A time step in the rotating frame against the inertial hub (16 P2 elements)\n")
    table(out["steps"], ["case", "steps", "wall_s", "ms_per_step"])
    plot(out["cantilever"], a.docs)
    if a.json:
        pathlib.Path(a.json).write_text(json.dumps(out, indent=1, default=float))


def plot(rows, docs: bool) -> None:
    """The Campbell sweep's wall time against the largest frequency error of each mode, P2 and
    P3 (no peer publishes rotating-beam frequencies with run times: the reference is the
    collocation solution of tests/reference_rotating.py)."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from _plots import figure_path, time_error_figure

    colors = {2: "tab:orange", 3: "tab:green"}
    panels = []
    for k in (1, 2, 3):
        series = []
        for deg in sorted({r["degree"] for r in rows}):
            rs = [r for r in rows if r["degree"] == deg]
            series.append({"label": f"rodfem P{deg}", "times": [r["wall_s"] for r in rs],
                           "errors": [r[f"err_mode{k}"] for r in rs], "color": colors.get(deg),
                           "annotate": [f"{r['elements']} el." for r in rs]})
        panels.append((f"mode {k} (flap and lead-lag), lambda = 0..12", series))
    time_error_figure(figure_path("rotating", docs), panels,
                      "Rotating cantilever: Campbell sweep time against the largest frequency "
                      "error", xlabel="sweep wall time [s]", ylabel="relative frequency error")


if __name__ == "__main__":
    with docs_page("rotating", __doc__):
        main()
