"""The materials of a section spec: ``materials: {NAME: {...}}``, one of four forms.

======================  =====================================================================
form                    keys
======================  =====================================================================
isotropic               any two of ``E``, ``nu``, ``G``; ``rho``, ``fy``
transversely isotropic  ``E``, ``nu``, ``G`` (axial), ``E_plane``, ``nu_plane`` (in the section
                        plane; ``E*``, ``nu*`` accepted), ``rho`` -- source 003 eq. (40)
orthotropic             ``orthotropic: {E1, E2, E3, G12, G13, G23, nu12, nu13, nu23}``, ``rho``
anisotropic             ``anisotropic``: the 6x6 Voigt stiffness in material axes, ``rho``
======================  =====================================================================

The form is told by its keys (``orthotropic``, ``anisotropic``, ``E_plane``/``nu_plane``, else
isotropic). Checked here: types, signs and ranges of single constants, and which keys go
together. Positive definiteness (which needs all constants at once) is the material's own check
(:mod:`crosssections.materials`), which names the material.

Units: consistent (the calculator is unit-agnostic); moduli in force/length^2, densities in
mass/length^3.
"""

from __future__ import annotations

from crosssections.schema.core import Invalid, Schema, key, schema_class

__all__ = ["IsotropicMaterial", "TransverselyIsotropicMaterial", "OrthotropicConstants",
           "OrthotropicMaterial", "AnisotropicMaterial", "Material", "MODULUS", "DENSITY"]

MODULUS = "force/length^2"
DENSITY = "mass/length^3"
Matrix = tuple[tuple[float, ...], ...]

_RHO_DOC = "density (mass per volume); 0 = no mass (the mass matrix is then zero)"
_FY_DOC = ("yield strength: the plastic moments Mp = int fy |d| dA and the plastic neutral axes "
           "of the design analysis (every material of the section needs one)")


@schema_class
class IsotropicMaterial(Schema):
    """Isotropic: any two of E, nu, G, and the density."""

    __schema_select__ = None  # the form taken when no other form's key is present
    __schema_name__ = "isotropic"

    E: float | None = key(None, gt=0, doc="Young's modulus", unit=MODULUS,
                          default_doc="from G and nu")
    nu: float | None = key(None, gt=-1, lt=0.5, doc="Poisson's ratio (an isotropic material is "
                           "positive definite only for -1 < nu < 0.5)", default_doc="from E and G")
    G: float | None = key(None, gt=0, doc="shear modulus", unit=MODULUS,
                          default_doc="E / (2 (1 + nu))")
    rho: float = key(0.0, ge=0, doc=_RHO_DOC, unit=DENSITY)
    fy: float | None = key(None, gt=0, doc=_FY_DOC, unit=MODULUS, default_doc="none")

    def __check__(self):
        given = [k for k in ("E", "nu", "G") if getattr(self, k) is not None]
        if len(given) != 2:
            raise Invalid("", f"needs exactly two of E, nu, G (an isotropic material), got "
                          f"{given or 'none'}", "give E and nu, E and G, or G and nu")


@schema_class
class TransverselyIsotropicMaterial(Schema):
    """Transversely isotropic about the rod axis (source 003 eq. (40)): E, nu, G along the axis,
    E_plane, nu_plane in the section plane."""

    __schema_select__ = ("E_plane", "nu_plane", "E*", "nu*", "E_star", "nu_star")
    __schema_name__ = "transversely isotropic"

    E: float = key(gt=0, doc="axial modulus", unit=MODULUS)
    nu: float = key(doc="axial Poisson ratio: an axial stress s33 gives the in-plane strains "
                    "-nu s33 / E")
    G: float = key(gt=0, doc="axial shear modulus (independent of E and nu)", unit=MODULUS)
    E_plane: float = key(gt=0, doc="modulus in the section plane (E*)", unit=MODULUS,
                         aliases=("E*", "E_star"))
    nu_plane: float = key(gt=-1, lt=1, doc="Poisson ratio in the section plane (nu*)",
                          aliases=("nu*", "nu_star"))
    rho: float = key(0.0, ge=0, doc=_RHO_DOC, unit=DENSITY)
    fy: float | None = key(None, gt=0, doc="axial " + _FY_DOC, unit=MODULUS, default_doc="none")


@schema_class
class OrthotropicConstants(Schema):
    """The nine constants in material axes: 1 the fibre, 2 transverse in the ply, 3 through the
    thickness; nu_ij is the strain in j under a stress in i (nu_ij / E_i = nu_ji / E_j)."""

    E1: float = key(gt=0, doc="modulus along the fibre", unit=MODULUS)
    E2: float = key(gt=0, doc="modulus transverse in the ply", unit=MODULUS)
    E3: float = key(gt=0, doc="modulus through the thickness", unit=MODULUS)
    G12: float = key(gt=0, doc="shear modulus in the 1-2 plane", unit=MODULUS)
    G13: float = key(gt=0, doc="shear modulus in the 1-3 plane", unit=MODULUS)
    G23: float = key(gt=0, doc="shear modulus in the 2-3 plane", unit=MODULUS)
    nu12: float = key(doc="Poisson ratio: strain in 2 under a stress in 1")
    nu13: float = key(doc="Poisson ratio: strain in 3 under a stress in 1")
    nu23: float = key(doc="Poisson ratio: strain in 3 under a stress in 2")


@schema_class
class OrthotropicMaterial(Schema):
    """Orthotropic in material axes (turned into the section by a fibre angle or a ply)."""

    __schema_select__ = "orthotropic"
    __schema_name__ = "orthotropic"

    orthotropic: OrthotropicConstants = key(doc="E1, E2, E3, G12, G13, G23, nu12, nu13, nu23 "
                                            "(1 fibre, 2 transverse in the ply, 3 thickness)")
    rho: float = key(0.0, ge=0, doc=_RHO_DOC, unit=DENSITY)


@schema_class
class AnisotropicMaterial(Schema):
    """General anisotropic: the 6x6 Voigt stiffness in material axes (21 constants)."""

    __schema_select__ = "anisotropic"
    __schema_name__ = "anisotropic"

    anisotropic: Matrix = key(shape=(6, 6), doc="6x6 Voigt stiffness in material axes, order "
                              "11, 22, 33, 23, 13, 12 with engineering shear strains; symmetric "
                              "positive definite", unit=MODULUS)
    rho: float = key(0.0, ge=0, doc=_RHO_DOC, unit=DENSITY)


Material = (OrthotropicMaterial | AnisotropicMaterial | TransverselyIsotropicMaterial
            | IsotropicMaterial)
