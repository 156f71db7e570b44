"""OUT: the results of a scene, one model for the rods and the 3D solid.

Every key that ``rodfem run SCENE --json OUT`` writes is declared here, once; the rod analyses
(:mod:`rodfem.analyses`) and the 3D solid (:mod:`rodfem.solid.scene`) fill the same dataclasses
and :func:`serialize` writes them, so the two cannot drift. ``python -m rodfem schema --out``
prints the JSON Schema of OUT.

Where the rod and the solid used to differ (before this model), both now write every key
either had, with one meaning each:

* ``failure``: ``reason``, ``iterations``, ``residuals``, ``load_factor``, ``message`` (the
  solid's older names ``load_factor_reached``, ``newton_iterations``, ``residual_norms`` stay
  as equal aliases);
* modes: ``frequency_hz``, ``omega``, ``kind``, ``s``, ``displacement``, ``rotation`` (scaled so
  that the largest displacement component is +1) and ``stations``, ``centerline_displacement``,
  ``centerline_rotation`` (mass-normalised, phi^T M phi = 1);
* ``resultants`` (columns along s) and ``section_resultants`` (one record per point);
* ``tip.centerline_position``, ``steps[*].linear_iterations``, ``stations``, ``timings``,
  ``ranks`` and ``analysis`` in both.

A field whose value is None is left out of OUT unless the field says it is written as null
(``limit_load_factor``: null when the path did not turn).
"""

from __future__ import annotations

import dataclasses
from typing import Any

from crosssections.schema.core import Schema, json_schema, key, schema_class, to_data

__all__ = ["SectionAxes", "TipState", "StepRecord", "Reaction", "Failure", "Resultants",
           "SectionResultant", "ModeShape", "Buckling", "CampbellPoint", "RodOut", "JointOut",
           "JointEndOut", "TipEstimate", "EstimateEach", "EstimateMesh", "ErrorEstimate",
           "AccuracyLevel", "Accuracy", "Out", "serialize", "plain", "out_json_schema"]

Vec3 = tuple[float, float, float]
Mat3 = tuple[Vec3, Vec3, Vec3]


def _null(default=None, **kw):
    """A key written as null when its value is None."""
    f = key(default, **kw)
    f.metadata = {**f.metadata, "keep_none": True}
    return f


@schema_class
class TipState(Schema):
    """The state at a point of the centreline (``tip``: s = L)."""

    s: float = key(doc="arc length", unit="length")
    position: Vec3 = key(doc="current position (the solid: end-face centroid + mean "
                         "displacement)", unit="length")
    displacement: Vec3 = key(doc="displacement (the solid: mean over the face)", unit="length")
    rotation: Mat3 = key(doc="P = Lambda Lambda0^T (source 001 (6.1)), the identity in the "
                         "reference state (the solid: the face's best-fit rotation)")
    directors: Mat3 = key(doc="Lambda: columns d1, d2, d3")
    centerline_position: Vec3 | None = key(None, doc="the centreline point carried by the "
                                           "section's motion (equals position on the rod)",
                                           unit="length")


@schema_class
class StepRecord(Schema):
    """One converged step."""

    load_factor: float = key(doc="load factor reached")
    newton_iterations: int = key(doc="Newton iterations of the step")
    tip: TipState | None = key(None, doc="the tip after the step")
    linear_iterations: int | None = key(None, doc="linear (Krylov) iterations of the step")
    residuals: tuple[float, ...] | None = key(None, doc="residual norms of the step's Newton "
                                              "iterations")
    stable: bool | None = key(None, doc="the state is stable: the symmetric part of the "
                              "tangent is positive on the admissible variations (its inertia; "
                              "rodfem.sanity)")
    negative_eigenvalues: int | None = key(None, doc="negative eigenvalues of the tangent's "
                                           "symmetric part (a stable mixed form has one per "
                                           "free multiplier dof)")
    flow_speed_factor: float | None = key(None, doc="a flow (fluid drag, towed body): the "
                                          "fraction of the flow's velocity (the load factor is "
                                          "1: still water came first)")
    bending_factor: float | None = key(None, doc="a stiffened start (`analysis.stiff_start`): "
                                       "the factor on the bending stiffness while it is "
                                       "released to 1 (at load factor 1)")
    rods: dict[str, TipState] | None = key(None, doc="scenes with `rods`: the end (s = L) of "
                                           "each rod after the step")


