"""Honesty of the sections' error estimates (crosssections.accuracy, issue 14) and accuracy on
demand (``mesh.accuracy``).

The true error of each estimated result lies within a factor 3 of its estimate
(``error_estimate.KEY``), on closed forms at two or three mesh sizes and degrees.

References:
- [TG] Timoshenko & Goodier, Theory of Elasticity, 3rd ed. (1970): circle J = pi R^4 / 2 and
  tau_max = 2 T / (pi R^3) (sec. 101); ellipse J = pi a^3 b^3 / (a^2 + b^2) and tau_max =
  2 T / (pi a b^2) at the ends of the minor axis (sec. 104); rectangle J = beta a b^3 with
  beta = 1/3 (1 - 192 b / (pi^5 a) sum_{n odd} tanh(n pi a / 2b) / n^5), a >= b (sec. 109),
  the series summed here until its terms are below 1e-16 (J to 1e-12 relative).
- [Love] A. E. H. Love, A Treatise on the Mathematical Theory of Elasticity, 4th ed. (1927),
  sec. 231: the circle's exact flexure stresses; their energy-based shear factor k is
  integrated in tests/test_sections_shear.py (love_circle_energy_factor), K = k G A I.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import section_spec
from crosssections import Section, analyze_spec
from crosssections.errors import SpecError
from test_sections_shear import love_circle_energy_factor

NU = 0.3
MAT = {"m": {"E": 2 * (1 + NU), "nu": NU, "rho": 1.0}}  # G = 1: J = GJ
R = 0.5
A_E, B_E = 1.0, 0.6
W, H = 2.0, 1.0
CIRCLE = {"material": "m", "shape": "circle", "radius": R}
ELLIPSE = {"material": "m", "shape": "ellipse", "a": A_E, "b": B_E}
RECTANGLE = {"material": "m", "shape": "rectangle", "width": W, "height": H}
#: honesty: true error / estimate within [1/3, 3]
FACTOR = 3.0


def J_rectangle_series(a: float, b: float) -> float:
    """[TG] sec. 109, a >= b: beta a b^3, the series summed to 1e-16 per term."""
    a, b = max(a, b), min(a, b)
    s, n = 0.0, 1
    while True:
        term = math.tanh(n * math.pi * a / (2 * b)) / n**5
        s += term
        if term < 1e-16:
            break
        n += 2
    return a * b**3 / 3 * (1 - 192 * b / (math.pi**5 * a) * s)


J_CIRCLE = math.pi * R**4 / 2  # [TG] sec. 101
J_ELLIPSE = math.pi * A_E**3 * B_E**3 / (A_E**2 + B_E**2)  # [TG] sec. 104
J_RECT = J_rectangle_series(W, H)  # [TG] sec. 109
TAU_CIRCLE = 2 / (math.pi * R**3)  # [TG] sec. 101, T = 1
TAU_ELLIPSE = 2 / (math.pi * A_E * B_E**2)  # [TG] sec. 104, T = 1


def _ratio(true: float, est: float) -> float:
    assert est > 0, "an estimate of a discretisation error that is not zero"
    return true / est


def test_series_converged():
    """The rectangle's series: J = beta a b^3, beta(2) = 0.229 ([TG] sec. 109, table)."""
    assert J_RECT / (W * H**3) == pytest.approx(0.229, abs=5e-4)
    assert J_rectangle_series(1.0, 1.0) == pytest.approx(0.1406, abs=5e-5)  # [TG]: 0.141 a^4


