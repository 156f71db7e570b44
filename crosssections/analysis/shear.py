"""Flexure (shear) problems of composite sections: shear centre, shear stiffness, shear factors.

Saint-Venant's flexure problem for a unit transverse shear force V_a (a = 1, 2) on a cantilever,
with the axial stress of beam theory and sigma_ab neglected as in source 003 (41): the axial
stress varies along the axis as d(sigma33)/dz = E (b . y), y = x - x^(n) measured from the
elastic centroid, where EI b = V (EI_ab = int E y_a y_b dA), so that the moment balance
m' + d3 x n = 0 of source 001 (6.13) holds (m1' = n2, m2' = -n1). The in-plane Poisson
displacement of beam theory (eps_aa = -nu sigma33 / E) changes along the axis and adds
h = -nu (b1 (y1^2 - y2^2)/2 + b2 y1 y2,  b1 y1 y2 + b2 (y2^2 - y1^2)/2) to the shear strains. Axial
equilibrium div(tau) + d(sigma33)/dz = 0 with traction-free sides and continuous tractions on
interfaces is the weak form

    int G grad(Psi) . grad(v) dA = int E (b . y) v dA - int G h . grad(v) dA,

with tau = G (grad(Psi) + h). This field has no rotation at the elastic centroid; its resultant
acts at the *flexure* shear centre. Torsion (source 003 (45a)) is added separately, with
tau_T = G (grad(phi) + p) for unit twist.

Energy. The complementary energy of (V, T) is W* = 1/2 int |tau|^2 / G dA. Splitting the torque
about a point S, T_S = M3 - (x_S x V)_3, decouples W* into 1/2 V^T F_s V + 1/2 T_S^2 / GJ exactly
when S is Trefftz's shear centre, x_S = (-s_2, s_1) with s_a = int E (b^(a) . y) phi dA ... (sign
as derived in `compute_shear`); this is the shear centre of the 6x6 stiffness (`shear_center`).
The shear flexibility is then F_s = Fhat - g g^T / GJ, Fhat_ab = int tau^(a) . tau^(b) / G dA,
and the shear stiffness K_s = F_s^-1 (the energy-consistent one that a 6x6 section analysis
implies). For a circle at nu = 0.3 its factor K/(GA) is 0.8507 (the energy of Love's exact
flexure stresses), where Cowper's definition gives 6(1+nu)/(7+6nu) = 0.8864.

Cowper's definition (Cowper 1966, J. Appl. Mech. 33:335, eqs. (7)-(9), (15)): the shear angle is
the axial derivative of the mean displacement minus the mean rotation of the section,
gamma = (1/A) int h dA + EI^-1 int E y Psi dA per unit V, K_cowper = gamma^-1; for homogeneous
sections this is Cowper's k (rectangle 10(1+nu)/(12+11nu), circle 6(1+nu)/(7+6nu)). For
composite sections the rotation is fitted with E weights (a generalisation, not Cowper's).
At nu = 0 both definitions give 5/6 (rectangle) and 6/7 (circle).
"""

from __future__ import annotations

import dolfinx
import ufl

import numpy as np

from crosssections.analysis.discretisation import SectionDiscretisation
from crosssections.analysis.forms import form
from crosssections.analysis.torsion import TorsionProperties, p_vector
from crosssections.analysis.weighted import WeightedProperties
from crosssections.lean import dataclass


@dataclass(frozen=True)
class ShearProperties:
    """Flexure results (spec axes, consistent units).

    Attributes:
        shear_center: Trefftz's (energy) shear centre: the point about which torsion decouples
            from shear in the 6x6 stiffness.
        shear_center_flexure: the resultant point of the flexure shear stresses with no rotation
            at the elastic centroid (depends on nu; equals shear_center at nu = 0).
        shear_stiffness: K_s (2x2), energy-consistent: V = K_s gamma at the shear centre.
        shear_flexibility: F_s = K_s^-1.
        shear_factors: (K_s[0,0], K_s[1,1]) / int G dA (Timoshenko's k along s1, s2; energy).
        shear_stiffness_cowper: 2x2 stiffness by Cowper's definition (mean displacement and
            mean rotation of the section).
        shear_factors_cowper: its diagonal over int G dA.
    """

    shear_center: tuple[float, float]
    shear_center_flexure: tuple[float, float]
    shear_stiffness: tuple[tuple[float, float], tuple[float, float]]
    shear_flexibility: tuple[tuple[float, float], tuple[float, float]]
    shear_factors: tuple[float, float]
    shear_stiffness_cowper: tuple[tuple[float, float], tuple[float, float]]
    shear_factors_cowper: tuple[float, float]

    @property
    def torsion_part(self) -> tuple[float, float]:
        """g = (g_1, g_2), g_a = int tau_hat^(a) . tau_T / G dA: the twist (times GJ) in the
        flexure field of a unit V_a, which moves its resultant from the flexure shear centre
        to Trefftz's. From the two centres: x_S - x_F = (-g_2, g_1) (see
        :func:`compute_shear`); the stresses remove it from tau_hat."""
        d1 = self.shear_center[0] - self.shear_center_flexure[0]
        d2 = self.shear_center[1] - self.shear_center_flexure[1]
        return (d2, -d1)


