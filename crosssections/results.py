"""Section results: one frozen dataclass per analysis, gathered in :class:`SectionResults`.

``SectionResults.to_dict()`` gives the calculator's JSON (issue 2, section 5): the keys
``area, EA, centroid, elastic_centroid, EI, EI1, EI2, EI12, principal_angle, GJ, shear_center,
shear_stiffness, mass_per_length, mass_centroid, stiffness_matrix, mass_matrix`` and, where they
apply, ``J``, ``warping_constant`` and the design properties (section moduli, plastic moduli,
radii of gyration, perimeter), all in the spec's axes, plus the detailed results of each
analysis (:mod:`crosssections.schema.results` declares every key), ``error_estimate`` (the
relative discretisation error of those keys, :mod:`crosssections.accuracy`) and, with
``mesh.accuracy``, ``accuracy`` (the refinement that reached it).

A result is also the way to look at it: ``print(res)`` shows the calculator's table,
``res.KEY`` reads any key of the JSON (``res.GJ``, ``res.EI1``, ``res.stiffness_matrix``; the
analyses' own results stay where they are: ``res.torsion.GJ``), and ``res.plot()`` draws the
section with its centres and principal axes (matplotlib).

EI1, EI2, EI12 have the rod's meaning (the 6x6's bending block, order (nu1, nu2) with
m1 = int x2 sigma33, m2 = -int x1 sigma33): EI1 = int E (x2 - e2)^2 dA (bending about s1),
EI2 = int E (x1 - e1)^2 dA, EI12 = -int E (x1 - e1)(x2 - e2) dA, about the elastic centroid e;
the tensor ``EI[a][b] = int E y_a y_b dA`` keeps its meaning (EI1 = EI[1][1], EI2 = EI[0][0],
EI12 = -EI[0][1]).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import field
from functools import cached_property
from typing import Any

import numpy as np

from crosssections.analysis.design import DesignProperties
from crosssections.analysis.shear import ShearProperties
from crosssections.analysis.torsion import TorsionProperties
from crosssections.analysis.warping import WarpingProperties
from crosssections.analysis.weighted import WeightedProperties
from crosssections.lean import dataclass


@dataclass(frozen=True)
class MeshInfo:
    """Attributes: cells and dofs (global), element degree, geometry order, mesh size, ranks,
    the number of connected parts of the section, and the mesher (``gmsh``, ``layered`` or
    ``file``)."""

    cells: int
    dofs: int
    degree: int
    geometry_order: int
    size: float | None
    ranks: int
    parts: int = 1
    mesher: str = "gmsh"


def _jsonable(v: Any) -> Any:
    if dataclasses.is_dataclass(v):
        return {f.name: _jsonable(getattr(v, f.name)) for f in dataclasses.fields(v)}
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, (tuple, list)):
        return [_jsonable(x) for x in v]
    if isinstance(v, dict):
        return {str(k): _jsonable(x) for k, x in v.items()}
    if isinstance(v, (np.floating, np.integer)):
        return v.item()
    return v


def _rod_bending(EI) -> dict[str, float]:
    """EI1, EI2, EI12 with the rod's meaning from EI[a][b] = int E y_a y_b dA (module
    docstring)."""
    EI = np.asarray(EI, dtype=float)
    return {"EI1": float(EI[1, 1]), "EI2": float(EI[0, 0]), "EI12": float(-EI[0, 1])}


@dataclass(frozen=True)
class SectionResults:
    """Everything computed for one section; fields not asked for are None.

    Attributes:
        name: the spec's name.
        mesh: mesh and discretisation info.
        weighted, torsion, shear, warping: per-analysis results.
        stiffness_matrix: 6x6 about the origin, order (eta1, eta2, eta3, nu1, nu2, nu3).
        classical_stiffness_matrix: 4x4 (eta3, nu1, nu2, nu3) with rigid shear.
        mass_matrix: 6x6 about the origin, order (v1, v2, v3, w1, w2, w3).
        timings: seconds per stage.
    """

    name: str
    mesh: MeshInfo
    weighted: WeightedProperties | None = None
    torsion: TorsionProperties | None = None
    shear: ShearProperties | None = None
    warping: WarpingProperties | None = None
    stiffness_matrix: np.ndarray | None = None
    classical_stiffness_matrix: np.ndarray | None = None
    mass_matrix: np.ndarray | None = None
    timings: dict = field(default_factory=dict)
    #: the fully coupled anisotropic analysis (issue 4), when run
    anisotropic: Any = None
    #: the design properties (section moduli, plastic moduli, radii of gyration, perimeter)
    design: DesignProperties | None = None
    #: the spec's units (:class:`crosssections.units.Units`, free text or None): labels only
    units: Any = None
    #: what :meth:`plot` draws (:class:`crosssections.pictures.SectionDrawing`; rank 0 only)
    drawing: Any = field(default=None, repr=False, compare=False)
    #: the relative error estimates (:mod:`crosssections.accuracy`), or None
    error_estimate: dict | None = None
    #: the accuracy loop's record (``mesh.accuracy``), or None
    accuracy: dict | None = None

    def __str__(self) -> str:
        from crosssections.table import format_table

        return format_table(self._dict)

    @cached_property
    def _dict(self) -> dict[str, Any]:
        return self.to_dict()

    def __getattr__(self, name: str) -> Any:
        # called only when the attribute is not a field: the JSON's keys, read-only
        if name.startswith("_"):
            raise AttributeError(name)
        d = self._dict
        if name in d:
            return d[name]
        raise AttributeError(f"{name!r} is not a key of these results (not computed, or no such "
                             f"key); keys: {sorted(d)}")

    def keys(self) -> list[str]:
        """The keys of :meth:`to_dict`, each readable as an attribute."""
        return list(self._dict)

    def plot(self, ax=None, *, mesh: bool | None = None):
        """The section (cells coloured by material) with its centroid, elastic centroid, shear
        centre and principal axes, in the spec's axes and units; returns the matplotlib Axes
        (rank 0; None on the other ranks)."""
        if self.drawing is None:
            return None
        from crosssections.pictures import section_axes

        return section_axes(self.drawing, self._dict, ax=ax, mesh=mesh)

    def to_dict(self) -> dict[str, Any]:
        """The calculator's JSON: the contract keys first, then every analysis in full."""
        out: dict[str, Any] = {"name": self.name}
        w, t, s, wp = self.weighted, self.torsion, self.shear, self.warping
        if w is not None:
            out.update(area=w.area, EA=w.EA, centroid=list(w.centroid),
                       elastic_centroid=list(w.elastic_centroid), EI=_jsonable(w.EI),
                       **_rod_bending(w.EI), principal_angle=w.principal_angle,
                       principal_angle_deg=math.degrees(w.principal_angle),
                       mass_per_length=w.mass_per_length, mass_centroid=list(w.mass_centroid))
        if t is not None:
            out["GJ"] = t.GJ
            if t.J is not None:
                out["J"] = t.J
        if s is not None:
            out.update(shear_center=list(s.shear_center),
                       shear_stiffness=_jsonable(s.shear_stiffness))
        if wp is not None:
            out["EGamma"] = wp.EGamma
            if wp.warping_constant is not None:
                out["warping_constant"] = wp.warping_constant
        an = self.anisotropic
        if an is not None:  # the contract keys the scalar analyses did not give
            for k, v in (("area", an.area), ("EA", an.EA), ("centroid", list(an.centroid)),
                         ("elastic_centroid", list(an.tension_center)), ("EI", _jsonable(an.EI)),
                         *_rod_bending(an.EI).items(),
                         ("principal_angle", an.principal_angle),
                         ("principal_angle_deg", math.degrees(an.principal_angle)),
                         ("GJ", an.GJ),
                         ("shear_center", list(an.shear_center)),
                         ("shear_stiffness", _jsonable(an.shear_stiffness)),
                         ("mass_per_length", an.mass_per_length),
                         ("mass_centroid", list(an.mass_center))):
                out.setdefault(k, v)
        dp = self.design
        if dp is not None:
            for f in dataclasses.fields(dp):
                v = getattr(dp, f.name)
                if v is not None and not f.name.startswith("extreme_"):
                    out[f.name] = _jsonable(v)
        if self.stiffness_matrix is not None:
            out["stiffness_matrix"] = self.stiffness_matrix.tolist()
        if self.classical_stiffness_matrix is not None:
            out["classical_stiffness_matrix"] = self.classical_stiffness_matrix.tolist()
        if self.mass_matrix is not None:
            out["mass_matrix"] = self.mass_matrix.tolist()
        if self.error_estimate is not None:
            out["error_estimate"] = _jsonable(self.error_estimate)
        if self.accuracy is not None:
            out["accuracy"] = _jsonable(self.accuracy)
        out["details"] = {k: _jsonable(v) for k, v in (
            ("weighted", w), ("torsion", t), ("shear", s), ("warping", wp),
            ("anisotropic", an), ("design", dp)) if v is not None}
        if self.units is not None:
            out["units"] = (self.units if isinstance(self.units, str) else
                            {k: v for k, v in _jsonable(self.units).items() if v is not None})
        out["mesh"] = _jsonable(self.mesh)
        out["timings"] = dict(self.timings)
        out["conventions"] = {
            "stiffness_matrix": "order (eta1, eta2, eta3, nu1, nu2, nu3) = (shear 1, shear 2, "
                                "extension, bending about s1, bending about s2, torsion), about "
                                "the origin of the spec's axes",
            "mass_matrix": "order (v1, v2, v3, w1, w2, w3), about the origin",
            "EI": "EI[a][b] = int E y_a y_b dA about the elastic centroid (y = x - e)",
            "EI1": "the rod's EI1 (6x6 nu1 nu1 about e): int E y2^2 dA, bending about s1; EI2 = "
                   "int E y1^2 dA (about s2); EI12 = -int E y1 y2 dA (the nu1 nu2 entry); "
                   "EI1 = EI[1][1], EI2 = EI[0][0], EI12 = -EI[0][1]",
            "elastic_centroid": "modulus-weighted centroid e; the rod scene's tension_center",
            "shear_center": "Trefftz (energy) shear centre, where torsion decouples from shear",
            "shear_stiffness": "energy-consistent: inverse of int tau.tau/G of the flexure "
                               "solution at the shear centre (details.shear has Cowper's)",
            "principal_angle": "radians from s1 to principal bending axis 1, |angle| <= pi/4 "
                               "(principal_angle_deg: the same in degrees)",
        }
        if an is not None:
            out["conventions"]["anisotropic"] = (
                "fully coupled 6x6 (Giavotto/ANBA method, details.anisotropic); for sections "
                "that need it, EA and EI are the classical 4x4's entries about the tension "
                "centre (elastic_centroid), GJ the 4x4's torsion entry, shear_stiffness at the "
                "shear centre (where shear forces cause no twist)")
        return out
