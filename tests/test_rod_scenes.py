"""Scenes and the command line: the OUT contract, bad scenes, outputs, sections, loads, supports.

Expected values: [EB] Euler-Bernoulli cantilever under a uniform load q: w = q L^4/(8 EI); bar
stretched by delta: N = EA delta / L; [RU] a rod bent into a circle by a prescribed end rotation
phi carries m = EI phi / L; static equilibrium of the whole rod for reactions.
"""

from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import pytest
import yaml

from conftest import read_json, run_module, section_spec
from rod_fixtures import cantilever, rot_to_vec, run

BEND = {
    "name": "45-degree bend",
    "rod": {"centerline": {"kind": "arc", "radius": 100, "angle_deg": 45, "start": [0, 0, 0],
                           "tangent": [1, 0, 0], "normal": [0, 1, 0]},
            "d1": [0, 0, 1], "twist_deg": [0, 0], "elements": 8, "degree": 2},
    "section": {"EA": 1.0e7, "GA1": 5.0e6, "GA2": 5.0e6, "GJ": 8.333e5, "EI1": 8.333e5,
                "EI2": 8.333e5},
    "model": "cosserat",
    "supports": [{"at": "start", "clamp": True}],
    "loads": [{"at": "end", "force": [0, 0, 600]}],
    "analysis": {"kind": "static", "steps": 3},
}


def _write(tmp_path, scene, name="scene.yaml"):
    p = tmp_path / name
    p.write_text(yaml.safe_dump(scene) if name.endswith(".yaml") else json.dumps(scene))
    return p


def test_cli_out_contract(tmp_path):
    scene = _write(tmp_path, BEND)
    out = tmp_path / "out.json"
    cp = run_module("rodfem", "run", str(scene), "--json", str(out))
    assert cp.returncode == 0, cp.stderr
    r = read_json(out)
    for key in ("converged", "steps", "tip", "centerline", "reactions", "wall_time"):
        assert key in r
    assert r["converged"] is True
    assert len(r["steps"]) >= 3
    for st in r["steps"]:
        assert set(st) >= {"load_factor", "newton_iterations", "tip"}
        assert len(st["tip"]["position"]) == 3
        assert np.asarray(st["tip"]["rotation"]).shape == (3, 3)
    assert r["steps"][-1]["load_factor"] == pytest.approx(1.0)
    assert np.asarray(r["centerline"]).shape == (17, 3)  # 8 P2 elements: 17 nodes
    assert r["reactions"][0]["force"] == pytest.approx([0, 0, -600], abs=1e-6)
    assert "tip position" in cp.stdout
    # the JSON form of the same scene gives the same answer
    scene_j = _write(tmp_path, BEND, "scene.json")
    cp2 = run_module("rodfem", "run", str(scene_j), "--json", str(tmp_path / "o2.json"))
    assert cp2.returncode == 0
    assert read_json(tmp_path / "o2.json")["tip"]["position"] == pytest.approx(
        r["tip"]["position"], rel=1e-12)


