"""The calculator's command-line contract (as ``rodfem run`` keeps it, docs/guide/cli.md):
``--version``, ``-q``, ``-v`` progress, ``--json -``, exit codes 0 / 2 / 3 with one line,
output paths checked before the work, a stale OUT replaced by the error, several specs in
one process, ``--xdmf`` read back by meshio; and the Python side: ``print(res)``, attribute
access, ``res.plot()``.

Expected values: the exit codes and messages are the contract of docs/guide/cli.md; the
numbers compared are the calculator's own (the same spec by two routes must agree exactly).
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import os

import numpy as np
import pytest
import yaml

from conftest import section_spec
from crosssections.cli import main

RECT = section_spec({"material": "m", "shape": "rectangle", "width": 1.0, "height": 2.0},
                    size=0.25)


def run(*argv) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(list(argv))
        except SystemExit as e:  # argparse: --version, --help, usage errors
            code = int(e.code or 0)
    return code, out.getvalue(), err.getvalue()


def write(tmp_path, name, spec) -> str:
    p = tmp_path / name
    p.parent.mkdir(parents=True, exist_ok=True)
    p.write_text(yaml.safe_dump(spec, sort_keys=False))
    return str(p)


def test_version_and_examples_with_descriptions():
    code, out, _ = run("--version")
    assert code == 0 and out.startswith("crosssections ") and "dolfinx" in out
    code, out, _ = run("examples")
    lines = out.strip().splitlines()
    assert code == 0 and [ln.split()[0] for ln in lines] == ["example:composite",
                                                             "example:cus_box", "example:blade"]
    assert all(len(ln.split(None, 1)[1]) > 20 for ln in lines)  # a one-line description


def test_quiet_json_to_stdout_and_progress(tmp_path):
    spec = write(tmp_path, "rect.yaml", RECT)
    code, out, err = run("analyze", spec, "-q")
    assert (code, out, err) == (0, "", "")
    code, out, err = run("analyze", spec, "--json", "-")
    assert code == 0
    d = json.loads(out)  # stdout holds the JSON alone
    assert d["name"] == "rect" and "area A" in err and "wall time" in err
    code, out, err = run("analyze", spec, "-v")
    assert code == 0
    for line in ("crosssections: meshing", "crosssections: mesh: ", "crosssections: torsion: ",
                 "crosssections: design: "):
        assert line in err, err


def test_bad_input_exits_2_with_one_line_and_replaces_a_stale_out(tmp_path):
    out = tmp_path / "o.json"
    out.write_text(json.dumps({"name": "old", "area": 1.0}))
    bad = dict(RECT, regions=[{"material": "m", "polygon": [[0, 0], [1, 1], [1, 0], [0, 1]]}])
    code, stdout, err = run("analyze", write(tmp_path, "bad.yaml", bad), "--json", str(out))
    assert code == 2 and stdout == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("crosssections: error: regions[0]: polygon "
                                                   "is self-intersecting")
    d = json.loads(out.read_text())
    assert d["error"]["kind"] == "input" and "area" not in d
    # output paths are checked before any work
    (tmp_path / "afile").write_text("x")
    for args, words in ((["--json", str(tmp_path / "afile" / "o.json")], "--json"),
                        (["--plot", str(tmp_path / "afile")], "--plot"),
                        (["--xdmf", str(tmp_path / "f.vtu")], ".xdmf"),
                        (["--stress", "N=nan"], "--stress: N = nan must be a finite number"),
                        (["--stress", "Q=1"], "unknown resultant 'Q'")):
        code, _, err = run("analyze", write(tmp_path, "rect.yaml", RECT), *args)
        assert code == 2 and len(err.strip().splitlines()) == 1 and words in err, err


def test_internal_error_exits_3_asking_for_a_report(tmp_path, monkeypatch):
    from crosssections import api

    def broken(self, analyses=None, **kw):
        raise ZeroDivisionError("a bug")

    monkeypatch.setattr(api.Section, "results", broken)
    spec, out = write(tmp_path, "rect.yaml", RECT), tmp_path / "o.json"
    code, _, err = run("analyze", spec, "--json", str(out))
    lines = err.strip().splitlines()
    assert code == 3 and len(lines) == 1 and "internal error" in lines[0]
    assert "please report it" in lines[0] and "Traceback" not in err
    assert json.loads(out.read_text())["error"]["kind"] == "internal"
    code, _, err = run("analyze", spec, "-v")
    assert code == 3 and "Traceback" in err and "ZeroDivisionError: a bug" in err


def test_several_specs_in_one_process(tmp_path):
    a = write(tmp_path, "a/sec.yaml", RECT)
    b = write(tmp_path, "b/sec.yaml", dict(RECT, regions=[{"material": "m", "shape": "circle",
                                                           "radius": 0.5}]))
    bad = write(tmp_path, "bad.yaml", dict(RECT, materials={"m": {"E": -1.0, "nu": 0.3}}))
    code, out, err = run("analyze", a, b, bad, "--json-dir", str(tmp_path / "out"),
                         "--plot", str(tmp_path / "png"))
    assert code == 2  # the worst of the three; every spec ran
    assert len(err.strip().splitlines()) == 1 and "bad.yaml: materials.m.E" in err
    da = json.loads((tmp_path / "out" / "sec.json").read_text())
    db = json.loads((tmp_path / "out" / "sec-2.json").read_text())  # the same stem twice
    assert da["area"] == pytest.approx(2.0, rel=1e-12)
    # P2 on the arc: N parabolic edges through points of the circle enclose
    # N r^2 (sin(t)/2 + 4/3 sin(t/2) (1 - cos(t/2))), t = 2 pi / N (triangle + parabolic
    # segment, 2/3 chord x sagitta), a little less than pi r^2; gmsh's edges are at most
    # mesh.size = 0.25 long, so N >= ceil(pi / 0.25) = 13
    t = 2 * math.pi / 13
    a13 = 13 * 0.25 * (math.sin(t) / 2 + 4 / 3 * math.sin(t / 2) * (1 - math.cos(t / 2)))
    assert a13 * (1 - 1e-12) <= db["area"] <= math.pi / 4
    assert json.loads((tmp_path / "out" / "bad.json").read_text())["error"]["kind"] == "input"
    assert (tmp_path / "png" / "sec" / "mesh.png").exists()
    assert (tmp_path / "png" / "sec-2" / "warping.png").exists()
    assert out.count("== ") == 2  # a heading per table
    code, _, err = run("analyze", a, b, "--json", str(tmp_path / "x.json"))
    assert code == 2 and "--json-dir" in err


def test_units_label_every_quantity(tmp_path):
    spec = dict(RECT, units={"length": "mm", "force": "N"})
    code, out, _ = run("analyze", write(tmp_path, "u.yaml", spec), "--stress", "N=1")
    assert code == 0
    rows = {ln.split("  ")[0]: ln for ln in out.splitlines()}
    assert rows["area A"].endswith("mm²")
    assert rows["EI1 = int E (x2-e2)^2, about s1"].endswith("N·mm²")
    assert rows["section modulus Z, s1 (+x2, -x2)"].endswith("mm³")
    assert "N/mm²" in out and out.splitlines()[0] == "u: units length mm, force N"
    code, out, _ = run("analyze", write(tmp_path, "c.yaml", RECT))
    assert out.count("consistent units") == 1 and "mm²" not in out and "N·" not in out
    code, _, err = run("analyze", write(tmp_path, "w.yaml", dict(RECT, units={"lenght": "m"})))
    assert code == 2 and "units" in err and "lenght" in err


def test_xdmf_fields_read_back_with_meshio(tmp_path):
    import meshio  # installed by scripts/install (python3-meshio)
    f = tmp_path / "fields.xdmf"
    spec = write(tmp_path, "r.yaml", RECT)
    code, _, err = run("analyze", spec, "--xdmf", str(f), "--stress", "N=1,T=2",
                       "--json", str(tmp_path / "r.json"))
    assert code == 0, err
    m = meshio.read(f)
    assert m.cells[0].type == "triangle6"
    assert set(m.point_data) == {"warping", "sigma33", "tau", "von_mises"}
    # sigma33 of N = 1 on one material is 1 / A = 0.5 everywhere
    assert np.allclose(m.point_data["sigma33"], 0.5, rtol=1e-10)
    assert m.cell_data["material"][0].shape == (len(m.cells[0].data),)
    d = json.loads((tmp_path / "r.json").read_text())
    # the point data are nodal values of the DG2 stress field: at a node, the value of one of
    # the cells around it; the JSON's tau_max is the DG field's largest nodal value. Checked
    # node by node against the same section solved here (nodes matched by coordinates), so
    # the test holds on any mesh gmsh makes
    from crosssections import api
    with api.Section(RECT) as sec:
        tau = sec.stress_fields({"N": 1.0, "T": 2.0})["tau"]
        W, V = tau.function_space, sec.discretisation.V
        xv = V.tabulate_dof_coordinates()[:, :2]
        lo, hi = np.full(len(xv), np.inf), np.full(len(xv), -np.inf)
        for c in range(V.mesh.topology.index_map(2).size_local):
            nodes, vals = V.dofmap.cell_dofs(c), tau.x.array[W.dofmap.cell_dofs(c)]
            lo[nodes], hi[nodes] = np.minimum(lo[nodes], vals), np.maximum(hi[nodes], vals)
    assert float(tau.x.array.max()) == pytest.approx(d["stresses"]["tau_max"], rel=1e-12)
    key = {tuple(np.round(x, 9)): i for i, x in enumerate(xv)}
    idx = np.array([key[tuple(np.round(x, 9))] for x in m.points[:, :2]])
    t = m.point_data["tau"]
    scale = float(hi.max())
    assert np.all(t >= lo[idx] - 1e-12 * scale) and np.all(t <= hi[idx] + 1e-12 * scale)


def test_results_print_read_and_plot():
    import matplotlib

    matplotlib.use("Agg")
    from crosssections import analyze_spec
    from crosssections.table import format_table

    spec = section_spec({"material": "m", "shape": "angle", "width": 1.0, "height": 0.7,
                         "thickness": 0.1}, size=0.2)
    spec["name"] = "angle"
    r = analyze_spec(spec)
    assert str(r) == format_table(r.to_dict())
    assert r.GJ == r.torsion.GJ and r.EI1 == r.to_dict()["EI1"]
    assert np.asarray(r.stiffness_matrix).shape == (6, 6)
    assert "plastic_moduli" in r.keys()  # noqa: SIM118 - keys() is tested (no __contains__)
    with pytest.raises(AttributeError, match="not a key"):
        r.no_such_key  # noqa: B018
    ax = r.plot()
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    for want in ("m", "centroid", "elastic centroid", "shear centre"):
        assert want in labels
    assert any(t.startswith("principal axes") for t in labels)
    assert ax.get_title() == "angle" and ax.get_xlabel() == "s1 (spec units)"
    # the cells are large on this picture (10 cells): their edges are drawn; on a fine mesh not
    edges = len(ax.collections)
    fine = analyze_spec(dict(spec, mesh={"size": 0.01, "order": 2}), analyses=["shear"])
    assert edges == len(fine.plot().collections) + 1


@pytest.mark.mpi
def test_under_mpi_one_line_once_and_the_section_picture(tmp_path):
    from conftest import run_module

    bad = write(tmp_path, "bad.yaml", dict(RECT, materials={"m": {"E": 1e308, "nu": 0.3}}))
    p = run_module("crosssections", "analyze", bad, nprocs=2)
    ours = [ln for ln in p.stderr.splitlines() if ln.startswith("crosssections:")]
    assert p.returncode == 2 and len(ours) == 1, p.stderr  # (mpirun adds its own note)
    good = write(tmp_path, "good.yaml", RECT)
    p = run_module("crosssections", "analyze", good, "--plot", str(tmp_path / "png"), "-q",
                   nprocs=2)
    assert p.returncode == 0 and p.stdout == "", p.stderr
    assert (tmp_path / "png" / "mesh.png").stat().st_size > 10_000  # drawn from gathered cells
    assert not (tmp_path / "png" / "warping.png").exists()  # fields: serial runs only


@pytest.mark.mpi
def test_several_specs_under_mpi_are_spread_over_the_ranks(tmp_path):
    """mpirun -n 2 with three specs: spec k on rank k mod 2, each on its own (mesh.ranks 1),
    rank 0 reporting in the given order; the same OUT as one process; the bad spec (on rank 1)
    gives its one line and its error OUT. --all-ranks-each solves every spec on both ranks."""
    from conftest import run_module

    a = write(tmp_path, "a.yaml", RECT)
    bad = write(tmp_path, "bad.yaml", dict(RECT, materials={"m": {"E": -1.0, "nu": 0.3}}))
    b = write(tmp_path, "b.yaml", dict(RECT, regions=[{"material": "m", "shape": "circle",
                                                       "radius": 0.5}]))
    p = run_module("crosssections", "analyze", a, bad, b, "--json-dir", str(tmp_path / "o2"),
                   nprocs=2)
    ours = [ln for ln in p.stderr.splitlines() if ln.startswith("crosssections:")]
    assert p.returncode == 2 and len(ours) == 1 and "bad.yaml: materials.m.E" in ours[0], \
        p.stderr
    assert p.stdout.index(f"== {a}") < p.stdout.index(f"== {b}")
    err = json.loads((tmp_path / "o2" / "bad.json").read_text())["error"]
    assert err["kind"] == "input"
    code, _, _ = run("analyze", a, b, "--json-dir", str(tmp_path / "o1"), "-q")
    assert code == 0
    for n in ("a", "b"):
        one = json.loads((tmp_path / "o1" / f"{n}.json").read_text())
        two = json.loads((tmp_path / "o2" / f"{n}.json").read_text())
        assert two["mesh"]["ranks"] == 1 and two["mesh"]["cells"] == one["mesh"]["cells"]
        for k in ("area", "EA", "GJ", "EI1", "EI2"):  # one process's solve, on either rank
            assert two[k] == pytest.approx(one[k], rel=1e-12), k
        assert np.allclose(two["stiffness_matrix"], one["stiffness_matrix"], rtol=1e-12,
                           atol=1e-12 * np.abs(one["stiffness_matrix"]).max())
    p = run_module("crosssections", "analyze", a, b, "--json-dir", str(tmp_path / "o3"),
                   "--all-ranks-each", "-q", nprocs=2)
    assert p.returncode == 0, p.stderr
    assert json.loads((tmp_path / "o3" / "b.json").read_text())["mesh"]["ranks"] == 2


def test_the_form_cache_is_cold_below_five_compiled_forms(tmp_path, monkeypatch):
    """form_cache_is_cold reads $XDG_CACHE_HOME/fenics: missing or under five compiled forms
    (.so) is cold; from the fifth it is warm (and it stops looking there)."""
    from crosssections import clikit
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert clikit.form_cache_is_cold()  # no fenics folder
    cache = tmp_path / "fenics"
    cache.mkdir()
    for i in range(4):
        (cache / f"libffcx_{i}.so").write_bytes(b"")
        (cache / f"libffcx_{i}.c").write_bytes(b"")
    assert clikit.form_cache_is_cold()
    (cache / "libffcx_4.so").write_bytes(b"")
    assert not clikit.form_cache_is_cold()


def test_first_run_notice_comes_only_when_forms_are_compiled(tmp_path, monkeypatch):
    """On a machine with a cold form cache the calculator says, once, that it compiles the
    forms; a spec refused before any compilation still gets its one line, nothing else
    (the contract of bad input; a fresh Debian machine found the notice in front of it)."""
    from crosssections import clikit
    monkeypatch.setattr(clikit, "form_cache_is_cold", lambda: True)
    monkeypatch.delenv("RODFEM_FIRST_RUN_NOTICE")
    bad = write(tmp_path, "bad.yaml", dict(RECT, materials={"m": {"E": -1.0, "nu": 0.3}}))
    code, _, err = run("analyze", bad)
    assert code == 2 and len(err.strip().splitlines()) == 1 and "materials.m.E" in err
    code, _, err = run("analyze", write(tmp_path, "r.yaml", RECT))
    assert code == 0 and err.count("first run on this machine") == 1
    code, _, err = run("analyze", write(tmp_path, "r.yaml", RECT), "-q")
    assert code == 0 and err == ""


@pytest.mark.mpi
def test_error_lines_stay_whole_beside_stdout_under_mpirun(tmp_path):
    """clikit.to_stderr under mpirun -n 2: 100 blocks of 50 table lines on stdout (print, which
    writes a line in pieces), each followed by one error line. Open MPI 5's PMIx prepends a
    stream's unread line end to the next output on either stream (openpmix/openpmix#3858);
    with a plain print(..., file=sys.stderr) only 41-68 of the 100 error lines came out whole
    here (3 runs), and CI lost the one line of
    test_several_specs_under_mpi_are_spread_over_the_ranks that way; with to_stderr 300 of 300.
    Every line whole, on its own stream, in order, is the contract."""
    import subprocess

    from conftest import MPI_ENV, PYTHON, ROOT

    script = tmp_path / "lines.py"
    script.write_text(
        "from mpi4py import MPI\n"
        "from crosssections import clikit\n"
        "if MPI.COMM_WORLD.rank == 0:\n"
        "    for k in range(100):\n"
        "        for i in range(50):\n"
        "            print('table line', k, i)\n"
        "        clikit.print_error('crosssections', f'number {k}')\n")
    env = dict(os.environ, **MPI_ENV, PYTHONPATH=str(ROOT))
    p = subprocess.run(["mpirun", "-n", "2", "--mca", "btl", "self,sm", PYTHON, str(script)],
                       capture_output=True, text=True, env=env, timeout=300)
    assert p.returncode == 0, p.stderr
    assert p.stderr.splitlines() == [f"crosssections: error: number {k}" for k in range(100)]
    assert p.stdout.splitlines() == [f"table line {k} {i}" for k in range(100) for i in range(50)]
