"""From a scene with ``rods`` (or one kinked ``points`` rod with ``corners: true``) to a rod
problem on one mesh.

What the schema cannot check is decided here, each error naming its key:

* each rod's reference triad (:func:`rodfem.build.build_triad`), its ``points`` corners
  (refused unless ``corners: true``, :func:`rodfem.structures.geometry.corner_indices`), and
  the keys every rod must share (``degree``, ``rotation``, ``formulation``,
  ``quadrature_degree``, ``planar``, ``model``: one mesh, one form);
* the joints: their ends must coincide (within 1e-6 of the structure's size);
* supports and loads at ``{rod, s}`` or ``{rod, point}`` (a point not on the named rod is
  refused), or at a point [x, y, z] found on the rods;
* each rod's section, resolved once per distinct section; rods of different sections get the
  cellwise law of :mod:`rodfem.structures.sections`;
* the planar reduction (every rod in one coordinate plane, :func:`rodfem.build.planar_plane`).

Restrained warping is not modelled in structures (what a joint does to the warping depends on
its detailing): a support with ``warping: fixed`` is refused, and an open thin-walled section
is run with Saint-Venant torsion and a warning in OUT.
"""

from __future__ import annotations

import dataclasses
import time
from typing import Any

from mpi4py import MPI

import numpy as np

from crosssections import lean
from crosssections.schema.core import to_data
from rodfem.build import BuiltRod, build_triad, gravity_history, planar_plane
from rodfem.errors import SceneError
from rodfem.loads import DistributedLoad, Gravity, PointLoad, RodProblem, Support
from rodfem.models import MODELS, MixedCosseratModel
from rodfem.rotations import STRATEGIES
from rodfem.schema import keypath, parse_scene
from rodfem.schema import scene as sch
from rodfem.sections import resolve_section
from rodfem.structures.geometry import (
    JointSpec,
    Part,
    build_structure_mesh,
    check_corners,
    corner_indices,
    split_at_corners,
)
from rodfem.structures.sections import CellwiseLaw, cellwise

__all__ = ["RodInfo", "JointInfo", "Structure", "build_structure", "needs_structure",
           "SHARED_KEYS", "RodOrStructureBuilder"]

#: rod keys every rod of a structure must share (one mesh, one form)
SHARED_KEYS = ("degree", "rotation", "formulation", "quadrature_degree", "planar",
               "warping_model")


@lean.dataclass(frozen=True)
class RodInfo:
    """One rod of a built structure."""

    name: str
    key: str                # its key path: rods[i] (or rod)
    parts: tuple[int, ...]  # its segments (parts of the mesh); several at corners
    offset: float           # sigma at s = 0 (sigma = offset + s along the rod)
    length: float
    elements: int
    section: Any            # rodfem.sections.SectionData
    group: int              # its section group


@lean.dataclass(frozen=True)
class JointInfo:
    """A joint of a built structure."""

    label: str
    kind: str
    sigma: float
    ends: tuple[tuple[str, float], ...]   # (rod name, arc length on it)
    position: tuple[float, float, float]
    axis: tuple[float, float, float] | None = None


@lean.dataclass
class Structure:
    """The rods and joints of a built scene and their mesh (``single``: one kinked rod)."""

    rods: tuple[RodInfo, ...]
    joints: tuple[JointInfo, ...]
    mesh: Any
    single: bool = False
    warnings: tuple[str, ...] = ()
    parts: tuple = ()
    #: (rod name, arc length) of each support, in the scene's order
    support_at: tuple = ()

    def rod(self, name: str) -> RodInfo:
        return next(r for r in self.rods if r.name == name)

    def sigma(self, name: str, s: float) -> float:
        """The canonical parameter of arc length s on rod ``name``."""
        r = self.rod(name)
        k, sl = self._segment(r, s)
        return self.mesh.sigma(k, sl)

    def _segment(self, r: RodInfo, s: float) -> tuple[int, float]:
        """(part, arc length on it) of arc length s on rod r."""
        parts = self.parts
        s0 = 0.0
        for k in r.parts:
            L = parts[k].length
            if s <= s0 + L * (1 + 1e-12) or k == r.parts[-1]:
                return k, min(max(s - s0, 0.0), L)
            s0 += L
        raise AssertionError  # pragma: no cover


