"""Scene schema, the `section` block: numbers, a 6x6 matrix, a file, a calculator spec, the
nonlinear law, and stations along the rod (:mod:`rodfem.schema.scene` gathers the whole
scene)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal

from crosssections.schema.core import Invalid, Schema, key, schema_class
from rodfem.schema.rod import Matrix6, Vec2, Vec3

if TYPE_CHECKING:
    from crosssections.schema.spec import Spec

#: the calculator's spec schema is imported when a scene has a spec (or the JSON Schema is made)
_LAZY_SPEC = {"Spec": "crosssections.schema.spec:Spec"}

__all__ = ["SectionNumbers", "SectionMatrix", "SectionFile", "SectionSpec", "SectionNonlinear",
           "SectionStation", "SectionStations", "SectionBlock"]

# -- the section --------------------------------------------------------------------------------
_INERTIA_DOC = ("mass moments of inertia per unit length about d1, d2, d3; with "
                "`mass_per_length` they make the mass matrix diag(mu, mu, mu, J1, J2, J3)")


@schema_class
class SectionNumbers(Schema):
    """Stiffness numbers: GA1/EI1 shear along and bending about d1, GA2/EI2 likewise d2."""

    __schema_select__ = None  # the form taken when no other form's key is present
    __schema_name__ = "numbers"

    EA: float = key(gt=0, doc="axial stiffness", unit="force")
    GA1: float = key(gt=0, doc="shear stiffness along d1", unit="force")
    GA2: float = key(gt=0, doc="shear stiffness along d2", unit="force")
    GJ: float = key(gt=0, doc="torsional stiffness", unit="force*length^2")
    EI1: float = key(gt=0, doc="bending stiffness about d1 (int E x2^2 dA)",
                     unit="force*length^2")
    EI2: float = key(gt=0, doc="bending stiffness about d2 (int E x1^2 dA)",
                     unit="force*length^2")
    EI12: float = key(0.0, doc="product stiffness (bending coupling)", unit="force*length^2")
    c33: float | None = key(None, doc="stretch-twist coupling, source 001 (6.57)",
                            unit="force*length")
    tension_center: Vec2 | None = key(None, doc="(x1, x2) of the modulus-weighted centroid "
                                      "(the calculator's `elastic_centroid`): the offset law of "
                                      "source 003 (43a)-(45a)", unit="length",
                                      aliases=("elastic_centroid",))
    shear_center: Vec2 | None = key(None, doc="(x1, x2) of the shear centre (offset law)",
                                    unit="length")
    mass_per_length: float | None = key(None, gt=0, doc="mass per unit length",
                                        unit="mass/length")
    rotary_inertia: Vec3 | None = key(None, ge=0, doc=_INERTIA_DOC, unit="mass*length")
    EGamma: float | None = key(None, gt=0, doc="warping constant int E phi_S^2 dA",
                               unit="force*length^4")
    GJ_unwarped: float | None = key(None, gt=0, doc="G I_p: torsional stiffness with warping "
                                    "neglected (for the `auto` criterion)", unit="force*length^2")
    warping_shear_stiffness: float | None = key(None, gt=0, doc="Benscoter's GD",
                                                unit="force*length^2")

    def __check__(self):
        if self.c33 is not None and (self.tension_center is not None
                                     or self.shear_center is not None):
            raise Invalid("c33", "cannot be combined with tension_center/shear_center")
        _check_warping_keys(self)


def _check_warping_keys(sec) -> None:
    given = [k for k in ("GJ_unwarped", "warping_shear_stiffness") if getattr(sec, k) is not None]
    if given and sec.EGamma is None:
        raise Invalid("", f"gives {given} without EGamma (the warping constant)")


@schema_class
class SectionMatrix(Schema):
    """A full 6x6 stiffness about the centreline, order (eta1, eta2, eta3, nu1, nu2, nu3)."""

    __schema_select__ = "stiffness"
    __schema_name__ = "matrix"

    stiffness: Matrix6 = key(shape=(6, 6), doc="symmetric positive definite 6x6, order (shear "
                             "1, shear 2, extension, bending about d1, bending about d2, torsion)")
    mass: Matrix6 | None = key(None, shape=(6, 6), doc="6x6 mass matrix, order (v1, v2, v3, "
                               "w1, w2, w3)")
    mass_per_length: float | None = key(None, gt=0, doc="mass per unit length",
                                        unit="mass/length")
    rotary_inertia: Vec3 | None = key(None, ge=0, doc=_INERTIA_DOC, unit="mass*length")
    EGamma: float | None = key(None, gt=0, doc="warping constant", unit="force*length^4")
    GJ_unwarped: float | None = key(None, gt=0, doc="G I_p", unit="force*length^2")
    warping_shear_stiffness: float | None = key(None, gt=0, doc="Benscoter's GD",
                                                unit="force*length^2")

    def __check__(self):
        _check_warping_keys(self)


@schema_class
class SectionFile(Schema):
    """A crosssections result JSON (has `stiffness_matrix`) or a calculator spec file (has
    `regions`), relative to the scene's folder."""

    __schema_select__ = "file"
    __schema_name__ = "file"

    file: str = key(doc="path of a result JSON or a spec (JSON/YAML)")
    mass_per_length: float | None = key(None, gt=0, doc="overrides the file's mass",
                                        unit="mass/length")
    rotary_inertia: Vec3 | None = key(None, ge=0, doc=_INERTIA_DOC, unit="mass*length")


