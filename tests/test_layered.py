"""The layered mesher of blade sections (``mesh.mesher: layered``, crosssections.layered).

References: the OCC geometry of the same spec, meshed by gmsh in the same test (the plies'
areas, and the 6x6 stiffness and mass matrices of a finer cubic gmsh mesh); the section's own
error estimate (crosssections.accuracy, honest within the factor 3 of issue 14); for the cells'
angles the NACA 4418's trailing-edge half angle (Abbott & von Doenhoff sec. 6.4: the thickness
slope at x = 1 is 5 t (0.2969 / 2 - 0.1260 - 2 * 0.3516 + 3 * 0.2843 - 4 * 0.1036) = -0.218
for t = 0.18, atan 0.218 = 12.3 degrees), the sharpest corner of the geometry.
"""

from __future__ import annotations

import copy
import json
import math

import numpy as np
import pytest
import yaml

from crosssections.api import analyze_spec
from crosssections.blade import blade_section
from crosssections.cli import example_path, main
from crosssections.errors import MeshError, SpecError
from crosssections.layered import layered_cells
from crosssections.mesh import build_mesh
from crosssections.schema import load_yaml
from crosssections.spec import parse_spec

AL = {"al": {"E": 70e9, "nu": 0.33, "rho": 2700.0}}
PLY = [{"material": "al", "thickness": 0.01}, {"material": "al", "thickness": 0.01}]


def example(chord: float = 1.5, angle: float = 0.0, **mesh) -> dict:
    s = load_yaml(example_path("blade").read_text())
    s["regions"][0].update(chord=chord, angle_deg=angle)
    s["mesh"] = dict(mesh)
    return s


def region_areas(spec: dict) -> dict[int, float]:
    """Area of every region's cells (exact for the quadratic cells, degree-4 quadrature)."""
    import dolfinx
    import ufl

    sm = build_mesh(parse_spec(spec))
    dx = ufl.Measure("dx", domain=sm.mesh, subdomain_data=sm.cell_tags,
                     metadata={"quadrature_degree": 4})
    one = dolfinx.fem.Constant(sm.mesh, 1.0)
    return {t: dolfinx.fem.assemble_scalar(dolfinx.fem.form(one * dx(t)))
            for t in sorted(sm.tag_material)}


AREA_CASES = {
    "example": example(),
    "example chord 0.45, deeper caps than the LE radius": example(0.45, 0.0),
    "example chord 2.0 at 12 deg": example(2.0, 12.0),
    "NACA 0012, one segment": {"materials": AL, "regions": [blade_section(
        "0012", chord=1.0, pitch_axis=0.25,
        skin=[{"from": 0.0, "to": 1.0, "side": "both", "layup": PLY}])]},
    "NACA 23012 at -20 deg, two webs": {"materials": AL, "regions": [blade_section(
        "23012", chord=1.0, pitch_axis=0.25, angle_deg=-20.0,
        skin=[{"from": 0.0, "to": 0.3, "side": "both", "layup": PLY},
              {"from": 0.3, "to": 1.0, "side": "both", "layup": PLY[:1]}],
        webs=[{"at": 0.2, "layup": PLY[:1]}, {"at": 0.6, "layup": PLY[:1]}])]},
}


@pytest.mark.parametrize("name", list(AREA_CASES))
def test_plies_have_the_occ_geometry(name):
    """Every ply (skin segments' plies, webs' plies) has the area of the OCC model's ply, which
    gmsh meshes: both follow the same splines through the same inset points, cut by the same
    lines. Measured: 6e-8 to 5.2e-7 relative, the quadratic cells' own approximation of the
    splines at this size."""
    spec = copy.deepcopy(AREA_CASES[name])
    chord = spec["regions"][0]["chord"]
    spec["mesh"] = {"size": 0.01 * chord / 1.5, "order": 2}
    occ = region_areas(spec)
    spec["mesh"]["mesher"] = "layered"
    ours = region_areas(spec)
    assert ours.keys() == occ.keys()
    for t in occ:
        assert ours[t] == pytest.approx(occ[t], rel=2e-6), t


