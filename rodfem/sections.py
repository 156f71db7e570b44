"""From a scene's ``section:`` entry to a constitutive law (and a mass per length).

Accepted forms (README: Rod scenes):

* numbers: ``{EA, GA1, GA2, GJ, EI1, EI2}`` with optional ``EI12``, ``c33`` (stretch-twist
  coupling, source 001 (6.50), (6.57)), ``tension_center: [x1, x2]``, ``shear_center: [x1, x2]``
  (the offset law of source 003 (43a)-(45a)), ``mass_per_length``;
* ``{stiffness: 6x6}`` in the order (eta1, eta2, eta3, nu1, nu2, nu3), optional ``mass: 6x6`` or
  ``mass_per_length``;
* ``{file: path}``: a crosssections result JSON (has ``stiffness_matrix``) or a calculator spec
  (has ``regions``; JSON or YAML), solved with ``crosssections.analyze_spec``;
* ``{spec: {...}}``: a calculator spec inline;
* ``{law: nonlinear, E, nu, A, I1, I2, J?, GA1?, GA2?, contraction?}``: source 002's energy.

Only what the analysis needs is computed: numbers need no section solve; a spec is solved for
``stiffness`` only (``classical``, without the shear solve, for the Kirchhoff model), plus
``mass`` when gravity or inertia is used.

Restrained warping (:mod:`rodfem.warping`): the numbers and stiffness forms take ``EGamma``
(warping constant int E phi_S^2 dA), ``GJ_unwarped`` (G I_p, for the ``auto`` criterion) and
``warping_shear_stiffness`` (Benscoter's GD); a result file gives ``EGamma`` and
``details.torsion.GJ_unwarped``; a spec is solved for ``warping`` too when a support says
``warping: fixed``, and otherwise only once its torsion results (GJ / GJ_unwarped, which the
stiffness solve gives anyway) say that the section is open (a second section solve).
"""

from __future__ import annotations

import json
import pathlib

import numpy as np

from crosssections import lean
from rodfem.errors import SectionError
from rodfem.laws import (
    ConstitutiveLaw,
    NonlinearLaw,
    OffsetLaw,
    QuadraticLaw,
    check_stiffness,
    shear_center_from_stiffness,
)
from rodfem.warping import WarpingSection, open_thin_walled

__all__ = ["SectionData", "resolve_section", "SECTION_KEYS"]

_NUM_KEYS = ("EA", "GA1", "GA2", "GJ", "EI1", "EI2")
_INERTIA = {"mass_per_length", "rotary_inertia"}
_WARPING = {"EGamma", "GJ_unwarped", "warping_shear_stiffness"}
SECTION_KEYS = {
    "numbers": set(_NUM_KEYS) | {"EI12", "c33", "tension_center", "shear_center",
                                 } | _INERTIA | _WARPING,
    "stiffness": {"stiffness", "mass"} | _INERTIA | _WARPING,
    "file": {"file"} | _INERTIA,
    "spec": {"spec"} | _INERTIA,
    "nonlinear": {"law", "E", "nu", "A", "I1", "I2", "J", "GA1", "GA2", "contraction"}
    | _INERTIA,
}


@lean.dataclass
class SectionData:
    """Constitutive law and inertia of a section.

    ``mass_matrix``: 6x6 in the order (v1, v2, v3, w1, w2, w3) (DEVELOPERS.md), from a mass
    matrix, or diag(mu, mu, mu, J1, J2, J3) from ``mass_per_length`` and ``rotary_inertia``.
    """

    law: ConstitutiveLaw
    mass_per_length: float | None
    source: str
    analyses: tuple[str, ...] = ()
    mass_matrix: np.ndarray | None = None
    #: warping data (None: the section gives no warping constant)
    warping: WarpingSection | None = None
    #: the ``auto`` criterion: True for open thin-walled sections, None if undecidable
    open_section: bool | None = None
    #: the geometric area (a spec or a result file that gives it, law: nonlinear; else None)
    area: float | None = None


def _num(d, k, where="section"):
    try:
        v = float(d[k])
    except (TypeError, ValueError) as exc:
        raise SectionError(f"{where}.{k} must be a number, got {d[k]!r}") from exc
    if not np.isfinite(v):
        raise SectionError(f"{where}.{k} must be finite")
    return v