@pytest.mark.parametrize("size, order", [(0.1, 2), (0.1, 3), (0.05, 2), (0.05, 3)])
def test_circle_J_shear_stiffness_and_stress(size, order):
    """Circle (P2/P3 arcs): J, the shear stiffness and the torsion stress's maximum."""
    with Section(section_spec(CIRCLE, materials=MAT, size=size, order=order)) as s:
        d = s.results(["torsion", "shear"]).to_dict()
        e = d["error_estimate"]
        assert 1 / FACTOR < _ratio(abs(d["J"] - J_CIRCLE) / J_CIRCLE, e["J"]) < FACTOR
        assert e["GJ"] == pytest.approx(e["J"], rel=1e-9)  # G = 1
        Kx = love_circle_energy_factor(NU) * math.pi * R**2 * np.eye(2)  # [Love], G = 1
        tk = np.linalg.norm(np.array(d["shear_stiffness"]) - Kx) / np.linalg.norm(Kx)
        assert 1 / FACTOR < _ratio(tk, e["shear_stiffness"]) < FACTOR
        # the geometry of a circle is not exact on any mesh: area estimated, not 0
        assert 1 / FACTOR < _ratio(abs(d["area"] - math.pi * R**2) / (math.pi * R**2),
                                   e["area"]) < FACTOR
        st = s.stresses({"T": 1.0})
        tt = abs(st.tau_max - TAU_CIRCLE) / TAU_CIRCLE
        assert 1 / FACTOR < _ratio(tt, s.stress_estimate({"T": 1.0})) < FACTOR


@pytest.mark.parametrize("size, order", [(0.2, 1), (0.2, 2), (0.1, 1), (0.1, 2)])
def test_ellipse_J(size, order):
    r = analyze_spec(section_spec(ELLIPSE, materials=MAT, size=size, order=order),
                     analyses=["torsion"])
    true = abs(r.J - J_ELLIPSE) / J_ELLIPSE
    assert 1 / FACTOR < _ratio(true, r.error_estimate["J"]) < FACTOR
    assert r.error_estimate["max"] >= r.error_estimate["J"]


@pytest.mark.parametrize("order", [1, 2, 3])
def test_ellipse_stress(order):
    """The largest torsion shear stress (a point value, rate p assumed: the estimate errs on
    the safe side, true / estimate 0.66-0.91 here; 0.12 on the coarser P2 mesh of 0.2)."""
    with Section(section_spec(ELLIPSE, materials=MAT, size=0.1, order=order)) as s:
        s.results(["torsion", "shear"])
        tt = abs(s.stresses({"T": 1.0}).tau_max - TAU_ELLIPSE) / TAU_ELLIPSE
        assert 1 / FACTOR < _ratio(tt, s.stress_estimate({"T": 1.0})) < FACTOR


@pytest.mark.parametrize("size, order", [(0.2, 1), (0.2, 2), (0.2, 3), (0.1, 1), (0.1, 2),
                                         (0.1, 3)])
def test_rectangle_J_and_exact_geometry(size, order):
    r = analyze_spec(section_spec(RECTANGLE, materials=MAT, size=size, order=order),
                     analyses=["torsion"])
    e = r.error_estimate
    true = abs(r.J - J_RECT) / J_RECT
    assert 1 / FACTOR < _ratio(true, e["J"]) < FACTOR
    # straight-sided cells integrate polynomials exactly: 0 exactly, and they are exact
    assert e["area"] == 0.0 and e["EA"] == 0.0 and e["EI"] == 0.0
    assert r.area == pytest.approx(W * H, rel=1e-13)
    assert e["method"] == "h/2" and e["mesh"]["cells"] > 3 * r.mesh.cells


@pytest.mark.parametrize("order", [2, 3])
def test_estimate_when_gmsh_meshes_finer_than_asked(order):
    """A 1x2 rectangle at mesh.size 0.4 and 0.2 gives nearly the same mesh (gmsh: 112 and 128
    cells), so a finer mesh of half the asked size is no refinement and Richardson's factor
    was wrong (benchmarks/sections.py: estimate 0.23 of the true error at P3). The finer mesh
    is halved again until the cells at least double: honest again."""
    spec = {"materials": {"m": {"E": 1.0, "nu": 0.0}},
            "regions": [{"material": "m", "shape": "rectangle", "width": 1.0, "height": 2.0}],
            "mesh": {"size": 0.4, "order": order}}
    r = analyze_spec(spec, analyses=["torsion"])
    e = r.error_estimate
    assert e["mesh"]["cells"] >= 2 * r.mesh.cells
    true = abs(r.J - J_rectangle_series(1.0, 2.0)) / J_rectangle_series(1.0, 2.0)  # [TG] 109
    assert 1 / FACTOR < _ratio(true, e["J"]) < FACTOR


