"""The section spec: every key of a calculator spec, declared once.

The calculator's input (``python -m crosssections analyze SPEC``, :func:`crosssections.parse_spec`)
is a mapping of

====================  ===========================================================================
key                   meaning
====================  ===========================================================================
``materials``         name -> elastic constants (:mod:`.spec_materials`)
``regions``           in order; a later region takes the overlap with earlier ones: filled
                      regions (:mod:`.spec_shapes`) and layup regions (:mod:`.spec_layups`)
``layups``            name -> plies, for regions that name a layup
``mesh``              generated (``size``, ``order``, ...) or read (``file``, ``tags``)
``name``, ...         ``name``, ``description`` (free text), ``units`` ({length: mm, force: N},
                      :class:`crosssections.units.Units`), ``analyses``
====================  ===========================================================================

:func:`parse_spec_data` checks plain data against it and raises one error naming the key path,
what is wrong and the fix (``regions[0].radius = 0.0 must be positive``), of the calculator's
own types: :class:`SpecSchemaError` (a :class:`~crosssections.errors.SpecError`),
:class:`GeometrySchemaError` for the keys of a region, :class:`MaterialSchemaError` for those
of a material -- each also a :class:`~crosssections.schema.core.SchemaError` (``path``,
``problem``, ``fix``). ``python -m crosssections schema`` prints :func:`spec_json_schema`.

Only what the file alone decides is checked here; what needs the geometry or the constants
together (self-intersection, holes inside, walls thinner than their shape, positive
definiteness) is checked when :func:`crosssections.parse_spec` builds the shapes and materials,
and those errors name the key path too.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from typing import Any, Literal

from crosssections.errors import GeometryError, MaterialError, SpecError
from crosssections.schema.core import (
    Invalid,
    Schema,
    SchemaError,
    json_schema,
    key,
    parse,
    schema_class,
)
from crosssections.schema.spec_layups import (
    WALLS,
    AirfoilRegion,
    BoxLayupRegion,
    HollowCircleLayupRegion,
    LayupRegion,
    Plies,
    WallLayupRegion,
    WallRegion,
)
from crosssections.schema.spec_materials import Material
from crosssections.schema.spec_shapes import (
    LENGTH,
    AngleRegion,
    BoxRegion,
    ChannelRegion,
    CircleRegion,
    EllipseRegion,
    HollowCircleRegion,
    ISectionRegion,
    Naca4Region,
    PolygonRegion,
    PolygonShapeRegion,
    RectangleRegion,
)
from crosssections.units import Units

__all__ = ["MeshBlock", "Region", "Spec", "ANALYSIS_NAMES", "GMSH_ALGORITHMS", "SpecSchemaError",
           "GeometrySchemaError", "MaterialSchemaError", "spec_error", "parse_spec_data",
           "spec_json_schema", "layups_of", "materials_of"]

#: the analyses the calculator runs (``--analyses``, ``analyze_spec(analyses=...)``)
ANALYSIS_NAMES = ("weighted", "torsion", "shear", "warping", "mass", "classical", "stiffness",
                  "design", "anisotropic")
#: gmsh's 2D algorithms that fill a surface with triangles (``Mesh.Algorithm``)
GMSH_ALGORITHMS = (1, 2, 5, 6, 7, 8, 9)


# -- errors: the calculator's types in the toolkit's form ----------------------------------------
class SpecSchemaError(SpecError, SchemaError):
    """A spec key is malformed: ``path``, ``problem``, ``fix``."""

    def __init__(self, path: str, problem: str, fix: str = ""):
        SchemaError.__init__(self, path, problem, fix)


class GeometrySchemaError(GeometryError, SchemaError):
    """A region's key is malformed: ``path``, ``problem``, ``fix``."""

    def __init__(self, path: str, problem: str, fix: str = ""):
        SchemaError.__init__(self, path, problem, fix)


class MaterialSchemaError(MaterialError, SchemaError):
    """A material's key is malformed: ``path``, ``problem``, ``fix``."""

    def __init__(self, path: str, problem: str, fix: str = ""):
        SchemaError.__init__(self, path, problem, fix)


