"""Issue 5, item 7: natural frequencies of a clamped-free beam, the 3D solid against the rods
(``analysis: {kind: modal, modes: 6}``), one scene run three ways (cosserat, kirchhoff, solid).

The beam: a 1 x 1.5 rectangle (E = 1000, nu = 0.3, rho = 1; width 1 along s1 = d1 = y, depth 1.5
along s2 = d2 = z), length 20, clamped at the start. The rods take crosssections' 6x6 stiffness
and 6x6 mass (rotary inertia included) from the scene's spec; the solid its consistent mass (P2,
SLEPc shift-and-invert). Modes are matched by shape, not by order: the modal assurance
criterion MAC = (a.b)^2 / (a.a b.b) of the station motions, a = [u; r_g theta] (mean
displacement and rotation of each station face in 3D, the nodes' displacement and rotation on
the rod, r_g the section's radius of gyration so that bending and twist weigh alike), and each
3D mode is compared with the rod mode of largest MAC; the two must also agree on the kind
(bending about d1 or d2, torsion).

What rod theory leaves out, and the tolerance:
- Bending: the Cosserat rod has shear and rotary inertia (Timoshenko's beam); the Kirchhoff rod
  has neither, which raises its first frequency by about (1 + E/(k G)) (r/L)^2 (beta_1 L)^2 / 2
  = 0.15 % (about d2) and 0.33 % (about d1) (Timoshenko, Young & Weaver, Vibration Problems in
  Engineering, 5.12). The 3D clamp (u = 0 on the face: modal analysis has no weak clamp) stops
  the root's Poisson contraction and warping, a first-order end effect: 0.077 h/L of the static
  compliance of a square at nu = 0.3 (README: The 3D solid), about half of it in frequency,
  0.2-0.3 % here.
- Torsion: the rods use GJ (free warping) and the polar mass moment; the 3D clamp restrains the
  warping (for a compact section about 1 % of the twist at L/h = 10, tests/test_rod_warping_solid
  .py, so ~0.5 % at L/h = 13-20, half of it in frequency), and the 3D section's warping motion
  carries kinetic energy that the rod does not have (Vlasov's warping inertia, O((h/L)^2)).
- The 3D mesh's own error: 0.02 % in bending, 0.11 % in torsion (measured: size 0.375 against
  0.25).
Tolerance 1 % for the first bending modes about d1 and d2 and the first torsion mode, both rod
models: a few times the sum of these estimates (each known to its order of magnitude only).
Measured (3D / rod - 1, per cent, bending about d2 / about d1 / torsion): cosserat +0.38 / +0.30
/ +0.58, kirchhoff +0.23 / -0.04 / +0.58 on the default run's mesh (size 0.375, 21k dofs);
+0.36 / +0.28 / +0.46 and +0.20 / -0.05 / +0.46 at size 0.25 (42k dofs).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rodfem.scene import run_scene

E, NU, RHO = 1000.0, 0.3, 1.0
B, H, L = 1.0, 1.5, 20.0
SPEC = {"materials": {"m": {"E": E, "nu": NU, "rho": RHO}},
        "regions": [{"material": "m", "shape": "rectangle", "width": B, "height": H}],
        "mesh": {"size": 0.1, "order": 2}}
R_G = math.sqrt((B * H**3 + H * B**3) / 12 / (B * H))  # radius of gyration about d3
FIRST = ("bending_about_d2", "bending_about_d1", "torsion")


def modal_scene(model: str = "cosserat", modes: int = 6) -> dict:
    return {"rod": {"centerline": {"kind": "straight", "start": [0, 0, 0], "end": [L, 0, 0]},
                    "d1": [0, 1, 0], "elements": 10, "degree": 2},
            "section": {"spec": SPEC}, "model": model,
            "supports": [{"at": "start", "clamp": True}],
            "analysis": {"kind": "modal", "modes": modes}}


def shape(mode: dict) -> np.ndarray:
    """[u; r_g theta] at the stations, from a rod's or the solid's mode record."""
    u = np.asarray(mode.get("displacement", mode.get("centerline_displacement")))
    th = np.asarray(mode.get("rotation", mode.get("centerline_rotation")))
    return np.concatenate([u.ravel(), R_G * th.ravel()])


def mac(a: np.ndarray, b: np.ndarray) -> float:
    return float(a @ b) ** 2 / float((a @ a) * (b @ b))


def match(solid_modes: list, rod_modes: list) -> list[tuple[int, float]]:
    """For each 3D mode: the index of the rod mode of largest MAC, and that MAC."""
    out = []
    for sm in solid_modes:
        m = [mac(shape(sm), shape(rm)) for rm in rod_modes]
        out.append((int(np.argmax(m)), float(max(m))))
    return out


def solid_modes(solid: dict) -> dict:
    sc = modal_scene()
    sc["model"] = "solid"
    sc["solid"] = dict(solid)
    out = run_scene(sc)
    assert out["converged"]
    return out


def compare(solid: dict, tol: float) -> dict:
    out3 = solid_modes(solid)
    rows = {}
    for model in ("cosserat", "kirchhoff"):
        rod = run_scene(modal_scene(model))
        assert rod["converged"] and len(rod["frequencies_hz"]) == 6
        # the rod and the solid report at the same stations (the rod's 21 nodes)
        np.testing.assert_allclose(out3["stations"], rod["modes"][0]["s"], atol=1e-12)
        pairs = match(out3["modes"], rod["modes"])
        # one-to-one: no two 3D modes take the same rod mode
        assert len({j for j, _ in pairs}) == len(pairs), pairs
        for kind in FIRST:
            i = [md["kind"] for md in out3["modes"]].index(kind)  # first 3D mode of this kind
            j, m = pairs[i]
            assert m > 0.99, (model, kind, m)
            assert rod["modes"][j]["kind"] == kind
            f3, fr = out3["frequencies_hz"][i], rod["frequencies_hz"][j]
            rows[model, kind] = f3 / fr - 1
            assert f3 / fr - 1 == pytest.approx(0.0, abs=tol), (model, kind, f3 / fr - 1)
    return {"rows": rows, "out": out3}


def test_first_bending_and_torsion_frequencies_against_3d():
    r = compare({"size": 0.375, "axial_size": 0.75}, 0.01)
    # order alone would not tell: the first torsion mode is the 5th of six, after the second
    # bending modes
    kinds = [md["kind"] for md in r["out"]["modes"]]
    assert kinds.index("torsion") == 4
    # the Kirchhoff rod's missing shear and rotary inertia show in bending (closed form above:
    # +0.15 % / +0.33 % on the Cosserat rod's frequency), not in torsion
    rows = r["rows"]
    for kind, dk in (("bending_about_d2", 0.0015), ("bending_about_d1", 0.0033)):
        assert (1 + rows["cosserat", kind]) / (1 + rows["kirchhoff", kind]) - 1 == \
            pytest.approx(dk, rel=0.25)
    assert rows["cosserat", "torsion"] == pytest.approx(rows["kirchhoff", "torsion"], abs=1e-6)


@pytest.mark.slow
def test_frequencies_on_a_finer_3d_mesh():
    """Size 0.25 (42k dofs): the same matches, the 3D frequencies within 0.15 % of the coarse
    mesh's (measured 0.02 % in bending, 0.11 % in torsion)."""
    a = compare({"size": 0.375, "axial_size": 0.75}, 0.01)["out"]["frequencies_hz"]
    b = compare({"size": 0.25, "axial_size": 0.5}, 0.01)["out"]["frequencies_hz"]
    np.testing.assert_allclose(b, a, rtol=1.5e-3)
