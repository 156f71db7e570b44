"""Weighted section properties: areas, modulus-weighted centroid and bending stiffness, principal
axes, mass per length, mass centroid and mass moments of inertia.

Definitions (source 003): EA = int E dA, the neutral-axis offsets (modulus-weighted centroid)
x_a^(n) = int E x_a dA / EA (43b), EI_ab = int E y_a y_b dA about that centroid (y = x - x^(n));
m = int rho dA, x_a^(g) = int rho x_a dA / m and I_ab = int rho x_a x_b dA (53), here also given
about the mass centroid. E is each material's axial modulus.
"""

from __future__ import annotations

import math

import numpy as np

from crosssections.analysis.discretisation import SectionDiscretisation
from crosssections.lean import dataclass


@dataclass(frozen=True)
class WeightedProperties:
    """Geometric, modulus-weighted and mass-weighted section properties (spec axes, consistent
    units).

    Attributes:
        area: A = int dA.
        centroid: geometric centroid (2).
        I_geometric: int y y^T dA about the geometric centroid (2x2).
        EA: axial stiffness int E dA.
        elastic_centroid: modulus-weighted centroid (neutral axis), source 003 (43b).
        ES: first moments int E x dA about the origin (2).
        EI: int E y_a y_b dA about the elastic centroid (2x2): EI[0,0] = int E y1^2.
        EI_origin: int E x_a x_b dA about the origin (2x2).
        principal_angle: angle (rad, |angle| <= pi/4) from s1 to principal bending axis p1.
        EI_principal: principal bending stiffnesses (about p1, about p2) = (int E y_p2^2,
            int E y_p1^2); at angle 0 these are the rod's EI1 (about d1) and EI2 (about d2).
        GA: int G dA (for shear factors).
        mass_per_length: m = int rho dA.
        mass_centroid: x^(g) (2); the geometric centroid when m = 0.
        mass_inertia: int rho x_a x_b dA about the origin (2x2), source 003 (53).
        mass_inertia_centroid: the same about the mass centroid.
        polar_mass_inertia: int rho (x1^2 + x2^2) dA about the origin.
    """

    area: float
    centroid: tuple[float, float]
    I_geometric: tuple[tuple[float, float], tuple[float, float]]
    EA: float
    elastic_centroid: tuple[float, float]
    ES: tuple[float, float]
    EI: tuple[tuple[float, float], tuple[float, float]]
    EI_origin: tuple[tuple[float, float], tuple[float, float]]
    principal_angle: float
    EI_principal: tuple[float, float]
    GA: float
    mass_per_length: float
    mass_centroid: tuple[float, float]
    mass_inertia: tuple[tuple[float, float], tuple[float, float]]
    mass_inertia_centroid: tuple[tuple[float, float], tuple[float, float]]
    polar_mass_inertia: float


def _t2(a) -> tuple[tuple[float, float], tuple[float, float]]:
    return ((float(a[0, 0]), float(a[0, 1])), (float(a[1, 0]), float(a[1, 1])))


def principal(I: np.ndarray) -> tuple[float, tuple[float, float]]:
    """Principal bending axes of a 2x2 second-moment tensor I_ab = int E y_a y_b dA.

    Returns the angle theta (rad, |theta| <= pi/4) from s1 to principal axis p1, and the principal
    bending stiffnesses (about p1, about p2) = (int E y_p2^2 dA, int E y_p1^2 dA), so that for
    theta = 0 they are the rod's EI1 (bending about d1) and EI2.
    """
    theta = 0.5 * math.atan2(2.0 * I[0, 1], I[0, 0] - I[1, 1])
    if theta > math.pi / 4:
        theta -= math.pi / 2
    elif theta <= -math.pi / 4:
        theta += math.pi / 2
    c, s = math.cos(theta), math.sin(theta)
    R = np.array([[c, s], [-s, c]])  # rows: p1, p2
    Ip = R @ I @ R.T
    return theta, (float(Ip[1, 1]), float(Ip[0, 0]))


def compute_weighted(disc: SectionDiscretisation) -> WeightedProperties:
    """Integrate the weighted properties of a section (no solve)."""
    x = disc.x
    one = 1.0 + 0.0 * x[0]
    E, G, rho = disc.E, disc.G, disc.rho
    ints = disc.integrate_many([
        one, x[0], x[1], x[0] * x[0], x[0] * x[1], x[1] * x[1],
        E, E * x[0], E * x[1], E * x[0] * x[0], E * x[0] * x[1], E * x[1] * x[1],
        rho, rho * x[0], rho * x[1], rho * x[0] * x[0], rho * x[0] * x[1], rho * x[1] * x[1],
        G,
    ])

    def block(k):
        w, w1, w2, w11, w12, w22 = ints[k:k + 6]
        return w, np.array([w1, w2]), np.array([[w11, w12], [w12, w22]])

    A, S, I0 = block(0)
    EA, ES, EI0 = block(6)
    m, mS, mI0 = block(12)
    GA = ints[18]
    c = S / A
    xc = ES / EA
    Ic = I0 - A * np.outer(c, c)
    EIc = EI0 - EA * np.outer(xc, xc)
    xg = mS / m if m > 0 else c
    mIc = mI0 - m * np.outer(xg, xg)
    theta, EIp = principal(EIc)
    return WeightedProperties(
        area=float(A), centroid=(float(c[0]), float(c[1])), I_geometric=_t2(Ic),
        EA=float(EA), elastic_centroid=(float(xc[0]), float(xc[1])),
        ES=(float(ES[0]), float(ES[1])), EI=_t2(EIc), EI_origin=_t2(EI0),
        principal_angle=float(theta), EI_principal=EIp, GA=float(GA),
        mass_per_length=float(m), mass_centroid=(float(xg[0]), float(xg[1])),
        mass_inertia=_t2(mI0), mass_inertia_centroid=_t2(mIc),
        polar_mass_inertia=float(mI0[0, 0] + mI0[1, 1]),
    )
