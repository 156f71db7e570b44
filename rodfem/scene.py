"""Scenes: one problem in one YAML/JSON file, parsed, built and run.

The keys are a contract, declared once in :mod:`rodfem.schema.scene` (frozen dataclasses: the
parser, the JSON Schema of ``python -m rodfem schema`` and the reference tables come from that
declaration). The runner is table-driven:

* :data:`MODEL_BUILDERS` maps ``model:`` names to builders (``cosserat``, ``kirchhoff``:
  :class:`rodfem.structures.build.RodOrStructureBuilder`, which builds one rod with
  :class:`rodfem.build.RodBuilder` and a structure of rods (``rods``) itself; ``solid``: the
  3D solid of the same scene), each reading the
  same parsed :class:`~rodfem.schema.scene.Scene`;
* :data:`ANALYSES` maps ``analysis.kind`` to its schema and the function that runs it
  (``static``, ``buckling``, ``modal``: :mod:`rodfem.analyses`); :func:`register_analysis` adds
  a kind without touching the runner.

Parsing happens before any expensive work and raises :class:`rodfem.errors.SceneError` with a
message that names the key and the fix.
"""

from __future__ import annotations

import dataclasses
import logging
import pathlib
import time
from collections.abc import Callable

from mpi4py import MPI

from rodfem.build import BuiltRod, build_triad
from rodfem.errors import SceneError
from rodfem.schema import load_scene_data, parse_scene
from rodfem.schema.registry import ANALYSES, MODELS, register_analysis_kind, schema_from_keys
from rodfem.structures.build import RodOrStructureBuilder

__all__ = ["load_scene", "run_scene", "MODEL_BUILDERS", "ANALYSES", "register_analysis",
           "register_model_builder", "BuiltRod", "build_triad"]

#: model name -> builder (``build(scene, ctx) -> BuiltRod``) or full runner (``run``)
MODEL_BUILDERS = MODELS
log = logging.getLogger("rodfem")


def register_analysis(kind: str, keys, run: Callable, needs_mass: bool = False):
    """Make ``analysis: {kind: KIND, ...}`` available; ``run(built, analysis, ctx) -> dict``.

    ``keys``: the analysis's schema (a frozen dataclass with ``kind: Literal[KIND]``), or the
    set of its key names (each then takes any value; the analysis checks its own)."""
    schema = keys if isinstance(keys, type) else schema_from_keys(kind, keys)
    register_analysis_kind(kind, schema, run, needs_mass)


def register_model_builder(name: str, builder):
    """Make ``model: NAME`` available; ``builder.build(scene, ctx)`` returns the built problem,
    or (``builder.full_runner = True``) ``builder.run(scene, ctx)`` returns OUT."""
    MODELS[name] = builder


def load_scene(source) -> tuple[dict, pathlib.Path]:
    """Read a scene from a path (YAML or JSON) or take a dict; returns (data, base_dir)."""
    return load_scene_data(source)


for _name in ("cosserat", "kirchhoff"):  # one rod, or a structure of rods
    register_model_builder(_name, RodOrStructureBuilder(_name))


class SolidRunner:
    """``model: solid``: :func:`rodfem.solid.scene.run_scene` on the same parsed scene (its
    input errors become :class:`SceneError`, exit status 2)."""

    full_runner = True

    def run(self, scene, ctx: dict) -> dict:
        from rodfem.solid.scene import run_scene as run_solid
        try:
            return run_solid(scene, comm=ctx["comm"], base_dir=ctx["base_dir"],
                             output_dir=ctx.get("output_dir"), progress=ctx.get("progress"))
        except SceneError:
            raise
        except (ValueError, NotImplementedError) as exc:
            raise SceneError(str(exc)) from exc


register_model_builder("solid", SolidRunner())


def _check_output_files(scene, ctx) -> None:
    """Every file of the scene's ``output:`` can be written: checked before any work, so that
    a run does not end, after its solve, on a folder it cannot make."""
    from crosssections.clikit import OutputPathError, check_output_path
    from rodfem.output import output_base
    out = scene.output
    base = output_base(out, ctx)
    for k in ("png", "plot", "diagrams", "xdmf", "vtx"):
        name = getattr(out, k, None)
        if name:
            try:
                check_output_path(base / name, f"output.{k}")
            except OutputPathError as e:
                raise SceneError(str(e)) from None


