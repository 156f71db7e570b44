"""Error estimates of the rods (issue 14): honest on every closed form, and the keys.

The estimate (rodfem.accuracy: the same scene on twice the elements, Richardson with rate 2p) is
checked against the true error of each reference below: wherever the true error is above the
solver's resolution (FLOOR), true / estimate lies in [1/3, 3]; where the discrete solution is
exact (the linear Timoshenko cantilever on P >= 2, the rotation of a pure-moment roll-up) both
are at round-off.

References (each expected value cites one):
- [TB] Timoshenko cantilever, tip force P: w = P L^3 / (3 EI) + P L / (k G A) (source 001,
  exercise 6.4 (6.87)-(6.93); tests/test_rod_closed_forms.py).
- [RU] Roll-up by an end moment M: a circle of radius EI / M, tip rotation M L / EI.
- [PC] Propped cantilever (clamped at 0, on a roller at L) under a uniform load q, with shear:
  the roller's reaction R from compatibility, R (L^3 / (3 EI) + L / GA) = q L^4 / (8 EI) + q L^2 /
  (2 GA) (superposition of the cantilever deflections; Timoshenko & Gere, Mechanics of
  Materials, statically indeterminate beams), the clamp's force and moment from statics.
- [EU] Euler column with the shear and extension of the Cosserat rod: P^2 (1/GA - 1/EA) + P -
  P_E = 0 (tests/test_rod_validation.py [EU]).
- [BD] Bisshopp & Drucker's elastica under a tip force (Q. Appl. Math. 3 (1945) 272-275), by
  quadrature (tests/test_rod_validation.py ``_elastica``): tip deflections and tip angle.
- [EB] Cantilever frequencies (beta L)^2 sqrt(EI / (mu L^4)), beta L = 1.8751041, 4.6940911,
  7.8547574; fixed-free shaft and bar (2n - 1) pi / (2L) sqrt(GJ / J3), sqrt(EA / mu)
  (tests/test_rod_modal.py).
- [CB] Castigliano for an arc cantilever with an out-of-plane tip load (tests/
  test_rod_closed_forms.py [CB]).
"""

from __future__ import annotations

import copy

import numpy as np
import pytest

from rod_fixtures import cantilever, expm_skew, run
from rodfem.accuracy import quantities
from rodfem.numerics.rotations import log_so3
from test_rod_validation import _elastica

#: relative errors below this are at the resolution of the Newton solves (rtol 1e-9)
FLOOR = 1e-9
#: the honesty window: true / estimate in [1 / HONEST, HONEST]
HONEST = 3.0


#: estimate key -> the OUT key it estimates
OUT_KEY = {"tip.position": "tip", "tip.rotation": "tip", "reactions": "reactions",
           "frequencies_hz": "frequencies_hz", "critical_load_factors": "buckling",
           "limit_load_factor": "limit_load_factor"}


def _rel_true(out: dict, exact: dict, *, length: float) -> dict[str, float]:
    """True relative errors of OUT against the exact values of the same keys, with the scales
    the estimate uses (rodfem.accuracy.quantities)."""
    u_max = np.linalg.norm(out["tip"]["displacement"]) if out.get("tip") else 0.0
    R0 = np.asarray(out["tip"]["rotation"]) if out.get("tip") else None
    qa = quantities(out, length=length, u_max=u_max, rotation_reference=R0)
    qe = quantities({**out, **exact}, length=length, u_max=u_max, rotation_reference=R0)
    errs = {}
    for k, q in qa.items():
        if OUT_KEY[k] in exact:
            n = min(q.value.size, qe[k].value.size)
            errs[k] = float(np.linalg.norm(q.value[:n] - qe[k].value[:n]) / q.scale)
    return errs


def _estimates(out: dict) -> dict[str, float]:
    est = out["error_estimate"]
    flat = {f"tip.{k}": v for k, v in (est.get("tip") or {}).items()}
    flat.update({k: est[k] for k in ("reactions", "frequencies_hz", "critical_load_factors")
                 if k in est})
    return flat


