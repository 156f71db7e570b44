"""Issue 5, item 1: a rectangular cantilever under a transverse tip force, one scene run both ways
(``model: cosserat`` and ``model: solid``), L/h from 5 to 50.

The section is a 0.5 x 1 rectangle (E = 1000, nu = 0.3), the force along d2 (the 1-deep
direction, bending about d1). The rod is Timoshenko's beam with the section's computed stiffness
(crosssections: EI1 = K[3,3], the energy-consistent shear stiffness GA2 = K[1,1]):

    w_T = P L^3 / (3 EI1) + P L / GA2                          [T] (Timoshenko, Strength of
                                                                    Materials I, art. 39)

and the 3D solid uses the weak clamp (``solid: {clamp: mean}``: zero mean displacement and
best-fit rotation of the root face, which warps and contracts freely: the clamp rod theory
means). What rod theory leaves out is then the Saint-Venant end zones (about one depth at each
end, where the 3D stresses are not the beam's), which change the tip deflection by
O((h/L)^2) relative: the error must fall as (h/L)^2 (the issue's wording).

Tolerance: 0.1 (h/L)^2. Its scale is the rod's own (h/L)^2 term, the shear deflection
P L / GA2 = 0.78 (h/L)^2 of the bending deflection (3 EI1 / GA2 = 0.78 h^2 here): the end zones
act over a length h out of L, so they perturb that term by a fraction of itself; the tolerance
allows 1/8 of it. Euler-Bernoulli (no shear term) is 0.78 (h/L)^2 off and fails it. Measured
3D / rod - 1 = -0.024 (h/L)^2 (L/h = 5), -0.028 (10), -0.032 (20) on the default run's mesh;
-0.0237, -0.0278, -0.0297, -0.0309 (L/h = 5, 10, 20, 50) on the slow test's: observed order 1.8
to 1.95.

The tip force is scaled with L so that the tip deflection stays 1e-4 L: the rod is geometrically
exact, the 3D solid linear, and their difference (w/L)^2 ~ 1e-8 is far below what is compared.
"""

from __future__ import annotations

import copy

import numpy as np
import pytest

from rodfem.scene import run_scene

E, NU = 1000.0, 0.3
B, H = 0.5, 1.0  # width along s1 = d1, depth along s2 = d2 (the load's direction)
SECTION_SIZE = 0.05  # crosssections' mesh: K converged to ~1e-7 (P2 on a rectangle)


def rect_spec(b=B, h=H, nu=NU):
    return {"materials": {"m": {"E": E, "nu": nu, "rho": 1.0}},
            "regions": [{"material": "m", "shape": "rectangle", "width": b, "height": h}],
            "mesh": {"size": SECTION_SIZE, "order": 2}}


def run_both(scene: dict, solid: dict) -> tuple[dict, dict]:
    """The scene as given (a rod model) and the same scene with ``model: solid`` and ``solid``."""
    rod = run_scene(copy.deepcopy(scene))
    sc = copy.deepcopy(scene)
    sc["model"], sc["solid"] = "solid", dict(solid)
    out = run_scene(sc)
    assert rod["converged"] and out["converged"] and out["model"] == "solid"
    return rod, out


def tip_force(L: float) -> float:
    """P giving a tip deflection of about 1e-4 L (Euler-Bernoulli)."""
    EI = E * B * H**3 / 12
    return 1e-4 * 3 * EI / L**2


def cantilever_scene(slenderness: float, *, model: str = "cosserat") -> dict:
    L = float(slenderness) * H
    return {"rod": {"centerline": {"kind": "straight", "start": [0, 0, 0], "end": [L, 0, 0]},
                    "d1": [0, 1, 0], "elements": 8, "degree": 2},
            "section": {"spec": rect_spec()}, "model": model,
            "supports": [{"at": "start", "clamp": True}],
            "loads": [{"at": "end", "force": [0, 0, tip_force(L)]}],
            "analysis": {"kind": "static"}}


