"""Restrained warping (non-uniform torsion) of the rod: section data, end conditions, criterion.

Kinematics (Vlasov; Timoshenko & Gere, Theory of Elastic Stability, 2nd ed., sec. 5.2-5.4): a
point (x1, x2) of the section moves axially by phi_S(x1, x2) alpha(s) on top of the rod's rigid
section motion, with phi_S the Saint-Venant warping function with its pole at the shear centre S,
normalised E-orthogonal to 1, x1, x2 (``crosssections.analysis.warping``), and alpha the warping
amplitude. In Vlasov's theory alpha is the twist rate, alpha = nu3 (nu3: the torsion strain, the
curvature minus its intrinsic part); Benscoter's theory lets alpha differ from nu3 at the price of
a warping shear strain (nu3 - alpha) grad(phi_S).

Energy per unit length added to the rod's psi(eta, nu):

    psi_w = 1/2 EGamma alpha'^2 + 1/2 GD (nu3 - alpha)^2      (Benscoter; GD -> oo: Vlasov)

* Axial strain of a fibre: eta3 + x2 nu1 - x1 nu2 + phi_S alpha'. Its energy 1/2 int E (...)^2 dA
  has no coupling terms because int E phi_S dA = int E x_a phi_S dA = 0: this holds about any
  reference point (a shift of the origin changes x_a by constants, which stay in span{1, x1, x2}),
  so the warping couples with nothing in extension or bending whatever the rod's reference line.
* Shear: Saint-Venant's torsional shear strain nu3 (grad(phi) + p) is pole-independent, so the
  Saint-Venant part stays in the rod's 6x6 (GJ); Benscoter's extra shear is the second term, with
  GD = int G |grad(phi_S)|^2 dA = G I_p(S) - GJ (``crosssections``: ``warping_shear_stiffness``).
* The reference line O need not pass through S. Warping with pole S means that the section
  rotates about S: the line through the shear centres carries no shear strain from the twist
  (Vlasov: the wall midline is unsheared; u_S' is the bending slope). Its strain is
  g = eta + nu x x_S (rigid section, x_S = (x1s, x2s, 0) in section components), so the line
  O has eta_a = -(nu x x_S)_a = (x2s nu3, -x1s nu3) under pure twist and winds about S. The
  Cosserat rod gets this from its 6x6, whose shear-torsion coupling is exactly the offset of S
  (source 003 (45a); ``rodfem.laws.OffsetLaw``: shear energy in g); the Kirchhoff rod puts its
  inextensibility-of-shear constraint on the line through S (``rodfem.models.KirchhoffModel``).

Resultants: the bimoment B = int sigma33 phi_S dA = EGamma alpha' and the warping torque
T_w = GD (nu3 - alpha) (Vlasov: the multiplier, T_w = -B'); the torque about d3 is
m3 = dpsi/dnu3 + T_w, i.e. GJ theta' - EGamma theta''' in Vlasov's theory.

End conditions (``supports[*].warping``): ``fixed`` (alpha = 0: the section cannot warp),
``free`` (B = 0, natural) or ``auto`` (the default): fixed at clamps of open thin-walled sections,
free elsewhere; see :func:`open_thin_walled`. The fields exist for open thin-walled sections (also
between free-warping supports: non-uniform torsion, e.g. a torque between fork supports or
lateral-torsional buckling, is stiffened by EGamma) and whenever a support says ``fixed``.
"""

from __future__ import annotations

import math

from crosssections import lean

__all__ = ["WarpingSection", "AUTO_RATIO", "WARPING_CONDITIONS", "WARPING_MODELS",
           "open_thin_walled", "vlasov_cantilever"]

#: ``supports[*].warping`` values
WARPING_CONDITIONS = ("fixed", "free", "auto")
#: ``rod.warping_model`` values
WARPING_MODELS = ("vlasov", "benscoter")

