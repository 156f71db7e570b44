"""From a parsed scene (:class:`rodfem.schema.scene.Scene`) to a rod problem ready to solve.

The scene layer has checked types, ranges and key combinations; what needs the geometry or the
section is decided here, from the typed values, into new values (nothing parsed is mutated):

* the reference triad from ``rod`` (:func:`build_triad`), the arc length of every ``at``;
* supports and loads as the physics objects of :mod:`rodfem.loads`, with two conditions on one
  component at one point refused;
* the section's law and inertia (:func:`rodfem.sections.resolve_section`);
* restrained warping: where it is on (an open section, or ``warping: fixed``) and at which
  supports the warping is held (the ``auto`` rule of :mod:`rodfem.warping`);
* the planar reduction (:func:`planar_plane`), the rotation strategy, the formulation.

Physical errors raised by the geometry, the laws or the models get their key path here
(:func:`rodfem.schema.keypath`), so a message always names the key to change.
"""

from __future__ import annotations

import dataclasses
import time
from typing import Any, cast

from mpi4py import MPI

import numpy as np

from crosssections import lean
from rodfem.errors import SceneError
from rodfem.fluid import FluidLoad, body_force
from rodfem.geometry import (
    Arc,
    Centerline,
    Helix,
    PointsCurve,
    ReferenceTriad,
    Straight,
    build_rod_mesh,
)
from rodfem.loads import DistributedLoad, Gravity, PointLoad, RodProblem, Support
from rodfem.models import MODELS
from rodfem.profiles import Pressure
from rodfem.rotations import STRATEGIES
from rodfem.schema import keypath, parse_scene
from rodfem.schema import scene as sch
from rodfem.sections import resolve_section
from rodfem.warping import AUTO_RATIO

__all__ = ["BuiltRod", "RodBuilder", "build_triad", "arc_length_of", "planar_plane",
           "supports_of", "loads_of", "with_section_area"]

DOFS = sch.DOFS


def build_triad(rod: sch.RodBlock | dict, key: str = "rod") -> ReferenceTriad:
    """The reference triad of a scene's ``rod`` block: centreline, d1, pretwist (``key``: the
    block's key path in messages, e.g. ``rods[2]``)."""
    if key != "rod":
        try:
            return build_triad(rod)
        except SceneError as e:
            raise SceneError(str(e).replace("rod.", f"{key}.")) from e
    if isinstance(rod, dict):
        from crosssections.schema.core import parse
        from rodfem.schema import _SceneSchemaError
        block: sch.RodBlock = parse(sch.RodBlock, rod, "rod", error=_SceneSchemaError)
    else:
        block = rod
    c = block.centerline
    d1 = block.d1
    curve: Centerline
    with keypath("rod.centerline"):
        if isinstance(c, sch.StraightLine):
            curve = Straight(c.start, c.end, d1=d1)
        elif isinstance(c, sch.ArcLine):
            curve = Arc(radius=c.radius, angle=float(np.deg2rad(c.angle_deg)), start=c.start,
                        tangent0=c.tangent, normal0=c.normal, d1=d1)
        elif isinstance(c, sch.HelixLine):
            curve = Helix(radius=c.radius, pitch=c.pitch, turns=c.turns, center=c.center,
                          axis=c.axis, radial=c.radial, d1=d1, frame=c.frame)
        else:
            curve = PointsCurve(c.points, d1=d1)
    if not (np.isfinite(curve.length) and curve.length > 0):
        raise SceneError(f"rod.centerline has length {curve.length!r}: give a curve of finite, "
                         "positive length")
    return ReferenceTriad(curve, *np.deg2rad(block.twist_deg))


