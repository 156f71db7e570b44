"""Plies, layups and the regions built from them: boxes, tubes and walls with a layup, and
airfoil (blade) sections with skin segments and shear webs.

A layup is a list of plies ``[{material, thickness, angle}, ...]`` stacked from the wall's
outer surface inward, given inline or by the name of an entry of the spec's top-level
``layups``. In each ply, with t the wall tangent along a contour that runs counterclockwise
about d3: axis 1 = cos(a) d3 + sin(a) t, axis 2 = -sin(a) d3 + cos(a) t, axis 3 = d3 x t.

A ``box`` or ``hollow_circle`` with ``layup`` (or a box with ``layups`` per wall) is a layup
region; without one it keeps its filled meaning (:mod:`.spec_shapes`). A ``wall`` is a polyline
with a layup (``layup``, or ``layups`` one per segment), or with ``material`` and ``thickness``.

Checked here: types, signs, which keys go together, the count of per-segment layups and that
the skin segments of an airfoil cover 0 <= x/c <= 1 on both surfaces exactly once. Names of
materials and layups are checked against the spec by :class:`crosssections.schema.spec.Spec`;
what needs the geometry (plies thicker than their wall, a skin thicker than half the airfoil)
by the builders (:mod:`crosssections.layup`, :mod:`crosssections.blade`).
"""

from __future__ import annotations

from typing import Literal

from crosssections.schema.core import Invalid, Schema, constrain, key, schema_class
from crosssections.schema.spec_shapes import DEGREE, LENGTH, BoxOutline, Vec2, _int_code

__all__ = ["Ply", "Plies", "Layup", "BoxWallLayups", "BoxLayupRegion", "HollowCircleLayupRegion",
           "WallRegion", "WallLayupRegion", "AirfoilFile", "AirfoilPoints", "SkinSegment", "Web",
           "AirfoilRegion", "LayupRegion", "WALLS"]

_ORIGIN = (0.0, 0.0)
_LAYUP_DOC = ("plies from the outer surface inward, or the name of an entry of the spec's "
              "`layups`")
_HINTS = {"material": "a layup replaces material and thickness (each ply names its material)",
          "thickness": "a layup replaces material and thickness (the plies give the thickness)",
          "fibre_angle": "the plies give the fibre angles (their `angle_deg`)",
          "fibre_angle_deg": "the plies give the fibre angles (their `angle_deg`)"}


@schema_class
class Ply(Schema):
    """One ply of a layup."""

    material: str = key(doc="name of a material of `materials`")
    thickness: float = key(gt=0, doc="ply thickness", unit=LENGTH)
    angle_deg: float = key(0.0, doc="fibre angle a: axis 1 = cos(a) d3 + sin(a) t, axis 2 = "
                           "-sin(a) d3 + cos(a) t, axis 3 = d3 x t (t: the wall tangent, "
                           "counterclockwise)", unit=DEGREE, aliases=("angle",))
    name: str = key("", doc="label (free text)")


#: plies, outer first; never empty
Plies = constrain(tuple[Ply, ...], min_items=1)
#: a layup inline, or the name of an entry of the spec's ``layups``
Layup = str | Plies

WALLS = ("top", "bottom", "left", "right")
#: a polyline of at least two points
Polyline = constrain(tuple[Vec2, ...], min_items=2)


def _one_layup(region, per: str) -> None:
    if region.layup is not None and region.layups is not None:
        raise Invalid("", "gives both layup and layups", f"give one layup, or {per}")
    if region.layup is None and region.layups is None:
        raise Invalid("", "needs a layup", f"give one layup, or {per}")


@schema_class
class BoxWallLayups(Schema):
    """One layup per wall of a box, each from its outer surface inward."""

    top: Layup = key(doc="the wall at +s2")
    bottom: Layup = key(doc="the wall at -s2")
    left: Layup = key(doc="the wall at -s1")
    right: Layup = key(doc="the wall at +s1")


@schema_class(kw_only=True)
class BoxLayupRegion(BoxOutline):
    """A box whose walls are plies: one `layup`, or `layups` per wall; mitred corners."""

    __schema_when__ = ("layup", "layups")
    __schema_name__ = "box (layup)"
    __schema_hints__ = _HINTS

    layup: Layup | None = key(None, doc=_LAYUP_DOC + " (every wall)")
    layups: BoxWallLayups | None = key(None, doc="a layup per wall: top, bottom, left, right")
    name: str = key("", doc="label (plots, messages, ply names)")

    def __check__(self):
        _one_layup(self, "layups per wall")


@schema_class(kw_only=True)
class HollowCircleLayupRegion(Schema):
    """A tube of concentric plies (t counterclockwise)."""

    __schema_when__ = ("layup",)
    __schema_name__ = "hollow_circle (layup)"
    __schema_hints__ = {**_HINTS, "layups": "a hollow_circle takes one layup (layups per wall "
                        "belong to boxes and walls)"}

    shape: Literal["hollow_circle"] = key(doc="`hollow_circle`")
    radius: float = key(gt=0, doc="outer radius", unit=LENGTH)
    layup: Layup = key(doc=_LAYUP_DOC)
    center: Vec2 = key(_ORIGIN, doc="centre", unit=LENGTH)
    name: str = key("", doc="label (plots, messages, ply names)")


@schema_class(kw_only=True)
class _WallLine(Schema):
    shape: Literal["wall"] = key(doc="`wall`")
    points: Polyline = key(
        doc="the polyline along the wall's outer surface; the plies stack towards d3 x t (to "
        "the left of the direction of travel), mitred at the vertices", unit=LENGTH)
    closed: bool = key(False, doc="the polyline closes on itself (last point back to the first)")
    name: str = key("", doc="label (plots, messages, ply names)")

    @property
    def segments(self) -> int:
        return len(self.points) - (0 if self.closed else 1)


