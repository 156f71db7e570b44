"""Benchmark: section analyses, run time against error, with sectionproperties in the same run.

    .venv/bin/python benchmarks/sections.py [--quick] [--no-peers]

Prints a table of (tool, section, element order, mesh size, cells, dofs, analysis time, whole
process time without the error estimate (like the peers, which give none), relative errors of J,
shear centre and shear factor against their references, our estimate of the J error, the
estimate's own time, and the whole process with the estimate the calculator gives by default),
the estimate's honesty (estimate / true error) and cost,
then equal-accuracy speed-ups and the 50,000-cell timing. sectionproperties (PyPI) runs in its own
virtual environment `.venv-peers` (made on first use: `pip install sectionproperties`; it must not
go into `.venv`, whose numpy/vtk come from Debian), as separate processes.

References: rectangle 1x2 J from the series of Timoshenko & Goodier sec. 109, shear centre (0, 0)
by symmetry, shear factor 5/6 at nu = 0 (exact parabolic flexure stress); circle R = 1, J = pi/2,
energy shear factor at nu = 0.3 from Love's exact flexure stresses (0.850671..., see
tests/test_sections_shear.py); channel: no closed form, reference = our P3 solution at
h = 0.004, three times finer than the finest row (the run prints its change from h = 0.008).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))
PEERS = ROOT / ".venv-peers"


def J_rectangle(a, b, terms=4001):
    a, b = max(a, b), min(a, b)
    n = np.arange(1, terms, 2)
    return a * b**3 / 3 * (1 - 192 * b / (math.pi**5 * a)
                           * np.sum(np.tanh(n * math.pi * a / (2 * b)) / n**5))


def love_k(nu):
    from test_sections_shear import love_circle_energy_factor

    return love_circle_energy_factor(nu)


CH = {"d": 1.0, "b": 0.5, "t": 0.05}


def our_region(case):
    if case == "rectangle":
        return {"material": "m", "shape": "rectangle", "width": 1.0, "height": 2.0}
    if case == "circle":
        return {"material": "m", "shape": "circle", "radius": 1.0}
    # sectionproperties' channel: web on the left at x = 0, bottom flange at y = 0
    return {"material": "m", "shape": "channel", "depth": CH["d"], "width": CH["b"],
            "flange_thickness": CH["t"], "web_thickness": CH["t"],
            "center": [CH["b"] / 2, CH["d"] / 2]}


NU = {"rectangle": 0.0, "circle": 0.3, "channel": 0.3}


def spec(case, size, order, estimate=True):
    return {"materials": {"m": {"E": 1.0, "nu": NU[case]}}, "regions": [our_region(case)],
            "mesh": {"size": size, "order": order, "error_estimate": estimate}}


def run_ours(case, size, order, analyses=("torsion", "shear"), estimate=False):
    """One of our runs: the result of the analyses alone, mesh and analysis times, and with
    ``estimate`` the error estimate (crosssections.accuracy, the h/2 mesh) with its own time."""
    from crosssections import Section

    t0 = time.perf_counter()
    with Section(spec(case, size, order)) as s:
        t1 = time.perf_counter()
        r = s.results(list(analyses), estimate=False)  # the analysis alone
        t2 = time.perf_counter()
        est = s.estimate(list(analyses)) if estimate else None
    return r, t1 - t0, t2 - t1, est


def our_process_time(case, size, order, estimate=False):
    """The calculator's whole process (imports, mesh, torsion and shear), with or without the
    error estimate it gives by default (the peers give none: the like-for-like column is
    without)."""
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        json.dump(spec(case, size, order, estimate), f)
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "crosssections", "analyze", f.name, "--analyses",
                    "torsion,shear"], check=True, capture_output=True, cwd=ROOT)
    dt = time.perf_counter() - t0
    os.unlink(f.name)
    return dt


def ensure_peers() -> bool:
    py = PEERS / "bin" / "python"
    if py.exists() and subprocess.run([str(py), "-c", "import sectionproperties"],
                                      capture_output=True).returncode == 0:
        return True
    print("# installing sectionproperties into .venv-peers (once)", flush=True)
    try:
        subprocess.run(["/usr/bin/python3", "-m", "venv", str(PEERS)], check=True)
        subprocess.run([str(py), "-m", "pip", "install", "-q", "sectionproperties"], check=True)
    except (subprocess.CalledProcessError, FileNotFoundError) as e:
        print(f"# sectionproperties not available: {e}")
        return False
    return True


def run_peer(case, mesh_size, n=64):
    c = {"case": case, "mesh_size": mesh_size, "nu": NU[case], "n": n, **CH}
    t0 = time.perf_counter()
    p = subprocess.run([str(PEERS / "bin" / "python"),
                        str(ROOT / "benchmarks" / "_sectionproperties_runner.py"),
                        json.dumps(c)], capture_output=True, text=True)
    dt = time.perf_counter() - t0
    if p.returncode != 0:
        raise RuntimeError(p.stderr)
    out = json.loads(p.stdout.strip().splitlines()[-1])
    out["t_process"] = dt
    return out


def plot(rows, docs: bool) -> None:
    """Analysis time against the error of J, one panel per section: ours per element order,
    sectionproperties' (polygon circles of n = 64 and 256 sides) on the same axes."""
    from _plots import figure_path, time_error_figure

    colors = {1: "tab:blue", 2: "tab:orange", 3: "tab:green"}
    panels = []
    for case in ("rectangle", "circle", "channel"):
        series = []
        for order in (1, 2, 3):
            rs = [r for r in rows if r["tool"] == "rodfem" and r["case"] == case
                  and r["order"] == order]
            if rs:
                series.append({"label": f"rodfem P{order}", "times": [r["t_analysis"] for r in rs],
                               "errors": [r["J_err"] for r in rs], "color": colors[order]})
        for label in sorted({r["case"] for r in rows if r["tool"] == "sectionproperties"
                             and r["case"].startswith(case)}):
            rs = [r for r in rows if r["tool"] == "sectionproperties" and r["case"] == label]
            series.append({"label": f"sectionproperties {label[len(case):] or ''}".strip(),
                           "times": [r["t_analysis"] for r in rs],
                           "errors": [r["J_err"] for r in rs], "marker": "s",
                           "color": "tab:red" if label.endswith("256)") or label == case
                           else "tab:purple"})
        panels.append((f"{case}: J", series))
    time_error_figure(figure_path("sections", docs), panels,
                      "Sections: analysis time against the error of J (torsion and shear "
                      "analyses)", xlabel="analysis time [s]", ylabel="relative error of J")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="fewer mesh sizes")
    ap.add_argument("--docs", action="store_true",
                    help="also write this output as the docs page docs/benchmarks/sections.md")
    ap.add_argument("--no-peers", action="store_true", help="skip sectionproperties")
    args = ap.parse_args()
    rows = []
    # warm the form cache (timings below are warm)
    for case in ("rectangle", "circle", "channel"):
        for order in (1, 2, 3):
            run_ours(case, 0.5 if case != "channel" else 0.05, order, estimate=True)
    rC, _, _, _ = run_ours("channel", 0.004, 3)
    rC2, _, _, _ = run_ours("channel", 0.008, 3)
    ref_channel = {"J": rC.torsion.J, "sc": np.array(rC.shear.shear_center)}
    print(f"# channel reference (P3, h = 0.004): J = {rC.torsion.J:.10g}, shear centre = "
          f"{rC.shear.shear_center}; change from h = 0.008: "
          f"J {abs(rC2.torsion.J / rC.torsion.J - 1):.1e}, shear centre "
          f"{np.linalg.norm(np.subtract(rC2.shear.shear_center, rC.shear.shear_center)):.1e}")
    refs = {
        "rectangle": {"J": J_rectangle(1.0, 2.0), "sc": np.zeros(2), "k": 5 / 6, "L": 1.0},
        "circle": {"J": math.pi / 2, "sc": np.zeros(2), "k": love_k(0.3), "L": 1.0},
        "channel": {"J": ref_channel["J"], "sc": ref_channel["sc"], "k": None, "L": 1.0},
    }
    sizes = {"rectangle": [0.4, 0.2, 0.1, 0.05], "circle": [0.4, 0.2, 0.1, 0.05],
             "channel": [0.05, 0.025, 0.0125]}
    if args.quick:
        sizes = {k: v[:2] for k, v in sizes.items()}
    for case, hs in sizes.items():
        ref = refs[case]
        for order in (1, 2, 3):
            for h in hs:
                r, t_mesh, t_an, est = run_ours(case, h, order, estimate=True)
                sc_err = float(np.linalg.norm(np.array(r.shear.shear_center) - ref["sc"])
                               / ref["L"])
                k_err = abs(r.shear.shear_factors[0] / ref["k"] - 1) if ref["k"] else float("nan")
                rows.append(dict(tool="rodfem", case=case, order=order, size=h, cells=r.mesh.cells,
                                 dofs=r.mesh.dofs, t_analysis=t_an, t_total=t_mesh + t_an,
                                 t_process=float("nan"), J_err=abs(r.torsion.J / ref["J"] - 1),
                                 sc_err=sc_err, k_err=k_err, J_est=est["J"], t_est=est["time"],
                                 t_process_est=float("nan")))
    # whole-process times for the cheapest rows reaching 1e-6 in J
    have_peers = (not args.no_peers) and ensure_peers()
    if have_peers:
        # the rectangle down to 64,000 cells: the accuracies of 1e-7 where a whole process
        # of ours is no longer mostly imports (0.55 s of mpi4py, gmsh, dolfinx)
        peer_sizes = {"rectangle": [0.01, 0.002, 0.0005, 0.0001, 0.00005],
                      "circle": [0.01, 0.002, 0.0005], "channel": [2e-4, 5e-5]}
        if args.quick:
            peer_sizes = {k: v[:2] for k, v in peer_sizes.items()}
        for case, ms in peer_sizes.items():
            ref = refs[case]
            for m in ms:
                for n in ((64, 256) if case == "circle" else (0,)):
                    o = run_peer(case, m, n)
                    sc = np.array(o["sc_t"]) - (np.array(o["cx"]) if case == "rectangle" else 0.0)
                    sc_err = float(np.linalg.norm(sc - ref["sc"]) / ref["L"])
                    k_err = abs(o["k"][0] / ref["k"] - 1) if ref["k"] else float("nan")
                    label = case if case != "circle" else f"circle(n={n})"
                    rows.append(dict(tool="sectionproperties", case=label, order=2, size=m,
                                     cells=o["cells"], dofs=o["dofs"], t_analysis=o["t_analysis"],
                                     t_total=o["t_mesh"] + o["t_analysis"],
                                     t_process=o["t_process"],
                                     J_err=abs(o["J"] / ref["J"] - 1), sc_err=sc_err, k_err=k_err,
                                     J_est=float("nan"), t_est=float("nan"),
                                     t_process_est=float("nan")))
    # whole-process times of ours for the rows a user would pick (P3)
    for row in rows:
        if row["tool"] == "rodfem" and row["order"] == 3:
            row["t_process"] = our_process_time(row["case"], row["size"], 3)
            row["t_process_est"] = our_process_time(row["case"], row["size"], 3, estimate=True)
    hdr = (f"{'tool':<18}{'section':<15}{'P':>2}{'size':>9}{'cells':>8}{'dofs':>8}"
           f"{'analysis s':>11}{'mesh+an s':>10}{'process s':>10}{'err J':>10}{'err sc':>10}"
           f"{'err k':>10}{'est J':>10}{'est s':>8}{'proc+est s':>11}")
    print(hdr)
    print("-" * len(hdr))
    for r in rows:
        print(f"{r['tool']:<18}{r['case']:<15}{r['order']:>2}{r['size']:>9.2g}{r['cells']:>8}{r['dofs']:>8}"
              f"{r['t_analysis']:>11.4f}{r['t_total']:>10.4f}{r['t_process']:>10.3f}"
              f"{r['J_err']:>10.2e}{r['sc_err']:>10.2e}{r['k_err']:>10.2e}"
              f"{r['J_est']:>10.2e}{r['t_est']:>8.3f}{r['t_process_est']:>11.3f}")
    ests = [r for r in rows if r["tool"] == "rodfem" and r["J_err"] > 1e-11]
    ratio = [r["J_est"] / r["J_err"] for r in ests]
    cost = [r["t_est"] / r["t_analysis"] for r in ests]
    print(f"\nError estimate of J (h/2 with Richardson's factor, crosssections.accuracy): "
          f"estimate / true error {min(ratio):.3f} .. {max(ratio):.3f} over {len(ests)} rows "
          f"(true error above 1e-11); its cost {min(cost):.1f} .. {max(cost):.1f} times the "
          "analysis")
    if have_peers:
        print("\nEqual accuracy: the cheapest run of each tool reaching the error (analysis time; "
              "whole process, P3 rows for ours):")
        for case in ("rectangle", "circle", "channel"):
            for what in ("J_err", "sc_err", "k_err"):
                for tol in (1e-4, 1e-5, 1e-6, 1e-7):
                    ours = [r for r in rows if r["tool"] == "rodfem" and r["case"] == case
                            and r[what] <= tol]
                    peer = [r for r in rows if r["tool"] == "sectionproperties"
                            and r["case"].startswith(case) and r[what] <= tol]
                    if not ours:
                        continue
                    a = min(ours, key=lambda r: r["t_analysis"])
                    p3 = [r for r in ours if r["order"] == 3]
                    pa = min(p3, key=lambda r: r["t_process"]) if p3 else None
                    if not peer:
                        print(f"  {case:<10}{what[:-4]:>3} <= {tol:.0e}: "
                              f"rodfem {a['t_analysis']:.4f} s (P{a['order']}, {a['cells']} "
                              "cells); sectionproperties did not reach it in this run")
                        continue
                    b = min(peer, key=lambda r: r["t_analysis"])
                    line = (f"  {case:<10}{what[:-4]:>3} <= {tol:.0e}: "
                            f"analysis rodfem {a['t_analysis']:.4f} s "
                            f"vs sectionproperties {b['t_analysis']:.3f} s "
                            f"({b['t_analysis'] / a['t_analysis']:.0f}x)")
                    if pa is not None:
                        bp = min(peer, key=lambda r: r["t_process"])
                        line += (f"; process {pa['t_process']:.2f} s vs {bp['t_process']:.2f} s "
                                 f"({bp['t_process'] / pa['t_process']:.1f}x)")
                    print(line)
    plot(rows, args.docs)
    # 50,000 cells, every analysis
    from crosssections import Section

    s50 = {"materials": {"a": {"E": 70e9, "nu": 0.33, "rho": 2700},
                         "s": {"E": 210e9, "nu": 0.3, "rho": 7850}},
           "regions": [{"material": "a", "shape": "rectangle", "width": 1.0, "height": 2.0},
                       {"material": "s", "shape": "circle", "radius": 0.3, "center": [0.0, 0.5]}],
           "mesh": {"size": 0.0097, "order": 2}}
    t0 = time.perf_counter()
    with Section(s50) as s:
        t1 = time.perf_counter()
        r = s.results(estimate=False)  # the analyses alone (as documented)
        t2 = time.perf_counter()
        st = s.stresses({"N": 1.0, "V1": 1.0, "V2": 1.0, "M1": 1.0, "M2": 1.0, "T": 1.0})
        t3 = time.perf_counter()
    timings = ', '.join(f'{k} {v:.2f}' for k, v in r.timings.items() if k != 'mesh')
    print(f"\n50k-cell composite (P2, {r.mesh.cells} cells, {r.mesh.dofs} dofs): "
          f"mesh {t1 - t0:.2f} s, all analyses {t2 - t1:.2f} s ({timings}), "
          f"stresses {t3 - t2:.2f} s; von Mises max {st.von_mises_max:.4g}")


if __name__ == "__main__":
    from _docs_page import docs_page

    with docs_page("sections", __doc__):
        main()
