"""Newton's line search (``solver.line_search``): every offered search reaches the right state.

Reference [RU]: the roll-up of a cantilever by an end moment M is a circle of radius EI/M (pure
bending, n = 0, exact for the Cosserat rod); the tip sits at (sin(kL)/k, 0, -(1 - cos(kL))/k) with
k = M/EI, and its director has turned by kL about the moment's axis.
"""

from __future__ import annotations

import numpy as np
import pytest

from rod_fixtures import cantilever, expm_skew, run
from rodfem.errors import SceneError
from rodfem.solver import LINE_SEARCHES


@pytest.mark.parametrize("line_search", sorted(LINE_SEARCHES))
def test_each_line_search_rolls_up_three_quarters_in_one_step(line_search):
    """A 3/4-turn roll-up (kL = 3 pi / 2) in one load step, so Newton starts far from the
    solution; every search must land on the exact circle [RU] (to the P3 discretisation error,
    2e-6 L as in test_rod_closed_forms), not just report convergence."""
    L, EI = 10.0, 2.0
    M = 1.5 * np.pi * EI / L
    sc = cantilever(L, elements=16, degree=3, steps=1,
                    section={"EA": 1e4, "GA1": 1e4, "GA2": 1e4, "GJ": 1.0, "EI1": EI, "EI2": EI},
                    loads=[{"at": "end", "moment": [0, M, 0]}])
    sc["solver"] = {"line_search": line_search, "max_it": 60}
    r = run(sc)
    assert r["converged"], r.get("message")
    k = M / EI
    exact = np.array([np.sin(k * L) / k, 0.0, -(1 - np.cos(k * L)) / k])
    assert np.linalg.norm(np.array(r["tip"]["position"]) - exact) < 2e-6 * L
    assert np.allclose(np.array(r["tip"]["rotation"]), expm_skew([0, k * L, 0]), atol=2e-6)


@pytest.mark.parametrize("bad,words", [("cp", "merit function"), ("newton", "basic, bt")])
def test_unknown_or_refused_line_search_is_a_scene_error(bad, words):
    sc = cantilever(1.0, loads=[{"at": "end", "force": [0, 0, 1e-3]}])
    sc["solver"] = {"line_search": bad}
    with pytest.raises(SceneError, match=words):
        run(sc)


def test_cp_line_search_stops_on_a_wrong_state():
    """Why ``cp`` is refused: under a dead end moment (no potential) it reports convergence on
    the 3/4-turn roll-up far from the exact circle [RU] (measured: 24.6 off on L = 10)."""
    from rodfem.solver import NewtonSolver, solve_static
    L, EI = 10.0, 2.0
    M = 1.5 * np.pi * EI / L
    sc = cantilever(L, elements=16, degree=3, steps=1,
                    section={"EA": 1e4, "GA1": 1e4, "GA2": 1e4, "GJ": 1.0, "EI1": EI, "EI2": EI},
                    loads=[{"at": "end", "moment": [0, M, 0]}])
    b = _built(sc)
    p = b.problem
    with NewtonSolver(p.residual, p.jacobian, b.model.w, p.bcs, lu="mumps", max_it=60,
                      options={"snes_linesearch_type": "cp"}) as s:
        res = solve_static(p, s, steps=1)
    k = M / EI
    exact = np.array([np.sin(k * L) / k, 0.0, -(1 - np.cos(k * L)) / k])
    tip = b.model.nodal_positions()[np.argmax(b.model.node_s)]
    assert res.converged and np.linalg.norm(tip - exact) > 0.1 * L


def test_solver_block_must_be_a_mapping():
    sc = cantilever(1.0, loads=[{"at": "end", "force": [0, 0, 1e-3]}])
    sc["solver"] = ["bt"]
    with pytest.raises(SceneError, match="solver must be a mapping"):
        run(sc)