def _scaled(a, b) -> float:
    d = np.sqrt(np.outer(np.diag(b), np.diag(b)))
    return float((np.abs(np.asarray(a) - np.asarray(b)) / d).max())


def test_the_6x6_converges_to_the_occ_models_with_an_honest_estimate():
    """The example's 6x6 stiffness and mass matrices on layered meshes of size 0.02 and 0.01
    against the OCC model meshed by gmsh at size 0.004 with cubic elements (the reference):
    - the estimate of each (h/2) is honest: the true relative error (Frobenius, as the estimate)
      within a factor 3 of it, both ways (measured 1.14 and 1.51 for the stiffness);
    - every entry (relative to its row's and column's diagonal: the shear and torsion entries,
      3-4 orders below EA, converge slowest) converges: the error at 0.01 is at most half that
      at 0.02 (measured 4.5e-3 -> 1.4e-3) and at most 1.5 times gmsh's own mesh of the same
      size (measured 1.4e-3 against 1.2e-3)."""
    ref = analyze_spec(example(size=0.004, order=2, degree=3, error_estimate=False),
                       analyses=["stiffness", "mass"])
    K0, M0 = np.asarray(ref.stiffness_matrix), np.asarray(ref.mass_matrix)
    errs = []
    for size in (0.02, 0.01):
        r = analyze_spec(example(size=size, order=2, mesher="layered"),
                         analyses=["stiffness", "mass"])
        assert r.mesh.mesher == "layered"
        K, M = np.asarray(r.stiffness_matrix), np.asarray(r.mass_matrix)
        true_k = np.linalg.norm(K - K0) / np.linalg.norm(K0)
        true_m = np.linalg.norm(M - M0) / np.linalg.norm(M0)
        est = r.error_estimate
        assert est["stiffness_matrix"] / 3 <= true_k <= 3 * est["stiffness_matrix"], size
        assert est["mass_matrix"] / 3 <= true_m <= 3 * est["mass_matrix"], size
        errs.append(_scaled(K, K0))
    assert errs[1] <= 0.5 * errs[0]
    g = analyze_spec(example(size=0.01, order=2, error_estimate=False),
                     analyses=["stiffness"])
    assert errs[1] <= 1.5 * _scaled(g.stiffness_matrix, K0) and g.mesh.mesher == "gmsh"


def _angles(x, cells):
    P = x[cells[:, :3]]
    out = []
    for i in range(3):
        a, b = P[:, (i + 1) % 3] - P[:, i], P[:, (i + 2) % 3] - P[:, i]
        c = (a * b).sum(1) / np.linalg.norm(a, axis=1) / np.linalg.norm(b, axis=1)
        out.append(np.degrees(np.arccos(np.clip(c, -1.0, 1.0))))
    return np.array(out).T


def test_every_station_of_the_blade_meshes_with_sound_cells():
    """Ten stations of benchmarks/throughput.py's blade (chord 2.0 -> 0.6 m, twist 12 -> 0
    degrees, size 0.004 at 1.5 m scaled with the chord): each meshes, and no angle is below
    0.8 times the trailing edge's half angle of 12.3 degrees, the geometry's own sharpest
    corner (measured 10.6 degrees), none above 150 (measured 134)."""
    n = 50
    for i in range(0, n, 5):
        t = i / (n - 1)
        chord = 2.0 + (0.6 - 2.0) * t
        spec = parse_spec(example(chord, 12.0 * (1 - t)))
        x, cells, own = layered_cells(spec.regions, 0.004 * chord / 1.5, 1)
        A = _angles(x, cells)
        assert A.min() >= 0.8 * math.degrees(math.atan(0.218)), (i, A.min())
        assert A.max() <= 150.0, (i, A.max())
        assert set(np.unique(own)) == set(range(len(spec.regions)))