# -- the closed forms -----------------------------------------------------------------------------
def timoshenko(elements, degree):
    L, E, G, k, h = 1.0, 1.0, 1.0 / 2.6, 5.0 / 6.0, 0.1
    EI, GA = E * h**4 / 12, k * G * h * h
    P = 1e-6 * 3 * EI / L**2  # linear regime
    sc = cantilever(L, elements=elements, degree=degree,
                    section={"EA": E * h * h, "GA1": GA, "GA2": GA, "GJ": G * 0.1406 * h**4,
                             "EI1": EI, "EI2": EI},
                    loads=[{"at": "end", "force": [0, 0, P]}])
    w = P * L**3 / (3 * EI) + P * L / GA  # [TB]
    th = P * L**2 / (2 * EI)  # [TB]: the section turns by the bending slope only
    # linear theory: the deflection and the angle (the tip's shortening, 6e-7 of w, is not in
    # the closed form)
    return sc, {"tip_z": w, "tip_angle": th}, L


def rollup(elements, degree, turns=0.25):
    L, EI = 10.0, 2.0
    M = 2 * np.pi * turns * EI / L
    sc = cantilever(L, elements=elements, degree=degree, steps=max(1, int(4 * turns)),
                    section={"EA": 1e4, "GA1": 1e4, "GA2": 1e4, "GJ": 1.0, "EI1": EI, "EI2": EI},
                    loads=[{"at": "end", "moment": [0, M, 0]}])
    k = M / EI  # [RU]
    x = [np.sin(k * L) / k, 0.0, -(1 - np.cos(k * L)) / k]
    tip = {"position": x, "displacement": np.subtract(x, [L, 0, 0]).tolist(),
           "rotation": expm_skew([0, k * L, 0]).tolist()}
    return sc, {"tip": tip}, L


def propped(elements, degree):
    L, EI, GA, q = 2.0, 3.0, 40.0, 1e-4
    sc = cantilever(L, elements=elements, degree=degree,
                    section={"EA": 1e5, "GA1": GA, "GA2": GA, "GJ": 2.0, "EI1": EI, "EI2": EI},
                    loads=[{"distributed": [0, 0, -q]}])
    sc["supports"].append({"at": "end", "fix": ["uz"]})  # a roller: no membrane force
    R = (q * L**4 / (8 * EI) + q * L**2 / (2 * GA)) / (L**3 / (3 * EI) + L / GA)  # [PC]
    reactions = [{"at": "start", "s": 0.0, "force": [0.0, 0.0, q * L - R],
                  "moment": [0.0, R * L - q * L**2 / 2, 0.0]},  # statics about the clamp
                 {"at": "end", "s": L, "force": [0.0, 0.0, R], "moment": [0.0, 0.0, 0.0]}]
    return sc, {"reactions": reactions}, L


def euler_column(elements, degree):
    EA, GA, EI, L = 1e4, 2e2, 10.0, 1.0
    sc = {"rod": {"centerline": {"kind": "straight", "start": [0, 0, 0], "end": [L, 0, 0]},
                  "d1": [0, 1, 0], "elements": elements, "degree": degree},
          "section": {"EA": EA, "GA1": GA, "GA2": GA, "GJ": 10.0, "EI1": EI, "EI2": 2 * EI},
          "supports": [{"at": "start", "pin": True, "fix": ["rx"]},
                       {"at": "end", "fix": ["uy", "uz"]}],
          "loads": [{"at": "end", "force": [-1.0, 0, 0]}],
          "analysis": {"kind": "buckling", "load_factor": 1.0, "modes": 1, "refine": 6}}
    PE, a = np.pi**2 * EI / L**2, 1 / GA - 1 / EA
    crit = (-1 + np.sqrt(1 + 4 * a * PE)) / (2 * a)  # [EU]
    return sc, {"buckling": {"critical_load_factors": [crit]}}, L


def elastica(elements, degree, alpha=2.0):
    L, EI = 1.0, 1.0
    sc = cantilever(L, elements=elements, degree=degree, model="kirchhoff", steps=4,
                    section={"EA": 1e12, "GA1": 1e12, "GA2": 1e12, "GJ": 1.0, "EI1": EI,
                             "EI2": EI},
                    loads=[{"at": "end", "force": [0, 0, -alpha * EI / L**2]}])
    dv, dh = _elastica(alpha)  # [BD]
    # the tip angle: sin theta_L = 1 - alpha (1 - dh)^2 / 2 ([BD]: 1 - dh = sqrt(2 sin / alpha))
    th = np.arcsin(alpha * (1 - dh) ** 2 / 2)
    u = [-dh * L, 0.0, -dv * L]
    tip = {"position": np.add([L, 0, 0], u).tolist(), "displacement": u,
           "rotation": expm_skew([0, th, 0]).tolist()}
    return sc, {"tip": tip}, L