@schema_class
class Reaction(Schema):
    """What a support exerts on the rod (spatial components)."""

    at: str = key(doc="the support's label")
    s: float = key(doc="arc length", unit="length")
    force: Vec3 = key(doc="force", unit="force")
    moment: Vec3 = key(doc="moment about the support point", unit="force*length")
    bimoment: float | None = key(None, doc="restrained warping: -B at the start, +B at the "
                                 "end, zero where warping is free", unit="force*length^2")
    warping: str | None = key(None, doc="restrained warping: `fixed` or `free`")


@schema_class
class Failure(Schema):
    """The failed attempt of a solve that did not converge."""

    reason: str = key(doc="PETSc's converged reason name (e.g. DIVERGED_MAX_IT)")
    iterations: int = key(doc="Newton iterations of the failed attempt")
    residuals: tuple[float, ...] = key(doc="residual norms of the failed attempt")
    load_factor: float = key(doc="the last converged load factor (the state kept)")
    message: str = key("", doc="what happened, in words")
    load_factor_reached: float | None = key(None, doc="alias of load_factor")
    newton_iterations: int | None = key(None, doc="alias of iterations")
    residual_norms: tuple[float, ...] | None = key(None, doc="alias of residuals")

    def __post_init__(self):
        object.__setattr__(self, "load_factor_reached", self.load_factor)
        object.__setattr__(self, "newton_iterations", self.iterations)
        object.__setattr__(self, "residual_norms", tuple(self.residuals))


@schema_class
class Resultants(Schema):
    """Contact force and moment along the rod (source 001 (6.26)), sorted by arc length."""

    s: tuple[float, ...] = key(doc="arc lengths", unit="length")
    position: tuple[Vec3, ...] = key(doc="current positions", unit="length")
    force: tuple[Vec3, ...] = key(doc="contact force n (spatial)", unit="force")
    moment: tuple[Vec3, ...] = key(doc="contact moment m (spatial)", unit="force*length")
    force_section: tuple[Vec3, ...] = key(doc="n . d_i: shear 1, shear 2, axial",
                                          unit="force")
    moment_section: tuple[Vec3, ...] = key(doc="m . d_i: bending 1, bending 2, torsion",
                                           unit="force*length")
    bimoment: tuple[float, ...] | None = key(None, doc="restrained warping: B = EGamma alpha'")
    warping_torque: tuple[float, ...] | None = key(None, doc="restrained warping: T_w = -B'")
    warping_amplitude: tuple[float, ...] | None = key(None, doc="restrained warping: alpha")


@schema_class
class SectionResultant(Schema):
    """The force and moment that the part beyond a point exerts on the part before it."""

    s: float = key(doc="arc length", unit="length")
    force: Vec3 = key(doc="force (spatial)", unit="force")
    moment: Vec3 = key(doc="moment about the current centreline point", unit="force*length")
    force_section_axes: Vec3 = key(doc="the force in the current directors", unit="force")
    moment_section_axes: Vec3 = key(doc="the moment in the current directors",
                                    unit="force*length")


@schema_class
class ModeShape(Schema):
    """A natural mode (modal) or a buckling mode."""

    s: tuple[float, ...] = key(doc="arc lengths of the nodes (rod) or stations (solid)")
    displacement: tuple[Vec3, ...] = key(doc="displacement, scaled so that the largest "
                                         "component is +1 (the rotation's if none)")
    rotation: tuple[Vec3, ...] = key(doc="rotation (parameters on the rod, the best-fit "
                                     "rotation vector on the solid), same scale")
    frequency_hz: float | None = key(None, doc="modal: frequency (1/time unit)")
    omega: float | None = key(None, doc="modal: angular frequency")
    kind: str | None = key(None, doc="modal: `bending_about_d1`, `bending_about_d2`, `axial` "
                           "or `torsion` (the dominant part), `rigid_body` (a free rod's six "
                           "rigid motions, first)")
    load_factor: float | None = key(None, doc="buckling: the critical load factor")
    stations: tuple[float, ...] | None = key(None, doc="modal: the same arc lengths")
    centerline_displacement: tuple[Vec3, ...] | None = key(
        None, doc="modal: the displacement, mass-normalised (phi^T M phi = 1)")
    centerline_rotation: tuple[Vec3, ...] | None = key(
        None, doc="modal: the rotation, mass-normalised")