def _built(scene):
    import copy

    from mpi4py import MPI

    from rodfem.scene import MODEL_BUILDERS
    sc = copy.deepcopy(scene)
    ctx = {"comm": MPI.COMM_WORLD, "base_dir": ".", "analysis": sc["analysis"], "solver": {},
           "progress": None}
    return MODEL_BUILDERS[sc.get("model", "cosserat")].build(sc, ctx)


@pytest.mark.parametrize("model", ["cosserat", "kirchhoff"])
def test_klu_and_mumps_give_the_same_state(model):
    """KLU (one rank) and MUMPS reach the same equilibrium, on the mixed Cosserat tangent and on
    the Kirchhoff model's (a zero diagonal block: the constraint's multiplier; both pivot).
    Reference: the 3/4-turn roll-up circle [RU]."""
    from rodfem.solver import NewtonSolver, solve_static
    L, EI = 10.0, 2.0
    M = 1.5 * np.pi * EI / L
    sc = cantilever(L, elements=16, degree=3, steps=3, model=model,
                    section={"EA": 1e4, "GA1": 1e4, "GA2": 1e4, "GJ": 1.0, "EI1": EI, "EI2": EI},
                    loads=[{"at": "end", "moment": [0, M, 0]}])
    tips = {}
    for lu in ("klu", "mumps", "switched"):
        b = _built(sc)
        p = b.problem
        with NewtonSolver(p.residual, p.jacobian, b.model.w, p.bcs,
                          lu="mumps" if lu == "mumps" else "klu") as s:
            if lu == "switched":
                s._use_mumps()  # the fall-back's KSP must solve like a MUMPS solver made so
            res = solve_static(p, s, steps=3)
            assert res.converged, res.message
            assert s.lu == ("klu" if lu == "klu" else "mumps")
        tips[lu] = b.model.nodal_positions()[np.argmax(b.model.node_s)]
    k = M / EI
    exact = np.array([np.sin(k * L) / k, 0.0, -(1 - np.cos(k * L)) / k])
    assert np.linalg.norm(tips["mumps"] - exact) < 2e-6 * L
    assert np.allclose(tips["klu"], tips["mumps"], rtol=0, atol=1e-10 * L)
    assert np.allclose(tips["switched"], tips["mumps"], rtol=0, atol=1e-12 * L)


def test_a_failed_klu_solve_is_repeated_with_mumps():
    """One Newton iteration cannot converge a large-deflection cantilever under a tip force
    (P L^2 / EI = 10): the KLU attempt fails, the solver switches to MUMPS and repeats it (which
    fails too), and the result says so."""
    from rodfem.solver import NewtonSolver
    L, EI = 10.0, 2.0
    sc = cantilever(L, elements=8, degree=2, steps=1,
                    section={"EA": 1e4, "GA1": 1e4, "GA2": 1e4, "GJ": 1.0, "EI1": EI, "EI2": EI},
                    loads=[{"at": "end", "force": [0, 0, 10 * EI / L**2]}])
    runs = {}
    for lu in ("klu", "mumps"):
        b = _built(sc)
        p = b.problem
        with NewtonSolver(p.residual, p.jacobian, b.model.w, p.bcs, lu=lu, max_it=1) as s:
            p.set_load(1.0)
            runs[lu] = s.solve()
            assert not runs[lu].converged and runs[lu].reason == "DIVERGED_MAX_IT"
            assert s.lu == "mumps"
    # the repeat starts where the KLU attempt started, not from its last iterate
    assert np.allclose(runs["klu"].residuals, runs["mumps"].residuals, rtol=1e-10)


def test_lu_must_be_known():
    from rodfem.solver import NewtonSolver
    b = _built(cantilever(1.0, loads=[{"at": "end", "force": [0, 0, 1e-3]}]))
    p = b.problem
    with pytest.raises(ValueError, match="lu must be mumps"):
        NewtonSolver(p.residual, p.jacobian, b.model.w, p.bcs, lu="petsc")
