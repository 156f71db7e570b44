"""Section averages at stations: mean displacement, best-fit rotation, resultants (MPI-reduced).

Every station of a :class:`~rodfem.solid.geometry.SolidMesh` is a planar face of the mesh. For a
P_p displacement on an isoparametric mesh, face integrals of quantities linear in the nodal
values are exact sums over the face's nodes with the weights ``w_j = int_face phi_j dA`` and
``w_j X_j`` (assembled once), so for the face with area A and centroid Xbar:

- mean displacement ``ubar = int u dA / A``;
- current centroid ``xbar = Xbar + ubar``;
- deformation moment ``H = int (x - xbar) (X - Xbar)^T dA`` and the best-fit rotation ``R``
  minimising ``int |R (X - Xbar) - (x - xbar)|^2 dA``: the rotation factor of the polar
  decomposition of H (Kabsch's SVD form, which stays unique for a planar face: rank 2);
- the linearised rotation vector ``theta`` minimising ``int |theta x (X - Xbar) - (u - ubar)|^2``
  (for mode shapes);
- the section resultants (force and moment of the traction over the cut) from nodal forces: the
  force that the part beyond the station exerts on the part before it is the sum, over the
  station's nodes, of the nodal internal-minus-body forces of the cells before the station (the
  consistent "free-body cut"; exact for the FE field in equilibrium); the moment is about the
  current centreline point ``r = xbar + R (R0 - Xbar)`` (R0: reference centreline point), which
  is ``xbar`` when the centreline passes through the centroid.
"""

from __future__ import annotations

from mpi4py import MPI

import dolfinx
import ufl

import numpy as np

from crosssections.lean import dataclass
from rodfem.solid.geometry import END, START, STATION0, SolidMesh

__all__ = ["Stations", "StationKinematics", "best_fit_rotation"]


def best_fit_rotation(H: np.ndarray) -> np.ndarray:
    """Rotation factor of the polar decomposition of ``H`` (Kabsch: ``R = U diag(1,1,d) V^T``)."""
    U, _, Vt = np.linalg.svd(H)
    d = np.sign(np.linalg.det(U @ Vt)) or 1.0
    return U @ np.diag([1.0, 1.0, d]) @ Vt


@dataclass(frozen=True)
class StationKinematics:
    """Averages of the deformed face at each station (arrays over stations).

    Attributes:
        mean_displacement: (n, 3). position: (n, 3) current centroid Xbar + ubar.
        rotation: (n, 3, 3) best-fit rotations (reference -> current).
        centerline_position: (n, 3) current centreline point ``xbar + R (R0 - Xbar)``.
    """

    mean_displacement: np.ndarray
    position: np.ndarray
    rotation: np.ndarray
    centerline_position: np.ndarray


