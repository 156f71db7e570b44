"""The calculator's JSON output (``python -m crosssections analyze SPEC --json OUT``), declared.

Every key that :meth:`crosssections.results.SectionResults.to_dict` and the command line write,
with its meaning and unit; ``python -m crosssections schema --out`` prints the JSON Schema.
All quantities are in the spec's axes (s1, s2) and about its origin unless a key says
otherwise, in the spec's consistent units (the calculator is unit-agnostic): "length", "force"
(modulus x area), "mass" (density x volume).

The top level is closed (a new key is declared here first); the blocks of ``details`` hold
every field of each analysis's result and stay open to fields an analysis adds.

Matrix orders: ``stiffness_matrix`` (eta1, eta2, eta3, nu1, nu2, nu3) = (shear 1, shear 2,
extension, bending about s1, bending about s2, torsion), source 001 (6.28)-(6.32), forces
(n1, n2, n3, m1, m2, m3); ``mass_matrix`` (v1, v2, v3, w1, w2, w3); ``classical_stiffness_matrix``
(eta3, nu1, nu2, nu3).
"""

from __future__ import annotations

from crosssections.schema.core import Schema, json_schema, key, schema_class

__all__ = ["MeshInfo", "WeightedDetails", "TorsionDetails", "ShearDetails", "WarpingDetails",
           "AnisotropicDetails", "DesignDetails", "Details", "Stresses", "PlyStresses",
           "ErrorEstimate", "EstimateMesh", "Accuracy", "AccuracyLevel", "CalculatorOutput",
           "output_json_schema"]

Vec2 = tuple[float, float]
Mat2 = tuple[Vec2, Vec2]
Matrix = tuple[tuple[float, ...], ...]

_EXTRA = "further fields of this analysis (kept as written)"
_K6 = ("6x6 about the origin, order (eta1, eta2, eta3, nu1, nu2, nu3) = (shear 1, shear 2, "
       "extension, bending about s1, bending about s2, torsion); force for the shear/extension "
       "block, force*length for the couplings, force*length^2 for bending and torsion")
_K4 = ("4x4 (extension, bending about s1, bending about s2, torsion) about the origin, shear "
       "rigid, free warping")
_M6 = ("6x6 mass about the origin, order (v1, v2, v3, w1, w2, w3): kinetic energy per length "
       "1/2 [v; w]^T M [v; w]; mass/length, mass for the couplings, mass*length for the "
       "rotary inertia")
_AT = "where it occurs [s1, s2]"


def _extra():
    return key(default_factory=dict, doc=_EXTRA)


@schema_class(kw_only=True)
class MeshInfo(Schema):
    """The mesh and discretisation."""

    cells: int = key(ge=0, doc="cells (all ranks)")
    dofs: int = key(ge=0, doc="unknowns of the analysis (3 per node for the anisotropic one)")
    degree: int = key(ge=1, doc="Lagrange degree of the fields")
    geometry_order: int = key(ge=1, doc="polynomial order of the mesh geometry")
    size: float | None = key(None, doc="mesh size used (null for a mesh read from a file "
                             "without mesh.size)", unit="length")
    ranks: int = key(ge=1, doc="MPI ranks")
    mesher: str = key("gmsh", doc="`gmsh` or `layered` (`mesh.mesher`), `file` for a mesh "
                      "read from `mesh.file`")
    parts: int = key(1, ge=1, doc="connected parts of the section (several: tied by rigid "
                     "diaphragms; shear factors then lose their single-section meaning)")


@schema_class(kw_only=True)
class WeightedDetails(Schema):
    """Geometric, modulus-weighted and mass-weighted properties (the `weighted` analysis)."""

    __schema_extra__ = "extra"

    area: float = key(doc="A = int dA", unit="length^2")
    centroid: Vec2 = key(doc="geometric centroid", unit="length")
    I_geometric: Mat2 = key(doc="int y y^T dA about the centroid", unit="length^4")
    EA: float = key(doc="int E dA", unit="force")
    elastic_centroid: Vec2 = key(doc="modulus-weighted centroid, source 003 (43b)", unit="length")
    ES: Vec2 = key(doc="first moments int E x dA about the origin", unit="force*length")
    EI: Mat2 = key(doc="int E y_a y_b dA about the elastic centroid", unit="force*length^2")
    EI_origin: Mat2 = key(doc="int E x_a x_b dA about the origin", unit="force*length^2")
    principal_angle: float = key(doc="from s1 to principal bending axis 1 (abs <= pi/4)",
                                 unit="radian")
    EI_principal: Vec2 = key(doc="principal bending stiffnesses (about p1, about p2)",
                             unit="force*length^2")
    GA: float = key(doc="int G dA", unit="force")
    mass_per_length: float = key(doc="int rho dA", unit="mass/length")
    mass_centroid: Vec2 = key(doc="mass centroid (the centroid when there is no mass)",
                              unit="length")
    mass_inertia: Mat2 = key(doc="int rho x_a x_b dA about the origin, source 003 (53)",
                             unit="mass*length")
    mass_inertia_centroid: Mat2 = key(doc="the same about the mass centroid", unit="mass*length")
    polar_mass_inertia: float = key(doc="int rho (x1^2 + x2^2) dA about the origin",
                                    unit="mass*length")
    extra: dict = _extra()