def needs_structure(scene: sch.Scene) -> bool:
    """A scene the structure builder takes: ``rods``, or a ``points`` rod with corners."""
    if scene.rods is not None:
        return True
    c = scene.rod.centerline
    return isinstance(c, sch.PointsLine) and bool(corner_indices(c.points)) and c.corners


def _rod_triads(rod, key: str):
    """The reference triads of a rod's segments (one unless it has corners)."""
    corners = check_corners(rod, key)
    if not corners:
        return [build_triad(rod, key)]
    with keypath(f"{key}.centerline"):
        return split_at_corners(rod.centerline.points, d1=rod.d1,
                                twist=tuple(np.deg2rad(rod.twist_deg)), corners=corners)


def _shared(entries, keys) -> dict:
    """The value of each shared key (refused if the rods disagree)."""
    out = {}
    for k in SHARED_KEYS:
        vals = [(i, getattr(r, k)) for i, r in enumerate(entries)]
        given = [(i, v) for i, v in vals if v is not None]
        if k == "planar":
            given = [(i, v) for i, v in vals if v != "auto"]
        first = given[0] if given else (0, vals[0][1])
        for i, v in given:
            if v != first[1]:
                raise SceneError(f"{keys[i]}.{k} = {v!r} differs from {keys[first[0]]}.{k} = "
                                 f"{first[1]!r}: the rods of one structure share one {k}")
        out[k] = first[1] if given else vals[0][1]
    return out


def _elements_of_segments(total: int, lengths) -> list[int]:
    """``total`` elements shared among segments in proportion to their lengths (>= 1 each)."""
    L = np.asarray(lengths, float)
    raw = total * L / L.sum()
    n = np.maximum(1, np.floor(raw).astype(int))
    while n.sum() < total:
        n[int(np.argmax(raw - n))] += 1
    return n.tolist()


def _closest(curve, p) -> tuple[float, float]:
    """(arc length, distance) of the point of ``curve`` closest to p (a fine search, then
    golden sections)."""
    L = curve.length
    s = np.linspace(0, L, 2001)
    d = np.linalg.norm(curve.position(s) - p, axis=1)
    i = int(np.argmin(d))
    lo, hi = s[max(i - 1, 0)], s[min(i + 1, s.size - 1)]
    for _ in range(60):
        m1, m2 = lo + 0.382 * (hi - lo), lo + 0.618 * (hi - lo)
        if np.linalg.norm(curve.position(m1)[0] - p) < np.linalg.norm(curve.position(m2)[0] - p):
            hi = m2
        else:
            lo = m1
    sb = 0.5 * (lo + hi)
    for cand in (0.0, L):  # the ends exactly
        if np.linalg.norm(curve.position(cand)[0] - p) <= np.linalg.norm(
                curve.position(sb)[0] - p):
            sb = cand
    return float(sb), float(np.linalg.norm(curve.position(sb)[0] - p))


