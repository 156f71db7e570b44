"""Hinges and ball joints: rotations released between rods that share a vertex.

Rods that meet share the vertex of the mesh, so their displacement u is continuous there and
the joint transmits any force. What a joint releases is the rotation:

* **rigid**: the rods' rotations at the vertex are equal (the single-rod code: one field);
* **ball**: independent (no moment is transmitted);
* **hinge** about a unit axis a (reference configuration): the rods turn relative to each
  other about a only, which carries with both rods: P_A a = P_B a (P = Lambda Lambda0^T).

**Rotation channels.** The rotation parameters are C fields theta^0 .. theta^(C-1) on the
whole mesh; each rod uses one, its *channel* (``theta`` of the energy is sum_c chi_c theta^c
with chi_c the DG0 indicator of the cells of channel c: the spatial rotation parameters of the
incremental, total and Cayley strategies, :mod:`rodfem.rotations`). Rods joined rigidly share
a channel when they can; rods joined by a hinge or a ball at a vertex must not (they would be
welded by the shared dofs). The channels are a graph colouring (:func:`assign_channels`,
greedy, rigid partners first); a rigid joint whose rods got different channels (a loop of
rods with releases can force it) is a *tie*. Dofs of a channel at nodes no rod of that
channel touches are held at zero.

**Constraints as multipliers** (a point term at the vertex, :mod:`rodfem.structures.points`;
mu a P1 field, 3 components, held at zero away from joints):

* tie: Pi_t = mu . (theta^A - theta^B): with incremental parameters Lambda_A Lambda_B^T is then
  kept exactly (both rods turn by the same exp(skew theta) in every step);
* hinge: Pi_h = mu_1 g_1 + mu_2 g_2, g_i = (R(theta^A) E_i) . (R(theta^B) F), with
  E_i = P_A,n b_i (b_1, b_2 unit, normal to a and to each other) and F = P_B,n a carried by
  the converged rotations (refreshed after every converged step; the total rotation vector
  keeps the reference b_i, a), R the strategy's map. g = 0 says the axis carried by B is normal
  to the two directions normal to the axis carried by A, i.e. P_B a = P_A a (the other root,
  P_B a = -P_A a, is a half turn away: steps never reach it). mu_i is the moment about the
  direction b_i that the hinge transmits; its moment about a is zero, as a hinge's is.

Stationarity in mu gives the constraint, in u and theta the rods' equilibrium with the joint's
reaction moment; no penalty, so nothing locks or depends on a stiffness. In a planar scene the
hinge axis must be the plane's normal (its multipliers are then idle and held at zero, the
planar reduction already fixing the out-of-plane rotations), and a tie's in-plane multipliers
are held likewise.
"""

from __future__ import annotations

import basix.ufl
import dolfinx
import ufl

import numpy as np

from crosssections import lean
from rodfem.errors import SceneError

__all__ = ["Releases", "assign_channels", "joint_state"]


@lean.dataclass
class _Constraint:
    kind: str              # "tie" or "hinge"
    sigma: float           # canonical sigma of the vertex
    a: int                 # channel of the first rod
    b: int                 # channel of the second rod
    axis: np.ndarray | None = None
    label: str = ""
    E: object = None       # Constants (hinge)
    F: object = None


def assign_channels(n_parts: int, vertex_groups) -> tuple[np.ndarray, list]:
    """Channels of the parts and the ties, from each joint vertex's classes.

    ``vertex_groups``: per joint vertex, a list of classes (lists of part indices rigidly
    joined there); parts of different classes at a vertex get different channels. Returns
    (channel of each part, [(vertex index, part a, part b)] rigid pairs whose channels differ).
    """
    differ = [set() for _ in range(n_parts)]
    same = [set() for _ in range(n_parts)]
    for classes in vertex_groups:
        for i, ci in enumerate(classes):
            for p in ci:
                same[p] |= set(ci) - {p}
                for j, cj in enumerate(classes):
                    if j != i:
                        differ[p] |= set(cj)
    ch = -np.ones(n_parts, dtype=int)
    for p in range(n_parts):
        banned = {ch[q] for q in differ[p] if ch[q] >= 0}
        prefer = [ch[q] for q in sorted(same[p]) if ch[q] >= 0 and ch[q] not in banned]
        if prefer:
            ch[p] = prefer[0]
        else:
            c = 0
            while c in banned:
                c += 1
            ch[p] = c
    ties = []
    for v, classes in enumerate(vertex_groups):
        for ci in classes:
            first = ci[0]
            for q in ci[1:]:
                if ch[q] != ch[first]:
                    ties.append((v, first, q))
    return ch, ties


