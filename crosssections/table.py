"""The calculator's printed table: every quantity of the JSON with its meaning and its unit.

:func:`format_table` turns the calculator's JSON (:meth:`SectionResults.to_dict`) into the
table that ``python -m crosssections analyze`` prints and ``print(results)`` shows. Units come
from the dimensions that the output schema declares for each key
(:mod:`crosssections.schema.results`, ``unit="force*length^2"``) and the spec's ``units``
(:class:`crosssections.units.Units`): with ``units: {length: mm, force: N}`` every value carries
its unit (``N·mm²``); without them the table says once that the numbers are in the spec's
consistent units.
"""

from __future__ import annotations

import math
from functools import cache
from typing import Any

__all__ = ["format_table", "units_of", "unit_label", "stresses_text"]


@cache
def _dimensions() -> dict[str, str]:
    """'KEY' and 'details.BLOCK.KEY' -> the dimension the output schema declares."""
    from crosssections.schema.core import fields_of
    from crosssections.schema.results import (
        AnisotropicDetails,
        CalculatorOutput,
        ShearDetails,
        Stresses,
        TorsionDetails,
        WarpingDetails,
        WeightedDetails,
    )

    out: dict[str, str] = {}
    for f, _, fi in fields_of(CalculatorOutput):
        if fi.unit:
            out[f.name] = fi.unit
    for block, cls in (("weighted", WeightedDetails), ("torsion", TorsionDetails),
                       ("shear", ShearDetails), ("warping", WarpingDetails),
                       ("anisotropic", AnisotropicDetails), ("stresses", Stresses)):
        for f, _, fi in fields_of(cls):
            if fi.unit:
                out[f"{block}.{f.name}"] = fi.unit
    return out


def units_of(d: dict) -> Any:
    """The :class:`~crosssections.units.Units` of a calculator JSON (its ``units`` key), or
    None (consistent units, not named)."""
    u = d.get("units")
    if not isinstance(u, dict) or not any(u.get(k) for k in ("length", "force", "mass", "time")):
        return None
    from crosssections.units import Units

    return Units(**{k: u.get(k) for k in ("length", "force", "mass", "time")})


def unit_label(key: str, units: Any) -> str:
    """The unit of a JSON key (``EI1``, ``details.weighted.EI_principal``) in ``units``."""
    from crosssections.units import label

    dim = _dimensions().get(key.removeprefix("details."))
    return label(dim, units) if dim else ""


def _g(v: float) -> str:
    return f"{v: .6g}"


def _vec(v) -> str:
    return "(" + ", ".join(f"{x:.6g}" for x in v) + ")"


