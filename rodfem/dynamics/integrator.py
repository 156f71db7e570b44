"""The time integrator's interface, what every scheme shares, and the time-stepping driver.

A :class:`RodIntegrator` owns the time-discrete residual of one rod problem
(:class:`rodfem.loads.RodProblem`), the kinematic state at the quadrature points and a
:class:`rodfem.solver.NewtonSolver`. Its interface is the one a time integrator plugs in with:

* :meth:`RodIntegrator.step` (dt): solve for the state at t + dt, commit nothing;
* :meth:`RodIntegrator.commit`: accept the step (stored kinematics, incremental rotations,
  external work, time);
* :meth:`RodIntegrator.rollback`: forget a failed step (back to the last committed state);
* :meth:`RodIntegrator.energies`, :meth:`RodIntegrator.momenta`: MPI-reduced scalars at the
  committed state;
* :meth:`RodIntegrator.snapshot`, :meth:`RodIntegrator.restore`: the committed state as values
  (this rank's arrays), and back to it.

State (t_n, committed):

| field       | space                 | meaning                                                 |
|-------------|-----------------------|---------------------------------------------------------|
| ``w_n``     | the model's W         | converged fields at t_n (u_n, theta = 0, multipliers)   |
| ``v``       | quadrature, 3         | spatial velocity of the centreline                      |
| ``W``       | quadrature, 3         | angular velocity, section components                    |
| scheme's    | quadrature            | accelerations (generalized-alpha), strains (both)       |
| Lambda_n    | quadrature, 3x3       | the triad (:class:`rodfem.state.RodState`)             |

Each step solves for u_{n+1} and the incremental rotation theta (Lambda_{n+1} = R(theta)
Lambda_n, R the scheme's map), as statics' load steps do.

External work: W_ext = sum over steps of G . (w_{n+1} - w_n), G the virtual work of the loads
(:meth:`rodfem.loads.RodProblem.external_virtual_work`) plus the reactions at the supports
(the residual there), at the scheme's time of the loads (generalized-alpha: the mean of t_n and
t_{n+1}, the trapezoidal rule; energy-momentum: the mid-step loads, exact for dead loads). The
rotation rows pair with theta: T(theta) theta = theta for the exponential map of
generalized-alpha, and the energy-momentum scheme's virtual rotation is delta theta itself: the
work of a moment m is m . theta either way. The total energy is kinetic + strain - external work.

:func:`integrate` runs from t to t_end in nominal steps dt; a step whose Newton solve fails is
halved (at most ``max_cuts`` consecutive halvings, as :func:`rodfem.solver.solve_static` cuts
load steps) and grows back to dt after easy steps; a step that fails for good stops the run with
``converged=False`` and the last converged state kept.
"""

from __future__ import annotations

import logging
import math

from mpi4py import MPI
from petsc4py import PETSc

import dolfinx
import dolfinx.fem.petsc as fpetsc
import ufl

import numpy as np

from crosssections import lean
from rodfem.dynamics.inertia import MassMatrix, kinetic_energy, momenta
from rodfem.dynamics.settings import Damping
from rodfem.solver import NewtonSolver, SolveInfo

__all__ = ["RodIntegrator", "TimeResult", "integrate", "strain_energy_density"]

log = logging.getLogger("rodfem")


def strain_energy_density(model):
    """psi of the kinematic strains (the mixed model's force field left out: at its stationary
    point its Hellinger-Reissner density equals psi)."""
    if getattr(model, "formulation", None) == "mixed":
        eta, nu = model._eps_nu()
    else:
        eta, nu = model.strains()
    return model.law.energy(eta, nu, model.state)


def kinematic_strains(model):
    """(eta, nu) from the configuration (u, theta) (and e for the Kirchhoff rod)."""
    if getattr(model, "formulation", None) == "mixed":
        return model._eps_nu()
    return model.strains()


