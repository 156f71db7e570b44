"""Run a rod scene (issue 3 keys) as a 3D solid: ``run_scene(scene) -> OUT``.

The solid is the scene's section (``section: {spec: {...}}`` or ``{file: SPEC}``, a calculator
spec) swept along ``rod.centerline`` (straight or arc) from the section frame ``(d1, d2)`` at the
start. ``supports`` clamp faces, end ``loads`` become tractions with the right resultant about the
centreline point, distributed loads and gravity body forces (:mod:`rodfem.solid.model`). The
``solid:`` block sets the 3D discretisation; the README (The 3D solid) has every key and default.
"""

from __future__ import annotations

import logging
import pathlib
import time
from collections.abc import Mapping

from mpi4py import MPI

import numpy as np

from crosssections.lean import dataclass
from crosssections.schema.core import given, to_data
from rodfem.schema import scene as sch
from rodfem.solid.centerline import centerline_from_scene
from rodfem.solid.errors import SolidInputError, SolidUnsupportedError
from rodfem.solid.runs import linear_solver_for

__all__ = ["SOLID_DEFAULTS", "run_scene", "parse_solid_block", "section_from_scene",
           "solid_clamp", "setup", "SolidSetup"]

log = logging.getLogger(__name__)

#: Defaults of the ``solid:`` block (None: derived, see README: The 3D solid).
SOLID_DEFAULTS: dict[str, object] = {
    "size": None,            # in-plane mesh size: max(A / P, D / 20) (A/P: half of 2A/P)
    "axial_size": None,      # mesh layer thickness along the axis: max(2 size, D / 4)
    "order": 2,              # gmsh order = displacement degree (P2 tetrahedra)
    "law": "linear",         # linear | svk | neo_hookean
    "solver": "auto",        # direct (MUMPS) | iterative (CG/GMRES + AMG) | auto (by size)
    "pc": "gamg",            # iterative only: gamg | hypre
    "ksp_rtol": 1e-10,       # iterative only
    "stations": None,        # int (equispaced) or list of arc lengths; default: the rod's nodes
    "clamp": "full",         # full (u = 0 on the face) | mean (weak clamp, linear law only)
    "quadrature_degree": None,  # default: the law's (linear 2(p-1), svk / neo_hookean 4(p-1))
    "newton_rtol": 1e-9,
    "max_newton_iterations": 30,
    "max_step_cuts": 8,
    "grading": None,         # end layers g x thinner than size, graded (None: 4 or 1)
    "edge_grading": None,    # in-plane size / b at the section's boundary (None: 2 or 1)
}


class _SolidSchemaError(SolidInputError):
    """A scene that does not match the schema, raised as the solid's input error."""

    def __init__(self, path: str, problem: str, fix: str = ""):
        from crosssections.schema.core import SchemaError
        super().__init__(str(SchemaError(path, problem, fix)))


def parse(scene) -> sch.Scene:
    """The parsed scene (a mapping is checked against :mod:`rodfem.schema.scene`)."""
    if isinstance(scene, sch.Scene):
        return scene
    from crosssections.schema.core import parse as parse_schema
    if not isinstance(scene, Mapping):
        raise SolidInputError("a scene must be a mapping of rod, section, supports, ...")
    return parse_schema(sch.Scene, dict(scene), error=_SolidSchemaError)


def solid_clamp(scene: sch.Scene) -> str:
    """What the scene's clamps are for the 3D solid (whose clamps are all alike,
    ``solid.clamp``): ``supports[*].warping`` ``fixed`` or ``auto`` is the physical clamp
    (``full``: u = 0 on the face, no warping), ``free`` the weak clamp (``mean``: the face warps
    freely). Without a warping key on any clamp, ``solid.clamp`` decides."""
    kinds = {("mean" if sp.warping == "free" else "full") for sp in scene.supports
             if sp.clamp and sp.warping != "auto"}
    asked = scene.solid.clamp
    if not kinds:
        return asked
    if "mean" in kinds:
        if len(kinds) > 1:
            raise SolidInputError("model: solid clamps every face alike (solid.clamp: full | "
                                  "mean): warping: free needs every clamp free and solid.clamp: "
                                  "mean")
        return "mean"
    if asked == "mean":
        raise SolidInputError("model: solid clamps every face alike (solid.clamp: full | mean): "
                         "warping: fixed contradicts solid.clamp: mean")
    return "full"


