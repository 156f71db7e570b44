"""The section specification: materials, regions and mesh options, from JSON/YAML or a dict.

Every key is declared once, in :mod:`crosssections.schema.spec` (types, defaults, ranges, units,
meaning; ``python -m crosssections schema`` prints its JSON Schema). :func:`parse_spec` reads
the document, checks it against that schema (one error naming the key path, what is wrong and
the fix) and builds the section from the typed values: the materials
(:func:`crosssections.materials.material_from`), the shapes
(:func:`crosssections.geometry.shape_from`) and the ply pieces of layup regions
(:func:`crosssections.layup.region_pieces`, :func:`crosssections.blade.blade_pieces`), whose
own checks (positive definiteness, self-intersection, walls thinner than their shapes) get the
key path added (``regions[0]: hole 0 is not inside the polygon``).

Format (the calculator's contract, issue 2 section 5)::

    {"materials": {"steel": {"E": 2.0e11, "nu": 0.3, "rho": 7850.0}},
     "regions": [{"material": "steel", "polygon": [[0, 0], [1, 0], [1, 2], [0, 2]], "holes": []},
                 {"material": "steel", "shape": "circle", "center": [3, 0], "radius": 0.5}],
     "mesh": {"size": 0.05, "order": 2}}

``regions`` are taken in order and a later region takes the overlap with earlier ones. A region
is either ``polygon`` (+ optional ``holes``) or ``shape`` with the shape's parameters
(:mod:`crosssections.schema.spec_shapes`, built by :data:`crosssections.geometry.SHAPES`), or a
layup region (:mod:`crosssections.schema.spec_layups`). ``mesh`` is ``{size, order}`` (order 1,
2 or 3: the element degree, and the geometry order of the generated mesh;
``corner_refinement`` (default 0.1, 1 = off) grades the size down to that fraction at
re-entrant corners, where the warping is singular), or ``{file, tags, degree}`` to read an
external mesh (gmsh .msh, XDMF, VTU: anything meshio reads) whose cell tags ``tags`` maps to
material names (then ``regions`` may be absent). Every result is about the origin of these axes.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator, Mapping
from dataclasses import field
from pathlib import Path
from typing import Any

from crosssections.errors import CrossSectionError, SpecError
from crosssections.geometry import Shape, shape_from
from crosssections.lean import dataclass
from crosssections.materials import Material, material_from
from crosssections.schema import spec as sch
from crosssections.schema.core import SchemaError
from crosssections.schema.documents import DocumentError, read_document


@dataclass(frozen=True)
class Region:
    """One material region of the section."""

    index: int
    material: str
    shape: Shape
    name: str = ""
    fibre_angle: float = 0.0
    #: ply regions (issue 4): the wall tangent t at given points ((n, 2) -> (n, 2)); None for
    #: filled regions (material axes from ``fibre_angle`` about s1)
    tangent: Any = None
    #: index of the spec's region this one comes from (a layup region gives one per ply)
    group: int | None = None

    @property
    def label(self) -> str:
        i = self.index if self.group is None else self.group
        return self.name or f"region {i} ({self.material})"


@dataclass(frozen=True)
class MeshOptions:
    """How the section is meshed: generated (size, order) or read from ``file``."""

    size: float | None = None
    order: int = 2
    file: str | None = None
    tags: Mapping[int, str] = field(default_factory=dict)
    degree: int | None = None
    algorithm: int = 6
    #: mesh size at re-entrant corners relative to ``size`` (graded over 4 sizes); 1 = off
    corner_refinement: float = 0.1
    #: relative tolerance of the accuracy loop (None: the mesh of ``size``)
    accuracy: float | None = None
    #: estimate the discretisation error (one extra solve at half the size)
    error_estimate: bool = True
    #: "gmsh" (OCC geometry, any section) or "layered" (the plies of an airfoil region,
    #: :mod:`crosssections.layered`)
    mesher: str = "gmsh"


@dataclass(frozen=True)
class SectionSpec:
    """A validated section specification."""

    materials: Mapping[str, Material]
    regions: tuple[Region, ...]
    mesh: MeshOptions
    name: str = ""
    source: str = ""
    #: the spec's ``units`` (:class:`crosssections.units.Units`, free text, or None)
    units: Any = None

    def characteristic_length(self) -> float:
        xs = [r.shape.bbox() for r in self.regions]
        w = max(b[2] for b in xs) - min(b[0] for b in xs)
        h = max(b[3] for b in xs) - min(b[1] for b in xs)
        return max(w, h)


def read_spec_file(path: str | Path) -> dict[str, Any]:
    """Read a JSON or YAML spec file into a dict (YAML 1.2 numbers, duplicate keys refused)."""
    p = Path(path)
    try:
        data = read_document(p, "spec")
    except DocumentError as e:
        raise SpecError(str(e)) from None
    if not isinstance(data, dict):
        raise SpecError(f"spec {p.name} must be a mapping with materials and regions, got "
                        f"{type(data).__name__}")
    return data


def parse_spec(data: Mapping[str, Any] | sch.Spec | str | Path, *,
               base_dir: str | Path | None = None) -> SectionSpec:
    """Validate a spec (dict, parsed :class:`crosssections.schema.spec.Spec`, or path to a
    JSON/YAML file) into a :class:`SectionSpec`.

    Relative paths in the spec (``mesh.file``, an airfoil's ``file``) are taken from
    ``base_dir`` (a file's folder when a path is given).

    Raises:
        SpecError: naming the key path, what is wrong and the fix (``GeometryError`` for a
            region's geometry, ``MaterialError`` for a material's constants).
    """
    source = ""
    if isinstance(data, str | Path):
        source = str(data)
        base_dir = Path(data).resolve().parent
        data = read_spec_file(data)
    if not isinstance(data, Mapping | sch.Spec):
        raise SpecError("a section spec is a mapping with materials and regions, got "
                        f"{type(data).__name__}")
    return build_spec(sch.parse_spec_data(data), base_dir=base_dir, source=source)


@contextlib.contextmanager
def keypath(path: str, owner: str = "") -> Iterator[None]:
    """Name the key path in the errors of the physics raised inside: ``owner`` (the name the
    builders were given, e.g. ``material 'm'``) becomes ``path`` (``materials.m``), or ``path:``
    is put in front. The error keeps its type."""
    try:
        yield
    except SchemaError:
        raise
    except CrossSectionError as e:
        msg = str(e)
        if owner and msg.startswith(owner):
            msg = path + msg[len(owner):]
        elif not msg.startswith(path):
            msg = f"{path}: {msg}"
        raise type(e)(msg) from e


def build_spec(spec: sch.Spec, *, base_dir: str | Path | None = None,
               source: str = "") -> SectionSpec:
    """The section of a parsed spec: materials, regions (one per ply piece of a layup region)
    and mesh options. Types and ranges are the schema's; what needs the geometry or all
    constants of a material is checked here, by the builders."""
    materials: dict[str, Material] = {}
    for name, m in spec.materials.items():
        with keypath(f"materials.{name}", f"material '{name}'"):
            materials[name] = material_from(name, m)
    return SectionSpec(materials=materials, regions=_regions(spec, base_dir),
                       mesh=_mesh_options(spec.mesh, base_dir), name=spec.name, source=source,
                       units=spec.units)


def _regions(spec: sch.Spec, base_dir) -> tuple[Region, ...]:
    """Regions in order; a layup region (issue 4) becomes one region per ply piece."""
    from crosssections import blade, layup

    named = {name: layup.plies_of(plies) for name, plies in spec.layups.items()}
    out: list[Region] = []
    for i, r in enumerate(spec.regions):
        path = f"regions[{i}]"
        if isinstance(r, sch.LayupRegion):
            owner = f"region {i}" + (f" ('{r.name}')" if r.name else "")
            with keypath(path, owner):
                if isinstance(r, sch.AirfoilRegion):
                    pieces = blade.blade_pieces(owner, r, named, base_dir)
                else:
                    pieces = layup.region_pieces(owner, r, named)
            for piece in pieces:
                out.append(Region(index=len(out), material=piece.ply.material, shape=piece.shape,
                                  name=piece.label, fibre_angle=piece.ply.angle,
                                  tangent=piece.tangent, group=i))
        else:
            with keypath(path):
                shape = shape_from(path, r)
            out.append(Region(index=len(out), material=r.material, shape=shape, name=r.name,
                              fibre_angle=r.fibre_angle_deg, group=None if len(out) == i else i))
    return tuple(out)


def _mesh_options(m: sch.MeshBlock, base_dir) -> MeshOptions:
    file, tags = None, {}
    if m.file is not None:
        p = Path(m.file)
        if not p.is_absolute() and base_dir is not None:
            p = Path(base_dir) / p
        file, tags = str(p), dict(m.tags or {})
    cr = 1.0 if m.corner_refinement is False else float(m.corner_refinement)
    return MeshOptions(size=m.size, order=m.order, file=file, tags=tags, degree=m.degree,
                       algorithm=m.algorithm, corner_refinement=cr, accuracy=m.accuracy,
                       error_estimate=bool(m.error_estimate), mesher=m.mesher)
