"""Post-processing: nodal data gathered over ranks, tip state, reactions at supports."""

from __future__ import annotations

from mpi4py import MPI
from petsc4py import PETSc

import dolfinx.fem.petsc as fpetsc

import numpy as np

from rodfem.numerics.rotations import axial, euler_matrix, tangent_operator

__all__ = ["gather_nodes", "tip_state", "reactions", "spin_matrix", "resultants", "strains"]


def gather_nodes(model) -> dict:
    """Owned nodes of all ranks, sorted by arc length: s, X (reference), x, Lambda, Lambda0
    (a structure with released joints also P_channels: each rotation channel's P)."""
    n = model.V_u.dofmap.index_map.size_local
    s = model.node_s[:n]
    X = model.node_X[:n]
    x = model.nodal_positions()[:n]
    Lam = model.nodal_triads()[:n]
    L0 = model.node_Lambda0[:n]
    comm = model.mesh.comm
    rel = getattr(model, "releases", None)
    Pc = rel.rotations_by_channel()[:n] if rel is not None else np.zeros((n, 0, 3, 3))
    parts = comm.allgather((s, X, x, Lam, L0, Pc))
    s, X, x, Lam, L0, Pc = (np.concatenate([p[i] for p in parts]) for i in range(6))
    o = np.argsort(s, kind="stable")
    out = {"s": s[o], "X": X[o], "x": x[o], "Lambda": Lam[o], "Lambda0": L0[o]}
    if rel is not None:  # a structure with hinges or balls: P of every rotation channel
        out["P_channels"] = Pc[o]
    return out


def tip_state(nodes: dict, at: int = -1) -> dict:
    """Position and rotation P = Lambda Lambda0^T (source 001 (6.1)) of a node (default: s = L).

    ``rotation`` is P (the identity in the reference state); ``directors`` is Lambda, whose
    columns are d1, d2, d3.
    """
    Lam, L0 = nodes["Lambda"][at], nodes["Lambda0"][at]
    return {"s": float(nodes["s"][at]), "position": nodes["x"][at].tolist(),
            "displacement": (nodes["x"][at] - nodes["X"][at]).tolist(),
            "rotation": (Lam @ L0.T).tolist(), "directors": Lam.tolist()}


def spin_matrix(model, theta: np.ndarray, Lambda_base: np.ndarray) -> np.ndarray:
    """G with delta omega = G delta theta at a node (for the moment conjugate to theta).

    Rotation vectors (incremental, total): R = exp(skew theta) R_base, so delta R R^T =
    skew(T(theta)^T delta theta) and G = T^T (:func:`rodfem.numerics.rotations.tangent_operator`).
    Euler angles: Lambda = Lambda_base L(theta), delta Lambda Lambda^T = Lambda_base skew(a)
    Lambda_base^T with a = axial(delta L L^T), i.e. G = Lambda_base [axial(dL/dtheta_k L^T)]_k,
    with dL/dtheta_k by central differences (h = 1e-7: error ~1e-14, round-off ~1e-9).
    """
    name = model.rotation.name
    if name == "cayley":  # delta omega = T_c^T delta theta = 4/(4 + |t|^2) (I + K/2) delta theta
        th = np.asarray(theta, float)
        K = np.array([[0, -th[2], th[1]], [th[2], 0, -th[0]], [-th[1], th[0], 0]])
        return 4.0 / (4.0 + th @ th) * (np.eye(3) + 0.5 * K)
    if name in ("incremental", "total"):
        return tangent_operator(np.asarray(theta, float)).T
    h = 1e-7
    theta = np.asarray(theta, float)
    L = euler_matrix(theta)[0]
    G = np.zeros((3, 3))
    for k in range(3):
        e = np.zeros(3)
        e[k] = h
        dL = (euler_matrix(theta + e)[0] - euler_matrix(theta - e)[0]) / (2 * h)
        G[:, k] = Lambda_base @ axial(dL @ L.T)
    return G


def reactions(built, F_form, spin=None) -> list:
    """Force and moment that each support exerts on the rod (spatial components).

    The residual F = internal - external work, assembled without boundary conditions at the
    converged state, is at the constrained nodes the support reaction (equilibrium:
    internal = external + reaction). ``spin(model, theta, base)``: the matrix G of the residual's
    virtual rotation delta omega = G delta theta (default :func:`spin_matrix`, the strategy's).
    """
    model = built.model
    b = fpetsc.assemble_vector(F_form)
    b.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
    arr = b.getArray(readonly=True)
    comm = model.mesh.comm
    n = model.V_u.dofmap.index_map.size_local
    nW = arr.size
    out = []
    for sup in built.supports:
        idx = np.flatnonzero(np.abs(model.node_s[:n] - sup.s) <= 1e-9 * max(model.rodmesh.length,
                                                                              1.0))
        f = np.zeros(3)
        mvec = np.zeros(3)
        if idx.size:
            i = idx[0]
            du = model.map_u[3 * i:3 * i + 3]
            dt = model.theta_dofs(i, sup.part)
            f = arr[du].copy()
            Ft = arr[dt].copy()
            th = model.w.x.array[dt]
            base = model.node_base(i, sup.part)
            G = (spin_matrix if spin is None else spin)(model, th, base)
            mvec = np.linalg.solve(G.T, Ft)
        f = comm.allreduce(f, op=MPI.SUM)
        mvec = comm.allreduce(mvec, op=MPI.SUM)
        rec = {"at": sup.label, "s": float(sup.s), "force": f.tolist(), "moment": mvec.tolist()}
        if model.warping is not None:
            # the bimoment the support exerts (residual at the held alpha dof): -B(0+) at the
            # start, B(L-) at the end, 0 where warping is free
            Bm = 0.0
            if sup.warping_fixed:
                import dolfinx
                dofs = dolfinx.fem.locate_dofs_topological(
                    model.W.sub(model.i_alpha), 0, model.rodmesh.vertex_at(sup.s))
                dofs = dofs[dofs < nW]
                Bm = float(arr[dofs[0]]) if dofs.size else 0.0
                Bm = comm.allreduce(Bm, op=MPI.SUM) / max(comm.allreduce(
                    1 if dofs.size else 0, op=MPI.SUM), 1)
            rec["bimoment"] = Bm
            rec["warping"] = "fixed" if sup.warping_fixed else "free"
        out.append(rec)
    b.destroy()
    return out


