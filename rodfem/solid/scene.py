"""Run a rod scene (issue 3 keys) as a 3D solid: ``run_scene(scene) -> OUT``.

The solid is the scene's section (``section: {spec: {...}}`` or ``{file: SPEC}``, a calculator
spec) swept along ``rod.centerline`` (straight or arc) from the section frame ``(d1, d2)`` at the
start. ``supports`` clamp faces, end ``loads`` become tractions with the right resultant about the
centreline point, distributed loads and gravity body forces (:mod:`rodfem.solid.model`). The
``solid:`` block sets the 3D discretisation; the README (The 3D solid) has every key and default.
"""

from __future__ import annotations

import logging
import math
import pathlib
import time
from collections.abc import Mapping

from mpi4py import MPI

import numpy as np

from rodfem.solid.centerline import centerline_from_scene
from rodfem.solid.errors import SolidInputError, SolidUnsupportedError
from rodfem.solid.geometry import build_solid
from rodfem.solid.model import SolidModel
from rodfem.solid.solver import LinearSolver

__all__ = ["SOLID_DEFAULTS", "run_scene", "parse_solid_block", "section_from_scene"]

log = logging.getLogger(__name__)

#: Defaults of the ``solid:`` block (None: derived, see README: The 3D solid).
SOLID_DEFAULTS: dict[str, object] = {
    "size": None,            # in-plane mesh size: max(A / P, D / 20) (A/P: half of 2A/P)
    "axial_size": None,      # mesh layer thickness along the axis: max(2 size, D / 4)
    "order": 2,              # gmsh order = displacement degree (P2 tetrahedra)
    "law": "linear",         # linear | svk | neo_hookean
    "solver": "direct",      # direct (MUMPS) | iterative (CG/GMRES + AMG)
    "pc": "gamg",            # iterative only: gamg | hypre
    "ksp_rtol": 1e-10,       # iterative only
    "stations": None,        # int (equispaced) or list of arc lengths; default: the rod's nodes
    "clamp": "full",         # full (u = 0 on the face) | mean (weak clamp, linear law only)
    "quadrature_degree": None,  # default: the law's (linear 2(p-1), svk / neo_hookean 4(p-1))
    "newton_rtol": 1e-9,
    "max_newton_iterations": 30,
    "max_step_cuts": 8,
}

_TOP_KEYS = {"rod", "section", "model", "supports", "loads", "analysis", "output", "name",
             "description", "units", "solver", "solid"}
_ROD_SOLVER_KEYS = {"rtol": "newton_rtol", "max_it": "max_newton_iterations",
                    "max_cuts": "max_step_cuts"}


def _keys(d, allowed, where):
    if not isinstance(d, Mapping):
        raise SolidInputError(f"{where} must be a mapping")
    extra = sorted(set(d) - set(allowed))
    if extra:
        raise SolidInputError(f"unknown key(s) {extra} in {where}; allowed: {sorted(allowed)}")


def _vec3(x, where) -> np.ndarray:
    try:
        v = np.asarray(x, dtype=float).reshape(-1)
    except (TypeError, ValueError) as e:
        raise SolidInputError(f"{where} must be a list of 3 numbers, got {x!r}") from e
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise SolidInputError(f"{where} must be a list of 3 finite numbers, got {x!r}")
    return v