@schema_class(kw_only=True)
class TorsionDetails(Schema):
    """Saint-Venant torsion (the `torsion` analysis)."""

    __schema_extra__ = "extra"

    GJ: float = key(doc="torsional stiffness, source 003 (45b)", unit="force*length^2")
    J: float | None = key(None, doc="GJ / G for one shear modulus, else null", unit="length^4")
    GJ_unwarped: float = key(doc="int G r^2 dA about the G-weighted centroid: GJ with warping "
                             "neglected", unit="force*length^2")
    EA_phi: float = key(doc="int E phi dA (43b), with int phi dA = 0", unit="force*length^2")
    P: Vec2 = key(doc="(int x1 E phi dA, int x2 E phi dA) (43b)", unit="force*length^3")
    extra: dict = _extra()


@schema_class(kw_only=True)
class ShearDetails(Schema):
    """Flexure: shear centre and shear stiffness (the `shear` analysis)."""

    __schema_extra__ = "extra"

    shear_center: Vec2 = key(doc="Trefftz's (energy) shear centre", unit="length")
    shear_center_flexure: Vec2 = key(doc="resultant point of the zero-rotation flexure "
                                     "stresses", unit="length")
    shear_stiffness: Mat2 = key(doc="energy-consistent K_s at the shear centre", unit="force")
    shear_flexibility: Mat2 = key(doc="K_s^-1", unit="1/force")
    shear_factors: Vec2 = key(doc="diagonal of K_s over int G dA (energy), along s1, s2")
    shear_stiffness_cowper: Mat2 = key(doc="Cowper's (1966) definition", unit="force")
    shear_factors_cowper: Vec2 = key(doc="its diagonal over int G dA")
    extra: dict = _extra()


@schema_class(kw_only=True)
class WarpingDetails(Schema):
    """The warping function about the shear centre (the `warping` analysis)."""

    __schema_extra__ = "extra"

    EGamma: float = key(doc="int E phi_S^2 dA", unit="force*length^4")
    warping_constant: float | None = key(None, doc="Gamma = EGamma / E for one material, else "
                                         "null", unit="length^6")
    phi_S_coefficients: tuple[float, float, float] = key(
        doc="(c0, c1, c2) with phi_S = phi - (c0 + c1 x1 + c2 x2)")
    pole: Vec2 = key((0.0, 0.0), doc="the pole S of phi_S", unit="length")
    warping_shear_stiffness: float | None = key(None, doc="Benscoter's GD = int G |grad phi_S|^2 "
                                                "dA", unit="force*length^2")
    extra: dict = _extra()


