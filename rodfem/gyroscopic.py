"""Rotating modes: small vibrations about the steady state in a rotating frame.

About the steady state q0 of :mod:`rodfem.frame` (the static solve under the centrifugal loads
and the scene's loads times ``load_factor``), Lagrange's equations linearise to

    M q_tt + G q_t + K q = 0,    (K + lambda G + lambda^2 M) x = 0,    lambda = i omega,

with K the static tangent at q0 (centrifugal softening and stiffening included: the second
variation of the energy minus int T_0 ds), M = d2T/dq_t2 and the gyroscopic (Coriolis) matrix
G = B - B^T, B = d2T/(dq_t dq), both from the kinetic energy in the frame written once in UFL
(:meth:`rodfem.frame.RotatingFrame.kinetic_energy`; source 003 Sec. V (52)-(53) for the section's
inertia, Sec. VIII (75) for the frame's angular velocity in section components). SLEPc's PEP
(TOAR, shift-and-invert about ``target``; :func:`rodfem.numerics.eigen.quadratic_eigenpairs`,
with scalar and diagonal scaling: without it the mixed rods' K, which holds compliances 1/EA
beside bending stiffnesses, left spurious real parts of 1e-5 |lambda|; and MUMPS for the
shifted operator: KLU's factors of a mixed blade's K at zero shift were accurate enough for the
pairs to converge but put the frequencies of 128 elements off by 6e-3 against a dense solve)
gives the eigenvalues nearest the target in magnitude: for a stable steady state they come in
pairs +-i omega, and omega are the frequencies seen in the rotating frame. A real lambda above
:data:`GROWTH_TOL` |lambda| (divergence, e.g. lag beyond a critical speed) or a pair whose
Rayleigh functional has no real root (flutter) is reported as a warning.

Dirichlet rows carry a unit diagonal in K and zero rows and columns in M and G, the mixed models'
force fields and the Kirchhoff multipliers carry no mass: their eigenvalues are infinite and are
never found near a finite target.

Each pair +i omega found is then refined by one step of inverse iteration on the pencil
(:func:`inverse_iteration`) and its frequency taken from the Rayleigh functional of the refined
vector (:func:`rayleigh_frequency`): real exactly when the pair is stable, a negative
discriminant flags flutter. Against dense solves of the same matrices (a mixed 128-element
blade) the frequencies agree to 4e-7.

Modes are reported as :func:`rodfem.modal.modal_analysis` reports them (nodal displacement and
rotation parameters scaled so that the largest displacement component is +1, and the kind of the
largest kinetic-energy part), from the complex eigenvector x = x_r + i x_i turned by the phase
phi that gives its real part the most kinetic energy (the largest |Re(x e^{i phi})|_M;
gyroscopic modes are complex: the real part then carries the mode, the imaginary part the
Coriolis lag between its components).
"""

from __future__ import annotations

import logging

import dolfinx
import dolfinx.fem.petsc as fpetsc
import ufl

import numpy as np

from crosssections import lean
from rodfem.numerics.eigen import quadratic_eigenpairs

__all__ = ["GyroscopicForms", "RotatingModes", "rotating_modes", "gyroscopic_forms",
           "rayleigh_frequency", "GROWTH_TOL"]

log = logging.getLogger("rodfem")