class RodIntegrator:
    """Base of the schemes (module docstring).

    Args:
        problem: the rod problem; its model must use the scheme's rotation strategy.
        mass_matrix: 6x6 in the order (v1, v2, v3, w1, w2, w3) (:mod:`rodfem.dynamics.inertia`).
        damping: Rayleigh damping.
        rtol, max_it, line_search, lu: of the :class:`rodfem.solver.NewtonSolver`.
    """

    scheme = "base"
    rotation = "incremental"

    def __init__(self, problem, mass_matrix, *, damping: Damping | None = None,
                 rtol: float = 1e-10, max_it: int = 25, line_search: str = "basic",
                 lu: str = "auto"):
        model = problem.model
        if model.rotation.name != self.rotation:
            raise ValueError(f"the {self.scheme} scheme integrates the rotations with rod.rotation:"
                             f" {self.rotation}, the model has {model.rotation.name}")
        if model.warping is not None:
            raise ValueError("restrained warping (the fields alpha, mu) has no inertia in the "
                             "time integrators yet: set the supports' warping: free")
        if model.law.name == "nonlinear":
            raise ValueError("the time integrators take a quadratic section law (numbers, "
                             "stiffness, file or spec), not law: nonlinear")
        self.problem = problem
        self.model = model
        self.damping = damping or Damping()
        st = model.state
        mesh = model.mesh
        self.comm = mesh.comm
        self.mass = MassMatrix(mesh, mass_matrix, state=st)
        self.h = dolfinx.fem.Constant(mesh, 1.0)
        self.t = 0.0
        self._dt = 1.0
        self.w_n = dolfinx.fem.Function(model.W, name="state_n")
        self.w_n.x.array[:] = model.w.x.array
        self.v = dolfinx.fem.Function(st.Qv, name="velocity")
        self.W = dolfinx.fem.Function(st.Qv, name="angular_velocity")
        self._ipts = st.Qv.element.interpolation_points()
        self.external_work = 0.0
        #: the (stored Function, UFL value at t_{n+1}) pairs evaluated at each commit
        self._updates: list = []
        residual = self._build_residual()
        self.residual = residual
        self.solver = NewtonSolver(residual, ufl.derivative(residual, model.w, model.dw),
                                   model.w, problem.bcs, rtol=rtol, atol=1e-300, stol=1e-14,
                                   max_it=max_it, line_search=line_search, lu=lu)
        self._update_exprs = [(f, dolfinx.fem.Function(f.function_space),
                               dolfinx.fem.Expression(e, self._ipts)) for f, e in self._updates]
        fext = problem.external_virtual_work(self._load_spin())
        if isinstance(fext, (int, float)):  # no loads: a zero linear form
            fext = ufl.dot(dolfinx.fem.Constant(mesh, np.zeros(3)), model.tests[0]) * st.dx
        self._fext = dolfinx.fem.form(fext)
        self._energy_forms = self._build_energy_forms()
        n_own = model.W.dofmap.index_map.size_local * model.W.dofmap.index_map_bs
        self._n_own = n_own
        mask = np.zeros(n_own)
        for bc in problem.bcs:
            d = bc.dof_indices()[0]
            mask[d[d < n_own]] = 1.0
        self._bc_mask = mask
        self._inc = None
        self._f0max = 0.0
        self._r_n = None
        model.prepare_commit()

    # -- to be given by the schemes -------------------------------------------------------------
    def _build_residual(self):  # pragma: no cover - interface
        raise NotImplementedError

    def _load_spin(self):
        """The virtual rotation that the loads' virtual work pairs with (None: the strategy's)."""
        return None

    def _set_times(self, t0: float, t1: float) -> None:  # pragma: no cover - interface
        raise NotImplementedError

    def _work_increment(self, dw: np.ndarray) -> float:  # pragma: no cover - interface
        raise NotImplementedError

    def start(self) -> None:
        """Called once the initial state (configuration and velocities) is set (by the first
        :meth:`step` if not before)."""
        self._started = True

    #: the matrix G of the residual's virtual rotation, for the reactions
    #: (:func:`rodfem.post.reactions`; None: the strategy's spin)
    reaction_spin = None

    # -- initial state --------------------------------------------------------------------------
    def set_initial_velocity(self, velocity=(0.0, 0.0, 0.0), angular_velocity=(0.0, 0.0, 0.0)):
        """Velocity and angular velocity at the committed state, spatial components: each a
        3-vector (uniform) or a UFL vector expression (e.g. of ``ufl.SpatialCoordinate``)."""
        mesh = self.model.mesh

        def as_ufl(x):
            if isinstance(x, ufl.core.expr.Expr):
                return x
            return dolfinx.fem.Constant(mesh, np.asarray(x, dtype=float).reshape(3))

        Ln = self.model.state.Lambda_n
        self.v.interpolate(dolfinx.fem.Expression(as_ufl(velocity), self._ipts))
        self.W.interpolate(dolfinx.fem.Expression(Ln.T * as_ufl(angular_velocity), self._ipts))

    # -- one step -------------------------------------------------------------------------------
    def step(self, dt: float) -> SolveInfo:
        """Solve for the state at t + dt (nothing committed)."""
        model = self.model
        if not getattr(self, "_started", False):
            self.start()
        self._dt = float(dt)
        self.h.value = dt
        self._set_times(self.t, self.t + dt)
        if self._inc is not None:  # secant predictor: the last step's increment, scaled
            model.w.x.array[:] = self.w_n.x.array + (dt / self._dt_inc) * self._inc
        else:
            model.w.x.array[:] = self.w_n.x.array
        model.w.x.scatter_forward()
        info = self.solver.solve()
        if info.converged and info.residuals:
            # an absolute floor for later steps (steps that start at rest start near zero)
            self._f0max = max(self._f0max, info.residuals[0])
            self.solver.set_atol(1e-13 * self._f0max)
        return info

    def rollback(self) -> None:
        """Back to the committed state."""
        self.model.w.x.array[:] = self.w_n.x.array
        self.model.w.x.scatter_forward()

    def commit(self) -> None:
        """Accept the step: stored kinematics, rotations, external work, time."""
        model = self.model
        for _, tmp, expr in self._update_exprs:
            tmp.interpolate(expr)
        dw = model.w.x.array - self.w_n.x.array
        self.external_work += self._work_increment(dw)
        self._inc, self._dt_inc = dw.copy(), self._dt
        self.problem.commit(1.0)
        for f, tmp, _ in self._update_exprs:
            f.x.array[:] = tmp.x.array
        self.w_n.x.array[:] = model.w.x.array
        self.t += self._dt

    # -- the committed state as values -----------------------------------------------------------
    def snapshot(self) -> dict:
        """Everything :meth:`commit` changes (this rank's arrays): time, fields, stored
        kinematics, rotations, external work, the predictor's last increment."""
        m, p = self.model, self.problem
        arrays = {"w": self.w_n.x.array.copy(), "Lambda_n": m.state.Lambda_n.x.array.copy(),
                  "nu_n": m.state.nu_n.x.array.copy(), "node_Lambda_n": m.node_Lambda_n.copy()}
        for i, (f, _, _) in enumerate(self._update_exprs):
            arrays[f"stored_{i}"] = f.x.array.copy()
        return {"t": self.t, "external_work": self.external_work, "arrays": arrays,
                "inc": None if self._inc is None else self._inc.copy(),
                "dt_inc": getattr(self, "_dt_inc", None),
                "r_n": None if self._r_n is None else self._r_n.copy(),
                "lam_n": p.lam_n, "sup_factor_n": list(p._sup_factor_n), "f0max": self._f0max}

    def restore(self, snap: dict) -> None:
        """Back to a :meth:`snapshot` of this integrator."""
        m, p = self.model, self.problem
        a = snap["arrays"]
        self.t, self.external_work = snap["t"], snap["external_work"]
        self.w_n.x.array[:] = a["w"]
        m.w.x.array[:] = a["w"]
        m.w.x.scatter_forward()
        m.state.Lambda_n.x.array[:] = a["Lambda_n"]
        m.state.nu_n.x.array[:] = a["nu_n"]
        m.node_Lambda_n = a["node_Lambda_n"].copy()
        for i, (f, _, _) in enumerate(self._update_exprs):
            f.x.array[:] = a[f"stored_{i}"]
        self._inc = None if snap["inc"] is None else snap["inc"].copy()
        self._dt_inc = snap["dt_inc"]
        self._r_n = None if snap["r_n"] is None else snap["r_n"].copy()
        p.lam_n, p._sup_factor_n = snap["lam_n"], list(snap["sup_factor_n"])
        self._f0max = snap["f0max"]
        self.solver.set_atol(1e-13 * self._f0max if self._f0max > 0 else 1e-300)
        for fr in p._frames.values():
            fr.refresh()

    # -- external work --------------------------------------------------------------------------
    def _assemble(self, form) -> PETSc.Vec:
        b = fpetsc.assemble_vector(form)
        b.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
        return b

    def _work_vector(self, with_reactions=True) -> np.ndarray:
        """G (owned entries): the loads' virtual work, plus the residual at the supported dofs
        (the reactions)."""
        b = self._assemble(self._fext)
        g = b.getArray(readonly=True).copy()
        b.destroy()
        if with_reactions:
            g += self._bc_mask * self._reaction_vector()
        return g

    def _reaction_vector(self) -> np.ndarray:
        r = self._assemble(self.solver._F)
        out = r.getArray(readonly=True).copy()
        r.destroy()
        return out

    def _dot(self, g: np.ndarray, dw: np.ndarray) -> float:
        return self.comm.allreduce(float(g @ dw[: self._n_own]), op=MPI.SUM)

    # -- energies and momenta -------------------------------------------------------------------
    def _build_energy_forms(self):
        m = self.model
        dx = m.state.dx
        Lam = m.triad()
        _, P, Pi = momenta(self.mass, Lam, self.v, self.W)
        p = Lam * P
        x = ufl.SpatialCoordinate(m.mesh) + m.u
        h = ufl.cross(x, p) + Lam * Pi
        forms = {"kinetic": kinetic_energy(self.mass, Lam, self.v, self.W) * dx,
                 "strain": strain_energy_density(m) * dx}
        for i in range(3):
            forms[f"p{i}"] = p[i] * dx
            forms[f"h{i}"] = h[i] * dx
        return {k: dolfinx.fem.form(f) for k, f in forms.items()}

    def _scalar(self, key) -> float:
        return self.comm.allreduce(dolfinx.fem.assemble_scalar(self._energy_forms[key]),
                                   op=MPI.SUM)

    def energies(self) -> dict:
        """Kinetic, strain, external work and total = kinetic + strain - external work."""
        K, U = self._scalar("kinetic"), self._scalar("strain")
        return {"kinetic": K, "strain": U, "external_work": self.external_work,
                "total": K + U - self.external_work}

    def momenta(self) -> dict:
        """Linear momentum int p ds and angular momentum about the origin int (x x p + pi) ds."""
        return {"linear": [self._scalar(f"p{i}") for i in range(3)],
                "angular": [self._scalar(f"h{i}") for i in range(3)]}

    def destroy(self):
        self.solver.destroy()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.destroy()


