"""Error estimates and accuracy of the 3D solid (issue 14; rodfem.solid.accuracy).

The estimate (the reported mesh and two coarser ones, Richardson with the observed order) is
checked against the true error of closed forms, on meshes whose discretisation error is well
above the difference between 3D elasticity and the closed form:

- [TB0] Timoshenko's cantilever at nu = 0, k = 5/6 (exact for the rectangle at nu = 0 up to the
  end zones; tests/test_solid_cantilever.py): w = P L^3 / (3 E I) + P L / (k G A). 3D elasticity
  differs from it by about +7e-5 at L/h = 5 (the converged 3D value of benchmarks/solid.py's
  accuracy rows), +1e-5 at L/h = 10: where the mesh's error is not well above that, the true
  error is taken against a 3D solve at half the size in the same test.
- [ST] The circular shaft in torsion: twist T L / (G J), J = pi R^4 / 2 (Saint-Venant; the
  linear end traction is the exact stress and the circle does not warp: only the mesh's error
  remains; tests/test_solid_torsion.py).
"""

from __future__ import annotations

import copy
import functools
import math

import numpy as np
import pytest

from rodfem.numerics.rotations import log_so3
from rodfem.solid import run_scene

E = 1000.0
HONEST = 3.0


def cantilever(L=5.0, nu=0.0, **solid):
    P = 1e-3
    sc = {"rod": {"centerline": {"kind": "straight", "start": [0, 0, 0], "end": [L, 0, 0]},
                  "d1": [0, 1, 0], "elements": 2, "degree": 1},
          "section": {"spec": {"materials": {"m": {"E": E, "nu": nu, "rho": 1.0}},
                               "regions": [{"material": "m", "shape": "rectangle",
                                            "width": 1.0, "height": 1.0}]}},
          "supports": [{"at": "start", "clamp": True}],
          "loads": [{"at": "end", "force": [0, 0, P]}], "solid": solid}
    w = P * L**3 / (3 * E / 12) + P * L / (5 / 6 * E / 2)  # [TB0]
    return sc, w


def shaft(L=4.0, **solid):
    T, nu = 1e-2, 0.3
    sc = {"rod": {"centerline": {"kind": "straight", "start": [0, 0, 0], "end": [L, 0, 0]},
                  "elements": 4, "degree": 1},
          "section": {"spec": {"materials": {"m": {"E": E, "nu": nu}},
                               "regions": [{"material": "m", "shape": "circle",
                                            "radius": 1.0}]}},
          "supports": [{"at": "start", "clamp": True}],
          "loads": [{"at": "end", "moment": [T, 0, 0]}], "solid": solid}
    return sc, T * L / (E / (2 * (1 + nu)) * math.pi / 2)  # [ST]


def _ratio_deflection(out, w):
    """true / estimated error of the tip position (relative to the tip displacement)."""
    u = np.asarray(out["tip"]["displacement"])
    true = abs(u[2] - w) / np.linalg.norm(u)
    return true / out["error_estimate"]["tip"]["position"], true


def _ratio_twist(out, angle):
    th = np.linalg.norm(log_so3(np.asarray(out["tip"]["rotation"])))
    true = abs(th - angle) / th
    return true / out["error_estimate"]["tip"]["rotation"], true


def test_estimate_of_the_nu0_cantilever_and_the_switch():
    """[TB0] at the mesh of tests/test_solid_cantilever.py (size 0.25, layers 0.25): honest;
    the explicit size is the reported mesh; error_estimate: false skips the two solves."""
    sc, w = cantilever(size=0.25, axial_size=0.25)
    out = run_scene(sc)
    est = out["error_estimate"]
    assert est["method"] == "richardson" and len(est["meshes"]) == 2
    assert all(m["dofs"] < out["dofs"] for m in est["meshes"])
    assert {m["size"] for m in est["meshes"]} == {0.25 * 1.5, 0.25 * 2.25}
    assert "accuracy" not in out  # an explicit size: no refinement
    ratio, true = _ratio_deflection(out, w)
    assert 1 / HONEST <= ratio <= HONEST, (ratio, true, est)
    off = copy.deepcopy(sc)
    off["solid"]["error_estimate"] = False
    out2 = run_scene(off)
    assert "error_estimate" not in out2 and out2["dofs"] == out["dofs"]
    assert out2["tip"]["position"] == pytest.approx(out["tip"]["position"], rel=1e-12)