def parse_solid_block(scene) -> dict:
    """The settings of the 3D solve: the ``solid:`` block over :data:`SOLID_DEFAULTS`, with the
    rod's ``solver:`` keys (rtol, max_it, max_cuts) where the block does not set them."""
    scene = parse(scene)
    block, solver = scene.solid, scene.solver
    out = dict(SOLID_DEFAULTS)
    for k in SOLID_DEFAULTS:
        v = getattr(block, k)
        if v is not None:
            out[k] = v
    for rod_key, solid_key in (("rtol", "newton_rtol"), ("max_it", "max_newton_iterations"),
                               ("max_cuts", "max_step_cuts")):
        if getattr(block, solid_key) is None and rod_key in given(solver):
            out[solid_key] = getattr(solver, rod_key)
    linear_solver_for(out, 0)  # validates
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

    if isinstance(section, sch.SectionSpec):
        section = {"spec": section.spec}
    elif isinstance(section, sch.SectionFile):
        section = {"file": section.file}
    if not isinstance(section, Mapping) or not ({"spec", "file"} & set(section)):
        raise SolidInputError(
            "model solid needs the section's geometry: section: {spec: {...}} (a calculator spec "
            "inline) or section: {file: SPEC.yaml}; stiffness numbers alone cannot be swept"
        )
    if set(section) - {"spec", "file"}:
        raise SolidInputError(f"unknown key(s) {sorted(set(section) - {'spec', 'file'})} in "
                              "section (solid); allowed: ['file', 'spec']")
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


def _face_of(at, length, where, centerline=None) -> str:
    if at in ("start", "end"):
        return at
    if isinstance(at, int | float) and not isinstance(at, bool):
        if abs(float(at)) <= 1e-12 * length:
            return "start"
        if abs(float(at) - length) <= 1e-9 * length:
            return "end"
    elif centerline is not None:  # a point [x, y, z]: one of the ends?
        p = np.asarray(at, dtype=float)
        for face, s in (("start", 0.0), ("end", length)):
            if np.linalg.norm(centerline.point(s) - p) <= 1e-9 * max(length, 1.0):
                return face
    raise SolidUnsupportedError(
        f"{where}.at = {at!r}: the 3D solid takes supports and point loads at the ends only "
        "(start or end)"
    )


def _stations(scene, settings, length) -> np.ndarray:
    st = settings["stations"]
    if st is None:
        n = scene.rod.elements * scene.rod.degree
        return np.linspace(0.0, length, n + 1)
    if isinstance(st, int):
        return np.linspace(0.0, length, st)
    arr = np.asarray(st, dtype=float).reshape(-1)
    if arr.min() < 0 or arr.max() > length * (1 + 1e-12):
        raise SolidInputError(f"solid.stations must lie in [0, {length:.6g}]")
    return arr


@dataclass(frozen=True)
class SolidSetup:
    """What every mesh of a scene shares, checked before any meshing: the parsed scene, the
    settings of the ``solid:`` block, the centreline, clamps and loads, the section."""

    scene: sch.Scene
    settings: dict
    centerline: object
    length: float
    kind: str
    load_factors: tuple[float, ...]
    n_modes: int
    clamps: tuple[str, ...]
    end_loads: tuple
    line_loads: tuple
    gravity: np.ndarray | None
    builder: object
    materials: tuple
    stations: np.ndarray
    base_dir: pathlib.Path | None


def _check_points_corners(scene) -> None:
    """A kinked ``points`` centreline: refused with the corner named (as for the rods: a spline
    would round it off without a word), and with ``corners: true`` too, since the solid sweeps
    one smooth centreline (the kinked rod is a structure of the rod models)."""
    c = scene.rod.centerline if scene.rod is not None else None
    if not isinstance(c, sch.PointsLine):
        return
    from rodfem.structures.geometry import check_corners, corner_indices
    if c.corners and corner_indices(c.points):
        raise SolidUnsupportedError("rod.centerline.corners: true keeps the kinks as rigid "
                                    "joints of the rod models; the 3D solid sweeps one smooth "
                                    "centreline (model: cosserat or kirchhoff)")
    check_corners(scene.rod, "rod")


