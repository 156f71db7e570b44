"""The filled regions of a section spec: ``polygon`` regions and ``shape:`` regions.

A filled region is one material over one shape: ``material``, ``name``, ``fibre_angle_deg``
(alias ``fibre_angle``) and the
shape's parameters. Each shape's parameters are declared once (``RectangleShape``, ...; the
Python builder :func:`crosssections.geometry.make_shape` reads them too) and a region is the
shape plus the region keys (``RectangleRegion``).

Every shape takes an optional ``center`` (default [0, 0]; the bounding-box centre for
thin-walled shapes) and, except circles, ``angle_deg`` (counterclockwise rotation about the
centre; NACA airfoils turn about their leading edge).

Checked here: types, signs, counts of points and which keys go together. What needs the
geometry (a self-intersecting polygon, a hole outside its polygon, a wall thicker than its
shape) is checked by the shape builders (:mod:`crosssections.geometry`); the spec adds the key
path to their errors.
"""

from __future__ import annotations

from typing import Literal

from crosssections.schema.core import Invalid, Schema, constrain, key, schema_class

__all__ = ["Vec2", "Points", "LENGTH", "DEGREE", "RectangleShape", "CircleShape", "EllipseShape",
           "HollowCircleShape", "PolygonShape", "ISectionShape", "ChannelShape", "AngleShape",
           "BoxShape", "Naca4Shape", "Shape", "FilledRegion", "PolygonRegion",
           "RectangleRegion", "CircleRegion", "EllipseRegion", "HollowCircleRegion",
           "PolygonShapeRegion", "ISectionRegion", "ChannelRegion", "AngleRegion", "BoxRegion",
           "Naca4Region", "SHAPE_SCHEMAS", "LAYUP_HINT"]

LENGTH = "length"
DEGREE = "degree"
Vec2 = tuple[float, float]
#: points [x, y] of a closed polygon, in order (either orientation)
Points = constrain(tuple[Vec2, ...], min_items=3)
Holes = tuple[tuple[Vec2, ...], ...]

_ORIGIN = (0.0, 0.0)
_CENTER = "centre of the shape"
_CENTER_BOX = "centre of the bounding box"
_TURN = "counterclockwise rotation about the centre"
_HOLES = "polygonal holes: a list of polygons, each inside the outer one"
LAYUP_HINT = "a layup goes with the shapes box, hollow_circle, wall and airfoil"


def _int_code(value, digits: str) -> None:
    """An airfoil code given as a YAML number: fine unless it lost its leading zeros."""
    if isinstance(value, int) and value < 1000:
        raise Invalid("", f"= {value} is a number: YAML reads 0012 as 12 (or, with a leading 0, "
                      "as an octal number)", f"write the {digits} code in quotes, e.g. \"0012\"")


# -- the shapes' parameters ----------------------------------------------------------------------
@schema_class(kw_only=True)
class RectangleShape(Schema):
    """A rectangle of `width` along s1 and `height` along s2."""

    __schema_name__ = "rectangle"

    shape: Literal["rectangle"] = key(doc="`rectangle`")
    width: float = key(gt=0, doc="extent along s1 (before the rotation)", unit=LENGTH)
    height: float = key(gt=0, doc="extent along s2", unit=LENGTH)
    center: Vec2 = key(_ORIGIN, doc=_CENTER, unit=LENGTH)
    angle_deg: float = key(0.0, doc=_TURN, unit=DEGREE)


@schema_class(kw_only=True)
class CircleShape(Schema):
    """A disk (OpenCASCADE's exact circle)."""

    __schema_name__ = "circle"

    shape: Literal["circle"] = key(doc="`circle`")
    radius: float = key(gt=0, doc="radius", unit=LENGTH)
    center: Vec2 = key(_ORIGIN, doc=_CENTER, unit=LENGTH)


@schema_class(kw_only=True)
class EllipseShape(Schema):
    """An ellipse with semi-axis `a` along the direction `angle_deg`."""

    __schema_name__ = "ellipse"

    shape: Literal["ellipse"] = key(doc="`ellipse`")
    a: float = key(gt=0, doc="semi-axis along the `angle_deg` direction", unit=LENGTH)
    b: float = key(gt=0, doc="the other semi-axis", unit=LENGTH)
    center: Vec2 = key(_ORIGIN, doc=_CENTER, unit=LENGTH)
    angle_deg: float = key(0.0, doc="direction of `a`, counterclockwise from s1", unit=DEGREE)


