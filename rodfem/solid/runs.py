"""One mesh of a scene solved as a 3D solid: mesh, model, static or modal solve, OUT.

:func:`solve_mesh` is what :func:`rodfem.solid.scene.run_scene` calls for every mesh it needs
(the reported one and, for the error estimate and ``accuracy``, the others:
:mod:`rodfem.solid.accuracy`); the scene is checked once before (:func:`rodfem.solid.scene.setup`).
"""

from __future__ import annotations

import logging
import math
import pathlib
import time

from mpi4py import MPI

import numpy as np

from crosssections.lean import dataclass
from crosssections.schema.core import to_data
from rodfem.solid.errors import SolidInputError
from rodfem.solid.geometry import build_solid
from rodfem.solid.model import SolidModel
from rodfem.solid.solver import LinearSolver

__all__ = ["ITERATIVE_FROM", "MeshRun", "linear_solver_for", "solve_mesh", "write_deferred"]

log = logging.getLogger(__name__)

#: ``solid.solver: auto`` takes CG/GMRES + AMG from this many dofs, MUMPS below
#: (benchmarks/solid.py, the direct/iterative rows)
ITERATIVE_FROM = 100_000


def _frame_out(R):
    return np.asarray(R).tolist()


def _station_state(kin, stn, k) -> dict:
    """The rod's tip/node record (rodfem.analyses): s, position, displacement, rotation,
    directors; plus the carried centreline point."""
    R = kin.rotation[k]
    return {"s": float(stn.s[k]), "position": kin.position[k].tolist(),
            "displacement": kin.mean_displacement[k].tolist(), "rotation": _frame_out(R),
            "directors": _frame_out(R @ stn.frame[k]),
            "centerline_position": kin.centerline_position[k].tolist()}


def _write_outputs(model, scene, data: dict, out_dir) -> dict:
    """The ``output:`` files (:mod:`rodfem.solid.output`: displacement, Cauchy stress and von
    Mises in VTX / XDMF, the deformed solid's PNG, plot, diagrams); a relative
    ``output.directory`` is relative to ``out_dir``, the run's output folder."""
    from rodfem.solid.output import write_solid_outputs

    output = scene.output
    root = pathlib.Path(out_dir or ".")
    base = root if output.directory is None else pathlib.Path(output.directory)
    if not base.is_absolute():
        base = root / base
    if not any(getattr(output, k) for k in ("png", "plot", "diagrams", "xdmf", "vtx")):
        return {}
    return write_solid_outputs(model, scene, data, base)



@dataclass(frozen=True)
class MeshRun:
    """One mesh of a scene solved: OUT, the largest displacement of the solid (the position
    scale of a tip that does not move: :data:`rodfem.accuracy.STILL_TIP`), dofs, the mesh sizes
    used and the seconds it took."""

    out: dict
    u_max: float
    dofs: int
    size: float
    axial_size: float
    seconds: float
    model: object = None


def linear_solver_for(settings: dict, dofs: int) -> LinearSolver:
    """The linear solver of ``solid.solver`` (``auto``: by size, :data:`ITERATIVE_FROM`)."""
    kind = str(settings["solver"])
    if kind == "auto":
        kind = "direct" if dofs < ITERATIVE_FROM else "iterative"
    return LinearSolver(kind, str(settings["pc"]), float(settings["ksp_rtol"]))