@schema_class(kw_only=True)
class AnisotropicDetails(Schema):
    """The fully coupled anisotropic analysis (Giavotto et al. 1983, ANBA's method)."""

    __schema_extra__ = "extra"

    stiffness_matrix: Matrix = key(shape=(6, 6), doc=_K6)
    compliance_matrix: Matrix = key(shape=(6, 6), doc="its inverse (the energy-defined "
                                    "compliance)")
    classical_stiffness_matrix: Matrix = key(shape=(4, 4), doc=_K4)
    mass_matrix: Matrix = key(shape=(6, 6), doc=_M6)
    tension_center: Vec2 = key(doc="where an axial force causes no bending curvature",
                               unit="length")
    shear_center: Vec2 = key(doc="where transverse shear forces cause no twist", unit="length")
    mass_center: Vec2 = key(doc="mass centroid", unit="length")
    area: float = key(doc="geometric area", unit="length^2")
    centroid: Vec2 = key(doc="geometric centroid", unit="length")
    EA: float = key(doc="the classical 4x4's extension stiffness", unit="force")
    EI: Mat2 = key(doc="bending stiffness about the tension centre, EI[a][b] ~ int E y_a y_b",
                   unit="force*length^2")
    principal_angle: float = key(doc="from s1 to the principal bending axis", unit="radian")
    GJ: float = key(doc="the classical 4x4's torsion stiffness", unit="force*length^2")
    GJ_effective: float = key(doc="twist per torque with every other resultant zero (1/F66)",
                              unit="force*length^2")
    shear_stiffness: Mat2 = key(doc="2x2 at the shear centre", unit="force")
    mass_per_length: float = key(doc="int rho dA", unit="mass/length")
    mass_inertia: Mat2 = key(doc="int rho x_a x_b dA about the origin", unit="mass*length")
    dofs: int = key(ge=0, doc="warping unknowns (3 per node)")
    symmetry_defect: float = key(0.0, doc="relative asymmetry of the compliance before "
                                 "symmetrisation (a solve-quality check)")
    timings: dict[str, float] = key(default_factory=dict, doc="seconds per stage", unit="s")
    extra: dict = _extra()


_EI1 = "int E (x2 - e2)^2 dA about the elastic centroid e: bending about s1 (the 6x6's nu1 nu1)"
_EI2 = "int E (x1 - e1)^2 dA: bending about s2 (the 6x6's nu2 nu2)"
_EI12 = "-int E (x1 - e1)(x2 - e2) dA: the product (the 6x6's nu1 nu2 entry about e)"
_PERIM = "length of the outer boundary of every connected part (along the curved cells)"
_PERIM_ALL = "length of all boundaries, outer and holes"
_R = "(r1, r2) = (sqrt(EI1 / EA), sqrt(EI2 / EA)): about s1 and s2 through e (sqrt(I / A) for one "
_R += "material)"
_RP = "(sqrt(EI_p1 / EA), sqrt(EI_p2 / EA)): about the principal axes p1, p2"
_Z = ("one material: [[Z1+, Z1-], [Z2+, Z2-]], Z = I / c with c the distance of the extreme fibre "
      "on the + or - side: about s1 (fibres at max and min x2), about s2 (max and min x1)")
_ZP = "one material: [[Zp1+, Zp1-], [Zp2+, Zp2-]] about the principal axes"
_S = ("one material: (S1, S2) = int |d| dA, d the distance from the plastic neutral axis parallel "
      "to s1 (s2) that halves the area")
_SP = "one material: (Sp1, Sp2), about axes parallel to p1, p2"
_MP = ("every material has fy: (Mp1, Mp2) = int fy |d| dA, d from the plastic neutral axis "
       "parallel to s1 (s2) that halves int fy dA")
_MPP = "every material has fy: about axes parallel to p1, p2"
_PC = ("[x1, x2] where the plastic neutral axes of bending about s1 (x2 = const) and s2 (x1 = "
       "const) cross (fy-weighted when every material has fy, else area)")
_PCP = "where the plastic neutral axes of bending about p1 and p2 cross"


@schema_class(kw_only=True)
class DesignDetails(Schema):
    """Design properties (the `design` analysis): section moduli, plastic moduli, radii of
    gyration, perimeter."""

    __schema_extra__ = "extra"

    perimeter: float = key(doc=_PERIM, unit="length")
    perimeter_total: float = key(doc=_PERIM_ALL, unit="length")
    radii_of_gyration: Vec2 = key(doc=_R, unit="length")
    radii_of_gyration_principal: Vec2 = key(doc=_RP, unit="length")
    extreme_fibres: Mat2 = key(doc="[[c1+, c1-], [c2+, c2-]]: distances of the extreme fibres "
                               "from e, on either side of s1 (along s2) and of s2 (along s1)",
                               unit="length")
    extreme_fibres_principal: Mat2 = key(doc="the same about p1, p2", unit="length")
    section_moduli: Mat2 | None = key(None, doc=_Z, unit="length^3")
    section_moduli_principal: Mat2 | None = key(None, doc=_ZP, unit="length^3")
    plastic_moduli: Vec2 | None = key(None, doc=_S, unit="length^3")
    plastic_moduli_principal: Vec2 | None = key(None, doc=_SP, unit="length^3")
    plastic_moments: Vec2 | None = key(None, doc=_MP, unit="force*length")
    plastic_moments_principal: Vec2 | None = key(None, doc=_MPP, unit="force*length")
    plastic_centroid: Vec2 | None = key(None, doc=_PC, unit="length")
    plastic_centroid_principal: Vec2 | None = key(None, doc=_PCP, unit="length")
    extra: dict = _extra()