#: ``auto`` restrains warping at a clamp when GJ / GJ_unwarped is below this ratio.
#:
#: GJ_unwarped = G I_p (warping neglected) and 1 - GJ / GJ_unwarped is the part of the polar
#: stiffness that warping relieves. Measured (``crosssections``, E = 210 GPa, nu = 0.3):
#: circle 1, box tube 100 x 100 x 5 0.77, square 0.84, rectangle 1 x 2 0.55, 1 x 4 0.20,
#: strip 1 x 10 0.037, channel 100 x 50 x 10 0.021, channel and I 100 x 50 x 5 0.005.
#: Benscoter's theory measures the same ratio: its decay rate is lambda sqrt(1 - GJ / G I_p(S)),
#: so Vlasov's kinematics (warping = phi_S times the twist rate) hold when the ratio is small.
#: Against the 3D solid (tests/test_rod_warping_solid.py), the restraint length ell (a clamped
#: rod twists as (T/GJ)(s - ell) beyond the root zone; Vlasov ell = 1/lambda) is, 3D / Vlasov /
#: Benscoter: channel 100 x 50 x 10 (ratio 0.021) 0.153 / 0.154 / 0.153, strip 1 x 10 (0.037)
#: 0.238 / 0.235 / 0.231, rectangle 1 x 4 (0.20) 0.794 / 0.891 / 0.798, rectangle 1 x 2 (0.55)
#: 0.21 / 0.34 / 0.23. Vlasov is within 1-2 % of 3D below 0.04 and 12 % and 61 % too stiff at
#: 0.20 and 0.55; the threshold 0.1 keeps Vlasov where its restraint is within a few per cent.
#: Above it ``auto`` leaves the warping free (issue 5): the restraint of a compact section is a
#: 3D end effect within about one section depth, 1 % of the twist of the 1 x 2 rectangle at
#: L/h = 10, the size of the 3D disturbance of the loaded end itself; ``warping: fixed`` with
#: ``rod.warping_model: benscoter`` reproduces it (within 8 % of the restraint).
AUTO_RATIO = 0.1


@lean.dataclass(frozen=True)
class WarpingSection:
    """Warping data of a section (consistent units; section axes (s1, s2) = (d1, d2)).

    Attributes:
        EGamma: warping constant int E phi_S^2 dA (force x length^4), > 0.
        GJ: Saint-Venant torsional stiffness (force x length^2), or None if unknown.
        GJ_unwarped: G I_p, the torsional stiffness with warping neglected (about the
            G-weighted centroid, ``crosssections``), or None if unknown.
        warping_shear_stiffness: Benscoter's GD = int G |grad(phi_S)|^2 dA = G I_p(S) - GJ, or
            None if unknown (only ``rod.warping_model: benscoter`` needs it).
        shear_center: (x1s, x2s), the pole of phi_S, or None if unknown.
        source: where the numbers came from.
    """

    EGamma: float
    GJ: float | None = None
    GJ_unwarped: float | None = None
    warping_shear_stiffness: float | None = None
    shear_center: tuple[float, float] | None = None
    source: str = ""

    @property
    def ratio(self) -> float | None:
        """GJ / GJ_unwarped (None when either is unknown)."""
        if self.GJ is None or self.GJ_unwarped is None or not self.GJ_unwarped > 0:
            return None
        return self.GJ / self.GJ_unwarped

    def to_dict(self) -> dict:
        return {"EGamma": self.EGamma, "GJ": self.GJ, "GJ_unwarped": self.GJ_unwarped,
                "ratio": self.ratio, "warping_shear_stiffness": self.warping_shear_stiffness,
                "shear_center": None if self.shear_center is None else list(self.shear_center),
                "source": self.source}


def open_thin_walled(GJ: float | None, GJ_unwarped: float | None) -> bool | None:
    """The ``auto`` criterion: GJ / GJ_unwarped < :data:`AUTO_RATIO` (None if either is unknown)."""
    if GJ is None or GJ_unwarped is None or not GJ_unwarped > 0:
        return None
    return GJ / GJ_unwarped < AUTO_RATIO


def vlasov_cantilever(T: float, L: float, GJ: float, EGamma: float, s=None):
    """Vlasov's cantilever: warping fixed at s = 0, free at s = L, end torque T.

    GJ theta' - EGamma theta''' = T, theta(0) = theta'(0) = 0, theta''(L) = 0 (Timoshenko & Gere,
    sec. 5.3): theta' = T/GJ (1 - cosh(lambda (L - s)) / cosh(lambda L)), lambda^2 = GJ/EGamma,

        theta(s) = T/GJ [s - (sinh(lambda L) - sinh(lambda (L - s))) / (lambda cosh(lambda L))],

    theta(L) = T/GJ (L - tanh(lambda L)/lambda); bimoment B = EGamma theta'', B(0) = T tanh(lambda
    L)/lambda. Returns (theta(s), B(s)) (numpy arrays if s is an array; s defaults to L).
    """
    import numpy as np
    s = L if s is None else np.asarray(s, float)
    lam = math.sqrt(GJ / EGamma)
    ch = math.cosh(lam * L)
    theta = T / GJ * (s - (math.sinh(lam * L) - np.sinh(lam * (L - s))) / (lam * ch))
    B = T / lam * np.sinh(lam * (L - s)) / ch
    return theta, B