@schema_class(kw_only=True)
class WallRegion(_WallLine):
    """A wall of one material and thickness along a polyline."""

    __schema_name__ = "wall"
    __schema_hints__ = {"layups": "layups (one per segment) replace material and thickness"}

    material: str = key(doc="name of a material of `materials` (or give a `layup` instead of "
                        "material and thickness)")
    thickness: float = key(gt=0, doc="wall thickness (or give a `layup`)", unit=LENGTH)
    fibre_angle_deg: float = key(0.0, doc="fibre angle of the wall's material, as a ply's "
                                 "angle", unit=DEGREE, aliases=("fibre_angle",))


@schema_class(kw_only=True)
class WallLayupRegion(_WallLine):
    """A wall of plies along a polyline: one `layup`, or `layups` one per segment."""

    __schema_when__ = ("layup", "layups")
    __schema_name__ = "wall (layup)"
    __schema_hints__ = _HINTS

    layup: Layup | None = key(None, doc=_LAYUP_DOC + " (every segment)")
    layups: tuple[Layup, ...] | None = key(None, doc="one layup per segment (its own "
                                           "thickness), in the order of the points")

    def __check__(self):
        _one_layup(self, "layups one per segment")
        if self.layups is not None and len(self.layups) != self.segments:
            raise Invalid("layups", f"has {len(self.layups)} layups for {self.segments} "
                          "segments: give one layup per segment")


# -- blade sections -----------------------------------------------------------------------------
@schema_class
class AirfoilFile(Schema):
    """Coordinates from a Selig or Lednicer file (normalised to unit chord)."""

    __schema_select__ = "file"

    file: str = key(doc="path of the coordinate file, relative to the spec's folder")


AirfoilCoordinates = constrain(tuple[Vec2, ...], min_items=6)


@schema_class
class AirfoilPoints(Schema):
    """Coordinates inline, in Selig order (trailing edge over the upper surface to the leading
    edge and back)."""

    __schema_select__ = "points"

    points: AirfoilCoordinates = key(doc="points [x, y] (any chord: normalised to unit chord)")


@schema_class(kw_only=True)
class SkinSegment(Schema):
    """A part of the skin between two chordwise positions, cut normal to the chord."""

    from_: float = key(0.0, ge=0, le=1, doc="start, x/c")
    to: float = key(1.0, ge=0, le=1, doc="end, x/c")
    side: Literal["upper", "lower", "both"] = key("both", doc="surface: `upper`, `lower` "
                                                  "(split at the camber line) or `both`")
    layup: Layup = key(doc=_LAYUP_DOC)
    name: str | None = key(None, doc="label", default_doc="`segment j`")

    def __check__(self):
        if not self.from_ < self.to:
            raise Invalid("to", f"= {self.to:g} must be greater than from = {self.from_:g}")


@schema_class
class Web(Schema):
    """A straight shear web normal to the chord, ending at the skin's inner surface."""

    at: float = key(gt=0, lt=1, doc="x/c of the web's centre line")
    layup: Layup = key(doc="plies across the web (t from the lower to the upper surface); "
                       + _LAYUP_DOC)
    name: str = key("", doc="label (free text)")


SkinSegments = constrain(tuple[SkinSegment, ...], min_items=1)


@schema_class(kw_only=True)
class AirfoilRegion(Schema):
    """A composite blade section: an airfoil skin with layups by region, and shear webs."""

    __schema_name__ = "airfoil"
    __schema_hints__ = {"material": "an airfoil's skin and webs name their materials in plies"}

    shape: Literal["airfoil", "blade"] = key(doc="`airfoil` (`blade` is accepted)")
    airfoil: str | int | AirfoilFile | AirfoilPoints = key(
        doc="a NACA 4- or 5-digit (non-reflexed) code (\"4418\"), or {file: coords.dat}, or "
        "{points: [[x, y], ...]}", pattern=r"^\s*([Nn][Aa][Cc][Aa])?\s*[0-9]{4,5}\s*$")
    chord: float = key(1.0, gt=0, doc="chord length; the chord runs along +s1 from the leading "
                       "edge, the upper surface towards +s2", unit=LENGTH)
    pitch_axis: float = key(0.25, doc="x/c of the point on the chord line placed at the origin")
    angle_deg: float = key(0.0, doc="twist: the section turned counterclockwise about the "
                           "origin", unit=DEGREE)
    points: int = key(120, ge=20, doc="points per surface")
    skin: SkinSegments = key(
        doc="segments that cover 0 <= x/c <= 1 on both surfaces exactly once")
    webs: tuple[Web, ...] = key((), doc="shear webs (the skin takes the overlap)")
    name: str = key("", doc="label (plots, messages, ply names)")

    def __check__(self):
        if isinstance(self.airfoil, int):
            try:
                _int_code(self.airfoil, "NACA")
            except Invalid as e:
                raise Invalid("airfoil", e.message, e.fix) from None
        for side in ("upper", "lower"):
            iv = sorted((s.from_, s.to) for s in self.skin if s.side in (side, "both"))
            x = 0.0
            for a, b in iv:
                if abs(a - x) > 1e-9:
                    raise Invalid("skin", f"segments on the {side} surface "
                                  f"{'overlap' if a < x else 'leave a gap'} at x/c = "
                                  f"{min(a, x):g}", "they must cover 0 .. 1 once")
                x = b
            if abs(x - 1.0) > 1e-9:
                raise Invalid("skin", f"segments on the {side} surface end at x/c = {x:g}, not 1",
                              "they must cover 0 .. 1 once")


LayupRegion = (BoxLayupRegion | HollowCircleLayupRegion | WallLayupRegion | WallRegion
               | AirfoilRegion)