class GyroscopicForms:
    """The compiled mass and gyroscopic forms of a problem in a rotating frame (built once per
    problem: every speed of a Campbell sweep reuses them, Omega being a Constant)."""

    def __init__(self, problem):
        from rodfem.stations import mass_ufl
        m = problem.model
        frame = problem.frame
        self.rate = dolfinx.fem.Function(m.W, name="rate")  # q_t = 0: the forms' point
        Mq = mass_ufl(m.state, problem.frame_mass, problem._ufl_cache)
        T = frame.kinetic_energy(m, Mq, self.rate) * m.state.dx
        dT = ufl.derivative(T, self.rate, m.v)
        self.mass = dolfinx.fem.form(ufl.derivative(dT, self.rate, m.dw))
        self.coupling = dolfinx.fem.form(ufl.derivative(dT, m.w, m.dw))

    def assemble(self, bcs):
        """(M, G) as PETSc matrices (the caller destroys them): zero rows and columns on the
        Dirichlet dofs."""
        M = fpetsc.assemble_matrix(self.mass, bcs=bcs, diagonal=0.0)
        M.assemble()
        B = fpetsc.assemble_matrix(self.coupling, bcs=bcs, diagonal=0.0)
        B.assemble()
        G = B.duplicate(copy=True)
        Bt = B.transpose()  # in place: B becomes B^T
        G.axpy(-1.0, Bt)
        Bt.destroy()
        return M, G


#: a real eigenvalue lambda > GROWTH_TOL |lambda| is a divergence (SLEPc's forward error on
#: the rods' pencils was measured up to 2e-6 |lambda| against dense solves)
GROWTH_TOL = 1e-4


def rayleigh_frequency(K, G, M, xr, xi, omega0: float, work) -> tuple[float, float]:
    """The Rayleigh functional of the gyroscopic pencil at x = xr + i xi: the real root omega
    nearest ``omega0`` of x^H (K + i omega G - omega^2 M) x = c - beta omega - a omega^2 = 0,
    a = x^H M x, c = x^H K x, beta = 2 xr^T G xi (K, M symmetric, G skew: Q(omega) is Hermitian
    for real omega, so the root is stationary at an eigenvector: second-order accurate, and
    real exactly when the discriminant beta^2 + 4 a c >= 0; Lancaster, *Lambda-matrices and
    vibrating systems*, 1966, sec. 7). Returns (omega, discriminant / (4 a c) scale)."""
    def quad(A, u, v):
        A.mult(v, work)
        return u.dot(work)
    a = quad(M, xr, xr) + quad(M, xi, xi)
    c = quad(K, xr, xr) + quad(K, xi, xi)
    beta = 2.0 * quad(G, xr, xi)  # xr^T G xi
    disc = beta * beta + 4.0 * a * c
    if a <= 0:
        return float(omega0), 1.0
    if disc < 0:
        return float(omega0), float(disc / max(beta * beta + 4 * abs(a * c), 1e-300))
    roots = ((-beta + np.sqrt(disc)) / (2 * a), (-beta - np.sqrt(disc)) / (2 * a))
    om = min(roots, key=lambda r: abs(r - omega0))
    return float(om), float(disc / max(beta * beta + 4 * abs(a * c), 1e-300))


def inverse_iteration(K, G, M, xr, xi, omega: float, work, steps: int = 1):
    """One step (or ``steps``) of inverse iteration on the quadratic pencil at lambda = i omega:
    Q(i omega) y = Q'(i omega) x with Q(lambda) = K + lambda G + lambda^2 M and
    Q' = G + 2 lambda M, in real arithmetic as the 2n system [[A, -omega G], [omega G, A]]
    (A = K - omega^2 M) on (y_r, y_i), factorised by MUMPS; then the Rayleigh frequency of y.
    The PEP's vector carries errors of the solver's tolerance in every direction, also the
    stiff ones (a displacement rod's shear and extension, of stiffness GA/h), where they spoil
    the Rayleigh functional; one solve with the factorised pencil removes them (Rayleigh
    quotient iteration: the error then falls cubically). Returns (omega, discriminant share,
    y_r, y_i) with y normalised as x."""
    from petsc4py import PETSc

    from rodfem.numerics.linear import make_lu_ksp
    comm = K.getComm().tompi4py()
    yr, yi = xr.copy(), xi.copy()
    disc = 1.0
    for _ in range(steps):
        A = K.duplicate(copy=True)
        A.axpy(-omega * omega, M, structure=PETSc.Mat.Structure.SUBSET_NONZERO_PATTERN)
        Gp, Gm = G.duplicate(copy=True), G.duplicate(copy=True)
        Gp.scale(omega)
        Gm.scale(-omega)
        nest = PETSc.Mat().createNest([[A, Gm], [Gp, A]], comm=comm)
        Q = nest.convert("aij")
        b, y = Q.createVecs()
        # the right-hand side Q'(i omega) x = (G x_r - 2 omega M x_i) + i (G x_i + 2 omega M x_r)
        parts = []
        for u, v, sgn in ((yr, yi, -1.0), (yi, yr, 1.0)):
            G.mult(u, work)
            g = work.getArray(readonly=True).copy()
            M.mult(v, work)
            parts.append(g + sgn * 2.0 * omega * work.getArray(readonly=True))
        b.setArray(np.concatenate(parts))
        ksp = make_lu_ksp(Q, "mumps", comm)
        ksp.solve(b, y)
        n = yr.getLocalSize()
        arr = y.getArray(readonly=True)
        nrm = y.norm()
        yr, yi = yr.duplicate(), yi.duplicate()
        yr.setArray(arr[:n] / nrm)
        yi.setArray(arr[n:] / nrm)
        for obj in (ksp, Q, nest, A, Gp, Gm, b, y):
            obj.destroy()
        omega, disc = rayleigh_frequency(K, G, M, yr, yi, omega, work)
    return omega, disc, yr, yi


