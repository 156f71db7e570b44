"""Benchmark: many sections in one process (issue 14, item 5), with sectionproperties' batch in
the same run.

    .venv/bin/python benchmarks/throughput.py [--quick] [--no-peers] [--only batch,blade] [--mpi]
                                              [--meshers layered,gmsh] [--docs]

**A batch of 20 sections.** Rectangles of width b = 1 and depths d = 1, 1.2, ..., 4.8 (E = 1,
nu = 0), torsion and shear analyses (J, shear centre, shear stiffness; sectionproperties'
geometric and warping analyses), the accuracy measured as the largest relative error of J over
the batch against the series of Timoshenko & Goodier sec. 109 (benchmarks/sections.py's
J_rectangle). Each
row is one whole process over the 20 sections (imports, meshes, solves, output): ours is
``python -m crosssections analyze s00.json ... s19.json --analyses torsion,shear --json-dir D``
with ``mesh.error_estimate: false`` (sectionproperties gives no estimate; the default estimate
adds about 1.3-3.8 times each analysis, benchmarks/sections.py), sectionproperties' is one
Python process that loops over the 20 (``_sectionproperties_batch.py``, in ``.venv-peers``).
Ours at P2 and P3 over mesh sizes, theirs (P2 triangles) over maximum cell areas. Then, for
each accuracy from 1e-4 to 1e-7, the cheapest process of each tool reaching it and the ratio
(goal: ours at least 10 times faster).

**A 50-station blade.** The blade example (crosssections/examples/blade.yaml: NACA 4418, biax
skins, UD spar caps, balsa-cored trailing edge, one sandwich web; orthotropic plies, so the
fully coupled anisotropic analysis) at 50 stations whose chord tapers linearly from 2.0 m to
0.6 m and whose twist goes from 12 to 0 degrees, the mesh size scaled with the chord (about 10k
cells each), the 6x6 stiffness and the mass matrix per station, one process (goal: under a
minute on this 2-core machine), once with each mesher (``--meshers``): ``mesh.mesher:
layered`` (crosssections.layered: the plies meshed directly in layers) and ``gmsh`` (the OCC
plies meshed by gmsh, the default). There is no peer in the run (sectionproperties has no
anisotropic 6x6; VABS and BECAS are not installable here). The error estimate of one station
(the root) is reported from its own run, and the two meshers' 6x6 matrices are compared station
by station. With ``--mpi`` the same stations also run as one command under ``mpirun -n 2``
(``crosssections analyze`` spreads several specs over the ranks).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

DEPTHS = [1.0 + 0.2 * k for k in range(20)]


def analyze(files: list[str], analyses: str, out: Path, ranks: int = 1) -> float:
    """One process of the calculator over ``files`` (``--json-dir out``; ``ranks`` > 1: under
    ``mpirun -n ranks``, the specs spread over the ranks): its wall time."""
    cmd = [sys.executable, "-m", "crosssections", "analyze", *files, "--analyses", analyses,
           "--json-dir", str(out), "-q"]
    env = None
    if ranks > 1:
        cmd = ["mpirun", "-n", str(ranks), "--mca", "btl", "self,sm", *cmd]
        env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, cwd=ROOT, env=env)
    return time.perf_counter() - t0


def ours_batch(size: float, order: int) -> dict:
    """One process of the calculator over the 20 rectangles: its wall time and errors."""
    from sections import J_rectangle  # [TG] sec. 109

    with tempfile.TemporaryDirectory() as d:
        files = []
        for k, depth in enumerate(DEPTHS):
            f = Path(d) / f"s{k:02d}.json"
            f.write_text(json.dumps({
                "materials": {"m": {"E": 1.0, "nu": 0.0}},
                "regions": [{"material": "m", "shape": "rectangle", "width": 1.0,
                             "height": depth}],
                "mesh": {"size": size, "order": order, "error_estimate": False}}))
            files.append(str(f))
        out = Path(d) / "out"
        dt = analyze(files, "torsion,shear", out)
        errs, cells = [], 0
        for k, depth in enumerate(DEPTHS):
            r = json.loads((out / f"s{k:02d}.json").read_text())
            errs.append(abs(r["J"] / J_rectangle(1.0, depth) - 1))
            cells += r["mesh"]["cells"]
    return {"tool": "rodfem", "setting": f"P{order}, size {size:g}", "cells": cells,
            "t_process": dt, "err": max(errs)}


def peer_batch(area: float) -> dict:
    from sections import PEERS

    t0 = time.perf_counter()
    p = subprocess.run([str(PEERS / "bin" / "python"),
                        str(ROOT / "benchmarks" / "_sectionproperties_batch.py"),
                        json.dumps({"mesh_size": area, "sections": [[1.0, d] for d in DEPTHS]})],
                       capture_output=True, text=True)
    dt = time.perf_counter() - t0
    if p.returncode != 0:
        raise RuntimeError(p.stderr)
    from sections import J_rectangle  # [TG] sec. 109

    o = json.loads(p.stdout.strip().splitlines()[-1])
    errs = [abs(s["J"] / J_rectangle(1.0, d) - 1) for s, d in zip(o["sections"], DEPTHS)]
    return {"tool": "sectionproperties", "setting": f"P2, area {area:g}",
            "cells": sum(s["cells"] for s in o["sections"]), "t_process": dt, "err": max(errs)}


def batch(args) -> list[dict]:
    from sections import ensure_peers

    rows = []
    ladders = {3: [0.4, 0.2, 0.1, 0.07, 0.05, 0.035], 2: [0.2, 0.1, 0.05, 0.025]}
    if args.quick:
        ladders = {3: [0.2, 0.1], 2: [0.1]}
    ours_batch(0.5, 2)  # warm the form cache (the timings below are warm, as a user's are)
    ours_batch(0.5, 3)
    for order, sizes in ladders.items():
        for h in sizes:
            rows.append(ours_batch(h, order))
            print(f"  # {rows[-1]}", flush=True)
    if not args.no_peers and ensure_peers():
        areas = [1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 5e-5] if not args.quick else [1e-2, 3e-3]
        for a in areas:
            rows.append(peer_batch(a))
            print(f"  # {rows[-1]}", flush=True)
            if rows[-1]["err"] < 1e-7 or rows[-1]["t_process"] > args.peer_budget:
                break
    print("\n### A batch of 20 rectangles (b = 1, d = 1 ... 4.8), one process each\n")
    print("| tool | setting | cells (20 sections) | process [s] | max error of J |")
    print("|------|---------|---------------------|-------------|----------------|")
    for r in rows:
        print(f"| {r['tool']} | {r['setting']} | {r['cells']} | {r['t_process']:.2f} | "
              f"{r['err']:.2e} |")
    print("\n### Equal accuracy: the cheapest process reaching the error\n")
    print("| max error of J <= | rodfem [s] | sectionproperties [s] | speed-up |")
    print("|-------------------|------------|-----------------------|----------|")
    for tol in (1e-4, 1e-5, 1e-6, 1e-7):
        a = [r for r in rows if r["tool"] == "rodfem" and r["err"] <= tol]
        b = [r for r in rows if r["tool"] == "sectionproperties" and r["err"] <= tol]
        ta = min(a, key=lambda r: r["t_process"]) if a else None
        tb = min(b, key=lambda r: r["t_process"]) if b else None
        fa = f"{ta['t_process']:.2f} ({ta['setting']})" if ta else "not reached"
        fb = f"{tb['t_process']:.2f} ({tb['setting']})" if tb else "not reached in this run"
        sp = f"{tb['t_process'] / ta['t_process']:.1f}x" if ta and tb else "-"
        print(f"| {tol:.0e} | {fa} | {fb} | {sp} |")
    return rows


def plot(rows, docs: bool) -> None:
    from _plots import figure_path, time_error_figure

    series = []
    for tool, order, color in (("rodfem", "P2", "tab:orange"), ("rodfem", "P3", "tab:green"),
                               ("sectionproperties", "P2", "tab:red")):
        rs = [r for r in rows if r["tool"] == tool and r["setting"].startswith(order)]
        if rs:
            series.append({"label": f"{tool} {order}", "times": [r["t_process"] for r in rs],
                           "errors": [r["err"] for r in rs], "color": color,
                           "marker": "s" if tool != "rodfem" else "o"})
    time_error_figure(figure_path("throughput", docs),
                      [("20 rectangles, one process", series)],
                      "A batch of 20 sections: whole-process time against the largest error "
                      "of J", xlabel="process time [s]", ylabel="max relative error of J",
                      columns=1)


def _rel_diff(a, b) -> float:
    import numpy as np

    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(np.abs(a - b).max() / np.abs(a).max())


def _scaled_diff(a, b) -> float:
    """max |a_ij - b_ij| / sqrt(a_ii a_jj): the difference of two 6x6 matrices entry by entry,
    each relative to its own row's and column's diagonal (the shear and torsion entries are
    3-4 orders below EA, and a difference relative to the largest entry would hide them)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    d = np.sqrt(np.abs(np.outer(np.diag(a), np.diag(a))))
    return float((np.abs(a - b) / d).max())