def stiffness():
    import crosssections

    return np.asarray(crosssections.analyze_spec(rect_spec(), analyses=["stiffness"])
                      .stiffness_matrix)


def compare(slenderness: float, solid: dict, K: np.ndarray) -> dict:
    """Rod and 3D tip deflections of one slenderness, against [T] and Euler-Bernoulli."""
    L = float(slenderness) * H
    P = tip_force(L)
    rod, out = run_both(cantilever_scene(slenderness), solid)
    w_rod, w_3d = rod["tip"]["displacement"][2], out["tip"]["displacement"][2]
    w_eb = P * L**3 / (3 * K[3, 3])
    w_t = w_eb + P * L / K[1, 1]
    return {"rod_vs_T": w_rod / w_t - 1, "d": w_3d / w_rod - 1, "eb": w_3d / w_eb - 1,
            "shear_term": w_t / w_eb - 1, "dofs": out["dofs"]}


def check(rows: dict) -> None:
    for lh, r in rows.items():
        hl2 = (H / (lh * H)) ** 2
        # the rod is Timoshenko's beam [T] with crosssections' K: 8 P2 elements represent the
        # cubic deflection (measured 4e-10 .. 1e-7, the rest the load's (w/L)^2 ~ 1e-8)
        assert abs(r["rod_vs_T"]) < 1e-6, (lh, r)
        # the section's shear term is the (h/L)^2 scale: 3 EI1 / GA2 = 0.78 h^2 (K from a
        # converged section solve; 0.78 = E/(4 k G) with k = 0.833)
        assert r["shear_term"] / hl2 == pytest.approx(0.78, abs=0.01)
        assert abs(r["d"]) < 0.1 * hl2, (lh, r)
        # Euler-Bernoulli misses the shear term and is outside the tolerance
        assert abs(r["eb"]) > 0.5 * hl2, (lh, r)
    lhs = sorted(rows)
    for a, b in zip(lhs, lhs[1:]):
        order = np.log(rows[a]["d"] / rows[b]["d"]) / np.log(b / a)
        # the error falls as (h/L)^2 (measured 1.77 from 5 to 10, 1.85 from 10 to 20)
        assert 1.6 < order < 2.4, (a, b, order, rows)


def test_rectangle_cantilever_error_falls_as_h_over_L_squared():
    """L/h = 5, 10, 20 on a coarse 3D mesh (size h/4, 8k-19k dofs; its own error in the
    difference is below 5e-6, a tenth of the L/h = 20 difference: measured by the slow test)."""
    K = stiffness()
    rows = {lh: compare(lh, {"clamp": "mean", "size": 0.25}, K) for lh in (5, 10, 20)}
    check(rows)


@pytest.mark.slow
def test_rectangle_cantilever_to_L_over_h_50_on_a_finer_mesh():
    """The issue's range L/h = 5 to 50 on the finer 3D mesh (size h/6, 16k-125k dofs)."""
    K = stiffness()
    rows = {lh: compare(lh, {"clamp": "mean", "size": 1 / 6}, K) for lh in (5, 10, 20, 50)}
    check(rows)


@pytest.mark.slow
def test_full_clamp_at_nu_zero_matches_the_weak_clamp():
    """With nu = 0 the physical clamp (u = 0 on the face) has no Poisson contraction to stop:
    the full-clamp 3D beam agrees with the rod to the same O((h/L)^2) (measured +5.6e-4 and
    -3.8e-4 (h/L)^2 at L/h = 5 and 10; README: The 3D solid: 3e-5 at L/h = 5 for a square)."""
    for lh in (5, 10):
        sc = cantilever_scene(lh)
        sc["section"]["spec"] = rect_spec(nu=0.0)
        rod, out = run_both(sc, {"size": 0.25})
        d = out["tip"]["displacement"][2] / rod["tip"]["displacement"][2] - 1
        assert abs(d) < 0.1 / lh**2, (lh, d)