class _Locator:
    """Rod points of a scene (``at`` values) as (rod name, s)."""

    def __init__(self, rods: list[tuple[str, list, float]], single: bool):
        self.rods = rods  # (name, [triads], length)
        self.single = single

    def rod(self, name):
        return next(r for r in self.rods if r[0] == name)

    def on_rod(self, name, at, where) -> float:
        _, triads, L = self.rod(name)
        if isinstance(at, str):
            return 0.0 if at == "start" else L
        if isinstance(at, int | float):
            s = float(at)
            if not (-1e-12 * L <= s <= L * (1 + 1e-12)):
                raise SceneError(f"{where} = {s:g} is not on rod {name}: its arc lengths run "
                                 f"from 0 to {L:.6g}")
            return min(max(s, 0.0), L)
        p = np.asarray(at, float)
        best, s0 = None, 0.0
        for tr in triads:
            s, d = _closest(tr.curve, p)
            if best is None or d < best[0]:
                best = (d, s0 + s)
            s0 += tr.curve.length
        ext = max(L, float(np.abs(p).max()))
        if best[0] > 1e-6 * ext:
            raise SceneError(f"{where} = {p.tolist()} is not on rod {name} (its closest point "
                             f"is at distance {best[0]:.3g})")
        s = best[1]
        return 0.0 if s < 1e-9 * L else (L if s > L * (1 - 1e-9) else float(s))

    def locate(self, at, where) -> tuple[str, float]:
        if isinstance(at, sch.RodPoint):
            if at.point is not None:
                return at.rod, self.on_rod(at.rod, at.point, f"{where}.point")
            return at.rod, self.on_rod(at.rod, at.s, f"{where}.s")
        if self.single:
            return self.rods[0][0], self.on_rod(self.rods[0][0], at, where)
        if isinstance(at, str | int | float):
            raise SceneError(f"{where} = {at!r} does not say which rod: give at: {{rod: NAME, "
                             f"s: {at}}}")
        found = []
        for name, _, _ in self.rods:
            try:
                found.append((name, self.on_rod(name, at, where)))
            except SceneError:
                pass
        if not found:
            raise SceneError(f"{where} = {list(map(float, at))} is on none of the rods: give a "
                             "point of a centreline, or at: {rod: NAME, s: S}")
        return found[0]