@pytest.mark.parametrize("mutate,needle", [
    (lambda s: s.update(colour="red"), "unknown key(s) ['colour'] in scene"),
    (lambda s: s["rod"].update(elemnts=8), "unknown key(s) ['elemnts'] in rod"),
    (lambda s: s["loads"][0].update(forse=[0, 0, 1]), "unknown key(s) ['forse'] in loads[0]"),
    (lambda s: s.update(supports=[]), "the rod has no support"),
    (lambda s: s["loads"][0].update(at=[0.0, 0.0, 5.0]), "is not on the rod"),
    (lambda s: s["loads"][0].update(at=500.0), "is not on the rod"),
    (lambda s: s["section"].update(EI1=-1.0), "section.EI1 = -1.0 must be positive"),
    (lambda s: s["section"].update(GA2=0), "section.GA2 = 0.0 must be positive"),
    (lambda s: s.update(model="beam"), "model must be one of"),
    (lambda s: s["rod"]["centerline"].update(kind="spline"), "rod.centerline.kind"),
    (lambda s: s["analysis"].update(kind="explicit"), "analysis.kind must be one of"),
    (lambda s: s["analysis"].update(kind="dynamic", steps=None), "unknown key(s) ['steps']"),
    (lambda s: s.update(analysis={"kind": "dynamic", "dt": 0.1}), "analysis needs t_end"),
    (lambda s: s.update(section={"stiffness": np.eye(6).tolist()[:5]}), "6x6"),
    (lambda s: s.update(section={"stiffness": (-np.eye(6)).tolist()}), "must be positive"),
])
def test_bad_scenes_exit_2_with_one_clear_line(tmp_path, mutate, needle):
    sc = copy.deepcopy(BEND)
    mutate(sc)
    p = _write(tmp_path, sc)
    cp = run_module("rodfem", "run", str(p))
    assert cp.returncode == 2
    err = cp.stderr.strip()
    assert err.count("\n") == 0, err  # one line, no traceback
    assert err.startswith("rodfem: error: ") and needle in err