class Stations:
    """The faces at the stations of a solid, with their reference geometry.

    Args:
        solid: the meshed solid.
        V: the vector P_p displacement space (p at least the geometric order).

    Attributes:
        s: arc lengths. area: (n,). centroid: (n, 3). frame: (n, 3, 3) columns D1, D2, D3.
        point: (n, 3) reference centreline points.
        second_moment: (n, 2, 2) int y_a y_b dA about the centroid in (D1, D2) components.
    """

    def __init__(self, solid: SolidMesh, V: dolfinx.fem.FunctionSpace):
        mesh = solid.mesh
        self.comm = mesh.comm
        self.solid = solid
        self.V = V
        self.s = np.asarray(solid.stations, dtype=float)
        n = len(self.s)
        cl = solid.centerline
        n_local = V.dofmap.index_map.size_local
        X = V.tabulate_dof_coordinates()[:n_local]

        v = ufl.TestFunction(V)
        x = ufl.SpatialCoordinate(mesh)
        q = 2 * V.element.basix_element.degree + 2
        md = {"quadrature_degree": q}
        ds = ufl.Measure("ds", mesh, subdomain_data=solid.facet_tags, metadata=md)
        dS = ufl.Measure("dS", mesh, subdomain_data=solid.facet_tags, metadata=md)
        interior = tuple(STATION0 + k for k in range(1, n - 1))
        weights = []
        for f in [None, 0, 1, 2]:
            g = 1.0 if f is None else x[f]
            gp = 1.0 if f is None else x[f]("+")
            form = v[0] * g * ds((START, END))
            if interior:
                form = form + v[0]("+") * gp * dS(interior)
            vec = dolfinx.fem.assemble_vector(dolfinx.fem.form(form))
            vec.scatter_reverse(dolfinx.la.InsertMode.add)
            weights.append(vec.array.reshape(-1, 3)[:n_local, 0].copy())
        w, wx = weights[0], np.column_stack(weights[1:])

        s_nodes = cl.arclength(X)
        tol = 1e-7 * max(cl.length, solid.size)
        self._nodes = []
        for sk in self.s:
            idx = np.flatnonzero(np.abs(s_nodes - sk) < tol)
            self._nodes.append((idx.astype(np.int32), X[idx], w[idx], wx[idx]))

        sums = np.zeros((n, 1 + 3 + 9))
        for k, (_, Xk, wk, wxk) in enumerate(self._nodes):
            sums[k, 0] = wk.sum()
            sums[k, 1:4] = wk @ Xk
            sums[k, 4:] = (wxk.T @ Xk).ravel()  # [a, b] = int X_a X_b
        sums = self.comm.allreduce(sums, MPI.SUM)
        self.area = sums[:, 0]
        self.centroid = sums[:, 1:4] / self.area[:, None]
        S2 = sums[:, 4:].reshape(n, 3, 3)
        self._S2 = S2
        self._Iy = S2 - self.area[:, None, None] * np.einsum("ka,kb->kab", self.centroid,
                                                             self.centroid)
        self.frame = np.array([cl.frame(sk) for sk in self.s])
        self.point = np.array([cl.point(sk) for sk in self.s])
        self.second_moment = np.einsum("kia,kij,kjb->kab", self.frame[:, :, :2], self._Iy,
                                       self.frame[:, :, :2])

    def __len__(self) -> int:
        return len(self.s)

    def _integrals(self, u: dolfinx.fem.Function) -> tuple[np.ndarray, np.ndarray]:
        """(int u dA (n, 3), int u_b X_a dA (n, 3, 3) as [a, b])."""
        n = len(self.s)
        ua = u.x.array.reshape(-1, 3)
        sums = np.zeros((n, 12))
        for k, (idx, _, wk, wxk) in enumerate(self._nodes):
            uk = ua[idx]
            sums[k, :3] = wk @ uk
            sums[k, 3:] = (wxk.T @ uk).ravel()
        sums = self.comm.allreduce(sums, MPI.SUM)
        return sums[:, :3], sums[:, 3:].reshape(n, 3, 3)

    def kinematics(self, u: dolfinx.fem.Function) -> StationKinematics:
        """Mean displacement, centroid position, best-fit rotation at every station."""
        U1, XU = self._integrals(u)
        A = self.area
        ubar = U1 / A[:, None]
        xbar = self.centroid + ubar
        # H[b, a] = int (x - xbar)_b (X - Xbar)_a
        H = (np.transpose(self._S2, (0, 2, 1)) + np.transpose(XU, (0, 2, 1))
             - A[:, None, None] * np.einsum("kb,ka->kba", xbar, self.centroid))
        R = np.array([best_fit_rotation(h) for h in H])
        r = xbar + np.einsum("kij,kj->ki", R, self.point - self.centroid)
        return StationKinematics(ubar, xbar, R, r)

    def linear_kinematics(self, u: dolfinx.fem.Function) -> tuple[np.ndarray, np.ndarray]:
        """Mean displacement (n, 3) and best-fit infinitesimal rotation vector (n, 3)."""
        U1, XU = self._integrals(u)
        A = self.area
        ubar = U1 / A[:, None]
        # G[a, b] = int (X - Xbar)_a (u - ubar)_b
        G = XU - A[:, None, None] * np.einsum("ka,kb->kab", self.centroid, ubar)
        rhs = np.stack([G[:, 1, 2] - G[:, 2, 1], G[:, 2, 0] - G[:, 0, 2],
                        G[:, 0, 1] - G[:, 1, 0]], axis=1)
        J = np.trace(self._Iy, axis1=1, axis2=2)[:, None, None] * np.eye(3) - self._Iy
        theta = np.linalg.solve(J, rhs[..., None])[..., 0]
        return ubar, theta

    def nodal_sums(self, f: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Sum of nodal forces and of ``x_j x f_j`` over each station's owned nodes.

        Args:
            f: (n_local_blocks, 3) nodal forces (owned part). x: (n_local_blocks, 3) positions.

        Returns:
            (force (n, 3), moment about the origin (n, 3)), MPI-reduced.
        """
        n = len(self.s)
        sums = np.zeros((n, 6))
        for k, (idx, *_rest) in enumerate(self._nodes):
            sums[k, :3] = f[idx].sum(axis=0)
            sums[k, 3:] = np.cross(x[idx], f[idx]).sum(axis=0)
        sums = self.comm.allreduce(sums, MPI.SUM)
        return sums[:, :3], sums[:, 3:]

    def node_count(self) -> np.ndarray:
        """Number of nodes on each station face (MPI-reduced), for checks."""
        c = np.array([len(nd[0]) for nd in self._nodes])
        return self.comm.allreduce(c, MPI.SUM)