@schema_class
class Buckling(Schema):
    """Linearised buckling about a loaded state."""

    critical_load_factors: tuple[float, ...] = key(doc="ascending positive critical factors")
    modes: tuple[ModeShape, ...] = key(doc="buckling modes")
    reference_load_factor: float = key(doc="the state the buckling analysis linearised about")
    iterations: tuple[float, ...] = key(doc="`refine`: the critical factor of each iteration")


@schema_class
class CampbellPoint(Schema):
    """The tracked modes at one speed of a Campbell sweep (rotating-frame frequencies)."""

    rpm: float = key(doc="the speed", unit="1/minute")
    frequencies_hz: tuple[float, ...] = key(doc="frequency of each tracked mode, in the order "
                                            "of `labels` (the same at every speed)")
    labels: tuple[str, ...] = key(doc="the tracked modes' names, from their shapes at the "
                                  "first speed (kind and rank, e.g. `bending_about_d1 1`)")
    mac: tuple[float, ...] = key((), doc="the modal assurance criterion of each tracked mode "
                                 "against its shape at the previous speed (1 at the first)")
    kinds: tuple[str, ...] = key((), doc="each tracked mode's kind at this speed (its dominant "
                                 "kinetic-energy part)")
    steady_tip: Vec3 | None = key(None, doc="the tip's steady-state position at this speed",
                                  unit="length")
    growth_rates: tuple[float, ...] = key((), doc="Re(lambda) > 0 found at this speed: the "
                                          "steady state is not stable there (empty: stable)",
                                          unit="1/time")


@schema_class
class TipPose(Schema):
    """Position and rotation of the tip."""

    position: Vec3 = key(doc="position", unit="length")
    rotation: Mat3 = key(doc="P = Lambda Lambda0^T")


@schema_class
class Energies(Schema):
    """Energies of the rod (MPI-reduced)."""

    kinetic: float = key(doc="kinetic energy", unit="force*length")
    strain: float = key(doc="strain energy", unit="force*length")
    external_work: float = key(doc="work done by the loads and moving supports since t = 0",
                               unit="force*length")
    total: float = key(doc="kinetic + strain - external work", unit="force*length")


@schema_class
class Momenta(Schema):
    """Linear and angular momentum of the rod (angular about the origin, MPI-reduced)."""

    linear: Vec3 = key(doc="linear momentum", unit="force*time")
    angular: Vec3 = key(doc="angular momentum about the origin", unit="force*length*time")


@schema_class
class HistoryRecord(Schema):
    """One record of a dynamic run (every `output_every` steps)."""

    t: float = key(doc="time", unit="time")
    tip: TipPose = key(doc="the tip (scenes with `rods`: the end of the last rod)")
    energy: Energies = key(doc="energies")
    momentum: Momenta = key(doc="momenta")
    rods: dict[str, TipPose] | None = key(None, doc="scenes with `rods`: the end of each rod")


@schema_class
class SectionAxes(Schema):
    """The section's axes at the start of the rod (global components): s1 = d1, s2 = d2."""

    d1: Vec3 = key(doc="the section's first axis s1")
    d2: Vec3 = key(doc="the section's second axis s2 (the drawn 'up' of a section)")
    d3: Vec3 = key(doc="the rod's tangent")