@pytest.mark.slow
@pytest.mark.parametrize("L,size", [(5.0, 0.375), (10.0, 0.25)])
def test_estimate_of_the_nu0_cantilever_is_honest(L, size):
    """Against a 3D solve at half the size in the same test, not [TB0]: at L/h = 10 and size
    0.25 the mesh's error (1.1e-5) and the end zones' difference from the closed form (+1e-5,
    the converged 3D value) are of one size and cancel (-9e-7 against [TB0]; measured at 4k-177k
    dofs). The reference's own error is ~2^-3 of the tested mesh's (observed order 3-4)."""
    sc, w = cantilever(L, size=size, axial_size=size)
    out = run_scene(sc)
    ref, _ = cantilever(L, size=size / 2, axial_size=size / 2, error_estimate=False)
    w_ref = run_scene(ref)["tip"]["displacement"][2]
    assert abs(w_ref - w) / w < 1e-4  # [TB0] up to its end zones
    u = np.asarray(out["tip"]["displacement"])
    true = abs(u[2] - w_ref) / np.linalg.norm(u)
    ratio = true / out["error_estimate"]["tip"]["position"]
    assert 1 / HONEST <= ratio <= HONEST, (ratio, true)


@functools.cache
def _shaft_run(size: float):
    """The shaft at this size with its estimate, solved once for the two tests below."""
    sc, angle = shaft(size=size)
    return run_scene(sc), angle


@pytest.mark.slow
@pytest.mark.parametrize("size", [0.5, 0.35])
def test_estimate_of_the_shaft_in_torsion_is_safe(size):
    """[ST] The true error of the twist is at most 3 times its estimate on both meshes. At size
    0.35 the three meshes show no order (the two coarser, 7 and 11 elements around the circle,
    are off by -9.7e-5 and -1.2e-4, the reported one by +7.7e-6), and the estimate says so: its
    note names tip.rotation as pre-asymptotic, a bound."""
    out, angle = _shaft_run(size)
    ratio, true = _ratio_twist(out, angle)
    assert ratio <= HONEST, (ratio, true)
    if size == 0.35:
        assert "tip.rotation" in out["error_estimate"]["note"]


@pytest.mark.slow
@pytest.mark.parametrize("size", [0.5, pytest.param(0.35, marks=pytest.mark.xfail(
    strict=True, reason="a known over-estimate on the safe side (32x): no order is observable "
    "on the three meshes, so the estimate (2.5e-4, true error 7.7e-6) is a bound and says so; "
    "test_estimate_of_the_shaft_in_torsion_is_safe checks that bound"))])
def test_estimate_of_the_shaft_in_torsion_is_honest(size):
    """[ST] The true error within a factor 3 of the estimate, both ways."""
    out, angle = _shaft_run(size)
    ratio, true = _ratio_twist(out, angle)
    assert 1 / HONEST <= ratio <= HONEST, (ratio, true)


@pytest.mark.slow
def test_default_accuracy_makes_a_reference_solution():
    """No size: solid.accuracy 1e-3 by default; the levels, and a true error below it."""
    sc, w = cantilever(L=5.0)
    out = run_scene(sc)
    acc = out["accuracy"]
    assert acc["tol"] == 1e-3 and acc["reached"]
    assert len(acc["levels"]) >= 3 and acc["levels"][0]["estimate"] is None
    assert acc["levels"][-1]["estimate"] == out["error_estimate"]["max"] <= 1e-3
    u = np.asarray(out["tip"]["displacement"])
    assert abs(u[2] - w) / np.linalg.norm(u) < 1e-3


def test_default_accuracy_of_a_shaft_in_torsion():
    """[ST] with no size: the tip centroid stays put (only discretisation noise moves it), so its
    position error is relative to the solid's largest displacement (the surface's turn, R theta;
    rodfem.accuracy.STILL_TIP), not to the noise: the loop ends within four levels (20k dofs
    here) with the twist within 1e-3 of T L / (G J). (Relative to the centroid's own noise, the
    estimate was 409 at size 0.5 and the loop refined to 1e6 dofs without reaching 1e-3.)"""
    sc, angle = shaft()
    out = run_scene(sc)
    acc = out["accuracy"]
    assert acc["reached"] and len(acc["levels"]) <= 4 and out["dofs"] < 30000, acc
    assert out["error_estimate"]["tip"]["position"] < 1e-3
    th = np.linalg.norm(log_so3(np.asarray(out["tip"]["rotation"])))
    assert abs(th - angle) / angle < 1e-3


def test_accuracy_needs_the_estimate():
    from rodfem.solid import SolidInputError
    sc, _ = cantilever(size=0.5, accuracy=1e-3, error_estimate=False)
    with pytest.raises(SolidInputError, match="accuracy"):
        run_scene(sc)