def solve_mesh(su, *, comm: MPI.Comm = MPI.COMM_WORLD, scale: float = 1.0,
               size: float | None = None, axial_size: float | None = None,
               end_size: float | None = None, grading: float = 1.0,
               edge_grading: float = 1.0, files: bool | str = True,
               output_dir=None, progress=None) -> MeshRun:
    """Mesh the solid of a set-up scene (sizes: the arguments, else the ``solid:`` block's,
    times ``scale``, graded by ``grading``), solve it and return OUT (without
    ``error_estimate``) with the mesh's data. ``files``: write the output files (True), not
    (False), or ``"defer"``: keep the model in ``MeshRun.model`` for :func:`write_deferred`.
    ``progress(load_factor, step, newton_iterations)``: called after each load step."""
    t_start = time.perf_counter()
    settings, scene, kind = su.settings, su.scene, su.kind
    t_mesh = time.perf_counter()
    log.info("meshing the 3D solid (gmsh, %d stations)", len(su.stations))
    solid = build_solid(su.builder, su.centerline,
                        size=settings["size"] if size is None else size,
                        axial_size=settings["axial_size"] if axial_size is None else axial_size,
                        order=settings["order"], stations=su.stations, comm=comm, scale=scale,
                        end_size=end_size, grading=grading, edge_grading=edge_grading)
    t_setup = time.perf_counter()
    from crosssections.clikit import compiling
    compiling()
    model = SolidModel(solid, list(su.materials), law=settings["law"],
                       quadrature_degree=settings["quadrature_degree"])
    for face in su.clamps:
        model.clamp(face, kind=str(settings["clamp"]))
    law_nonlinear = settings["law"] != "linear"
    for face, f, m, follower in su.end_loads:
        model.add_end_load(face, force=f, moment=m, follower=follower)
    for q in su.line_loads:
        model.add_line_load(q)
    if su.gravity is not None:
        if any(not mm.rho > 0 for mm in model.materials.values()):
            raise SolidInputError("gravity needs a positive rho in every material of the spec")
        model.add_gravity(su.gravity)
    if scene.frame is not None:
        from rodfem.frame import frame_of_scene
        if any(not mm.rho > 0 for mm in model.materials.values()):
            raise SolidInputError("frame needs a positive rho in every material of the spec")
        spec = frame_of_scene(scene.frame)
        model.add_frame(spec.angular_velocity, spec.origin)
    lin = linear_solver_for(settings, model.dofs)
    from rodfem import results as R
    fields: dict = {
        "model": "solid",
        "analysis": kind,
        "units": to_data(scene.units),
        "dofs": model.dofs,
        "ranks": comm.size,
        "solid": {
            "size": solid.size, "axial_size": solid.axial_size, "order": solid.order,
            "degree": model.degree, "law": settings["law"], "solver": lin.kind,
            "pc": lin.pc if lin.kind == "iterative" else None,
            "quadrature_degree": model.quadrature_degree,
            "cells": int(solid.mesh.topology.index_map(3).size_global),
            "stations": len(solid.stations), "ranks": comm.size, "clamp": settings["clamp"],
            "loads": "follower end loads" if any(x[3] for x in su.end_loads) and law_nonlinear
            else "dead",
        },
    }
    log.info("3D solid: %d dofs; compiling its forms (the first run on a machine takes "
             "tens of seconds; later runs load them from the cache)", model.dofs)
    model.forms()
    t_solve = time.perf_counter()
    stn = model.stations
    stations_s = tuple(float(x) for x in stn.s)
    fields["stations"] = stations_s
    length = su.length
    load_factors = list(su.load_factors)
    if kind == "modal":
        from rodfem.solid.modal import modal_analysis

        res = modal_analysis(model, su.n_modes, shift=scene.analysis.shift)
        fields.update(converged=True, frequencies_hz=tuple(res.frequencies_hz.tolist()),
                      modes=tuple(
                          R.mode(md["stations"], md["centerline_displacement"],
                                 md["centerline_rotation"], frequency_hz=md["frequency_hz"],
                                 kind=md["kind"], mass_normalised=(
                                     md["centerline_displacement"], md["centerline_rotation"]))
                          for md in res.modes))
    else:
        count = [0]

        def step_done(rec):
            count[0] += 1
            log.info("3D step %d: load factor %.6g in %d Newton iterations (%d linear)",
                     count[0], rec.load_factor, rec.newton_iterations, rec.linear_iterations)
            if progress is not None:
                progress(rec.load_factor, count[0], rec.newton_iterations)

        result = model.solve_static(
            load_factors, linear_solver=lin, max_cuts=settings["max_step_cuts"],
            max_it=settings["max_newton_iterations"], rtol=float(settings["newton_rtol"]),
            callback=step_done)
        kin = result.steps[-1].kinematics if result.steps else stn.kinematics(model.u)
        last = result.attempts[-1] if result.attempts else {}
        force, moment = model.section_resultants()
        triads = np.einsum("kij,kjl->kil", kin.rotation, stn.frame)
        sec_res = tuple(R.SectionResultant(
            float(s_), tuple(f.tolist()), tuple(m.tolist()), tuple((T.T @ f).tolist()),
            tuple((T.T @ m).tolist())) for s_, f, m, T in zip(stn.s, force, moment, triads,
                                                              strict=True))
        fields.update(
            converged=result.converged, load_factor=result.load_factor,
            steps=tuple(R.step(r.load_factor, r.newton_iterations,
                               _station_state(r.kinematics, stn, -1), r.linear_iterations)
                        for r in result.steps),
            newton_iterations=int(sum(r.newton_iterations for r in result.steps)),
            step_cuts=int(result.cuts_total),
            reason=(result.failure.reason if result.failure is not None and not
                    result.converged else last.get("reason", "")),
            message="converged" if result.converged else "",
            tip=R.tip(_station_state(kin, stn, -1)),
            centerline_s=stations_s,
            centerline=tuple(tuple(p) for p in kin.position.tolist()),
            centerline_rotations=tuple(R._m(Q) for Q in kin.rotation),
            section_resultants=sec_res,
            resultants=R.resultants_of(sec_res, kin.centerline_position),
            reactions=tuple(R.reaction({**r, "s": 0.0 if r["at"] == "start" else float(length)})
                            for r in model.reactions()))
        if not result.converged:
            rep = result.failure
            msg = (f"the 3D solve did not reach load factor {load_factors[-1]:g}: Newton failed "
                   f"({rep.reason if rep else '?'}) after {result.cuts} step cuts; the output "
                   f"holds the last converged state, load factor {result.load_factor:g}")
            fields["failure"] = R.failure(rep.reason if rep else "unknown",
                                          rep.iterations if rep else 0,
                                          list(rep.residual_norms) if rep else [],
                                          result.load_factor, msg)
            fields["message"] = msg
            log.error(msg)
    fields["files"] = (_write_outputs(model, scene, R.serialize(R.Out(**fields)),
                                      output_dir if output_dir is not None else su.base_dir)
                       if files is True else {})
    u_max = 0.0
    if kind == "static":
        u_max = max(float(np.linalg.norm(kin.mean_displacement, axis=1).max()),
                    model.max_displacement())
    t_end = time.perf_counter()
    if files != "defer":
        model.destroy()
        model = None
    fields["timings"] = {"mesh": t_setup - t_mesh, "setup": t_solve - t_setup,
                         "solve": t_end - t_solve}
    fields["wall_time"] = t_end - t_start
    out = R.serialize(R.Out(**fields))
    if not all(math.isfinite(x) for x in out.get("tip", {}).get("position", [0.0])):
        raise SolidInputError("the 3D solve produced non-finite results")
    return MeshRun(out, u_max, int(fields["dofs"]), solid.size, solid.axial_size,
                   t_end - t_start, model)


def write_deferred(su, run: MeshRun, output_dir, *, write: bool = True) -> dict:
    """Write the output files of a run solved with ``files="defer"`` (unless ``write`` is
    False) and free its model (collective); returns the files written."""
    files = {}
    if run.model is not None:
        if write:
            files = _write_outputs(run.model, su.scene, run.out,
                                   output_dir if output_dir is not None else su.base_dir)
        run.model.destroy()
        object.__setattr__(run, "model", None)
    return files