class Releases:
    """The rotation channels and joint constraints of a structure's model (module docstring).

    Built by :func:`rodfem.structures.geometry.build_structure_mesh` when a joint releases a
    rotation; :class:`rodfem.models.RodModel` adds its fields and calls :meth:`attach`.
    """

    def __init__(self, sm, part_channel, constraints):
        self.sm = sm
        self.part_channel = np.asarray(part_channel, dtype=int)
        self.C = int(self.part_channel.max()) + 1
        self.cell_channel = self.part_channel[sm.cell_part]
        self.constraints = list(constraints)

    # -- fields -----------------------------------------------------------------------------
    def elements(self, degree: int) -> list:
        P = basix.ufl.element("Lagrange", "interval", degree, shape=(3,))
        out = [P] * (self.C - 1)
        if self.constraints:
            out.append(basix.ufl.element("Lagrange", "interval", 1, shape=(3,)))
        return out

    def attach(self, model, first: int) -> None:
        """Give ``model`` the channels: theta (the energy's), the tests, the nodal maps."""
        self.model = model
        W, mesh = model.W, model.mesh
        self.i_theta = [1] + list(range(first, first + self.C - 1))
        self.i_mu = first + self.C - 1 if self.constraints else None
        V0 = dolfinx.fem.functionspace(mesh, ("DG", 0))
        cells = V0.dofmap.list[:, 0]
        self.chi = []
        for c in range(self.C):
            f = dolfinx.fem.Function(V0, name=f"channel{c}")
            f.x.array[cells] = (self.cell_channel[:cells.size] == c).astype(float)
            self.chi.append(f)
        th = [model.fields[i] for i in self.i_theta]
        dth = [model.tests[i] for i in self.i_theta]
        model.theta = sum(x * t for x, t in zip(self.chi, th))
        tests = list(model.tests)
        tests[1] = sum(x * t for x, t in zip(self.chi, dth))
        model.tests = tests
        self.theta_c, self.test_c = th, dth
        self.map_t = [np.asarray(W.sub(i).collapse()[1]) for i in self.i_theta]
        self.mu = model.fields[self.i_mu] if self.i_mu is not None else None
        self.dmu = model.tests[self.i_mu] if self.i_mu is not None else None
        # the channel of each node (that of its canonical rod), for output
        self.node_channel = self.part_channel[self.sm.part_of_sigma(model.node_s)]
        L0 = model.node_Lambda0
        self.node_Lambda_n = [L0.copy() for _ in range(self.C)]
        self._constants()

    def channel_of_part(self, part: int | None) -> int:
        return 0 if part is None else int(self.part_channel[part])

    def _node(self, sigma: float) -> np.ndarray:
        m = self.model
        return np.flatnonzero(np.abs(m.node_s - sigma) <= 1e-9 * max(m.rodmesh.length, 1.0))

    def _P(self, c: int, sigma: float) -> np.ndarray:
        """The converged rotation P of channel c at the node at sigma (the same on every rank
        holding it; reduced)."""
        from mpi4py import MPI
        m = self.model
        idx = self._node(sigma)
        have = 1 if idx.size else 0
        if have:
            i = idx[0]
            base = self.node_Lambda_n[c][i] if m.rotation.incremental else m.node_Lambda0[i]
            P = base @ m.node_Lambda0[i].T
        else:
            P = np.zeros((3, 3))
        comm = m.mesh.comm
        return comm.allreduce(P * have, op=MPI.SUM) / max(comm.allreduce(have, op=MPI.SUM), 1)

    def _constants(self):
        mesh = self.model.mesh
        for con in self.constraints:
            if con.kind == "hinge":
                con.E = dolfinx.fem.Constant(mesh, np.zeros((3, 3)))
                con.F = dolfinx.fem.Constant(mesh, np.zeros((3, 3)))
        self.refresh()

    def refresh(self):
        """After a converged step: the hinges' carried directions E_i = P_A,n b_i, F = P_B,n a."""
        for con in self.constraints:
            if con.kind != "hinge":
                continue
            a = con.axis / np.linalg.norm(con.axis)
            ref = np.eye(3)[int(np.argmin(np.abs(a)))]
            b1 = ref - (ref @ a) * a
            b1 /= np.linalg.norm(b1)
            b2 = np.cross(a, b1)
            PA, PB = self._P(con.a, con.sigma), self._P(con.b, con.sigma)
            con.E.value[:] = np.column_stack([PA @ b1, PA @ b2, np.zeros(3)])
            con.F.value[:] = np.column_stack([PB @ a, np.zeros(3), np.zeros(3)])

    def constraint_energy(self):
        """Sum of the joints' multiplier terms (point terms at their vertices)."""
        if not self.constraints:
            return 0
        from rodfem.structures.points import PointTerms
        m = self.model
        pts = PointTerms(self.sm)
        rot = m.rotation
        for con in self.constraints:
            ta, tb = self.theta_c[con.a], self.theta_c[con.b]
            if con.kind == "tie":
                pts.add(con.sigma, ufl.dot(self.mu, ta - tb))
            else:
                RA = rot.rotation(ta, where=con.E)
                RB = rot.rotation(tb, where=con.F)
                fb = ufl.as_vector([RB[i, 0] for i in range(3)])
                g = [ufl.dot(ufl.as_vector([RA[i, k] for i in range(3)]), fb) for k in (0, 1)]
                pts.add(con.sigma, self.mu[0] * g[0] + self.mu[1] * g[1])
        return pts.form()

    # -- Dirichlet conditions ---------------------------------------------------------------
    def held(self, planar_axis: int | None = None) -> list:
        """Dirichlet conditions: unused channel dofs, idle multiplier components."""
        m = self.model
        W, mesh = m.W, m.mesh
        tdim = 1
        ncell = mesh.topology.index_map(tdim).size_local + mesh.topology.index_map(tdim).num_ghosts
        zero = dolfinx.default_scalar_type(0)
        bcs = []
        every = np.arange(ncell, dtype=np.int32)
        for c, i in enumerate(self.i_theta):
            cells_c = np.flatnonzero(self.cell_channel[:ncell] == c).astype(np.int32)
            for k in range(3):
                subk = W.sub(i).sub(k)
                dk = dolfinx.fem.locate_dofs_topological(subk, tdim, every)
                used = dolfinx.fem.locate_dofs_topological(subk, tdim, cells_c)
                keep = np.setdiff1d(dk, used).astype(np.int32)
                bcs.append(dolfinx.fem.dirichletbc(zero, keep, subk))
        if self.i_mu is not None:
            sub = W.sub(self.i_mu)
            verts_used = {k: [] for k in range(3)}
            for con in self.constraints:
                v = m.rodmesh.vertex_at(con.sigma)
                comps = [0, 1] if con.kind == "hinge" else [0, 1, 2]
                if planar_axis is not None:
                    if con.kind == "hinge":
                        comps = []
                    else:
                        comps = [planar_axis]
                for k in comps:
                    verts_used[k].extend(v.tolist())
            nv = mesh.topology.index_map(0).size_local + mesh.topology.index_map(0).num_ghosts
            for k in range(3):
                keep_v = np.setdiff1d(np.arange(nv), np.asarray(verts_used[k], dtype=int))
                dk = dolfinx.fem.locate_dofs_topological(sub.sub(k), 0,
                                                         keep_v.astype(np.int32))
                bcs.append(dolfinx.fem.dirichletbc(zero, dk, sub.sub(k)))
        return bcs

    # -- state update and nodal data --------------------------------------------------------
    def commit(self):
        m = self.model
        for c in range(self.C):
            th = m.w.x.array[self.map_t[c]].reshape(-1, 3)
            self.node_Lambda_n[c] = m.rotation.nodal_rotation(th, self.node_Lambda_n[c])
            m.w.x.array[self.map_t[c]] = 0.0
        m.w.x.scatter_forward()
        m.node_Lambda_n = self._mix(self.node_Lambda_n)
        self.refresh()

    def reset(self):
        m = self.model
        self.node_Lambda_n = [m.node_Lambda0.copy() for _ in range(self.C)]
        self.refresh()

    def _mix(self, per_channel) -> np.ndarray:
        """Per node, the value of its canonical channel."""
        out = per_channel[0].copy()
        for c in range(1, self.C):
            sel = self.node_channel == c
            out[sel] = per_channel[c][sel]
        return out

    def nodal_triads(self, channel: int | None = None) -> np.ndarray:
        m = self.model
        inc = m.rotation.incremental
        per = []
        for c in range(self.C):
            th = m.w.x.array[self.map_t[c]].reshape(-1, 3)
            base = self.node_Lambda_n[c] if inc else m.node_Lambda0
            per.append(m.rotation.nodal_rotation(th, base))
        if channel is not None:
            return per[channel]
        return self._mix(per)

    def rotations_by_channel(self) -> np.ndarray:
        """P = Lambda Lambda0^T of every channel at every local node: (n, C, 3, 3)."""
        m = self.model
        L0 = m.node_Lambda0
        return np.stack([np.einsum("nij,nkj->nik", self.nodal_triads(c), L0)
                         for c in range(self.C)], axis=1)