def parse_solid_block(scene: Mapping) -> dict:
    """The ``solid:`` block merged over :data:`SOLID_DEFAULTS` (and the rod's ``solver:``)."""
    block = scene.get("solid", {}) or {}
    _keys(block, SOLID_DEFAULTS, "solid")
    out = dict(SOLID_DEFAULTS)
    rod_solver = scene.get("solver", {}) or {}
    if isinstance(rod_solver, Mapping):
        for k, v in rod_solver.items():
            if k in _ROD_SOLVER_KEYS:
                out[_ROD_SOLVER_KEYS[k]] = v
    out.update(block)
    for k in ("size", "axial_size"):
        if out[k] is not None and not (isinstance(out[k], int | float) and out[k] > 0):
            raise SolidInputError(f"solid.{k} must be a positive length, got {out[k]!r}")
    if out["order"] not in (1, 2):
        raise SolidInputError(f"solid.order must be 1 or 2, got {out['order']!r}")
    if out["clamp"] not in ("full", "mean"):
        raise SolidInputError(f"solid.clamp must be full or mean, got {out['clamp']!r}")
    if out["clamp"] == "mean" and out["law"] != "linear":
        raise SolidInputError("solid.clamp: mean needs law: linear (use the full clamp with svk "
                              "or neo_hookean)")
    if out["law"] not in ("linear", "svk", "neo_hookean"):
        raise SolidInputError(f"solid.law must be linear, svk or neo_hookean, got {out['law']!r}")
    for k in ("max_newton_iterations", "max_step_cuts"):
        if not (isinstance(out[k], int) and out[k] >= 0):
            raise SolidInputError(f"solid.{k} must be a non-negative integer, got {out[k]!r}")
    LinearSolver(str(out["solver"]), str(out["pc"]), float(out["ksp_rtol"]))  # validates
    return out


def section_from_scene(section, base_dir: pathlib.Path | None):
    """The section's geometry builder and its region materials, from ``section: {spec | file}``.

    Returns:
        ``(builder, materials, spec)``: ``builder()`` adds the regions' surfaces to the current
        gmsh model and returns ``(surface, region)`` pairs; ``materials[i]`` is region i's
        material (section axes).
    """
    from crosssections.errors import CrossSectionError
    from crosssections.geometry import occ_surfaces
    from crosssections.materials import Isotropic, fibre_axes
    from crosssections.spec import parse_spec

    if not isinstance(section, Mapping) or not ({"spec", "file"} & set(section)):
        raise SolidInputError(
            "model solid needs the section's geometry: section: {spec: {...}} (a calculator spec "
            "inline) or section: {file: SPEC.yaml}; stiffness numbers alone cannot be swept"
        )
    _keys(section, {"spec", "file"}, "section (solid)")
    try:
        if "spec" in section:
            spec = parse_spec(section["spec"], base_dir=base_dir)
        else:
            path = pathlib.Path(section["file"])
            if not path.is_absolute() and base_dir is not None:
                path = pathlib.Path(base_dir) / path
            spec = parse_spec(path)
    except CrossSectionError as e:
        raise SolidInputError(f"section: {e}") from e
    if spec.mesh.file is not None or not spec.regions:
        raise SolidInputError("section: the solid sweeps the spec's regions; a spec that only "
                              "names a mesh file has no geometry to sweep")
    shapes = [r.shape for r in spec.regions]
    materials = []
    for r in spec.regions:
        m = spec.materials[r.material]
        if isinstance(m, Isotropic):
            materials.append({"E": float(m.E), "nu": float(m.nu), "rho": float(m.rho)})
        elif m.transversely_isotropic_about_axis:
            if r.fibre_angle != 0.0:
                raise SolidUnsupportedError(
                    f"section region {r.index}: a fibre angle on a material transversely "
                    "isotropic about the axis is ambiguous; give an orthotropic material")
            materials.append({"C": m.voigt_stiffness().tolist(), "rho": float(m.rho)})
        else:  # material axes (1 = fibre) -> section axes, crosssections.materials.fibre_axes
            C = m.section_stiffness(fibre_axes(r.fibre_angle))
            materials.append({"C": np.asarray(C).tolist(), "rho": float(m.rho)})
    return (lambda: occ_surfaces(shapes)), materials, spec


def _face_of(at, length, where) -> str:
    if at in ("start", "end"):
        return at
    if isinstance(at, int | float) and not isinstance(at, bool):
        if abs(float(at)) <= 1e-12 * length:
            return "start"
        if abs(float(at) - length) <= 1e-9 * length:
            return "end"
    raise SolidUnsupportedError(
        f"{where}.at = {at!r}: the 3D solid takes supports and point loads at the ends only "
        "(start or end)"
    )


