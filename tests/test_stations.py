"""Sections that vary along the rod (``section: {stations: [...]}``, rodfem.stations).

References:
- [SAME] equal stations are the uniform section: the same forms read the same numbers (a
  quadrature Function instead of a Constant), so statics, modes and a time step agree to
  round-off.
- [TAPER] linear interpolation of the 6x6 between two stations makes EA(s) and EI(s) linear in
  s. A bar under an end force F: u(L) = int_0^L F / EA(s) ds = F L ln(EA1/EA0) / (EA1 - EA0); a
  cantilever (Kirchhoff: no shear) under a tip force P: w(L) = int_0^L P (L - s)^2 / EI(s) ds
  (unit-load method; the integral by 40-point Gauss-Legendre, exact to round-off).
- [MASS] a bar hanging under gravity g with the mass per length mu(s) linear: the support
  carries g int mu ds = g L (mu0 + mu1)/2 (statics of the whole bar); spinning at Omega about an
  axis through its root, stiff in extension, the root carries Omega^2 int mu(s) s ds to the
  strain's order (the centrifugal force of every slice, source 003 Sec. VIII).
"""

from __future__ import annotations

import copy

import numpy as np
import pytest

from rodfem.errors import SceneError
from rodfem.scene import run_scene

UNIFORM = {"EA": 1e4, "GA1": 5e3, "GA2": 5e3, "GJ": 2.0, "EI1": 1.0, "EI2": 3.0,
           "mass_per_length": 1.0, "rotary_inertia": [1e-3, 3e-3, 4e-3]}


def _matrices(sec):
    K = np.diag([sec["GA1"], sec["GA2"], sec["EA"], sec["EI1"], sec["EI2"], sec["GJ"]])
    M = np.diag([sec["mass_per_length"]] * 3 + list(sec["rotary_inertia"]))
    return K.tolist(), M.tolist()


def rod(section, *, analysis=None, loads=(), model="cosserat", elements=8, L=1.0,
        end=None, **extra):
    sc = {"rod": {"centerline": {"kind": "straight", "start": [0, 0, 0],
                                 "end": end or [L, 0, 0]},
                  "d1": [0, 1, 0], "elements": elements, "degree": 2},
          "section": section, "model": model, "supports": [{"at": "start", "clamp": True}],
          "loads": list(loads), "analysis": analysis or {"kind": "static"}}
    sc.update(extra)
    return sc


def stations(*pairs):
    """{stations: [{s, stiffness, mass}]} from (s, section numbers) pairs."""
    out = []
    for s, sec in pairs:
        K, M = _matrices(sec)
        out.append({"s": s, "stiffness": K, "mass": M})
    return {"stations": out}


def test_equal_stations_are_the_uniform_section():
    """[SAME]: tip under a 3D load, modes, and a short dynamic run."""
    load = [{"at": "end", "force": [0.0, 0.3, 0.5], "moment": [0.1, 0.0, 0.0]}]
    var = stations((0.0, UNIFORM), (0.4, UNIFORM), (1.0, UNIFORM))
    a, b = run_scene(rod(UNIFORM, loads=load)), run_scene(rod(var, loads=load))
    np.testing.assert_allclose(b["tip"]["position"], a["tip"]["position"], rtol=1e-10)
    assert "3 stations" in b["section_source"]
    ma = run_scene(rod(UNIFORM, analysis={"kind": "modal", "modes": 4}))
    mb = run_scene(rod(var, analysis={"kind": "modal", "modes": 4}))
    np.testing.assert_allclose(mb["frequencies_hz"], ma["frequencies_hz"], rtol=1e-10)
    dyn = {"kind": "dynamic", "t_end": 0.1, "dt": 0.02}
    da, db = run_scene(rod(UNIFORM, loads=load, analysis=dyn)), run_scene(
        rod(var, loads=load, analysis=dyn))
    np.testing.assert_allclose(db["tip"]["position"], da["tip"]["position"], rtol=1e-9)


def test_a_tapered_bar_and_cantilever():
    """[TAPER]: EA and EI halve from root to tip (one spec of numbers per end)."""
    root = dict(UNIFORM)
    tip = {**UNIFORM, "EA": 0.5e4, "EI1": 0.5, "EI2": 1.5}
    var = stations((0.0, root), (1.0, tip))
    F = 10.0
    EA0, EA1 = root["EA"], tip["EA"]
    uL = F * np.log(EA1 / EA0) / (EA1 - EA0)  # [TAPER]
    errs = []
    for n in (8, 16):
        r = run_scene(rod(var, loads=[{"at": "end", "force": [F, 0, 0]}], elements=n))
        errs.append(abs(r["tip"]["displacement"][0] / uL - 1))
    # the mixed rod's force is exact (F); u(L) is the p = 2 Gauss rule of int F / EA(s): its
    # error h^4/4320 int d^4(F/EA)/ds^4 ds is 6e-7 of u(L) at h = 1/8 and falls as h^4
    assert errs[0] < 1e-6
    assert errs[0] / errs[1] > 12
    P = 1e-4  # small: the linear deflection
    r = run_scene(rod(var, loads=[{"at": "end", "force": [0, 0, P]}], model="kirchhoff",
                      elements=16))
    x, w = np.polynomial.legendre.leggauss(40)
    s = (x + 1) / 2
    EI = root["EI1"] + s * (tip["EI1"] - root["EI1"])
    wL = np.sum(w / 2 * P * (1 - s) ** 2 / EI)  # [TAPER]
    assert r["tip"]["displacement"][2] == pytest.approx(wL, rel=1e-6)