def joint_state(built, j) -> dict:
    """OUT extras of a released joint: the current hinge axis, the relative rotation angle of
    its first two rods."""
    m = built.model
    rel = m.releases
    st = built.structure
    ra, rb = (st.rod(n) for n, _ in j.ends[:2])
    ca = rel.channel_of_part(_part_at(st, ra, j.ends[0][1]))
    cb = rel.channel_of_part(_part_at(st, rb, j.ends[1][1]))
    from mpi4py import MPI
    idx = rel._node(j.sigma)
    have = 1 if idx.size else 0
    PA = PB = np.zeros((3, 3))
    if have:
        i = idx[0]
        L0 = m.node_Lambda0[i]
        PA = rel.nodal_triads(ca)[i] @ L0.T
        PB = rel.nodal_triads(cb)[i] @ L0.T
    comm = m.mesh.comm
    cnt = max(comm.allreduce(have, op=MPI.SUM), 1)
    PA = comm.allreduce(PA * have, op=MPI.SUM) / cnt
    PB = comm.allreduce(PB * have, op=MPI.SUM) / cnt
    Rrel = PA.T @ PB
    ax = 0.5 * np.array([Rrel[2, 1] - Rrel[1, 2], Rrel[0, 2] - Rrel[2, 0], Rrel[1, 0] - Rrel[0, 1]])
    ang = float(np.degrees(np.arctan2(np.linalg.norm(ax), 0.5 * (np.trace(Rrel) - 1))))
    out = {"relative_rotation_deg": ang}
    if j.axis is not None:
        a = np.asarray(j.axis, float)
        out["axis"] = tuple((PB @ (a / np.linalg.norm(a))).tolist())
    return out


