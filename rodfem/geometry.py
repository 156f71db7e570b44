"""Rod centrelines and their reference triads (source 001 (6.1): D_i = P0 E_i; source 000 10.2.7).

A centreline is a curve R(s) parametrised by its arc length s in [0, L]. Each kind here gives the
position, the unit tangent D3 = R'(s), an *untwisted* transported triad (D1, D2, D3) from a d1 given
at the start, and the Darboux vector of that triad (its spatial curvature, so that
D_i' = omega x D_i, source 000 10.2.3 / source 001 (6.4) with nu0 = P0^T omega). A linear pretwist
phi(s) of the section about D3 is added on top by :class:`ReferenceTriad`.

Transport rules (documented in README: Rod scenes):

* straight: the triad is constant;
* arc: the triad turns about the binormal t0 x n0 at the rate 1/radius (for a plane curve the
  Frenet frame and the rotation-minimising frame coincide);
* helix: the triad is fixed to the Frenet frame (``frame: frenet``, the default: a coil spring's
  wire keeps its orientation to the principal normal), or rotation-minimising
  (``frame: parallel``: the Frenet frame untwisted at the rate of the curve's torsion tau);
* points: a cubic spline through the points, with the rotation-minimising (parallel) frame.

All classes work in numpy only (rotations from :mod:`rodfem.numerics.rotations`);
:func:`build_rod_mesh` turns a centreline into a dolfinx interval mesh embedded in 3D whose
coordinate element has the rod's degree, with every node on the curve (STACK_NOTES: a P2 rod on
chord geometry converges only as O(h^2)). :func:`triad_from_rod_block` builds the reference triad
of a scene's ``rod`` block (centreline, ``d1``, ``twist_deg``); the rods and the 3D solid both use
it.
"""

from __future__ import annotations

import abc

import numpy as np
import numpy.typing as npt

from crosssections import lean
from rodfem.errors import GeometryError
from rodfem.numerics.rotations import rotation_matrix

__all__ = [
    "Centerline", "Straight", "Arc", "Helix", "PointsCurve", "ReferenceTriad",
    "rotation_matrix", "build_rod_mesh", "RodMesh", "triad_from_rod_block", "CENTERLINE_KEYS",
]


def _unit(v: npt.ArrayLike, name: str) -> np.ndarray:
    v = np.asarray(v, dtype=float).reshape(3)
    n = np.linalg.norm(v)
    if not np.isfinite(n) or n == 0.0:
        raise GeometryError(f"{name} must be a non-zero 3-vector, got {v.tolist()}")
    return v / n