def test_quadratic_cells_put_their_level_midpoints_on_the_splines():
    """Order 2: an edge along a ply boundary has its midpoint on the boundary's spline, off the
    straight chord by the sagitta L^2 kappa / 8 (at most; the cut edges and the webs' are
    straight); order 1 cells are the same vertices. (The order-2 mesh's areas are the OCC
    model's: test_plies_have_the_occ_geometry.)"""
    spec = parse_spec(example())
    x1, c1, o1 = layered_cells(spec.regions, 0.01, 1)
    x2, c2, o2 = layered_cells(spec.regions, 0.01, 2)
    assert np.array_equal(c2[:, :3], c1) and np.array_equal(o1, o2)
    assert np.allclose(x2[: len(x1)], x1, rtol=0, atol=1e-12 * np.abs(x1).max())  # same vertices
    # the tightest curve a used level has: the leading edge's radius 1.1019 t^2 c (Abbott &
    # von Doenhoff sec. 6.4; t = 0.18, c = 1.5) less the leading-edge skin's 5.2 mm
    r_min = 1.1019 * 0.18**2 * 1.5 - 0.0052
    for e, (i, j) in enumerate(((1, 2), (0, 2), (0, 1))):
        L = np.linalg.norm(x2[c2[:, i]] - x2[c2[:, j]], axis=1)
        off = np.linalg.norm(x2[c2[:, 3 + e]] - 0.5 * (x2[c2[:, i]] + x2[c2[:, j]]), axis=1)
        assert np.all(off <= 1.05 * L**2 / (8 * r_min))  # the sagitta L^2 kappa / 8
    assert off.max() >= 0.5 * 0.01**2 / (8 * r_min)  # curved: at the leading edge



def test_a_moved_section_is_meshed_where_it_is():
    """Far from the origin the regions are moved (crosssections.placement.translated_spec):
    the layered mesh is the same mesh, moved by the same vector."""
    from crosssections.placement import translated_spec

    spec = parse_spec(example(0.6))
    d = np.array([250.0, -40.0])
    x0, c0, o0 = layered_cells(spec.regions, 0.01, 2)
    x1, c1, o1 = layered_cells(translated_spec(spec, d).regions, 0.01, 2)
    assert np.array_equal(c0, c1) and np.array_equal(o0, o1)
    assert np.allclose(x1, x0 + d, rtol=0, atol=1e-12 * np.abs(x1).max())


def _lower_upper_at_the_le() -> dict:
    return {"materials": AL, "regions": [blade_section("0012", chord=1.0, skin=[
        {"from": 0.0, "to": 1.0, "side": "upper", "layup": PLY},
        {"from": 0.0, "to": 1.0, "side": "lower", "layup": PLY[:1]}])],
        "mesh": {"size": 0.02, "mesher": "layered"}}


@pytest.mark.parametrize("case, match", [
    ("le", r"mesh.mesher: layered cannot mesh this section: the leading edge lies between "
           r"two skin segments .* give the segment across it side: both"),
    ("other", r"mesh.mesher: layered cannot mesh this section: region 1 \(al\) is not a ply "
              r"of an airfoil region .*use mesher: gmsh"),
    ("web", r"web 0 \(x/c 0.29 to 0.31\) is not inside one skin segment"),
    ("order3", r"mesh.order is 3: the layered mesher makes meshes of order 1 or 2"),
])
def test_what_it_cannot_mesh_is_refused_naming_the_key(case, match):
    if case == "le":
        spec = _lower_upper_at_the_le()
    else:
        spec = {"materials": AL, "regions": [blade_section("0012", chord=1.0, skin=[
            {"from": 0.0, "to": 0.3, "side": "both", "layup": PLY},
            {"from": 0.3, "to": 1.0, "side": "both", "layup": PLY[:1]}],
            webs=[{"at": 0.3 if case == "web" else 0.5, "layup": PLY}])],
            "mesh": {"size": 0.02, "mesher": "layered", "order": 3 if case == "order3" else 2}}
        if case == "other":
            spec["regions"].append({"material": "al", "shape": "circle", "radius": 0.005,
                                    "center": [0.1, 0.0]})
    with pytest.raises(MeshError, match=match):
        build_mesh(parse_spec(spec))