@schema_class
class SectionSpec(Schema):
    """A crosssections calculator spec inline, solved for what the analysis needs."""

    __schema_select__ = "spec"
    __schema_name__ = "spec"
    __schema_lazy__ = _LAZY_SPEC

    spec: Spec = key(doc="a calculator spec (materials, regions, mesh), checked with the scene "
                     "(crosssections.schema.spec: `python -m crosssections schema`)")
    mass_per_length: float | None = key(None, gt=0, doc="overrides the spec's mass",
                                        unit="mass/length")
    rotary_inertia: Vec3 | None = key(None, ge=0, doc=_INERTIA_DOC, unit="mass*length")


@schema_class
class SectionNonlinear(Schema):
    """Source 002's nonlinear energy W(e, k; alpha) (57)-(59) of an isotropic section."""

    __schema_select__ = "law"
    __schema_name__ = "nonlinear"

    law: Literal["nonlinear"] = key(doc="`nonlinear`")
    E: float = key(gt=0, doc="Young's modulus", unit="force/length^2")
    nu: float = key(gt=-1, lt=0.5, doc="Poisson's ratio")
    A: float = key(gt=0, doc="area", unit="length^2")
    I1: float = key(gt=0, doc="second moment about d1", unit="length^4")
    I2: float = key(gt=0, doc="second moment about d2", unit="length^4")
    J: float | None = key(None, gt=0, doc="torsion constant", default_doc="I1 + I2",
                          unit="length^4")
    GA1: float | None = key(None, gt=0, doc="shear stiffness along d1", default_doc="5/6 G A",
                            unit="force")
    GA2: float | None = key(None, gt=0, doc="shear stiffness along d2", default_doc="5/6 G A",
                            unit="force")
    contraction: bool = key(True, doc="lateral contraction alpha from the traction-free "
                            "condition (false: alpha = 1)")
    mass_per_length: float | None = key(None, gt=0, doc="mass per unit length",
                                        unit="mass/length")
    rotary_inertia: Vec3 | None = key(None, ge=0, doc=_INERTIA_DOC, unit="mass*length")


@schema_class
class SectionStation(Schema):
    """One station of a section that varies along the rod: its arc length and its section."""

    __schema_name__ = "station"
    __schema_lazy__ = _LAZY_SPEC

    s: float = key(ge=0, doc="arc length of the station", unit="length")
    spec: Spec | None = key(None, doc="a calculator spec inline (solved once)")
    file: str | None = key(None, doc="a crosssections result JSON or a spec file (relative to "
                           "the scene's folder)")
    stiffness: Matrix6 | None = key(None, shape=(6, 6), doc="6x6 stiffness, order (eta1, eta2, "
                                    "eta3, nu1, nu2, nu3)")
    mass: Matrix6 | None = key(None, shape=(6, 6), doc="6x6 mass matrix, order (v1, v2, v3, w1, "
                               "w2, w3) (with `stiffness`)")

    def __check__(self):
        forms = [k for k in ("spec", "file", "stiffness") if getattr(self, k) is not None]
        if len(forms) != 1:
            raise Invalid("", f"needs exactly one of spec, file, stiffness, got "
                          f"{forms or 'none'}")
        if self.mass is not None and self.stiffness is None:
            raise Invalid("mass", "goes with stiffness (a spec or result file gives its own "
                          "mass)")


@schema_class
class SectionStations(Schema):
    """A section varying along the rod: 6x6 stiffness and mass interpolated linearly in s
    between stations (rodfem.stations), each spec solved once."""

    __schema_select__ = "stations"
    __schema_name__ = "stations"

    stations: tuple[SectionStation, ...] = key(
        min_items=2, doc="the stations, s increasing from 0 (the start) to L (the end)")

    def __check__(self):
        s = [st.s for st in self.stations]
        if any(b <= a for a, b in zip(s, s[1:])):
            raise Invalid("stations", f"the arc lengths s must increase strictly, got {s}")


SectionBlock = (SectionMatrix | SectionFile | SectionSpec | SectionNonlinear | SectionStations
                | SectionNumbers)