def _stations(scene, settings, length) -> np.ndarray:
    st = settings["stations"]
    if st is None:
        rod = scene.get("rod", {})
        n = int(rod.get("elements", 8)) * int(rod.get("degree", 2))
        return np.linspace(0.0, length, n + 1)
    if isinstance(st, int) and not isinstance(st, bool):
        if st < 2:
            raise SolidInputError("solid.stations must be at least 2")
        return np.linspace(0.0, length, st)
    try:
        arr = np.asarray(st, dtype=float).reshape(-1)
    except (TypeError, ValueError) as e:
        raise SolidInputError("solid.stations: an integer or a list of arc lengths") from e
    if arr.min() < 0 or arr.max() > length * (1 + 1e-12):
        raise SolidInputError(f"solid.stations must lie in [0, {length:.6g}]")
    return arr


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


def _write_outputs(model, output, base_dir) -> dict:
    """VTX / XDMF files of the 3D displacement (``output: {vtx, xdmf, directory}``)."""
    import dolfinx.io

    files = {}
    base = pathlib.Path(output.get("directory", base_dir or "."))
    if not base.is_absolute() and base_dir is not None:
        base = pathlib.Path(base_dir) / base
    u = model.u
    if "vtx" in output:
        path = base / str(output["vtx"])
        path.parent.mkdir(parents=True, exist_ok=True)
        with dolfinx.io.VTXWriter(model.mesh.comm, str(path), [u], engine="BP4") as w:
            w.write(0.0)
        files["vtx"] = str(path)
    if "xdmf" in output:
        path = base / str(output["xdmf"])
        path.parent.mkdir(parents=True, exist_ok=True)
        with dolfinx.io.XDMFFile(model.mesh.comm, str(path), "w") as f:
            f.write_mesh(model.mesh)
            f.write_function(u, 0.0)
        files["xdmf"] = str(path)
    skipped = sorted(set(output) & {"png", "plot"})
    if skipped:
        log.warning("output %s: pictures are drawn by the rod models only", skipped)
    return files