@schema_class(kw_only=True)
class Details(Schema):
    """Every field of every analysis that ran."""

    weighted: WeightedDetails | None = key(None, doc="A, EA, centroids, EI, principal axes, mass")
    torsion: TorsionDetails | None = key(None, doc="GJ, J, GJ_unwarped, EA_phi, P")
    shear: ShearDetails | None = key(None, doc="shear centre, shear stiffness and factors")
    warping: WarpingDetails | None = key(None, doc="EGamma, Gamma, the pole of phi_S")
    anisotropic: AnisotropicDetails | None = key(None, doc="the fully coupled 6x6 and its "
                                                 "derived properties")
    design: DesignDetails | None = key(None, doc="section moduli, plastic moduli, radii of "
                                       "gyration, perimeter")


@schema_class(kw_only=True)
class Stresses(Schema):
    """Extreme stresses of one set of resultants (`--stress`, scalar analyses)."""

    __schema_select__ = None

    resultants: dict[str, float] = key(doc="N, V1, V2, M1, M2, T applied at the origin")
    sigma33_max: float = key(doc="largest axial stress", unit="force/length^2")
    sigma33_max_at: Vec2 = key(doc=_AT, unit="length")
    sigma33_min: float = key(doc="smallest axial stress", unit="force/length^2")
    sigma33_min_at: Vec2 = key(doc=_AT, unit="length")
    tau_max: float = key(doc="largest resultant shear stress |tau|", unit="force/length^2")
    tau_max_at: Vec2 = key(doc=_AT, unit="length")
    von_mises_max: float = key(doc="largest sqrt(sigma33^2 + 3 |tau|^2)", unit="force/length^2")
    von_mises_max_at: Vec2 = key(doc=_AT, unit="length")


@schema_class(kw_only=True)
class PlyStresses(Schema):
    """Stresses and strains in each ply's material axes (`--stress`, anisotropic analysis)."""

    __schema_select__ = "extremes"

    resultants: dict[str, float] = key(doc="N, V1, V2, M1, M2, T applied at the origin")
    extremes: dict[str, tuple[float, Vec2]] = key(
        doc="`stress11_max` ... `strain12_min` (Voigt 11, 22, 33, 23, 13, 12 in ply axes, "
        "engineering shear strains) -> [value, [s1, s2] where it occurs]")
    fibre_stress_by_ply: dict[str, Vec2] = key(doc="region label -> [min, max] of the fibre "
                                               "stress sigma_11", unit="force/length^2")


_REL = "relative error estimate of `{}`"


@schema_class(kw_only=True)
class EstimateMesh(Schema):
    """The other mesh solved for the estimate (``error_estimate.mesh``)."""

    cells: int = key(ge=0, doc="cells (all ranks)")
    dofs: int = key(ge=0, doc="unknowns")
    degree: int = key(ge=1, doc="Lagrange degree (the result's)")
    size: float | None = key(None, doc="mesh size (half the result's)", unit="length")