def _mass_from(d, M=None):
    if "mass_per_length" in d:
        m = _num(d, "mass_per_length")
        if m <= 0:
            raise SectionError("section.mass_per_length must be positive")
        return m
    if M is not None:
        M = np.asarray(M, float)
        if M.shape != (6, 6) or not M[0, 0] > 0:
            raise SectionError("section mass matrix must be 6x6 with a positive mass per length")
        return float(M[0, 0])
    return None


def _check_keys(d, allowed, kind):
    extra = sorted(set(d) - allowed)
    if extra:
        raise SectionError(f"unknown key(s) {extra} in section ({kind} form); allowed: "
                           f"{sorted(allowed)}")


def _embed_classical(K4) -> np.ndarray:
    """6x6 from a classical 4x4 (eta3, nu1, nu2, nu3): shear rows rigid (1e6 x the largest
    entry), which the Kirchhoff model never reads (its shear strains vanish)."""
    K4 = np.asarray(K4, dtype=float)
    if K4.shape != (4, 4):
        raise SectionError("classical_stiffness_matrix must be 4x4 (eta3, nu1, nu2, nu3)")
    K = np.zeros((6, 6))
    K[2:, 2:] = K4
    K[0, 0] = K[1, 1] = 1e6 * np.abs(K4).max()
    return K


def resolve_section(sec, *, need_mass: bool = False, base_dir: str | pathlib.Path = ".",
                    comm=None, shear: bool = True, warping: str = "none") -> SectionData:
    """Build the constitutive law (and inertia) of a scene's ``section`` entry; see
    :func:`_resolve`.

    ``warping``: ``none`` (no support can hold the warping), ``auto`` (a clamp with
    ``warping: auto``: the warping constant is needed if the section is open) or ``required``
    (a support with ``warping: fixed``).
    """
    if not isinstance(sec, dict):  # a parsed scene's section block (rodfem.schema.scene)
        from crosssections.schema.core import to_data
        sec = to_data(sec, drop_none=True)
    if "stations" in sec:
        return _resolve_stations(sec, need_mass=need_mass, base_dir=base_dir, comm=comm,
                                 shear=shear)
    data = _resolve(sec, need_mass=need_mass, base_dir=base_dir, comm=comm, shear=shear,
                    warping=warping)
    if warping == "required" and data.warping is None:
        raise SectionError("warping: fixed needs the section's warping constant: give "
                           "section.EGamma (numbers or stiffness), a result file with EGamma, or "
                           "a spec (isotropic regions)")
    if data.mass_matrix is None and data.mass_per_length is not None:
        J = np.zeros(3)
        if "rotary_inertia" in sec:
            try:
                J = np.asarray(sec["rotary_inertia"], dtype=float).reshape(3)
            except (TypeError, ValueError) as exc:
                raise SectionError("section.rotary_inertia must be [J1, J2, J3] (mass moments "
                                   "per length about d1, d2, d3)") from exc
            if np.any(J < 0) or not np.all(np.isfinite(J)):
                raise SectionError("section.rotary_inertia must be finite and non-negative")
        data.mass_matrix = np.diag([data.mass_per_length] * 3 + list(J))
    elif data.mass_matrix is not None:
        M = np.asarray(data.mass_matrix, dtype=float)
        if M.shape != (6, 6) or not np.allclose(M, M.T, atol=1e-12 * np.abs(M).max()):
            raise SectionError("section mass matrix must be a symmetric 6x6")
        data.mass_matrix = M
    return data