def build_structure(builder_name: str, scene: sch.Scene | dict, ctx) -> BuiltRod:
    """The rod problem of a structure scene (module docstring)."""
    from rodfem.build import _ctx_value
    scene = parse_scene(scene)
    comm = _ctx_value(ctx, "comm") or MPI.COMM_WORLD
    base_dir = _ctx_value(ctx, "base_dir", ".")
    t0 = time.perf_counter()
    single = scene.rods is None
    entries = [scene.rod] if single else list(scene.rods)
    keys = ["rod"] if single else [f"rods[{i}]" for i in range(len(entries))]
    names = ["rod"] if single else [r.name for r in entries]
    analysis = scene.analysis
    if analysis.kind == "dynamic":
        from rodfem.dynamics.settings import check_dynamic
        check_dynamic(analysis, None)
    models = {getattr(r, "model", None) or scene.model for r in entries}
    if len(models) > 1:
        raise SceneError(f"{keys[1]}.model: the rods of one structure take one model, got "
                         f"{sorted(models)}")
    model_name = models.pop()
    if model_name == "solid":
        raise SceneError("model: solid takes one rod (rod:), not a structure of rods")
    shared = _shared(entries, keys)
    rot = shared["rotation"] or ("total" if analysis.kind == "buckling" else "incremental")
    if analysis.kind == "dynamic":
        from rodfem.dynamics.settings import check_dynamic
        rot = check_dynamic(analysis, shared["rotation"]) or rot
    if not STRATEGIES[rot]().spatial_components:
        raise SceneError(f"{keys[0]}.rotation: {rot} has rotation parameters in the section "
                         "frame, which differ from rod to rod at a joint; structures take "
                         "incremental, total or cayley")
    # triads and segments
    triads = [_rod_triads(r, k) for r, k in zip(entries, keys)]
    loc = _Locator([(n, tr, sum(t.curve.length for t in tr)) for n, tr in zip(names, triads)],
                   single)
    # sections: resolved once per distinct section block
    from rodfem.schema.registry import ANALYSES
    kind = ANALYSES[analysis.kind]
    grav = next((ld for ld in scene.loads if isinstance(ld, sch.GravityLoad)), None)
    need_mass = grav is not None or kind.needs_mass
    groups, sections, group_of = {}, [], []
    for r, k in zip(entries, keys):
        sec_block = getattr(r, "section", None) or scene.section
        where = f"{k}.section" if getattr(r, "section", None) is not None else "section"
        tag = repr(to_data(sec_block))
        if tag not in groups:
            with keypath(where):
                sec = resolve_section(sec_block, need_mass=need_mass, base_dir=base_dir,
                                      comm=comm, shear=model_name != "kirchhoff",
                                      warping="none")
            if need_mass and sec.mass_per_length is None:
                what = "gravity" if grav is not None else f"analysis.kind {analysis.kind}"
                raise SceneError(f"{what} needs the mass per length: add {where}."
                                 "mass_per_length (and rotary_inertia) or a mass matrix")
            groups[tag] = len(sections)
            sections.append(sec)
        group_of.append(groups[tag])
    warnings = []
    for r, k, g in zip(names, keys, group_of):
        if sections[g].open_section:
            warnings.append(f"{k}: rod {r} has an open thin-walled section; restrained warping "
                            "is not modelled in structures (Saint-Venant torsion GJ is used)")
    t1 = time.perf_counter()
    # parts (segments) and their layout on sigma
    parts, seg_of_rod = [], []
    for r, n, tr in zip(entries, names, triads):
        el = _elements_of_segments(r.elements, [t.curve.length for t in tr]) if len(tr) > 1 \
            else [r.elements]
        ids = []
        for j, (t, e) in enumerate(zip(tr, el)):
            ids.append(len(parts))
            parts.append(Part(n if len(tr) == 1 else f"{n}#{j}", t, int(e)))
        seg_of_rod.append(ids)
    # segments of one rod are contiguous (sigma = arc length along the rod); rods are apart
    laid, o = [], 0.0
    gap = max(p.length for p in parts)
    for ids in seg_of_rod:
        for k in ids:
            laid.append(dataclasses.replace(parts[k], offset=o))
            o += parts[k].length
        o += gap
    parts = laid
    rods = []
    for r, n, k, ids, g in zip(entries, names, keys, seg_of_rod, group_of):
        rods.append(RodInfo(n, k, tuple(ids), parts[ids[0]].offset,
                            sum(parts[i].length for i in ids), int(r.elements), sections[g], g))
    structure = Structure(tuple(rods), (), None, single, parts=tuple(parts))

    def seg(name, s):
        return structure._segment(structure.rod(name), s)

    # joints: the corners of each rod, then the scene's joints (their ends must coincide)
    jspecs, jinfo = [], []
    for ids in seg_of_rod:
        for a, b in zip(ids[:-1], ids[1:]):
            jspecs.append(JointSpec(((a, parts[a].length), (b, 0.0)), "rigid", None, "corner"))
    scale = max(max(float(np.abs(p.triad.curve.position(np.array([0.0, p.length]))).max())
                    for p in parts), max(p.length for p in parts))
    for j, jt in enumerate(scene.joints):
        where = f"joints[{j}]"
        ends, pos = [], []
        for i, (n, at) in enumerate(jt.connect):
            s = loc.on_rod(n, at, f"{where}.connect[{i}]")
            ends.append((n, s))
            k, sl = seg(n, s)
            pos.append(parts[k].triad.curve.position(np.array([sl]))[0])
        for i in range(1, len(pos)):
            d = float(np.linalg.norm(pos[i] - pos[0]))
            if d > 1e-6 * scale:
                raise SceneError(f"{where}.connect: {ends[i][0]} {jt.connect[i][1]} is at "
                                 f"{np.round(pos[i], 9).tolist()} but {ends[0][0]} "
                                 f"{jt.connect[0][1]} is at {np.round(pos[0], 9).tolist()} "
                                 f"(distance {d:.3g}): the points a joint connects must "
                                 "coincide")
        label = jt.label or f"joint {j}"
        jspecs.append(JointSpec(tuple(seg(n, s) for n, s in ends), jt.kind, jt.axis, label))
        jinfo.append((label, jt.kind, tuple(ends), tuple(pos[0].tolist()), jt.axis))
    # supports and loads: (rod, s) -> breaks of the segments, then sigma once the mesh exists
    sup_at, load_at = [], []
    breaks: dict[int, list[float]] = {}
    for i, sp in enumerate(scene.supports):
        if sp.warping == "fixed":
            raise SceneError(f"supports[{i}].warping: fixed: restrained warping is not "
                             "modelled in structures; leave warping out")
        n, s = loc.locate(sp.at, f"supports[{i}].at")
        sup_at.append((n, s))
        k, sl = seg(n, s)
        breaks.setdefault(k, []).append(sl)
    for i, ld in enumerate(scene.loads):
        if isinstance(ld, sch.PointLoad):
            n, s = loc.locate(ld.at, f"loads[{i}].at")
            load_at.append((n, s))
            k, sl = seg(n, s)
            breaks.setdefault(k, []).append(sl)
        else:
            load_at.append(None)
    degree = entries[0].degree
    with keypath(f"{keys[0]}.elements"):
        sm = build_structure_mesh(parts, jspecs, degree, comm, breaks=breaks)
    structure.mesh = sm
    structure.joints = tuple(JointInfo(lab, kd, sm.joints[len(jspecs) - len(jinfo) + j][0],
                                       ends, pos, ax)
                             for j, (lab, kd, ends, pos, ax) in enumerate(jinfo))
    structure.warnings = tuple(warnings)
    structure.support_at = tuple(sup_at)
    # supports and loads on sigma
    supports, held = [], {}
    for i, (sp, (n, s)) in enumerate(zip(scene.supports, sup_at)):
        sig = structure.sigma(n, s)
        for dof in sp.held:
            for (s0, d0), j in held.items():
                if d0 == dof and abs(s0 - sig) <= 1e-9 * sm.length:
                    raise SceneError(f"supports[{i}] holds {dof} at {n} s = {s:.6g}, which "
                                     f"supports[{j}] already holds: two conditions on one "
                                     "component at one point; merge them into one support")
            held[(sig, dof)] = i
        label = sp.label or (f"{n} {sp.at.s}" if isinstance(sp.at, sch.RodPoint)
                             and sp.at.s is not None else
                             (sp.at if isinstance(sp.at, str) and single else str(i)))
        supports.append(Support(sig, sp.held, sp.displacement or (0.0, 0.0, 0.0), sp.rotation,
                                str(label), warping="free", history=sp.history,
                                part=seg(n, s)[0]))
    pts, dist = [], []
    zero = (0.0, 0.0, 0.0)
    for i, (ld, where) in enumerate(zip(scene.loads, load_at)):
        if isinstance(ld, sch.PointLoad):
            n, s = where
            label = ld.label or (f"{n} {ld.at.s}" if isinstance(ld.at, sch.RodPoint)
                                 and ld.at.s is not None else
                                 (ld.at if isinstance(ld.at, str) and single else str(i)))
            pts.append(PointLoad(structure.sigma(n, s), ld.force or zero, ld.moment or zero,
                                 ld.follower, str(label), ld.history,
                                 offset=tuple(ld.offset or (0.0, 0.0)), part=seg(n, s)[0]))
        elif isinstance(ld, sch.DistributedLoad):
            on = None
            if ld.rods is not None:
                on = [names.index(n) for n in ld.rods]
            dist.append(DistributedLoad(ld.distributed or zero, ld.distributed_moment or zero,
                                        ld.follower, ld.history, rods=on))
    # the model: one law (one section), or the cellwise law
    rod_of_part = np.empty(len(parts), dtype=int)
    for ri, ids in enumerate(seg_of_rod):
        rod_of_part[ids] = ri
    cell_rod = rod_of_part[sm.cell_part]
    cell_group = np.asarray(group_of)[cell_rod]
    law = sections[0].law if len(sections) == 1 else CellwiseLaw(
        [s.law for s in sections], cell_group)
    form = shared["formulation"] or ("mixed" if model_name == "cosserat"
                                     and law.name != "nonlinear" else "displacement")
    cls = MODELS[model_name]
    if form == "mixed":
        if model_name != "cosserat":
            raise SceneError(f"{keys[0]}.formulation: mixed is for model: cosserat (the "
                             "Kirchhoff model is always mixed)")
        if law.name == "nonlinear":
            raise SceneError(f"{keys[0]}.formulation: mixed needs a quadratic section law")
        cls = MixedCosseratModel
    with keypath(keys[0]):
        from crosssections.clikit import compiling
        compiling()
        model = cls(sm, law, STRATEGIES[rot](), quadrature_degree=shared["quadrature_degree"])
    model.cell_rod = cell_rod
    for d in dist:
        if d.rods is not None:
            d.indicator = cellwise(sm.mesh, [1.0 if r in d.rods else 0.0
                                             for r in range(len(rods))], cell_rod)
    gravity = None
    if grav is not None:
        mus = [s.mass_per_length for s in sections]
        cs = [Gravity.mass_centre_of(s.mass_matrix) for s in sections]
        gravity = Gravity(tuple(grav.gravity), mus[0], cs[0], history=gravity_history(scene))
        if len(sections) > 1:
            gravity.mass_field = cellwise(sm.mesh, mus, cell_group)
            gravity.centre_field = cellwise(sm.mesh, [list(c) + [0.0] for c in cs], cell_group)
            gravity.mass_centre = tuple(max(c[i] for c in cs) or min(c[i] for c in cs)
                                        for i in range(2))
    ax = None
    planar = shared["planar"]
    if planar is not False and analysis.kind == "static":
        ax = planar_plane(sm.triad, law, supports, pts, dist,
                          None if grav is None else np.asarray(grav.gravity))
        if ax is not None and sm.releases is not None:
            from rodfem.structures.joints import check_planar_hinges
            if not check_planar_hinges(sm.releases, ax):
                ax = None  # a hinge about an axis in the plane: the problem is 3D
        if ax is not None and abs(getattr(model, "shear_center", (0.0, 0.0))[0]) > 0:
            ax = None
        if gravity is not None and any(gravity.mass_centre):
            ax = None
        if planar is True and ax is None:
            raise SceneError(f"{keys[0]}.planar: true, but geometry, sections or loads are not "
                             "planar in a coordinate plane")
    with keypath("supports"):
        problem = RodProblem(model, supports, pts, dist, gravity, planar_axis=ax)
    mass = structure_mass(sections)
    if kind.needs_mass and mass is None:
        raise SceneError(f"analysis.kind {analysis.kind} with rods of different masses: give "
                         "every rod the same mass per length and rotary inertia (cellwise "
                         "inertia is not available yet)")
    if analysis.kind == "modal":
        from rodfem.modal import compiled_mass_form
        compiled_mass_form(model, mass)
    t2 = time.perf_counter()
    built = BuiltRod(scene, model, problem, supports, pts, ax,
                     sections[0].source if len(sections) == 1
                     else "; ".join(sorted({s.source for s in sections})),
                     {"section": t1 - t0, "build": t2 - t1}, sections[0])
    built.structure = structure
    built.model_name = model_name
    built.section = dataclasses.replace(sections[0], mass_matrix=mass)
    return built


def structure_mass(sections):
    """The 6x6 mass matrix shared by every rod (None if a rod has none, or if they differ)."""
    mats = [s.mass_matrix for s in sections]
    if any(m is None for m in mats):
        return None
    if any(not np.allclose(m, mats[0], rtol=1e-14, atol=0) for m in mats[1:]):
        return None
    return mats[0]


class RodOrStructureBuilder:
    """The builder of ``model: cosserat`` / ``kirchhoff`` scenes: a structure (``rods``, or a
    rod with corners) here, one rod by :class:`rodfem.build.RodBuilder` (a ``points`` rod
    with a corner and without ``corners: true`` is refused, naming the corner)."""

    def __init__(self, model_name: str):
        from rodfem.build import RodBuilder
        self.model_name = model_name
        self.rod_builder = RodBuilder(model_name)

    def build(self, scene, ctx) -> BuiltRod:
        scene = parse_scene(scene)
        if needs_structure(scene):
            return build_structure(self.model_name, scene, ctx)
        check_corners(scene.rod, "rod")
        return self.rod_builder.build(scene, ctx)