@dataclass(frozen=True)
class FlexureSolution:
    """The two Saint-Venant flexure solutions (unit shear forces V_1, V_2; module docstring).

    Attributes:
        Psi: the flexure functions Psi^(1), Psi^(2) (zero mean).
        b: the load vectors b^(a) = EI^-1 e_a.
        tau_hat: UFL stress fields G (grad Psi^(a) + h^(a)), no rotation at the elastic centroid.
        by: UFL (b^(a) . y).
        h: UFL Poisson terms h^(a).
        y: UFL x - x^(n), measured from the elastic centroid.
    """

    Psi: tuple[dolfinx.fem.Function, dolfinx.fem.Function]
    b: tuple[np.ndarray, np.ndarray]
    tau_hat: tuple
    by: tuple
    h: tuple
    y: object


def _t2(a):
    return ((float(a[0, 0]), float(a[0, 1])), (float(a[1, 0]), float(a[1, 1])))


def _flexure_rhs(disc: SectionDiscretisation, xc, b):
    """(b . y) and h for load vector b (Constants), y from the elastic centroid xc."""
    x = disc.x
    y = ufl.as_vector((x[0] - xc[0], x[1] - xc[1]))
    by = b[0] * y[0] + b[1] * y[1]
    h = -disc.nu * ufl.as_vector((
        b[0] * (y[0] ** 2 - y[1] ** 2) / 2 + b[1] * y[0] * y[1],
        b[0] * y[0] * y[1] + b[1] * (y[1] ** 2 - y[0] ** 2) / 2,
    ))
    return y, by, h


def _part_moments(disc: SectionDiscretisation):
    """Per connected part: (part of each local cell, int E dA, int E x dA), or None for one part."""
    if disc.smesh.num_parts == 1:
        return None
    _, cells_part = disc.smesh.parts
    n = disc.smesh.num_parts
    E = disc.E.x.array
    # cell integrals of E, E x1, E x2 with the DG0 test function (one assembly)
    q = ufl.TestFunction(disc.Q0)
    x = disc.x
    vals = []
    for w in (1.0 + 0.0 * x[0], x[0], x[1]):
        vec = dolfinx.fem.assemble_vector(form(w * q * disc.dx))
        vals.append(vec.array[: len(cells_part)] * E[: len(cells_part)])
    EAi = np.bincount(cells_part, weights=vals[0], minlength=n)
    ES1 = np.bincount(cells_part, weights=vals[1], minlength=n)
    ES2 = np.bincount(cells_part, weights=vals[2], minlength=n)
    EAi = disc.comm.allreduce(EAi)
    ESi = np.c_[disc.comm.allreduce(ES1), disc.comm.allreduce(ES2)]
    return cells_part, EAi, ESi


