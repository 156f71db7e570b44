"""Benchmark of the 3D reference solver (rodfem.solid): case, dofs, wall time, error, mesh error.

Run: ``.venv/bin/python benchmarks/solid.py [--quick] [--mpi] [--large] [--only PARTS]
[--json OUT]``.

Every case is solved on three meshes (in-plane sizes h, 2h/3, h/2, axial layers twice the
in-plane size; ``error_estimate: false``, so the times are the solves' own); the table gives, for
the finest mesh: dofs, wall time (mesh + set-up + solve, form cache warm), the error against the
reference, and the mesh-convergence estimate of the three (Richardson, with the order observed
on the three meshes, or 2 where the differences are at round-off). A second table gives the
finest mesh's own error estimate (rodfem.solid.accuracy: two coarser meshes, 1.5 and 2.25 times
the sizes), its cost, and the case run without a size (``solid.accuracy`` 1e-3, the default:
graded layers, the levels' dofs, time and error). The picture beside them: run time against
error for every case. ``--mpi`` also runs the finest mesh of every case under ``mpirun -n 2``
and reports its wall time and the difference from the serial answer. ``--large`` adds a
0.2M-dof linear cantilever, direct against CG + GAMG, the solver rows by size (29k to 850k dofs,
1 and 2 ranks with ``--mpi``, each in a fresh process: ``solid.solver: auto``'s threshold) and
``accuracy: 1e-4`` on the large cantilever (weak and full clamp).

References, as in the tests: Timoshenko beam with the energy-consistent shear stiffness of
crosssections (full clamp: the clamp's restraint of the Poisson contraction makes the 3D beam
stiffer by ~0.077 h / L for a square at nu = 0.3); Saint-Venant torsion (circle exact, rectangle
series of Timoshenko & Goodier 109); the cantilever elastica of Bisshopp & Drucker (alpha = 1.5);
Euler-Bernoulli's first bending frequency.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import pathlib
import shutil
import subprocess
import sys
import time

from mpi4py import MPI

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from rodfem.solid import run_scene  # noqa: E402

E = 1000.0


def rect_spec(b, h, nu, rho=1.0):
    return {"materials": {"m": {"E": E, "nu": nu, "rho": rho}},
            "regions": [{"material": "m", "shape": "rectangle", "width": b, "height": h}]}


def straight(L, elements=2):
    return {"centerline": {"kind": "straight", "start": [0, 0, 0], "end": [L, 0, 0]},
            "d1": [0, 1, 0], "elements": elements, "degree": 1}


def rect_J(a, b):
    a, b = max(a, b), min(a, b)
    n = np.arange(1, 400, 2)
    return a * b**3 / 3 * (1 - 192 * b / (math.pi**5 * a)
                           * np.sum(np.tanh(n * math.pi * a / (2 * b)) / n**5))


def shear_stiffness(nu):
    from crosssections.api import analyze_spec

    spec = {**rect_spec(1.0, 1.0, nu), "mesh": {"size": 0.05, "order": 2}}
    return float(np.asarray(analyze_spec(spec, analyses=["stiffness"]).stiffness_matrix)[1, 1])


def elastica(alpha):
    from scipy.optimize import brentq
    from scipy.special import ellipe, ellipeinc, ellipk, ellipkinc

    def phi1(k):
        return math.asin(1 / (math.sqrt(2) * k))

    def g(th):
        k = math.sqrt((1 + math.sin(th)) / 2)
        return ellipk(k**2) - ellipkinc(phi1(k), k**2) - math.sqrt(alpha)

    th = brentq(g, 1e-9, math.pi / 2 - 1e-9, xtol=1e-15)
    k = math.sqrt((1 + math.sin(th)) / 2)
    return 1 - 2 / math.sqrt(alpha) * (ellipe(k**2) - ellipeinc(phi1(k), k**2))


def twist_rate(out, i, j):
    from scipy.spatial.transform import Rotation

    R = [Rotation.from_matrix(np.asarray(r)).as_rotvec()[0] for r in out["centerline_rotations"]]
    s = out["stations"]
    return (R[j] - R[i]) / (s[j] - s[i])


def cases(quick: bool):
    """(name, scene builder(size), quantity(out), reference, base size, note)."""
    ga = shear_stiffness(0.3)
    out = []
    for lh in ((10,) if quick else (5, 10, 20)):
        L, P = float(lh), 1e-3
        ref = P * L**3 / (3 * E / 12) + P * L / ga
        out.append((
            f"cantilever nu=0.3 L/h={lh} (Timoshenko, energy k)",
            lambda size, L=L, P=P: {
                "rod": straight(L), "section": {"spec": rect_spec(1, 1, 0.3)},
                "supports": [{"at": "start", "clamp": True}],
                "loads": [{"at": "end", "force": [0, 0, P]}], "analysis": {"kind": "static"},
                "solid": {"size": size}},
            lambda o: o["tip"]["displacement"][2], ref, 0.5))
    for lh in ((10,) if quick else (5, 10, 20)):
        L, P = float(lh), 1e-3
        ref = P * L**3 / (3 * E / 12) + P * L / ga
        out.append((
            f"cantilever nu=0.3 L/h={lh}, clamp: mean (Timoshenko, energy k)",
            lambda size, L=L, P=P: {
                "rod": straight(L), "section": {"spec": rect_spec(1, 1, 0.3)},
                "supports": [{"at": "start", "clamp": True}],
                "loads": [{"at": "end", "force": [0, 0, P]}], "analysis": {"kind": "static"},
                "solid": {"size": size, "clamp": "mean"}},
            lambda o: o["tip"]["displacement"][2], ref, 0.5))
    for lh in ((10,) if quick else (5, 10)):
        L, P = float(lh), 1e-3
        ref = P * L**3 / (3 * E / 12) + P * L / (5 / 6 * E / 2)
        out.append((
            f"cantilever nu=0 L/h={lh} (Timoshenko k=5/6)",
            lambda size, L=L, P=P: {
                "rod": straight(L), "section": {"spec": rect_spec(1, 1, 0.0)},
                "supports": [{"at": "start", "clamp": True}],
                "loads": [{"at": "end", "force": [0, 0, P]}], "analysis": {"kind": "static"},
                "solid": {"size": size}},
            lambda o: o["tip"]["displacement"][2], ref, 0.5))
    G = E / 2.6
    out.append((
        "circular shaft torsion (T / GJ)",
        lambda size: {
            "rod": straight(4.0, 4),
            "section": {"spec": {"materials": {"m": {"E": E, "nu": 0.3}},
                                 "regions": [{"material": "m", "shape": "circle",
                                              "radius": 1.0}]}},
            "supports": [{"at": "start", "clamp": True}],
            "loads": [{"at": "end", "moment": [1e-2, 0, 0]}], "analysis": {"kind": "static"},
            "solid": {"size": size}},
        lambda o: twist_rate(o, 1, 3), 1e-2 / (G * math.pi / 2), 0.5))
    out.append((
        "rectangle 2x1 torsion mid-span (series J)",
        lambda size: {
            "rod": {**straight(10.0, 5)},
            "section": {"spec": rect_spec(2.0, 1.0, 0.3)},
            "supports": [{"at": "start", "clamp": True}],
            "loads": [{"at": "end", "moment": [1e-2, 0, 0]}], "analysis": {"kind": "static"},
            "solid": {"size": size}},
        lambda o: twist_rate(o, 2, 3), 1e-2 / (G * rect_J(2.0, 1.0)), 0.4))
    alpha = 1.5
    for law in ("svk",) if quick else ("svk", "neo_hookean"):
        out.append((
            f"elastica alpha=1.5 L/h=20 {law} (z_tip / L)",
            lambda size, law=law: {
                "rod": straight(20.0), "section": {"spec": rect_spec(1, 1, 0.0)},
                "supports": [{"at": "start", "clamp": True}],
                "loads": [{"at": "end", "force": [0, 0, alpha * E / 12 / 400]}],
                "analysis": {"kind": "static", "steps": 5}, "solid": {"size": size, "law": law}},
            lambda o: o["tip"]["position"][2] / 20.0, elastica(alpha), 0.5))
    # helical spring, one turn, wire radius 0.25, R = 5, pitch 3: a wrench along the axis
    Rc, pitch, wire, nu = 5.0, 3.0, 0.25, 0.3
    c = pitch / (2 * math.pi)
    alpha_h = math.atan2(c, Rc)
    ell = math.hypot(Rc, c)
    Lh = 2 * math.pi * ell
    A, I = math.pi * wire**2, math.pi * wire**4 / 4
    Gs = E / (2 * (1 + nu))
    ks = 6 * (1 + nu) / (7 + 6 * nu)
    Fs = 1e-4
    ref_spring = Fs * Lh * (Rc**2 * math.cos(alpha_h)**2 / (Gs * 2 * I)
                            + Rc**2 * math.sin(alpha_h)**2 / (E * I)
                            + math.sin(alpha_h)**2 / (E * A)
                            + math.cos(alpha_h)**2 / (ks * Gs * A))
    end = np.array([Rc, 0.0, pitch])
    p_end = np.array([0.0, 0.0, pitch])

    def spring_delta(o):
        u = np.asarray(o["tip"]["displacement"])
        R = np.asarray(o["tip"]["rotation"])
        return float((u + (R - np.eye(3)) @ (p_end - end)) @ [0, 0, 1])

    out.append((
        "helical spring, 1 turn, R/a=20 (Castigliano)",
        lambda size: {
            "rod": {"centerline": {"kind": "helix", "radius": Rc, "pitch": pitch, "turns": 1.0},
                    "elements": 2, "degree": 1},
            "section": {"spec": {"materials": {"m": {"E": E, "nu": nu}},
                                 "regions": [{"material": "m", "shape": "circle",
                                              "radius": wire}]}},
            "supports": [{"at": "start", "clamp": True}],
            "loads": [{"at": "end", "force": [0, 0, Fs],
                       "moment": np.cross(p_end - end, [0, 0, Fs]).tolist()}],
            "analysis": {"kind": "static"}, "solid": {"size": size, "axial_size": 2 * size}},
        spring_delta, ref_spring, 0.18))
    out.append((
        "first bending frequency L/h=20 (Euler-Bernoulli)",
        lambda size: {
            "rod": straight(20.0, 5), "section": {"spec": rect_spec(1, 1, 0.3)},
            "supports": [{"at": "start", "clamp": True}],
            "analysis": {"kind": "modal", "modes": 1}, "solid": {"size": size}},
        lambda o: o["frequencies_hz"][0],
        1.875104**2 * math.sqrt(E / 12 / 400**2) / (2 * math.pi), 0.5))
    return out


LEVELS = (1.0, 2.0 / 3.0, 0.5)  # in-plane sizes relative to the base size: 2, 3, 4 across


def mesh_estimate(h, q):
    """Richardson estimate of the error of q[-1] from three meshes of sizes h (any ratios):
    q(h) = q* + C h^p fitted through the three points; order 2 if the fit fails."""
    from scipy.optimize import brentq

    h, q = np.asarray(h, float), np.asarray(q, float)
    d1, d2 = q[0] - q[1], q[1] - q[2]

    def g(p):
        return d1 * (h[1] ** p - h[2] ** p) - d2 * (h[0] ** p - h[1] ** p)

    p = 2.0
    if abs(d2) > 1e-13 * abs(q[2]) and d1 * d2 > 0:
        try:
            p = brentq(g, 0.3, 12.0)
        except ValueError:
            p = 2.0
    c = d2 / (h[1] ** p - h[2] ** p)
    return abs(c) * h[2] ** p, p


def run_mpi(scene, ranks: int = 2):
    """``run_scene(scene)`` in a fresh process under ``mpirun -n ranks`` (forms warm from the
    disk cache): OUT, with ``wall_total`` (run_scene's wall time on rank 0) and
    ``process_time`` (the whole mpirun)."""
    mpirun = shutil.which("mpirun")
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               PYTHONPATH=str(ROOT))
    code = ("import json,sys,time;from mpi4py import MPI;from rodfem.solid import run_scene;"
            "t=time.perf_counter();o=run_scene(json.loads(sys.argv[1]));"
            "o['wall_total']=time.perf_counter()-t;"
            "MPI.COMM_WORLD.rank==0 and print('OUT='+json.dumps(o))")
    t = time.perf_counter()
    p = subprocess.run([mpirun, "-n", str(ranks), "--mca", "btl", "self,sm", sys.executable,
                        "-c", code,
                        json.dumps(scene)], capture_output=True, text=True, env=env)
    if p.returncode:
        raise RuntimeError(p.stderr[-2000:])
    out = json.loads([ln for ln in p.stdout.splitlines() if ln.startswith("OUT=")][-1][4:])
    out["process_time"] = time.perf_counter() - t
    return out


def square_cantilever(size=None, *, solver=None, clamp="full", **solid):
    """The square cantilever of the large rows: 1 x 1, L = 20, nu = 0.3, tip force."""
    sol = dict(solid)
    if size is not None:
        sol.update(size=size, axial_size=2 * size)
    if solver is not None:
        sol["solver"] = solver
    sol["clamp"] = clamp
    return {"rod": straight(20.0), "section": {"spec": rect_spec(1, 1, 0.3)},
            "supports": [{"at": "start", "clamp": True}],
            "loads": [{"at": "end", "force": [0, 0, 1e-3]}], "analysis": {"kind": "static"},
            "solid": sol}


#: in-plane sizes of the solver rows (axial layers twice as thick): 29k to 850k dofs
SOLVER_SIZES = (0.25, 0.18, 0.125, 0.1, 0.085, 0.075)
#: MUMPS is not run above this many dofs (574k dofs took 13.4 GB on one rank and was killed on
#: this 24 GB machine with the iterative rows' process beside it)
DIRECT_UP_TO = 400_000


def solver_rows(mpi: bool, sizes=SOLVER_SIZES):
    """MUMPS against CG + GAMG by size, one solve each (no error estimate), on 1 rank (and 2
    with ``mpi``): the rows that set ``solid.solver: auto``'s threshold
    (rodfem.solid.runs.ITERATIVE_FROM).

    With ``mpi`` both rank counts run side by side in the same way: each solve in a fresh
    process of its own (``mpirun -n 1``, ``mpirun -n 2``), timed inside by run_scene's wall
    time. (Timed in the benchmark's own process, which had just held the larger MUMPS
    factorisations, the 1-rank solve at 574k dofs took 50.2 s against 45 s in a fresh one, and
    the 2-rank process beside it 33.8 s against 23.5-24.0 s.)"""
    rows = []
    for size in sizes:
        row = {"size": size}
        for solver in ("iterative", "direct"):
            if solver == "direct" and row["dofs"] > DIRECT_UP_TO:
                row.update(direct_1=None, direct_2=None, tip_direct=None)
                continue
            scene = square_cantilever(size, solver=solver, error_estimate=False)
            if mpi:  # side by side: 1 and 2 ranks each in a fresh process of its own
                out = run_mpi(scene, 1)
                row[f"{solver}_1"] = out["wall_total"]
                row[f"{solver}_2"] = run_mpi(scene, 2)["wall_total"]
            else:
                t = time.perf_counter()
                out = run_scene(scene)
                row[f"{solver}_1"] = time.perf_counter() - t
            row["dofs"], row[f"tip_{solver}"] = out["dofs"], out["tip"]["displacement"][2]
            print(f"solvers: size {size}: {row}", file=sys.stderr, flush=True)
        rows.append(row)
    return rows


def print_solver_rows(rows, mpi: bool):
    print("\n### Linear solver by size (square cantilever L/h = 20, one solve, no estimate)\n")
    hdr = "| dofs | MUMPS, 1 rank (s) | CG + GAMG, 1 rank (s) |"
    sep = "|---:|---:|---:|"
    if mpi:
        hdr += (" MUMPS, 2 ranks (s) | CG + GAMG, 2 ranks (s) | auto on 2 ranks vs MUMPS | "
                "auto: speed-up 1 -> 2 ranks |")
        sep += "---:|---:|---:|---:|"
    print(hdr + " tip difference |")
    print(sep + "---:|")
    from rodfem.solid.runs import ITERATIVE_FROM
    def f(x):
        return "not run" if x is None else f"{x:.1f}"

    for r in rows:
        line = f"| {r['dofs']} | {f(r['direct_1'])} | {r['iterative_1']:.1f} |"
        if mpi:
            auto = r["iterative_2"] if r["dofs"] >= ITERATIVE_FROM else r["direct_2"]
            auto_1 = r["iterative_1"] if r["dofs"] >= ITERATIVE_FROM else r["direct_1"]
            line += (f" {f(r['direct_2'])} | {r['iterative_2']:.1f} | "
                     + ("- |" if r["direct_2"] is None else f"{r['direct_2'] / auto:.2f}x |")
                     + f" {auto_1 / auto:.2f}x |")
        line += (" - |" if r["tip_direct"] is None else
                 f" {abs(r['tip_iterative'] / r['tip_direct'] - 1):.1e} |")
        print(line)
    if mpi:
        print("\nEach time is run_scene's wall time (mesh, set-up, solve; forms warm from the "
              "disk cache) in a fresh process of its own, `mpirun -n 1` and `mpirun -n 2` alike.")
    if any(r["direct_1"] is None for r in rows):
        print(f"\nMUMPS is not run above {DIRECT_UP_TO} dofs (at 574k dofs it took 13.4 GB on "
              "one rank and was killed on this 24 GB machine).")


def large_case():
    """A 0.3M-dof linear cantilever: MUMPS against CG + GAMG."""
    rows = []
    for solver in ("direct", "iterative"):
        scene = {"rod": straight(20.0), "section": {"spec": rect_spec(1, 1, 0.3)},
                 "supports": [{"at": "start", "clamp": True}],
                 "loads": [{"at": "end", "force": [0, 0, 1e-3]}], "analysis": {"kind": "static"},
                 "solid": {"size": 0.125, "axial_size": 0.25, "solver": solver,
                           "error_estimate": False}}
        t = time.perf_counter()
        out = run_scene(scene)
        rows.append((f"large cantilever, {solver}", out["dofs"], time.perf_counter() - t,
                     out["tip"]["displacement"][2], out["steps"][-1]["linear_iterations"]))
    return rows


def with_solid(scene, **solid):
    sc = json.loads(json.dumps(scene))
    sc.setdefault("solid", {}).update(solid)
    return sc


def estimate_key(name: str) -> str:
    """The error_estimate key that estimates a case's quantity."""
    if "torsion" in name:
        return "tip.rotation"
    if "frequency" in name:
        return "frequencies_hz"
    return "tip.position"


def estimate_value(est: dict, key: str) -> float:
    head, _, tail = key.partition(".")
    return float(est[head][tail] if tail else est[head])


def case_rows(quick: bool, mpi: bool, estimate: bool) -> list[dict]:
    """Every case on three meshes (no estimate: the solve's own cost), the finest again with
    its error estimate (its cost and value) and the case without a size (accuracy 1e-3, the
    default: a reference solution)."""
    rows = []
    for name, build, quantity, ref, h in cases(quick):
        qs, dofs, times = [], [], []
        for level in LEVELS:
            scene = with_solid(build(h * level), error_estimate=False)
            t = time.perf_counter()
            out = run_scene(scene)
            times.append(time.perf_counter() - t)
            qs.append(quantity(out))
            dofs.append(out["dofs"])
        est, p = mesh_estimate([h * lv for lv in LEVELS], qs)
        row = {"case": name, "dofs": dofs[-1], "wall_time": times[-1], "value": qs[-1],
               "reference": ref, "error": qs[-1] / ref - 1, "mesh_error_estimate": est / abs(ref),
               "observed_order": p, "dofs_levels": dofs, "values": qs, "times": times,
               "errors": [abs(q / ref - 1) for q in qs]}
        if estimate:
            key = estimate_key(name)
            out = run_scene(build(h * LEVELS[-1]))
            e = out["error_estimate"]
            row.update(estimate=estimate_value(e, key), estimate_key=key,
                       estimate_time=e["time"], estimate_note=e.get("note", ""),
                       estimate_order=(e.get("order") or {}).get(key))
            acc_scene = build(h)
            acc_scene["solid"].pop("size", None)
            acc_scene["solid"].pop("axial_size", None)
            t = time.perf_counter()
            acc = run_scene(acc_scene)
            row.update(accuracy_time=time.perf_counter() - t, accuracy_dofs=acc["dofs"],
                       accuracy_error=abs(quantity(acc) / ref - 1),
                       accuracy_estimate=acc["error_estimate"]["max"],
                       accuracy_reached=acc["accuracy"]["reached"],
                       accuracy_levels=[lv["dofs"] for lv in acc["accuracy"]["levels"]])
        if mpi:
            par = run_mpi(with_solid(build(h * LEVELS[-1]), error_estimate=False))
            row["wall_time_np2"] = par["process_time"]
            row["np2_minus_serial"] = quantity(par) / qs[-1] - 1
        rows.append(row)
        print(f"{name}: dofs {dofs}, times {[round(t, 2) for t in times]}, "
              f"error {row['error']:+.3e}", file=sys.stderr, flush=True)
    return rows


def print_case_rows(rows, mpi: bool, estimate: bool) -> None:
    hdr = "| case | dofs | wall time (s) | error vs reference | mesh error (est.) |"
    sep = "|---|---:|---:|---:|---:|"
    if mpi:
        hdr += " wall time -n 2 (s) | -n 2 minus serial |"
        sep += "---:|---:|"
    print(hdr)
    print(sep)
    for r in rows:
        line = (f"| {r['case']} | {r['dofs']} | {r['wall_time']:.2f} | {r['error']:+.2e} | "
                f"{r['mesh_error_estimate']:.1e} (p={r['observed_order']:.1f}) |")
        if mpi:
            line += f" {r['wall_time_np2']:.2f} | {r['np2_minus_serial']:+.1e} |"
        print(line)
    if not estimate:
        return
    print("\n### The error estimate of the finest mesh, and accuracy: 1e-3 (no size)\n")
    print("| case | estimate (key, order) | its cost (s) | error vs reference | "
          "error / estimate | accuracy 1e-3: dofs of the levels | its time (s) | its error vs "
          "reference | its estimate |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        ratio = abs(r["error"]) / r["estimate"] if r["estimate"] > 0 else float("nan")
        order = "-" if r["estimate_order"] is None else f"{r['estimate_order']:.1f}"
        print(f"| {r['case']} | {r['estimate']:.1e} ({r['estimate_key']}, p={order}) | "
              f"{r['estimate_time']:.2f} | {abs(r['error']):.1e} | {ratio:.2f} | "
              f"{' '.join(str(d) for d in r['accuracy_levels'])} | {r['accuracy_time']:.1f} | "
              f"{r['accuracy_error']:.1e} | {r['accuracy_estimate']:.1e}"
              f"{'' if r['accuracy_reached'] else ' (not reached)'} |")


def accuracy_large(mpi: bool, tol: float = 1e-4) -> list[dict]:
    """accuracy: 1e-4 on the square cantilever of the large rows (graded layers, the default
    mesh refined), weak and full clamp, 1 and 2 ranks: levels, dofs, time."""
    rows = []
    for clamp in ("mean", "full"):
        scene = square_cantilever(clamp=clamp, accuracy=tol)
        t = time.perf_counter()
        out = run_scene(scene)
        row = {"clamp": clamp, "time_1": time.perf_counter() - t, "dofs": out["dofs"],
               "levels": [lv["dofs"] for lv in out["accuracy"]["levels"]],
               "estimate": out["error_estimate"]["max"], "reached": out["accuracy"]["reached"],
               "tip": out["tip"]["displacement"][2]}
        if mpi:
            par = run_mpi(scene)
            row["time_2"] = par["wall_total"]
        rows.append(row)
        print(f"accuracy {tol:g}, clamp {clamp}: {row}", file=sys.stderr, flush=True)
    return rows


def print_accuracy_large(rows, mpi: bool, tol: float = 1e-4) -> None:
    print(f"\n### accuracy: {tol:g} on the square cantilever L/h = 20 (graded layers)\n")
    hdr = "| clamp | levels (dofs) | reached | estimate | time, 1 rank (s) |"
    sep = "|---|---:|---:|---:|---:|"
    if mpi:
        hdr += " time, 2 ranks (s) |"
        sep += "---:|"
    print(hdr)
    print(sep)
    for r in rows:
        line = (f"| {r['clamp']} | {' '.join(str(d) for d in r['levels'])} | {r['reached']} | "
                f"{r['estimate']:.1e} | {r['time_1']:.1f} |")
        if mpi:
            line += f" {r['time_2']:.1f} |"
        print(line)


def plot(rows, docs: bool) -> None:
    """Run time against error vs the reference, one panel per case (_plots.py)."""
    from _plots import figure_path, time_error_figure

    panels = []
    for r in rows:
        series = [{"label": "3 meshes (no estimate)", "times": r["times"],
                   "errors": r["errors"], "annotate": [str(d) for d in r["dofs_levels"]]}]
        if "estimate" in r:
            series.append({"label": "finest, with its estimate (estimated error)",
                           "marker": "s", "line": False,
                           "times": [r["wall_time"] + r["estimate_time"]],
                           "errors": [r["estimate"]]})
            series.append({"label": "accuracy 1e-3 (default, no size)", "marker": "*",
                           "line": False, "size": 9, "times": [r["accuracy_time"]],
                           "errors": [r["accuracy_error"]]})
        panels.append((r["case"], series))
    time_error_figure(figure_path("solid", docs), panels,
                      "3D solid: run time against error vs the reference "
                      "(benchmarks/solid.py)", columns=4)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer cases")
    ap.add_argument("--docs", action="store_true",
                    help="also write this output as the docs page docs/benchmarks/solid.md")
    ap.add_argument("--mpi", action="store_true", help="also time on 2 ranks")
    ap.add_argument("--large", action="store_true", help="add the 0.2M-dof direct/iterative "
                    "case, the solver-by-size rows and accuracy 1e-4 on the large cantilever")
    ap.add_argument("--only", help="comma-separated parts to run: cases, solvers, accuracy, "
                    "large (default: cases, and with --large the others)")
    ap.add_argument("--no-estimate", action="store_true", help="cases without their estimate "
                    "and accuracy columns")
    ap.add_argument("--json", help="write the rows to this file")
    args = ap.parse_args(argv)
    parts = (set(args.only.split(",")) if args.only else
             {"cases"} | ({"solvers", "accuracy", "large"} if args.large else set()))
    results: dict = {}
    # warm the form cache (first JIT compilation is not what we measure)
    for _name, build, _q, _ref, h in cases(True)[:1]:
        run_scene(build(h))
    if "cases" in parts:
        rows = case_rows(args.quick, args.mpi, not args.no_estimate)
        results["cases"] = rows
        if MPI.COMM_WORLD.rank == 0:
            print_case_rows(rows, args.mpi, not args.no_estimate)
            plot(rows, args.docs)
    if "large" in parts and MPI.COMM_WORLD.rank == 0:
        print()
        print("| case | dofs | wall time (s) | tip deflection | Krylov iterations |")
        print("|---|---:|---:|---:|---:|")
        for name, d, t, w, its in large_case():
            print(f"| {name} | {d} | {t:.1f} | {w:.9e} | {its} |")
    if "solvers" in parts:
        results["solvers"] = solver_rows(args.mpi)
        print_solver_rows(results["solvers"], args.mpi)
    if "accuracy" in parts:
        results["accuracy_large"] = accuracy_large(args.mpi)
        print_accuracy_large(results["accuracy_large"], args.mpi)
    if args.json and MPI.COMM_WORLD.rank == 0:
        pathlib.Path(args.json).write_text(json.dumps(results, indent=1, default=float))


if __name__ == "__main__":
    from _docs_page import docs_page

    with docs_page("solid", __doc__):
        main()
