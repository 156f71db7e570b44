"""Stresses for given section resultants (N, V1, V2, M1, M2, T) acting at the spec's origin.

Axial stress of beam theory (source 003 (41), (43a)): with the moments moved to the elastic
centroid, Mc = (M1 - xn2 N, M2 + xn1 N), the strains are eta3 = N / EA and (nu1, nu2) = Bc^-1 Mc,
and sigma33 = E (eta3 + nu1 y2 - nu2 y1). Shear stresses: tau = V_a tau^(a) + (T_S / GJ) tau_T,
where tau^(a) are the flexure fields with the torsion part that decouples them removed (their
resultant acts at the shear centre), T_S = T - (xs1 V2 - xs2 V1) the torque about the shear
centre, and tau_T = G (grad phi + p) (source 003 (38b)). In-plane stresses are neglected (41), so
von Mises is sqrt(sigma33^2 + 3 |tau|^2).
"""

from __future__ import annotations

from collections.abc import Mapping

import dolfinx
import ufl

import numpy as np

from crosssections.analysis.discretisation import SectionDiscretisation
from crosssections.analysis.forms import expression
from crosssections.analysis.matrices import bending_block
from crosssections.analysis.shear import FlexureSolution, ShearProperties
from crosssections.analysis.torsion import TorsionProperties, p_vector
from crosssections.analysis.weighted import WeightedProperties
from crosssections.errors import SpecError
from crosssections.lean import dataclass

RESULTANTS = ("N", "V1", "V2", "M1", "M2", "T")


@dataclass(frozen=True)
class StressResults:
    """Extreme stresses (and where they occur) for one set of resultants.

    Attributes:
        resultants: the (N, V1, V2, M1, M2, T) applied at the origin.
        sigma33_max, sigma33_min: extreme axial stress; *_at their locations.
        tau_max: maximum resultant shear stress |tau|.
        von_mises_max: maximum sqrt(sigma33^2 + 3 |tau|^2).
    """

    resultants: dict
    sigma33_max: float
    sigma33_max_at: tuple[float, float]
    sigma33_min: float
    sigma33_min_at: tuple[float, float]
    tau_max: float
    tau_max_at: tuple[float, float]
    von_mises_max: float
    von_mises_max_at: tuple[float, float]


def _extreme(comm, f, sign: float = 1.0):
    n = f.function_space.dofmap.index_map.size_local
    vals = sign * f.x.array[:n]
    xs = f.function_space.tabulate_dof_coordinates()[:n, :2]
    if n:
        i = int(np.argmax(vals))
        cand = (float(vals[i]), (float(xs[i, 0]), float(xs[i, 1])))
    else:
        cand = (-np.inf, (0.0, 0.0))
    best = max(comm.allgather(cand), key=lambda c: c[0])
    return sign * best[0], best[1]