def test_rectangle_accuracy_1e6_reaches_the_closed_form():
    spec = section_spec(RECTANGLE, materials=MAT, size=0.2, order=2)
    spec["mesh"]["accuracy"] = 1e-6
    r = analyze_spec(spec, analyses=["torsion"])
    a = r.accuracy
    assert a["reached"] and a["tol"] == 1e-6 and a["message"] == ""
    assert len(a["levels"]) >= 2 and a["levels"][0]["size"] == 0.2
    assert a["levels"][-1]["estimate"] == r.error_estimate["max"] <= 1e-6
    assert r.mesh.cells == a["levels"][-1]["cells"] and r.mesh.size == a["levels"][-1]["size"]
    assert abs(r.J - J_RECT) / J_RECT < 1e-6  # [TG] sec. 109


def test_error_estimate_false_and_no_accuracy():
    spec = section_spec(RECTANGLE, materials=MAT, size=0.2, order=2)
    spec["mesh"]["error_estimate"] = False
    d = analyze_spec(spec, analyses=["torsion"]).to_dict()
    assert "error_estimate" not in d and "accuracy" not in d
    assert "error_estimate" not in d["timings"]


@pytest.mark.parametrize("mesh, fragment", [
    ({"accuracy": 0}, "mesh.accuracy = 0.0 must be > 0"),
    ({"accuracy": -1e-3}, "mesh.accuracy = -0.001 must be > 0"),
    ({"accuracy": 1e-3, "error_estimate": False}, "mesh.accuracy needs the error estimate"),
    ({"error_estimate": "no"}, "mesh.error_estimate"),
])
def test_bad_accuracy_input_names_the_key(mesh, fragment):
    spec = section_spec(RECTANGLE, materials=MAT, size=0.2)
    spec["mesh"].update(mesh)
    with pytest.raises(SpecError) as e:
        Section(spec)
    assert fragment in str(e.value) and "\n" not in str(e.value)


def test_cli_json_and_table_carry_the_estimates(tmp_path, capsys):
    """The calculator's JSON has `error_estimate` with the stresses' estimate (valid against
    the output schema) and the table prints the estimates."""
    import json

    import jsonschema

    from crosssections.cli import main
    from crosssections.schema.results import output_json_schema

    spec = section_spec(CIRCLE, materials=MAT, size=0.1, order=2)
    f, out = tmp_path / "c.json", tmp_path / "out.json"
    f.write_text(json.dumps(spec))
    assert main(["analyze", str(f), "--json", str(out), "--stress", "T=1"]) == 0
    d = json.loads(out.read_text())
    jsonschema.validate(d, output_json_schema())
    e = d["error_estimate"]
    assert e["max"] == max(v for k, v in e.items() if k in (
        "GJ", "J", "shear_center", "shear_stiffness", "stiffness_matrix",
        "classical_stiffness_matrix", "EGamma", "warping_constant", "area", "EA", "EI",
        "mass_per_length", "mass_matrix", "stresses"))
    tt = abs(d["stresses"]["tau_max"] - TAU_CIRCLE) / TAU_CIRCLE  # [TG] sec. 101
    assert 1 / FACTOR < _ratio(tt, e["stresses"]) < FACTOR
    text = capsys.readouterr().out
    assert "error estimate (relative, h/2" in text and f"J {e['J']:.1e}" in text


def test_accuracy_with_resultants_converges_the_stresses_too(tmp_path):
    """mesh.accuracy with --stress: the stresses' estimate is part of the criterion. The P2
    ellipse at size 0.2, tol 1e-4: its properties' estimate (7.9e-5) stops the loop at once,
    while the largest torsion stress's is 8.7e-4; with the resultants the loop refines until
    that is below tol too, and the true error of tau_max ([TG] sec. 104) is below tol."""
    import json

    from crosssections.cli import main

    spec = section_spec(ELLIPSE, materials=MAT, size=0.2, order=2)
    spec["mesh"]["accuracy"] = 1e-4
    T = {"T": 1.0}
    with Section(spec) as s:
        r = s.results(["torsion"])
        assert len(r.accuracy["levels"]) == 1 and s.stress_estimate(T) > 1e-4
    with Section(spec) as s:
        r = s.results(["torsion"], resultants=T)
        acc = r.accuracy
        assert acc["reached"] and len(acc["levels"]) >= 2
        assert s.stress_estimate(T) <= 1e-4 and r.error_estimate["max"] <= 1e-4
        assert abs(s.stresses(T).tau_max - TAU_ELLIPSE) / TAU_ELLIPSE <= 1e-4
    f, out = tmp_path / "e.json", tmp_path / "out.json"
    f.write_text(json.dumps(spec))
    assert main(["analyze", str(f), "--json", str(out), "--analyses", "torsion",
                 "--stress", "T=1", "-q"]) == 0
    d = json.loads(out.read_text())
    assert d["accuracy"]["reached"] and d["error_estimate"]["stresses"] <= 1e-4
    assert abs(d["stresses"]["tau_max"] - TAU_ELLIPSE) / TAU_ELLIPSE <= 1e-4  # [TG] sec. 104