def _at_quadrature_points(model, key: str, make) -> list[np.ndarray]:
    """The vector UFL expressions ``make()`` (each of 3 components) at the quadrature points of
    the rod's state, the rows aligned with ``state.s_q``: one stacked dolfinx Expression and one
    quadrature space per set, compiled on first use and kept on the model under ``key`` (one
    JIT lookup and one interpolation instead of one per expression: each lookup costs about
    13 ms of a small run)."""
    import basix.ufl
    import dolfinx
    import ufl

    st = model.state
    if not hasattr(model, key):
        exprs = list(make())
        k = 3 * len(exprs)
        Q = dolfinx.fem.functionspace(model.mesh, basix.ufl.quadrature_element(
            "interval", (k,), degree=st.qdeg, scheme="default"))
        stacked = ufl.as_vector([e[i] for e in exprs for i in range(3)])
        setattr(model, key, (Q, dolfinx.fem.Expression(
            stacked, Q.element.interpolation_points())))
    Q, ex = getattr(model, key)
    f = dolfinx.fem.Function(Q)
    f.interpolate(ex)
    k = Q.dofmap.index_map_bs
    a = f.x.array.reshape(-1, k)
    return [a[:, i:i + 3] for i in range(0, k, 3)]


def _post_fields(model) -> list[np.ndarray]:
    """n, m, Lambda^T n, Lambda^T m, the current positions, eta and nu at the quadrature points:
    one expression for :func:`resultants` and :func:`strains` (a run calls both; one JIT
    lookup fewer, about 25 ms of a small run)."""
    import ufl

    def make():
        n, m = model.resultants()
        Lam = model.triad()
        eta, nu = model.strains()
        return (n, m, Lam.T * n, Lam.T * m, ufl.SpatialCoordinate(model.mesh) + model.u,
                eta, nu)

    return _at_quadrature_points(model, "_post_exprs", make)


def resultants(model) -> dict:
    """Contact force n and moment m (source 001 (6.26)) at the quadrature points, sorted by
    arc length: spatial components, section components (n_i = n . d_i), and the points'
    current positions."""
    import ufl

    st = model.state
    vals = _post_fields(model)[:5]
    nown = st.Qs.dofmap.index_map.size_local
    parts = model.mesh.comm.allgather((st.s_q[:nown], *[v[:nown] for v in vals]))
    s = np.concatenate([p[0] for p in parts])
    arrs = [np.concatenate([p[i] for p in parts]) for i in range(1, 6)]
    o = np.argsort(s, kind="stable")
    keys = ("force", "moment", "force_section", "moment_section", "position")
    out = {"s": s[o].tolist(), **{k: a[o].tolist() for k, a in zip(keys, arrs)}}
    if model.warping is not None:
        w = _at_quadrature_points(model, "_warp_exprs", lambda: [ufl.as_vector(
            [model.bimoment(), model.warping_torque(), model.alpha])])[0]
        parts = model.mesh.comm.allgather(w[:nown])
        w = np.concatenate(parts)[o]
        for k, i in (("bimoment", 0), ("warping_torque", 1), ("warping_amplitude", 2)):
            out[k] = w[:, i].tolist()
    return out


def strains(model) -> dict:
    """The strains (eta, nu) of :meth:`rodfem.models.RodModel.strains` at the quadrature points,
    sorted by arc length (section components: eta = (shear 1, shear 2, extension), nu - nu0 =
    (bending 1, bending 2, twist)), gathered on every rank: ``s``, ``strain``, ``curvature``."""
    st = model.state
    vals = _post_fields(model)[5:]
    nown = st.Qs.dofmap.index_map.size_local
    parts = model.mesh.comm.allgather((st.s_q[:nown], *[v[:nown] for v in vals]))
    s = np.concatenate([p[0] for p in parts])
    o = np.argsort(s, kind="stable")
    eta, nu = (np.concatenate([p[i] for p in parts])[o] for i in (1, 2))
    return {"s": s[o].tolist(), "strain": eta.tolist(), "curvature": nu.tolist()}