def spec_error(e: SchemaError) -> SchemaError:
    """The calculator's error for a schema error, by where it is: in a material a
    :class:`MaterialSchemaError`, in a region's geometry a :class:`GeometrySchemaError`,
    everything else (names of materials and layups, mesh, top level) a
    :class:`SpecSchemaError`."""
    top = e.at.split(".", 1)[0]
    naming = "is not defined in" in e.problem or e.problem.startswith("needs material")
    if top == "materials":
        cls: type = MaterialSchemaError
    elif e.at.startswith("regions[") and not naming:
        cls = GeometrySchemaError
    else:
        cls = SpecSchemaError
    out = cls(e.path, e.problem, e.fix)
    out.at = e.at
    return out


# -- mesh -----------------------------------------------------------------------------------------
@schema_class
class MeshBlock(Schema):
    """How the section is meshed: generated from the regions (`size`, `order`, ...) or read from
    a `file` whose cell `tags` map to materials."""

    __schema_requires__ = {"file": ("tags",), "tags": ("file",)}
    __schema_hints__ = {"algorithm_name": "algorithm is gmsh's number (6: Frontal-Delaunay)"}

    size: float | None = key(None, gt=0, doc="target cell size", unit=LENGTH,
                             default_doc="a twentieth of the section, at most half its thinnest "
                             "part")
    order: int = key(2, ge=1, le=3, doc="1, 2 or 3: the Lagrange degree and the geometry order "
                     "of the generated mesh (curved boundaries need 2 or 3)")
    corner_refinement: float | Literal[False] = key(
        0.1, gt=0, le=1, doc="the size at re-entrant corners (where the warping is singular) as "
        "a fraction of `size`, graded over 4 sizes; 1 or false = off")
    algorithm: Literal[GMSH_ALGORITHMS] = key(
        6, doc="gmsh's 2D algorithm (Mesh.Algorithm): 1 MeshAdapt, 2 Automatic, 5 Delaunay, "
        "6 Frontal-Delaunay, 7 BAMG, 8 Frontal-Delaunay for quads, 9 packing of parallelograms")
    mesher: Literal["gmsh", "layered"] = key(
        "gmsh", doc="`gmsh`: any section, from its OCC geometry; `layered`: the plies of an "
        "`airfoil` region as strips between inset curves, meshed directly (a blade station "
        "meshes about 20 times faster; crosssections.layered)")
    file: str | None = key(None, doc="a mesh to read instead (gmsh .msh, XDMF, VTU or anything "
                           "meshio reads; a dolfinx XDMF with meshtags is read by dolfinx), "
                           "relative to the spec's folder")
    tags: dict[int, str] | None = key(None, min_items=1, doc="with `file`: every cell tag -> "
                                      "the name of a material of `materials`")
    degree: int | None = key(None, ge=1, le=3, doc="Lagrange degree of the analysis",
                             default_doc="`order` (generated), the file's geometry order (read)")
    accuracy: float | None = key(None, gt=0, lt=1, doc="relative tolerance: refine the mesh "
                                 "(size halved or smaller, same degree) until the largest error "
                                 "estimate (`error_estimate.max` of the results) is below it; "
                                 "the JSON's `accuracy` says what it took (crosssections."
                                 "accuracy)", default_doc="none: the mesh of `size`")
    error_estimate: bool = key(True, doc="estimate the discretisation error of every result "
                               "(one extra solve on a mesh of half the size: "
                               "`error_estimate` in the JSON); false skips it")

    def __check__(self):
        if self.mesher == "layered" and self.file is not None:
            raise Invalid("mesher", "is layered, but the mesh is read from `file`",
                          "drop mesh.mesher, or mesh the regions instead of reading a file")
        if self.accuracy is not None and self.file is not None:
            raise Invalid("accuracy", "needs a generated mesh: a mesh read from `file` cannot "
                          "be refined", "drop mesh.accuracy, or mesh the regions instead")
        if self.accuracy is not None and not self.error_estimate:
            raise Invalid("accuracy", "needs the error estimate, but mesh.error_estimate is "
                          "false", "drop error_estimate: false")



# -- regions and the spec -------------------------------------------------------------------------
Region = (PolygonRegion | RectangleRegion | CircleRegion | EllipseRegion | HollowCircleRegion
          | HollowCircleLayupRegion | PolygonShapeRegion | ISectionRegion | ChannelRegion
          | AngleRegion | BoxRegion | BoxLayupRegion | Naca4Region | WallRegion | WallLayupRegion
          | AirfoilRegion)
# (LayupRegion is the layup part of Region, for code that builds plies)
assert set(LayupRegion.__args__) <= set(Region.__args__)