def solve_flexure(disc: SectionDiscretisation, weighted: WeightedProperties) -> FlexureSolution:
    """The two flexure functions Psi^(1), Psi^(2) and their stress fields, with the section's
    factorised operator (the one the torsion solve uses)."""
    EI = np.array(weighted.EI)
    xc = dolfinx.fem.Constant(disc.mesh, np.array(weighted.elastic_centroid))
    bconst = dolfinx.fem.Constant(disc.mesh, np.zeros(2))
    y, by, h = _flexure_rhs(disc, xc, bconst)
    v = ufl.TestFunction(disc.V)
    # Disconnected parts (tied only through the rod's rigid sections) cannot pass axial shear
    # flow to each other inside the section: each part's unbalanced axial load rate is spread
    # over it in proportion to E (a rigid-diaphragm tie), which makes each part's problem
    # compatible. With one part the correction is zero.
    corr = dolfinx.fem.Function(disc.Q0)
    L = form((disc.E * (by - corr) * v - disc.G * ufl.inner(h, ufl.grad(v))) * disc.dx)
    part_stats = _part_moments(disc)
    Psis, bs = [], []
    for a in range(2):
        bv = np.linalg.solve(EI, np.eye(2)[a])
        bconst.value[:] = bv
        if part_stats is not None:
            cells_part, EAi, ESi = part_stats
            c = (ESi - EAi[:, None] * np.asarray(weighted.elastic_centroid)) @ bv / EAi
            corr.x.array[: len(cells_part)] = c[cells_part]
            corr.x.scatter_forward()
        Psis.append(disc.scalar_operator.solve(L, f"flexure_{a + 1}"))
        bs.append(bv)
    taus, bys, hs = [], [], []
    for a in range(2):
        ba = dolfinx.fem.Constant(disc.mesh, bs[a])
        _, by_a, h_a = _flexure_rhs(disc, xc, ba)
        taus.append(disc.G * (ufl.grad(Psis[a]) + h_a))
        bys.append(by_a)
        hs.append(h_a)
    return FlexureSolution(Psi=tuple(Psis), b=tuple(bs), tau_hat=tuple(taus), by=tuple(bys),
                           h=tuple(hs), y=y)


def compute_shear(disc: SectionDiscretisation, weighted: WeightedProperties,
                  torsion: TorsionProperties, phi: dolfinx.fem.Function,
                  flexure: FlexureSolution) -> ShearProperties:
    """Shear centres, shear stiffness and shear factors (both definitions) from the torsion
    warping function phi and the flexure solutions."""
    x = disc.x
    y = flexure.y
    p = p_vector(disc)
    G, E = disc.G, disc.E
    exprs = []
    for a in range(2):
        ta, h_a = flexure.tau_hat[a], flexure.h[a]
        exprs += [x[0] * ta[1] - x[1] * ta[0],            # m^(a): torque of tau_hat about O
                  ufl.inner(ta, ufl.grad(phi) + p),        # g_a = int tau_hat . tau_T / G
                  h_a[0], h_a[1],                          # mean Poisson displacement rate
                  E * y[0] * flexure.Psi[a], E * y[1] * flexure.Psi[a]]
    for a in range(2):
        for c in range(a, 2):
            exprs.append(ufl.inner(flexure.tau_hat[a], flexure.tau_hat[c]) / G)
    vals = disc.integrate_many(exprs)
    m = np.array([vals[0], vals[6]])
    g = np.array([vals[1], vals[7]])
    Fhat = np.array([[vals[12], vals[13]], [vals[13], vals[14]]])
    # Trefftz: s = m - g with g_a = int tau_hat^(a) . (grad phi + p) dA; by the flexure weak
    # form with v = phi, g_a = int E (b.y) phi + m_a, so s_a = -int E (b^(a).y) phi (Trefftz's
    # formula, independent of nu). (x_S x V)_3 = s . V means x_S = (s_2, -s_1).
    s = m - g
    xs = (float(s[1]), float(-s[0]))
    xsf = (float(m[1]), float(-m[0]))
    Fs = Fhat - np.outer(g, g) / torsion.GJ
    Fs = 0.5 * (Fs + Fs.T)
    Ks = np.linalg.inv(Fs)
    A = weighted.area
    EI = np.array(weighted.EI)
    gam = np.zeros((2, 2))
    for a in range(2):
        k = 6 * a
        gam[:, a] = np.array([vals[k + 2], vals[k + 3]]) / A + np.linalg.solve(
            EI, np.array([vals[k + 4], vals[k + 5]]))
    Kc = np.linalg.inv(gam)
    GA = weighted.GA
    return ShearProperties(
        shear_center=xs, shear_center_flexure=xsf, shear_stiffness=_t2(Ks),
        shear_flexibility=_t2(Fs), shear_factors=(float(Ks[0, 0] / GA), float(Ks[1, 1] / GA)),
        shear_stiffness_cowper=_t2(Kc),
        shear_factors_cowper=(float(Kc[0, 0] / GA), float(Kc[1, 1] / GA)),
    )