def arc_length_of(at: Any, curve, where: str) -> float:
    """``at``: start | end | arc length | [x, y, z] on the rod -> arc length."""
    L = curve.length
    if isinstance(at, str):
        return 0.0 if at == "start" else L
    if isinstance(at, int | float):
        s = float(at)
        if not (-1e-12 * L <= s <= L * (1 + 1e-12)):
            raise SceneError(f"{where}.at = {s} is not on the rod: arc lengths run from 0 to "
                             f"{L:.6g}")
        return min(max(s, 0.0), L)
    p = np.asarray(at, dtype=float)
    grid = np.linspace(0, L, 4001)
    d = np.linalg.norm(curve.position(grid) - p, axis=1)
    i = int(np.argmin(d))
    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, grid.size - 1)]
    for _ in range(60):  # golden-section refinement of the closest point
        m1, m2 = lo + 0.382 * (hi - lo), lo + 0.618 * (hi - lo)
        if np.linalg.norm(curve.position(m1)[0] - p) < np.linalg.norm(curve.position(m2)[0] - p):
            hi = m2
        else:
            lo = m1
    sb = 0.5 * (lo + hi)
    dist = float(np.linalg.norm(curve.position(sb)[0] - p))
    scale = max(L, float(np.abs(curve.position(np.array([0.0, L]))).max()), 1e-300)
    if dist > 1e-6 * scale:
        raise SceneError(f"{where}.at = {p.tolist()} is not on the rod (closest point "
                         f"{curve.position(sb)[0].round(6).tolist()} at distance {dist:.3g})")
    if sb < 1e-9 * L:
        return 0.0
    if sb > L * (1 - 1e-9):
        return L
    return float(sb)


def _label(at: Any, label: str | None, i: int) -> str:
    if label is not None:
        return label
    return at if isinstance(at, str) else str(i)


def supports_of(scene: sch.Scene, curve) -> list[Support]:
    """The scene's supports as :class:`rodfem.loads.Support` (warping not yet resolved);
    two conditions on one component at one point are refused."""
    out: list[Support] = []
    held: dict[tuple[float, str], int] = {}
    tol = 1e-9 * curve.length
    for i, sp in enumerate(scene.supports):
        where = f"supports[{i}]"
        s = arc_length_of(sp.at, curve, where)
        for dof in sp.held:
            for (s0, d0), j in held.items():
                if d0 == dof and abs(s0 - s) <= tol:
                    raise SceneError(f"{where} holds {dof} at s = {s:.6g}, which supports[{j}] "
                                     "already holds: two conditions on one component at one "
                                     "point; merge them into one support")
            held[(s, dof)] = i
        out.append(Support(s, sp.held, sp.displacement or (0.0, 0.0, 0.0), sp.rotation,
                           _label(sp.at, sp.label, i), warping=sp.warping, history=sp.history))
    return out


def loads_of(scene: sch.Scene, curve):
    """(point loads, distributed loads, gravity vector or None) of the scene. The distributed
    loads are :class:`rodfem.loads.DistributedLoad`, :class:`rodfem.profiles.Pressure` and
    :class:`rodfem.fluid.FluidLoad` (its buoyancy area None when it is the section's:
    :func:`with_section_area`); a towed body is a point load that follows the flow."""
    pts: list[PointLoad] = []
    dist: list[DistributedLoad | Pressure | FluidLoad] = []
    grav: np.ndarray | None = None
    zero: sch.Vec3 = (0.0, 0.0, 0.0)
    L = curve.length
    fluid: sch.FluidBlock | None = None
    for ld in scene.loads:
        if isinstance(ld, sch.GravityLoad):
            grav = np.asarray(ld.gravity, dtype=float)
        elif isinstance(ld, sch.FluidLoad):
            fluid = ld.fluid
    for i, ld in enumerate(scene.loads):
        where = f"loads[{i}]"
        if isinstance(ld, sch.GravityLoad):
            continue
        if isinstance(ld, sch.DistributedLoad | sch.PressureLoad):
            for k in ("from_", "to", "distributed", "distributed_moment"):
                v = getattr(ld, k, None)
                rows = [v] if isinstance(v, float) else [r[0] for r in v or ()
                                                         if isinstance(r, tuple)]
                for x in rows:
                    if x > L * (1 + 1e-12):
                        raise SceneError(f"{where}.{k.rstrip('_')}: s = {x:g} is beyond the "
                                         f"end of the rod (L = {L:.6g})")
        if isinstance(ld, sch.DistributedLoad):
            f, ftab = _vector_or_table(ld.distributed)
            m, mtab = _vector_or_table(ld.distributed_moment)
            with keypath(where):
                dist.append(DistributedLoad(
                    f, m, ld.follower, ld.history, force_table=ftab, moment_table=mtab,
                    s_from=ld.from_, s_to=ld.to, offset=ld.offset or (0.0, 0.0)))
        elif isinstance(ld, sch.PressureLoad):
            dist.append(Pressure(ld.pressure, ld.plane, ld.from_, ld.to,
                                 _label("pressure", ld.label, i), ld.history))
        elif isinstance(ld, sch.FluidLoad):
            fl = ld.fluid
            area = None if fl.diameter is None else np.pi * fl.diameter**2 / 4
            with keypath(f"{where}.fluid"):
                dist.append(FluidLoad(fl.density, fl.velocity, fl.normal_drag,
                                      fl.tangential_drag, fl.diameter,
                                      area if fl.buoyancy and grav is not None else 0.0,
                                      None if grav is None else tuple(grav),
                                      label=_label("fluid", ld.label, i)))
        elif isinstance(ld, sch.BodyLoad):
            b = ld.body
            assert fluid is not None, "Scene refuses a towed body without a fluid load"
            with keypath(f"{where}.body"):
                F = body_force(fluid.velocity, b.density or fluid.density, b.drag_area,
                               b.lift_area, gravity=grav, lift_direction=b.lift_direction)
            force = (float(F[0]), float(F[1]), float(F[2]))
            pts.append(PointLoad(arc_length_of(ld.at, curve, where), force,
                                 label=_label(ld.at, ld.label, i), flow=True))
        else:
            pts.append(PointLoad(arc_length_of(ld.at, curve, where), ld.force or zero,
                                 ld.moment or zero, ld.follower, _label(ld.at, ld.label, i),
                                 ld.history, offset=ld.offset or (0.0, 0.0)))
    return pts, dist, grav