@schema_class(kw_only=True)
class ErrorEstimate(Schema):
    """Estimated discretisation errors of the results, relative, under the results' own keys
    (crosssections.accuracy): the same section meshed at half the size, Richardson's factor
    applied; for a mesh read from a file, the same mesh at degree p + 1. Absent with
    `mesh.error_estimate: false`."""

    max: float | None = key(ge=0, doc="the largest of the estimates below (what "
                            "`mesh.accuracy` compares with its tolerance); null: not estimated "
                            "(`note` says why; no other estimate then)")
    method: str = key(doc="`h/2`: the same degree on a mesh of half the size; `p+1`: degree "
                      "p + 1 on the same mesh (a mesh read from `mesh.file`, which is its own "
                      "geometry), the difference as it is (factor 1)")
    GJ: float | None = key(None, ge=0, doc=_REL.format("GJ"))
    J: float | None = key(None, ge=0, doc=_REL.format("J"))
    shear_center: float | None = key(None, ge=0, doc="|error of `shear_center`| / L, L the "
                                     "section's characteristic length (larger bounding-box "
                                     "side)")
    shear_stiffness: float | None = key(None, ge=0, doc="of `shear_stiffness` (Frobenius "
                                        "norms)")
    stiffness_matrix: float | None = key(None, ge=0, doc="|D dK D| / |D K D| of "
                                         "`stiffness_matrix`, D = diag(1, 1, 1, 1/L, 1/L, 1/L) "
                                         "(Frobenius norms: force, force*length and "
                                         "force*length^2 entries weigh alike)")
    classical_stiffness_matrix: float | None = key(None, ge=0, doc="the same for the 4x4, D = "
                                                   "diag(1, 1/L, 1/L, 1/L)")
    EGamma: float | None = key(None, ge=0, doc=_REL.format("EGamma"))
    warping_constant: float | None = key(None, ge=0, doc=_REL.format("warping_constant"))
    area: float | None = key(None, ge=0, doc=_REL.format("area") + " (0 exactly for polygons: "
                             "straight-sided cells integrate exactly)")
    EA: float | None = key(None, ge=0, doc=_REL.format("EA") + " (0 for polygons, but for "
                           "anisotropic sections: the 4x4's entry, from the warping)")
    EI: float | None = key(None, ge=0, doc="of the tensor `EI` (Frobenius; 0 as `EA`)")
    mass_per_length: float | None = key(None, ge=0, doc=_REL.format("mass_per_length")
                                        + " (0 for polygons)")
    mass_matrix: float | None = key(None, ge=0, doc="of `mass_matrix`, scaled as "
                                    "`stiffness_matrix` (0 for polygons)")
    stresses: float | None = key(None, ge=0, doc="with `--stress`: the largest error of the "
                                 "extremes relative to the largest extreme of its kind "
                                 "(stresses, strains); rate p")
    factor: float | None = key(None, doc="Richardson's factor rho^r / (rho^r - 1) applied to the "
                        "differences (stresses: with rate p)")
    rate: float | None = key(None, doc="the rate r assumed: min(2 degree, 4) (null for p+1)")
    size_ratio: float | None = key(None, doc="rho = sqrt(cells of the h/2 mesh / cells), in "
                                   "[1.2, 4] (null for p+1)")
    mesh: EstimateMesh | None = key(None, doc="the h/2 mesh (p+1: the same mesh, its degree)")
    time: float = key(0.0, ge=0, doc="seconds of the estimate's extra mesh and solve",
                      unit="s")
    note: str = key("", doc="what was not estimated and why")


@schema_class(kw_only=True)
class AccuracyLevel(Schema):
    """One mesh of the refinement (``accuracy.levels[*]``)."""

    cells: int = key(ge=0, doc="cells")
    dofs: int = key(ge=0, doc="unknowns")
    degree: int = key(ge=1, doc="Lagrange degree")
    size: float = key(gt=0, doc="mesh size", unit="length")
    estimate: float | None = key(ge=0, doc="`error_estimate.max` at this level (null: not "
                                 "estimated, the h/2 mesh would not fit)")
    time: float = key(ge=0, doc="seconds of this level's mesh and solves (not its estimate's)",
                      unit="s")


@schema_class(kw_only=True)
class Accuracy(Schema):
    """Accuracy on demand (``mesh.accuracy``): the refinement that reached the tolerance."""

    tol: float = key(doc="the relative tolerance asked for")
    reached: bool = key(doc="the reported results have an error estimate below `tol`")
    levels: tuple[AccuracyLevel, ...] = key(doc="the meshes solved, coarse to fine (the last "
                                            "one is reported)")
    strategy: str = key(doc="how the mesh was refined")
    time: float = key(ge=0, doc="seconds of all levels and their estimates", unit="s")
    message: str = key("", doc="why the tolerance was not reached")


