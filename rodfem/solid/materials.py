"""Materials of the solid: isotropic (E, nu) or a general 6x6 Voigt stiffness, with density.

Voigt order (11, 22, 33, 23, 13, 12) with engineering shear strains (gamma_23 = 2 eps_23, ...),
components in the section axes (s1, s2, d3) at the station of the material point; on curved
beams the axes turn with the centreline's frame (see :meth:`Centerline.ufl_frame`).

Any object with ``voigt_stiffness()`` (6x6, section axes) and ``rho`` works as a material, so the
calculator's materials (``crosssections.materials``) can be passed directly.
"""

from __future__ import annotations

import numpy as np

from crosssections.lean import dataclass
from rodfem.solid.errors import SolidInputError

__all__ = ["Isotropic", "Anisotropic", "as_material", "isotropic_constants", "isotropic_voigt"]


def isotropic_voigt(E: float, nu: float) -> np.ndarray:
    """6x6 Voigt stiffness of an isotropic material (engineering shear strains)."""
    lam = E * nu / ((1 + nu) * (1 - 2 * nu))
    mu = E / (2 * (1 + nu))
    c = np.zeros((6, 6))
    c[:3, :3] = lam
    c[np.arange(3), np.arange(3)] += 2 * mu
    c[np.arange(3, 6), np.arange(3, 6)] = mu
    return c


@dataclass(frozen=True)
class Isotropic:
    """Isotropic linear elastic material.

    Attributes:
        E: Young's modulus (stress units). nu: Poisson's ratio, in (-1, 0.5).
        rho: mass density (mass per volume; only modal analysis and gravity need it).
    """

    E: float
    nu: float
    rho: float = 0.0

    def __post_init__(self):
        if not (self.E > 0):
            raise SolidInputError(f"material: E must be positive, got {self.E}")
        if not (-1.0 < self.nu < 0.5):
            raise SolidInputError(f"material: nu must lie in (-1, 0.5), got {self.nu}")
        if not (self.rho >= 0):
            raise SolidInputError(f"material: rho must be non-negative, got {self.rho}")

    @property
    def mu(self) -> float:
        """Shear modulus G."""
        return self.E / (2 * (1 + self.nu))

    @property
    def lmbda(self) -> float:
        """Lame's first parameter."""
        return self.E * self.nu / ((1 + self.nu) * (1 - 2 * self.nu))

    def voigt_stiffness(self) -> np.ndarray:
        return isotropic_voigt(self.E, self.nu)


@dataclass(frozen=True)
class Anisotropic:
    """General anisotropic linear elastic material: a symmetric positive definite 6x6 Voigt C.

    Attributes:
        C: 6x6 stiffness in the section axes (s1, s2, d3), order (11, 22, 33, 23, 13, 12).
        rho: mass density.
    """

    C: tuple
    rho: float = 0.0

    def __post_init__(self):
        c = np.asarray(self.C, dtype=float)
        if c.shape != (6, 6) or not np.all(np.isfinite(c)):
            raise SolidInputError("material: C must be a 6x6 matrix of finite numbers")
        if not np.allclose(c, c.T, rtol=1e-10, atol=1e-12 * np.abs(c).max()):
            raise SolidInputError("material: the Voigt stiffness C must be symmetric")
        if np.linalg.eigvalsh(c).min() <= 0:
            raise SolidInputError("material: the Voigt stiffness C must be positive definite")
        if not (self.rho >= 0):
            raise SolidInputError(f"material: rho must be non-negative, got {self.rho}")
        object.__setattr__(self, "C", tuple(map(tuple, c.tolist())))

    def voigt_stiffness(self) -> np.ndarray:
        return np.array(self.C)


def as_material(m) -> Isotropic | Anisotropic:
    """Accept an :class:`Isotropic`, an :class:`Anisotropic`, any object with
    ``voigt_stiffness()`` (and ``rho``), a 6x6 array, or a dict ``{E, nu, rho}`` /
    ``{C, rho}``."""
    if isinstance(m, Isotropic | Anisotropic):
        return m
    if isinstance(m, dict):
        if "C" in m or "stiffness" in m:
            return Anisotropic(m.get("C", m.get("stiffness")), float(m.get("rho", 0.0)))
        try:
            return Isotropic(float(m["E"]), float(m["nu"]), float(m.get("rho", 0.0)))
        except KeyError as e:
            raise SolidInputError(
                f"material {m!r}: give E and nu (isotropic) or C (6x6 Voigt stiffness)"
            ) from e
    if hasattr(m, "voigt_stiffness"):
        c = np.asarray(m.voigt_stiffness(), dtype=float)
        iso = isotropic_constants(c)
        rho = float(getattr(m, "rho", 0.0) or 0.0)
        if iso is not None:
            return Isotropic(*iso, rho=rho)
        return Anisotropic(c, rho)
    c = np.asarray(m, dtype=float)
    if c.shape == (6, 6):
        return Anisotropic(c)
    raise SolidInputError(f"cannot use {m!r} as a material")


def isotropic_constants(c: np.ndarray, rtol: float = 1e-10) -> tuple[float, float] | None:
    """(E, nu) if the Voigt matrix ``c`` is isotropic, else None."""
    c = np.asarray(c, dtype=float)
    mu = c[3, 3]
    lam = c[0, 1]
    e = mu * (3 * lam + 2 * mu) / (lam + mu)
    nu = lam / (2 * (lam + mu))
    if np.allclose(c, isotropic_voigt(e, nu), rtol=0, atol=rtol * np.abs(c).max()):
        return float(e), float(nu)
    return None
