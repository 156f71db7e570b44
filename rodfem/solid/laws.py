"""Constitutive laws of the solid as pure UFL strain-energy densities (per reference volume).

- :class:`LinearElastic`: W = 1/2 eps : C : eps, eps = sym(grad u) (small strain).
- :class:`StVenantKirchhoff`: W = 1/2 E : C : E, E = (F^T F - I) / 2 (Green-Lagrange), with the
  full anisotropic Voigt C (the linear law's C, so both agree at small strain).
- :class:`NeoHookean`: compressible, W = mu/2 (tr(F^T F) - 3) - mu ln J + lambda/2 (ln J)^2
  (isotropic only; its small-strain limit is the linear law with the same lambda, mu).

For an anisotropic region the strain tensor is rotated into the section axes at the point,
``e_loc = Q^T e Q`` with ``Q = [D1 D2 D3](X)``, and written in Voigt order (11, 22, 33, 23, 13, 12)
with engineering shears. Each law states the quadrature degree its energy needs on P_p elements
(STACK_NOTES: UFL's estimate of 17 for a P2 neo-Hookean form costs 25x in assembly).
"""

from __future__ import annotations

import ufl

from crosssections.lean import dataclass
from rodfem.solid.errors import SolidInputError

__all__ = ["RegionMaterial", "Law", "LinearElastic", "StVenantKirchhoff", "NeoHookean", "LAWS",
           "voigt"]


@dataclass(frozen=True)
class RegionMaterial:
    """The UFL data of one region's material.

    Attributes:
        C: 6x6 Voigt stiffness (UFL, section axes), or None for isotropic.
        lmbda, mu: Lame constants (UFL), for isotropic regions.
        Q: 3x3 UFL frame [D1 D2 D3] at the point (anisotropic regions).
        rho: density (UFL).
    """

    C: object | None
    lmbda: object | None
    mu: object | None
    Q: object | None
    rho: object

    @property
    def isotropic(self) -> bool:
        return self.C is None


def voigt(e) -> ufl.core.expr.Expr:
    """Engineering Voigt vector (11, 22, 33, 2*23, 2*13, 2*12) of a symmetric tensor."""
    return ufl.as_vector([e[0, 0], e[1, 1], e[2, 2], 2 * e[1, 2], 2 * e[0, 2], 2 * e[0, 1]])


def _quadratic(e, m: RegionMaterial):
    """1/2 e : C : e for the strain tensor ``e`` (global components)."""
    if m.isotropic:
        return 0.5 * m.lmbda * ufl.tr(e) ** 2 + m.mu * ufl.inner(e, e)
    v = voigt(m.Q.T * e * m.Q)
    return 0.5 * ufl.dot(v, m.C * v)


class Law:
    """A hyperelastic law: ``energy(u, material)`` returns W per reference volume (UFL)."""

    name: str = ""
    nonlinear: bool = True

    def energy(self, u, m: RegionMaterial):
        raise NotImplementedError

    def quadrature_degree(self, p: int) -> int:
        """Quadrature degree for P_p displacements (exact for polynomial energies on affine
        cells)."""
        raise NotImplementedError

    def check(self, m: RegionMaterial) -> None:
        """Raise :class:`SolidInputError` if the law cannot take the material."""


class LinearElastic(Law):
    name = "linear"
    nonlinear = False

    def energy(self, u, m):
        return _quadratic(ufl.sym(ufl.grad(u)), m)

    def quadrature_degree(self, p):
        return max(2 * (p - 1), 1)


class StVenantKirchhoff(Law):
    name = "svk"

    def energy(self, u, m):
        F = ufl.Identity(3) + ufl.grad(u)
        E = 0.5 * (F.T * F - ufl.Identity(3))
        return _quadratic(E, m)

    def quadrature_degree(self, p):
        return max(4 * (p - 1), 2)


class NeoHookean(Law):
    name = "neo_hookean"

    def energy(self, u, m):
        F = ufl.Identity(3) + ufl.grad(u)
        J = ufl.det(F)
        lnJ = ufl.ln(J)
        return 0.5 * m.mu * (ufl.tr(F.T * F) - 3) - m.mu * lnJ + 0.5 * m.lmbda * lnJ**2

    def quadrature_degree(self, p):
        return max(4 * (p - 1), 2)

    def check(self, m):
        if not m.isotropic:
            raise SolidInputError(
                "law neo_hookean is isotropic; an anisotropic region needs law svk "
                "(St Venant-Kirchhoff with the 6x6 Voigt C)"
            )


LAWS: dict[str, type[Law]] = {
    "linear": LinearElastic,
    "svk": StVenantKirchhoff,
    "neo_hookean": NeoHookean,
}