@schema_class(kw_only=True)
class HollowCircleShape(Schema):
    """A tube: outer `radius`, and a wall `thickness` or an `inner_radius`."""

    __schema_name__ = "hollow_circle"

    shape: Literal["hollow_circle"] = key(doc="`hollow_circle`")
    radius: float = key(gt=0, doc="outer radius", unit=LENGTH)
    thickness: float | None = key(None, gt=0, doc="wall thickness (or give inner_radius)",
                                  unit=LENGTH)
    inner_radius: float | None = key(None, gt=0, doc="inner radius (or give thickness)",
                                     unit=LENGTH)
    center: Vec2 = key(_ORIGIN, doc=_CENTER, unit=LENGTH)

    def __check__(self):
        if (self.thickness is None) == (self.inner_radius is None):
            raise Invalid("", "takes exactly one of thickness, inner_radius (a hollow_circle)",
                          "give the wall thickness or the inner radius")


@schema_class(kw_only=True)
class PolygonShape(Schema):
    """A simple polygon with optional polygonal holes (`shape: polygon`)."""

    __schema_name__ = "polygon"

    shape: Literal["polygon"] = key(doc="`polygon`")
    points: Points = key(doc="vertices [x, y] in order (either orientation; no repeated closing "
                         "point needed)", unit=LENGTH)
    holes: Holes = key((), doc=_HOLES, unit=LENGTH)


@schema_class(kw_only=True)
class _Flanged(Schema):
    depth: float = key(gt=0, doc="overall depth along s2", unit=LENGTH)
    width: float = key(gt=0, doc="flange width along s1", unit=LENGTH)
    flange_thickness: float = key(gt=0, doc="flange thickness", unit=LENGTH)
    web_thickness: float = key(gt=0, doc="web thickness", unit=LENGTH)
    center: Vec2 = key(_ORIGIN, doc=_CENTER_BOX, unit=LENGTH)
    angle_deg: float = key(0.0, doc=_TURN, unit=DEGREE)


@schema_class(kw_only=True)
class ISectionShape(_Flanged):
    """A doubly symmetric I: web along s2, flanges along s1."""

    __schema_name__ = "i_section"

    shape: Literal["i_section"] = key(doc="`i_section`")


@schema_class(kw_only=True)
class ChannelShape(_Flanged):
    """A channel (C): web along s2 on the -s1 side, flanges towards +s1."""

    __schema_name__ = "channel"

    shape: Literal["channel"] = key(doc="`channel`")


@schema_class(kw_only=True)
class AngleShape(Schema):
    """An equal-thickness angle (L): legs along +s1 and +s2 from the lower left corner."""

    __schema_name__ = "angle"

    shape: Literal["angle"] = key(doc="`angle`")
    width: float = key(gt=0, doc="length of the leg along s1", unit=LENGTH)
    height: float = key(gt=0, doc="length of the leg along s2", unit=LENGTH)
    thickness: float = key(gt=0, doc="thickness of both legs", unit=LENGTH)
    center: Vec2 = key(_ORIGIN, doc=_CENTER_BOX, unit=LENGTH)
    angle_deg: float = key(0.0, doc=_TURN, unit=DEGREE)


@schema_class(kw_only=True)
class BoxOutline(Schema):
    """The outer rectangle of a box."""

    shape: Literal["box"] = key(doc="`box`")
    width: float = key(gt=0, doc="outer width along s1", unit=LENGTH)
    height: float = key(gt=0, doc="outer height along s2", unit=LENGTH)
    center: Vec2 = key(_ORIGIN, doc=_CENTER, unit=LENGTH)
    angle_deg: float = key(0.0, doc=_TURN, unit=DEGREE)


@schema_class(kw_only=True)
class BoxShape(BoxOutline):
    """A rectangular tube of one wall thickness."""

    __schema_name__ = "box"

    thickness: float = key(gt=0, doc="wall thickness (or give a `layup`)", unit=LENGTH)


