"""Supports and loads, and the :class:`RodProblem` that turns a model and them into forms.

All loads are scaled by the load factor ``lam`` (a dolfinx Constant); prescribed displacements and
rotations are reached at ``lam = 1``. Virtual work (source 001 (6.13)-(6.14), source 002 (24)):

* dead point/distributed force f: potential -lam f . u (conservative);
* follower force (turns with the section): lam (P f0) . delta u, P = Lambda Lambda0^T;
* dead moment M: lam M . delta omega with delta Lambda Lambda^T = skew(delta omega), which is not
  the variation of any potential under finite 3D rotations, so the tangent is non-symmetric;
* follower moment: lam (P M0) . delta omega;
* gravity: potential -lam mu g . (u + (Lambda - Lambda0) c) with the mass per unit length mu and
  the mass centre c = (c1, c2, 0) in section components (source 003 (53)): the weight acts at the
  mass centre, so an offset from the centreline adds the moment (Lambda c) x mu g per length.
* an ``offset`` c = (x1, x2, 0) of a point or distributed force f (section axes): the force acts
  at r + Lambda c, the point of the section that the offset names, so its virtual work is
  f . delta(r + Lambda c) = f . delta u + ((Lambda c) x f) . delta omega (delta Lambda =
  skew(delta omega) Lambda): the moment (Lambda c) x f turns with the section. A dead
  distributed force keeps a potential, -f . (u + (Lambda - Lambda0) c), as gravity does.
* a distributed load over a part [from, to] of the rod and varying linearly (a table
  [[s0, f0], [s1, f1], ...], piecewise linear in the reference arc length s, zero outside
  [s0, s_n]): f(s) chi(s) per unit reference length (:func:`rodfem.profiles.window`,
  :func:`rodfem.profiles.profile`); the mesh puts vertices at from, to and the table's rows
  (:attr:`DistributedLoad.breaks`), so every element is wholly in or out of the part;
* loads that bring their own forms -- the follower ``pressure``
  (:class:`rodfem.profiles.Pressure`), the fluid's drag and buoyancy
  (:class:`rodfem.fluid.FluidLoad`) -- sit among the distributed loads and give
  ``terms(problem, spin, lam) -> (potential, virtual work)``;
* a towed body is a dead point force that grows with the square of the flow's speed
  (``PointLoad.flow``; the factor ``flow_speed`` of :mod:`rodfem.fluid`, 1 unless a flow is
  being ramped, :mod:`rodfem.cables`).

Point loads act at mesh vertices, integrated with ``ds``/``dS`` over vertex meshtags (STACK_NOTES);
their triad is a nodal Constant refreshed after each converged step.

Time histories (dynamics, :mod:`rodfem.dynamics`): every load and support may carry ``history``
[[t0, f0], [t1, f1], ...], a piecewise-linear factor f(t) of time (constant beyond the ends;
:func:`history_factor`). Each load's terms carry their own factor Constant, and each support its
own factor, so that in dynamics (``lam = 1``, :meth:`RodProblem.set_time`) load k is
f_k(t) times its value and a prescribed displacement or rotation vector f_k(t) times its own. In
statics the factors stay 1 and the histories are not read: every load is lam times its value,
as before.
"""

from __future__ import annotations

import dolfinx
import ufl

import numpy as np

from crosssections import lean
from rodfem.errors import SceneError
from rodfem.numerics.rotations import euler_matrix, exp_so3
from rodfem.profiles import Pressure, Table, profile, window

__all__ = ["Support", "PointLoad", "DistributedLoad", "Pressure", "Gravity", "RodProblem",
           "history_factor", "check_history", "window", "profile"]

_DOF_NAMES = ("ux", "uy", "uz", "rx", "ry", "rz")

History = tuple[tuple[float, float], ...]


