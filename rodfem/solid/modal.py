"""Natural frequencies and mode shapes of the clamped solid (SLEPc, shift-invert).

Small vibrations about the reference state: K phi = omega^2 M phi with the linear-elastic
stiffness K (the regions' Voigt C, whatever the static law) and the consistent mass
``M = sum_r int rho_r phi . psi dX``; the generalized symmetric-definite problem (GHEP) is solved
by Krylov-Schur with shift-and-invert about ``shift``
(:func:`rodfem.numerics.eigen.generalized_eigenpairs` with MUMPS LU, multifrontal for 3D fill-in,
and BLAS threads kept). Clamped dofs have a unit
diagonal in K and zero in M, so their eigenvalues are infinite and never found near the shift.

Mode shapes are reported at the stations as the face's mean displacement and best-fit
infinitesimal rotation (mass-normalised modes: phi^T M phi = 1), with a label from the
dominant part of the stations' kinetic-energy-like measure: ``A |u . D_i|^2`` for translation
along D1/D2/D3 (``bending_about_d2``, ``bending_about_d1``, ``axial``) and ``I_p |theta . D3|^2``
for ``torsion``.
"""

from __future__ import annotations

import logging
import time

import dolfinx
import dolfinx.fem.petsc as fem_petsc
import ufl

import numpy as np

from crosssections.lean import dataclass
from rodfem.numerics.eigen import generalized_eigenpairs
from rodfem.solid.errors import SolidConvergenceError, SolidInputError
from rodfem.solid.laws import LinearElastic

__all__ = ["ModalResult", "modal_analysis"]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class ModalResult:
    """Natural frequencies (ascending) and station mode shapes.

    Attributes:
        frequencies_hz: (n,) natural frequencies f = omega / (2 pi) (1/time units).
        eigenvalues: (n,) omega^2.
        modes: per mode a dict: ``frequency_hz``, ``kind``, ``centerline_displacement`` (stations
            x 3), ``centerline_rotation`` (stations x 3, rotation vectors), ``stations`` (s).
        shapes: the mode shapes as dolfinx Functions (mass-normalised).
        wall_time: seconds.
    """

    frequencies_hz: np.ndarray
    eigenvalues: np.ndarray
    modes: list[dict]
    shapes: list[dolfinx.fem.Function]
    wall_time: float


def _kind(st, ubar, theta) -> str:
    D = st.frame
    parts = {
        "bending_about_d2": float(np.sum(st.area * np.einsum("ki,ki->k", ubar, D[:, :, 0]) ** 2)),
        "bending_about_d1": float(np.sum(st.area * np.einsum("ki,ki->k", ubar, D[:, :, 1]) ** 2)),
        "axial": float(np.sum(st.area * np.einsum("ki,ki->k", ubar, D[:, :, 2]) ** 2)),
        "torsion": float(np.sum(np.trace(st.second_moment, axis1=1, axis2=2)
                                * np.einsum("ki,ki->k", theta, D[:, :, 2]) ** 2)),
    }
    return max(parts, key=parts.get)


def modal_analysis(model, n_modes: int = 6, *, shift: float = 0.0, tol: float = 1e-10,
                   max_it: int = 500) -> ModalResult:
    """Lowest natural frequencies of the clamped solid of ``model`` (a :class:`SolidModel`).

    Args:
        model: the solid (its clamps are the boundary conditions; loads are ignored).
        n_modes: number of modes wanted.
        shift: shift-invert target omega^2 (0: the lowest modes).
        tol, max_it: SLEPc tolerances.
    """
    t0 = time.perf_counter()
    if n_modes < 1:
        raise SolidInputError(f"analysis.modes must be a positive integer, got {n_modes}")
    if model._mean_clamp is not None:
        raise SolidInputError("modal analysis needs full clamps (solid.clamp: full); a mean clamp "
                              "is a statics device")
    if any(not m.rho > 0 for m in model.materials.values()):
        raise SolidInputError("modal analysis needs a positive density rho in every material")
    V = model.V
    u, v = ufl.TrialFunction(V), ufl.TestFunction(V)
    w = dolfinx.fem.Function(V)
    law = LinearElastic()
    dxk = ufl.Measure("dx", model.mesh, subdomain_data=model.solid.cell_tags,
                      metadata={"quadrature_degree": law.quadrature_degree(model.degree)})
    dxm = ufl.Measure("dx", model.mesh, subdomain_data=model.solid.cell_tags,
                      metadata={"quadrature_degree": 2 * model.degree})
    energy = sum(law.energy(w, m) * dxk(r + 1) for r, m in model._region.items())
    k_form = dolfinx.fem.form(ufl.derivative(ufl.derivative(energy, w, v), w, u))
    m_form = dolfinx.fem.form(sum(m.rho * ufl.dot(u, v) * dxm(r + 1)
                                  for r, m in model._region.items()))
    bcs = model.forms()["bcs"]
    A = fem_petsc.assemble_matrix(k_form, bcs=bcs, diagonal=1.0)
    A.assemble()
    B = fem_petsc.assemble_matrix(m_form, bcs=bcs, diagonal=0.0)
    B.assemble()

    found = generalized_eigenpairs(A, B, nev=n_modes, target=shift, which="target_real",
                                   hermitian=True, lu="mumps", tol=tol, max_it=max_it,
                                   serial_blas=False)
    nconv = found.converged
    if nconv < n_modes:
        found.destroy(), A.destroy(), B.destroy()
        raise SolidConvergenceError(
            f"SLEPc found {nconv} of {n_modes} modes", {"converged_modes": nconv})
    vals, shapes = [], []
    tmp = A.createVecRight()
    for i, (lam, vr) in enumerate(zip(found.values, found.vectors, strict=True)):
        B.mult(vr, tmp)
        norm = np.sqrt(vr.dot(tmp))
        f = dolfinx.fem.Function(V, name=f"mode_{i}")
        vr.copy(f.x.petsc_vec)
        f.x.petsc_vec.scale(1.0 / norm)
        f.x.scatter_forward()
        vals.append(lam.real)
        shapes.append(f)
    order = np.argsort(vals)[:n_modes]
    vals = np.array(vals)[order]
    shapes = [shapes[i] for i in order]
    found.destroy()
    for obj in (tmp, A, B):
        obj.destroy()
    freqs = np.sqrt(np.maximum(vals, 0.0)) / (2 * np.pi)
    modes = []
    stn = model.stations
    for f_hz, shape in zip(freqs, shapes, strict=True):
        ubar, theta = stn.linear_kinematics(shape)
        modes.append({"frequency_hz": float(f_hz), "kind": _kind(stn, ubar, theta),
                      "stations": stn.s.tolist(), "centerline_displacement": ubar.tolist(),
                      "centerline_rotation": theta.tolist()})
    log.info("modal: %s Hz", freqs)
    return ModalResult(freqs, vals, modes, shapes, time.perf_counter() - t0)