@schema_class(kw_only=True)
class CalculatorOutput(Schema):
    """The calculator's JSON: the contract keys (issue 2), the details of every analysis and
    the mesh."""

    __schema_root__ = "output"

    name: str = key(doc="the spec's name (or the file's)")
    area: float | None = key(None, doc="geometric area", unit="length^2")
    centroid: Vec2 | None = key(None, doc="geometric centroid", unit="length")
    EA: float | None = key(None, doc="axial stiffness", unit="force")
    elastic_centroid: Vec2 | None = key(None, doc="modulus-weighted centroid (neutral axis; the "
                                        "tension centre of an anisotropic section)",
                                        unit="length")
    EI: Mat2 | None = key(None, doc="EI[a][b] = int E y_a y_b dA about the elastic centroid "
                          "(y = x - e; EI[0][0] is bending about s2)", unit="force*length^2")
    EI1: float | None = key(None, doc=_EI1, unit="force*length^2")
    EI2: float | None = key(None, doc=_EI2, unit="force*length^2")
    EI12: float | None = key(None, doc=_EI12, unit="force*length^2")
    principal_angle: float | None = key(None, doc="from s1 to principal bending axis 1 (abs <= "
                                        "pi/4)", unit="radian")
    principal_angle_deg: float | None = key(None, doc="the same in degrees", unit="degree")
    perimeter: float | None = key(None, doc=_PERIM, unit="length")
    perimeter_total: float | None = key(None, doc=_PERIM_ALL, unit="length")
    radii_of_gyration: Vec2 | None = key(None, doc=_R, unit="length")
    radii_of_gyration_principal: Vec2 | None = key(None, doc=_RP, unit="length")
    section_moduli: Mat2 | None = key(None, doc=_Z, unit="length^3")
    section_moduli_principal: Mat2 | None = key(None, doc=_ZP, unit="length^3")
    plastic_moduli: Vec2 | None = key(None, doc=_S, unit="length^3")
    plastic_moduli_principal: Vec2 | None = key(None, doc=_SP, unit="length^3")
    plastic_moments: Vec2 | None = key(None, doc=_MP, unit="force*length")
    plastic_moments_principal: Vec2 | None = key(None, doc=_MPP, unit="force*length")
    plastic_centroid: Vec2 | None = key(None, doc=_PC, unit="length")
    plastic_centroid_principal: Vec2 | None = key(None, doc=_PCP, unit="length")
    GJ: float | None = key(None, doc="Saint-Venant torsional stiffness", unit="force*length^2")
    J: float | None = key(None, doc="GJ / G for one shear modulus", unit="length^4")
    shear_center: Vec2 | None = key(None, doc="Trefftz's (energy) shear centre: torsion "
                                    "decouples from shear there", unit="length")
    shear_stiffness: Mat2 | None = key(None, doc="2x2, energy-consistent, at the shear centre",
                                       unit="force")
    warping_constant: float | None = key(None, doc="Gamma (one material)", unit="length^6")
    EGamma: float | None = key(None, doc="int E phi_S^2 dA, warping about the shear centre",
                               unit="force*length^4")
    mass_per_length: float | None = key(None, doc="source 003 (53)", unit="mass/length")
    mass_centroid: Vec2 | None = key(None, doc="mass centroid", unit="length")
    stiffness_matrix: Matrix | None = key(None, shape=(6, 6), doc=_K6)
    classical_stiffness_matrix: Matrix | None = key(None, shape=(4, 4), doc=_K4)
    mass_matrix: Matrix | None = key(None, shape=(6, 6), doc=_M6)
    error_estimate: ErrorEstimate | None = key(None, doc="relative discretisation error "
                                               "estimates under the results' keys (h/2; p+1 "
                                               "for a mesh read from a file)",
                                               default_doc="absent: mesh.error_estimate false")
    accuracy: Accuracy | None = key(None, doc="with mesh.accuracy: the refinement that "
                                    "reached it", default_doc="absent: no mesh.accuracy")
    details: Details = key(default_factory=Details, doc="every field of every analysis")
    mesh: MeshInfo | None = key(None, doc="cells, dofs, degree, geometry order, size, ranks, "
                                "parts")
    timings: dict[str, float] = key(default_factory=dict, doc="seconds per stage", unit="s")
    conventions: dict[str, str] = key(default_factory=dict, doc="the conventions of the keys, "
                                      "in words")
    stresses: PlyStresses | Stresses | None = key(None, doc="with `--stress`: extreme stresses "
                                                  "and where")
    wall_time: float | None = key(None, ge=0, doc="seconds, the whole run (the command line)",
                                  unit="s")
    warnings: tuple[str, ...] = key((), doc="warnings about the section (printed with the table)")
    units: dict[str, str] | str | None = key(None, doc="the spec's units ({length, force, mass, "
                                             "time}: labels of every number; or the spec's free "
                                             "text)", default_doc="absent: consistent units, "
                                             "not named")
    error: dict[str, str] | None = key(None, doc="a run that failed: {kind: input | internal, "
                                       "message} (the only other key then is `name`)")


def output_json_schema() -> dict:
    """The JSON Schema (draft 2020-12) of the calculator's JSON output."""
    return json_schema(CalculatorOutput, title="crosssections output",
                       id_="https://rodfem.org/schema/section-output.json")
