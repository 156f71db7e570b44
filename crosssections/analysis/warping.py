"""Warping constant (Vlasov's sectorial moment of inertia) from the Saint-Venant warping function.

The warping displacement of non-uniform torsion about the shear centre S is alpha phi_S, with phi_S
the warping function with its pole at S and normalised so that it does no work on axial force or
bending: int E phi_S dA = 0 and int E y_a phi_S dA = 0 (Vlasov's principal sectorial coordinate;
for thin-walled open sections phi_S -> -omega, the sectorial coordinate). A change of pole adds a
linear function to phi, so phi_S is phi minus its E-weighted projection onto span{1, x1, x2}, and
the E-weighted warping constant is

    E Gamma = int E phi_S^2 dA        (Gamma = I_omega, length^6, for one material).

This is pole-independent and follows from phi alone (Trefftz's shear centre is exactly the pole
that makes phi_S E-orthogonal to y_a). It is the warping constant of Vlasov's restrained torsion
(EGamma alpha'' - GJ alpha = -m), meaningful for open thin-walled sections; for compact and closed
sections it is small and restrained warping is usually neglected.

Two by-products of the projection: the pole S itself, and Benscoter's warping shear stiffness.
Since phi_S = phi - x2s x1 + x1s x2 + const (the pole moved from the origin to S turns the
rotation field p = (-x2, x1) into p - (-x2s, x1s), and grad(phi) + p is pole-independent), the
coefficients give S = (x1s, x2s) = (-c2, c1). With warping amplitude alpha independent of the twist
rate nu3 (Benscoter), the torsional shear strain is nu3 p_S + alpha grad(phi_S) and its energy
1/2 [GJ nu3^2 + GD (nu3 - alpha)^2] with GD = int G |grad(phi_S)|^2 dA = G I_p(S) - GJ (the
Saint-Venant equation tested with phi_S gives int G grad(phi_S).p_S dA = -GD).
"""

from __future__ import annotations

import dolfinx
import ufl

import numpy as np

from crosssections.analysis.discretisation import SectionDiscretisation
from crosssections.lean import dataclass


@dataclass(frozen=True)
class WarpingProperties:
    """Attributes:
        EGamma: int E phi_S^2 dA (force x length^4).
        warping_constant: Gamma = EGamma / E for one material (length^6), else None.
        phi_S_coefficients: (c0, c1, c2) with phi_S = phi - (c0 + c1 x1 + c2 x2).
        pole: the pole S = (-c2, c1) of phi_S (spec axes): Trefftz's shear centre for one
            material (the shear analysis's ``shear_center``); for composites the E-weighted pole.
        warping_shear_stiffness: GD = int G |grad(phi_S)|^2 dA = G I_p(S) - GJ (force x length^2),
            Benscoter's shear stiffness of the warping (nu3 - alpha).
    """

    EGamma: float
    warping_constant: float | None
    phi_S_coefficients: tuple[float, float, float]
    pole: tuple[float, float] = (0.0, 0.0)
    warping_shear_stiffness: float | None = None


def compute_warping(disc: SectionDiscretisation, phi: dolfinx.fem.Function) -> WarpingProperties:
    """The warping constant and its by-products from the Saint-Venant warping function phi
    (:func:`~crosssections.analysis.torsion.solve_torsion`)."""
    x, E = disc.x, disc.E
    one = 1.0 + 0.0 * x[0]
    basis = [one, x[0], x[1]]
    exprs = [E * bi * bj for i, bi in enumerate(basis) for bj in basis[i:]]
    exprs += [E * bi * phi for bi in basis] + [E * phi * phi]
    G, g = disc.G, ufl.grad(phi)
    exprs += [G * ufl.inner(g, g), G * g[0], G * g[1], G]
    v = disc.integrate_many(exprs)
    M = np.array([[v[0], v[1], v[2]], [v[1], v[3], v[4]], [v[2], v[4], v[5]]])
    r = v[6:9]
    c = np.linalg.solve(M, r)
    EGamma = float(v[9] - c @ r)
    # int G |grad(phi) - (c1, c2)|^2 dA
    GD = float(v[10] - 2 * (c[1] * v[11] + c[2] * v[12]) + (c[1]**2 + c[2]**2) * v[13])
    Es = {disc.spec.materials[m].saint_venant_constants()[0]
          for m in disc.smesh.tag_material.values()}
    Gam = EGamma / Es.pop() if len(Es) == 1 else None
    return WarpingProperties(EGamma=EGamma, warping_constant=Gam,
                             phi_S_coefficients=(float(c[0]), float(c[1]), float(c[2])),
                             pole=(float(-c[2]), float(c[1])), warping_shear_stiffness=GD)