def _resolve_stations(sec, *, need_mass, base_dir, comm, shear) -> SectionData:
    """``section: {stations: [...]}``: one law interpolated along s (:mod:`rodfem.stations`);
    each station's spec or file solved once (identical specs share one solve)."""
    import json as _json

    from rodfem.stations import StationLaw, StationTable
    stations = sec["stations"]
    if not isinstance(stations, list | tuple) or len(stations) < 2:
        raise SectionError("section.stations needs at least two stations [{s, spec | file | "
                           "stiffness, mass}, ...]")
    solved: dict[str, SectionData] = {}
    s_vals, Ks, Ms = [], [], []
    for k, st in enumerate(stations):
        st = dict(st)
        where = f"section.stations[{k}]"
        s_vals.append(float(st.pop("s")))
        forms = [f for f in ("spec", "file", "stiffness") if f in st]
        if len(forms) != 1:
            raise SectionError(f"{where} needs exactly one of spec, file, stiffness, got "
                               f"{forms or 'none'}")
        key = _json.dumps(st, sort_keys=True, default=str)
        if key not in solved:
            try:
                solved[key] = resolve_section(st, need_mass=need_mass, base_dir=base_dir,
                                              comm=comm, shear=shear, warping="none")
            except SectionError as exc:
                raise SectionError(f"{where}: {exc}") from exc
        d = solved[key]
        Ks.append(d.law.stiffness_matrix())
        if need_mass:
            if d.mass_matrix is None:
                raise SectionError(f"{where} gives no mass: add mass: 6x6 (with stiffness), or "
                                   "use a spec with densities or a result file with a "
                                   "mass_matrix")
            Ms.append(np.asarray(d.mass_matrix, dtype=float))
    if any(b <= a for a, b in zip(s_vals, s_vals[1:])):
        raise SectionError(f"section.stations: the arc lengths s must increase strictly, got "
                           f"{s_vals}")
    law = StationLaw(StationTable(np.array(s_vals), np.array(Ks)))
    mass = StationTable(np.array(s_vals), np.array(Ms)) if Ms else None
    label = f"{len(stations)} stations ({len(solved)} sections)"
    return SectionData(law, None if mass is None else float(mass.mean()[0, 0]), label,
                       mass_matrix=mass)


def _warping_numbers(sec, GJ, shear_center, source) -> tuple[WarpingSection | None, bool | None]:
    """Warping data from ``EGamma``, ``GJ_unwarped``, ``warping_shear_stiffness`` numbers."""
    vals = {}
    for k in _WARPING & set(sec):
        v = _num(sec, k)
        if not v > 0:
            raise SectionError(f"section.{k} = {v!r} must be positive")
        vals[k] = v
    if "EGamma" not in vals:
        if set(vals):
            raise SectionError(f"section: {sorted(vals)} without EGamma (the warping constant)")
        return None, None
    w = WarpingSection(vals["EGamma"], GJ=GJ, GJ_unwarped=vals.get("GJ_unwarped"),
                       warping_shear_stiffness=vals.get("warping_shear_stiffness"),
                       shear_center=shear_center, source=source)
    crit = open_thin_walled(GJ, w.GJ_unwarped)
    # EGamma without GJ_unwarped: the user asked for restrained warping
    return w, (True if crit is None else crit)


def _warping_from_results(res, label, warping):
    """(WarpingSection | None, open_section) from crosssections results."""
    t, wp, sh = res.torsion, res.warping, getattr(res, "shear", None)
    crit = None if t is None else open_thin_walled(t.GJ, t.GJ_unwarped)
    if wp is None:
        return None, crit
    xs = getattr(wp, "pole", None)
    if xs is None and sh is not None:
        xs = tuple(sh.shear_center)
    return WarpingSection(float(wp.EGamma), GJ=float(t.GJ), GJ_unwarped=float(t.GJ_unwarped),
                          warping_shear_stiffness=getattr(wp, "warping_shear_stiffness", None),
                          shear_center=None if xs is None else (float(xs[0]), float(xs[1])),
                          source=label), crit


def _warping_from_file(data, path):
    det = data.get("details", {}) or {}
    tor, wp = det.get("torsion", {}) or {}, det.get("warping", {}) or {}
    GJ = data.get("GJ", tor.get("GJ"))
    GJu = tor.get("GJ_unwarped")
    crit = open_thin_walled(None if GJ is None else float(GJ), None if GJu is None else float(GJu))
    if "EGamma" not in data:
        return None, crit
    xs = wp.get("pole", data.get("shear_center"))
    EG = float(data["EGamma"])
    if not EG > 0:
        raise SectionError(f"EGamma of {path.name} = {EG!r} must be positive")
    GD = wp.get("warping_shear_stiffness")
    return WarpingSection(EG, GJ=None if GJ is None else float(GJ),
                          GJ_unwarped=None if GJu is None else float(GJu),
                          warping_shear_stiffness=None if GD is None else float(GD),
                          shear_center=None if xs is None else (float(xs[0]), float(xs[1])),
                          source=f"result file {path.name}"), crit


