"""Everyday section properties for design: elastic and plastic section moduli, plastic neutral
axes, radii of gyration, perimeter (the ``design`` analysis).

Definitions (Pilkey, *Analysis and Design of Elastic Beams*, 2002, sec. 1.2 and 2.3; the
AISC Steel Construction Manual's tables; sectionproperties' ``get_z``, ``get_s``, ``get_rc``,
``get_perimeter`` follow the same ones), in the spec's axes with e the elastic centroid:

* radii of gyration about s1, s2 through e: r1 = sqrt(EI1 / EA), r2 = sqrt(EI2 / EA) (for one
  material sqrt(I / A)); about the principal axes r_p = sqrt(EI_p / EA);
* elastic section moduli (one material): Z1+ = I1 / c1+ and Z1- = I1 / c1- for bending about
  s1, with c1+ = max (x2 - e2) and c1- = max (e2 - x2) the distances of the extreme fibres on
  either side; Z2+ = I2 / max (x1 - e1), Z2- = I2 / max (e1 - x1); about p1, p2 with the
  coordinates along p2, p1;
* plastic neutral axis of bending about an axis a: the line parallel to a that halves the
  section's fully plastic axial force, int fy sign(d) dA = 0 (d the distance from the line:
  for one material without ``fy``, the line that halves the area); plastic section modulus
  (one material) S = int |d| dA, plastic moment Mp = int fy |d| dA (every material has
  ``fy``; composite sections too). The two neutral axes of bending about s1 and s2 cross at
  the *plastic centroid*; those of p1 and p2 at the principal one;
* perimeter: the length of the outer boundary of every connected part, and of all boundaries
  (outer and holes), along the curved cells.

Computed on the gathered mesh (:mod:`.cellgeometry`): the extreme fibres from points along the
exterior facets' curves; the integrals over cells that a neutral axis does not cross from
Gauss rules on the isoparametric maps (exact), over the cells it crosses from their straight
sub-triangles clipped by the line (a chordal error in those few cells only); the neutral axis
by bisection on the monotone force balance to 1e-13 of the section's extent.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from crosssections.analysis.cellgeometry import (
    GatheredCells,
    cell_moments,
    components,
    facet_lengths,
    facet_points,
    sub_triangles,
)
from crosssections.lean import dataclass

Pair = tuple[float, float]
PairPair = tuple[Pair, Pair]


@dataclass(frozen=True)
class DesignProperties:
    """Design properties of a section (spec axes, consistent units; module docstring).

    Attributes:
        perimeter: length of the outer boundaries (of every connected part).
        perimeter_total: length of all boundaries (outer and holes).
        radii_of_gyration: (r1, r2) = (sqrt(EI1 / EA), sqrt(EI2 / EA)), about s1 and s2.
        radii_of_gyration_principal: about p1 and p2.
        extreme_fibres: ((c1+, c1-), (c2+, c2-)): distances from the elastic centroid of the
            extreme fibres on the + and - sides of s1 (along s2) and of s2 (along s1).
        extreme_fibres_principal: the same for p1 and p2.
        section_moduli: ((Z1+, Z1-), (Z2+, Z2-)) for one material, else None.
        section_moduli_principal: ((Zp1+, Zp1-), (Zp2+, Zp2-)), one material.
        plastic_moduli: (S1, S2), one material, else None.
        plastic_moduli_principal: (Sp1, Sp2).
        plastic_moments: (Mp1, Mp2) when every material has ``fy``, else None.
        plastic_moments_principal: (Mp_p1, Mp_p2).
        plastic_centroid: where the plastic neutral axes of bending about s1 and s2 cross.
        plastic_centroid_principal: where those of p1 and p2 cross.
    """

    perimeter: float
    perimeter_total: float
    radii_of_gyration: Pair
    radii_of_gyration_principal: Pair
    extreme_fibres: PairPair
    extreme_fibres_principal: PairPair
    section_moduli: PairPair | None = None
    section_moduli_principal: PairPair | None = None
    plastic_moduli: Pair | None = None
    plastic_moduli_principal: Pair | None = None
    plastic_moments: Pair | None = None
    plastic_moments_principal: Pair | None = None
    plastic_centroid: Pair | None = None
    plastic_centroid_principal: Pair | None = None

    def moved(self, o) -> DesignProperties:
        """The same properties with the points moved by o (:mod:`crosssections.frame`)."""
        def mv(p):
            return None if p is None else (float(p[0] + o[0]), float(p[1] + o[1]))
        return replace(self, plastic_centroid=mv(self.plastic_centroid),
                       plastic_centroid_principal=mv(self.plastic_centroid_principal))


# -- integrals over the part of the section on one side of a line -------------------------------
def _clip_above(T: np.ndarray, s: np.ndarray, p: float) -> tuple[np.ndarray, np.ndarray]:
    """Area and int s dA of the parts of the straight triangles T (m, 3, 2) where s > p, with
    s (m, 3) the vertex values of the linear function s."""
    t = s - p
    A = 0.5 * np.abs((T[:, 1, 0] - T[:, 0, 0]) * (T[:, 2, 1] - T[:, 0, 1])
                     - (T[:, 2, 0] - T[:, 0, 0]) * (T[:, 1, 1] - T[:, 0, 1]))
    above = t > 0
    n = above.sum(axis=1)
    area = np.where(n == 3, A, 0.0)
    mom = np.where(n == 3, A * s.mean(axis=1), 0.0)
    for single in (1, 2):
        sel = np.flatnonzero(n == single)
        if not len(sel):
            continue
        # the vertex alone on its side: above (one above) or below (two above)
        lone_mask = above[sel] if single == 1 else ~above[sel]
        k = np.argmax(lone_mask, axis=1)
        i1, i2 = (k + 1) % 3, (k + 2) % 3
        ta, tb, tc = t[sel, k], t[sel, i1], t[sel, i2]
        sa, sb, sc = s[sel, k], s[sel, i1], s[sel, i2]
        fb, fc = ta / (ta - tb), ta / (ta - tc)
        # the small triangle at the lone vertex: area A fb fc, its s at the centroid
        a_small = A[sel] * fb * fc
        s_small = sa + (fb * (sb - sa) + fc * (sc - sa)) / 3.0
        if single == 1:
            area[sel] = a_small
            mom[sel] = a_small * s_small
        else:
            area[sel] = A[sel] - a_small
            mom[sel] = A[sel] * s[sel].mean(axis=1) - a_small * s_small
    return area, mom


class _Cut:
    """int w dA and int w s dA above the line s = p, for s = n . x over the gathered cells."""

    def __init__(self, g: GatheredCells, w: np.ndarray, areas: np.ndarray, first: np.ndarray,
                 n: np.ndarray, k: int):
        self.g, self.w, self.n, self.k = g, w, n, k
        self.A, self.M = areas, first @ n          # exact per cell
        sv = g.nodes @ n
        self.smin, self.smax = sv.min(axis=1), sv.max(axis=1)
        self.W = float((w * areas).sum())
        self.Mt = float((w * self.M).sum())

    def above(self, p: float) -> tuple[float, float]:
        """(int w dA, int w s dA) over s > p."""
        full = self.smin >= p
        cut = np.flatnonzero((self.smin < p) & (self.smax > p))
        Wa = float((self.w[full] * self.A[full]).sum())
        Ma = float((self.w[full] * self.M[full]).sum())
        if len(cut):
            T = sub_triangles(self.g, self.k, cells=cut)  # (c, m, 3, 2), the crossed cells only
            nsub = T.shape[1]
            T = T.reshape(-1, 3, 2)
            a, m = _clip_above(T, T @ self.n, p)
            wc = np.repeat(self.w[cut], nsub)
            Wa += float((wc * a).sum())
            Ma += float((wc * m).sum())
        return Wa, Ma

    def neutral_axis(self) -> float:
        """p with int_{s > p} w dA = W / 2 (bisection; the balance is monotone in p)."""
        lo, hi = float(self.smin.min()), float(self.smax.max())
        tol = 1e-13 * max(hi - lo, 1e-300)
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            if self.above(mid)[0] > 0.5 * self.W:
                lo = mid
            else:
                hi = mid
            if hi - lo <= tol:
                break
        return 0.5 * (lo + hi)

    def plastic(self, p: float) -> float:
        """int w |s - p| dA."""
        Wa, Ma = self.above(p)
        Wb, Mb = self.W - Wa, self.Mt - Ma
        return (Ma - p * Wa) - (Mb - p * Wb)


# -- the analysis ---------------------------------------------------------------------------------
def _perimeters(g: GatheredCells) -> tuple[float, float]:
    """(outer, total) boundary length: facets joined into loops; in each connected part the
    loop whose bounding box is largest is the outer one (it encloses the part's holes)."""
    L = facet_lengths(g)
    if not len(L):
        return 0.0, 0.0
    from crosssections.mesh import _components

    ends = g.facet_ids[:, :2]
    ids = np.unique(ends)
    _, loop_of_node = _components(np.searchsorted(ids, ends), len(ids))
    loop = loop_of_node[np.searchsorted(ids, ends[:, 0])]
    _, part = components(g)
    pts = facet_points(g, 3)
    outer = 0.0
    for q in np.unique(part):
        loops = np.unique(loop[part == q])
        best, best_box = None, -1.0
        for lp in loops:
            P = pts[loop == lp].reshape(-1, 2)
            box = float(np.prod(P.max(axis=0) - P.min(axis=0)))
            if box > best_box:
                best, best_box = lp, box
        outer += float(L[loop == best].sum())
    return outer, float(L.sum())


def _frame(angle: float) -> tuple[np.ndarray, np.ndarray]:
    """Unit vectors along p1 and p2 for the principal angle."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([c, s]), np.array([-s, c])


def compute_design(disc, weighted) -> DesignProperties:
    """The design properties of a section with the scalar analyses' weighted properties
    (collective; the work is done on rank 0)."""
    g = disc.gathered
    mats = disc.spec.materials
    E_of = {t: mats[m].saint_venant_constants()[0] for t, m in disc.smesh.tag_material.items()}
    fy_of = {t: getattr(mats[m], "fy", None) for t, m in disc.smesh.tag_material.items()}
    out = None
    if disc.comm.rank == 0:
        out = _design(g, weighted, E_of, fy_of)
    return disc.comm.bcast(out, root=0)


def design_from(g: GatheredCells, *, EA: float, EI, elastic_centroid, principal_angle: float,
                EI_principal, one_material: bool, fy: np.ndarray | None) -> DesignProperties:
    """The design properties of gathered cells with the given weighted properties (rank 0).
    ``fy``: the yield strength of every cell (None: not every material has one)."""
    EI = np.asarray(EI)
    e = np.asarray(elastic_centroid, dtype=float)
    r = (math.sqrt(EI[1, 1] / EA), math.sqrt(EI[0, 0] / EA))
    rp = (math.sqrt(EI_principal[0] / EA), math.sqrt(EI_principal[1] / EA))
    P = facet_points(g, 17).reshape(-1, 2) - e
    p1, p2 = _frame(principal_angle)
    y = P[:, 1], P[:, 0], P @ p2, P @ p1  # distances from s1, s2, p1, p2

    def fibres(a, b):
        return ((float(a.max()), float(-a.min())), (float(b.max()), float(-b.min())))

    c, cp = fibres(y[0], y[1]), fibres(y[2], y[3])
    per, per_all = _perimeters(g)
    kw: dict = {}
    areas, first = cell_moments(g)
    k = max(4, 2 * g.degree)
    if one_material:
        E = EA / float(areas.sum())
        I = (EI[1, 1] / E, EI[0, 0] / E)
        Ip = (EI_principal[0] / E, EI_principal[1] / E)
        kw["section_moduli"] = ((I[0] / c[0][0], I[0] / c[0][1]), (I[1] / c[1][0], I[1] / c[1][1]))
        kw["section_moduli_principal"] = ((Ip[0] / cp[0][0], Ip[0] / cp[0][1]),
                                          (Ip[1] / cp[1][0], Ip[1] / cp[1][1]))
    weights = {}
    if one_material:
        weights["area"] = np.ones(len(areas))
    if fy is not None:
        weights["fy"] = np.asarray(fy, dtype=float)
    pna: dict[str, dict] = {}
    for name, w in weights.items():
        res = {}
        for axis, n in (("s1", np.array([0.0, 1.0])), ("s2", np.array([1.0, 0.0])),
                        ("p1", p2), ("p2", p1)):
            cut = _Cut(g, w, areas, first, n, k)
            p = cut.neutral_axis()
            res[axis] = (p, cut.plastic(p), n)
        pna[name] = res
    if "area" in pna:
        a = pna["area"]
        kw["plastic_moduli"] = (a["s1"][1], a["s2"][1])
        kw["plastic_moduli_principal"] = (a["p1"][1], a["p2"][1])
    if "fy" in pna:
        f = pna["fy"]
        kw["plastic_moments"] = (f["s1"][1], f["s2"][1])
        kw["plastic_moments_principal"] = (f["p1"][1], f["p2"][1])
    if pna:
        q = pna["fy"] if "fy" in pna else pna["area"]
        kw["plastic_centroid"] = (float(q["s2"][0]), float(q["s1"][0]))
        # n_p1 . x = a, n_p2 . x = b  ->  x = a n_p1 + b n_p2 (orthonormal)
        x = q["p1"][0] * q["p1"][2] + q["p2"][0] * q["p2"][2]
        kw["plastic_centroid_principal"] = (float(x[0]), float(x[1]))
    return DesignProperties(perimeter=per, perimeter_total=per_all, radii_of_gyration=r,
                            radii_of_gyration_principal=rp, extreme_fibres=c,
                            extreme_fibres_principal=cp, **kw)


def _design(g, weighted, E_of, fy_of) -> DesignProperties:
    tags = np.asarray(g.tags)
    one = len(set(E_of.values())) == 1
    fy = None
    if all(v is not None for v in fy_of.values()):
        fy = np.array([fy_of[int(t)] for t in tags], dtype=float)
    return design_from(g, EA=weighted.EA, EI=weighted.EI,
                       elastic_centroid=weighted.elastic_centroid,
                       principal_angle=weighted.principal_angle,
                       EI_principal=weighted.EI_principal, one_material=one, fy=fy)


def compute_design_anisotropic(disc, anisotropic) -> DesignProperties:
    """Perimeter and radii of gyration of a section that needs the anisotropic analysis (from
    its classical EA and EI about the tension centre); section moduli and plastic properties
    are for isotropic materials and are left out."""
    from crosssections.analysis.weighted import principal

    g = disc.gathered
    out = None
    if disc.comm.rank == 0:
        an = anisotropic
        theta, EIp = principal(np.asarray(an.EI))
        out = design_from(g, EA=an.EA, EI=an.EI, elastic_centroid=an.tension_center,
                          principal_angle=theta, EI_principal=EIp, one_material=False, fy=None)
    return disc.comm.bcast(out, root=0)
