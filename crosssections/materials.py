"""Linear elastic materials of cross-section regions.

Voigt order everywhere: (11, 22, 33, 23, 13, 12) with engineering shear strains, so that
``sigma = C @ eps``. In the section frame, axes 1 and 2 are the section axes (s1, s2) and 3 is the
rod axis d3 = s1 x s2.

- :class:`Isotropic` (E, nu or G, rho).
- :class:`TransverselyIsotropic`, source 003 eq. (40): the plane of isotropy is the section plane
  (E*, nu*), the axis of symmetry the rod axis (E, nu), and the axial shear modulus G is an
  independent constant. ``nu`` is the axial Poisson ratio of (40): an axial stress sigma33 gives
  the in-plane strains e_aa = -nu sigma33 / E.
- :class:`Orthotropic` (E1, E2, E3, G12, G13, G23, nu12, nu13, nu23, rho) in material axes (1 the
  fibre, 2 transverse in the ply, 3 through the thickness); nu_ij is the strain in j under
  stress in i, nu_ij / E_i = nu_ji / E_j.
- :class:`Anisotropic`: a 6x6 Voigt stiffness in material axes (21 constants).

Every material validates its constants when made: a compliance that is not symmetric positive
definite raises :class:`~crosssections.errors.MaterialError` naming the material.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import field
from typing import Any

import numpy as np

from crosssections.errors import MaterialError
from crosssections.lean import dataclass

_VOIGT = ((0, 0), (1, 1), (2, 2), (1, 2), (0, 2), (0, 1))


def _require_positive(name: str, what: str, value: float) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError) as e:
        raise MaterialError(f"material '{name}': {what} must be a number, got {value!r}") from e
    if not math.isfinite(v) or v <= 0.0:
        raise MaterialError(f"material '{name}': {what} must be positive, got {value!r}")
    return v


def _check_spd(name: str, S: np.ndarray, what: str = "compliance") -> None:
    if not np.all(np.isfinite(S)):
        raise MaterialError(f"material '{name}': the {what} matrix has non-finite entries")
    if not np.allclose(S, S.T, rtol=1e-10, atol=1e-14 * np.abs(S).max()):
        raise MaterialError(f"material '{name}': the {what} matrix is not symmetric")
    w = np.linalg.eigvalsh(0.5 * (S + S.T))
    if w.min() <= 1e-12 * w.max():
        raise MaterialError(
            f"material '{name}': the elastic constants are not positive definite (smallest "
            f"eigenvalue of the {what} {w.min():.3g}); check the Poisson ratios against the moduli"
        )


def voigt_to_tensor(C: np.ndarray) -> np.ndarray:
    """4th-order stiffness tensor from a 6x6 Voigt matrix (engineering shear strains)."""
    T = np.empty((3, 3, 3, 3))
    for I, (i, j) in enumerate(_VOIGT):
        for J, (k, m) in enumerate(_VOIGT):
            v = C[I, J]
            T[i, j, k, m] = T[j, i, k, m] = T[i, j, m, k] = T[j, i, m, k] = v
    return T


def tensor_to_voigt(T: np.ndarray) -> np.ndarray:
    """6x6 Voigt matrix (engineering shear strains) from a 4th-order stiffness tensor."""
    C = np.empty((6, 6))
    for I, (i, j) in enumerate(_VOIGT):
        for J, (k, m) in enumerate(_VOIGT):
            C[I, J] = T[i, j, k, m]
    return C


def rotate_stiffness(C: np.ndarray, axes: np.ndarray) -> np.ndarray:
    """Express a Voigt stiffness given in material axes in the frame the axes are written in.

    Args:
        C: 6x6 stiffness in material axes.
        axes: 3x3 matrix whose rows are the material axes a1, a2, a3 as unit vectors in the
            target frame (orthonormal, right-handed).

    Returns:
        The 6x6 stiffness in the target frame: C'_ijkl = Q_pi Q_qj Q_rk Q_sl C_pqrs, Q = axes.
    """
    Q = np.asarray(axes, dtype=float)
    if not np.allclose(Q @ Q.T, np.eye(3), atol=1e-10):
        raise MaterialError("material axes are not orthonormal")
    T = voigt_to_tensor(np.asarray(C, dtype=float))
    Tr = np.einsum("pi,qj,rk,sl,pqrs->ijkl", Q, Q, Q, Q, T, optimize=True)
    return tensor_to_voigt(Tr)


def stress_transform(axes: np.ndarray) -> np.ndarray:
    """Voigt stress transformation(s) K with sigma_frame = K sigma_material (Bond's matrix).

    Args:
        axes: (3, 3) or (n, 3, 3): rows are the material axes in the target frame, as in
            :func:`rotate_stiffness`.

    Returns:
        K of shape (6, 6) or (n, 6, 6). With engineering shear strains the strains transform
        as eps_material = K^T eps_frame, so C_frame = K C K^T and sigma_material = K^-1 sigma.
    """
    Q = np.asarray(axes, dtype=float)
    single = Q.ndim == 2
    Q = Q.reshape(-1, 3, 3)
    A = np.swapaxes(Q, 1, 2)  # A[:, i, p] = component i (frame) of material axis p
    K = np.empty((len(Q), 6, 6))
    for I, (i, j) in enumerate(_VOIGT):
        for J, (p, q) in enumerate(_VOIGT):
            if p == q:
                K[:, I, J] = A[:, i, p] * A[:, j, p]
            else:
                K[:, I, J] = A[:, i, p] * A[:, j, q] + A[:, i, q] * A[:, j, p]
    return K[0] if single else K


def rotate_stiffness_many(C: np.ndarray, axes: np.ndarray) -> np.ndarray:
    """:func:`rotate_stiffness` for many axes at once: (n, 3, 3) axes -> (n, 6, 6) stiffnesses."""
    K = stress_transform(np.asarray(axes, dtype=float).reshape(-1, 3, 3))
    return np.einsum("nij,jk,nlk->nil", K, np.asarray(C, dtype=float), K, optimize=True)


def fibre_axes_many(angle_deg: float, tangents: np.ndarray) -> np.ndarray:
    """:func:`fibre_axes` for many in-plane directions: (n, 2) tangents -> (n, 3, 3) axes."""
    a = math.radians(angle_deg)
    t = np.asarray(tangents, dtype=float).reshape(-1, 2)
    t = t / np.linalg.norm(t, axis=1)[:, None]
    n = len(t)
    Q = np.zeros((n, 3, 3))
    Q[:, 0, :2] = math.sin(a) * t
    Q[:, 0, 2] = math.cos(a)
    Q[:, 1, :2] = math.cos(a) * t
    Q[:, 1, 2] = -math.sin(a)
    Q[:, 2, 0] = -t[:, 1]  # d3 x t
    Q[:, 2, 1] = t[:, 0]
    return Q


def fibre_axes(angle_deg: float, tangent: tuple[float, float] = (1.0, 0.0)) -> np.ndarray:
    """Material axes of a ply or filled region, as rows, in the section frame (s1, s2, d3).

    With t the in-plane direction (s1 for a filled region, the wall tangent for a ply):
    axis 1 = cos(a) d3 + sin(a) t, axis 2 = -sin(a) d3 + cos(a) t, axis 3 = d3 x t.
    """
    a = math.radians(angle_deg)
    t = np.array([tangent[0], tangent[1], 0.0])
    t /= np.linalg.norm(t)
    d3 = np.array([0.0, 0.0, 1.0])
    a1 = math.cos(a) * d3 + math.sin(a) * t
    a2 = -math.sin(a) * d3 + math.cos(a) * t
    a3 = np.cross(d3, t)
    return np.array([a1, a2, a3])


@dataclass(frozen=True)
class Material:
    """Base class: a named linear elastic material with a density (mass per volume)."""

    name: str
    rho: float

    #: True when the material is isotropic in the section plane with the axis as symmetry
    #: axis, so that the scalar Saint-Venant analysis (E, G, nu along the axis) is exact.
    transversely_isotropic_about_axis = False

    def voigt_stiffness(self) -> np.ndarray:
        """6x6 Voigt stiffness in material axes."""
        return np.linalg.inv(self.voigt_compliance())

    def voigt_compliance(self) -> np.ndarray:
        """6x6 Voigt compliance in material axes."""
        return np.linalg.inv(self.voigt_stiffness())

    def section_stiffness(self, axes: np.ndarray | None = None) -> np.ndarray:
        """6x6 Voigt stiffness in the section frame (s1, s2, d3) for the given material axes."""
        C = self.voigt_stiffness()
        return C if axes is None else rotate_stiffness(C, axes)

    def fibre_frame_stiffness(self) -> np.ndarray:
        """6x6 Voigt stiffness in the fibre frame (1 fibre, 2 transverse, 3 thickness), the
        frame that :func:`fibre_axes` turns into the section (1 -> d3 at angle 0)."""
        return self.voigt_stiffness()

    def saint_venant_constants(self) -> tuple[float, float, float]:
        """(E, G, nu) along the rod axis, for the scalar Saint-Venant analyses."""
        raise MaterialError(
            f"material '{self.name}' ({type(self).__name__}) is not transversely isotropic about "
            "the rod axis: the scalar Saint-Venant analysis does not apply; use the anisotropic "
            "section analysis"
        )

    def to_dict(self) -> dict[str, Any]:
        raise NotImplementedError


@dataclass(frozen=True)
class Isotropic(Material):
    """Isotropic material: Young's modulus E, Poisson ratio nu, density rho."""

    E: float = 0.0
    nu: float = 0.0
    #: yield strength (plastic moments of the design analysis), or None
    fy: float | None = None
    transversely_isotropic_about_axis = True

    def __post_init__(self) -> None:
        _require_positive(self.name, "E", self.E)
        if self.fy is not None:
            _require_positive(self.name, "fy", self.fy)
        if not (-1.0 < self.nu < 0.5):
            raise MaterialError(
                f"material '{self.name}': nu = {self.nu} is outside (-1, 0.5); an isotropic "
                "material is positive definite only there"
            )

    @property
    def G(self) -> float:
        return self.E / (2.0 * (1.0 + self.nu))

    def voigt_compliance(self) -> np.ndarray:
        E, nu, G = self.E, self.nu, self.G
        S = np.zeros((6, 6))
        S[:3, :3] = -nu / E
        S[np.arange(3), np.arange(3)] = 1.0 / E
        S[3, 3] = S[4, 4] = S[5, 5] = 1.0 / G
        return S

    def voigt_stiffness(self) -> np.ndarray:
        return np.linalg.inv(self.voigt_compliance())

    def saint_venant_constants(self) -> tuple[float, float, float]:
        return self.E, self.G, self.nu

    def to_dict(self) -> dict[str, Any]:
        out = {"type": "isotropic", "E": self.E, "nu": self.nu, "G": self.G, "rho": self.rho}
        return out if self.fy is None else {**out, "fy": self.fy}


@dataclass(frozen=True)
class TransverselyIsotropic(Material):
    """Transversely isotropic about the rod axis, source 003 eq. (40).

    E_plane, nu_plane: E*, nu* in the section plane; E, nu: along the axis (nu: in-plane strain
    -nu sigma33/E under axial stress); G: the axial shear modulus (independent).
    """

    E_plane: float = 0.0
    nu_plane: float = 0.0
    E: float = 0.0
    nu: float = 0.0
    G: float = 0.0
    #: yield strength along the axis (plastic moments of the design analysis), or None
    fy: float | None = None
    transversely_isotropic_about_axis = True

    def __post_init__(self) -> None:
        _require_positive(self.name, "E_plane (E*)", self.E_plane)
        if self.fy is not None:
            _require_positive(self.name, "fy", self.fy)
        _require_positive(self.name, "E (axial)", self.E)
        _require_positive(self.name, "G (axial shear modulus)", self.G)
        if not (-1.0 < self.nu_plane < 1.0):
            raise MaterialError(
                f"material '{self.name}': nu_plane = {self.nu_plane} is outside (-1, 1)"
            )
        _check_spd(self.name, self.voigt_compliance())

    def voigt_compliance(self) -> np.ndarray:
        Ep, nup, E, nu, G = self.E_plane, self.nu_plane, self.E, self.nu, self.G
        S = np.zeros((6, 6))
        S[0, 0] = S[1, 1] = 1.0 / Ep
        S[0, 1] = S[1, 0] = -nup / Ep
        S[0, 2] = S[2, 0] = S[1, 2] = S[2, 1] = -nu / E
        S[2, 2] = 1.0 / E
        S[3, 3] = S[4, 4] = 1.0 / G
        S[5, 5] = 2.0 * (1.0 + nup) / Ep
        return S

    def voigt_stiffness(self) -> np.ndarray:
        return np.linalg.inv(self.voigt_compliance())

    def fibre_frame_stiffness(self) -> np.ndarray:
        # the symmetry axis (3 here, the rod axis) becomes fibre axis 1; (1, 2) -> (2, 3)
        return rotate_stiffness(self.voigt_stiffness(), [[0, 1, 0], [0, 0, 1], [1, 0, 0]])

    def saint_venant_constants(self) -> tuple[float, float, float]:
        return self.E, self.G, self.nu

    def to_dict(self) -> dict[str, Any]:
        out = {"type": "transversely_isotropic", "E_plane": self.E_plane,
               "nu_plane": self.nu_plane, "E": self.E, "nu": self.nu, "G": self.G,
               "rho": self.rho}
        return out if self.fy is None else {**out, "fy": self.fy}


@dataclass(frozen=True)
class Orthotropic(Material):
    """Orthotropic material in material axes (1 fibre, 2 transverse in ply, 3 thickness)."""

    E1: float = 0.0
    E2: float = 0.0
    E3: float = 0.0
    G12: float = 0.0
    G13: float = 0.0
    G23: float = 0.0
    nu12: float = 0.0
    nu13: float = 0.0
    nu23: float = 0.0

    def __post_init__(self) -> None:
        for k in ("E1", "E2", "E3", "G12", "G13", "G23"):
            _require_positive(self.name, k, getattr(self, k))
        _check_spd(self.name, self.voigt_compliance())

    def voigt_compliance(self) -> np.ndarray:
        E1, E2, E3 = self.E1, self.E2, self.E3
        S = np.zeros((6, 6))
        S[0, 0], S[1, 1], S[2, 2] = 1 / E1, 1 / E2, 1 / E3
        S[0, 1] = S[1, 0] = -self.nu12 / E1
        S[0, 2] = S[2, 0] = -self.nu13 / E1
        S[1, 2] = S[2, 1] = -self.nu23 / E2
        S[3, 3], S[4, 4], S[5, 5] = 1 / self.G23, 1 / self.G13, 1 / self.G12
        return S

    def voigt_stiffness(self) -> np.ndarray:
        return np.linalg.inv(self.voigt_compliance())

    def to_dict(self) -> dict[str, Any]:
        keys = ("E1", "E2", "E3", "G12", "G13", "G23", "nu12", "nu13", "nu23")
        return {"type": "orthotropic", **{k: getattr(self, k) for k in keys}, "rho": self.rho}


@dataclass(frozen=True)
class Anisotropic(Material):
    """General anisotropic material: 6x6 Voigt stiffness C in material axes (21 constants)."""

    C: tuple[tuple[float, ...], ...] = field(default_factory=tuple)

    def __post_init__(self) -> None:
        C = np.asarray(self.C, dtype=float)
        if C.shape != (6, 6):
            raise MaterialError(
                f"material '{self.name}': 'anisotropic' must be a 6x6 matrix (Voigt order 11, 22, "
                f"33, 23, 13, 12), got shape {C.shape}"
            )
        _check_spd(self.name, C, "stiffness")

    def voigt_stiffness(self) -> np.ndarray:
        return np.asarray(self.C, dtype=float).copy()

    def voigt_compliance(self) -> np.ndarray:
        return np.linalg.inv(self.voigt_stiffness())

    def to_dict(self) -> dict[str, Any]:
        return {"type": "anisotropic", "C": [list(r) for r in self.C], "rho": self.rho}


_ORTHO_KEYS = ("E1", "E2", "E3", "G12", "G13", "G23", "nu12", "nu13", "nu23")


def material_from(name: str, m: Any) -> Material:
    """The material of a parsed spec entry (:mod:`crosssections.schema.spec_materials`: types,
    signs and which keys go together are checked there; the material checks its constants
    together, e.g. positive definiteness, and raises :class:`MaterialError` naming it)."""
    from crosssections.schema import spec_materials as sm

    if isinstance(m, sm.OrthotropicMaterial):
        return Orthotropic(name=name, rho=m.rho, **{k: getattr(m.orthotropic, k)
                                                    for k in _ORTHO_KEYS})
    if isinstance(m, sm.AnisotropicMaterial):
        return Anisotropic(name=name, rho=m.rho, C=tuple(tuple(r) for r in m.anisotropic))
    if isinstance(m, sm.TransverselyIsotropicMaterial):
        return TransverselyIsotropic(name=name, rho=m.rho, E_plane=m.E_plane,
                                     nu_plane=m.nu_plane, E=m.E, nu=m.nu, G=m.G, fy=m.fy)
    if not isinstance(m, sm.IsotropicMaterial):
        raise TypeError(f"material_from: not a parsed material: {m!r}")
    E, nu, G = m.E, m.nu, m.G
    if E is None:
        E = 2.0 * G * (1.0 + nu)
    elif nu is None:
        nu = E / (2.0 * G) - 1.0
    return Isotropic(name=name, rho=m.rho, E=E, nu=nu, fy=m.fy)


def parse_material(name: str, d: Mapping[str, Any]) -> Material:
    """Make a material from its spec entry (plain data), checked against the spec schema.

    Accepted forms: ``{"E", "nu" | "G", "rho"}`` (isotropic; any two of E, nu, G);
    ``{"E", "nu", "G", "E_plane", "nu_plane", "rho"}`` (transversely isotropic about the rod axis,
    source 003 (40); ``E*``/``nu*`` accepted for E_plane/nu_plane); ``{"orthotropic": {E1, E2, E3,
    G12, G13, G23, nu12, nu13, nu23}, "rho"}``; ``{"anisotropic": 6x6, "rho"}``. ``rho`` defaults
    to 0 (no mass). Errors are :class:`MaterialError` naming ``materials.NAME``.
    """
    from crosssections.schema.core import parse
    from crosssections.schema.spec import MaterialSchemaError
    from crosssections.schema.spec_materials import Material as MaterialSchema

    m = parse(MaterialSchema, d, f"materials.{name}", error=MaterialSchemaError)
    try:
        return material_from(name, m)
    except MaterialError as e:
        msg = str(e).replace(f"material '{name}':", f"materials.{name}:", 1)
        raise MaterialError(msg) from e