def _default_d1(t0: np.ndarray) -> np.ndarray:
    """Global z made normal to t0 (x if t0 is along z): the default radial of a helix."""
    ref = np.array([0.0, 0.0, 1.0]) if abs(t0[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    d = ref - ref.dot(t0) * t0
    return d / np.linalg.norm(d)


def default_section_d1(t0: np.ndarray) -> np.ndarray:
    """The default section axis d1 of straight and points centrelines: the one that puts the
    section's s2 = d2 as close to global +z as the tangent allows, so a section keeps its
    drawn "up" (a rod along x: d1 = +y, d2 = +z). For a vertical rod (tangent along +-z)
    d1 = +x. d2 = the part of +z normal to t0, d1 = d2 x t0 (the triad is right-handed:
    d1 x d2 = d3 = t0)."""
    t0 = np.asarray(t0, dtype=float)
    n = float(np.linalg.norm(t0))
    if not np.isfinite(n) or n < 1e-300:
        raise GeometryError(f"rod.centerline: the tangent at the start is {t0.tolist()}, not a "
                            "direction; give a centreline whose first two points differ")
    t0 = t0 / n
    z = np.array([0.0, 0.0, 1.0])
    d2 = z - z.dot(t0) * t0
    if np.linalg.norm(d2) < 1e-6:  # vertical
        x = np.array([1.0, 0.0, 0.0])
        d = x - x.dot(t0) * t0
        return d / np.linalg.norm(d)
    d2 /= np.linalg.norm(d2)
    d1 = np.cross(d2, t0)
    return d1 / np.linalg.norm(d1)


class Centerline(abc.ABC):
    """A curve R(s) by arc length, with an untwisted transported triad."""

    length: float

    @abc.abstractmethod
    def position(self, s: np.ndarray) -> np.ndarray:
        """Points R(s), shape (n, 3)."""

    @abc.abstractmethod
    def triad(self, s: np.ndarray) -> np.ndarray:
        """Untwisted triads, shape (n, 3, 3) with columns (D1, D2, D3), D3 the unit tangent."""

    @abc.abstractmethod
    def darboux(self, s: np.ndarray) -> np.ndarray:
        """Spatial curvature vector omega(s) of :meth:`triad`, D_i' = omega x D_i, shape (n, 3)."""

    @property
    def planar_normal(self) -> np.ndarray | None:
        """Unit normal of the plane holding the curve, or None for a space curve."""
        return None

    def tangent(self, s: np.ndarray) -> np.ndarray:
        return self.triad(s)[..., :, 2]

    @staticmethod
    def _frame_from(t0: np.ndarray, d1: npt.ArrayLike | None) -> np.ndarray:
        d = default_section_d1(t0) if d1 is None else np.asarray(d1, dtype=float).reshape(3)
        d = d - d.dot(t0) * t0
        if np.linalg.norm(d) < 1e-8:
            raise GeometryError("rod.d1 is parallel to the centreline tangent at the start: "
                                "give a d1 normal to the tangent")
        d = d / np.linalg.norm(d)
        return np.column_stack([d, np.cross(t0, d), t0])


@lean.dataclass(frozen=True)
class Straight(Centerline):
    """Straight segment from ``start`` to ``end``."""

    start: tuple[float, float, float]
    end: tuple[float, float, float]
    d1: tuple[float, float, float] | None = None

    def __post_init__(self):
        L = float(np.linalg.norm(np.subtract(self.end, self.start)))
        if not L > 0.0:
            raise GeometryError("rod.centerline: straight centreline needs start != end "
                                "(zero length)")
        object.__setattr__(self, "length", L)
        t = (np.asarray(self.end, float) - np.asarray(self.start, float)) / L
        object.__setattr__(self, "_F0", self._frame_from(t, self.d1))

    def position(self, s):
        s = np.atleast_1d(np.asarray(s, float))
        return np.asarray(self.start, float) + s[:, None] * self._F0[:, 2]

    def triad(self, s):
        s = np.atleast_1d(np.asarray(s, float))
        return np.broadcast_to(self._F0, s.shape + (3, 3)).copy()

    def darboux(self, s):
        return np.zeros((np.atleast_1d(s).size, 3))

    @property
    def planar_normal(self):
        return self._F0[:, 0]


@lean.dataclass(frozen=True)
class Arc(Centerline):
    """Circular arc: start point, unit tangent and in-plane normal (towards the centre) at the
    start."""

    radius: float
    angle: float  # radians
    start: tuple[float, float, float] = (0.0, 0.0, 0.0)
    tangent0: tuple[float, float, float] = (1.0, 0.0, 0.0)
    normal0: tuple[float, float, float] = (0.0, 1.0, 0.0)
    d1: tuple[float, float, float] | None = None

    def __post_init__(self):
        if not (self.radius > 0 and self.angle > 0):
            raise GeometryError("rod.centerline: arc needs radius > 0 and angle_deg > 0")
        t0 = _unit(self.tangent0, "rod.centerline.tangent")
        n0 = np.asarray(self.normal0, float)
        n0 = n0 - n0.dot(t0) * t0
        if np.linalg.norm(n0) < 1e-12:
            raise GeometryError("rod.centerline: arc normal must not be parallel to its tangent")
        n0 /= np.linalg.norm(n0)
        object.__setattr__(self, "length", float(self.radius * self.angle))
        object.__setattr__(self, "_t0", t0)
        object.__setattr__(self, "_n0", n0)
        object.__setattr__(self, "_b", np.cross(t0, n0))
        object.__setattr__(self, "_F0", self._frame_from(t0, n0 if self.d1 is None else self.d1))

    def position(self, s):
        phi = np.atleast_1d(np.asarray(s, float)) / self.radius
        c = np.asarray(self.start, float) + self.radius * self._n0
        return c + self.radius * (-np.cos(phi)[:, None] * self._n0
                                  + np.sin(phi)[:, None] * self._t0)

    def triad(self, s):
        phi = np.atleast_1d(np.asarray(s, float)) / self.radius
        return rotation_matrix(self._b, phi) @ self._F0

    def darboux(self, s):
        return np.broadcast_to(self._b / self.radius, (np.atleast_1d(s).size, 3)).copy()

    @property
    def planar_normal(self):
        return self._b


@lean.dataclass(frozen=True)
class Helix(Centerline):
    """Circular helix about ``axis`` through ``center``:
    R(phi) = c + r (cos e1 + sin e2) + p phi/2pi a.

    ``radial`` is e1 (the start lies at c + r e1); a positive pitch is right-handed. The curvature
    and torsion are kappa = r / (r^2 + c^2), tau = c / (r^2 + c^2) with c = pitch / 2 pi
    (source 001 (6.75)); the Frenet frame turns about the axis at the rate 1 / sqrt(r^2 + c^2).
    """

    radius: float
    pitch: float
    turns: float
    center: tuple[float, float, float] = (0.0, 0.0, 0.0)
    axis: tuple[float, float, float] = (0.0, 0.0, 1.0)
    radial: tuple[float, float, float] | None = None
    d1: tuple[float, float, float] | None = None
    frame: str = "frenet"

    def __post_init__(self):
        if not (self.radius > 0 and self.turns > 0):
            raise GeometryError("rod.centerline: helix needs radius > 0 and turns > 0")
        if self.frame not in ("frenet", "parallel"):
            raise GeometryError("rod.centerline.frame must be 'frenet' or 'parallel'")
        a = _unit(self.axis, "rod.centerline.axis")
        e1 = _default_d1(a) if self.radial is None else np.asarray(self.radial, float)
        e1 = e1 - e1.dot(a) * a
        if np.linalg.norm(e1) < 1e-12:
            raise GeometryError("rod.centerline.radial must not be parallel to the axis")
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(a, e1)
        c = self.pitch / (2 * np.pi)
        ell = float(np.hypot(self.radius, c))
        object.__setattr__(self, "_a", a)
        object.__setattr__(self, "_e1", e1)
        object.__setattr__(self, "_e2", e2)
        object.__setattr__(self, "_c", c)
        object.__setattr__(self, "_ell", ell)
        object.__setattr__(self, "length", float(2 * np.pi * self.turns * ell))
        t0 = (self.radius * e2 + c * a) / ell
        n0 = -e1
        object.__setattr__(self, "_F0", self._frame_from(t0, n0 if self.d1 is None else self.d1))

    @property
    def curvature(self) -> float:
        return self.radius / (self.radius**2 + self._c**2)

    @property
    def torsion(self) -> float:
        return self._c / (self.radius**2 + self._c**2)

    def position(self, s):
        phi = np.atleast_1d(np.asarray(s, float)) / self._ell
        return (np.asarray(self.center, float)
                + self.radius * (np.cos(phi)[:, None] * self._e1 + np.sin(phi)[:, None] * self._e2)
                + self._c * phi[:, None] * self._a)

    def triad(self, s):
        s = np.atleast_1d(np.asarray(s, float))
        F = rotation_matrix(self._a, s / self._ell) @ self._F0
        if self.frame == "parallel":
            # untwist the Frenet-fixed frame about the tangent at the rate tau
            F = F @ rotation_matrix(np.array([0.0, 0.0, 1.0]), -self.torsion * s)
        return F

    def darboux(self, s):
        s = np.atleast_1d(np.asarray(s, float))
        w = np.broadcast_to(self._a / self._ell, (s.size, 3)).copy()
        if self.frame == "parallel":
            w -= self.torsion * self.tangent(s)
        return w


class PointsCurve(Centerline):
    """A C2 cubic spline through given points (natural end conditions), with the parallel frame.

    The spline is parametrised by chord length; arc length is tabulated by Gauss quadrature and
    inverted by interpolation and Newton steps. The rotation-minimising frame is transported by the
    double-reflection method on a fine grid and rotated minimally onto the exact tangent between
    grid points.
    """

    def __init__(self, points: npt.ArrayLike, d1: npt.ArrayLike | None = None, fine: int = 64):
        from scipy.interpolate import CubicSpline

        P = np.asarray(points, dtype=float)
        if P.ndim != 2 or P.shape[1] != 3 or P.shape[0] < 2:
            raise GeometryError("rod.centerline.points must be a list of at least two [x, y, z]")
        chords = np.linalg.norm(np.diff(P, axis=0), axis=1)
        if np.any(chords <= 0):
            raise GeometryError("rod.centerline.points has repeated consecutive points")
        u = np.concatenate([[0.0], np.cumsum(chords)])
        self._spl = CubicSpline(u, P, bc_type="natural" if len(P) > 2 else "not-a-knot")
        if len(P) == 2:
            self._spl = CubicSpline(u, P, bc_type=((2, np.zeros(3)), (2, np.zeros(3))))
        self._d1spl = self._spl.derivative(1)
        self._d2spl = self._spl.derivative(2)
        # arc-length table: Gauss-Legendre per fine interval
        ug = np.linspace(0.0, u[-1], fine * (len(P) - 1) + 1)
        xg, wg = np.polynomial.legendre.leggauss(6)
        a, b = ug[:-1, None], ug[1:, None]
        uq = 0.5 * (a + b) + 0.5 * (b - a) * xg
        speed = np.linalg.norm(self._d1spl(uq.ravel()), axis=1).reshape(uq.shape)
        ds = 0.5 * (b - a)[:, 0] * (speed @ wg)
        self._ug = ug
        self._sg = np.concatenate([[0.0], np.cumsum(ds)])
        self.length = float(self._sg[-1])
        # parallel transport (double reflection, Wang et al. 2008) on the fine grid
        T = self._unit_t(ug)
        F0 = self._frame_from(T[0], d1)
        r = self._spl(ug)
        R = np.empty((ug.size, 3))
        R[0] = F0[:, 0]
        for i in range(ug.size - 1):
            v1 = r[i + 1] - r[i]
            c1 = v1 @ v1
            rL = R[i] - (2.0 / c1) * (v1 @ R[i]) * v1
            tL = T[i] - (2.0 / c1) * (v1 @ T[i]) * v1
            v2 = T[i + 1] - tL
            c2 = v2 @ v2
            R[i + 1] = rL - (2.0 / c2) * (v2 @ rL) * v2 if c2 > 1e-300 else rL
        self._Rg = R
        self._Tg = T

    def _unit_t(self, u):
        d = self._d1spl(u)
        return d / np.linalg.norm(d, axis=-1, keepdims=True)

    def _u_of_s(self, s):
        s = np.clip(np.atleast_1d(np.asarray(s, float)), 0.0, self.length)
        u = np.interp(s, self._sg, self._ug)
        for _ in range(3):  # Newton on s(u) = s; the table error is O(h^6)
            i = np.clip(np.searchsorted(self._ug, u) - 1, 0, self._ug.size - 2)
            xg, wg = np.polynomial.legendre.leggauss(6)
            a = self._ug[i]
            uq = 0.5 * (a[:, None] + u[:, None]) + 0.5 * (u - a)[:, None] * xg
            sp = np.linalg.norm(self._d1spl(uq.ravel()), axis=1).reshape(uq.shape)
            s_u = self._sg[i] + 0.5 * (u - a) * (sp @ wg)
            u = u - (s_u - s) / np.linalg.norm(self._d1spl(u), axis=1)
        return u

    def position(self, s):
        return self._spl(self._u_of_s(s))

    def triad(self, s):
        u = self._u_of_s(s)
        t = self._unit_t(u)
        i = np.clip(np.searchsorted(self._ug, u, side="right") - 1, 0, self._ug.size - 1)
        d1 = self._Rg[i]
        tg = self._Tg[i]
        # minimal rotation taking tg to t, applied to d1
        ax = np.cross(tg, t)
        sn = np.linalg.norm(ax, axis=1)
        cs = np.einsum("ij,ij->i", tg, t)
        ang = np.arctan2(sn, cs)
        unit = np.where(sn[:, None] > 1e-300, ax / np.maximum(sn, 1e-300)[:, None], 0.0)
        Rm = rotation_matrix(unit, ang)
        d1 = np.einsum("nij,nj->ni", Rm, d1)
        d1 = d1 - np.einsum("ij,ij->i", d1, t)[:, None] * t
        d1 /= np.linalg.norm(d1, axis=1, keepdims=True)
        return np.stack([d1, np.cross(t, d1), t], axis=-1)

    def darboux(self, s):
        u = self._u_of_s(s)
        r1, r2 = self._d1spl(u), self._d2spl(u)
        sp = np.linalg.norm(r1, axis=1, keepdims=True)
        return np.cross(r1, r2) / sp**3  # kappa b; the parallel frame has no twist

    @property
    def planar_normal(self):
        P = self._spl(self._ug)
        Q = P - P.mean(axis=0)
        _, sv, vt = np.linalg.svd(Q, full_matrices=False)
        if sv[-1] <= 1e-10 * max(sv[0], 1e-300):
            n = vt[-1]
            return n / np.linalg.norm(n)
        return None


@lean.dataclass(frozen=True)
class ReferenceTriad:
    """The reference triad D_i(s) = P0(s) E_i: a transported triad turned by a linear pretwist.

    phi(s) = twist0 + (twist1 - twist0) s / L (radians) about D3 (source 000 10.2.7: initially
    twisted rods). The intrinsic curvature in section components is
    nu0 = P0^T (omega + phi' D3) (source 001 (6.2)-(6.3)).
    """

    curve: Centerline
    twist0: float = 0.0
    twist1: float = 0.0

    def phi(self, s):
        return self.twist0 + (self.twist1 - self.twist0) * np.asarray(s, float) / self.curve.length

    def frame(self, s) -> np.ndarray:
        s = np.atleast_1d(np.asarray(s, float))
        return self.curve.triad(s) @ rotation_matrix(np.array([0.0, 0.0, 1.0]), self.phi(s))

    def intrinsic_curvature(self, s) -> np.ndarray:
        s = np.atleast_1d(np.asarray(s, float))
        F = self.frame(s)
        w = self.curve.darboux(s) + ((self.twist1 - self.twist0) / self.curve.length) * F[..., :, 2]
        return np.einsum("nji,nj->ni", F, w)


@lean.dataclass
class RodMesh:
    """A rod mesh and the arc-length bookkeeping needed by the models.

    Attributes:
        mesh: dolfinx interval mesh in gdim 3, coordinate element of degree ``degree``.
        degree: polynomial degree of geometry and fields.
        s_vertices: arc length of each original vertex (index = original vertex number).
        vertex_s: arc length of each local topology vertex (owned and ghost).
        cell_sign: +1 where a cell's reference direction runs along increasing s, else -1.
    """

    mesh: object
    degree: int
    triad: ReferenceTriad
    s_vertices: np.ndarray
    vertex_s: np.ndarray
    cell_sign: np.ndarray

    @property
    def length(self) -> float:
        return self.triad.curve.length

    def vertex_at(self, s: float, tol: float = 1e-9) -> np.ndarray:
        """Local topology vertices at arc length s (empty on ranks that do not hold it)."""
        return np.flatnonzero(np.abs(self.vertex_s - s) <= tol * max(self.length, 1.0)).astype(
            np.int32)


def build_rod_mesh(triad: ReferenceTriad, elements: int, degree: int, comm=None,
                   breaks: npt.ArrayLike = ()) -> RodMesh:
    """Interval mesh of the centreline with every node on the curve.

    Vertices are equally spaced in arc length; interior points in ``breaks`` (arc lengths where
    point loads or supports act) are moved onto the nearest vertex. Nodes are created on rank 0.
    """
    from mpi4py import MPI

    import basix.ufl
    import dolfinx
    import ufl

    comm = MPI.COMM_WORLD if comm is None else comm
    if int(elements) < 1 or int(degree) < 1:
        raise GeometryError("rod.elements and rod.degree must be positive integers")
    n, p = int(elements), int(degree)
    L = triad.curve.length
    sv = np.linspace(0.0, L, n + 1)
    for b in sorted({float(x) for x in breaks}):
        if 0.0 < b < L:
            i = int(np.argmin(np.abs(sv - b)))
            if 0 < i < n:
                sv[i] = b
    if np.any(np.diff(sv) <= 0):
        raise GeometryError("rod.elements is too small for the points where loads and supports act;"
                            " increase rod.elements")
    xi = basix.ufl.element("Lagrange", "interval", p).basix_element.points[:, 0]
    # basix orders vertex 0 (xi=0), vertex 1 (xi=1), then interior points
    interior = xi[2:]
    s_nodes = [sv]
    cells = np.empty((n, p + 1), dtype=np.int64)
    cells[:, 0], cells[:, 1] = np.arange(n), np.arange(1, n + 1)
    for k, x in enumerate(interior):
        s_nodes.append(sv[:-1] + x * np.diff(sv))
        cells[:, 2 + k] = n + 1 + k * n + np.arange(n)
    s_all = np.concatenate(s_nodes)
    if comm.rank == 0:
        x = triad.curve.position(s_all)
    else:
        x = np.empty((0, 3))
        cells = np.empty((0, p + 1), dtype=np.int64)
    domain = ufl.Mesh(basix.ufl.element("Lagrange", "interval", p, shape=(3,)))
    # ghost cells across shared facets: interior point loads (dS over a vertex) on a process
    # boundary are then integrated once, by the facet's owner
    part = dolfinx.mesh.create_cell_partitioner(dolfinx.mesh.GhostMode.shared_facet)
    mesh = dolfinx.mesh.create_mesh(comm, cells, x, domain, partitioner=part)
    mesh.topology.create_connectivity(0, 1)
    mesh.topology.create_connectivity(1, 0)
    mesh.topology.create_connectivity(1, 1)
    # arc length of local vertices and orientation of local cells from the original node numbers
    nv = mesh.topology.index_map(0).size_local + mesh.topology.index_map(0).num_ghosts
    g_of_v = dolfinx.mesh.entities_to_geometry(mesh, 0, np.arange(nv, dtype=np.int32)).reshape(-1)
    orig = np.asarray(mesh.geometry.input_global_indices, dtype=np.int64)
    vertex_s = s_all[orig[g_of_v]]
    dm = mesh.geometry.dofmap
    s_cell0 = s_all[orig[dm[:, 0]]]
    s_cell1 = s_all[orig[dm[:, 1]]]
    sign = np.where(s_cell1 > s_cell0, 1.0, -1.0)
    return RodMesh(mesh=mesh, degree=p, triad=triad, s_vertices=sv, vertex_s=vertex_s,
                   cell_sign=sign)


# -- the scene's rod block ------------------------------------------------------------------------
#: keys of ``rod.centerline`` for each kind (README: Rod scenes)
CENTERLINE_KEYS = {
    "straight": {"kind", "start", "end"},
    "arc": {"kind", "radius", "angle_deg", "start", "tangent", "normal"},
    "helix": {"kind", "radius", "pitch", "turns", "center", "axis", "radial", "frame"},
    "points": {"kind", "points", "corners"},  # corners: rodfem.structures (kinks kept)
}


def _vec(x, n, where) -> np.ndarray:
    try:
        v = np.asarray(x, dtype=float).reshape(-1)
    except (TypeError, ValueError) as exc:
        raise GeometryError(f"{where} must be a list of {n} numbers") from exc
    if v.shape != (n,) or not np.all(np.isfinite(v)):
        raise GeometryError(f"{where} must be a list of {n} finite numbers, got {x!r}")
    return v


def _number(x, where, positive=False) -> float:
    try:
        v = float(x)
    except (TypeError, ValueError) as exc:
        raise GeometryError(f"{where} must be a number, got {x!r}") from exc
    if positive and not v > 0:
        raise GeometryError(f"{where} must be positive, got {x!r}")
    return v


def triad_from_rod_block(rod: dict) -> ReferenceTriad:
    """The reference triad of a scene's ``rod`` block: ``centerline`` (straight, arc, helix,
    points), ``d1`` and ``twist_deg`` (README: Rod scenes). Other keys of ``rod`` are not read.

    Raises:
        rodfem.errors.GeometryError: a missing or unknown key, or a value that builds no
            curve (the message names the key).
    """
    if "centerline" not in rod:
        raise GeometryError("rod.centerline is missing (e.g. {kind: straight, start: [0,0,0], "
                            "end: [1,0,0]})")
    c = rod["centerline"]
    if not isinstance(c, dict) or c.get("kind") not in CENTERLINE_KEYS:
        raise GeometryError(f"rod.centerline.kind must be one of {sorted(CENTERLINE_KEYS)}")
    kind = c["kind"]
    extra = sorted(set(c) - CENTERLINE_KEYS[kind])
    if extra:
        raise GeometryError(f"unknown key(s) {extra} in rod.centerline ({kind}); allowed: "
                            f"{sorted(CENTERLINE_KEYS[kind])}")
    d1 = None if rod.get("d1") is None else tuple(_vec(rod["d1"], 3, "rod.d1"))
    if kind == "straight":
        for k in ("start", "end"):
            if k not in c:
                raise GeometryError(f"rod.centerline (straight) needs {k}")
        curve = Straight(tuple(_vec(c["start"], 3, "rod.centerline.start")),
                         tuple(_vec(c["end"], 3, "rod.centerline.end")), d1=d1)
    elif kind == "arc":
        for k in ("radius", "angle_deg"):
            if k not in c:
                raise GeometryError(f"rod.centerline (arc) needs {k}")
        curve = Arc(radius=_number(c["radius"], "rod.centerline.radius", positive=True),
                    angle=np.deg2rad(_number(c["angle_deg"], "rod.centerline.angle_deg",
                                             positive=True)),
                    start=tuple(_vec(c.get("start", (0, 0, 0)), 3, "rod.centerline.start")),
                    tangent0=tuple(_vec(c.get("tangent", (1, 0, 0)), 3,
                                        "rod.centerline.tangent")),
                    normal0=tuple(_vec(c.get("normal", (0, 1, 0)), 3, "rod.centerline.normal")),
                    d1=d1)
    elif kind == "helix":
        for k in ("radius", "pitch", "turns"):
            if k not in c:
                raise GeometryError(f"rod.centerline (helix) needs {k}")
        curve = Helix(radius=_number(c["radius"], "rod.centerline.radius", positive=True),
                      pitch=_number(c["pitch"], "rod.centerline.pitch"),
                      turns=_number(c["turns"], "rod.centerline.turns", positive=True),
                      center=tuple(_vec(c.get("center", (0, 0, 0)), 3, "rod.centerline.center")),
                      axis=tuple(_vec(c.get("axis", (0, 0, 1)), 3, "rod.centerline.axis")),
                      radial=None if c.get("radial") is None
                      else tuple(_vec(c["radial"], 3, "rod.centerline.radial")),
                      d1=d1, frame=str(c.get("frame", "frenet")))
    else:
        if "points" not in c:
            raise GeometryError("rod.centerline (points) needs points: [[x, y, z], ...]")
        curve = PointsCurve(c["points"], d1=d1)
    tw = _vec(rod.get("twist_deg", (0.0, 0.0)), 2, "rod.twist_deg")
    return ReferenceTriad(curve, *np.deg2rad(tw))