@pytest.mark.parametrize("order,degree", [(1, 1), (2, 2)])
def test_a_mesh_read_from_a_file_is_estimated_by_p_plus_1(tmp_path, order, degree):
    """A mesh from mesh.file is its own geometry: p+1 on it (crosssections.accuracy), honest
    against the same two-material rectangle generated at a quarter of its size at P3 (whose
    own error is below 1e-8 for these keys: the P3 rows of the measurement in the module
    docstring); the geometric keys are exact (0)."""
    from test_sections_io import _materials, _write_msh

    f = tmp_path / "sec.msh"
    _write_msh(f, order)  # size 0.05
    mats = _materials()
    r = analyze_spec({"materials": mats, "mesh": {"file": str(f), "tags": {7: "left", 9: "right"},
                                                  "degree": degree}})
    ref = analyze_spec({"materials": mats, "regions": [
        {"material": "left", "shape": "rectangle", "width": 0.5, "height": 0.5,
         "center": [-0.25, 0]},
        {"material": "right", "shape": "rectangle", "width": 0.5, "height": 0.5,
         "center": [0.25, 0]}], "mesh": {"size": 0.0125, "order": 3, "error_estimate": False}})
    e = r.error_estimate
    assert e["method"] == "p+1" and e["factor"] == 1.0 and e["mesh"]["degree"] == degree + 1
    assert e["area"] == 0.0 and e["EA"] == 0.0
    d, dr = r.to_dict(), ref.to_dict()
    for k in ("GJ", "shear_stiffness", "stiffness_matrix"):
        a, b = np.asarray(d[k], dtype=float), np.asarray(dr[k], dtype=float)
        true = np.linalg.norm(a - b) / np.linalg.norm(b)
        assert 1 / FACTOR < _ratio(true, e[k]) < FACTOR, (k, true, e[k])
    assert "p+1: degree" in str(r)


def test_anisotropic_analysis_estimate_of_GJ():
    """An isotropic material given as orthotropic takes the anisotropic analysis (the 6x6 of
    Giavotto's method): its torsion entry is G J of the rectangle ([TG] sec. 109), and its
    estimate is honest too; EA and EI, from the warping there, are estimated (not 0)."""
    E = 2 * (1 + NU)  # G = 1
    iso = {"E1": E, "E2": E, "E3": E, "G12": 1.0, "G13": 1.0, "G23": 1.0,
           "nu12": NU, "nu13": NU, "nu23": NU}
    spec = {"materials": {"o": {"orthotropic": iso, "rho": 1.0}},
            "regions": [dict(RECTANGLE, material="o")], "mesh": {"size": 0.2, "order": 2}}
    with Section(spec) as s:
        assert s.anisotropic
        r = s.results()
        e = r.error_estimate
        true = abs(r.GJ - J_RECT) / J_RECT
        assert 1 / FACTOR < _ratio(true, e["GJ"]) < FACTOR
        assert e["stiffness_matrix"] > 0 and e["EI"] > 0 and e["area"] == 0.0


