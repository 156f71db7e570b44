"""Blade sections, ply stresses and the BeamDyn export.

References: Abbott & von Doenhoff, Theory of Wing Sections (1959) sec. 6.4/6.6 (NACA 4- and
5-digit airfoils: the 5-digit mean line has its maximum camber at P/20 of the chord); the
foundation's hollow NACA airfoil (``naca4`` with ``wall_thickness``, the same inward
offset); the exact uniform stress of a homogeneous section under an axial force (sigma33 = N/A,
turned into ply axes); OpenFAST BeamDyn's blade-file layout (its NREL 5MW example).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from crosssections.api import Section
from crosssections.beamdyn import Station, read_blade_file, stations_from_results, write_blade_file
from crosssections.blade import blade_section, naca5_coordinates, read_airfoil_file
from crosssections.errors import SpecError
from crosssections.geometry import naca4_coordinates
from crosssections.materials import Orthotropic
from crosssections.spec import parse_spec

GLASS = {"E1": 37e9, "E2": 9e9, "E3": 9e9, "G12": 4e9, "G13": 4e9, "G23": 3.5e9, "nu12": 0.28,
         "nu13": 0.28, "nu23": 0.3}
BIAX = {"E1": 10.3e9, "E2": 10.3e9, "E3": 10.3e9, "G12": 8e9, "G13": 8e9, "G23": 8e9,
        "nu12": 0.3, "nu13": 0.3, "nu23": 0.3}


def test_naca5_max_camber_position():
    """NACA 23012: design lift 0.3, maximum camber at P/20 = 0.15 of the chord, 12 % thick."""
    U, L = naca5_coordinates("23012", 400)
    x = 0.5 * (U[:, 0] + L[:, 0])
    yc = 0.5 * (U[:, 1] + L[:, 1])
    assert x[np.argmax(yc)] == pytest.approx(0.15, abs=0.01)
    t = np.max(U[:, 1] - np.interp(U[:, 0], L[:, 0], L[:, 1]))
    assert t == pytest.approx(0.12, rel=0.02)
    with pytest.raises(Exception, match="reflex"):
        naca5_coordinates("23112")


def test_airfoil_file_selig_round_trip(tmp_path):
    """A Selig-format file (TE -> upper -> LE -> lower -> TE) reads back as the same surfaces."""
    U, L = naca4_coordinates("2412", 60)
    pts = np.vstack([U[::-1], L[1:]])
    f = tmp_path / "naca2412.dat"
    f.write_text("NACA 2412\n" + "\n".join(f"{x:.10f} {y:.10f}" for x, y in pts) + "\n")
    U2, L2 = read_airfoil_file(f)
    np.testing.assert_allclose(U2, U, atol=1e-9)
    np.testing.assert_allclose(L2, L, atol=1e-9)


def test_isotropic_blade_skin_is_the_hollow_airfoil():
    """A one-segment skin of one isotropic material is the foundation's hollow NACA 0012 of the
    same wall (both offset the outer surface inward by crosssections.geometry.airfoil_inset);
    same 6x6 to the discretisation error (the blade's plies add interfaces)."""
    m = {"al": {"E": 70e9, "nu": 0.33, "rho": 2700.0}}
    ply = [{"material": "al", "thickness": 0.01}, {"material": "al", "thickness": 0.01}]
    blade = blade_section("0012", chord=1.0, pitch_axis=0.25,
                          skin=[{"from": 0.0, "to": 1.0, "side": "both", "layup": ply}])
    hollow = {"material": "al", "shape": "naca4", "code": "0012", "chord": 1.0,
              "leading_edge": [-0.25, 0.0], "wall_thickness": 0.02, "points": 120}
    res = []
    for reg in (blade, hollow):
        with Section({"materials": m, "regions": [reg], "mesh": {"size": 0.01, "order": 2}}) as s:
            assert not s.anisotropic
            res.append(s.results())
    Ka, Kb = res[0].stiffness_matrix, res[1].stiffness_matrix
    d = np.sqrt(np.outer(np.diag(Kb), np.diag(Kb)))
    np.testing.assert_allclose(Ka / d, Kb / d, atol=2e-3)
    assert res[0].mass_matrix[0, 0] == pytest.approx(res[1].mass_matrix[0, 0], rel=1e-3)


def _blade_spec(size=0.01, a=45.0):
    """NACA 0018 with skin, two caps and a web; plies at 0 and +-a degrees."""
    lay = {"skin": [{"material": "biax", "thickness": 0.002, "angle": a},
                    {"material": "biax", "thickness": 0.002, "angle": -a}],
           "cap": [{"material": "biax", "thickness": 0.002, "angle": a},
                   {"material": "glass", "thickness": 0.008, "angle": 0.0},
                   {"material": "biax", "thickness": 0.002, "angle": -a}],
           "web": [{"material": "biax", "thickness": 0.003, "angle": a},
                   {"material": "biax", "thickness": 0.003, "angle": -a}]}
    r = blade_section("0018", chord=1.0, pitch_axis=0.25, skin=[
        {"from": 0.0, "to": 0.2, "side": "both", "layup": "skin"},
        {"from": 0.2, "to": 0.5, "side": "upper", "layup": "cap"},
        {"from": 0.2, "to": 0.5, "side": "lower", "layup": "cap"},
        {"from": 0.5, "to": 1.0, "side": "both", "layup": "skin"}],
        webs=[{"at": 0.3, "layup": "web"}])
    return {"materials": {"glass": {"orthotropic": GLASS, "rho": 1860.0},
                          "biax": {"orthotropic": BIAX, "rho": 1830.0}},
            "layups": lay, "regions": [r], "mesh": {"size": size, "order": 2}}


def test_symmetric_blade_centres_on_the_chord():
    """A symmetric airfoil whose plies are at 0 and 90 degrees only is mirror-symmetric about
    the chord (a reflection turns a ply angle a into -a, relative to the counterclockwise
    tangent): its tension, shear and mass centres lie on the chord line (to the unstructured
    mesh's asymmetry), and extension does not couple with bending about the chord."""
    spec = _blade_spec(0.012, a=90.0)
    with Section(spec) as s:
        assert s.anisotropic
        r = s.results()
    a = r.anisotropic
    assert abs(a.tension_center[1]) < 1e-8 and abs(a.mass_center[1]) < 1e-8
    assert abs(a.shear_center[1]) < 1e-5  # 1.3e-6 at this mesh, 3.6e-8 at half its size
    K = r.stiffness_matrix / np.sqrt(np.outer(np.diag(r.stiffness_matrix),
                                              np.diag(r.stiffness_matrix)))
    assert abs(K[2, 3]) < 1e-6      # no extension-bending about the chord
    assert abs(K[2, 4]) > 1e-2      # but about the normal (pitch axis off the tension centre)
    assert 0.25 < a.tension_center[0] + 0.25 < 0.5   # inside the spar-cap region


def test_skin_segments_must_cover_the_surfaces():
    spec = _blade_spec()
    spec["regions"][0]["skin"] = spec["regions"][0]["skin"][:3]
    with pytest.raises(SpecError, match=r"regions\[0\].skin segments on the upper surface end "
                       r"at x/c = 0.5"):
        parse_spec(spec)
    spec = _blade_spec()
    spec["regions"][0]["skin"][1]["from"] = 0.1
    with pytest.raises(SpecError, match=r"regions\[0\].skin segments on the upper surface "
                       r"overlap at x/c = 0.1"):
        parse_spec(spec)


def test_ply_stresses_of_an_axial_force():
    """A homogeneous off-axis ply (fibre angle 30 deg in the (d3, s1) plane): the exact stress
    of an axial force is sigma33 = N/A, in ply axes sigma11 = c^2 N/A, sigma22 = s^2 N/A,
    sigma12 = -s c N/A (axis 1 = c d3 + s s1, axis 2 = -s d3 + c s1), the rest zero; the ply
    strains are the material compliance times these."""
    o = {"E1": 140.0, "E2": 10.0, "E3": 10.0, "G12": 5.0, "G13": 5.0, "G23": 3.5,
         "nu12": 0.3, "nu13": 0.3, "nu23": 0.45}
    spec = {"materials": {"o": {"orthotropic": o}},
            "regions": [{"material": "o", "shape": "rectangle", "width": 1.0, "height": 0.4,
                         "fibre_angle": 30.0}], "mesh": {"size": 0.1, "order": 2}}
    N, A = 2.0, 0.4
    with Section(spec) as s:
        st = s.stresses({"N": N})
        fields = s.stress_fields({"N": N})
        f_s = fields["ply_stress"].x.array.reshape(-1, 6)
        f_e = fields["ply_strain"].x.array.reshape(-1, 6)
    c, sn = math.cos(math.radians(30)), math.sin(math.radians(30))
    ref = np.array([c * c, sn * sn, 0.0, 0.0, 0.0, -sn * c]) * N / A
    np.testing.assert_allclose(f_s, np.tile(ref, (len(f_s), 1)), atol=1e-9)
    S = Orthotropic(name="o", rho=0.0, **o).voigt_compliance()
    np.testing.assert_allclose(f_e, np.tile(S @ ref, (len(f_e), 1)), atol=1e-9)
    assert st.extremes["stress11_max"][0] == pytest.approx(ref[0], rel=1e-9)
    assert st.fibre_stress_by_ply


def test_beamdyn_round_trip(tmp_path):
    """Stations written to BeamDyn's blade file read back to the printed precision, in its
    layout (station_total, damp_type, eta, 6x6 stiffness, 6x6 mass); a turn of the axes by 90
    degrees moves shear/bending entries as the rigid rotation says."""
    rng = np.random.default_rng(4)
    sts = []
    for eta in (0.0, 0.4, 1.0):
        G = rng.normal(size=(6, 6))
        sts.append(Station(eta=eta, stiffness=G @ G.T + 6 * np.eye(6),
                           mass=np.diag(rng.uniform(1, 2, 6))))
    f = write_blade_file(tmp_path / "blade.dat", sts, title="test", damping=[1e-3] * 6)
    text = f.read_text().splitlines()
    assert text[3].split()[:2] == ["3", "station_total"]
    assert text[4].split()[:2] == ["1", "damp_type"]
    back = read_blade_file(f)
    for a, b in zip(sts, back):
        assert b.eta == pytest.approx(a.eta)
        np.testing.assert_allclose(b.stiffness, a.stiffness, rtol=1e-9)
        np.testing.assert_allclose(b.mass, a.mass, rtol=1e-9)
    turned = read_blade_file(write_blade_file(tmp_path / "b90.dat", sts, turn_deg=90.0))
    K, K90 = sts[1].stiffness, turned[1].stiffness
    assert K90[0, 0] == pytest.approx(K[1, 1], rel=1e-9)   # X_l = s2
    assert K90[3, 3] == pytest.approx(K[4, 4], rel=1e-9)
    assert K90[2, 2] == pytest.approx(K[2, 2], rel=1e-9)
    with pytest.raises(SpecError, match="eta = 0"):
        write_blade_file(tmp_path / "bad.dat", sts[1:])


def test_blade_to_beamdyn(tmp_path):
    """Two stations of a composite blade section (the second turned by 10 degrees of twist)
    exported and read back; the file's mass per length is the section's."""
    res = []
    for twist in (0.0, 10.0):
        spec = _blade_spec(0.02)
        spec["regions"][0]["angle_deg"] = twist
        with Section(spec) as s:
            res.append(s.results())
    f = write_blade_file(tmp_path / "blade.dat", stations_from_results([0.0, 1.0], res))
    back = read_blade_file(f)
    assert back[0].mass[0, 0] == pytest.approx(res[0].mass_matrix[0, 0], rel=1e-9)
    np.testing.assert_allclose(back[1].stiffness, res[1].stiffness_matrix, rtol=1e-9,
                               atol=1e-9 * np.abs(res[1].stiffness_matrix).max())


def test_calculator_on_composite_examples(tmp_path):
    """The calculator on the built-in CUS box: contract keys in the JSON, the 6x6, 4x4 and mass
    matrices printed, ply stresses and pictures; a bad layup exits with status 2 and one line."""
    import json

    from conftest import run_module

    out = tmp_path / "cus.json"
    p = run_module("crosssections", "analyze", "example:cus_box", "--json", str(out),
                   "--plot", str(tmp_path), "--stress", "N=1000,T=100")
    assert p.returncode == 0, p.stderr
    for title in ("6x6 stiffness", "4x4 classical stiffness", "6x6 mass", "ply stresses"):
        assert title in p.stdout
    d = json.loads(out.read_text())
    for k in ("area", "EA", "centroid", "elastic_centroid", "EI", "principal_angle", "GJ",
              "shear_center", "shear_stiffness", "mass_per_length", "mass_centroid",
              "stiffness_matrix", "mass_matrix", "classical_stiffness_matrix"):
        assert k in d, k
    assert np.array(d["stiffness_matrix"])[2, 5] == pytest.approx(1.074e5, rel=1e-3)
    for name in ("plies.png", "warping_torque_w3.png", "ply_sigma11.png"):
        assert (tmp_path / name).stat().st_size > 10_000
    bad = tmp_path / "bad.yaml"
    bad.write_text("materials: {a: {E: 1, nu: 0.3}}\n"
                   "regions: [{shape: box, width: 1, height: 1, layup: missing}]\n")
    p = run_module("crosssections", "analyze", str(bad))
    assert p.returncode == 2
    assert "regions[0].layup = 'missing' is not defined in layups" in p.stderr
    assert len(p.stderr.strip().splitlines()) == 1


def test_lednicer_file_and_box_beam_builder(tmp_path):
    """A Lednicer file (counts, then the upper and lower surfaces from the leading edge) reads
    as the same surfaces; ``box_beam`` builds the box region of the spec (one layup per wall)."""
    from crosssections.blade import box_beam

    U, L = naca4_coordinates("4412", 40)
    f = tmp_path / "naca4412.dat"
    rows = [f"{len(U)}. {len(L)}.", ""] + [f"{x:.10f} {y:.10f}" for x, y in U] + [""] + \
        [f"{x:.10f} {y:.10f}" for x, y in L]
    f.write_text("NACA 4412\n" + "\n".join(rows) + "\n")
    U2, L2 = read_airfoil_file(f)
    np.testing.assert_allclose(U2, U, atol=1e-9)
    np.testing.assert_allclose(L2, L, atol=1e-9)
    ply = [{"material": "g", "thickness": 0.01, "angle": 20.0}]
    r = box_beam(width=1.0, height=0.4, layups={"top": ply, "bottom": ply, "left": ply,
                                                "right": ply})
    sp = parse_spec({"materials": {"g": {"orthotropic": GLASS}}, "regions": [r]})
    assert len(sp.regions) == 4 and {reg.fibre_angle for reg in sp.regions} == {20.0}
    with pytest.raises(SpecError, match="one of layup, layups"):
        box_beam(width=1.0, height=0.4)


@pytest.mark.parametrize("chord, angle", [(2.0, 0.0), (2.0, 5.0), (1.5, 8.57), (0.45, 0.0)])
def test_blade_builds_at_any_chord_and_twist(chord, angle):
    """The blade example at chords and twists where OCC's offsetCurve failed ("Could not
    compute offset curve", reported as "the skin leaves no hollow" for valid blades: chord 2.0
    at 0 and 5 degrees, 1.5 at 8.57) and at 0.45 m, whose 21 mm spar-cap stack is deeper than
    the leading edge's radius of curvature (1.1019 t^2 c = 16 mm for 18 % thickness, Abbott &
    von Doenhoff sec. 6.4: the inward offset passes its centre of curvature there). A twist
    turns the section rigidly, so EA and the mass per length do not change with it (exact);
    the two meshes differ, so they agree to the sum of their error estimates (within the
    honesty factor 3 of crosssections.accuracy)."""
    from crosssections.cli import example_path
    from crosssections.schema import load_yaml

    def spec(a):
        s = load_yaml(example_path("blade").read_text())
        s["regions"][0].update(chord=chord, angle_deg=a)
        s["mesh"] = {"size": 0.02 * chord / 1.5, "order": 2}
        return s

    out = []
    for a in (angle, angle + 10.0):
        with Section(spec(a)) as sec:
            r = sec.results(["stiffness", "mass"])
            out.append((r.stiffness_matrix[2, 2], r.mass_matrix[0, 0], r.error_estimate))
    (ea0, m0, e0), (ea1, m1, e1) = out
    assert abs(ea1 / ea0 - 1) <= 3 * (e0["stiffness_matrix"] + e1["stiffness_matrix"]) + 1e-12
    assert abs(m1 / m0 - 1) <= 3 * (e0["mass_matrix"] + e1["mass_matrix"]) + 1e-12