@schema_class
class RodOut(Schema):
    """One rod of a structure (OUT `rods`): the single rod's keys, for that rod alone, by its
    own arc length."""

    length: float = key(doc="reference length", unit="length")
    elements: int = key(doc="its elements")
    tip: TipState = key(doc="the state at its end (s = L)")
    start: TipState = key(doc="the state at its start (s = 0)")
    centerline: tuple[Vec3, ...] = key(doc="positions of its nodes, by arc length",
                                       unit="length")
    centerline_s: tuple[float, ...] = key(doc="their arc lengths", unit="length")
    centerline_rotations: tuple[Mat3, ...] = key(doc="P = Lambda Lambda0^T at the same nodes")
    section_axes: SectionAxes = key(doc="its section axes at its start")
    reactions: tuple[Reaction, ...] = key((), doc="the supports on this rod (`s` its arc "
                                          "length)")
    resultants: Resultants | None = key(None, doc="contact force and moment along it")
    section_resultants: tuple[SectionResultant, ...] | None = key(None, doc="the same, one "
                                                                  "record per point")
    section_source: str = key("", doc="where its section came from")
    law: str = key("", doc="its section law")


@schema_class
class JointEndOut(Schema):
    """What a joint does to one rod it connects."""

    rod: str = key(doc="the rod's name")
    s: float = key(doc="the arc length on that rod", unit="length")
    force: Vec3 = key(doc="force the joint exerts on the rod (spatial)", unit="force")
    moment: Vec3 = key(doc="moment the joint exerts on the rod, about the joint",
                       unit="force*length")


@schema_class
class JointOut(Schema):
    """A joint of a structure (OUT `joints`): the rods' equilibrium at it. The forces on the
    rods sum to the point load applied at the joint plus any support reaction there."""

    label: str = key(doc="the joint's label")
    kind: str = key(doc="`rigid`, `hinge` or `ball`")
    position: Vec3 = key(doc="current position", unit="length")
    displacement: Vec3 = key(doc="displacement", unit="length")
    rods: tuple[JointEndOut, ...] = key(doc="per connected rod")
    axis: Vec3 | None = key(None, doc="hinge: the current axis")
    relative_rotation_deg: float | None = key(None, doc="hinge and ball: the angle of the "
                                              "relative rotation of the first two rods since "
                                              "the reference configuration", unit="degree")


@schema_class
class TipEstimate(Schema):
    """Estimated relative errors of the tip (``error_estimate.tip``)."""

    position: float = key(doc="|error of tip.position| / |tip.displacement| (the largest "
                          "displacement along the rod when the tip does not move)")
    rotation: float = key(doc="angle of the rotation error of tip.rotation / its rotation angle "
                          "(or |tip.displacement| / L when the tip does not turn)")


@schema_class
class EstimateEach(Schema):
    """Per-entry estimates of the listed quantities (``error_estimate.each``)."""

    frequencies_hz: tuple[float, ...] | None = key(None, doc="|error of f_i| / f_i, per mode")
    critical_load_factors: tuple[float, ...] | None = key(None, doc="|error| / factor, per "
                                                          "factor")


@schema_class
class EstimateMesh(Schema):
    """A discretisation the estimate solved (``error_estimate.meshes[*]``)."""

    dofs: int = key(doc="degrees of freedom")
    time: float = key(doc="seconds of that solve (the whole run of that mesh)", unit="time")
    elements: int | None = key(None, doc="rod: elements (a structure: over all its rods)")
    degree: int | None = key(None, doc="polynomial degree")
    size: float | None = key(None, doc="solid: in-plane mesh size", unit="length")
    axial_size: float | None = key(None, doc="solid: layer thickness", unit="length")