def test_no_room_for_the_finer_mesh_gives_a_note_not_a_failure(monkeypatch):
    """A section whose h/2 mesh would not fit in memory is still analysed: its estimate is
    null with the reason, and mesh.accuracy reports not reached."""
    import jsonschema

    from crosssections.api import Section as S
    from crosssections.checks import MeshSizeError
    from crosssections.schema.results import output_json_schema

    def no_room(self):
        raise MeshSizeError("mesh.size = 0.1 would need more memory than this machine has")

    monkeypatch.setattr(S, "finer", no_room)
    spec = section_spec(RECTANGLE, materials=MAT, size=0.2, order=2)
    d = analyze_spec(spec, analyses=["torsion"]).to_dict()
    assert d["error_estimate"]["max"] is None and "not fit in memory" in d["error_estimate"]["note"]
    assert "error estimate: not estimated" in str(analyze_spec(spec, analyses=["torsion"]))
    jsonschema.validate(d, output_json_schema())
    spec["mesh"]["accuracy"] = 1e-6
    a = analyze_spec(spec, analyses=["torsion"]).accuracy
    assert not a["reached"] and "not fit in memory" in a["message"]


@pytest.mark.mpi
def test_accuracy_loop_is_the_same_on_two_ranks(tmp_path):
    """The accuracy loop meshes the same levels on 1 and 2 ranks (sizes on a ladder: the
    round-off of the estimates does not move them), and the estimates agree to an absolute
    1e-10 (relative differences of two solves: their round-off)."""
    import json

    from conftest import run_module

    spec = section_spec(dict(CIRCLE, center=[0.1, 0.0]), materials=MAT, size=0.1, order=2)
    spec["mesh"]["accuracy"] = 1e-7
    f = tmp_path / "c.json"
    f.write_text(json.dumps(spec))
    out = {}
    for n in (1, 2):
        o = tmp_path / f"o{n}.json"
        p = run_module("crosssections", "analyze", str(f), "--json", str(o), "--analyses",
                       "torsion,shear", nprocs=n)
        assert p.returncode == 0, p.stderr
        out[n] = json.loads(o.read_text())
    a, b = out[1], out[2]
    assert b["mesh"]["ranks"] == 2
    assert a["accuracy"]["reached"] and b["accuracy"]["reached"], (a["accuracy"], b["accuracy"])
    assert [(x["cells"], x["size"]) for x in a["accuracy"]["levels"]] == \
        [(x["cells"], x["size"]) for x in b["accuracy"]["levels"]], (a["accuracy"], b["accuracy"])
    for k, v in a["error_estimate"].items():
        if isinstance(v, float) and k != "time":
            assert b["error_estimate"][k] == pytest.approx(v, abs=1e-10), k
    assert b["J"] == pytest.approx(a["J"], rel=1e-10)


@pytest.fixture(scope="module")
def channel_reference():
    """The channel's shear centre, shear stiffness and GJ from P3 at a quarter of the finest
    size tested (no closed form: thin-walled theory, tests/test_sections_shear.py [Thin], is
    O(t/b) = 20 % off here); its own estimate is checked to be far below the errors tested."""
    from test_sections_shear import _channel

    reg = _channel(1.0, 0.5, 0.1, 0.1)
    ref = analyze_spec(section_spec(reg, materials=MAT, size=0.0125, order=3),
                       analyses=["shear"])
    return reg, ref


@pytest.mark.parametrize("size, order", [(0.05, 1), (0.05, 2), (0.025, 1), (0.025, 2)])
def test_channel_shear_centre_stiffness_and_GJ(channel_reference, size, order):
    """An open channel (re-entrant corners, graded meshes): true / estimate measured 1.17-2.35
    for the shear centre (P1 at 0.025 the highest: the corners slow P1 below its rate), 0.78-1.06
    for GJ, 1.07-1.23 for the shear stiffness."""
    reg, ref = channel_reference
    L = 1.1  # the channel's characteristic length: depth h + tf (the scale of the estimate)
    r = analyze_spec(section_spec(reg, materials=MAT, size=size, order=order),
                     analyses=["shear"])
    e, er = r.error_estimate, ref.error_estimate
    sc = np.linalg.norm(np.subtract(r.shear_center, ref.shear_center)) / L
    gj = abs(r.GJ - ref.GJ) / ref.GJ
    K, Kr = np.array(r.shear_stiffness), np.array(ref.shear_stiffness)
    ks = np.linalg.norm(K - Kr) / np.linalg.norm(Kr)
    for true, key in ((sc, "shear_center"), (gj, "GJ"), (ks, "shear_stiffness")):
        assert er[key] < 0.2 * true, key  # the reference is good enough to judge
        assert 1 / FACTOR < _ratio(true, e[key]) < FACTOR, key
