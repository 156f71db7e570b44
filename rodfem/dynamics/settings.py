"""The settings of a dynamic analysis (``analysis: {kind: dynamic, ...}``), checked before any
expensive work.

| key             | meaning                                                                  |
|-----------------|--------------------------------------------------------------------------|
| ``t_end``       | end time (> 0; the run starts at t = 0)                                  |
| ``dt``          | nominal time step; a step that does not converge is halved               |
| ``scheme``      | ``generalized_alpha`` (default) or ``energy_momentum``                    |
| ``rho_inf``     | generalized-alpha: spectral radius at infinite frequency, 0 <= rho <= 1   |
| ``output_every``| a history record every this many nominal steps (and at t_end)            |
| ``max_cuts``    | consecutive halvings of a failing step before the run stops              |
| ``initial``     | ``{velocity: [vx, vy, vz], angular_velocity: [wx, wy, wz], load_factor: l,`` |
|                 | ``steps: n}``: uniform spatial velocity and angular velocity at t = 0, from |
|                 | the reference or from the static state at load factor l (n load steps)   |
| ``damping``     | ``{mass: alpha, stiffness: beta}``: Rayleigh damping (scheme docstrings)  |

Each scheme integrates the rotations with its own incremental update (:mod:`rodfem.rotations`):
generalized-alpha the exponential map (``rod.rotation: incremental``), energy-momentum the Cayley
map (``rod.rotation: cayley``); :func:`rotation_for_scheme` tells the scene builder which.
"""

from __future__ import annotations

import numpy as np

from crosssections import lean
from rodfem.errors import SceneError

__all__ = ["DynamicSettings", "Damping", "SCHEMES", "DYNAMIC_KEYS", "rotation_for_scheme",
           "parse_dynamic", "check_dynamic"]

#: scheme -> the rotation strategy it integrates with
SCHEMES = {"generalized_alpha": "incremental", "energy_momentum": "cayley"}
DYNAMIC_KEYS = {"t_end", "dt", "scheme", "rho_inf", "output_every", "max_cuts", "initial",
                "damping"}


@lean.dataclass(frozen=True)
class Damping:
    """Rayleigh damping: ``mass`` alpha (1/time) times the momenta, ``stiffness`` beta (time)
    times the section stiffness acting on the strain rates."""

    mass: float = 0.0
    stiffness: float = 0.0

    def __post_init__(self):
        for k in ("mass", "stiffness"):
            v = getattr(self, k)
            if not (np.isfinite(v) and v >= 0):
                raise SceneError(f"analysis.damping.{k} must be a non-negative number, got {v!r}")

    @property
    def on(self) -> bool:
        return self.mass > 0 or self.stiffness > 0


@lean.dataclass(frozen=True)
class DynamicSettings:
    """A checked ``analysis`` block of kind ``dynamic`` (module docstring; times in the scene's
    time unit, velocities in length/time, angular velocities in rad/time)."""

    t_end: float
    dt: float
    scheme: str = "generalized_alpha"
    rho_inf: float = 1.0
    output_every: int = 1
    max_cuts: int = 10
    velocity: tuple[float, float, float] = (0.0, 0.0, 0.0)
    angular_velocity: tuple[float, float, float] = (0.0, 0.0, 0.0)
    load_factor: float = 0.0
    static_steps: int = 1
    damping: Damping = Damping()


def _typed(analysis):
    """The typed analysis block (:class:`rodfem.schema.scene.DynamicAnalysis`) of a mapping
    or of a parsed scene's analysis."""
    from rodfem.schema.scene import DynamicAnalysis
    if isinstance(analysis, DynamicAnalysis):
        return analysis
    from crosssections.schema.core import parse
    from rodfem.schema import _SceneSchemaError
    data = dict(analysis)
    data.setdefault("kind", "dynamic")
    return parse(DynamicAnalysis, data, "analysis", error=_SceneSchemaError)


def _kind(analysis) -> str | None:
    return analysis.get("kind") if isinstance(analysis, dict) else getattr(analysis, "kind", None)


def scheme_of(analysis) -> str:
    return _typed(analysis).scheme


def rotation_for_scheme(analysis, requested: str | None) -> str:
    """The rotation strategy of the scheme (module docstring); a different ``rod.rotation`` is
    an error that names the fix."""
    scheme = scheme_of(analysis)
    need = SCHEMES[scheme]
    if requested is not None and requested != need:
        raise SceneError(f"analysis.scheme: {scheme} integrates the rotations with rod.rotation: "
                         f"{need}, not {requested!r}: remove rod.rotation or set it to {need}")
    return need


def check_dynamic(analysis, rotation: str | None) -> str | None:
    """For the scene builder: None unless ``analysis.kind`` is dynamic; then every setting is
    checked (before any expensive work) and the scheme's rotation strategy returned."""
    if _kind(analysis) != "dynamic":
        return None
    parse_dynamic(analysis)
    return rotation_for_scheme(analysis, rotation)


def parse_dynamic(analysis) -> DynamicSettings:
    """The settings of an ``analysis`` block of kind ``dynamic`` (typed, or a mapping checked
    against :class:`rodfem.schema.scene.DynamicAnalysis`)."""
    a = _typed(analysis)
    return DynamicSettings(
        t_end=a.t_end, dt=a.dt, scheme=a.scheme, rho_inf=a.rho_inf,
        output_every=a.output_every, max_cuts=a.max_cuts, velocity=a.initial.velocity,
        angular_velocity=a.initial.angular_velocity, load_factor=a.initial.load_factor,
        static_steps=a.initial.steps, damping=Damping(a.damping.mass, a.damping.stiffness))