def test_the_calculator_refuses_in_one_line_and_the_schema_a_file(tmp_path, capsys):
    p = tmp_path / "le.yaml"
    p.write_text(yaml.safe_dump(_lower_upper_at_the_le()))
    assert main(["analyze", str(p), "-q"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "mesh.mesher: layered cannot mesh" in err[0], err
    spec = {"materials": AL, "regions": [{"material": "al", "shape": "circle", "radius": 1.0}],
            "mesh": {"file": "m.msh", "tags": {1: "al"}, "mesher": "layered"}}
    with pytest.raises(SpecError, match=r"mesh.mesher is layered, but the mesh is read from "
                                        r"`file`.*drop mesh.mesher"):
        parse_spec(spec)


@pytest.mark.mpi
def test_two_ranks_solve_the_layered_mesh_as_one(tmp_path):
    """mpirun -n 2 (rank 0 meshes, dolfinx distributes): the same cells and the same 6x6 as
    one process, to round-off."""
    from conftest import run_module

    f = tmp_path / "b.yaml"
    f.write_text(yaml.safe_dump(example(0.6, 5.0, size=0.01, mesher="layered",
                                        error_estimate=False)))
    one, two = tmp_path / "one.json", tmp_path / "two.json"
    for out, n in ((one, 1), (two, 2)):
        p = run_module("crosssections", "analyze", str(f), "--analyses", "stiffness,mass",
                       "--json", str(out), "-q", nprocs=n)
        assert p.returncode == 0, p.stderr
    a, b = json.loads(one.read_text()), json.loads(two.read_text())
    assert b["mesh"]["ranks"] == 2 and b["mesh"]["cells"] == a["mesh"]["cells"]
    assert a["mesh"]["mesher"] == b["mesh"]["mesher"] == "layered"
    Ka, Kb = np.asarray(a["stiffness_matrix"]), np.asarray(b["stiffness_matrix"])
    assert _scaled(Kb, Ka) < 1e-9
    assert np.allclose(b["mass_matrix"], a["mass_matrix"], rtol=1e-12,
                       atol=1e-12 * np.abs(a["mass_matrix"]).max())


def test_a_level_is_a_spline_between_each_two_of_its_corners():
    """crosssections.layered._Chain: between two corners the interpolating spline, as OCC's
    between the same corners; across a corner no smoothing. Points along two straight legs
    (1 long, then 0.5, meeting at a right angle): with the corner flagged every point of the
    chain lies on a leg (a spline through collinear points is their line) and the length is
    1.5 exactly; a single spline through all of them overshoots the corner."""
    from crosssections.layered import _Chain

    P = np.r_[np.c_[np.linspace(0, 1, 6), np.zeros(6)],
              np.c_[np.ones(3), np.linspace(0, 0.5, 4)[1:]]]
    corner = np.zeros(len(P), dtype=bool)
    corner[5] = True
    ch = _Chain(P, 0.05, corner)
    assert ch.length == pytest.approx(1.5, rel=1e-12)
    X = ch.at(np.linspace(0, 1.5, 301))
    on_leg = np.minimum(np.abs(X[:, 1]), np.abs(X[:, 0] - 1.0))
    assert on_leg.max() < 1e-12 * ch.length
    assert np.allclose(ch.at(1.0), [1.0, 0.0], atol=1e-12 * ch.length)
    smooth = _Chain(P, 0.05).at(np.linspace(0, 1.5, 301))
    assert np.minimum(np.abs(smooth[:, 1]), np.abs(smooth[:, 0] - 1.0)).max() > 1e-3


def test_accuracy_on_demand_refines_layered_meshes():
    """mesh.accuracy with the layered mesher (the loop refines mesh.size of the same spec, so
    every level is layered): it stops when the estimate is below the tolerance, and the result
    is the last level's layered mesh (measured on this 0.6 m station: 629 cells, estimate
    2.1e-2, then 3,082 cells, 7.7e-4)."""
    r = analyze_spec(example(0.6, 0.0, size=0.02, order=2, mesher="layered", accuracy=1e-3),
                     analyses=["stiffness", "mass"])
    acc = r.accuracy
    assert acc["reached"] and len(acc["levels"]) >= 2, acc
    assert r.error_estimate["max"] < 1e-3
    assert r.mesh.mesher == "layered" and r.mesh.cells == acc["levels"][-1]["cells"]