def format_table(d: dict) -> str:
    """A readable table of the calculator's results (one row per quantity: what it is, its
    value, its unit)."""
    units = units_of(d)
    rows: list[tuple[str, str, str]] = []

    def add(label, key, fmt=_g, value=None, unit_key=None):
        v = d.get(key) if value is None else value
        if v is None:
            return
        rows.append((label, fmt(v), unit_label(unit_key or key, units)))

    w = d.get("details", {}).get("weighted", {})
    add("area A", "area")
    add("centroid (s1, s2)", "centroid", _vec)
    if "perimeter" in d:
        add("perimeter (outer, all boundaries)", "perimeter", _vec,
            value=(d["perimeter"], d.get("perimeter_total", d["perimeter"])))
    add("axial stiffness EA", "EA")
    add("elastic centroid e (tension centre)", "elastic_centroid", _vec)
    add("EI1 = int E (x2-e2)^2, about s1", "EI1")
    add("EI2 = int E (x1-e1)^2, about s2", "EI2")
    add("EI12 = -int E (x1-e1)(x2-e2)", "EI12")
    add("principal angle, s1 to p1", "principal_angle_deg")
    if "EI_principal" in w:
        add("principal EI (about p1, p2)", "details.weighted.EI_principal", _vec,
            value=w["EI_principal"])
    add("radii of gyration (s1, s2)", "radii_of_gyration", _vec)
    add("radii of gyration (p1, p2)", "radii_of_gyration_principal", _vec)
    for key, axes in (("section_moduli", (("s1", "+x2, -x2"), ("s2", "+x1, -x1"))),
                      ("section_moduli_principal", (("p1", "+, -"), ("p2", "+, -")))):
        if key in d:
            for (ax, sides), z in zip(axes, d[key]):
                add(f"section modulus Z, {ax} ({sides})", key, _vec, value=z)
    add("plastic modulus S (s1, s2)", "plastic_moduli", _vec)
    add("plastic modulus S (p1, p2)", "plastic_moduli_principal", _vec)
    add("plastic moment Mp (s1, s2)", "plastic_moments", _vec)
    add("plastic moment Mp (p1, p2)", "plastic_moments_principal", _vec)
    add("plastic centroid (s1, s2 PNAs)", "plastic_centroid", _vec)
    add("torsional stiffness GJ", "GJ")
    add("torsion constant J", "J")
    t = d.get("details", {}).get("torsion", {})
    if "GJ_unwarped" in t:
        add("GJ with warping neglected", "details.torsion.GJ_unwarped", value=t["GJ_unwarped"])
    add("shear centre (Trefftz)", "shear_center", _vec)
    s = d.get("details", {}).get("shear", {})
    if s:
        add("shear centre (flexure resultant)", "details.shear.shear_center_flexure", _vec,
            value=s["shear_center_flexure"])
        K = d["shear_stiffness"]
        add("shear stiffness K11, K22, K12", "shear_stiffness", _vec,
            value=(K[0][0], K[1][1], K[0][1]))
        add("shear factors (energy)", "details.shear.shear_factors", _vec,
            value=s["shear_factors"])
        add("shear factors (Cowper)", "details.shear.shear_factors_cowper", _vec,
            value=s["shear_factors_cowper"])
        parts = d.get("mesh", {}).get("parts", 1)
        if parts > 1:
            rows.append(("  note", f"{parts} disconnected parts, tied by rigid diaphragms: the "
                                   "shear factors compare K with G A of all parts and lose their "
                                   "single-section meaning (Cowper's assumes one connected "
                                   "section)", ""))
    add("warping constant Gamma", "warping_constant")
    add("E Gamma", "EGamma")
    add("mass per length", "mass_per_length")
    add("mass centroid", "mass_centroid", _vec)
    width = max(len(r[0]) for r in rows) if rows else 10
    vw = max((len(r[1]) for r in rows if r[0] != "  note"), default=10)
    lines = [_heading(d, units)]
    for a, b, u in rows:
        lines.append(f"{a:<{width}}  {b}" if a == "  note" else
                     f"{a:<{width}}  {b:<{vw}}  {u}".rstrip())
    an = d.get("details", {}).get("anisotropic")
    L = unit_label("elastic_centroid", units)
    if an:
        lines.append("")
        lines.append("anisotropic analysis (fully coupled, Giavotto/ANBA):")
        lines.append(f"  elastic centroid {_vec(an['tension_center'])}, shear "
                     f"centre {_vec(an['shear_center'])}, mass centre "
                     f"{_vec(an['mass_center'])}{' ' + L if L else ''}")
    for key, title in (("stiffness_matrix", "6x6 stiffness (eta1 eta2 eta3 nu1 nu2 nu3)"),
                       ("classical_stiffness_matrix", "4x4 classical stiffness (eta3 nu1 nu2 "
                                                      "nu3)"),
                       ("mass_matrix", "6x6 mass (v1 v2 v3 w1 w2 w3)")):
        if key in d:
            lines.append("")
            lines.append(title + ", about the origin" + _matrix_units(key, units) + ":")
            for row in d[key]:
                lines.append("  " + " ".join(f"{x: 11.4e}" for x in row))
    m = d.get("mesh", {})
    if m:
        lines.append("")
        parts = m.get("parts", 1)
        lines.append(f"mesh: {m['cells']} cells, {m['dofs']} dofs, P{m['degree']} on order-"
                     f"{m['geometry_order']} geometry, {m['ranks']} rank(s)"
                     + (f", {parts} disconnected parts" if parts > 1 else ""))
    lines += estimate_lines(d)
    for wmsg in d.get("warnings", []):
        lines.append(f"warning: {wmsg}")
    return "\n".join(lines)


#: the estimated keys in the order printed, with their labels
_ESTIMATED = (("GJ", "GJ"), ("J", "J"), ("shear_center", "shear centre"),
              ("shear_stiffness", "shear stiffness"), ("stiffness_matrix", "6x6 stiffness"),
              ("classical_stiffness_matrix", "4x4"), ("EGamma", "E Gamma"),
              ("warping_constant", "Gamma"), ("area", "A"), ("EA", "EA"), ("EI", "EI"),
              ("mass_matrix", "6x6 mass"), ("stresses", "stresses"))


