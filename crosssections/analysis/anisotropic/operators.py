r"""Material and kinematic operators of the anisotropic section analysis (Giavotto et al. 1983).

Notation: section axes s1, s2 = x1, x2, rod axis d3 = z; Voigt order 11, 22, 33, 23, 13, 12
with engineering shear strains, as in :mod:`crosssections.materials`.

**Kinematics.** The displacement of the beam is a rigid motion of each section plus a
three-component warping displacement w:

    u(x, z) = U(z) + Theta(z) x X + w(x, z),        X = (x1, x2, 0).

The strains are ``eps = Z psi + B w + Bz dw/dz`` with the beam strains (source 001 (6.5)-(6.8),
linearised) ``psi = (eta1, eta2, eta3, nu1, nu2, nu3)``, ``eta = U' + d3 x Theta``,
``nu = Theta'``, and

    Z psi = (0, 0, eta3 + x2 nu1 - x1 nu2, eta2 + x1 nu3, eta1 - x2 nu3, 0),
    B w   = (w1,1, w2,2, 0, w3,2, w3,1, w1,2 + w2,1),
    Bz w  = (0, 0, w3, w2, w1, 0).

The resultants ``theta = (n1, n2, n3, m1, m2, m3) = int Z^T sigma dA`` are then work-conjugate
to psi: n = int (sigma13, sigma23, sigma33), m1 = int x2 sigma33, m2 = -int x1 sigma33,
m3 = int (x1 sigma23 - x2 sigma13) (DEVELOPERS.md conventions), about the origin of the axes.

The warping must not contain a section rigid motion, which the beam variables already carry:
the six modes ``r = c0 e1 + c1 e2 + c2 e3 + c3 (-x2, x1, 0) + c4 x1 e3 + c5 x2 e3``
(translations, in-plane rotation, and the axial modes w3 = x1, w3 = x2, which trade against
the shear strains) are the constraint functions of :mod:`.assembly`.

**Material.** Each cell's material stiffness in its material axes, rotated to the section frame
with the region's ``fibre_angle`` (the axes of :func:`crosssections.materials.fibre_axes` with
t = s1) or each ply's axes (t the wall tangent at the cell's midpoint, or at the quadrature
points where the tangent turns inside cells: :func:`stiffness_field`).
"""

from __future__ import annotations

import math
import time

import dolfinx
import ufl

import numpy as np

from crosssections.analysis.forms import expression
from crosssections.errors import MeshError
from crosssections.lean import dataclass
from crosssections.materials import fibre_axes_many, rotate_stiffness_many
from crosssections.mesh import SectionMesh
from crosssections.spec import SectionSpec

#: resultant names in the 6x6 order
RESULTANTS = ("V1", "V2", "N", "M1", "M2", "T")


# ------------------------------------------------------------------------------- kinematics
def voigt_B(w):
    """B w: the in-plane derivatives of the warping (Voigt, engineering shear strains)."""
    return ufl.as_vector((w[0].dx(0), w[1].dx(1), 0.0, w[2].dx(1), w[2].dx(0),
                          w[0].dx(1) + w[1].dx(0)))


def voigt_Bz(w):
    """Bz w: the strains of an axial derivative w' of the warping."""
    return ufl.as_vector((0.0, 0.0, w[2], w[1], w[0], 0.0))


def voigt_Z(x, p):
    """Z psi for a 6-vector p = (eta1, eta2, eta3, nu1, nu2, nu3)."""
    return ufl.as_vector((0.0, 0.0, p[2] + x[1] * p[3] - x[0] * p[4], p[1] + x[0] * p[5],
                          p[0] - x[1] * p[5], 0.0))


def rigid_modes(x, c):
    """The warping rigid modes r = c0 e1 + c1 e2 + c2 e3 + c3 (-x2, x1, 0) + c4 x1 e3 + c5 x2 e3."""
    return ufl.as_vector((c[0] - c[3] * x[1], c[1] + c[3] * x[0],
                          c[2] + c[4] * x[0] + c[5] * x[1]))


# ---------------------------------------------------------------------------------- material
def needs_anisotropic(spec: SectionSpec) -> bool:
    """True when the scalar Saint-Venant analyses do not apply: a material that is not
    transversely isotropic about the rod axis, or such a material turned off the axis by a
    fibre angle (plies of isotropic materials, and of transversely isotropic ones at angle 0,
    keep the scalar analyses exact)."""
    used = {r.material for r in spec.regions} | set(spec.mesh.tags.values())
    for name in used:
        if not spec.materials[name].transversely_isotropic_about_axis:
            return True
    for r in spec.regions:
        m = spec.materials[r.material]
        if type(m).__name__ != "Isotropic" and abs(math.sin(math.radians(r.fibre_angle))) > 1e-12:
            return True
    return False


def check_connected(smesh: SectionMesh) -> None:
    """Raise MeshError for a section of several disconnected parts (before any assembly)."""
    if smesh.num_parts > 1:
        raise MeshError(
            f"the section has {smesh.num_parts} disconnected parts: the anisotropic analysis "
            "needs one connected section; join the parts (e.g. with a web or a bonded region)"
        )


