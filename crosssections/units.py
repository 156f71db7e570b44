"""Units of the numbers: labels for printed quantities and picture axes.

Both tools compute in whatever consistent units the input is in (consistent units in,
consistent units out). ``units: {length: mm, force: N}`` in a spec or a scene says which
they are; every quantity the tools print then carries its unit, built from the dimension
that the schema declares for it (``unit="force*length^2"`` on ``EI1``: ``N·mm²``). Unit names
are checked with pint (Debian's python3-pint), so ``lenght: mm`` or ``length: furlongs2`` is an
input error; nothing is converted.
"""

from __future__ import annotations

import re

from crosssections import lean
from crosssections.schema.core import Invalid, Schema, key

__all__ = ["Units", "label", "with_unit", "DIMENSIONS"]

#: the base dimensions a schema's ``unit=`` may combine
DIMENSIONS = ("length", "force", "mass", "time")
_SUP = str.maketrans("0123456789-", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻")


@lean.dataclass(frozen=True)
class Units(Schema):
    """The units the numbers are in (labels only: nothing is converted)."""

    length: str | None = key(None, doc="unit of length, e.g. m, mm, in")
    force: str | None = key(None, doc="unit of force, e.g. N, kN, lbf")
    mass: str | None = key(None, doc="unit of mass", default_doc="force time^2 / length")
    time: str | None = key(None, doc="unit of time, e.g. s")

    def __check__(self):
        import pint
        ureg = _registry()
        for name, dim in (("length", "[length]"), ("force", "[length] * [mass] / [time] ** 2"),
                          ("mass", "[mass]"), ("time", "[time]")):
            u = getattr(self, name)
            if u is None:
                continue
            try:
                q = ureg.parse_units(u)
            except (pint.errors.UndefinedUnitError, ValueError, TypeError,
                    AttributeError) as e:
                raise Invalid(name, f"{u!r} is not a unit pint knows ({e})",
                              "e.g. length: mm, force: N") from None
            if q.dimensionality != ureg.get_dimensionality(dim):
                raise Invalid(name, f"{u!r} is not a unit of {name}")


_UREG = None


def _registry():
    global _UREG
    if _UREG is None:
        import pint
        _UREG = pint.UnitRegistry()
    return _UREG


def _symbol(unit: str) -> str:
    try:
        return f"{_registry().parse_units(unit):~P}"
    except Exception:  # checked by Units already; keep what was written
        return unit


def label(dimension: str | None, units: Units | None) -> str:
    """The unit of a quantity of ``dimension`` (``force*length^2``, ``1/time^2``, ``degree``,
    ...) in ``units``; '' when unknown or not given (consistent units)."""
    if not dimension:
        return ""
    if dimension in ("degree", "radian"):
        return "°" if dimension == "degree" else "rad"
    if units is None:
        return ""
    base = {k: getattr(units, k) for k in DIMENSIONS}
    if base["mass"] is None and None not in (base["force"], base["time"], base["length"]):
        base["mass"] = f"{base['force']}*{base['time']}**2/{base['length']}"
    num: list[str] = []
    den: list[str] = []
    for sign, part in _factors(dimension):
        name, exp = part
        u = base.get(name)
        if u is None:
            return ""
        sym = _symbol(u)
        if "/" in sym or "·" in sym:
            sym = f"({sym})"
        text = sym + (str(exp).translate(_SUP) if exp != 1 else "")
        (num if sign > 0 else den).append(text)
    out = "·".join(num) if num else "1"
    if den:
        out += "/" + ("·".join(den) if len(den) == 1 else "(" + "·".join(den) + ")")
    return out


def _factors(dimension: str):
    """[(+1 | -1, (base, exponent))] of ``a*b^2/c``."""
    out = []
    sign = 1
    for tok in re.split(r"([*/])", dimension.replace(" ", "")):
        if tok == "*":
            sign = 1 if sign > 0 else -1
            continue
        if tok == "/":
            sign = -1
            continue
        if not tok or tok == "1":
            continue
        name, _, exp = tok.partition("^")
        out.append((sign, (name, int(exp) if exp else 1)))
    return out


def with_unit(value_text: str, dimension: str | None, units: Units | None) -> str:
    """``value_text`` followed by its unit label, if any."""
    u = label(dimension, units)
    return f"{value_text} {u}" if u else value_text