class RodSolve:
    """One solve of a rod scene (:class:`rodfem.accuracy.RodRun`), as the error estimate and the
    accuracy loop call it: ``files=False`` runs without the output files and the progress bar.
    The section is solved once, by the first call, and reused by the others (it does not
    depend on the mesh)."""

    def __init__(self, builder, kind, ctx: dict):
        self.builder, self.kind, self.ctx = builder, kind, ctx
        self.section = None

    def __call__(self, scene, files: bool = True):
        import numpy as np

        from rodfem.accuracy import RodRun, rod_blocks
        from rodfem.post import gather_nodes
        from rodfem.schema.scene import OutputBlock
        t0 = time.perf_counter()
        ctx = dict(self.ctx)
        if not files:
            ctx["progress"] = None
            scene = dataclasses.replace(scene, output=OutputBlock())
        if self.section is not None:  # the law's constants belong to the first mesh
            ctx["section"] = dataclasses.replace(self.section, law=self.section.law.unbound())
        built = self.builder.build(scene, ctx)
        self.section = built.section
        out = self.kind.run(built, scene.analysis, ctx)
        nodes = gather_nodes(built.model)
        u_max = float(np.linalg.norm(nodes["x"] - nodes["X"], axis=1).max())
        rods = rod_blocks(scene)
        return RodRun(out, length=float(nodes["s"][-1] - nodes["s"][0]), u_max=u_max,
                      dofs=int(out.get("dofs", 0)),
                      elements=sum(r.elements for r in rods),
                      degree=min(r.degree for r in rods),  # the slowest rod's rate governs
                      seconds=time.perf_counter() - t0)


def run_scene(source, *, comm=None, progress=None, output_dir=None, model=None,
              force: bool = False) -> dict:
    """Parse, build and run a scene (a path or a mapping); returns the OUT dictionary.

    ``model`` overrides the scene's ``model`` (``rodfem run SCENE --model solid``);
    ``output_dir`` is the folder of the output files (default: the scene's folder); ``force``
    runs a scene whose size estimate is above what the machine can hold.
    """
    t_start = time.perf_counter()
    comm = MPI.COMM_WORLD if comm is None else comm
    data, base_dir = load_scene_data(source)
    scene = parse_scene(data)
    if model is not None:
        if model not in MODELS:
            raise SceneError(f"--model must be one of {sorted(MODELS)}, got {model!r}")
        if model == "solid" and scene.rods is not None:
            raise SceneError("--model solid takes one rod (rod:), not a structure of rods")
        scene = dataclasses.replace(scene, model=model)
    from rodfem import budget
    est = budget.check(scene, force=force, comm=comm)
    log.info("size estimate: %s", est.describe())
    builder = MODELS[scene.model]
    out_dir = pathlib.Path(output_dir) if output_dir is not None else pathlib.Path(base_dir)
    ctx = {"comm": comm, "base_dir": base_dir, "progress": progress, "output_dir": out_dir,
           "force": force}
    _check_output_files(scene, ctx)
    if getattr(builder, "full_runner", False):
        result = builder.run(scene, ctx)
    else:
        kind = ANALYSES[scene.analysis.kind]
        if kind.run is None:  # pragma: no cover - the built-in kinds register on import
            raise SceneError(f"analysis.kind {scene.analysis.kind!r} has no runner here")
        from rodfem.accuracy import run_rod
        result = run_rod(scene, RodSolve(builder, kind, ctx))
    result["model"] = scene.model
    result.setdefault("wall_time", time.perf_counter() - t_start)
    result["wall_time"] = time.perf_counter() - t_start
    return result


# analyses register their runners on import
from rodfem import analyses as _analyses  # noqa: E402,F401
from rodfem import dynamics as _dynamics  # noqa: E402,F401
from rodfem import rotating as _rotating  # noqa: E402,F401