def cell_stiffness(spec: SectionSpec, smesh: SectionMesh, tags: np.ndarray,
                   points: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Per-cell 6x6 stiffness in the section frame and per-cell material axes.

    Args:
        tags: the material tag of every local cell (owned and ghost).
        points: optional (n, m, 2) physical points in every local cell (e.g. its quadrature
            points): the ply axes are then evaluated at each point (curved walls).

    Returns (C, axes) for the local cells, C (n, 6, 6) and axes (n, 3, 3) at the cell
    midpoints, or (n, m, 6, 6) and (n, m, 3, 3) at the given points.
    """
    mesh = smesh.mesh
    tdim = mesh.topology.dim
    n = len(tags)
    if points is None:
        mid = dolfinx.mesh.compute_midpoints(mesh, tdim, np.arange(n, dtype=np.int32))[:, :2]
        mid = mid[:, None, :]
    else:
        mid = np.asarray(points, dtype=float)[:n]
    m = mid.shape[1]
    C = np.zeros((n, m, 6, 6))
    Q = np.zeros((n, m, 3, 3))
    for tag in np.unique(tags):
        if tag < 0:
            continue
        sel = np.flatnonzero(tags == tag)
        mat = spec.materials[smesh.tag_material[int(tag)]]
        ridx = smesh.tag_region.get(int(tag), -1)
        region = spec.regions[ridx] if ridx is not None and ridx >= 0 else None
        angle = region.fibre_angle if region is not None else 0.0
        tangent = getattr(region, "tangent", None) if region is not None else None
        if tangent is None:
            t = np.tile([1.0, 0.0], (len(sel) * m, 1))
        else:
            t = np.asarray(tangent(mid[sel].reshape(-1, 2)), dtype=float).reshape(-1, 2)
        q = fibre_axes_many(angle, t)
        Q[sel] = q.reshape(len(sel), m, 3, 3)
        C[sel] = rotate_stiffness_many(mat.fibre_frame_stiffness(), q).reshape(len(sel), m, 6, 6)
    if points is None:
        C, Q = C[:, 0], Q[:, 0]
    return C, Q


@dataclass(frozen=True)
class StiffnessField:
    """The material stiffness of the anisotropic analysis on the mesh (section frame).

    Attributes:
        C: per cell (DG0, 6x6), at the cell midpoints; the stresses are recovered with it.
        C_forms: the stiffness the section forms integrate: ``C`` for filled regions and plies
            whose axes are constant in a cell (straight walls, polyline contours); at the
            quadrature points when the ply axes turn inside cells (hollow circles), so that
            they are exact where the forms sample them: midpoint values limit the entries to
            O(h^2) (measured on a [30/-30] tube: 1.6e-4 at h = t/2.5, 1.2e-7 at the
            quadrature points). Assembly with a per-point stiffness costs about 8 times more.
        axes: (n_local_cells, 3, 3) material axes (rows 1, 2, 3) at the cell midpoints.
        seconds: time taken to build it.
    """

    C: dolfinx.fem.Function
    C_forms: dolfinx.fem.Function
    axes: np.ndarray
    seconds: float = 0.0


def stiffness_field(spec: SectionSpec, smesh: SectionMesh, tags: np.ndarray,
                    qdeg: int) -> StiffnessField:
    """The :class:`StiffnessField` of a meshed section for forms of quadrature degree qdeg."""
    t0 = time.perf_counter()
    mesh = smesh.mesh
    Cc, Qc = cell_stiffness(spec, smesh, tags)
    T66 = dolfinx.fem.functionspace(mesh, ("DG", 0, (6, 6)))
    C = dolfinx.fem.Function(T66, name="C")
    cdofs = T66.dofmap.list[:, 0]
    C.x.array.reshape(-1, 36)[cdofs] = Cc.reshape(-1, 36)[: len(cdofs)]
    C_forms = C
    if any(getattr(getattr(r, "tangent", None), "varies_within_cells", False)
           for r in spec.regions):
        import basix.ufl

        qe = basix.ufl.quadrature_element(mesh.basix_cell(), value_shape=(6, 6),
                                          scheme="default", degree=qdeg)
        TQ = dolfinx.fem.functionspace(mesh, qe)
        pts = TQ.element.interpolation_points()
        ncell = len(tags)
        X = expression(ufl.SpatialCoordinate(mesh), pts, mesh.comm).eval(
            mesh, np.arange(ncell, dtype=np.int32)).reshape(ncell, len(pts), 2)
        Cq, _ = cell_stiffness(spec, smesh, tags, points=X)
        C_forms = dolfinx.fem.Function(TQ, name="C_quadrature")
        qdofs = TQ.dofmap.list  # (cells, points)
        C_forms.x.array.reshape(-1, 36)[qdofs.reshape(-1)] = Cq.reshape(-1, 36)[: qdofs.size]
    return StiffnessField(C=C, C_forms=C_forms, axes=Qc, seconds=time.perf_counter() - t0)