def estimate_lines(d: dict) -> list[str]:
    """The error-estimate and accuracy lines of the table (none without ``error_estimate``)."""
    e = d.get("error_estimate")
    if not e:
        return []
    if e.get("max") is None:
        return [f"error estimate: {e.get('note', 'none')}"]
    m = e.get("mesh", {})
    parts = [f"{label} {e[k]:.1e}" for k, label in _ESTIMATED if e.get(k) is not None]
    where = (f"degree {m.get('degree')} on the same mesh" if e["method"] == "p+1" else
             f"{m.get('cells')} cells at size {m.get('size', 0) or 0:.4g}")
    lines = [f"error estimate (relative, {e['method']}: {where}, {e.get('time', 0.0):.2f} s): "
             f"max {e['max']:.1e}"]
    line = " "
    for p in parts:
        if len(line) + len(p) + 2 > 98:
            lines.append(line.rstrip(","))
            line = " "
        line += f" {p},"
    if line.strip():
        lines.append(line.rstrip(","))
    a = d.get("accuracy")
    if a:
        lv = a["levels"]
        lines.append(f"accuracy {a['tol']:.1e}: {'reached' if a['reached'] else 'NOT reached'} "
                     f"after {len(lv)} level(s) (" + ", ".join(
                         f"{x['cells']} cells: {x['estimate']:.1e}" for x in lv)
                     + f"), {a['time']:.2f} s" + (f"; {a['message']}" if a.get("message")
                                                  else ""))
    return lines


def _heading(d: dict, units: Any) -> str:
    name = d.get("name") or "section"
    if units is None:
        note = d.get("units") if isinstance(d.get("units"), str) else ""
        return (f"{name}: in the spec's consistent units" + (f" ({note})" if note else "")
                + " (add units: {length: mm, force: N} to the spec to label them)")
    named = ", ".join(f"{k} {getattr(units, k)}" for k in ("length", "force", "mass", "time")
                      if getattr(units, k))
    return f"{name}: units {named}"


def _matrix_units(key: str, units: Any) -> str:
    from crosssections.units import label

    if units is None:
        return ""
    if key == "mass_matrix":
        parts = [label(x, units) for x in ("mass/length", "mass", "mass*length")]
        what = "mass/length (v v), mass (v w), mass*length (w w)"
    else:
        parts = [label(x, units) for x in ("force", "force*length", "force*length^2")]
        what = ("force (shear, extension), force*length (couplings), force*length^2 (bending, "
                "torsion)")
    if not all(parts):
        return ""
    return f" [{what}: {', '.join(parts)}]"


def stresses_text(d: dict) -> str:
    """The stress lines of the table (``--stress``), with units."""
    units = units_of(d)
    s = d["stresses"]
    S = unit_label("details.stresses.sigma33_max", units)
    L = unit_label("details.stresses.sigma33_max_at", units)
    S, L = (f" {S}" if S else ""), (f" {L}" if L else "")
    if "extremes" in s:
        lines = [f"ply stresses (material axes: 1 fibre, 3 ply normal) for {s['resultants']}"
                 f"{S}:"]
        for k in ("11", "22", "33", "23", "13", "12"):
            hi, lo = s["extremes"][f"stress{k}_max"], s["extremes"][f"stress{k}_min"]
            lines.append(f"  sigma{k}: max {hi[0]: .6g} at {_vec(hi[1])}, min {lo[0]: .6g} at "
                         f"{_vec(lo[1])}")
        return "\n".join(lines)
    lines = [f"stresses for {s['resultants']} at the origin:",
             f"  sigma33 max {s['sigma33_max']:.6g}{S} at {_vec(s['sigma33_max_at'])}{L}, "
             f"min {s['sigma33_min']:.6g}{S} at {_vec(s['sigma33_min_at'])}{L}",
             f"  |tau| max {s['tau_max']:.6g}{S} at {_vec(s['tau_max_at'])}{L}; von Mises max "
             f"{s['von_mises_max']:.6g}{S} at {_vec(s['von_mises_max_at'])}{L}"]
    if not all(math.isfinite(s[k]) for k in ("sigma33_max", "tau_max", "von_mises_max")):
        lines.append("  warning: non-finite stresses")
    return "\n".join(lines)