@lean.dataclass
class TimeResult:
    converged: bool
    t: float
    history: list
    steps: int
    cuts: int
    newton_iterations: int
    message: str = ""
    reason: str = ""
    failed_attempt: SolveInfo | None = None


def integrate(integ: RodIntegrator, *, t_end: float, dt: float, output_every: int = 1,
              max_cuts: int = 10, record=None, before_commit=None,
              progress=None) -> TimeResult:
    """Step from ``integ.t`` to ``t_end`` (module docstring).

    Args:
        record: callable() -> dict, evaluated at the start and every ``output_every`` nominal
            steps (and at t_end), after the commit.
        before_commit: callable(), after each converged step, before its commit (e.g. the
            reactions, which need the step's parametrisation).
        progress: callable(t, step, iterations, note) (e.g. :class:`rodfem.solver.ProgressBar`
            on t / t_end).
    """
    t0 = integ.t
    nominal = math.ceil((t_end - t0) / dt - 1e-9)
    tiny = 1e-12 * max(abs(t_end), dt)
    history = [record()] if record is not None else []
    steps = cuts = its = 0
    for k in range(1, nominal + 1):
        t_target = t_end if k == nominal else t0 + k * dt
        size = t_target - integ.t
        sub, consecutive = size, 0
        while integ.t < t_target - tiny:
            h = min(sub, t_target - integ.t)
            info = integ.step(h)
            its += info.iterations
            if info.converged:
                if before_commit is not None:
                    before_commit()
                integ.commit()
                steps += 1
                if progress is not None:
                    progress(integ.t, steps, info.iterations, "")
                log.debug("t = %.6g converged in %d iterations", integ.t, info.iterations)
                if consecutive and info.iterations <= 6:
                    sub = min(2 * sub, size)
                consecutive = 0
                continue
            integ.rollback()
            cuts += 1
            consecutive += 1
            log.info("t = %.6g + %.3g: %s after %d iterations; halving the step", integ.t, h,
                     info.reason, info.iterations)
            if progress is not None:
                progress(integ.t, steps, info.iterations, "cut")
            if consecutive > max_cuts:
                msg = (f"no convergence beyond t = {integ.t:.6g} ({info.reason} after "
                       f"{info.iterations} Newton iterations with dt = {h:.3g}, residuals "
                       f"{', '.join(f'{r:.3e}' for r in info.residuals[-4:])}; {max_cuts} "
                       "halvings of the step did not help); the last converged state is kept")
                if record is not None and (not history or history[-1].get("t") != integ.t):
                    history.append(record())
                return TimeResult(False, integ.t, history, steps, cuts, its, msg, info.reason,
                                  info)
            sub = h / 2
        if record is not None and (k % output_every == 0 or k == nominal):
            history.append(record())
    return TimeResult(True, integ.t, history, steps, cuts, its, "", "CONVERGED")