def test_unreadable_scenes_exit_2(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("rod: [1\n")
    for args in (["run", str(tmp_path / "missing.yaml")], ["run", str(bad)],
                 ["run", "--example", "nope"], ["run"]):
        cp = run_module("rodfem", *args)
        assert cp.returncode == 2 and cp.stderr.strip().count("\n") == 0, cp.stderr
        assert cp.stderr.startswith("rodfem: error: ")


def test_non_converged_scene_says_so_and_keeps_the_last_state(tmp_path):
    """The total rotation vector cannot pass 2 pi in 3D (STACK_NOTES): exit 1, converged false,
    the steps before the failure and the last converged state are written."""
    L, EI = 10.0, 100.0
    sc = cantilever(L, elements=10, degree=2, rotation="total", steps=10, max_cuts=3,
                    section={"EA": 1e4, "GA1": 1e4, "GA2": 1e4, "GJ": EI, "EI1": EI, "EI2": EI},
                    loads=[{"at": "end", "moment": [0, 0, 20 * np.pi * EI / L],
                            "force": [0, 0, 50.0]}])
    sc["output"] = {"png": "last.png"}
    p = _write(tmp_path, sc)
    out = tmp_path / "o.json"
    cp = run_module("rodfem", "run", str(p), "--json", str(out))
    assert cp.returncode == 1
    r = read_json(out)
    assert r["converged"] is False
    assert 0 < r["load_factor"] < 1
    assert r["steps"] and r["steps"][-1]["load_factor"] == pytest.approx(r["load_factor"])
    assert r["failure"]["reason"].startswith("DIVERGED")
    assert len(r["failure"]["residuals"]) >= 1
    assert "no convergence beyond load factor" in r["message"]
    assert (tmp_path / "last.png").stat().st_size > 10000


def test_outputs_png_xdmf_vtx_and_curves(tmp_path):
    sc = copy.deepcopy(BEND)
    sc["output"] = {"png": "bend.png", "plot": "curve.png", "xdmf": "bend.xdmf",
                    "vtx": "bend.bp"}
    p = _write(tmp_path, sc)
    cp = run_module("rodfem", "run", str(p), "--json", str(tmp_path / "o.json"))
    assert cp.returncode == 0, cp.stderr
    for f in ("bend.png", "curve.png", "bend.xdmf", "bend.h5"):
        assert (tmp_path / f).stat().st_size > 1000, f
    assert (tmp_path / "bend.bp").is_dir()
    from mpi4py import MPI

    from dolfinx.io import XDMFFile
    with XDMFFile(MPI.COMM_SELF, str(tmp_path / "bend.xdmf"), "r") as f:
        mesh = f.read_mesh(name="mesh")
    assert mesh.geometry.x.shape[0] == 17
    from PIL import Image
    img = np.asarray(Image.open(tmp_path / "bend.png").convert("RGB")).astype(float)
    assert img.std() > 5  # not a blank picture


def test_planar_scene_uses_the_planar_model():
    sc = copy.deepcopy(BEND)
    sc["loads"] = [{"at": "end", "force": [0, -100, 0]}]  # in the plane of the arc
    r = run(sc)
    assert r["planar"] and "planar model" in r["planar_note"]
    sc["rod"]["planar"] = False
    r3 = run(sc)
    assert not r3["planar"]
    assert r["tip"]["position"] == pytest.approx(r3["tip"]["position"], rel=1e-10)
    assert not run(BEND)["planar"]  # out-of-plane load


def test_section_from_a_spec_asks_only_for_the_stiffness(monkeypatch):
    import crosssections
    spec = section_spec({"material": "m", "shape": "rectangle", "width": 0.1, "height": 0.2},
                        materials={"m": {"E": 2.0e11, "nu": 0.3, "rho": 7800.0}}, size=0.02)
    calls, sections = [], []
    real = crosssections.Section

    class Spy(real):  # every request the rod makes, and every Section (mesh) it builds
        def __init__(self, *args, **kwargs):
            sections.append(self)
            super().__init__(*args, **kwargs)

        def results(self, analyses=None, **kwargs):  # estimate=False: the rod asks none
            calls.append(tuple(analyses))
            return super().results(analyses, **kwargs)

    monkeypatch.setattr(crosssections, "Section", Spy)
    L = 2.0
    sc = cantilever(L, elements=4, degree=2, section={"spec": spec},
                    loads=[{"at": "end", "force": [0, 0, -1e3]}])
    r = run(sc)
    assert calls == [("stiffness",)] and len(sections) == 1
    K = np.asarray(crosssections.analyze_spec(spec, analyses=["stiffness"]).stiffness_matrix)
    r2 = run(cantilever(L, elements=4, degree=2, section={"stiffness": K.tolist()},
                        loads=[{"at": "end", "force": [0, 0, -1e3]}]))
    assert r["tip"]["position"] == pytest.approx(r2["tip"]["position"], rel=1e-12)
    # bending about d1 = y by a load along -z: EI1 of the 0.1 x 0.2 rectangle, [EB] + shear
    EI1 = K[3, 3]
    assert EI1 == pytest.approx(2e11 * 0.1 * 0.2**3 / 12, rel=1e-3)
    w = -r["tip"]["displacement"][2]
    assert w == pytest.approx(1e3 * L**3 / (3 * EI1) + 1e3 * L / K[1, 1], rel=1e-6)
    # gravity needs the mass too
    calls.clear()
    sc["loads"] = [{"gravity": [0, 0, -9.81]}]
    run(sc)
    assert calls == [("stiffness", "mass")]
    # the Kirchhoff model needs no shear solve: the classical 4x4 only
    calls.clear()
    sc["loads"] = [{"at": "end", "force": [0, 0, -1e3]}]
    rk = run(dict(sc, model="kirchhoff"))
    assert calls == [("classical",)]
    assert -rk["tip"]["displacement"][2] == pytest.approx(1e3 * L**3 / (3 * EI1), rel=1e-6)


def test_section_from_files(tmp_path):
    import crosssections
    spec = section_spec({"material": "m", "shape": "rectangle", "width": 0.1, "height": 0.1},
                        size=0.02)
    res = crosssections.analyze_spec(spec, analyses=["stiffness", "mass"])
    (tmp_path / "result.json").write_text(json.dumps(res.to_dict()))
    (tmp_path / "spec.yaml").write_text(yaml.safe_dump(spec))
    tips = []
    for f in ("result.json", "spec.yaml"):
        sc = cantilever(1.0, elements=4, degree=2, section={"file": f},
                        loads=[{"at": "end", "force": [0, 0, -1e-3]}])
        sc_path = _write(tmp_path, sc, f"scene_{Path(f).stem}.yaml")
        from rodfem.scene import run_scene
        tips.append(run_scene(sc_path)["tip"]["position"])
    assert tips[0] == pytest.approx(tips[1], rel=1e-12)


def test_gravity_distributed_and_interior_point_loads():
    """Linear regime: [EB] with a uniform load; the same load as distributed force and as
    gravity; a point load at an interior point given by arc length and by coordinates."""
    L, EI, q = 2.0, 3.0, 1e-6
    sec = {"EA": 1e9, "GA1": 1e9, "GA2": 1e9, "GJ": 1.0, "EI1": EI, "EI2": EI,
           "mass_per_length": 2.0}
    a = run(cantilever(L, elements=6, degree=3, section=sec,
                       loads=[{"distributed": [0, 0, -q]}]))
    b = run(cantilever(L, elements=6, degree=3, section=sec,
                       loads=[{"gravity": [0, 0, -q / 2.0]}]))
    assert -a["tip"]["displacement"][2] == pytest.approx(q * L**4 / (8 * EI), rel=1e-6)  # [EB]
    assert a["tip"]["position"] == pytest.approx(b["tip"]["position"], rel=1e-12)
    assert a["reactions"][0]["force"][2] == pytest.approx(q * L, rel=1e-9)
    P = 1e-6
    c = run(cantilever(L, elements=6, degree=3, section=sec,
                       loads=[{"at": 0.7, "force": [0, 0, -P]}]))
    d = run(cantilever(L, elements=6, degree=3, section=sec,
                       loads=[{"at": [0.7, 0, 0], "force": [0, 0, -P]}]))
    # tip of a cantilever loaded at a: P a^2 (3 L - a) / (6 EI) ([EB]), + shear P a / GA
    aa = 0.7
    assert -c["tip"]["displacement"][2] == pytest.approx(
        P * aa**2 * (3 * L - aa) / (6 * EI) + P * aa / 1e9, rel=1e-6)
    assert c["tip"]["position"] == pytest.approx(d["tip"]["position"], rel=1e-12)


@pytest.mark.parametrize("model", ["cosserat", "kirchhoff"])
def test_gravity_acts_at_the_mass_centre(model):
    """Weight off the centreline: a straight cantilever along x with d1 = y, d2 = z and its mass
    centre at c1 d1 (source 003 (53)). Gravity g along -z then acts with the lever arm c1 d1: a
    uniform torque t = (c1 e_y) x (-mu g e_z) . e_x = -c1 mu g per length, so the tip twists by
    t L^2 / (2 GJ) (uniform torque on a cantilever, elementary statics), and the clamp carries
    the moment -t L about x. The bending is the plain uniform load: mu g L^4 / (8 EI) [EB], plus
    mu g L^2 / (2 GA) (shear). Linear regime: loads 1e-6 of the stiffnesses."""
    L, EI, GJ, GA, mu, c1, g = 2.0, 3.0, 0.5, 1e9, 2.0, 0.1, 1e-6
    M = np.zeros((6, 6))  # order (v1, v2, v3, w1, w2, w3); 1/2 int rho |v + w x x|^2 dA
    M[:3, :3] = mu * np.eye(3)
    c = np.array([c1, 0.0, 0.0])
    S = np.array([[0, -c[2], c[1]], [c[2], 0, -c[0]], [-c[1], c[0], 0]])
    M[:3, 3:] = -mu * S  # v . (w x c) = -v^T skew(c) w
    M[3:, :3] = M[:3, 3:].T
    M[3:, 3:] = np.diag([0.01, 0.01 + mu * c1**2, 0.02 + mu * c1**2])
    K = np.diag([GA, GA, 1e9, EI, EI, GJ]).tolist()
    r = run(cantilever(L, elements=6, degree=3, model=model,
                       section={"stiffness": K, "mass": M.tolist()},
                       loads=[{"gravity": [0, 0, -g]}]))
    assert r["converged"] and not r["planar"]
    t = -c1 * mu * g
    twist = rot_to_vec(r["tip"]["rotation"])[0]
    assert twist == pytest.approx(t * L**2 / (2 * GJ), rel=1e-5)
    shear = 0.0 if model == "kirchhoff" else mu * g * L**2 / (2 * GA)
    assert -r["tip"]["displacement"][2] == pytest.approx(
        mu * g * L**4 / (8 * EI) + shear, rel=1e-5)
    react = r["reactions"][0]
    assert react["force"][2] == pytest.approx(mu * g * L, rel=1e-9)
    assert react["moment"][0] == pytest.approx(-t * L, rel=1e-6)


def test_follower_moment_rolls_up_like_a_dead_one_and_follower_force_turns():
    """A moment about a fixed axis in a planar roll-up is the same dead or follower [RU]; a
    follower tip force stays normal to the tip (it turns with the section)."""
    L, EI = 10.0, 2.0
    M = 2 * np.pi * 0.75 * EI / L
    sec = {"EA": 1e4, "GA1": 1e4, "GA2": 1e4, "GJ": 1.0, "EI1": EI, "EI2": EI}
    dead = run(cantilever(L, elements=16, degree=3, section=sec, steps=4,
                          loads=[{"at": "end", "moment": [0, M, 0]}]))
    fol = run(cantilever(L, elements=16, degree=3, section=sec, steps=4,
                         loads=[{"at": "end", "moment": [0, M, 0], "follower": True}]))
    assert fol["tip"]["position"] == pytest.approx(dead["tip"]["position"], abs=1e-9)
    F = 0.5
    r = run(cantilever(L, elements=16, degree=3, section=sec, steps=4,
                       loads=[{"at": "end", "force": [0, 0, F], "follower": True}]))
    assert r["converged"]
    d3 = np.array(r["tip"]["directors"])[:, 2]
    react = np.array(r["reactions"][0]["force"])
    # the reaction balances the follower force, which is the tip rotation applied to (0, 0, F)
    Ptip = np.array(r["tip"]["rotation"])
    assert react == pytest.approx(-Ptip @ [0, 0, F], abs=1e-8)
    assert abs(react @ d3) < 1e-8  # still normal to the tip tangent


def test_prescribed_rotation_and_displacement_supports():
    """[RU]: the end rotated by a prescribed 2 pi about y rolls the rod into a full circle with
    end moments EI 2 pi / L; a bar stretched by delta carries EA delta / L."""
    L, EI, EA = 10.0, 2.0, 50.0
    sec = {"EA": EA, "GA1": 1e4, "GA2": 1e4, "GJ": 1.0, "EI1": EI, "EI2": EI}
    sc = cantilever(L, elements=16, degree=3, section=sec, steps=8)
    sc["supports"].append({"at": "end", "rotation": [0, 2 * np.pi, 0]})
    r = run(sc)
    assert r["converged"]
    assert np.linalg.norm(r["tip"]["position"]) < 1e-9
    m_end = r["reactions"][1]["moment"]
    assert m_end == pytest.approx([0, EI * 2 * np.pi / L, 0], rel=1e-8, abs=1e-9)
    sc2 = cantilever(L, elements=4, degree=2, section=sec)
    sc2["supports"].append({"at": "end", "displacement": [0.1, 0, 0], "fix": ["rx"]})
    r2 = run(sc2)
    assert r2["reactions"][1]["force"][0] == pytest.approx(EA * 0.1 / L, rel=1e-6)
    assert r2["reactions"][0]["force"][0] == pytest.approx(-EA * 0.1 / L, rel=1e-6)


def test_pinned_pinned_beam_with_midspan_load():
    """Simply supported beam: midspan deflection P L^3/(48 EI) + P L/(4 GA) ([EB] with shear)."""
    L, EI, GA, P = 4.0, 5.0, 1e3, 1e-5
    sc = cantilever(L, elements=8, degree=2,
                    section={"EA": 1e6, "GA1": GA, "GA2": GA, "GJ": 1.0, "EI1": EI, "EI2": EI},
                    loads=[{"at": L / 2, "force": [0, 0, -P]}])
    sc["supports"] = [{"at": "start", "pin": True, "fix": ["rx"]},
                      {"at": "end", "fix": ["uy", "uz"]}]
    r = run(sc)
    x = np.array(r["centerline"])
    s = np.array(r["centerline_s"])
    w = x[np.argmin(abs(s - L / 2)), 2]
    assert -w == pytest.approx(P * L**3 / (48 * EI) + P * L / (4 * GA), rel=1e-6)
    assert sum(rr["force"][2] for rr in r["reactions"]) == pytest.approx(P, rel=1e-9)


def test_registries_let_models_and_analyses_plug_in(tmp_path):
    """model: solid runs the 3D solid of the same scene through `rodfem run` (its own keys and
    errors: exit 2 on a bad key); a new analysis kind registers without touching the runner."""
    from rodfem import scene as S
    spec = section_spec({"material": "m", "shape": "rectangle", "width": 0.1, "height": 0.1},
                        materials={"m": {"E": 1e9, "nu": 0.3, "rho": 1000.0}}, size=0.05)
    sc = cantilever(1.0, elements=4, degree=2, section={"spec": spec},
                    loads=[{"at": "end", "force": [0, 0, -10.0]}])
    rod = run(sc)
    sc["model"] = "solid"
    sc.pop("analysis")
    p = _write(tmp_path, sc)
    cp = run_module("rodfem", "run", str(p), "--json", str(tmp_path / "s.json"))
    assert cp.returncode == 0, cp.stderr
    solid = read_json(tmp_path / "s.json")
    # a 3D solid and the rod with the section's 6x6 agree on the tip deflection (L/h = 10)
    assert solid["tip"]["displacement"][2] == pytest.approx(rod["tip"]["displacement"][2],
                                                            rel=2e-2)
    sc["solid"] = {"bogus": 1}
    cp = run_module("rodfem", "run", str(_write(tmp_path, sc)))
    assert cp.returncode == 2 and "bogus" in cp.stderr
    calls = []

    def run_probe(built, analysis, ctx):
        calls.append((built.model.name, analysis["what"]))
        return {"converged": True, "load_factor": 0.0, "steps": []}

    S.register_analysis("probe", {"what"}, run_probe)
    try:
        out = run(dict(cantilever(1.0), analysis={"kind": "probe", "what": 42}))
    finally:
        del S.ANALYSES["probe"]
    assert calls == [("cosserat", 42)] and out["model"] == "cosserat"


def test_progress_bar_on_stderr(tmp_path):
    p = _write(tmp_path, BEND)
    cp = run_module("rodfem", "run", str(p), "--progress", "on")
    assert cp.returncode == 0
    assert "rodfem [" in cp.stderr and "load  1.0000" in cp.stderr
    cp = run_module("rodfem", "run", str(p), "--progress", "off")
    assert "rodfem [" not in cp.stderr


@pytest.mark.mpi
def test_progress_under_mpirun_is_whole_lines(tmp_path):
    """--progress on under mpirun -n 2: each update is a whole line on stderr (a bar redrawn
    with "\\r" stays unterminated, and Open MPI 5 puts such a rest in front of the next output
    on either stream: crosssections.clikit.to_stderr), and stdout is the summary alone."""
    p = _write(tmp_path, BEND)
    cp = run_module("rodfem", "run", str(p), "--progress", "on", nprocs=2)
    assert cp.returncode == 0, cp.stderr
    bars = [ln for ln in cp.stderr.splitlines() if ln.startswith("rodfem [")]
    assert bars and "load  1.0000" in bars[-1] and "\r" not in cp.stderr
    assert cp.stdout.startswith("converged: True") and "rodfem [" not in cp.stdout


@pytest.mark.parametrize("model,form", [("cosserat", "mixed"), ("cosserat", "displacement"),
                                        ("kirchhoff", None)])
def test_resultants_along_the_rod(model, form):
    """Statics of the bend: n = F everywhere, m(s) = (r_tip - r(s)) x F (source 001 (6.13) with
    n' = 0, m' + r' x n = 0); the section components are n . d_i."""
    sc = copy.deepcopy(BEND)
    sc["model"] = model
    sc["rod"]["degree"] = 3
    if form:
        sc["rod"]["formulation"] = form
    r = run(sc)
    res = r["resultants"]
    F = np.array([0, 0, 600.0])
    n = np.array(res["force"])
    tol = 1e-6 if form != "displacement" else 1e-4  # displacement form: n from the strains
    assert np.allclose(n, F, atol=tol * 600)
    tip = np.array(r["tip"]["position"])
    x = np.array(res["position"])
    m = np.array(res["moment"])
    mex = np.cross(tip - x, F)
    assert np.abs(m - mex).max() < tol * np.abs(mex).max()
    # section components are those of the same vector in the triad: |n_sec| = |n|
    assert np.allclose(np.linalg.norm(res["force_section"], axis=1), 600.0, rtol=tol)


def test_distributed_moment_and_follower_distributed_force():
    """Linear regime [EB]: a uniform distributed moment m about y gives the tip rotation
    m L^2/(2 EI) and deflection m L^3/(3 EI) (EI w'' = m (L - s)); a follower distributed force
    acts like a dead one for small rotations, and its reaction turns with the rod at large
    ones."""
    L, EI, m = 2.0, 3.0, 1e-6
    sec = {"EA": 1e9, "GA1": 1e9, "GA2": 1e9, "GJ": 1.0, "EI1": EI, "EI2": EI}
    r = run(cantilever(L, elements=6, degree=3, section=sec,
                       loads=[{"distributed_moment": [0, m, 0]}]))
    assert r["tip"]["rotation"][0][2] == pytest.approx(m * L**2 / (2 * EI), rel=1e-6)
    assert -r["tip"]["displacement"][2] == pytest.approx(m * L**3 / (3 * EI), rel=1e-6)
    assert r["reactions"][0]["moment"][1] == pytest.approx(-m * L, rel=1e-9)
    q = 1e-6
    dead = run(cantilever(L, elements=6, degree=3, section=sec,
                          loads=[{"distributed": [0, 0, -q]}]))
    fol = run(cantilever(L, elements=6, degree=3, section=sec,
                         loads=[{"distributed": [0, 0, -q], "follower": True}]))
    assert fol["tip"]["displacement"][2] == pytest.approx(dead["tip"]["displacement"][2],
                                                          rel=1e-5)
    # large: a follower load normal to the rod bends it further than a dead one, and the
    # reaction force is no longer vertical
    q = 2.0
    dead = run(cantilever(L, elements=12, degree=3, section=sec, steps=4,
                          loads=[{"distributed": [0, 0, -q]}]))
    fol = run(cantilever(L, elements=12, degree=3, section=sec, steps=4,
                         loads=[{"distributed": [0, 0, -q], "follower": True}]))
    assert fol["converged"] and dead["converged"]
    f = np.array(fol["reactions"][0]["force"])
    assert abs(f[0]) > 0.05 * abs(f[2])
    assert np.allclose(dead["reactions"][0]["force"], [0, 0, q * L], atol=1e-8)
    # equilibrium of the follower case: the reaction balances the integral of the turned load
    res = fol["resultants"]
    assert np.allclose(res["force"][0], -f, rtol=2e-2)


def test_points_centerline_converges_to_the_arc():
    """A spline through points of the 45-degree arc gives the arc's tip as the points densify
    (natural cubic spline: the geometric error falls by ~2^4 per halving, end effects aside)."""
    r0 = run(BEND)
    errs = []
    for n in (9, 17, 33):
        a = np.linspace(0, np.pi / 4, n)
        sc = copy.deepcopy(BEND)
        sc["rod"]["centerline"] = {"kind": "points", "points": np.stack(
            [100 * np.sin(a), 100 * (1 - np.cos(a)), 0 * a], 1).tolist()}
        r = run(sc)
        errs.append(np.linalg.norm(np.subtract(r["tip"]["position"], r0["tip"]["position"])))
    assert errs[2] < 1e-4 and errs[0] / errs[1] > 5 and errs[1] / errs[2] > 8
