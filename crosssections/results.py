"""Section results: one frozen dataclass per analysis, gathered in :class:`SectionResults`.

``SectionResults.to_dict()`` gives the calculator's JSON (issue 2, section 5): the keys
``area, EA, centroid, elastic_centroid, EI, principal_angle, GJ, shear_center, shear_stiffness,
mass_per_length, mass_centroid, stiffness_matrix, mass_matrix`` and, where they apply, ``J`` and
``warping_constant``, all in the spec's axes, plus the detailed results of each analysis.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from crosssections.analysis.shear import ShearProperties
from crosssections.analysis.torsion import TorsionProperties
from crosssections.analysis.warping import WarpingProperties
from crosssections.analysis.weighted import WeightedProperties


@dataclass(frozen=True)
class MeshInfo:
    """Attributes: cells and dofs (global), element degree, geometry order, mesh size, ranks,
    and the number of connected parts of the section."""

    cells: int
    dofs: int
    degree: int
    geometry_order: int
    size: float | None
    ranks: int
    parts: int = 1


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

    def to_dict(self) -> dict[str, Any]:
        """The calculator's JSON: the contract keys first, then every analysis in full."""
        out: dict[str, Any] = {"name": self.name}
        w, t, s, wp = self.weighted, self.torsion, self.shear, self.warping
        if w is not None:
            out.update(area=w.area, EA=w.EA, centroid=list(w.centroid),
                       elastic_centroid=list(w.elastic_centroid), EI=_jsonable(w.EI),
                       principal_angle=w.principal_angle, mass_per_length=w.mass_per_length,
                       mass_centroid=list(w.mass_centroid))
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
                         ("principal_angle", an.principal_angle), ("GJ", an.GJ),
                         ("shear_center", list(an.shear_center)),
                         ("shear_stiffness", _jsonable(an.shear_stiffness)),
                         ("mass_per_length", an.mass_per_length),
                         ("mass_centroid", list(an.mass_center))):
                out.setdefault(k, v)
        if self.stiffness_matrix is not None:
            out["stiffness_matrix"] = self.stiffness_matrix.tolist()
        if self.classical_stiffness_matrix is not None:
            out["classical_stiffness_matrix"] = self.classical_stiffness_matrix.tolist()
        if self.mass_matrix is not None:
            out["mass_matrix"] = self.mass_matrix.tolist()
        out["details"] = {k: _jsonable(v) for k, v in (
            ("weighted", w), ("torsion", t), ("shear", s), ("warping", wp),
            ("anisotropic", an)) if v is not None}
        out["mesh"] = _jsonable(self.mesh)
        out["timings"] = dict(self.timings)
        out["conventions"] = {
            "stiffness_matrix": "order (eta1, eta2, eta3, nu1, nu2, nu3) = (shear 1, shear 2, "
                                "extension, bending about s1, bending about s2, torsion), about "
                                "the origin of the spec's axes",
            "mass_matrix": "order (v1, v2, v3, w1, w2, w3), about the origin",
            "EI": "EI[a][b] = int E y_a y_b dA about the elastic centroid",
            "shear_center": "Trefftz (energy) shear centre, where torsion decouples from shear",
            "shear_stiffness": "energy-consistent: inverse of int tau.tau/G of the flexure "
                               "solution at the shear centre (details.shear has Cowper's)",
            "principal_angle": "radians from s1 to principal bending axis 1, |angle| <= pi/4",
        }
        if an is not None:
            out["conventions"]["anisotropic"] = (
                "fully coupled 6x6 (Giavotto/ANBA method, details.anisotropic); for sections "
                "that need it, EA and EI are the classical 4x4's entries about the tension "
                "centre (elastic_centroid), GJ the 4x4's torsion entry, shear_stiffness at the shear centre "
                "(where shear forces cause no twist)")
        return out