def test_a_varying_mass_under_gravity_and_in_a_rotating_frame():
    """[MASS]: mu from 2 at the root to 1 at the tip."""
    heavy, light = {**UNIFORM, "mass_per_length": 2.0}, {**UNIFORM, "mass_per_length": 1.0}
    var = stations((0.0, heavy), (1.0, light))
    g = 9.81
    r = run_scene(rod(var, loads=[{"gravity": [-g, 0, 0]}]))
    assert r["reactions"][0]["force"][0] == pytest.approx(g * 1.5, rel=1e-10)  # [MASS]
    Om = 2.0
    sec = copy.deepcopy(var)
    for st in sec["stations"]:
        st["stiffness"][2][2] = 1e9  # stiff in extension
    r = run_scene(rod(sec, frame={"angular_velocity": [0, 0, Om]}))
    # [MASS] int_0^1 (2 - s) s ds = 2/3
    assert -r["reactions"][0]["force"][0] == pytest.approx(Om**2 * 2.0 / 3.0, rel=1e-6)


def test_spec_stations_are_solved_once_each():
    """Three stations of two specs (the root's repeated): two section solves, and the same rod
    as the stations given by those specs' 6x6 matrices (crosssections.analyze_spec)."""
    from crosssections import analyze_spec

    def spec(w):
        return {"materials": {"m": {"E": 100.0, "nu": 0.3, "rho": 1.0}},
                "regions": [{"material": "m", "shape": "rectangle", "width": w,
                             "height": 0.1}],
                "mesh": {"size": 0.02, "order": 2}}
    load = [{"at": "end", "force": [1e-6, 2e-6, 1e-6], "moment": [0, 0, 1e-7]}]
    var = {"stations": [{"s": 0.0, "spec": spec(0.2)}, {"s": 0.5, "spec": spec(0.2)},
                        {"s": 1.0, "spec": spec(0.1)}]}
    r = run_scene(rod(var, loads=load))
    assert "3 stations (2 sections)" in r["section_source"]
    K = {w: np.asarray(analyze_spec(spec(w), analyses=["stiffness"]).stiffness_matrix).tolist()
         for w in (0.2, 0.1)}
    ref = {"stations": [{"s": 0.0, "stiffness": K[0.2]}, {"s": 0.5, "stiffness": K[0.2]},
                        {"s": 1.0, "stiffness": K[0.1]}]}
    q = run_scene(rod(ref, loads=load))
    np.testing.assert_allclose(r["tip"]["position"], q["tip"]["position"], rtol=1e-12)
    for w in (0.2, 0.1):  # the specs' own bending stiffness about d2: E h w^3 / 12
        assert K[w][4][4] == pytest.approx(100.0 * 0.1 * w**3 / 12, rel=1e-9)


def test_stations_refuse_what_they_cannot_do():
    K, _M = _matrices(UNIFORM)
    with pytest.raises(SceneError, match="cover the rod"):
        run_scene(rod({"stations": [{"s": 0.0, "stiffness": K}, {"s": 0.8, "stiffness": K}]}))
    with pytest.raises(SceneError, match="increase"):
        run_scene(rod({"stations": [{"s": 0.5, "stiffness": K}, {"s": 0.2, "stiffness": K}]}))
    with pytest.raises(SceneError, match="exactly one"):
        run_scene(rod({"stations": [{"s": 0.0, "stiffness": K, "file": "x.json"},
                                    {"s": 1.0, "stiffness": K}]}))
    with pytest.raises(SceneError, match="mass"):
        run_scene(rod({"stations": [{"s": 0.0, "stiffness": K}, {"s": 1.0, "stiffness": K}]},
                      analysis={"kind": "modal"}))


def test_one_law_serves_successive_meshes(monkeypatch):
    """An accuracy loop solves the same scene on finer meshes with one StationLaw: each state's
    K(s) and mass must live on that state's mesh. (Keyed by id(state), the field of a freed state
    came back for a new state at the same address: dolfinx's "IndexError: map::at" on a CI
    machine.) Every id made equal here is the worst case of address reuse, on any machine."""
    import gc

    import rodfem.stations as stations_mod
    from rodfem.build import build_triad
    from rodfem.geometry import build_rod_mesh
    from rodfem.state import RodState
    from rodfem.stations import StationLaw, StationTable, mass_ufl

    monkeypatch.setattr(stations_mod, "id", lambda obj: 1, raising=False)
    cache: dict = {}

    K0, _ = _matrices(UNIFORM)
    K1, _ = _matrices({**UNIFORM, "EA": 0.5e4})
    law = StationLaw(StationTable(s=[0.0, 1.0], values=[K0, K1]))
    triad = build_triad({"centerline": {"kind": "straight", "start": [0, 0, 0], "end": [1, 0, 0]},
                         "d1": [0, 1, 0]})
    for n in (2, 3, 4, 5, 6, 7):
        state = RodState(build_rod_mesh(triad, n, 2), qdeg=4)
        K = law.stiffness_ufl(state)
        assert K.function_space.mesh is state.mesh
        assert mass_ufl(state, law.table, cache).function_space.mesh is state.mesh
        # the linear table at the quadrature points: EA(s) = 1e4 (1 - s/2) [TAPER]
        EA = K.x.array.reshape(-1, 6, 6)[:, 2, 2]
        np.testing.assert_allclose(EA, 1e4 * (1 - 0.5 * np.asarray(state.s_q)), rtol=1e-12)
        del state, K
        gc.collect()