BETA = np.array([1.875104068711961, 4.694091132974175, 7.854757438237613])


def cantilever_modes(elements, degree):
    L, EI1, EI2, mu, EA, GJ, J3 = 2.0, 3.0, 5.0, 1.5, 400.0, 2.0, 0.1
    sec = {"EA": EA, "GA1": 1e9, "GA2": 1e9, "GJ": GJ, "EI1": EI1, "EI2": EI2,
           "mass_per_length": mu, "rotary_inertia": [0.0, 0.0, J3]}
    sc = cantilever(L, elements=elements, degree=degree, section=sec)
    sc["analysis"] = {"kind": "modal", "modes": 6}
    f = np.sort(np.concatenate([  # [EB]
        BETA**2 * np.sqrt(EI1 / (mu * L**4)), BETA**2 * np.sqrt(EI2 / (mu * L**4)),
        np.arange(1, 6, 2) * np.pi / (2 * L) * np.sqrt(GJ / J3),
        np.arange(1, 6, 2) * np.pi / (2 * L) * np.sqrt(EA / mu)]))[:6] / (2 * np.pi)
    return sc, {"frequencies_hz": f.tolist()}, L


def arc_cantilever(elements, degree):
    R, a, EI, GJ, GA, P = 100.0, np.pi / 4, 8.333e5, 6.0e5, 5.0e6, 1e-3
    sc = {"rod": {"centerline": {"kind": "arc", "radius": R, "angle_deg": 45},
                  "d1": [0, 0, 1], "elements": elements, "degree": degree},
          "section": {"EA": 1e7, "GA1": GA, "GA2": GA, "GJ": GJ, "EI1": EI, "EI2": EI},
          "supports": [{"at": "start", "clamp": True}],
          "loads": [{"at": "end", "force": [0, 0, P]}]}
    delta = P * R**3 * ((a - np.sin(2 * a) / 2) / (2 * EI)
                        + (1.5 * a - 2 * np.sin(a) + np.sin(2 * a) / 4) / GJ) + P * a * R / GA
    return sc, {"tip_z": delta}, R * a  # [CB]: the out-of-plane deflection only


CASES = {
    "timoshenko P1 x4": (timoshenko, 4, 1), "timoshenko P1 x8": (timoshenko, 8, 1),
    "timoshenko P2 x4 (exact)": (timoshenko, 4, 2),
    "roll-up P1 x8": (rollup, 8, 1), "roll-up P2 x4": (rollup, 4, 2),
    "roll-up P3 x4": (rollup, 4, 3),
    "propped cantilever P1 x4": (propped, 4, 1), "propped cantilever P2 x2": (propped, 2, 2),
    "Euler column P2 x4": (euler_column, 4, 2), "Euler column P3 x2": (euler_column, 2, 3),
    "elastica P2 x4": (elastica, 4, 2), "elastica P3 x4": (elastica, 4, 3),
    "cantilever modes P2 x4": (cantilever_modes, 4, 2),
    "cantilever modes P3 x4": (cantilever_modes, 4, 3),
    "arc cantilever P1 x4": (arc_cantilever, 4, 1), "arc cantilever P2 x2": (arc_cantilever, 2, 2),
}


def honesty(name: str) -> dict[str, tuple[float, float]]:
    """{key: (true error, estimate)} of a case."""
    make, n, p = CASES[name]
    sc, exact, length = make(n, p)
    out = run(sc)
    assert out["converged"]
    est = _estimates(out)
    if "tip_z" in exact:  # linear theory ([TB], [CB]): the deflection (and the angle)
        u = np.asarray(out["tip"]["displacement"])
        true = {"tip.position": abs(u[2] - exact["tip_z"]) / np.linalg.norm(u)}
        if "tip_angle" in exact:
            angle = np.linalg.norm(log_so3(np.asarray(out["tip"]["rotation"])))
            true["tip.rotation"] = abs(angle - exact["tip_angle"]) / max(
                angle, np.linalg.norm(u) / length)
    else:
        true = _rel_true(out, exact, length=length)
    return {k: (true[k], est[k]) for k in true}