def gyroscopic_forms(problem) -> GyroscopicForms:
    """The problem's :class:`GyroscopicForms` (compiled on first use, then kept)."""
    forms = getattr(problem, "_gyroscopic_forms", None)
    if forms is None:
        forms = GyroscopicForms(problem)
        problem._gyroscopic_forms = forms
    return forms


@lean.dataclass(frozen=True)
class RotatingModes:
    """Rotating-frame modes about a steady state.

    Attributes:
        omega: (n,) angular frequencies (radian/time), ascending.
        frequencies_hz: omega / 2 pi (1/time).
        modes: one dict per mode, as :func:`rodfem.modal.modal_analysis` gives them (``s``,
            ``displacement``, ``rotation``, ``frequency_hz``, ``omega``, ``kind``).
        vectors: (real, imaginary) parts of each eigenvector as this rank's owned arrays of the
            model's space (for MAC tracking), or None.
        unstable: growth rates Re(lambda) > 0 found (a steady state that is not stable).
        iterations: SLEPc's restarts.
    """

    omega: np.ndarray
    frequencies_hz: np.ndarray
    modes: tuple[dict, ...]
    vectors: tuple[tuple[np.ndarray, np.ndarray], ...] | None
    unstable: tuple[float, ...] = ()
    iterations: int = 0


