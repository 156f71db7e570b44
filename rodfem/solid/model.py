"""The 3D solid model of a beam: displacement field, energy, end conditions, static solve.

Total potential energy (dead loads, load factor lambda)::

    Pi(u) = sum_r int_{Omega_r} W_r(u) dX
            - lambda [ int_{end} t . u dA + int_Omega (b + rho g) . u dX ]

with W_r the region's law (:mod:`rodfem.solid.laws`); residual and tangent are its first and
second Gateaux derivatives (``ufl.derivative``), so the tangent is symmetric.

End conditions, as the rod's (issue 5):

- a clamped face: u = 0 on all its nodes (``kind="full"``), or the weak clamp of rod theory
  (``kind="mean"``, linear law): zero mean displacement and best-fit rotation of the face, which
  warps and contracts freely. It is built from a self-equilibrated problem: the face carries the
  linear traction (below) that balances every other load, six point constraints (3-2-1) remove
  the rigid motions and carry no force, and the rigid motion that zeroes the face's mean
  displacement and rotation is subtracted from the solution;
- an end force F acting at the centreline point R0 of a face and an end moment M: the traction
  ``t = F / A + Q [ e3 (k . y) + (m3 / I_p) e3 x y ]`` over the face, with y the in-plane offset
  from the face centroid Xc in the face's axes Q = [D1 D2 D3], ``m = Q^T (M + (R0 - Xc) x F)``
  the moment about the centroid, I_p the polar and I the 2x2 second moment of the face about its
  centroid, and ``I k = (-m2, m1)``: its resultant is exactly (F at R0, M). With the centreline
  through the centroid and M = 0 it is uniform; a torque M = M3 D3 gives t = M x (X - Xc) / I_p;
- a distributed load q per unit length at the centreline: the body force ``b`` of the same form
  with A, I of the section (uniform for a centreline through the centroid); for a curved beam
  with an offset centreline its resultant per unit centreline length is q (1 - kappa c_n) (c_n:
  the offset towards the centre of curvature), a second-order difference;
- gravity ``g``: the body force rho g per region.

Loads are dead: fixed directions and reference-area densities (the solid has no unique section
rotation to make a traction follow; the best-fit rotation of the face is a nonlocal quantity).
For the linear law dead and follower loads coincide.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable, Mapping, Sequence

from mpi4py import MPI
from petsc4py import PETSc

import dolfinx
import dolfinx.fem.petsc as fem_petsc
import ufl

import numpy as np

from crosssections.lean import dataclass
from rodfem.numerics import continuation as _cont
from rodfem.solid.errors import SolidInputError
from rodfem.solid.geometry import END, START, SolidMesh
from rodfem.solid.laws import LAWS, Law, RegionMaterial
from rodfem.solid.materials import Isotropic, as_material
from rodfem.solid.solver import LinearSolver, NewtonReport, NewtonSolver
from rodfem.solid.stations import StationKinematics, Stations

__all__ = ["SolidModel", "StepRecord", "StaticResult"]

log = logging.getLogger(__name__)

_FACES = {"start": 0, "end": -1}


@dataclass(frozen=True)
class StepRecord(_cont.StepRecord):
    """One converged load step (:class:`rodfem.numerics.continuation.StepRecord`).

    Attributes:
        load_factor: lambda. newton_iterations: Newton iterations of this step (staggered
            re-solves included). linear_iterations: Krylov iterations of the step.
        kinematics: station averages after the step (``data["kinematics"]``).
    """

    @property
    def kinematics(self) -> StationKinematics:
        return self.data["kinematics"]

    @classmethod
    def of(cls, rec: _cont.StepRecord) -> StepRecord:
        return cls(rec.load_factor, rec.newton_iterations, rec.residuals, rec.data,
                   rec.linear_iterations)


@dataclass(frozen=True)
class StaticResult(_cont.ContinuationResult):
    """Outcome of a static solve (:class:`rodfem.numerics.continuation.ContinuationResult`).

    Attributes (besides the shared ones: ``converged``, ``steps``, ``load_factor``, ``reason``,
    ``message``, ``failed_attempt``, ``cuts`` (failed attempts), ``newton_iterations``):
        wall_time: seconds spent in :meth:`SolidModel.solve_static`.
        attempts: every Newton attempt, ``{"load_factor": ..., **NewtonReport.as_dict()}``.
    """

    wall_time: float = 0.0
    attempts: tuple[dict, ...] = ()

    @property
    def failure(self) -> NewtonReport | None:
        """The failed Newton solve that ended the run (None when converged)."""
        return self.failed_attempt

    @property
    def cuts_total(self) -> int:
        """Number of failed (cut) Newton attempts."""
        return sum(1 for a in self.attempts if not a["converged"])


def _linear_field(force, m_loc, Q, y, area: float, inertia: np.ndarray):
    """Traction/body-force field with resultant ``force`` (at the centroid) and moment ``m_loc``
    (section axes, about the centroid): ``F/A + Q [e3 (k . y) + m3/Ip e3 x y]``, ``I k =
    (-m2, m1)``; y: in-plane offset from the centroid in section axes."""
    inv = np.linalg.inv(inertia)
    ip = float(np.trace(inertia))
    k1 = inv[0, 0] * (-m_loc[1]) + inv[0, 1] * m_loc[0]
    k2 = inv[1, 0] * (-m_loc[1]) + inv[1, 1] * m_loc[0]
    local = ufl.as_vector([-m_loc[2] / ip * y[1], m_loc[2] / ip * y[0], k1 * y[0] + k2 * y[1]])
    return force / area + Q * local


def frame_fields(solid: SolidMesh, x):
    """The section frame Q(X) = [D1 D2 D3] and centreline point R(s(X)) of the section through
    each point, as UFL: closed forms for straight and arc centrelines, P2 interpolants (nodal
    values exact) for mapped ones (helix, pretwist)."""
    cl = solid.centerline
    if not cl.mapped:
        return cl.ufl_frame(x), cl.ufl_point(x)
    mesh = solid.mesh
    T = dolfinx.fem.functionspace(mesh, ("Lagrange", 2, (3, 3)))
    W = dolfinx.fem.functionspace(mesh, ("Lagrange", 2, (3,)))
    q, r = dolfinx.fem.Function(T, name="frame"), dolfinx.fem.Function(W, name="point")
    s = cl.arclength(T.tabulate_dof_coordinates())
    q.x.array[:] = cl.frames(s).reshape(-1)
    s = cl.arclength(W.tabulate_dof_coordinates())
    r.x.array[:] = cl.points(s).reshape(-1)
    return q, r


class SolidModel:
    """A beam solid with its regions' materials, a law, end conditions and loads.

    Args:
        solid: the meshed solid (:func:`rodfem.solid.build_solid`).
        materials: region index -> material (:class:`Isotropic`, :class:`Anisotropic`, a 6x6
            Voigt array in section axes, anything with ``voigt_stiffness()``, or a dict).
        law: ``"linear"``, ``"svk"``, ``"neo_hookean"`` or a :class:`Law`.
        degree: polynomial degree of the displacement (default: the mesh order).
        quadrature_degree: of the energy (default: the law's, for this degree).
    """

    def __init__(
        self,
        solid: SolidMesh,
        materials: Mapping[int, object] | Sequence[object],
        *,
        law: str | Law = "linear",
        degree: int | None = None,
        quadrature_degree: int | None = None,
    ):
        self.solid = solid
        mesh = self.mesh = solid.mesh
        if isinstance(law, str):
            if law not in LAWS:
                raise SolidInputError(f"solid.law must be one of {sorted(LAWS)}, got {law!r}")
            law = LAWS[law]()
        self.law = law
        p = solid.order if degree is None else int(degree)
        if p not in (1, 2, 3) or p < solid.order:
            raise SolidInputError(f"displacement degree {p} must be 1-3 and >= the mesh order")
        self.degree = p
        self.quadrature_degree = (law.quadrature_degree(p) if quadrature_degree is None
                                  else int(quadrature_degree))
        self.V = dolfinx.fem.functionspace(mesh, ("Lagrange", p, (3,)))
        self.u = dolfinx.fem.Function(self.V, name="displacement")
        self.lam = dolfinx.fem.Constant(mesh, PETSc.ScalarType(0.0))
        self.X = ufl.SpatialCoordinate(mesh)
        self.dx = ufl.Measure("dx", mesh, subdomain_data=solid.cell_tags,
                              metadata={"quadrature_degree": self.quadrature_degree})
        qload = p + 2
        self._dx_load = ufl.Measure("dx", mesh, subdomain_data=solid.cell_tags,
                                    metadata={"quadrature_degree": qload})
        self._ds_load = ufl.Measure("ds", mesh, subdomain_data=solid.facet_tags,
                                    metadata={"quadrature_degree": qload})

        if isinstance(materials, Mapping):
            mats = dict(materials)
        else:
            mats = dict(enumerate(materials))
        missing = [r for r in solid.regions if r not in mats]
        if missing:
            raise SolidInputError(f"no material for regions {missing} of the section")
        self.materials = {r: as_material(mats[r]) for r in solid.regions}
        Q = None
        self._region = {}
        for r, m in self.materials.items():
            rho = dolfinx.fem.Constant(mesh, PETSc.ScalarType(m.rho))
            if isinstance(m, Isotropic):
                rm = RegionMaterial(None, dolfinx.fem.Constant(mesh, PETSc.ScalarType(m.lmbda)),
                                    dolfinx.fem.Constant(mesh, PETSc.ScalarType(m.mu)), None, rho)
            else:
                if Q is None:
                    Q, _ = frame_fields(solid, self.X)
                C = dolfinx.fem.Constant(mesh, np.asarray(m.voigt_stiffness(), PETSc.ScalarType))
                rm = RegionMaterial(C, None, None, Q, rho)
            law.check(rm)
            self._region[r] = rm

        self.stations = Stations(solid, self.V)
        self._clamped: list[int] = []
        self._mean_clamp: int | None = None
        self._end_loads = {k: [np.zeros(3), np.zeros(3)] for k in (0, len(self.stations) - 1)}
        self._follower_loads: dict[int, list[np.ndarray]] = {}
        self._line_load = None
        self._gravity = None
        self._frame = None
        self._forms = None
        self._solver: NewtonSolver | None = None
        self._solver_key = None
        #: load factor of the committed state (continuation protocol)
        self.lam_n = 0.0

    # -- set-up --------------------------------------------------------------------------
    @property
    def dofs(self) -> int:
        """Global number of displacement degrees of freedom."""
        return self.V.dofmap.index_map.size_global * self.V.dofmap.index_map_bs

    def _face(self, at: str) -> int:
        if at not in _FACES:
            raise SolidInputError(f"face must be 'start' or 'end', got {at!r}")
        return _FACES[at] % len(self.stations)

    def clamp(self, at: str = "start", *, kind: str = "full") -> None:
        """Clamp a face.

        Args:
            at: ``"start"`` or ``"end"``.
            kind: ``"full"``: u = 0 on all of the face's nodes (this also stops the face's
                warping and Poisson contraction); ``"mean"``: the face's mean displacement and
                best-fit rotation vanish and it warps and contracts freely, as rod theory's
                clamp (Saint-Venant's weak clamp; linear law and a single support only: the
                face carries the traction that balances every load, with the same linear
                distribution as an end load, and the rigid motion is removed afterwards).
        """
        k = self._face(at)
        if kind == "full":
            if k not in self._clamped:
                self._clamped.append(k)
        elif kind == "mean":
            if self.law.nonlinear:
                raise SolidInputError("a mean (weak) clamp needs law: linear; use the full clamp "
                                      "with svk / neo_hookean")
            self._mean_clamp = k
        else:
            raise SolidInputError(f"clamp kind must be 'full' or 'mean', got {kind!r}")
        if self._mean_clamp is not None and self._clamped:
            raise SolidInputError("a mean (weak) clamp must be the only support of the solid")
        self._forms = None

    def add_end_load(self, at: str = "end", *, force=(0, 0, 0), moment=(0, 0, 0),
                     follower: bool = False) -> None:
        """Add a force (acting at the face's centreline point) and a moment to a face.

        Dead by default. ``follower=True`` (nonlinear laws; for the linear law both coincide):
        the traction field turns with the face's best-fit rotation R (the station average), so
        force and moment turn with the face and stay exactly self-equilibrated: t = R t0. R is
        updated by fixed-point (staggered) iterations in every load step until it changes by
        less than 1e-6 (or stops decreasing below 1e-4, the Newton solves' noise floor); Newton
        solves the rest (R's linearisation, a dense coupling of the face's dofs, is left out).
        Validated to a roll-up of about 55 degrees; beyond it the staggering stalls and the
        solve reports non-convergence. A pointwise rotation (Gram-Schmidt of F D1, F D2 on the
        face) was tried first: its small spurious net force acts on the long lever arm of the
        beam (a quarter roll-up came out 4 degrees short).
        """
        k = self._face(at)
        f, m = np.asarray(force, dtype=float), np.asarray(moment, dtype=float)
        if follower and self.law.nonlinear:
            old = self._follower_loads.get(k, [np.zeros(3), np.zeros(3)])
            self._follower_loads[k] = [old[0] + f, old[1] + m]
            self._forms = None
            return
        self._end_loads[k][0] = self._end_loads[k][0] + f
        self._end_loads[k][1] = self._end_loads[k][1] + m
        self._update_load_constants()

    def add_line_load(self, q) -> None:
        """Add a distributed force per unit centreline length (global components, dead)."""
        q = np.asarray(q, dtype=float)
        self._line_load = q if self._line_load is None else self._line_load + q
        self._forms = None

    def add_gravity(self, g) -> None:
        """Add gravity: the body force rho g (per unit volume) in every region."""
        g = np.asarray(g, dtype=float)
        self._gravity = g if self._gravity is None else self._gravity + g
        self._forms = None

    def add_frame(self, angular_velocity, origin=(0.0, 0.0, 0.0)) -> None:
        """Write the solid in a frame rotating steadily at ``angular_velocity`` about
        ``origin``: the centrifugal body force of :mod:`rodfem.solid.frame`."""
        if self._mean_clamp is not None:
            raise SolidInputError("a rotating frame needs the full clamp (solid.clamp: full): "
                                  "the weak clamp balances fixed loads only")
        self._frame = (np.asarray(angular_velocity, float), np.asarray(origin, float))
        self._forms = None

    def _update_load_constants(self) -> None:
        if self._forms is None:
            return
        for k, (Fc, Mc) in self._forms["end_constants"].items():
            F, M = self._end_loads[k]
            if k == self._mean_clamp:
                F, M = self._forms.get("root_load", (np.zeros(3), np.zeros(3)))
            Xc = self.stations.centroid[k]
            Fc.value[:] = F
            Mc.value[:] = self.stations.frame[k].T @ (M + np.cross(self.stations.point[k] - Xc, F))
        for k, (Fc, Mc, _) in self._forms["follower_constants"].items():
            F, M = self._follower_loads[k]
            Xc = self.stations.centroid[k]
            Fc.value[:] = F
            Mc.value[:] = self.stations.frame[k].T @ (M + np.cross(self.stations.point[k] - Xc, F))

    # -- forms ---------------------------------------------------------------------------
    def _build_forms(self) -> dict:
        mesh, u, X, st = self.mesh, self.u, self.X, self.stations
        v = ufl.TestFunction(self.V)
        du = ufl.TrialFunction(self.V)
        energy = sum(self.law.energy(u, m) * self.dx(r + 1) for r, m in self._region.items())
        chi = dolfinx.fem.Function(dolfinx.fem.functionspace(mesh, ("DG", 0)), name="chi")
        chi.x.array[:] = 1.0
        energy_chi = sum(chi * self.law.energy(u, m) * self.dx(r + 1)
                         for r, m in self._region.items())

        body = []  # (integrand, measure) of the body forces
        if self._line_load is not None:
            q = dolfinx.fem.Constant(mesh, np.asarray(self._line_load, PETSc.ScalarType))
            Q, R = frame_fields(self.solid, X)
            c_loc = ufl.as_vector((st.frame[0].T @ (st.centroid[0] - st.point[0])).tolist())
            y = Q.T * (X - R) - c_loc
            m_loc = -ufl.cross(c_loc, Q.T * q)
            b = _linear_field(q, m_loc, Q, y, st.area[0], st.second_moment[0])
            body.append((ufl.dot(b, v), self._dx_load))
        if self._gravity is not None:
            g = dolfinx.fem.Constant(mesh, np.asarray(self._gravity, PETSc.ScalarType))
            body += [(m.rho * ufl.dot(g, v), self._dx_load(r + 1))
                     for r, m in self._region.items()]
        if self._frame is not None:  # the centrifugal body force (rodfem.solid.frame)
            from rodfem.solid.frame import centrifugal_body_terms
            body += centrifugal_body_terms(mesh, u, v, self._region, self._dx_load, *self._frame)

        traction = []
        end_constants = {}
        for k in self._end_loads:
            if k in self._clamped:
                continue
            Fc = dolfinx.fem.Constant(mesh, np.zeros(3, PETSc.ScalarType))
            Mc = dolfinx.fem.Constant(mesh, np.zeros(3, PETSc.ScalarType))
            end_constants[k] = (Fc, Mc)
            Qk = st.frame[k]
            y = ufl.as_matrix(Qk.T.tolist()) * (X - ufl.as_vector(st.centroid[k].tolist()))
            t = _linear_field(Fc, Mc, ufl.as_matrix(Qk.tolist()), y, st.area[k],
                              st.second_moment[k])
            tag = START if k == 0 else END
            traction.append(ufl.dot(t, v) * self._ds_load(tag))
        follower_constants = {}
        for k in self._follower_loads:
            if k in self._clamped or k == self._mean_clamp:
                raise SolidInputError("a follower load on a clamped face does nothing")
            Fc = dolfinx.fem.Constant(mesh, np.zeros(3, PETSc.ScalarType))
            Mc = dolfinx.fem.Constant(mesh, np.zeros(3, PETSc.ScalarType))
            Rbar = dolfinx.fem.Constant(mesh, np.eye(3, dtype=PETSc.ScalarType))
            follower_constants[k] = (Fc, Mc, Rbar)
            Qk = st.frame[k]
            Qu = ufl.as_matrix(Qk.tolist())
            y = Qu.T * (X - ufl.as_vector(st.centroid[k].tolist()))
            t0 = _linear_field(Fc, Mc, Qu, y, st.area[k], st.second_moment[k])
            tag = START if k == 0 else END
            traction.append(ufl.dot(Rbar * t0, v) * self._ds_load(tag))
        ext = sum(traction) + sum(f * meas for f, meas in body)

        F = ufl.derivative(energy, u, v) - self.lam * ext
        J = ufl.derivative(F, u, du)
        # internal minus body nodal forces of the cells where chi = 1 (section resultants)
        F_cut = ufl.derivative(energy_chi, u, v)
        if body:
            F_cut = F_cut - self.lam * sum(chi * f * meas for f, meas in body)

        cdim = mesh.topology.dim
        ncells = mesh.topology.index_map(cdim).size_local + mesh.topology.index_map(cdim).num_ghosts
        mid = dolfinx.mesh.compute_midpoints(mesh, cdim, np.arange(ncells, dtype=np.int32))
        seg = np.searchsorted(st.s, self.solid.centerline.arclength(mid)) - 1
        bcs = []
        fdim = cdim - 1
        for k in self._clamped:
            facets = self.solid.facet_tags.find(START if k == 0 else END)
            dofs = dolfinx.fem.locate_dofs_topological(self.V, fdim, facets)
            bcs.append(dolfinx.fem.dirichletbc(np.zeros(3, PETSc.ScalarType), dofs, self.V))
        if self._mean_clamp is not None:
            bcs += self._isostatic_bcs(self._mean_clamp)
        ext_form = dolfinx.fem.form(ext) if (traction or body) else None
        forms = dict(F=F, J=J, F_cut=dolfinx.fem.form(F_cut), chi=chi, segment=seg, bcs=bcs,
                     end_constants=end_constants, follower_constants=follower_constants,
                     ext=ext_form)
        self._forms = forms
        self._update_load_constants()
        return forms

    def _isostatic_bcs(self, k: int) -> list:
        """Six point constraints on face k that only remove the rigid motions (3-2-1 rule):
        all components at the node A nearest the centroid, two at the node B farthest from A,
        one at the node C farthest from the line AB, choosing the components that make the
        6x6 restriction of the rigid modes best conditioned. The loads are self-equilibrated,
        so these constraints carry no force (to round-off)."""
        st = self.stations
        comm = self.mesh.comm
        pts = np.concatenate(comm.allgather(st._nodes[k][1]))
        a = pts[np.argmin(np.linalg.norm(pts - st.centroid[k], axis=1))]
        b = pts[np.argmax(np.linalg.norm(pts - a, axis=1))]
        c = pts[np.argmax(np.linalg.norm(np.cross(pts - a, b - a), axis=1))]

        def row(p, i):
            e = np.eye(3)[i]
            return np.concatenate([e, [np.cross(ek, p - a)[i] for ek in np.eye(3)]])

        best = None
        for ib in ((0, 1), (0, 2), (1, 2)):
            for ic in range(3):
                rows = [row(a, i) for i in range(3)] + [row(b, i) for i in ib] + [row(c, ic)]
                q = abs(np.linalg.det(np.array(rows)))
                if best is None or q > best[0]:
                    best = (q, ib, ic)
        _, ib, ic = best
        tol = 1e-10 * max(self.solid.centerline.length, 1.0)
        bcs = []
        subs = [(self.V.sub(i), self.V.sub(i).collapse()[0]) for i in range(3)]
        for p, comps in ((a, (0, 1, 2)), (b, ib), (c, (ic,))):
            for i in comps:
                dofs = dolfinx.fem.locate_dofs_geometrical(
                    subs[i], lambda x, p=p: np.linalg.norm(x.T - p, axis=1) < tol)
                bcs.append(dolfinx.fem.dirichletbc(PETSc.ScalarType(0.0), dofs[0], subs[i][0]))
        return bcs

    def _equilibrate_mean_clamp(self) -> None:
        """Set the weak clamp's traction to balance every other load (at lambda = 1)."""
        f = self._forms
        k = self._mean_clamp
        f["root_load"] = (np.zeros(3), np.zeros(3))
        self._update_load_constants()
        if f["ext"] is None:
            return
        lam = float(self.lam.value)
        self.lam.value = 1.0
        b = fem_petsc.assemble_vector(f["ext"])
        b.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
        n_local = self.V.dofmap.index_map.size_local
        fb = b.array.reshape(-1, 3)
        x = self.V.tabulate_dof_coordinates()[:n_local] - self.stations.point[k]
        total = self.mesh.comm.allreduce(
            np.concatenate([fb.sum(axis=0), np.cross(x, fb).sum(axis=0)]), MPI.SUM)
        b.destroy()
        self.lam.value = lam
        f["root_load"] = (-total[:3], -total[3:])
        self._update_load_constants()

    def _remove_rigid_motion(self) -> None:
        """Subtract the rigid motion that gives the weak clamp's face zero mean displacement and
        zero best-fit (infinitesimal) rotation."""
        k = self._mean_clamp
        ubar, theta = self.stations.linear_kinematics(self.u)
        X = self.V.tabulate_dof_coordinates()
        rigid = ubar[k] + np.cross(theta[k], X - self.stations.centroid[k])
        self.u.x.array[:] -= rigid.reshape(-1)

    def forms(self) -> dict:
        """The (cached) forms: residual ``F``, tangent ``J``, Dirichlet ``bcs``, etc."""
        if self._forms is None:
            if not self._clamped and self._mean_clamp is None:
                raise SolidInputError("the solid needs a clamped face (supports: clamp: true)")
            self._build_forms()
            self._solver = None
        return self._forms

    def load_scale(self) -> float:
        """Norm of the external load vector at lambda = 1 (to scale absolute tolerances)."""
        f = self.forms()
        if f["ext"] is None:
            return 0.0
        lam = float(self.lam.value)
        self.lam.value = 1.0
        b = fem_petsc.assemble_vector(f["ext"])
        b.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
        norm = b.norm()
        b.destroy()
        self.lam.value = lam
        return float(norm)

    # -- solve ---------------------------------------------------------------------------
    def newton_solver(self, linear_solver: LinearSolver, *, max_it: int = 30, rtol: float = 1e-9,
                      petsc_options: dict | None = None) -> NewtonSolver:
        """The (cached) Newton solver for this model's forms."""
        f = self.forms()
        key = (linear_solver, max_it, rtol, tuple(sorted((petsc_options or {}).items())))
        if self._solver is None or self._solver_key != key:
            if self._solver is not None:
                self._solver.destroy()
            scale = self.load_scale()
            self._solver = NewtonSolver(
                f["F"], f["J"], self.u, f["bcs"], linear_solver=linear_solver,
                linear=not self.law.nonlinear, symmetric=not self.law.nonlinear, rtol=rtol,
                atol=max(1e-11 * scale, 1e-300), stol=1e-9, max_it=max_it,
                petsc_options=petsc_options)
            self._solver_key = key
        return self._solver

    # -- the continuation protocol (rodfem.numerics.continuation.LoadProblem) ----------------
    @property
    def state(self) -> dolfinx.fem.Function:
        """The unknown: the displacement."""
        return self.u

    def set_load(self, lam: float) -> None:
        """Set the load factor (every load is proportional to it)."""
        self.lam.value = lam

    def max_displacement(self) -> float:
        """The largest |u| at the displacement's nodes, over all ranks: the motion scale of the
        run (a section that only turns moves its surface by angle x radius, its centroid not at
        all; :data:`rodfem.accuracy.STILL_TIP`)."""
        n = self.V.dofmap.index_map.size_local
        u = self.u.x.array[:3 * n].reshape(-1, 3)
        local = float(np.linalg.norm(u, axis=1).max()) if n else 0.0
        return float(self.mesh.comm.allreduce(local, op=MPI.MAX))

    def commit(self, lam: float) -> None:
        """After a converged step (the solid keeps no history beyond u)."""
        self.lam_n = float(lam)

    def snapshot(self):
        """The follower loads' rotations (changed by the staggered updates)."""
        fol = self._forms["follower_constants"] if self._forms else {}
        return {k: c[2].value.copy() for k, c in fol.items()}

    def restore(self, snapshot) -> None:
        for k, c in (self._forms["follower_constants"] if self._forms else {}).items():
            c[2].value[:] = snapshot[k]

    def _stagger_followers(self, k: int) -> bool:
        """Staggered update of the follower loads: R of each loaded face from the converged
        state. Settled when R changed by less than 1e-6, or by less than 1e-4 without halving
        (the noise floor of the Newton solves, ~1e-7 in R)."""
        if k == 0:
            self._stagger_prev = math.inf
        kin = self.stations.kinematics(self.u)
        change = 0.0
        for j, (_, _, Rbar) in self._forms["follower_constants"].items():
            change = max(change, float(np.abs(kin.rotation[j] - Rbar.value).max()))
            Rbar.value[:] = kin.rotation[j]
        prev, self._stagger_prev = self._stagger_prev, change
        return change < 1e-6 or (change < 1e-4 and change > 0.5 * prev)

    def solve_static(
        self,
        load_factors: Sequence[float] = (1.0,),
        *,
        linear_solver: LinearSolver | None = None,
        max_cuts: int = 8,
        max_it: int = 30,
        rtol: float = 1e-9,
        petsc_options: dict | None = None,
        callback: Callable[[StepRecord], None] | None = None,
        max_staggers: int = 50,
    ) -> StaticResult:
        """Solve at increasing load factors with automatic step cutting.

        Load control of :func:`rodfem.numerics.continuation.solve_load_steps`: each requested
        load factor is reached exactly; a failed Newton solve restores the last converged
        state and is halved, at most ``max_cuts`` times in a row (consecutive halvings). No
        predictor: each step starts from the last converged state. ``atol`` is 1e-11 times the
        norm of the external loads at lambda = 1 (:meth:`load_scale`). Follower end loads are
        updated by staggered iterations (:meth:`add_end_load`), at most ``max_staggers``
        re-solves per step. On failure the result says so (``converged=False``, ``failure``)
        and ``u`` holds the last converged state.

        With the linear law the problem is solved once at the last load factor and the steps
        are that solution scaled (exact by linearity).
        """
        t0 = time.perf_counter()
        linear_solver = linear_solver or LinearSolver()
        targets = [float(x) for x in load_factors]
        if not targets or any(b <= a for a, b in zip([0.0] + targets[:-1], targets, strict=True)):
            raise SolidInputError(f"load factors must increase from 0: {targets}")
        solver = self.newton_solver(linear_solver, max_it=max_it, rtol=rtol,
                                    petsc_options=petsc_options)
        attempts: list[dict] = []
        if not self.law.nonlinear:
            return self._solve_linear(solver, targets, callback, attempts, t0)

        def attempt(lam, rep):
            attempts.append({"load_factor": float(lam), **rep.as_dict()})

        def stepped(rec):
            log.info("load factor %.6g: %d Newton iterations", rec.load_factor,
                     rec.newton_iterations)
            if callback:
                callback(StepRecord.of(rec))

        self.lam.value = 0.0
        followers = self._forms["follower_constants"]
        res = _cont.solve_load_steps(
            self, solver, load_factors=targets, max_cuts=max_cuts, max_total_cuts=None,
            predictor=False, inner=self._stagger_followers if followers else None,
            max_inner=max_staggers, record=lambda: {"kinematics": self.stations.kinematics(self.u)},
            on_step=stepped, on_attempt=attempt, scale_atol=False)  # atol: newton_solver's
        return StaticResult(res.converged, tuple(StepRecord.of(r) for r in res.steps),
                            res.load_factor, res.reason, res.message, res.failed_attempt,
                            res.cuts, res.newton_iterations, None, time.perf_counter() - t0,
                            tuple(attempts))

    def _solve_linear(self, solver, targets, callback, attempts, t0) -> StaticResult:
        """The linear law: one solve at the last load factor, the steps scaled from it."""
        self.u.x.array[:] = 0.0
        if self._mean_clamp is not None:
            self._equilibrate_mean_clamp()
        self.lam.value = targets[-1]
        rep = solver.solve()
        if rep.converged and self._mean_clamp is not None:
            self._remove_rigid_motion()
        attempts.append({"load_factor": targets[-1], **rep.as_dict()})
        if not rep.converged:
            self.u.x.array[:] = 0.0
            self.lam.value = 0.0
            msg = (f"no convergence at load factor {targets[-1]:.6g} ({rep.summary()}); the "
                   "reference state is kept")
            if self.mesh.comm.rank == 0:
                log.warning(msg)
            return StaticResult(False, (), 0.0, rep.reason, msg, rep, 1, rep.iterations, None,
                                time.perf_counter() - t0, tuple(attempts))
        full = self.u.x.array.copy()
        steps = []
        for i, lam in enumerate(targets):
            self.u.x.array[:] = full * (lam / targets[-1])
            rec = StepRecord(lam, 1 if i == len(targets) - 1 else 0, rep.residual_norms,
                             {"kinematics": self.stations.kinematics(self.u)},
                             rep.linear_iterations)
            steps.append(rec)
            if callback:
                callback(rec)
        self.lam_n = targets[-1]
        return StaticResult(True, tuple(steps), targets[-1], "CONVERGED", "", None, 0,
                            rep.iterations, None, time.perf_counter() - t0, tuple(attempts))

    # -- results -------------------------------------------------------------------------
    def section_resultants(self) -> tuple[np.ndarray, np.ndarray]:
        """Force and moment that the part beyond each station exerts on the part before it.

        Moments are about the current centreline point of the station (the reference one for the
        linear law, whose equilibrium holds in the reference configuration). Global components.
        Interior stations average the two sides' nodal sums (they agree to the solver
        tolerance); the start uses the cells after it, the end the cells before it.

        Returns:
            (force (n, 3), moment (n, 3)).
        """
        left, right = self._cut_forces()
        st = self.stations
        kin = st.kinematics(self.u)
        n = len(st)
        force = np.zeros((n, 3))
        mom0 = np.zeros((n, 3))
        for k in range(n):
            fl, ml = left[0][k], left[1][k]
            fr, mr = right[0][k], right[1][k]
            if k == 0:
                force[k], mom0[k] = -fr, -mr
            elif k == n - 1:
                force[k], mom0[k] = fl, ml
            else:
                force[k], mom0[k] = 0.5 * (fl - fr), 0.5 * (ml - mr)
        point = kin.centerline_position if self.law.nonlinear else st.point
        moment = mom0 - np.cross(point, force)
        return force, moment

    def reactions(self) -> list[dict]:
        """Force and moment on the solid from each clamped face (moment about the face's
        centreline point), global components."""
        left, right = self._cut_forces()
        out = []
        for k in sorted(self._clamped + ([] if self._mean_clamp is None
                                         else [self._mean_clamp])):
            f, m = (right[0][k], right[1][k]) if k == 0 else (left[0][k], left[1][k])
            p = self.stations.point[k]
            out.append({"at": "start" if k == 0 else "end", "force": f.tolist(),
                        "moment": (m - np.cross(p, f)).tolist()})
        return out

    def _cut_forces(self):
        """Nodal sums at every station of the cells before (left) and after (right) it."""
        f = self.forms()
        chi, seg = f["chi"], f["segment"]
        n_local = self.V.dofmap.index_map.size_local
        x = self.V.tabulate_dof_coordinates()[:n_local].copy()
        if self.law.nonlinear:  # moments in the current configuration
            x += self.u.x.array.reshape(-1, 3)[:n_local]
        vecs = []
        for values in (np.ones_like(chi.x.array), (seg % 2 == 1).astype(float)):
            chi.x.array[:] = values
            b = fem_petsc.assemble_vector(f["F_cut"])
            b.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
            vecs.append(b.array.reshape(-1, 3).copy())
            b.destroy()
        chi.x.array[:] = 1.0
        total, odd = vecs
        even = total - odd
        st = self.stations
        Fo, Mo = st.nodal_sums(odd, x)
        Fe, Me = st.nodal_sums(even, x)
        n = len(st)
        left = (np.zeros((n, 3)), np.zeros((n, 3)))
        right = (np.zeros((n, 3)), np.zeros((n, 3)))
        for k in range(n):
            # cells before station k belong to segment k - 1, after it to segment k
            if k > 0:
                src = (Fo, Mo) if (k - 1) % 2 == 1 else (Fe, Me)
                left[0][k], left[1][k] = src[0][k], src[1][k]
            if k < n - 1:
                src = (Fo, Mo) if k % 2 == 1 else (Fe, Me)
                right[0][k], right[1][k] = src[0][k], src[1][k]
        return left, right

    def destroy(self) -> None:
        """Free the PETSc objects of the cached solver (collective)."""
        if self._solver is not None:
            self._solver.destroy()
            self._solver = None