class StressRecovery:
    """Stress fields of the scalar analyses for any resultants (see the module docstring).

    The resultants enter through one Constant, so the expressions (and their compiled
    kernels) are built once per section and reused for every load case.

    Args:
        disc: the section's discretisation.
        weighted, torsion, shear: the results the stresses are expressed with.
        phi: the torsion warping function.
        flexure: the two flexure solutions.

    Attributes:
        sigma33, tau, von_mises: DG_k Functions of the last load case evaluated (tau: |tau|).
    """

    def __init__(self, disc: SectionDiscretisation, weighted: WeightedProperties,
                 torsion: TorsionProperties, shear: ShearProperties, phi: dolfinx.fem.Function,
                 flexure: FlexureSolution):
        self.disc, self.weighted, self.torsion, self.shear = disc, weighted, torsion, shear
        self._c = c = dolfinx.fem.Constant(disc.mesh, np.zeros(6))
        xn = weighted.elastic_centroid
        x = disc.x
        y1, y2 = x[0] - xn[0], x[1] - xn[1]
        s33 = disc.E * (c[0] + c[1] * y2 - c[2] * y1)
        tau = c[3] * disc.G * (ufl.grad(phi) + p_vector(disc)) \
            + c[4] * flexure.tau_hat[0] + c[5] * flexure.tau_hat[1]
        vm = ufl.sqrt(s33**2 + 3.0 * ufl.inner(tau, tau))
        W = dolfinx.fem.functionspace(disc.mesh, ("DG", disc.degree))
        pts = W.element.interpolation_points()
        self.sigma33 = dolfinx.fem.Function(W, name="sigma33")
        self.tau = dolfinx.fem.Function(W, name="tau")
        self.von_mises = dolfinx.fem.Function(W, name="von_mises")
        self._fields = [(f, expression(e, pts, disc.comm)) for f, e in (
            (self.sigma33, s33), (self.tau, ufl.sqrt(ufl.inner(tau, tau))), (self.von_mises, vm))]

    def coefficients(self, resultants: Mapping[str, float]) -> np.ndarray:
        """(eta3, nu1, nu2, twist rate, V1, V2) of the stress expressions for the resultants."""
        unknown = set(resultants) - set(RESULTANTS)
        if unknown:
            raise SpecError(f"unknown resultants {sorted(unknown)}; use {list(RESULTANTS)}")
        r = {k: float(resultants.get(k, 0.0)) for k in RESULTANTS}
        w, t, sh = self.weighted, self.torsion, self.shear
        xn = w.elastic_centroid
        xs = sh.shear_center
        Mc = np.array([r["M1"] - xn[1] * r["N"], r["M2"] + xn[0] * r["N"]])
        nu = np.linalg.solve(bending_block(w.EI), Mc)
        g = sh.torsion_part  # torsion part to remove from tau_hat
        TS = r["T"] - (xs[0] * r["V2"] - xs[1] * r["V1"])
        return np.array([r["N"] / w.EA, nu[0], nu[1],
                         (TS - r["V1"] * g[0] - r["V2"] * g[1]) / t.GJ, r["V1"], r["V2"]])

    def evaluate(self, resultants: Mapping[str, float]) -> StressResults:
        """Extreme stresses for the resultants; the fields are left in :attr:`sigma33`,
        :attr:`tau` and :attr:`von_mises`."""
        self._c.value[:] = self.coefficients(resultants)
        for f, e in self._fields:
            f.interpolate(e)
        comm = self.disc.comm
        smax, smax_at = _extreme(comm, self.sigma33)
        smin, smin_at = _extreme(comm, self.sigma33, sign=-1.0)
        tmax, tmax_at = _extreme(comm, self.tau)
        vmax, vmax_at = _extreme(comm, self.von_mises)
        return StressResults(
            resultants={k: float(resultants.get(k, 0.0)) for k in RESULTANTS},
            sigma33_max=smax, sigma33_max_at=smax_at, sigma33_min=smin, sigma33_min_at=smin_at,
            tau_max=tmax, tau_max_at=tmax_at, von_mises_max=vmax, von_mises_max_at=vmax_at,
        )

    def fields(self, resultants: Mapping[str, float]) -> dict[str, dolfinx.fem.Function]:
        """Copies of the sigma33, |tau| and von Mises fields for the resultants."""
        self.evaluate(resultants)
        return {"sigma33": self.sigma33.copy(), "tau": self.tau.copy(),
                "von_mises": self.von_mises.copy()}


def compute_stresses(disc: SectionDiscretisation, weighted: WeightedProperties,
                     torsion: TorsionProperties, shear: ShearProperties,
                     phi: dolfinx.fem.Function, flexure: FlexureSolution,
                     resultants: Mapping[str, float]) -> StressResults:
    """Extreme stresses for one set of resultants (compiles the expressions: for several load
    cases keep a :class:`StressRecovery`)."""
    return StressRecovery(disc, weighted, torsion, shear, phi, flexure).evaluate(resultants)