def rotating_modes(problem, solver, *, modes: int = 6, target: float = 0.0,
                   keep_vectors: bool = False, tol: float = 1e-10) -> RotatingModes:
    """The rotating-frame modes about the problem's current (converged, committed) state.

    Args:
        problem: a :class:`rodfem.loads.RodProblem` with a frame, at its steady state.
        solver: its Newton solver (whose Jacobian is K).
        modes: how many (each a pair +-i omega of the PEP).
        target: the PEP's real shift (0; a small value makes K + target G + target^2 M regular
            for a rod with rigid-body modes).
        keep_vectors: keep the eigenvectors' owned entries (:attr:`RotatingModes.vectors`).
    """
    from rodfem.modal import _labels
    from rodfem.stations import mass_array
    model = problem.model
    forms = gyroscopic_forms(problem)
    K = fpetsc.assemble_matrix(solver._J, bcs=solver.bcs, diagonal=1.0)
    K.assemble()
    M, G = forms.assemble(solver.bcs)
    nev = 2 * modes + 4
    found = quadratic_eigenpairs(K, G, M, nev=nev, ncv=max(2 * nev + 10, 30), target=target,
                                 which="target_magnitude", problem_type="gyroscopic",
                                 tol=tol, max_it=1000, scale="both", lu="mumps")
    # the nev nearest the target (SLEPc's order); pairs converged beyond them are far from it
    # and may be spurious (the massless fields' infinite eigenvalues, inaccurately finite)
    lams = found.values[:nev]
    scale = max(float(np.abs(lams).max(initial=0.0)), 1e-300)
    picked, unstable = [], []
    y = M.createVecLeft()
    refined = {}
    for k, lam in enumerate(lams):
        if lam.imag > 1e-9 * scale:
            om, disc, yr, yi = inverse_iteration(K, G, M, found.vectors[k],
                                                 found.vectors_imag[k], lam.imag, y)
            if disc < 0:  # no real root: a flutter pair
                unstable.append(float(lam.real))
                yr.destroy()
                yi.destroy()
            else:
                picked.append((om, k))
                refined[k] = (yr, yi)
        elif abs(lam.imag) <= 1e-9 * scale and lam.real > GROWTH_TOL * abs(lam):
            # a real positive eigenvalue: divergence (the pairs' -i omega members are skipped)
            unstable.append(float(lam.real))
    for A in (K, G):
        A.destroy()
    picked.sort()  # one of each pair +-i omega (a double frequency has two vectors)
    uniq = picked
    if unstable:
        log.warning("the steady state is not stable: growth rates %s", unstable)
    if len(uniq) < modes:
        log.warning("SLEPc (PEP) found %d of %d rotating modes", len(uniq), modes)
    uniq = uniq[:modes]
    n_own = model.W.dofmap.index_map.size_local * model.W.dofmap.index_map_bs
    f = dolfinx.fem.Function(model.W)
    n = model.V_u.dofmap.index_map.size_local
    comm = model.mesh.comm
    U, T, vecs = [], [], []
    for _, k in uniq:
        vr, vi = refined[k]
        # the phase phi that makes Re(x e^{i phi}) carry the most kinetic energy:
        # |Re|_M^2 = a cos^2 + b sin^2 - 2 c sin cos, maximal at tan 2 phi = -2c / (a - b)
        M.mult(vr, y)
        a, c = vr.dot(y), vi.dot(y)
        M.mult(vi, y)
        b = vi.dot(y)
        phi = 0.5 * np.arctan2(-2.0 * c, a - b)
        xr = vr.getArray(readonly=True)[:n_own].copy()
        xi = vi.getArray(readonly=True)[:n_own].copy()
        x = (xr + 1j * xi) * np.exp(1j * phi)
        vecs.append((x.real.copy(), x.imag.copy()))
        f.x.array[:n_own] = x.real
        f.x.scatter_forward()
        U.append(f.x.array[model.map_u].reshape(-1, 3)[:n].copy())
        T.append(f.x.array[model.map_t].reshape(-1, 3)[:n].copy())
    y.destroy()
    M.destroy()
    for yr, yi in refined.values():
        yr.destroy()
        yi.destroy()
    found.destroy()
    out = []
    if uniq:
        U, T = np.array(U), np.array(T)
        kinds = _labels(model, U, T, mass_array(problem.frame_mass))
        parts = comm.allgather((model.node_s[:n], U, T))
        s = np.concatenate([p[0] for p in parts])
        o = np.argsort(s)
        Ua = np.concatenate([p[1] for p in parts], axis=1)[:, o]
        Ta = np.concatenate([p[2] for p in parts], axis=1)[:, o]
        s = s[o].tolist()
        for j, (om, _) in enumerate(uniq):
            Uk, Tk = Ua[j], Ta[j]
            ref = Uk if np.abs(Uk).max() > 0 else Tk
            sc = ref.flat[np.argmax(np.abs(ref))] or 1.0
            out.append({"frequency_hz": float(om / (2 * np.pi)), "omega": float(om),
                        "kind": kinds[j], "s": s, "displacement": (Uk / sc).tolist(),
                        "rotation": (Tk / sc).tolist()})
    omega = np.array([om for om, _ in uniq])
    return RotatingModes(omega, omega / (2 * np.pi), tuple(out),
                         tuple(vecs) if keep_vectors else None, tuple(unstable),
                         found.iterations)