@schema_class(kw_only=True)
class Naca4Shape(Schema):
    """A NACA 4-digit airfoil, solid or hollow (Abbott & von Doenhoff sec. 6.4)."""

    __schema_name__ = "naca4"

    shape: Literal["naca4"] = key(doc="`naca4`")
    code: str | int = key(doc="the 4 digits, e.g. \"2412\" (in quotes when it starts with 0)",
                          pattern=r"^\s*[0-9]{4}\s*$")
    chord: float = key(1.0, gt=0, doc="chord length", unit=LENGTH)
    leading_edge: Vec2 = key(_ORIGIN, doc="position of the leading edge", unit=LENGTH)
    angle_deg: float = key(0.0, doc="counterclockwise rotation about the leading edge (nose up "
                           "is negative)", unit=DEGREE)
    wall_thickness: float | None = key(None, gt=0, doc="a hollow airfoil with this wall",
                                       default_doc="solid", unit=LENGTH)
    points: int = key(80, ge=10, doc="points per surface")

    def __check__(self):
        try:
            _int_code(self.code, "4-digit")
        except Invalid as e:
            raise Invalid("code", e.message, e.fix) from None


Shape = (RectangleShape | CircleShape | EllipseShape | HollowCircleShape | PolygonShape
         | ISectionShape | ChannelShape | AngleShape | BoxShape | Naca4Shape)

#: shape name -> the schema of its parameters (the key `shape` included)
SHAPE_SCHEMAS: dict[str, type] = {c.__schema_name__: c for c in Shape.__args__}


# -- filled regions -----------------------------------------------------------------------------
@schema_class(kw_only=True)
class FilledRegion(Schema):
    """The keys every filled region takes beside its geometry."""

    __schema_hints__ = {"layup": LAYUP_HINT, "layups": LAYUP_HINT,
                        "holes": "holes belong to polygon regions (polygon: or shape: polygon)"}

    material: str = key(doc="name of a material of `materials`")
    name: str = key("", doc="label (plots, messages)")
    fibre_angle_deg: float = key(0.0, doc="material axis 1 = cos(a) d3 + sin(a) s1, axis 2 = "
                                 "-sin(a) d3 + cos(a) s1, axis 3 = s2; 0: the fibres run along "
                                 "the rod", unit=DEGREE, aliases=("fibre_angle",))


@schema_class(kw_only=True)
class PolygonRegion(FilledRegion):
    """A region given by its polygon: `polygon` (points in order) and optional `holes`."""

    __schema_select__ = "polygon"
    __schema_name__ = "polygon region"

    polygon: Points = key(doc="vertices [x, y] in order (either orientation)", unit=LENGTH)
    holes: Holes = key((), doc=_HOLES, unit=LENGTH)
    shape: Literal["polygon"] | None = key(None, doc="may say `polygon`")


@schema_class(kw_only=True)
class RectangleRegion(FilledRegion, RectangleShape):
    """A rectangle of one material."""


@schema_class(kw_only=True)
class CircleRegion(FilledRegion, CircleShape):
    """A disk of one material."""


@schema_class(kw_only=True)
class EllipseRegion(FilledRegion, EllipseShape):
    """An ellipse of one material."""


@schema_class(kw_only=True)
class HollowCircleRegion(FilledRegion, HollowCircleShape):
    """A tube of one material (with a `layup`: see the layup regions)."""

    __schema_hints__ = {**FilledRegion.__schema_hints__,
                        "layups": "a hollow_circle takes one layup (layups per wall belong to "
                        "boxes and walls)"}


@schema_class(kw_only=True)
class PolygonShapeRegion(FilledRegion, PolygonShape):
    """A polygon of one material (`shape: polygon`)."""


@schema_class(kw_only=True)
class ISectionRegion(FilledRegion, ISectionShape):
    """An I-section of one material."""


@schema_class(kw_only=True)
class ChannelRegion(FilledRegion, ChannelShape):
    """A channel of one material."""


@schema_class(kw_only=True)
class AngleRegion(FilledRegion, AngleShape):
    """An angle of one material."""


@schema_class(kw_only=True)
class BoxRegion(FilledRegion, BoxShape):
    """A box of one material (with a `layup`: see the layup regions)."""


@schema_class(kw_only=True)
class Naca4Region(FilledRegion, Naca4Shape):
    """A NACA 4-digit airfoil of one material."""
