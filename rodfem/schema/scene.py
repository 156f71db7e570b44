"""The scene: one problem in one YAML/JSON file, as frozen typed values.

Every key a scene may hold is declared here, once, with its type, default, range, unit and
meaning; :func:`rodfem.schema.parse_scene` checks a file against it (one error naming the key
path, what is wrong and the fix), ``python -m rodfem schema`` prints its JSON Schema and the
docs' reference tables are generated from it. The rod models and the 3D solid read the same
parsed :class:`Scene`, so "one file runs both ways" holds by construction.

Only what can be checked from the file alone is checked here (types, ranges, combinations of
keys). What needs the geometry or the section (a point that is not on the rod, a stiffness that
is not positive definite) is checked by the builders, which add the key path to the physical
error (:func:`rodfem.schema.keypath`).

The parts are declared by topic: :mod:`rodfem.schema.rod` (value types, centrelines, `rod`),
:mod:`rodfem.schema.sections` (`section`), :mod:`rodfem.schema.loads` (`supports`, `loads`),
:mod:`rodfem.schema.analyses` (`analysis`, `frame`); this module holds the structures of several
rods (`rods`, `joints`), `output`, `solver`, `solid` and the :class:`Scene` with its checks of
combinations, and re-exports every part (``rodfem.schema.scene.X`` for any of them).
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from crosssections.schema.core import Invalid, Schema, key, schema_class
from crosssections.units import Units
from rodfem.schema.analyses import (
    BucklingAnalysis,
    CampbellAnalysis,
    DampingBlock,
    DynamicAnalysis,
    DynamicInitial,
    FrameBlock,
    ModalAnalysis,
    StaticAnalysis,
)
from rodfem.schema.loads import (
    BodyBlock,
    BodyLoad,
    DistributedLoad,
    FluidBlock,
    FluidLoad,
    GravityLoad,
    Load,
    PointLoad,
    PressureLoad,
    Profile,
    Support,
)
from rodfem.schema.registry import ANALYSIS_TYPES, MODEL_NAMES
from rodfem.schema.rod import (
    _END,
    DOFS,
    ArcLine,
    At,
    Centerline,
    Dof,
    HelixLine,
    History,
    Matrix6,
    PointsLine,
    RodBlock,
    RodPoint,
    StraightLine,
    Vec2,
    Vec3,
)
from rodfem.schema.sections import (
    SectionBlock,
    SectionFile,
    SectionMatrix,
    SectionNonlinear,
    SectionNumbers,
    SectionSpec,
    SectionStation,
    SectionStations,
)

__all__ = [
    "Vec2", "Vec3", "Matrix6", "At", "DOFS",
    "StraightLine", "ArcLine", "HelixLine", "PointsLine", "Centerline", "RodBlock",
    "SectionNumbers", "SectionMatrix", "SectionFile", "SectionSpec", "SectionNonlinear",
    "SectionStation", "SectionStations", "SectionBlock", "Support", "PointLoad", "DistributedLoad",
    "GravityLoad", "PressureLoad", "FluidBlock", "FluidLoad", "BodyBlock", "BodyLoad", "Load",
    "StaticAnalysis", "BucklingAnalysis", "ModalAnalysis", "DynamicAnalysis", "CampbellAnalysis",
    "FrameBlock", "OutputBlock", "SolverBlock",
    "SolidBlock", "Scene", "LINE_SEARCHES", "RodPoint", "RodsEntry", "Joint", "JointEnd",
    "DynamicInitial", "DampingBlock", "Profile", "Dof", "History",
]

# -- structures of several rods ---------------------------------------------------------------
@schema_class(kw_only=True)
class RodsEntry(RodBlock):
    """One rod of a structure: the keys of `rod`, its name, and its own section and model."""

    __schema_name__ = "rods entry"

    name: str = key(doc="the rod's name (supports, loads, joints and OUT `rods` refer to it)",
                    pattern=r"^[^\s]+$")
    section: SectionBlock | None = key(None, doc="this rod's cross-section (as the scene's "
                                       "`section`)", default_doc="the scene's `section`")
    model: Literal["cosserat", "kirchhoff"] | None = key(
        None, doc="`cosserat` or `kirchhoff` (every rod of a structure takes the same model)",
        default_doc="the scene's `model`")


#: one end of a joint: [rod name, start | end | arc length]
JointEnd = tuple[str, _END | float]


@schema_class
class Joint(Schema):
    """Rods meeting at one point: rigidly, through a hinge, or through a ball joint."""

    __schema_name__ = "joint"

    connect: tuple[JointEnd, ...] = key(min_items=2, doc="the rods' points that meet: [[rodA, "
                                        "end], [rodB, start], ...] (`start`, `end` or an arc "
                                        "length); they must coincide")
    kind: Literal["rigid", "hinge", "ball"] = key(
        "rigid", doc="`rigid` (translations and rotations continuous), `hinge` (the rods turn "
        "freely about `axis` relative to each other), `ball` (the rods turn freely)")
    axis: Vec3 | None = key(None, doc="hinge: the axis, global components in the reference "
                            "configuration (it turns with the rods)")
    label: str | None = key(None, doc="name used in OUT", default_doc="`joint` and the index")

    def __check__(self):
        if self.kind == "hinge" and self.axis is None:
            raise Invalid("axis", "is missing: a hinge turns about an axis [ax, ay, az]")
        if self.kind != "hinge" and self.axis is not None:
            raise Invalid("axis", f"is a key of kind: hinge, not of kind: {self.kind}")
        if self.axis is not None and not any(self.axis):
            raise Invalid("axis", "must not be the zero vector")
        seen = set()
        for i, (name, at) in enumerate(self.connect):
            if (name, at) in seen:
                raise Invalid(f"connect[{i}]", f"repeats [{name}, {at}]")
            seen.add((name, at))


# -- output, solver, solid ----------------------------------------------------------------------
@schema_class
class OutputBlock(Schema):
    """Files to write (relative to `directory`)."""

    png: str | None = key(None, doc="picture of the deformed rod beside the reference, "
                          "coloured by `color_by` (modal and buckling: one panel per mode)")
    plot: str | None = key(None, doc="load factor against the displacement of a point "
                           "(`plot_at`); campbell: the Campbell diagram")
    diagrams: str | None = key(None, doc="N, V, M, T diagrams along the rod (matplotlib)")
    xdmf: str | None = key(None, doc="ParaView time series (XDMF + HDF5): every step (modes as "
                           "steps) with displacement, rotation vector, directors, internal "
                           "forces, moments and strains, at any degree")
    vtx: str | None = key(None, doc="displacement and rotation vector as an ADIOS2 VTX folder "
                          "(.bp)")
    directory: str | None = key(None, doc="folder for these files",
                                default_doc="`--output-dir`, else the scene's folder")
    plot_at: At | None = key(None, doc="the point whose displacement `plot` follows",
                             default_doc="the point of largest displacement")
    color_by: Literal["moment", "torsion", "axial", "shear", "displacement", "none"] = key(
        "moment", doc="what colours the deformed rod in `png`: bending moment magnitude, "
        "torque, axial force, shear force magnitude, displacement magnitude")
    deformation_scale: float | None = key(None, gt=0, doc="factor on the drawn displacements",
                                          default_doc="true scale, or larger to make a small "
                                          "deformation visible (stated on the picture)")


LINE_SEARCHES = ("basic", "bt", "l2", "nleqerr")


@schema_class
class SolverBlock(Schema):
    """Newton settings."""

    rtol: float = key(1e-9, gt=0, lt=1, doc="relative residual tolerance")
    max_it: int = key(30, ge=1, le=10000, doc="Newton iterations per attempt")
    max_cuts: int = key(10, ge=0, le=60, doc="default of `analysis.max_cuts`")
    line_search: str = key("basic", doc="SNES line search: `basic` (full Newton steps), `bt`, "
                           "`l2`, `nleqerr` (PETSc's `cp` is refused)")

    def __check__(self):
        if self.line_search not in LINE_SEARCHES:
            why = (" (PETSc's cp minimises a merit function that dead and follower moments do "
                   "not have, and stops on wrong states)") if self.line_search == "cp" else ""
            raise Invalid("line_search", f"must be one of {', '.join(LINE_SEARCHES)}, got "
                          f"{self.line_search!r}{why}")


@schema_class
class SolidBlock(Schema):
    """The 3D discretisation of `model: solid`."""

    size: float | None = key(None, gt=0, doc="in-plane mesh size", unit="length",
                             default_doc="max(A / P, D / 20)")
    axial_size: float | None = key(None, gt=0, doc="thickness of the mesh layers along the "
                                   "centreline away from the ends", unit="length",
                                   default_doc="max(2 size, D / 4)")
    order: int = key(2, ge=1, le=2, doc="gmsh geometry order = displacement degree")
    law: Literal["linear", "svk", "neo_hookean"] = key(
        "linear", doc="`linear`, `svk` (St Venant-Kirchhoff), `neo_hookean`")
    solver: Literal["auto", "direct", "iterative"] = key(
        "auto", doc="`direct` (MUMPS LU), `iterative` (CG/GMRES + AMG) or `auto`: direct below "
        "`rodfem.solid.runs.ITERATIVE_FROM` dofs, iterative from there (measured: "
        "benchmarks/solid.py)")
    pc: Literal["gamg", "hypre"] = key("gamg", doc="iterative only: `gamg` or `hypre`")
    ksp_rtol: float = key(1e-10, gt=0, lt=1, doc="iterative only: Krylov tolerance")
    stations: int | tuple[float, ...] | None = key(
        None, doc="where OUT reports the centreline: an integer (equispaced) or arc lengths",
        default_doc="the rod's nodes")
    clamp: Literal["full", "mean"] = key(
        "full", doc="`full`: u = 0 on the face; `mean`: Saint-Venant's weak clamp")
    quadrature_degree: int | None = key(None, ge=1, le=20, doc="of the energy",
                                        default_doc="the law's")
    newton_rtol: float | None = key(None, gt=0, lt=1, doc="Newton: relative residual reduction",
                                    default_doc="`solver.rtol`, else 1e-9")
    max_newton_iterations: int | None = key(None, ge=0, doc="per load step",
                                            default_doc="`solver.max_it`, else 30")
    max_step_cuts: int | None = key(None, ge=0, le=60, doc="consecutive halvings of a failed "
                                    "load step", default_doc="`solver.max_cuts`, else 8")
    error_estimate: bool = key(
        True, doc="estimate the discretisation error of the results from two coarser meshes "
        "(sizes x 1.5, x 2.25) and Richardson's extrapolation with the observed order (OUT "
        "`error_estimate`); `false` skips those solves")
    accuracy: float | None = key(
        None, gt=0, lt=1, doc="relative tolerance: refine the mesh (graded towards the ends) "
        "until every error estimate is below it; OUT `accuracy` lists the levels",
        default_doc="1e-3 when `size` is not given; with `size` the mesh of `size` (no "
        "refinement)")
    grading: float | None = key(
        None, ge=1, le=16, doc="g > 1: graded layers along the axis, g times thinner than the "
        "in-plane size at both ends (the clamp, the load), each next 1.5 times thicker up to "
        "`axial_size`; 1: layers as thick as the in-plane size within one section depth of the "
        "ends", default_doc="4 in the `accuracy` refinement of the default mesh (no `size`), "
        "else 1")
    edge_grading: float | None = key(
        None, ge=1, le=8, doc="b > 1: the in-plane size falls to size / b at the section's "
        "boundary (over a third of the section's depth), where the edges of a full clamp are "
        "singular", default_doc="2 when an `accuracy` below 1e-3 refines the default mesh "
        "next to a full clamp of a material with Poisson coupling, else 1")

    def __check__(self):
        if self.accuracy is not None and not self.error_estimate:
            raise Invalid("accuracy", "refines until the error estimate is below it: it needs "
                          "error_estimate (remove error_estimate: false)")
        if self.clamp == "mean" and self.law != "linear":
            raise Invalid("clamp", "mean needs law: linear (use the full clamp with svk or "
                          "neo_hookean)")
        st = self.stations
        if isinstance(st, int) and st < 2:
            raise Invalid("stations", "must be at least 2")


# -- the scene ----------------------------------------------------------------------------------
@schema_class
class Scene(Schema):
    """One problem: a rod (or the same beam as a 3D solid), its section, supports, loads and
    the analysis."""

    __schema_root__ = "scene"

    rod: RodBlock | None = key(None, doc="centreline, section orientation, mesh (one rod; "
                               "or `rods`)")
    rods: tuple[RodsEntry, ...] | None = key(
        None, min_items=1, doc="a structure of several rods, each with a `name`, the keys of "
        "`rod` and its own `section` (instead of `rod`)")
    joints: tuple[Joint, ...] = key((), doc="with `rods`: where rods meet (rigid, hinge or "
                                    "ball)")
    section: SectionBlock | None = key(None, doc="cross-section stiffness: numbers, "
                                       "`stiffness`, `file`, `spec` or `law: nonlinear` (with "
                                       "`rods`: the default of each rod's `section`)",
                                       default_doc="required with `rod`")
    model: Annotated[str, MODEL_NAMES] = key(
        "cosserat", doc="`cosserat` (extension, shear, bending, torsion; source 001), "
        "`kirchhoff` (unshearable, mixed form; sources 000, 002) or `solid` (the same beam as "
        "a 3D solid)")
    supports: tuple[Support, ...] = key((), doc="kinematic conditions; at least one, except "
                                        "for a free rod's modes (modal) and dynamics")
    loads: tuple[Load, ...] = key((), doc="point, distributed, gravity, pressure, fluid and "
                                  "towed-body loads (scaled by the load factor; a flow is "
                                  "reached after the others, from still water)")
    analysis: Annotated[Any, ANALYSIS_TYPES] = key(
        default_factory=StaticAnalysis, doc="`static` (default), `buckling`, `modal`, ...")
    frame: FrameBlock | None = key(None, doc="a frame rotating steadily in which the scene "
                                   "is written (centrifugal and Coriolis terms)",
                                   default_doc="inertial")
    output: OutputBlock = key(default_factory=OutputBlock, doc="files to write")
    solver: SolverBlock = key(default_factory=SolverBlock, doc="Newton settings")
    solid: SolidBlock = key(default_factory=SolidBlock, doc="3D settings for `model: solid` "
                            "(accepted by every model, so one file runs both ways)")
    name: str = key("", doc="free text (titles the pictures)")
    description: str = key("", doc="free text")
    units: Units | str | None = key(
        None, doc="the units the numbers are in, e.g. {length: mm, force: N} (labels only: "
        "consistent units in, consistent units out); free text is kept as a note",
        default_doc="consistent units, not named")

    def __check__(self):
        from crosssections.schema.core import given
        kind = getattr(self.analysis, "kind", "")
        self._check_rods()
        if not self.supports and kind not in ("dynamic", "modal"):
            example = ("{at: {rod: NAME, s: start}, clamp: true}" if self.rods
                       else "{at: start, clamp: true}")
            raise Invalid("", f"the rod has no support: add e.g. supports: [{example}] (a free "
                          "rod: analysis kind modal or dynamic)")
        if not self.supports and kind == "modal" and getattr(self.analysis, "load_factor", 0):
            raise Invalid("analysis.load_factor", "a free rod (no supports) has no loaded "
                          "state: its modes are about the reference (load_factor: 0)")
        for name, cls in (("gravity", GravityLoad), ("fluid", FluidLoad)):
            found = [i for i, ld in enumerate(self.loads) if isinstance(ld, cls)]
            if len(found) > 1:
                fix = ("give one gravity: [gx, gy, gz] (the vector sum)" if name == "gravity"
                       else "give one fluid (its velocity, density and coefficients)")
                raise Invalid(f"loads[{found[1]}]", f"is a second {name} load: a scene has one "
                              f"{name} (for the whole rod)", fix)
        fluid = next((ld.fluid for ld in self.loads if isinstance(ld, FluidLoad)), None)
        flow = fluid is not None and any(fluid.velocity) and (fluid.normal_drag
                                                              or fluid.tangential_drag)
        for i, ld in enumerate(self.loads):
            if isinstance(ld, BodyLoad):
                if fluid is None:
                    raise Invalid(f"loads[{i}].body", "is towed through the scene's flow: add "
                                  "loads: [{fluid: {density, velocity: [ux, uy, uz], ...}}]")
                if not any(fluid.velocity):
                    raise Invalid(f"loads[{i}].body", "is towed through the scene's flow, but "
                                  "the fluid's velocity is zero: give fluid.velocity (minus "
                                  "the tow velocity)")
                flow = True
            if isinstance(ld, FluidLoad) and "buoyancy" in given(ld.fluid) and \
                    ld.fluid.buoyancy and not any(isinstance(g, GravityLoad) for g in self.loads):
                raise Invalid(f"loads[{i}].fluid.buoyancy", "needs gravity: add loads: "
                              "[{gravity: [gx, gy, gz]}] (or buoyancy: false)")
        if flow and getattr(self.analysis, "continuation", "load") == "arclength":
            raise Invalid("analysis.continuation", "arclength scales every load by one factor; "
                          "a flow is reached from still water by load stepping (continuation: "
                          "load)")
        if flow and kind != "static":
            raise Invalid("analysis.kind", f"{kind}: a flow (fluid drag, a towed body) is a "
                          "steady load of the static analysis (kind: static)",
                          "in still water give the fluid velocity [0, 0, 0]")
        if kind == "campbell" and self.frame is None:
            raise Invalid("frame", "is needed by analysis.kind campbell (its axis and origin)",
                          "add frame: {axis: [0, 0, 1], origin: [0, 0, 0]}")

    def _check_rods(self) -> None:
        """One of `rod` and `rods`; names unique; sections given; joints and points name rods
        that exist."""
        if self.rod is None and self.rods is None:
            raise Invalid("", "has no rod: give rod: {centerline: ...} or rods: [{name: ..., "
                          "centerline: ...}, ...]")
        if self.rod is not None and self.rods is not None:
            raise Invalid("rods", "is given with rod: give one rod as rod:, or every rod under "
                          "rods:")
        if self.rod is not None:
            if self.section is None:
                raise Invalid("section", "is missing: give the cross-section, e.g. section: "
                              "{EA: ..., GA1: ..., GA2: ..., GJ: ..., EI1: ..., EI2: ...}")
            if self.joints:
                raise Invalid("joints", "connect rods of rods: (this scene has one rod)")
            if isinstance(self.output.plot_at, RodPoint):
                raise Invalid("output.plot_at", f"names rod {self.output.plot_at.rod!r}, but "
                              "this scene has one rod: give start | end | an arc length | "
                              "[x, y, z]")
            for i, ld in enumerate(self.loads):
                if getattr(ld, "rods", None) is not None:
                    raise Invalid(f"loads[{i}].rods", "names rods of rods: (this scene has one "
                                  "rod)")
            for where, items in (("supports", self.supports), ("loads", self.loads)):
                for i, it in enumerate(items):
                    at = getattr(it, "at", None)
                    if isinstance(at, RodPoint):
                        raise Invalid(f"{where}[{i}].at", f"names rod {at.rod!r}, but this "
                                      "scene has one rod: give at: start | end | an arc length "
                                      "| [x, y, z]")
            return
        if self.model == "solid":
            raise Invalid("model", "solid takes one rod (rod:), not a structure of rods: give "
                          "model: cosserat or kirchhoff")
        self._check_structure_loads()
        assert self.rods is not None  # no rod (returned above), so rods (checked first)
        names = [r.name for r in self.rods]
        for i, n in enumerate(names):
            if n in names[:i]:
                raise Invalid(f"rods[{i}].name", f"= {n!r} is the name of rods[{names.index(n)}]: "
                              "rod names must be unique")
        for i, r in enumerate(self.rods):
            if r.section is None and self.section is None:
                raise Invalid(f"rods[{i}].section", f"is missing (rod {r.name!r}): give the rod "
                              "its section, or the scene a section: for every rod")
        for j, jt in enumerate(self.joints):
            for k, (n, _) in enumerate(jt.connect):
                if n not in names:
                    raise Invalid(f"joints[{j}].connect[{k}]", f"names rod {n!r}, which is not "
                                  f"in rods (names: {', '.join(names)})")
        for i, ld in enumerate(self.loads):
            for n in getattr(ld, "rods", None) or ():
                if n not in names:
                    raise Invalid(f"loads[{i}].rods", f"names rod {n!r}, which is not in rods "
                                  f"(names: {', '.join(names)})")
        pa = self.output.plot_at
        if isinstance(pa, RodPoint) and pa.rod not in names:
            raise Invalid("output.plot_at.rod", f"= {pa.rod!r} is not in rods (names: "
                          f"{', '.join(names)})")
        if isinstance(pa, str | int | float):
            raise Invalid("output.plot_at", f"= {pa!r} does not say which rod: give plot_at: "
                          f"{{rod: NAME, s: {pa}}}")
        for where, items in (("supports", self.supports), ("loads", self.loads)):
            for i, it in enumerate(items):
                at = getattr(it, "at", None)
                if isinstance(at, RodPoint) and at.rod not in names:
                    raise Invalid(f"{where}[{i}].at.rod", f"= {at.rod!r} is not in rods "
                                  f"(names: {', '.join(names)})")

    def _check_structure_loads(self) -> None:
        """What a structure of rods does not take yet, refused by name (rather than ignored):
        parts of a rod and tables (`from`, `to`, [[s, f], ...]), offsets of distributed loads,
        pressure, fluid and towed-body loads, rotating frames, sections varying along a rod."""
        one = "a scene with one rod (rod:)"
        for i, ld in enumerate(self.loads):
            if isinstance(ld, PressureLoad | FluidLoad | BodyLoad):
                kind = type(ld).__name__.removesuffix("Load").lower()
                raise Invalid(f"loads[{i}]", f"is a {kind} load: structures of rods do not take "
                              f"it yet (it is for {one})",
                              "pose the problem with one rod, or drop the load")
            if isinstance(ld, DistributedLoad):
                for name, v in (("from", ld.from_), ("to", ld.to), ("offset", ld.offset)):
                    if v is not None:
                        raise Invalid(f"loads[{i}].{name}", f"is for {one}: in a structure "
                                      "of rods a distributed load acts on whole rods (rods: "
                                      "[NAMES])")
                for name in ("distributed", "distributed_moment"):
                    table = getattr(ld, name)
                    if table is not None and table and not isinstance(table[0], int | float):
                        raise Invalid(f"loads[{i}].{name}", f"as a table [[s, f], ...] is "
                                      f"for {one}: in a structure of rods a distributed load is "
                                      "one constant vector [fx, fy, fz] on whole rods")
        if self.frame is not None:
            raise Invalid("frame", f"is for {one}: structures of rods do not take a rotating "
                          "frame yet")
        if isinstance(getattr(self.section, "stations", None), tuple):
            raise Invalid("section.stations", "a section varying along a rod is for "
                          f"{one}; in a structure give each rod its own section")
        tols = [i for i, r in enumerate(self.rods or ()) if r.accuracy is not None]
        off = [j for j, r in enumerate(self.rods or ()) if not r.error_estimate]
        if tols and off:
            raise Invalid(f"rods[{off[0]}].error_estimate", f"is false, but rods[{tols[0]}]."
                          "accuracy refines the whole structure until its error estimate "
                          "(every rod's) is below it", "remove one of the two")
        for i, r in enumerate(self.rods or ()):
            if isinstance(getattr(r.section, "stations", None), tuple):
                raise Invalid(f"rods[{i}].section.stations", "a section varying along a rod is "
                              f"for {one}; in a structure give each rod its own section")