@schema_class
class ErrorEstimate(Schema):
    """Estimated discretisation errors of this run's results, relative, mirroring their keys
    (``error_estimate``; rodfem.accuracy)."""

    max: float = key(doc="the largest of the estimates below (what `accuracy` compares with "
                     "its tolerance)")
    method: str = key(doc="`h/2` (rod: the same degree on twice the elements, Richardson with "
                      "rate 2 degree) or `richardson` (solid: three meshes, observed order)")
    tip: TipEstimate | None = key(None, doc="of `tip.position` and `tip.rotation`")
    reactions: float | None = key(None, doc="of `reactions` (forces relative to the largest "
                                  "reaction force, moments to the largest reaction moment; "
                                  "each at least the other over the rod's length)")
    frequencies_hz: float | None = key(None, doc="|error of the frequencies| / |frequencies| "
                                       "(vector norms over the modes)")
    critical_load_factors: float | None = key(None, doc="|error of buckling."
                                              "critical_load_factors| / |factors|")
    limit_load_factor: float | None = key(None, doc="arc length: of `limit_load_factor`")
    rods: dict | None = key(None, doc="a structure (`rods:`): of each rod's `rods.NAME.tip`, "
                            "{NAME: {position, rotation}} (positions relative to the rod's tip "
                            "displacement, or the structure's largest displacement for a tip "
                            "that does not move)")
    each: EstimateEach | None = key(None, doc="per-mode / per-factor estimates")
    order: dict | None = key(None, doc="solid: the convergence order observed per quantity "
                             "(used in Richardson's extrapolation)")
    factor: float | None = key(None, doc="rod: the Richardson factor 2^r / (2^r - 1), r = 2 "
                               "degree, applied to the differences")
    meshes: tuple[EstimateMesh, ...] = key((), doc="the other discretisations solved for the "
                                           "estimate (not this run's)")
    time: float = key(0.0, doc="seconds spent on the estimate's extra solves", unit="time")
    note: str = key("", doc="what was not estimated and why")


@schema_class
class AccuracyLevel(Schema):
    """One discretisation of the refinement (``accuracy.levels[*]``)."""

    dofs: int = key(doc="degrees of freedom")
    time: float = key(doc="seconds of this level's solve", unit="time")
    estimate: float | None = _null(doc="the largest error estimate at this level (null: not "
                                   "yet estimated, the solid's first two levels)")
    elements: int | None = key(None, doc="rod: elements (a structure: over all its rods)")
    degree: int | None = key(None, doc="polynomial degree")
    size: float | None = key(None, doc="solid: in-plane mesh size",
                             unit="length")
    axial_size: float | None = key(None, doc="solid: layer thickness away from the ends",
                                   unit="length")


@schema_class
class Accuracy(Schema):
    """Accuracy on demand (``rod.accuracy``, ``rods[*].accuracy`` / ``solid.accuracy``): the
    refinement that reached the tolerance."""

    tol: float = key(doc="the relative tolerance asked for")
    reached: bool = key(doc="the reported results have an error estimate below `tol`")
    levels: tuple[AccuracyLevel, ...] = key(doc="the discretisations solved, coarse to fine")
    strategy: str = key(doc="how the mesh was refined")
    time: float = key(doc="seconds of all levels", unit="time")
    message: str = key("", doc="why the tolerance was not reached")