@pytest.mark.parametrize("name", list(CASES))
def test_the_estimate_is_honest_on_every_closed_form(name):
    rows = honesty(name)
    assert rows, name
    for key, (true, est) in rows.items():
        if true <= FLOOR:  # the discrete answer is exact: the estimate says so too
            assert est <= 10 * FLOOR, (name, key, true, est)
        else:
            assert 1 / HONEST <= true / est <= HONEST, (name, key, true, est, true / est)


def test_estimate_keys_and_the_switch():
    """OUT error_estimate mirrors the keys; rod.error_estimate: false skips the solve."""
    sc, _, _ = rollup(4, 2)
    out = run(sc)
    est = out["error_estimate"]
    assert est["method"] == "h/2" and est["meshes"][0]["elements"] == 8
    assert set(est["tip"]) == {"position", "rotation"} and "reactions" in est
    assert est["max"] == max(est["tip"]["position"], est["tip"]["rotation"], est["reactions"])
    assert est["factor"] == pytest.approx(16 / 15)  # 2^4 / (2^4 - 1), rate 2p
    off = copy.deepcopy(sc)
    off["rod"]["error_estimate"] = False
    out2 = run(off)
    assert "error_estimate" not in out2
    assert out2["tip"]["position"] == out["tip"]["position"]  # the reported mesh is the same


def test_accuracy_refines_until_the_estimate_is_below_tol():
    """rod.accuracy: the levels double or jump to the predicted elements; the result's true
    error ([RU]) is below tol too."""
    sc, exact, L = rollup(4, 2)
    sc["rod"]["accuracy"] = 1e-9
    out = run(sc)
    acc = out["accuracy"]
    assert acc["reached"] and acc["tol"] == 1e-9
    lv = acc["levels"]
    assert lv[0]["elements"] == 4 and lv[-1]["elements"] == out["elements"] > 8
    assert lv[-1]["estimate"] == out["error_estimate"]["max"] <= 1e-9
    assert all(b["dofs"] > a["dofs"] for a, b in zip(lv, lv[1:]))
    true = _rel_true(out, exact, length=L)["tip.position"]
    assert true <= 1e-9


def test_accuracy_needs_the_estimate():
    from rodfem.errors import SceneError
    sc, _, _ = rollup(4, 2)
    sc["rod"].update(accuracy=1e-6, error_estimate=False)
    with pytest.raises(SceneError, match="accuracy"):
        run(sc)


def test_the_position_scale_of_a_still_tip():
    """rodfem.accuracy.quantities: a tip that moves less than STILL_TIP of the run's largest
    displacement is measured against that largest displacement; one that moves is measured
    against its own displacement; a run that does not move at all against 1e-12 L."""
    from rodfem.accuracy import STILL_TIP

    def q(u_tip, u_max, length=2.0):
        out = {"tip": {"position": [length + u_tip, 0.0, 0.0], "displacement": [u_tip, 0, 0],
                       "rotation": np.eye(3).tolist()}}
        return quantities(out, length=length, u_max=u_max)["tip.position"].scale

    assert q(0.3, 0.5) == 0.3  # a moving tip: its own displacement
    assert q(0.5 * STILL_TIP, 1.0) == 1.0  # still: the largest displacement
    assert q(2 * STILL_TIP, 1.0) == 2 * STILL_TIP
    assert q(1e-20, 1e-20) == pytest.approx(2e-12)  # nothing moves: 1e-12 L


def _two_rod_cantilever():
    """A clamped cantilever under a uniform load, cut into two rods of 2 P1 elements joined
    rigidly: the scene and (L, EI, q)."""
    from structure_fixtures import straight_rod

    L, EI, GA, q = 2.0, 100.0, 5e3, 1e-6
    sec = {"EA": 1e4, "GA1": GA, "GA2": GA, "GJ": 80.0, "EI1": EI, "EI2": EI}
    two = {"rods": [straight_rod("a", (0, 0, 0), (L / 2, 0, 0), elements=2, degree=1),
                    straight_rod("b", (L / 2, 0, 0), (L, 0, 0), elements=2, degree=1)],
           "section": sec, "joints": [{"connect": [["a", "end"], ["b", "start"]]}],
           "supports": [{"at": {"rod": "a", "s": "start"}, "clamp": True}],
           "loads": [{"rods": ["a", "b"], "distributed": [0, q, 0]}],
           "analysis": {"kind": "static"}}
    return two, (L, EI, q)