def run_scene(scene: Mapping, *, comm: MPI.Comm = MPI.COMM_WORLD,
              base_dir: str | pathlib.Path | None = None) -> dict:
    """Solve a rod scene as a 3D solid and return the OUT dict with the rod's keys.

    Args:
        scene: a parsed scene (issue 3 keys plus ``solid:``).
        comm: the communicator (the mesh is built on rank 0 and distributed).
        base_dir: directory that relative ``section.file`` paths are relative to.

    Returns:
        OUT: ``converged``, ``steps`` (``load_factor``, ``newton_iterations``, ``tip``),
        ``tip`` (``position``, ``rotation`` ...), ``centerline``, ``reactions``, ``wall_time``,
        ``dofs``, ``solid`` (settings), and for modal analyses ``frequencies_hz`` and ``modes``.
        The same dict on every rank.
    """
    t_start = time.perf_counter()
    _keys(scene, _TOP_KEYS, "scene")
    settings = parse_solid_block(scene)
    rod = scene.get("rod")
    if rod is None:
        raise SolidInputError("scene needs rod: {centerline: ...}")
    centerline = centerline_from_scene(rod)
    length = centerline.length
    analysis = scene.get("analysis", {"kind": "static"}) or {"kind": "static"}
    kind = analysis.get("kind", "static")
    if kind == "static":
        _keys(analysis, {"kind", "steps", "load_factors", "max_cuts", "continuation", "grow"},
              "analysis (static)")
        if analysis.get("continuation", "load") != "load":
            raise SolidUnsupportedError("analysis.continuation: the 3D solid uses load stepping "
                                        "(continuation: load); arc-length is not implemented")
        if "max_cuts" in analysis:
            settings["max_step_cuts"] = analysis["max_cuts"]
        if "load_factors" in analysis:
            load_factors = [float(x) for x in analysis["load_factors"]]
        else:
            n = analysis.get("steps", 1)
            if not (isinstance(n, int) and n >= 1):
                raise SolidInputError(f"analysis.steps must be a positive integer, got {n!r}")
            load_factors = [(i + 1) / n for i in range(n)]
    elif kind == "modal":
        _keys(analysis, {"kind", "modes", "shift"}, "analysis (modal)")
        n_modes = analysis.get("modes", 6)
        if not (isinstance(n_modes, int) and n_modes >= 1):
            raise SolidInputError(f"analysis.modes must be a positive integer, got {n_modes!r}")
    else:
        raise SolidUnsupportedError(
            f"analysis.kind {kind!r}: the 3D solid runs static and modal analyses"
        )

    output = scene.get("output", {}) or {}
    _keys(output, {"xdmf", "vtx", "png", "plot", "directory"}, "output")

    # supports and loads (validated before any meshing)
    supports = scene.get("supports") or []
    if not isinstance(supports, list) or not supports:
        raise SolidInputError("the solid has no support: add supports: [{at: start, clamp: true}]")
    clamps = []
    for i, s in enumerate(supports):
        where = f"supports[{i}]"
        _keys(s, {"at", "clamp", "label"}, where + " (solid: clamped faces only)")
        if not s.get("clamp"):
            raise SolidUnsupportedError(f"{where}: the 3D solid supports clamped faces only "
                                        "(clamp: true)")
        clamps.append(_face_of(s.get("at"), length, where))
    law_nonlinear = settings["law"] != "linear"
    end_loads, line_loads, gravity = [], [], None
    for i, ld in enumerate(scene.get("loads") or []):
        where = f"loads[{i}]"
        if not isinstance(ld, Mapping):
            raise SolidInputError(f"{where} must be a mapping")
        if ld.get("follower") and law_nonlinear and ("distributed" in ld or "gravity" in ld):
            raise SolidUnsupportedError(
                f"{where}: distributed follower loads are not implemented for the nonlinear 3D "
                "solid (end loads may follow); use follower: false"
            )
        if "gravity" in ld:
            _keys(ld, {"gravity", "label"}, where)
            gravity = _vec3(ld["gravity"], f"{where}.gravity")
        elif "distributed" in ld or "distributed_moment" in ld:
            _keys(ld, {"distributed", "distributed_moment", "follower", "label"}, where)
            if np.any(_vec3(ld.get("distributed_moment", (0, 0, 0)), where) != 0):
                raise SolidUnsupportedError(f"{where}: distributed moments are not implemented "
                                            "for the 3D solid")
            line_loads.append(_vec3(ld.get("distributed", (0, 0, 0)), f"{where}.distributed"))
        else:
            _keys(ld, {"at", "force", "moment", "follower", "label"}, where)
            face = _face_of(ld.get("at"), length, where)
            if face in clamps:
                raise SolidInputError(f"{where}: a load on the clamped {face} face does nothing")
            end_loads.append((face, _vec3(ld.get("force", (0, 0, 0)), f"{where}.force"),
                              _vec3(ld.get("moment", (0, 0, 0)), f"{where}.moment"),
                              bool(ld.get("follower", False))))

    builder, materials, _spec = section_from_scene(scene.get("section"), base_dir and
                                                   pathlib.Path(base_dir))
    stations = _stations(scene, settings, length)
    t_mesh = time.perf_counter()
    solid = build_solid(builder, centerline, size=settings["size"],
                        axial_size=settings["axial_size"], order=settings["order"],
                        stations=stations, comm=comm)
    t_setup = time.perf_counter()
    model = SolidModel(solid, materials, law=settings["law"],
                       quadrature_degree=settings["quadrature_degree"])
    if settings["clamp"] == "mean" and len(clamps) > 1:
        raise SolidInputError("solid.clamp: mean needs a single support (a statically "
                              "determinate beam)")
    if settings["clamp"] == "mean" and kind == "modal":
        raise SolidInputError("solid.clamp: mean is for static analyses; modal analysis needs "
                              "the full clamp")
    for face in clamps:
        model.clamp(face, kind=str(settings["clamp"]))
    for face, f, m, follower in end_loads:
        model.add_end_load(face, force=f, moment=m, follower=follower)
    for q in line_loads:
        model.add_line_load(q)
    if gravity is not None:
        if any(not mm.rho > 0 for mm in model.materials.values()):
            raise SolidInputError("gravity needs a positive rho in every material of the spec")
        model.add_gravity(gravity)
    lin = LinearSolver(str(settings["solver"]), str(settings["pc"]), float(settings["ksp_rtol"]))
    out: dict = {
        "model": "solid",
        "analysis": kind,
        "dofs": model.dofs,
        "solid": {
            "size": solid.size, "axial_size": solid.axial_size, "order": solid.order,
            "degree": model.degree, "law": settings["law"], "solver": lin.kind,
            "pc": lin.pc if lin.kind == "iterative" else None,
            "quadrature_degree": model.quadrature_degree,
            "cells": int(solid.mesh.topology.index_map(3).size_global),
            "stations": len(solid.stations), "ranks": comm.size, "clamp": settings["clamp"],
            "loads": "follower end loads" if any(x[3] for x in end_loads) and law_nonlinear
            else "dead",
        },
    }
    model.forms()
    t_solve = time.perf_counter()
    stn = model.stations
    if kind == "modal":
        from rodfem.solid.modal import modal_analysis

        res = modal_analysis(model, n_modes, shift=float(analysis.get("shift", 0.0)))
        out.update({"converged": True, "frequencies_hz": res.frequencies_hz.tolist(),
                    "modes": res.modes, "stations": stn.s.tolist()})
    else:
        result = model.solve_static(
            load_factors, linear_solver=lin, max_cuts=settings["max_step_cuts"],
            max_it=settings["max_newton_iterations"], rtol=float(settings["newton_rtol"]))
        kin = result.steps[-1].kinematics if result.steps else stn.kinematics(model.u)
        out["converged"] = result.converged
        out["load_factor"] = result.load_factor
        out["steps"] = [{
            "load_factor": r.load_factor, "newton_iterations": r.newton_iterations,
            "linear_iterations": r.linear_iterations,
            "tip": _station_state(r.kinematics, stn, -1),
        } for r in result.steps]
        out["newton_iterations"] = int(sum(r.newton_iterations for r in result.steps))
        out["step_cuts"] = int(result.cuts_total)
        last = result.attempts[-1] if result.attempts else {}
        out["reason"] = (result.failure.reason if result.failure is not None and not
                         result.converged else last.get("reason", ""))
        out["message"] = "converged" if result.converged else ""
        out["tip"] = _station_state(kin, stn, -1)
        out["stations"] = stn.s.tolist()
        out["centerline_s"] = stn.s.tolist()
        out["centerline"] = kin.position.tolist()
        out["centerline_rotations"] = [_frame_out(R) for R in kin.rotation]
        force, moment = model.section_resultants()
        triads = np.einsum("kij,kjl->kil", kin.rotation, stn.frame)
        out["section_resultants"] = [{
            "s": float(s), "force": f.tolist(), "moment": m.tolist(),
            "force_section_axes": (T.T @ f).tolist(), "moment_section_axes": (T.T @ m).tolist(),
        } for s, f, m, T in zip(stn.s, force, moment, triads, strict=True)]
        out["reactions"] = [{**r, "s": 0.0 if r["at"] == "start" else float(length)}
                            for r in model.reactions()]
        if not result.converged:
            rep = result.failure
            out["failure"] = {
                "reason": rep.reason if rep else "unknown",
                "load_factor_reached": result.load_factor,
                "newton_iterations": rep.iterations if rep else 0,
                "residual_norms": list(rep.residual_norms) if rep else [],
                "message": (f"the 3D solve did not reach load factor {load_factors[-1]:g}: "
                            f"Newton failed ({rep.reason if rep else '?'}) after "
                            f"{result.cuts} step cuts; the output holds the last converged "
                            f"state, load factor {result.load_factor:g}"),
            }
            out["message"] = out["failure"]["message"]
            log.error(out["failure"]["message"])
    out["files"] = _write_outputs(model, output, base_dir) if output else {}
    t_end = time.perf_counter()
    model.destroy()
    out["timings"] = {"mesh": t_setup - t_mesh, "setup": t_solve - t_setup,
                      "solve": t_end - t_solve}
    out["wall_time"] = t_end - t_start
    if not all(math.isfinite(x) for x in out.get("tip", {}).get("position", [0.0])):
        raise SolidInputError("the 3D solve produced non-finite results")
    return out
