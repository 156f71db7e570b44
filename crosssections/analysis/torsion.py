"""Saint-Venant torsion of homogeneous and composite sections.

The warping function phi (axial displacement kappa phi per unit twist kappa, source 003 (24)) is
harmonic in each region, continuous, and satisfies the free-surface condition (28) and the
interface jumps (29): G_i dphi_i/dn_i + G_j dphi_j/dn_j = (G_i - G_j)(x2 n1 - x1 n2). All of
these are the natural conditions of one weak form: find phi with

    int G grad(phi) . grad(v) dA = int G q . grad(v) dA   for all v,   q = (x2, -x1),

i.e. div(G grad phi) = div(G q) with (grad phi - q) . n = 0 on free boundaries. The constant is
fixed by pinning one node per connected part and then shifting phi to zero mean (int phi dA = 0).
The torsional stiffness (45b): GJ = int G (x1 phi,2 - x2 phi,1 + x1^2 + x2^2) dA, which does not
depend on the pole; J = GJ / G for a single material. The warping couplings of (43b):
EA_phi = int E phi dA and P_a = int x_a E phi dA (for this normalisation of phi).

Sign convention: shear strains 2 e_a3 = kappa (phi,a + p_a) with p = (-x2, x1) (38b), so the
torsional stress field for unit twist is tau_T = G (grad(phi) + p).
"""

from __future__ import annotations

import dolfinx
import ufl

from crosssections.analysis.discretisation import SectionDiscretisation
from crosssections.lean import dataclass


@dataclass(frozen=True)
class TorsionProperties:
    """Saint-Venant torsion results (spec axes; phi has its pole at the spec's origin).

    Attributes:
        GJ: torsional stiffness (force x length^2), source 003 (45b).
        J: torsion constant GJ/G when the section has one shear modulus, else None.
        GJ_unwarped: int G r^2 dA with r measured from the G-weighted centroid (where it is
            least): GJ with warping neglected (phi = 0), which overestimates the stiffness
            (source 000, 10.2: "w = 0 overestimates torsional stiffness").
        EA_phi: int E phi dA (43b), with int phi dA = 0.
        P: (P_1, P_2) = (int x1 E phi dA, int x2 E phi dA) (43b).
    """

    GJ: float
    J: float | None
    GJ_unwarped: float
    EA_phi: float
    P: tuple[float, float]


def p_vector(disc: SectionDiscretisation):
    """p = (-x2, x1): the rigid rotation's in-plane displacement per unit angle."""
    x = disc.x
    return ufl.as_vector((-x[1], x[0]))


def solve_torsion(disc: SectionDiscretisation) -> dolfinx.fem.Function:
    """The warping function phi (zero mean), with the section's factorised operator."""
    v = ufl.TestFunction(disc.V)
    L = -disc.G * ufl.inner(p_vector(disc), ufl.grad(v)) * disc.dx
    return disc.scalar_operator.solve(L, "warping")


def compute_torsion(disc: SectionDiscretisation, phi: dolfinx.fem.Function) -> TorsionProperties:
    """The torsion properties of the warping function phi (:func:`solve_torsion`)."""
    x = disc.x
    p = p_vector(disc)
    G, E = disc.G, disc.E
    GJ, G0, G1, G2, Gr2, EAphi, P1, P2 = disc.integrate_many([
        G * (ufl.inner(p, p) + ufl.inner(p, ufl.grad(phi))),
        G, G * x[0], G * x[1], G * ufl.inner(x, x), E * phi, E * x[0] * phi, E * x[1] * phi,
    ])
    GJ0 = Gr2 - (G1**2 + G2**2) / G0
    Gs = {disc.spec.materials[m].saint_venant_constants()[1]
          for m in disc.smesh.tag_material.values()}
    J = GJ / Gs.pop() if len(Gs) == 1 else None
    return TorsionProperties(GJ=float(GJ), J=None if J is None else float(J),
                             GJ_unwarped=float(GJ0), EA_phi=float(EAphi), P=(float(P1), float(P2)))