def _vector_or_table(v: sch.Vec3 | sch.Profile | None
                     ) -> tuple[sch.Vec3, sch.Profile | None]:
    """A distributed load's value as (uniform vector, table): a table [[s, f], ...] gives
    ((0, 0, 0), table), a vector (v, None), nothing ((0, 0, 0), None)."""
    if v and isinstance(v[0], tuple):
        return (0.0, 0.0, 0.0), cast(sch.Profile, v)
    return ((0.0, 0.0, 0.0) if v is None else cast(sch.Vec3, v)), None


def with_section_area(dist, sec):
    """The distributed loads with a fluid's buoyancy area resolved: None (no diameter) takes
    the section's area."""
    out = []
    for d in dist:
        if isinstance(d, FluidLoad) and d.buoyancy_area is None:
            if sec.area is None:
                raise SceneError(f"{d.label}: the buoyancy needs the displaced area: give "
                                 "fluid.diameter, a section with an area (spec, file or "
                                 "law: nonlinear), or buoyancy: false")
            d = dataclasses.replace(d, buoyancy_area=float(sec.area))
        out.append(d)
    return out


def gravity_history(scene: sch.Scene):
    """The ``history`` of the scene's gravity load (None: none given, or no gravity)."""
    for ld in scene.loads:
        if isinstance(ld, sch.GravityLoad):
            return ld.history
    return None


def planar_plane(triad, law, supports, pts, dist, grav):
    """Index (0, 1, 2) of the global axis normal to the plane of the scene, or None.

    Planar when: the centreline lies in a coordinate plane, the section axis d1 is that plane's
    normal everywhere (no pretwist), the 6x6 does not couple the in-plane strains (eta2, eta3,
    nu1) with the others, and every force lies in the plane, every moment along its normal and
    every offset in the plane (each load's ``in_plane``: a pressure in the plane, a flow in it).
    """
    n = triad.curve.planar_normal
    if n is None or triad.twist0 != 0 or triad.twist1 != 0:
        return None
    ax = int(np.argmax(np.abs(n)))
    if abs(abs(n[ax]) - 1) > 1e-12:
        return None
    starts = triad.start_frames() if hasattr(triad, "start_frames") else [
        triad.frame(np.array([0.0]))[0]]
    for F0 in starts:  # several rods: each rod's section axis d1 along the normal
        if abs(abs(F0[ax, 0]) - 1) > 1e-12:
            return None
    try:
        Ks = (law.stiffness_matrices() if hasattr(law, "stiffness_matrices")
              else [law.stiffness_matrix()])
    except NotImplementedError:
        return None
    inplane, outplane = [1, 2, 3], [0, 4, 5]
    for K in Ks:  # every station of a section varying along the rod
        if np.abs(K[np.ix_(inplane, outplane)]).max() > 1e-14 * np.abs(K).max():
            return None
    others = [i for i in range(3) if i != ax]
    if not all(ld.in_plane(ax) for ld in [*pts, *dist]):
        return None
    if grav is not None and abs(grav[ax]) > 0:
        return None
    for s in supports:
        if abs(s.displacement[ax]) > 0 or any(abs(s.rotation[i]) > 0 for i in others):
            return None
    return ax