def layups_of(region: Any) -> Iterator[tuple[str, Any]]:
    """(key relative to the region, layup) of every layup a region gives (names or plies)."""
    if isinstance(region, BoxLayupRegion | HollowCircleLayupRegion | WallLayupRegion) \
            and region.layup is not None:
        yield "layup", region.layup
    if isinstance(region, BoxLayupRegion) and region.layups is not None:
        for w in WALLS:
            yield f"layups.{w}", getattr(region.layups, w)
    if isinstance(region, WallLayupRegion) and region.layups is not None:
        for j, lay in enumerate(region.layups):
            yield f"layups[{j}]", lay
    if isinstance(region, AirfoilRegion):
        for j, s in enumerate(region.skin):
            yield f"skin[{j}].layup", s.layup
        for k, w in enumerate(region.webs):
            yield f"webs[{k}].layup", w.layup


def materials_of(spec: Spec) -> Iterator[tuple[str, str]]:
    """(key path, material name) of every material the spec names."""
    for i, r in enumerate(spec.regions):
        if hasattr(r, "material"):
            yield f"regions[{i}].material", r.material
        for where, lay in layups_of(r):
            if not isinstance(lay, str):
                for k, ply in enumerate(lay):
                    yield f"regions[{i}].{where}[{k}].material", ply.material
    for name, plies in spec.layups.items():
        for k, ply in enumerate(plies):
            yield f"layups.{name}[{k}].material", ply.material
    for tag, name in (spec.mesh.tags or {}).items():
        yield f"mesh.tags.{tag}", name


@schema_class
class Spec(Schema):
    """A section: materials, regions (or a mesh file) and how to mesh it."""

    __schema_root__ = "spec"

    materials: dict[str, Material] = key(min_items=1, doc="name -> elastic constants: isotropic, "
                                         "transversely isotropic, orthotropic or anisotropic")
    regions: tuple[Region, ...] = key((), doc="in order; a later region takes the overlap with "
                                      "earlier ones: `polygon` or `shape` regions",
                                      default_doc="none (then mesh.file)")
    mesh: MeshBlock = key(default_factory=MeshBlock, doc="generated: size, order, ...; or read: "
                          "file, tags")
    layups: dict[str, Plies] = key(default_factory=dict, doc="name -> plies (outer first), for "
                                   "regions that name a layup")
    name: str = key("", doc="the section's name (results, pictures)",
                    default_doc="the file's name")
    description: str = key("", doc="free text")
    units: Units | str | None = key(
        None, doc="the units the numbers are in, e.g. {length: mm, force: N} (labels only: "
        "consistent units in, consistent units out; every printed quantity and picture axis "
        "then carries its unit); free text is kept as a note",
        default_doc="consistent units, not named")
    analyses: tuple[Literal[ANALYSIS_NAMES], ...] = key(
        (), doc="informational: the analyses this spec is meant for (`--analyses` and "
        "`analyze_spec(analyses=...)` choose what runs)")

    def __check__(self):
        if not self.regions and self.mesh.file is None:
            raise Invalid("regions", "is empty: a spec needs regions (a list of {material, shape "
                          "| polygon, ...}) or a mesh.file",
                          "add e.g. regions: [{material: m, shape: circle, radius: 1}]")
        for path, name in materials_of(self):
            if name not in self.materials:
                raise Invalid(path, f"= {name!r} is not defined in materials",
                              f"defined materials: {sorted(self.materials)}")
        for i, r in enumerate(self.regions):
            for where, lay in layups_of(r):
                if isinstance(lay, str) and lay not in self.layups:
                    fix = (f"the spec's layups define {sorted(self.layups)}" if self.layups
                           else "the spec has no layups: give the plies inline or add layups")
                    raise Invalid(f"regions[{i}].{where}", f"= {lay!r} is not defined in "
                                  "layups", fix)


def parse_spec_data(data: Mapping[str, Any], path: str = "") -> Spec:
    """Check plain spec data against :class:`Spec`; the error names the first problem."""
    if isinstance(data, Spec):
        return data
    try:
        return parse(Spec, data, path)
    except SchemaError as e:
        raise spec_error(e) from None


def spec_json_schema() -> dict:
    """The JSON Schema (draft 2020-12) of section specs."""
    return json_schema(Spec, title="crosssections section spec",
                       id_="https://rodfem.org/schema/section-spec.json")