def _station_files(base: dict, n: int, size: float, mesher: str, d: Path) -> list[str]:
    """The n stations' spec files: chord 2.0 -> 0.6 m, twist 12 -> 0 degrees, the mesh size
    scaled with the chord, no error estimate."""
    files = []
    for i in range(n):
        t = i / (n - 1)
        chord = 2.0 + (0.6 - 2.0) * t
        spec = json.loads(json.dumps(base))
        spec["name"] = f"station{i:02d}"
        reg = spec["regions"][0]
        reg["chord"] = chord
        reg["angle_deg"] = 12.0 * (1 - t)
        spec["mesh"] = {"size": size * chord / 1.5, "order": 2, "error_estimate": False,
                        "mesher": mesher}
        f = d / f"station{i:02d}.json"
        f.write_text(json.dumps(spec))
        files.append(str(f))
    return files


def blade(args) -> None:
    from crosssections.cli import example_path
    from crosssections.schema import load_yaml

    base = load_yaml(example_path("blade").read_text())
    n = 8 if args.quick else 50
    rows, stiff = [], {}
    for mesher in args.meshers.split(","):
        with tempfile.TemporaryDirectory() as d:
            files = _station_files(base, n, args.blade_size, mesher, Path(d))
            out = Path(d) / "out"
            dt = analyze(files, "stiffness,mass", out)
            res = [json.loads((out / f"station{i:02d}.json").read_text()) for i in range(n)]
            stiff[mesher] = [r["stiffness_matrix"] for r in res]
            dt2, same = None, None
            if args.mpi:  # the same stations spread over 2 ranks (mpirun, one command)
                out2 = Path(d) / "out2"
                dt2 = analyze(files, "stiffness,mass", out2, ranks=2)
                same = max(_rel_diff(r["stiffness_matrix"], json.loads(
                    (out2 / f"station{i:02d}.json").read_text())["stiffness_matrix"])
                    for i, r in enumerate(res))
            cells = [r["mesh"]["cells"] for r in res]
            tm = sum(r["timings"].get("mesh", 0.0) for r in res)
            ta = sum(v for r in res for k, v in r["timings"].items()
                     if k != "mesh" and not k.startswith("anisotropic_"))
            # the root station with its error estimate (its own run)
            f = files[0]
            spec = json.loads(Path(f).read_text())
            spec["mesh"]["error_estimate"] = True
            Path(f).write_text(json.dumps(spec))
            t1 = time.perf_counter()
            subprocess.run([sys.executable, "-m", "crosssections", "analyze", f, "--analyses",
                            "stiffness,mass", "--json", str(out / "root.json"), "-q"],
                           check=True, cwd=ROOT)
            t_root = time.perf_counter() - t1
            root = json.loads((out / "root.json").read_text())
        rows.append((mesher, n, cells, dt, tm, ta, dt2, same, t_root,
                     root.get("error_estimate") or {}))
    nan = float("nan")
    print(f"\n### A {n}-station blade, one process\n")
    print("| mesher | stations | cells per station | process [s] | meshing [s] | analyses [s] | "
          "per station [s] | root's estimate: 6x6, mass |")
    print("|--------|----------|-------------------|-------------|-------------|--------------|"
          "-----------------|----------------------------|")
    for mesher, n_, cells, dt, tm, ta, _, _, _, est in rows:
        print(f"| {mesher} | {n_} | {min(cells)}-{max(cells)} | {dt:.1f} | {tm:.1f} | "
              f"{ta:.1f} | {dt / n_:.2f} | {est.get('stiffness_matrix', nan):.1e}, "
              f"{est.get('mass_matrix', nan):.1e} |")
    for mesher, n_, _, dt, _, _, dt2, same, _, _ in rows:
        if dt2 is not None:
            print(f"\nThe same {n_} stations meshed by {mesher} under `mpirun -n 2` (spread "
                  f"over the ranks, one command): {dt2:.1f} s, {dt / dt2:.2f}x the one-rank "
                  f"process; the 6x6 matrices the same to {same:.1e} (largest entry difference "
                  "/ largest entry).")
    print("\nThe root station's estimate is h/2 (crosssections.accuracy), each in its own "
          "process (" + ", ".join(f"{r[0]} {r[8]:.1f} s" for r in rows) + ").")
    if len(stiff) == 2:
        (m0, k0), (m1, k1) = stiff.items()
        diff = max(_scaled_diff(a, b) for a, b in zip(k0, k1))
        fro = [float(np.linalg.norm(np.subtract(a, b)) / np.linalg.norm(b))
               for a, b in zip(k0, k1)]
        e0, e1 = rows[0][9].get("stiffness_matrix", nan), rows[1][9].get("stiffness_matrix", nan)
        print(f"\nThe two meshers' 6x6 matrices over the {n} stations: entry by entry (max "
              f"|K_ij({m0}) - K_ij({m1})| / sqrt(K_ii K_jj)) at most {diff:.1e}; as the "
              f"estimate measures them (Frobenius, relative) at most {max(fro):.1e}, at the "
              f"root {fro[0]:.1e} against the sum of the two estimates {e0 + e1:.1e}.")

def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="a few rows only")
    ap.add_argument("--no-peers", action="store_true", help="skip sectionproperties")
    ap.add_argument("--only", default="batch,blade", help="parts: batch, blade")
    ap.add_argument("--peer-budget", type=float, default=300.0,
                    help="stop refining sectionproperties' batch after a process this long [s]")
    ap.add_argument("--blade-size", type=float, default=0.004,
                    help="the blade's mesh size at a chord of 1.5 m (scaled with the chord)")
    ap.add_argument("--docs", action="store_true",
                    help="also write this output as the docs page docs/benchmarks/throughput.md")
    ap.add_argument("--meshers", default="layered,gmsh",
                    help="the blade's meshers, each a run of its own (mesh.mesher)")
    ap.add_argument("--mpi", action="store_true",
                    help="also run the blade's stations spread over 2 ranks (mpirun -n 2)")
    args = ap.parse_args()
    parts = set(args.only.split(","))
    if "batch" in parts:
        plot(batch(args), args.docs)
    if "blade" in parts:
        blade(args)


if __name__ == "__main__":
    from _docs_page import docs_page

    with docs_page("throughput", __doc__):
        main()