def resolve_warping(supports: list[Support], sec) -> tuple[list[Support], Any]:
    """New supports with ``warping_fixed`` resolved, and the warping section data for the model
    (None: no warping fields). ``fixed`` holds the warping; ``auto`` holds it at clamps of open
    thin-walled sections (GJ / GJ_unwarped < AUTO_RATIO, :mod:`rodfem.warping`)."""
    asked = any(sp.warping == "fixed" for sp in supports)
    out = []
    for sp in supports:
        fixed = sp.warping == "fixed"
        if sp.warping == "auto" and set(sp.fixed) == set(DOFS) and sec.open_section:
            if sec.warping is None:
                raise SceneError(f"support at {sp.label}: warping: auto restrains the warping "
                                 f"of this open section (GJ / GJ_unwarped < {AUTO_RATIO}), but "
                                 f"the section ({sec.source}) gives no EGamma: add it (result "
                                 "files: run the calculator with the warping analysis) or "
                                 "set warping: free")
            fixed = True
        out.append(dataclasses.replace(sp, warping_fixed=fixed))
    warp = sec.warping if (asked or sec.open_section) else None
    return out, warp


def _check_stations(sec, length: float) -> None:
    """A section varying along the rod must cover it: first station at s = 0, last at L."""
    table = getattr(sec.law, "table", None)
    if table is None:
        return
    s = table.s
    tol = 1e-9 * max(length, 1.0)
    if abs(s[0]) > tol or abs(s[-1] - length) > 1e-6 * max(length, 1.0):
        raise SceneError(f"section.stations run from s = {s[0]:.6g} to {s[-1]:.6g}: they must "
                         f"cover the rod, the first at s = 0 and the last at s = L = "
                         f"{length:.6g}")


@lean.dataclass
class BuiltRod:
    """Everything a rod analysis needs: the parsed scene, the model and its problem."""

    scene: sch.Scene
    model: Any
    problem: RodProblem
    supports: list
    point_loads: list
    planar_axis: int | None
    section_source: str
    timings: dict
    section: Any = None


def _ctx_value(ctx, name, default=None):
    return ctx.get(name, default) if isinstance(ctx, dict) else getattr(ctx, name, default)