def _part_at(st, r, s: float) -> int:
    return st._segment(r, s)[0]


def check_planar_hinges(releases, axis: int) -> bool:
    """A planar reduction normal to global ``axis`` keeps every hinge only if its axis is that
    normal."""
    for con in releases.constraints:
        if con.kind == "hinge":
            a = np.asarray(con.axis, float) / np.linalg.norm(con.axis)
            if abs(abs(a[axis]) - 1) > 1e-12:
                return False
    return True


def constraints_of(sm, joint_vertices, part_channel, ties) -> list:
    """The tie and hinge constraints of a structure (module docstring)."""
    out = []
    for v, pa, pb in ties:
        sig, _ = joint_vertices[v]
        out.append(_Constraint("tie", sig, int(part_channel[pa]), int(part_channel[pb]),
                               label="tie"))
    for sig, js in sm.joints:
        if js.kind != "hinge":
            continue
        first = js.ends[0][0]
        for k, _ in js.ends[1:]:
            if part_channel[k] == part_channel[first]:
                raise SceneError(f"joint {js.label}: a hinge between rods that are also joined "
                                 "rigidly at the same point")
            out.append(_Constraint("hinge", sig, int(part_channel[first]),
                                   int(part_channel[k]), np.asarray(js.axis, float),
                                   js.label))
    return out