def test_a_structure_is_estimated_rod_by_rod():
    """A structure (rods:) is estimated by h/2 on every rod at once: a clamped cantilever under
    a uniform load cut into two rods joined rigidly is the same discretisation as the one rod
    of 4 P1 elements, and its last rod's tip estimate equals the rod's; both are honest against
    the closed form of the tip rotation, q L^3 / (6 EI) (Timoshenko: shear does not turn the
    sections' end; [TB], tests/test_rod_closed_forms.py)."""
    two, (L, EI, q) = _two_rod_cantilever()
    one = {"rod": {"centerline": {"kind": "straight", "start": [0, 0, 0], "end": [L, 0, 0]},
                   "d1": [0, 0, 1], "elements": 4, "degree": 1},
           "section": two["section"], "supports": [{"at": "start", "clamp": True}],
           "loads": [{"distributed": [0, q, 0]}], "analysis": {"kind": "static"}}
    r1, r2 = run(one), run(two)
    e1, e2 = r1["error_estimate"], r2["error_estimate"]
    assert e2["method"] == "h/2" and set(e2["rods"]) == {"a", "b"}
    assert e2["meshes"][0]["elements"] == 8 and e2["reactions"] is not None
    assert e2["rods"]["b"]["rotation"] == pytest.approx(e1["tip"]["rotation"], rel=1e-9)
    tip = r2["rods"]["b"]["tip"]
    th = np.linalg.norm(log_so3(np.asarray(tip["rotation"])))
    scale = max(th, np.linalg.norm(tip["displacement"]) / L)  # rodfem.accuracy.quantities
    true = abs(th - q * L**3 / (6 * EI)) / scale
    assert true > FLOOR and 1 / HONEST <= true / e2["rods"]["b"]["rotation"] <= HONEST
    off = copy.deepcopy(two)
    off["rods"][1]["error_estimate"] = False
    assert "error_estimate" not in run(off)


def test_a_structure_refines_to_its_accuracy():
    """rods[*].accuracy: the two-rod cantilever of the test above refined, every rod by the same
    factor, to the smallest tol given on its rods (1e-6 of 1e-3 and 1e-6); the tip rotation's
    true error against q L^3 / (6 EI) ([TB], as above) is below tol and within the honesty
    window of its estimate. A rod that skips the estimate contradicts the loop: refused by
    name."""
    from rodfem.errors import SceneError

    two, (L, EI, q) = _two_rod_cantilever()
    two["rods"][0]["accuracy"], two["rods"][1]["accuracy"] = 1e-3, 1e-6
    out = run(two)
    acc, est = out["accuracy"], out["error_estimate"]
    assert acc["reached"] and acc["tol"] == 1e-6 and "every rod" in acc["strategy"]
    lv = acc["levels"]
    assert lv[0]["elements"] == 4 and lv[0]["degree"] == 1 and len(lv) >= 2
    assert all(b["elements"] >= 2 * a["elements"] and b["dofs"] > a["dofs"]
               for a, b in zip(lv, lv[1:]))
    assert lv[-1]["estimate"] == est["max"] <= 1e-6
    assert lv[-1]["elements"] == est["meshes"][0]["elements"] // 2  # the h/2 partner
    tip = out["rods"]["b"]["tip"]
    th = np.linalg.norm(log_so3(np.asarray(tip["rotation"])))
    scale = max(th, np.linalg.norm(tip["displacement"]) / L)  # rodfem.accuracy.quantities
    true = abs(th - q * L**3 / (6 * EI)) / scale
    assert true <= 1e-6
    assert true > FLOOR and 1 / HONEST <= true / est["rods"]["b"]["rotation"] <= HONEST
    bad = copy.deepcopy(two)
    del bad["rods"][1]["accuracy"]
    bad["rods"][1]["error_estimate"] = False
    with pytest.raises(SceneError, match=r"rods\[1\]\.error_estimate.*rods\[0\]\.accuracy"):
        run(bad)