class RodBuilder:
    """Builds ``model: cosserat`` / ``model: kirchhoff`` scenes (:meth:`build`)."""

    def __init__(self, model_name: str):
        self.model_name = model_name

    def build(self, scene: sch.Scene | dict, ctx) -> BuiltRod:
        """The rod problem of a scene; ``ctx`` holds ``comm`` and ``base_dir`` (a dict or an
        object with those attributes), and may hold ``section``: the resolved section of this
        same scene (another discretisation of it: the section is not solved again)."""
        scene = parse_scene(scene)
        if scene.rod is None:
            raise SceneError("rods: a structure of several rods is built by "
                             "rodfem.structures.build.RodOrStructureBuilder")
        comm = _ctx_value(ctx, "comm") or MPI.COMM_WORLD
        base_dir = _ctx_value(ctx, "base_dir", ".")
        t0 = time.perf_counter()
        rod, analysis = scene.rod, scene.analysis
        from rodfem.dynamics.settings import check_dynamic  # before the section and mesh
        dyn_rotation = check_dynamic(analysis, rod.rotation)
        triad = build_triad(rod)
        supports = supports_of(scene, triad.curve)
        pts, dist, grav = loads_of(scene, triad.curve)
        from rodfem.schema.registry import ANALYSES
        kind = ANALYSES[analysis.kind]
        from rodfem.frame import frame_of_scene
        with keypath("frame"):
            fspec = frame_of_scene(scene.frame)
        need_mass = grav is not None or kind.needs_mass or fspec is not None
        asked = any(sp.warping == "fixed" for sp in supports)
        sec = _ctx_value(ctx, "section")  # solved already for this scene (rodfem.accuracy)
        if sec is None:
            with keypath("section"):
                sec = resolve_section(scene.section, need_mass=need_mass, base_dir=base_dir,
                                      comm=comm, shear=self.model_name != "kirchhoff",
                                      warping="required" if asked else "auto")
        supports, warp = resolve_warping(supports, sec)
        dist = with_section_area(dist, sec)
        wmodel = rod.warping_model
        if warp is not None and wmodel == "benscoter" and not warp.warping_shear_stiffness:
            raise SceneError("rod.warping_model: benscoter needs the warping shear stiffness: "
                             "section.warping_shear_stiffness (numbers), or a spec / result file")
        _check_stations(sec, triad.curve.length)
        if need_mass and sec.mass_per_length is None:
            what = ("gravity" if grav is not None else "frame" if fspec is not None
                    else f"analysis.kind {analysis.kind}")
            raise SceneError(f"{what} needs the mass per length: add section.mass_per_length "
                             "(and rotary_inertia) or a mass matrix")
        t1 = time.perf_counter()
        # buckling iterates over states on the load path: without commits between them the
        # total rotation vector keeps those states path independent (rotations stay small)
        rot: str = rod.rotation or ("total" if analysis.kind == "buckling" else "incremental")
        if dyn_rotation is not None:
            rot = dyn_rotation
        breaks = [s.s for s in supports] + [p.s for p in pts] + [b for d in dist
                                                                  for b in d.breaks]
        with keypath("rod.elements"):
            rm = build_rod_mesh(triad, rod.elements, rod.degree, comm, breaks=breaks)
        # mixed (force field) is the default for the Cosserat rod with a quadratic law: Newton
        # needs ~5x fewer iterations when shear/extension are stiff, and linearised buckling
        # is not spoilt by penalty-like stiffness; the nonlinear law has no mixed form
        default_form = ("mixed" if self.model_name == "cosserat" and sec.law.name != "nonlinear"
                        else "displacement")
        form = rod.formulation or default_form
        cls = MODELS[self.model_name]
        if form == "mixed":
            if self.model_name != "cosserat":
                raise SceneError("rod.formulation: mixed is for model: cosserat (the Kirchhoff "
                                 "model is always mixed)")
            if sec.law.name == "nonlinear":
                raise SceneError("rod.formulation: mixed needs a quadratic section law "
                                 "(numbers, stiffness, file or spec), not law: nonlinear")
            from rodfem.models import MixedCosseratModel
            cls = MixedCosseratModel
        with keypath("rod"):
            model = cls(rm, sec.law, STRATEGIES[rot](), quadrature_degree=rod.quadrature_degree,
                        warping=warp, warping_model=wmodel)
        from rodfem.stations import StationTable, mass_array
        varying = isinstance(sec.mass_matrix, StationTable)
        gravity = None if grav is None else Gravity(
            tuple(grav), float(sec.mass_per_length or 0.0),
            Gravity.mass_centre_of(mass_array(sec.mass_matrix)),
            history=gravity_history(scene), mass=sec.mass_matrix if varying else None)
        ax = None
        frame = None
        if fspec is not None:
            from rodfem.frame import RotatingFrame
            frame = RotatingFrame(rm.mesh, fspec)
        if rod.planar is not False and analysis.kind == "static" and frame is None:
            ax = planar_plane(triad, sec.law, supports, pts, dist, grav)
            if ax is not None and abs(getattr(model, "shear_center", (0.0, 0.0))[0]) > 0:
                ax = None  # a shear centre off the plane's normal d1 couples n2 with the twist
            if gravity is not None and any(gravity.mass_centre):
                ax = None  # the weight off the centreline twists the rod out of any plane
            if rod.planar is True and ax is None:
                raise SceneError("rod.planar: true, but geometry, section or loads are not planar "
                                 "in a coordinate plane")
        # modal: free-free; dynamic: free flight
        if analysis.kind in ("static", "buckling", "campbell"):
            from rodfem.sanity import check_mechanism
            along = bool(dist) or grav is not None or any(
                not isinstance(ld, sch.PointLoad) for ld in scene.loads)
            check_mechanism(supports, [triad.curve.position(np.array([sp.s]))[0]
                                       for sp in supports], ax,
                            centerline=triad.curve.position(np.linspace(0, triad.curve.length,
                                                                        65)),
                            distributed=along)
        from crosssections.clikit import compiling
        compiling()  # the input is checked: the forms come next (the first-run notice)
        with keypath("supports"):
            problem = RodProblem(model, supports, pts, dist, gravity, planar_axis=ax,
                                 frame=frame, frame_mass=sec.mass_matrix)
        if analysis.kind == "modal" and sec.mass_matrix is not None and frame is None:
            from rodfem.modal import compiled_mass_form
            compiled_mass_form(model, sec.mass_matrix)
        t2 = time.perf_counter()
        return BuiltRod(scene, model, problem, supports, pts, ax, sec.source,
                        {"section": t1 - t0, "build": t2 - t1}, sec)