def _resolve(sec, *, need_mass: bool = False, base_dir: str | pathlib.Path = ".",
             comm=None, shear: bool = True, warping: str = "none") -> SectionData:
    """Build the constitutive law of a scene's ``section`` entry.

    ``shear=False`` (the Kirchhoff model) asks a section solve for the classical 4x4 only
    (weighted and torsion analyses, no shear solve).
    """
    if not isinstance(sec, dict) or not sec:
        raise SectionError("section must be a mapping: numbers {EA, GA1, GA2, GJ, EI1, EI2}, "
                           "{stiffness: 6x6}, {file: ...}, {spec: {...}} or {law: nonlinear, ...}")
    if sec.get("law") == "nonlinear":
        _check_keys(sec, SECTION_KEYS["nonlinear"], "nonlinear")
        kw = {k: _num(sec, k) for k in ("E", "nu", "A", "I1", "I2", "J", "GA1", "GA2")
              if k in sec}
        missing = [k for k in ("E", "nu", "A", "I1", "I2") if k not in kw]
        if missing:
            raise SectionError(f"section (law: nonlinear) needs {missing}")
        law = NonlinearLaw(contraction=bool(sec.get("contraction", True)), **kw)
        return SectionData(law, _mass_from(sec), "nonlinear law (source 002)", area=kw["A"])
    if "law" in sec and sec["law"] not in ("quadratic", "nonlinear"):
        raise SectionError(f"section.law must be 'quadratic' or 'nonlinear', got {sec['law']!r}")
    if "stiffness" in sec:
        _check_keys(sec, SECTION_KEYS["stiffness"], "stiffness")
        try:
            K = np.asarray(sec["stiffness"], dtype=float)
        except (TypeError, ValueError) as exc:
            raise SectionError("section.stiffness must be a 6x6 list of numbers") from exc
        M = sec.get("mass")
        K = check_stiffness(K, what="section.stiffness")
        w, crit = _warping_numbers(sec, *shear_center_from_stiffness(K), "stiffness matrix")
        return SectionData(QuadraticLaw(K),
                           _mass_from(sec, M), "stiffness matrix",
                           mass_matrix=None if M is None or "mass_per_length" in sec
                           else np.asarray(M, float), warping=w, open_section=crit)
    if "file" in sec or "spec" in sec:
        kind = "file" if "file" in sec else "spec"
        _check_keys(sec, SECTION_KEYS[kind], kind)
        if kind == "file":
            path = pathlib.Path(sec["file"])
            if not path.is_absolute():
                path = pathlib.Path(base_dir) / path
            if not path.exists():
                raise SectionError(f"section.file {str(path)!r} does not exist")
            text = path.read_text()
            data = (json.loads(text) if path.suffix.lower() == ".json"
                    else _yaml_load(text, path))
            if not isinstance(data, dict):
                raise SectionError(f"section.file {str(path)!r} must hold a mapping")
            if "stiffness_matrix" not in data and "classical_stiffness_matrix" in data \
                    and not shear:
                K = check_stiffness(_embed_classical(data["classical_stiffness_matrix"]),
                                    what=f"classical_stiffness_matrix of {path.name}")
                w, crit = _warping_from_file(data, path)
                return SectionData(QuadraticLaw(K), _mass_from(sec, data.get("mass_matrix")),
                                   f"result file {path.name} (classical)", warping=w,
                                   open_section=crit, area=_area_of(data))
            if "stiffness_matrix" in data:
                K = check_stiffness(np.asarray(data["stiffness_matrix"], float),
                                    what=f"stiffness_matrix of {path.name}")
                M = data.get("mass_matrix")
                m = _mass_from(sec, M)
                if need_mass and m is None:
                    raise SectionError(f"{path.name} has no mass_matrix, and the scene needs the "
                                       "mass per length (gravity): add section.mass_per_length")
                w, crit = _warping_from_file(data, path)
                return SectionData(QuadraticLaw(K), m, f"result file {path.name}",
                                   mass_matrix=None if M is None or "mass_per_length" in sec
                                   else np.asarray(M, float), warping=w, open_section=crit,
                                   area=_area_of(data))
            if "regions" not in data:
                raise SectionError(f"section.file {path.name} is neither a crosssections result "
                                   "(stiffness_matrix) nor a spec (regions)")
            spec, label = str(path), f"spec file {path.name}"
        else:
            spec, label = sec["spec"], "inline spec"
            if not isinstance(spec, dict):
                raise SectionError("section.spec must be a mapping (a crosssections spec)")
        main = "stiffness" if shear else "classical"
        analyses = (main, "mass") if (need_mass and "mass_per_length" not in sec) else (main,)
        if warping == "required":
            analyses = analyses + ("warping",)
        try:
            import crosssections
            Section = crosssections.Section
        except (ImportError, AttributeError) as exc:
            raise SectionError("section.spec/file needs crosssections.Section, which this "
                               "installation does not provide") from exc
        # one Section: one mesh and one factorisation for every request below
        with Section(spec, comm) as csec:
            # the rod reports no section estimate: only a section spec's mesh.accuracy needs it
            estimate = getattr(csec.spec.mesh, "accuracy", None) is not None
            res = csec.results(analyses, estimate=estimate)
            if shear:
                K = check_stiffness(np.asarray(res.stiffness_matrix, float),
                                    what=f"stiffness matrix of the {label}")
            else:
                K = check_stiffness(_embed_classical(res.classical_stiffness_matrix),
                                    what=f"classical stiffness matrix of the {label}")
                label += " (classical)"
            M = getattr(res, "mass_matrix", None) if "mass" in analyses else None
            w, crit = _warping_from_results(res, label, warping)
            if warping == "auto" and w is None and crit:
                # an open section: its warping constant after all (the torsion solution is
                # already there: a few integrals; compact sections never get here)
                analyses = analyses + ("warping",)
                w, crit = _warping_from_results(csec.results(analyses, estimate=estimate),
                                                label, warping)
        area = next((float(x.area) for x in (getattr(res, "weighted", None),
                                             getattr(res, "anisotropic", None))
                     if getattr(x, "area", None) is not None), None)
        return SectionData(QuadraticLaw(K), _mass_from(sec, M), label, analyses,
                           mass_matrix=None if M is None else np.asarray(M, float),
                           warping=w, open_section=crit, area=area)
    # numbers
    _check_keys(sec, SECTION_KEYS["numbers"], "numbers")
    missing = [k for k in _NUM_KEYS if k not in sec]
    if missing:
        raise SectionError(f"section needs {missing} (or give stiffness: 6x6, file:, spec:)")
    v = {k: _num(sec, k) for k in _NUM_KEYS}
    for k, x in v.items():
        if not x > 0:
            raise SectionError(f"section.{k} = {x!r} must be positive")
    EI12 = _num(sec, "EI12") if "EI12" in sec else 0.0
    if "tension_center" in sec or "shear_center" in sec:
        if "c33" in sec:
            raise SectionError("section: c33 cannot be combined with tension/shear centres")

        def pair(k):
            p = np.asarray(sec.get(k, (0.0, 0.0)), float).reshape(-1)
            if p.shape != (2,) or not np.all(np.isfinite(p)):
                raise SectionError(f"section.{k} must be [x1, x2]")
            return (float(p[0]), float(p[1]))

        law = OffsetLaw(EA=v["EA"], GA1=v["GA1"], GA2=v["GA2"], GJ=v["GJ"], EI1=v["EI1"],
                        EI2=v["EI2"], EI12=EI12, tension_center=pair("tension_center"),
                        shear_center=pair("shear_center"))
        check_stiffness(law.stiffness_matrix())
        w, crit = _warping_numbers(sec, v["GJ"], law.shear_center, "numbers")
        return SectionData(law, _mass_from(sec), "numbers with offsets (source 003)",
                           warping=w, open_section=crit)
    K = np.diag([v["GA1"], v["GA2"], v["EA"], v["EI1"], v["EI2"], v["GJ"]])
    K[3, 4] = K[4, 3] = EI12
    if "c33" in sec:
        K[2, 5] = K[5, 2] = _num(sec, "c33")
    w, crit = _warping_numbers(sec, v["GJ"], (0.0, 0.0), "numbers")
    return SectionData(QuadraticLaw(check_stiffness(K)), _mass_from(sec), "numbers",
                       warping=w, open_section=crit)


def _area_of(data: dict) -> float | None:
    """The ``area`` of a result file (None if it gives none)."""
    a = data.get("area")
    return float(a) if isinstance(a, int | float) and a > 0 else None


def _yaml_load(text, path):
    import yaml
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise SectionError(f"section.file {path.name} is not valid YAML/JSON: {exc}") from exc