def check_history(history, where: str = "history") -> History:
    """A history [[t0, f0], [t1, f1], ...] as a tuple of pairs: finite numbers, times strictly
    increasing; raises ValueError (naming ``where``) otherwise."""
    try:
        arr = np.asarray(history, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{where} must be a list of [t, factor] pairs, got {history!r}") from exc
    if arr.ndim != 2 or arr.shape[1] != 2 or arr.shape[0] < 1:
        raise ValueError(f"{where} must be a list of [t, factor] pairs, e.g. [[0, 0], [1, 1]], "
                         f"got {history!r}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{where} must hold finite numbers, got {history!r}")
    if np.any(np.diff(arr[:, 0]) <= 0):
        raise ValueError(f"{where}: the times must increase strictly, got {arr[:, 0].tolist()}")
    return tuple((float(t), float(f)) for t, f in arr)


def history_factor(history: History | None, t: float) -> float:
    """The piecewise-linear factor of ``history`` at time t (constant beyond the first and last
    times; 1 without a history)."""
    if history is None:
        return 1.0
    h = np.asarray(history, float)
    return float(np.interp(t, h[:, 0], h[:, 1]))


@lean.dataclass
class Support:
    """Kinematic condition at arc length ``s``.

    ``fixed``: subset of ux, uy, uz, rx, ry, rz held at their prescribed value (zero unless
    ``displacement`` / ``rotation`` give values, reached proportionally at load factor 1; a
    rotation is a spatial rotation vector about a fixed axis).

    ``warping``: the scene's ``fixed | free | auto``; ``warping_fixed``: what it resolved to
    (alpha = 0 at the support, :mod:`rodfem.warping`).
    """

    s: float
    fixed: tuple[str, ...]
    displacement: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rotation: tuple[float, float, float] = (0.0, 0.0, 0.0)
    label: str = ""
    warping: str = "auto"
    warping_fixed: bool = False
    #: dynamics: the factor of time of the prescribed values (None: 1)
    history: History | None = None
    #: several rods: the part (segment) of the rod the support names (its rotation at a
    #: hinge or ball joint)
    part: int | None = None


def _in_plane(force, moment, offset, axis: int) -> bool:
    """A force in the plane normal to global ``axis``, a moment along its normal, and an offset
    without the x1 (= d1, the plane's normal in a planar scene) component."""
    others = [i for i in range(3) if i != axis]
    return (abs(force[axis]) == 0 and all(abs(moment[i]) == 0 for i in others)
            and abs(offset[0]) == 0)


@lean.dataclass
class PointLoad:
    s: float
    force: tuple[float, float, float] = (0.0, 0.0, 0.0)
    moment: tuple[float, float, float] = (0.0, 0.0, 0.0)
    follower: bool = False
    label: str = ""
    #: dynamics: the factor of time (None: 1)
    history: History | None = None
    #: (x1, x2) in section axes: the force acts at r + x1 d1 + x2 d2 (module docstring)
    offset: tuple[float, float] = (0.0, 0.0)
    #: the force follows the square of the flow's speed (a towed body, :mod:`rodfem.fluid`)
    flow: bool = False
    #: several rods: the part (segment) of the rod the load names
    part: int | None = None

    def in_plane(self, axis: int) -> bool:
        return _in_plane(self.force, self.moment, self.offset, axis)


@lean.dataclass
class DistributedLoad:
    """A force and a moment per unit reference length.

    ``force``/``moment``: uniform values, or ``force_table``/``moment_table`` (piecewise linear
    in s, zero outside the table's range); either acts on [s_from, s_to] only.
    """

    force: tuple[float, float, float] = (0.0, 0.0, 0.0)
    moment: tuple[float, float, float] = (0.0, 0.0, 0.0)
    follower: bool = False
    #: dynamics: the factor of time (None: 1)
    history: History | None = None
    force_table: Table | None = None
    moment_table: Table | None = None
    s_from: float | None = None
    s_to: float | None = None
    #: (x1, x2) in section axes: the force acts at r + x1 d1 + x2 d2
    offset: tuple[float, float] = (0.0, 0.0)

    def __post_init__(self):
        for name in ("force_table", "moment_table"):
            tab = getattr(self, name)
            if tab is not None:
                s = [float(p[0]) for p in tab]
                if len(s) < 2 or any(b <= a for a, b in zip(s, s[1:])):
                    raise ValueError(f"{name}: needs two or more [s, [fx, fy, fz]] rows with s "
                                     f"increasing strictly, got s = {s}")
        if self.s_from is not None and self.s_to is not None and self.s_to <= self.s_from:
            raise ValueError(f"the part [from, to] = [{self.s_from:g}, {self.s_to:g}] is empty")

    @property
    def breaks(self) -> tuple[float, ...]:
        """Arc lengths where the load starts, stops or changes slope (mesh vertices go there)."""
        out = [x for x in (self.s_from, self.s_to) if x is not None]
        for tab in (self.force_table, self.moment_table):
            out += [float(p[0]) for p in tab or ()]
        return tuple(out)

    def values(self, kind: str) -> list[tuple[float, float, float]]:
        """Every force (``force``) or moment (``moment``) value the load takes."""
        tab = getattr(self, f"{kind}_table")
        return [p[1] for p in tab] if tab is not None else [getattr(self, kind)]

    def in_plane(self, axis: int) -> bool:
        return all(_in_plane(f, m, self.offset, axis) for f in self.values("force")
                   for m in self.values("moment"))

    def has_moment(self) -> bool:
        return any(any(x != 0 for x in m) for m in self.values("moment"))
    #: several rods: the indices of the rods it acts on (None: every rod)
    rods: list | None = None
    #: several rods: the DG0 indicator of those rods' cells (UFL; None: everywhere)
    indicator: object = None


@lean.dataclass
class Gravity:
    """Gravity g (acceleration, spatial) on the mass per length, acting at the mass centre."""
    g: tuple[float, float, float]
    mass_per_length: float
    mass_centre: tuple[float, float] = (0.0, 0.0)
    #: dynamics: the factor of time (None: 1)
    history: History | None = None
    #: a mass varying along the rod (:class:`rodfem.stations.StationTable`), which then gives
    #: the mass per length and the mass centre at every point
    mass: object = None
    #: rods of different sections: the mass per length and the mass centre (c1, c2, 0) as
    #: cellwise fields (UFL), else None
    mass_field: object = None
    centre_field: object = None

    @staticmethod
    def mass_centre_of(M) -> tuple[float, float]:
        """(c1, c2) from a 6x6 mass matrix in the order (v1, v2, v3, w1, w2, w3): kinetic energy
        1/2 int rho |v + w x x|^2 dA gives M[2, 3] = mu c2 and M[2, 4] = -mu c1."""
        if M is None:
            return (0.0, 0.0)
        M = np.asarray(M, float)
        mu = M[0, 0]
        return (float(-M[2, 4] / mu), float(M[2, 3] / mu))


class _NodeFrame:
    """The triad at one vertex as a Constant, for point loads (quadrature data is not
    available on vertex integrals).

    ``reference=True``: Lambda0 there (never changes). Otherwise the base triad of the rotation
    strategy: the converged nodal Lambda_n for incremental rotations, Lambda0 for the others;
    refreshed after each converged step. Ranks holding the node agree (ghosts included).
    """

    def __init__(self, model, s, reference=False, part=None):
        self.model = model
        self.reference = reference
        self.part = part
        self.idx = np.flatnonzero(np.abs(model.node_s - s) <= 1e-9 * max(model.rodmesh.length, 1))
        self.const = dolfinx.fem.Constant(model.mesh, np.eye(3))
        self.const.value[:] = self.base()

    def base(self):
        from mpi4py import MPI
        m = self.model
        incremental = m.rotation.incremental and not self.reference
        src = m.node_Lambda_n if incremental else m.node_Lambda0
        if incremental and m.releases is not None:  # the rotation channel of the named rod
            src = m.releases.node_Lambda_n[m.releases.channel_of_part(self.part)]
        have = 1 if self.idx.size else 0
        val = src[self.idx[0]] if have else np.zeros((3, 3))
        comm = m.mesh.comm
        return comm.allreduce(val * have, op=MPI.SUM) / max(comm.allreduce(have, op=MPI.SUM), 1)

    def refresh(self):
        if not self.reference:
            self.const.value[:] = self.base()


class RodProblem:
    """A model with supports and loads: residual and tangent forms, Dirichlet conditions.

    Implements the problem protocol of the continuation drivers
    (:class:`rodfem.numerics.continuation.ArcLengthProblem`): ``state`` (the model's w), ``lam``,
    ``lam_n``, :meth:`set_load`, :meth:`commit`, :meth:`snapshot` / :meth:`restore` (nothing
    beyond w: the stored rotations change only in :meth:`commit`), :meth:`arc_length_weights`
    and :meth:`check_arc_length`.
    """

    def __init__(self, model, supports=(), point_loads=(), distributed=(), gravity=None, *,
                 planar_axis: int | None = None, frame=None, frame_mass=None):
        """``frame``: a :class:`rodfem.frame.RotatingFrame` in which the scene is written, with
        ``frame_mass`` the section's 6x6 mass (a matrix or a :class:`rodfem.stations.
        StationTable`): the centrifugal potential -lam int T_0 ds joins the loads (conservative,
        scaled by the load factor like them)."""
        self.model = model
        self.planar_axis = planar_axis
        self.frame = frame
        self.frame_mass = frame_mass
        if frame is not None and frame_mass is None:
            raise SceneError("a rotating frame needs the section's mass: mass_per_length (and "
                             "rotary_inertia) or a mass matrix")
        self.supports = list(supports)
        self.point_loads = list(point_loads)
        self.distributed = list(distributed)
        self.gravity = gravity
        mesh = model.mesh
        self.lam = dolfinx.fem.Constant(mesh, 0.0)
        self.lam_n = 0.0
        #: the fraction of the flow's velocity (fluid loads, towed bodies; :mod:`rodfem.fluid`)
        self.flow_speed = dolfinx.fem.Constant(mesh, 1.0)
        # one factor of time per load (point loads, distributed loads, gravity) and per support;
        # 1 in statics (module docstring)
        self.loads = [*self.point_loads, *self.distributed] + (
            [gravity] if gravity is not None else [])
        self.load_factors = [dolfinx.fem.Constant(mesh, 1.0) for _ in self.loads]
        self._sup_factor = [1.0] * len(self.supports)
        self._sup_factor_n = [1.0] * len(self.supports)
        self._frames: dict[float, _NodeFrame] = {}
        self._ufl_cache: dict = {}
        self._build_bcs()
        self._build_forms()
        model.prepare_commit()

    # -- vertices -----------------------------------------------------------------------------
    def _vertices(self, s):
        return self.model.rodmesh.vertex_at(s)

    def _frame(self, s, part=None) -> _NodeFrame:
        key = (round(float(s), 12), part)
        if key not in self._frames:
            self._frames[key] = _NodeFrame(self.model, s, part=part)
        return self._frames[key]

    # -- boundary conditions ------------------------------------------------------------------
    def _build_bcs(self):
        m = self.model
        self.bcs = []
        self._bc_values = []  # (Constant, support, component index 0..5)
        for sup in self.supports:
            verts = self._vertices(sup.s)
            rot = [n for n in sup.fixed if n.startswith("r")]
            if rot and len(rot) < 3 and not m.rotation.spatial_components:
                raise SceneError(f"support at s = {sup.s:g} fixes {rot}: single rotation "
                                 f"components need spatial rotation parameters (rod.rotation: "
                                 f"incremental or total), not {m.rotation.name}")
            for name in sup.fixed:
                k = _DOF_NAMES.index(name)
                sub = m.W.sub(0 if k < 3 else m.theta_index(sup.part)).sub(k % 3)
                dofs = dolfinx.fem.locate_dofs_topological(sub, 0, verts)
                c = dolfinx.fem.Constant(m.mesh, 0.0)
                self.bcs.append(dolfinx.fem.dirichletbc(c, dofs, sub))
                self._bc_values.append((c, sup, k))
            if sup.warping_fixed and m.warping is not None:
                sub = m.W.sub(m.i_alpha)
                dofs = dolfinx.fem.locate_dofs_topological(sub, 0, verts)
                self.bcs.append(dolfinx.fem.dirichletbc(dolfinx.default_scalar_type(0), dofs,
                                                        sub))
        # components held at zero at every node (the planar reduction of a plane scene)
        ncell = m.mesh.topology.index_map(1).size_local + m.mesh.topology.index_map(1).num_ghosts
        cells = np.arange(ncell, dtype=np.int32)
        subs = []
        if self.planar_axis is not None:
            ax = self.planar_axis
            subs.append(m.W.sub(0).sub(ax))
            if m.rotation.spatial_components:
                idx = m.releases.i_theta if m.releases is not None else [1]
                subs += [m.W.sub(j).sub(i) for j in idx for i in range(3) if i != ax]
            else:  # Euler angles about d1, d2, d3: the plane's normal is d1 (planar_plane)
                subs += [m.W.sub(1).sub(1), m.W.sub(1).sub(2)]
            # the model's own fields that lose their equations in the plane (e.g. the
            # out-of-plane multiplier of the Kirchhoff model)
            subs += m.planar_extra_subspaces(ax)
        for sub in subs:
            dofs = dolfinx.fem.locate_dofs_topological(sub, 1, cells)
            self.bcs.append(dolfinx.fem.dirichletbc(dolfinx.default_scalar_type(0), dofs, sub))
        if m.releases is not None:  # unused rotation channels, idle multipliers
            self.bcs += m.releases.held(self.planar_axis)

    def _rotation_bc(self, sup, lam, lam_n):
        """Nodal theta that realises the prescribed rotation lam psi (lam: the load factor
        times the support's factor of time; lam_n: the same at the last converged step)."""
        psi = np.asarray(sup.rotation, float)
        m = self.model
        name = m.rotation.name
        if m.rotation.incremental:  # the step's rotation about the fixed axis psi
            return m.rotation.increment((lam - lam_n) * psi)
        if name == "total":
            return lam * psi
        # Euler angles of L = Lambda0^T exp(lam psi) Lambda0 (source 002 (27))
        L0 = self._frame(sup.s, sup.part).base()
        L = L0.T @ exp_so3(lam * psi) @ L0
        th3 = np.arcsin(np.clip(L[1, 0], -1, 1))
        th2 = np.arctan2(-L[2, 0], L[0, 0])
        th1 = np.arctan2(-L[1, 2], L[1, 1])
        assert np.allclose(euler_matrix(np.array([th1, th2, th3]))[0], L, atol=1e-8)
        return np.array([th1, th2, th3])

    def set_load(self, lam: float):
        """Set the load factor and the values of prescribed displacements/rotations."""
        self.lam.value = lam
        index = {id(sup): i for i, sup in enumerate(self.supports)}
        for c, sup, k in self._bc_values:
            f, f_n = self._sup_factor[index[id(sup)]], self._sup_factor_n[index[id(sup)]]
            if k < 3:
                c.value = lam * f * sup.displacement[k]
            else:
                c.value = self._rotation_bc(sup, lam * f, self.lam_n * f_n)[k - 3]

    def set_load_scale(self, factor: float):
        """Statics: every load (not the frame's centrifugal potential) and every prescribed
        support value times ``factor`` at load factor 1 (the prestress of a modal analysis in a
        rotating frame: the steady state at full speed with the loads at their factor)."""
        for c in self.load_factors:
            c.value = factor
        self._sup_factor = [float(factor)] * len(self.supports)
        self.set_load(float(self.lam.value))

    def set_time(self, t: float):
        """Dynamics: load factor 1, every load and support at its factor of time t."""
        for c, ld in zip(self.load_factors, self.loads):
            c.value = history_factor(ld.history, t)
        self._sup_factor = [history_factor(sup.history, t) for sup in self.supports]
        self.set_load(1.0)

    def commit(self, lam: float):
        """After a converged step at load factor lam."""
        self.model.commit()
        self.lam_n = lam
        self._sup_factor_n = list(self._sup_factor)
        for fr in self._frames.values():
            fr.refresh()

    # -- the continuation protocol --------------------------------------------------------------
    @property
    def state(self):
        """The unknown Function (u, theta and the model's other fields)."""
        return self.model.w

    def snapshot(self):
        """Nothing to save beyond the state (the stored rotations change only in commit)."""
        return None

    def restore(self, snapshot) -> None:
        """Nothing to restore beyond the state."""

    def arc_length_weights(self) -> np.ndarray:
        """Weights of the local dofs in the arc-length norm: displacements 1, rotation
        parameters L^2 (so that both count as lengths), the model's other fields 0."""
        m = self.model
        weight = np.zeros(m.w.x.array.size)
        weight[m.map_u] = 1.0
        L = getattr(m.rodmesh, "scale_length", m.rodmesh.length)
        for mt in (m.releases.map_t if m.releases is not None else [m.map_t]):
            weight[mt] = L**2
        return weight

    def check_arc_length(self) -> None:
        """Arc length scales every load by lam: a prescribed support value is not a load."""
        for _c, sup, k in self._bc_values:
            if (k < 3 and sup.displacement[k] != 0) or (k >= 3 and sup.rotation[k - 3] != 0):
                raise SceneError("arc-length continuation needs homogeneous supports (loads "
                                 "only): remove prescribed displacements/rotations or use load "
                                 "stepping")

    # -- forms ---------------------------------------------------------------------------------
    def _build_forms(self):
        m = self.model
        Pi_ext, nonconservative = self.load_terms(m.rotation.spin)
        Pi = m.internal_energy() + Pi_ext
        self.energy = Pi
        F = ufl.derivative(Pi, m.w, m.v)
        if nonconservative != 0:
            F = F - nonconservative
        self.residual = F
        self.jacobian = ufl.derivative(F, m.w, m.dw)
        self._external_work = nonconservative

    def external_virtual_work(self, spin=None):
        """The loads' virtual work as one linear form in the test function (UFL): minus the
        variation of the potential of the conservative loads plus the virtual work of the others.
        ``spin(theta, delta_theta, where)`` gives the virtual rotation (default: the strategy's
        spin, as in :attr:`residual`; the energy-momentum scheme passes its own)."""
        m = self.model
        Pi_ext, nonconservative = self.load_terms(m.rotation.spin if spin is None else spin)
        out = nonconservative
        if Pi_ext != 0:
            out = out - ufl.derivative(Pi_ext, m.w, m.v)
        return out

    def load_terms(self, spin):
        """(potential of the conservative loads, virtual work of the others), each load scaled
        by ``lam`` and its factor of time (module docstring); ``spin(theta, dtheta, where)``."""
        m = self.model
        st = m.state
        lam = self.lam
        u, th = m.u, m.theta
        du, dth = m.tests[0], m.tests[1]
        fac = dict(zip(map(id, self.loads), self.load_factors))
        Pi = 0
        nonconservative = 0
        if self.frame is not None:  # the centrifugal potential (rodfem.frame)
            from rodfem.stations import mass_ufl
            Mf = mass_ufl(st, self.frame_mass, self._ufl_cache)
            Pi = Pi - lam * self.frame.centrifugal_energy(m, Mf) * st.dx
        if self.gravity is not None:
            lg = lam * fac[id(self.gravity)]
            gr = self.gravity
            if gr.mass is not None:  # the mass varies along s (rodfem.stations)
                from rodfem.stations import mass_ufl
                Mg = mass_ufl(st, gr.mass, self._ufl_cache)
                g = dolfinx.fem.Constant(m.mesh, np.asarray(gr.g, float))
                mc = ufl.as_vector([-Mg[2, 4], Mg[2, 3], 0.0])  # mu (c1, c2, 0): Gravity
                Pi = Pi - lg * ufl.dot(g, Mg[0, 0] * u + (m.triad() - st.Lambda0) * mc) * st.dx
                c1 = c2 = 0.0
            else:
                if gr.mass_field is not None:  # rods of different sections
                    g = dolfinx.fem.Constant(m.mesh, np.asarray(gr.g, float)) * gr.mass_field
                else:
                    g = dolfinx.fem.Constant(m.mesh, np.asarray(gr.g, float)
                                             * gr.mass_per_length)
                Pi = Pi - lg * ufl.dot(g, u) * st.dx
                c1, c2 = gr.mass_centre
            if c1 or c2:  # the weight's lever arm turns with the section
                c = (gr.centre_field if gr.centre_field is not None
                     else ufl.as_vector([float(c1), float(c2), 0.0]))
                Pi = Pi - lg * ufl.dot(g, m.triad() * c) * st.dx
        for d in self.distributed:
            ld = lam * fac[id(d)]
            if not isinstance(d, DistributedLoad):  # a load with forms of its own
                pi_d, w_d = d.terms(self, spin, ld)
                Pi, nonconservative = Pi + pi_d, nonconservative + w_d
                continue
            if d.indicator is not None:  # on some rods of a structure only
                ld = ld * d.indicator
            chi = window(m, d.s_from, d.s_to)
            f = (profile(m, d.force_table) if d.force_table is not None
                 else dolfinx.fem.Constant(m.mesh, np.asarray(d.force, float)))
            mm = (profile(m, d.moment_table) if d.moment_table is not None
                  else dolfinx.fem.Constant(m.mesh, np.asarray(d.moment, float)))
            c = None
            if any(d.offset):
                c = dolfinx.fem.Constant(m.mesh, np.array([*d.offset, 0.0], dtype=float))
            if d.follower:
                P = m.triad() * st.Lambda0.T
                work = ufl.dot(P * f, du) + ufl.dot(P * mm, spin(th, dth))
                if c is not None:  # the moment of the force about the centreline
                    work += ufl.dot(ufl.cross(m.triad() * c, P * f), spin(th, dth))
                nonconservative += ld * chi * work * st.dx
            else:
                pot = ufl.dot(f, u) if c is None else ufl.dot(f, u + m.triad() * c)
                Pi = Pi - ld * chi * pot * st.dx
                if d.has_moment():
                    nonconservative += ld * chi * ufl.dot(mm, spin(th, dth)) * st.dx
        # several rods (rodfem.structures): point terms as one-point cell integrals, valid at
        # vertices shared by any number of cells
        if self.point_loads and hasattr(m.rodmesh, "point_cell"):
            from rodfem.structures.points import PointTerms
            pts = PointTerms(m.rodmesh)
            for p in self.point_loads:
                lp = lam * fac[id(p)]
                if p.flow:  # a towed body: the force goes with the dynamic pressure
                    lp = lp * self.flow_speed**2
                pts.add(p.s, lp * self._point_load_term(p, spin))
            nonconservative += pts.form()
        # point loads: one vertex tag per distinct position
        elif self.point_loads:
            svals = sorted({round(float(p.s), 12) for p in self.point_loads})
            verts, tags = [], []
            for i, s in enumerate(svals):
                v = self._vertices(s)
                verts.append(v)
                tags.append(np.full(v.size, i + 1, dtype=np.int32))
            verts = np.concatenate(verts) if verts else np.empty(0, np.int32)
            tags = np.concatenate(tags) if tags else np.empty(0, np.int32)
            order = np.argsort(verts)
            mt = dolfinx.mesh.meshtags(m.mesh, 0, verts[order].astype(np.int32), tags[order])
            ds = ufl.Measure("ds", domain=m.mesh, subdomain_data=mt)
            dS = ufl.Measure("dS", domain=m.mesh, subdomain_data=mt)
            L = m.rodmesh.length
            for p in self.point_loads:
                tag = svals.index(round(float(p.s), 12)) + 1
                boundary = abs(p.s) < 1e-12 * L or abs(p.s - L) < 1e-9 * L
                expr = self._point_load_term(p, spin)
                lp = lam * fac[id(p)]
                if p.flow:  # a towed body: the force goes with the dynamic pressure
                    lp = lp * self.flow_speed**2
                if boundary:
                    nonconservative += lp * expr * ds(tag)
                else:
                    nonconservative += lp * expr("+") * dS(tag)
        return Pi, nonconservative

    def _point_load_term(self, p, spin):
        """Virtual work of point load ``p`` per unit load factor (UFL, at its vertex)."""
        m = self.model
        th, du, dth = m.theta_at(p.s, p.part), m.tests[0], m.test_theta_at(p.s, p.part)
        fr = self._frame(p.s, p.part)
        f = dolfinx.fem.Constant(m.mesh, np.asarray(p.force, float))
        mm = dolfinx.fem.Constant(m.mesh, np.asarray(p.moment, float))
        Lam = m.rotation.rotation(th, where=fr.const)
        P = Lam * self._Lambda0_const(p.s).T
        fvec = P * f if p.follower else f
        mvec = P * mm if p.follower else mm
        if any(p.offset):  # the force acts at r + Lambda c: its moment turns along
            c = dolfinx.fem.Constant(m.mesh, np.array([*p.offset, 0.0], dtype=float))
            mvec = mvec + ufl.cross(Lam * c, fvec)
        return ufl.dot(fvec, du) + ufl.dot(mvec, spin(th, dth, where=fr.const))

    def _Lambda0_const(self, s):
        key = ("L0", round(float(s), 12))
        if key not in self._frames:
            self._frames[key] = _NodeFrame(self.model, s, reference=True)
        return self._frames[key].const