def setup(scene, base_dir=None) -> SolidSetup:
    """Parse and check a scene for the 3D solid (:class:`SolidSetup`)."""
    scene = parse(scene)
    settings = parse_solid_block(scene)
    settings["clamp"] = solid_clamp(scene)
    _check_points_corners(scene)
    centerline = centerline_from_scene(to_data(scene.rod))
    length = centerline.length
    analysis = scene.analysis
    kind = analysis.kind
    load_factors, n_modes = (), 0
    if kind == "static":
        if analysis.continuation != "load":
            raise SolidUnsupportedError("analysis.continuation: the 3D solid uses load stepping "
                                        "(continuation: load); arc-length is not implemented")
        if analysis.max_cuts is not None:
            settings["max_step_cuts"] = analysis.max_cuts
        if analysis.load_factors is not None:
            load_factors = tuple(analysis.load_factors)
        else:
            n = analysis.steps
            load_factors = tuple((i + 1) / n for i in range(n))
    elif kind == "modal":
        if scene.frame is not None:
            raise SolidUnsupportedError("frame: the 3D solid takes a rotating frame in static "
                                        "analyses (the steady state); rotating modes are the "
                                        "rods' (model: cosserat or kirchhoff)")
        n_modes = analysis.modes
    else:
        raise SolidUnsupportedError(
            f"analysis.kind {kind!r}: the 3D solid runs static and modal analyses"
        )

    # supports and loads (checked before any meshing)
    clamps = []
    for i, sp in enumerate(scene.supports):
        where = f"supports[{i}]"
        other = [k for k in ("pin", "fix", "displacement", "rotation_rad", "rotation_deg")
                 if getattr(sp, k)]
        if other:
            raise SolidInputError(f"{where} gives {other}: the 3D solid takes clamped faces only "
                                  "(clamp: true)")
        if not sp.clamp:
            raise SolidUnsupportedError(f"{where}: the 3D solid supports clamped faces only "
                                        "(clamp: true)")
        clamps.append(_face_of(sp.at, length, where, centerline))
    if not clamps:
        raise SolidUnsupportedError("the 3D solid needs a clamped face (supports: [{at: start, "
                                    "clamp: true}]); the free rod's modes are the rod models'")
    law_nonlinear = settings["law"] != "linear"
    end_loads, line_loads, gravity = [], [], None
    zero = np.zeros(3)
    for i, ld in enumerate(scene.loads):
        where = f"loads[{i}]"
        if isinstance(ld, sch.GravityLoad):
            gravity = np.asarray(ld.gravity, dtype=float)
            continue
        if isinstance(ld, sch.PressureLoad | sch.FluidLoad | sch.BodyLoad):
            what = {sch.PressureLoad: "pressure", sch.FluidLoad: "fluid",
                    sch.BodyLoad: "towed body"}[type(ld)]
            raise SolidUnsupportedError(f"{where}: {what} loads are not implemented for the 3D "
                                        "solid (the rod models take them)")
        if getattr(ld, "offset", None) is not None:
            raise SolidUnsupportedError(f"{where}: offset loads are not implemented for the 3D "
                                        "solid (the rod models take them)")
        if isinstance(ld, sch.DistributedLoad) and (
                ld.from_ is not None or ld.to is not None
                or any(v is not None and v and isinstance(v[0], tuple)
                       for v in (ld.distributed, ld.distributed_moment))):
            raise SolidUnsupportedError(f"{where}: a distributed load over a part of the rod or "
                                        "varying along it is not implemented for the 3D solid "
                                        "(the rod models take it)")
        if isinstance(ld, sch.DistributedLoad):
            if ld.follower and law_nonlinear:
                raise SolidUnsupportedError(
                    f"{where}: distributed follower loads are not implemented for the nonlinear "
                    "3D solid (end loads may follow); use follower: false")
            if ld.distributed_moment is not None and any(ld.distributed_moment):
                raise SolidUnsupportedError(f"{where}: distributed moments are not implemented "
                                            "for the 3D solid")
            line_loads.append(np.asarray(ld.distributed or zero, dtype=float))
        else:
            face = _face_of(ld.at, length, where, centerline)
            if face in clamps:
                raise SolidInputError(f"{where}: a load on the clamped {face} face does nothing")
            end_loads.append((face, np.asarray(ld.force or zero, dtype=float),
                              np.asarray(ld.moment or zero, dtype=float), ld.follower))
    if settings["clamp"] == "mean" and len(clamps) > 1:
        raise SolidInputError("solid.clamp: mean needs a single support (a statically "
                              "determinate beam)")
    if settings["clamp"] == "mean" and kind == "modal":
        raise SolidInputError("solid.clamp: mean is for static analyses; modal analysis needs "
                              "the full clamp")
    bdir = base_dir and pathlib.Path(base_dir)
    builder, materials, _spec = section_from_scene(scene.section, bdir)
    return SolidSetup(scene, settings, centerline, length, kind, load_factors, n_modes,
                      tuple(clamps), tuple(end_loads), tuple(line_loads), gravity, builder,
                      tuple(materials), _stations(scene, settings, length), bdir)


def run_scene(scene, *, comm: MPI.Comm = MPI.COMM_WORLD,
              base_dir: str | pathlib.Path | None = None,
              output_dir: str | pathlib.Path | None = None, progress=None) -> dict:
    """Solve a rod scene as a 3D solid and return the OUT dict with the rod's keys.

    Args:
        scene: a scene (a mapping, checked against :mod:`rodfem.schema.scene`, or a parsed
            :class:`~rodfem.schema.scene.Scene`): the rod's keys plus ``solid:``.
        comm: the communicator (the mesh is built on rank 0 and distributed).
        base_dir: directory that relative ``section.file`` paths are relative to.
        output_dir: directory of the output files (default: ``base_dir``).

    Returns:
        OUT: ``converged``, ``steps`` (``load_factor``, ``newton_iterations``, ``tip``),
        ``tip`` (``position``, ``rotation`` ...), ``centerline``, ``reactions``, ``wall_time``,
        ``dofs``, ``solid`` (settings), for modal analyses ``frequencies_hz`` and ``modes``,
        ``error_estimate`` and ``accuracy`` (:mod:`rodfem.solid.accuracy`). The same dict on
        every rank.
    """
    from rodfem.solid.accuracy import run_with_estimate
    t_start = time.perf_counter()
    su = setup(scene, base_dir)
    out = run_with_estimate(su, comm=comm, output_dir=output_dir, progress=progress)
    if progress is not None:
        progress.close()
    out["wall_time"] = time.perf_counter() - t_start
    return out