@schema_class
class Out(Schema):
    """The results of a scene (``--json OUT``)."""

    __schema_root__ = "OUT"
    __schema_extra__ = "extra"  # analysis-specific keys (e.g. a registered kind's) are kept

    converged: bool = key(doc="load factor 1 (or the eigen-analysis) was reached")
    model: str = key("", doc="the model used: `cosserat`, `kirchhoff`, `solid`")
    analysis: str = key("", doc="the analysis kind")
    message: str = key("", doc="why not converged, or a note")
    reason: str | None = key(None, doc="the last solve's converged reason")
    load_factor: float | None = key(None, doc="last converged load factor")
    steps: tuple[StepRecord, ...] = key((), doc="one entry per converged step")
    newton_iterations: int | None = key(None, doc="total Newton iterations (failed attempts "
                                        "included)")
    step_cuts: int | None = key(None, doc="failed (cut) attempts")
    limit_load_factor: float | None = _null(doc="arc length: the first maximum of the load "
                                            "factor along the path, null if it did not turn")
    failure: Failure | None = key(None, doc="the failed attempt, when not converged")
    warnings: tuple[str, ...] = key((), doc="answers outside the model's range, unstable "
                                    "states, ... (also printed)")
    stable: bool | None = key(None, doc="static: the final state is stable (rodfem.sanity)")
    section_axes: SectionAxes | None = key(None, doc="the section axes at the start")
    tip: TipState | None = key(None, doc="the state at s = L")
    centerline: tuple[Vec3, ...] | None = key(None, doc="positions of the nodes (rod) or "
                                              "stations (solid), sorted by arc length")
    centerline_s: tuple[float, ...] | None = key(None, doc="their arc lengths")
    centerline_rotations: tuple[Mat3, ...] | None = key(None, doc="P at the same points")
    stations: tuple[float, ...] | None = key(None, doc="the arc lengths where the solid reports "
                                             "(the rod: its nodes)")
    reactions: tuple[Reaction, ...] | None = key(None, doc="per support")
    resultants: Resultants | None = key(None, doc="contact force and moment along the rod")
    section_resultants: tuple[SectionResultant, ...] | None = key(
        None, doc="the same, one record per point")
    rods: dict[str, RodOut] | None = key(None, doc="scenes with `rods`: each rod's state, "
                                         "reactions and resultants, by its own arc length")
    joints: tuple[JointOut, ...] | None = key(None, doc="scenes with `rods`: the joints and "
                                              "the forces they exert on the rods")
    buckling: Buckling | None = key(None, doc="buckling analysis")
    frequencies_hz: tuple[float, ...] | None = key(None, doc="modal: ascending frequencies")
    modes: tuple[ModeShape, ...] | None = key(None, doc="modal: mode shapes")
    campbell: tuple[CampbellPoint, ...] | None = key(None, doc="campbell: the tracked modes at "
                                                     "each speed")
    frame: dict | None = key(None, doc="rotating frame: `angular_velocity`, `origin`, `axis`, "
                             "`rpm` (modal: the frequencies are those seen in the frame)")
    elements: int | None = key(None, doc="rod elements")
    degree: int | None = key(None, doc="polynomial degree")
    dofs: int | None = key(None, doc="degrees of freedom")
    ranks: int | None = key(None, doc="MPI ranks")
    rotation: str | None = key(None, doc="rod: rotation parametrisation")
    law: str | None = key(None, doc="rod: section law")
    section_source: str | None = key(None, doc="rod: where the section came from")
    planar: bool | None = key(None, doc="rod: the planar model was used")
    planar_note: str | None = key(None, doc="rod: a sentence saying so")
    warping: dict | None = key(None, doc="rod: restrained warping summary (`on`, `model`, "
                               "`section`, `open_section`, `auto_ratio`, `supports`)")
    solid: dict | None = key(None, doc="solid: the settings used")
    units: Any = key(None, doc="the scene's `units` (labels of the numbers)")
    t: float | None = key(None, doc="dynamic: the time reached", unit="time")
    time_steps: int | None = key(None, doc="dynamic: converged time steps")
    scheme: dict | None = key(None, doc="dynamic: the scheme and its parameters")
    history: tuple[HistoryRecord, ...] | None = key(None, doc="dynamic: the records")
    error_estimate: ErrorEstimate | None = key(None, doc="estimated relative discretisation "
                                               "errors of the results, mirroring their keys "
                                               "(rodfem.accuracy)")
    accuracy: Accuracy | None = key(None, doc="the refinement of `rod.accuracy` (a structure: "
                                    "`rods[*].accuracy`) / `solid.accuracy`")
    files: dict = key(default_factory=dict, doc="paths written")
    timings: dict | None = key(None, doc="seconds per phase")
    wall_time: float | None = key(None, doc="seconds, the whole run in the process")
    extra: dict = key(default_factory=dict, doc="analysis-specific keys (written at the top "
                      "level)")


def serialize(out: Out | dict) -> dict:
    """OUT as plain JSON data: None-valued fields left out (unless written as null), ``extra``
    merged into the top level."""
    if isinstance(out, dict):
        return out
    data = _plain(out)
    data.update(to_data(out.extra))
    data.pop("extra", None)
    return data


def plain(obj: Any) -> Any:
    """A value of these dataclasses as plain JSON data (None-valued fields left out unless
    written as null)."""
    return _plain(obj)


def _plain(obj: Any) -> Any:
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        res = {}
        for f in dataclasses.fields(obj):
            if f.name.startswith("_"):
                continue
            v = getattr(obj, f.name)
            if v is None and not f.metadata.get("keep_none"):
                continue
            res[f.name] = _plain(v)
        return res
    return to_data(obj) if not isinstance(obj, list | tuple) else [_plain(x) for x in obj]


def out_json_schema() -> dict:
    """The JSON Schema (draft 2020-12) of OUT."""
    return json_schema(Out, title="rodfem OUT", id_="https://rodfem.org/schema/out.json")
