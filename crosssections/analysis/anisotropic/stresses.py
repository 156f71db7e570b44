r"""Stress recovery of the anisotropic section analysis: strains and stresses in ply axes.

For section resultants theta0 at the origin the Saint-Venant solution (:mod:`.saint_venant`)
has the warping ``W0 = sum_k theta0_k W0_k``, ``W1 = sum_k theta0_k W1_k`` and the beam strains
``psi0 = sum_k theta0_k psi0_k``, so the strain at the section where they act is

    eps = B W0 + Bz W1 + Z psi0        (section frame, :mod:`.operators`),

turned into each cell's material axes, eps_m = K^T eps and sigma_m = K^-1 C eps with K the
Bond (stress) matrix of the cell's axes (:func:`crosssections.materials.stress_transform`), and
interpolated into discontinuous P_k vectors (Voigt 11, 22, 33, 23, 13, 12 of the ply: 1 the
fibre, 3 the ply normal). The expressions are compiled once; each load case sets the warping
and strains they read.
"""

from __future__ import annotations

from collections.abc import Mapping

from mpi4py import MPI

import dolfinx
import ufl

import numpy as np

from crosssections.analysis.anisotropic.operators import RESULTANTS, voigt_B, voigt_Bz, voigt_Z
from crosssections.analysis.anisotropic.saint_venant import UnitResultantSolutions
from crosssections.analysis.discretisation import SectionDiscretisation
from crosssections.analysis.forms import expression
from crosssections.errors import SpecError
from crosssections.lean import dataclass
from crosssections.materials import stress_transform

#: the resultants a load case names (forces n1 = V1, n2 = V2, n3 = N, moments m1 = M1,
#: m2 = M2, m3 = T about the origin)
STRESS_RESULTANTS = ("N", "V1", "V2", "M1", "M2", "T")


@dataclass(frozen=True)
class PlyStressResults:
    """Ply stresses and strains for one set of resultants (material axes of each ply).

    Attributes:
        resultants: N, V1, V2, M1, M2, T at the origin.
        extremes: "stress11_max" etc. (Voigt 11, 22, 33, 23, 13, 12 in ply axes, engineering
            shear strains) -> (value, (s1, s2) where it occurs).
        fibre_stress_by_ply: region label -> (min, max) of the fibre stress sigma_11.
    """

    resultants: dict
    extremes: dict
    fibre_stress_by_ply: dict


def warping_functions(disc: SectionDiscretisation,
                      solutions: UnitResultantSolutions) -> list[dolfinx.fem.Function]:
    """The warping W0 of the six unit resultants as Functions (three components)."""
    out = []
    for k, w in enumerate(solutions.W0):
        f = dolfinx.fem.Function(disc.V3, name=f"warping_{RESULTANTS[k]}")
        f.x.petsc_vec.array[:] = w
        f.x.scatter_forward()
        out.append(f)
    return out


def resultant_vector(resultants: Mapping[str, float]) -> tuple[dict, np.ndarray]:
    """The named resultants (missing ones zero) and theta0 in the 6x6 order."""
    unknown = set(resultants) - set(STRESS_RESULTANTS)
    if unknown:
        raise SpecError(f"unknown resultants {sorted(unknown)}; use {list(STRESS_RESULTANTS)}")
    r = {k: float(resultants.get(k, 0.0)) for k in STRESS_RESULTANTS}
    return r, np.array([r["V1"], r["V2"], r["N"], r["M1"], r["M2"], r["T"]])


class PlyStressRecovery:
    """Strains and stresses in ply axes for any resultants (see the module docstring).

    Args:
        disc: the section's discretisation (material axes and stiffness per cell).
        solutions: the unit-resultant solutions.

    Attributes:
        ply_strain, ply_stress: DG_k (6) Functions of the last load case evaluated.
    """

    def __init__(self, disc: SectionDiscretisation, solutions: UnitResultantSolutions):
        self.disc, self.solutions = disc, solutions
        self._w0 = dolfinx.fem.Function(disc.V3)
        self._w1 = dolfinx.fem.Function(disc.V3)
        self._psi = dolfinx.fem.Constant(disc.mesh, np.zeros(6))
        eps = voigt_B(self._w0) + voigt_Bz(self._w1) + voigt_Z(disc.x, self._psi)
        stiff = disc.stiffness
        T66 = stiff.C.function_space
        Ke = dolfinx.fem.Function(T66, name="strain_to_ply")
        Ks = dolfinx.fem.Function(T66, name="stress_to_ply")
        K = stress_transform(stiff.axes)
        dofs = T66.dofmap.list[:, 0]
        Ke.x.array.reshape(-1, 36)[dofs] = np.swapaxes(K, 1, 2).reshape(-1, 36)[: len(dofs)]
        Ks.x.array.reshape(-1, 36)[dofs] = np.linalg.inv(K).reshape(-1, 36)[: len(dofs)]
        W = dolfinx.fem.functionspace(disc.mesh, ("DG", disc.degree, (6,)))
        pts = W.element.interpolation_points()
        self.ply_strain = dolfinx.fem.Function(W, name="ply_strain")
        self.ply_stress = dolfinx.fem.Function(W, name="ply_stress")
        self._fields = [
            (self.ply_strain, expression(ufl.dot(Ke, eps), pts, disc.comm)),
            (self.ply_stress, expression(ufl.dot(Ks, ufl.dot(stiff.C, eps)), pts, disc.comm))]

    def evaluate(self, resultants: Mapping[str, float]) -> PlyStressResults:
        """Stresses and strains in ply (material) axes for section resultants at the origin.

        Args:
            resultants: any of N, V1, V2, M1, M2, T (the foundation's names; forces n1 = V1,
                n2 = V2, n3 = N, moments m1 = M1, m2 = M2, m3 = T about the origin).

        The fields are left in :attr:`ply_strain` and :attr:`ply_stress`.
        """
        r, th = resultant_vector(resultants)
        disc = self.disc
        comm = disc.comm
        w0, w1, psi = self.solutions.superpose(th)
        self._w0.x.petsc_vec.array[:] = w0
        self._w1.x.petsc_vec.array[:] = w1
        self._w0.x.scatter_forward()
        self._w1.x.scatter_forward()
        self._psi.value[:] = psi
        for f, e in self._fields:
            f.interpolate(e)
        f_e, f_s = self.ply_strain, self.ply_stress
        W = f_s.function_space
        nloc = W.dofmap.index_map.size_local
        xs = W.tabulate_dof_coordinates()[:nloc, :2]
        comps = ("11", "22", "33", "23", "13", "12")
        ext = {}
        for name, f in (("stress", f_s), ("strain", f_e)):
            arr = f.x.array.reshape(-1, 6)[:nloc]
            for c, comp in enumerate(comps):
                for sign, tag in ((1.0, "max"), (-1.0, "min")):
                    v = sign * arr[:, c]
                    i = int(np.argmax(v)) if nloc else 0
                    cand = (float(v[i]) if nloc else -np.inf,
                            (float(xs[i, 0]), float(xs[i, 1])) if nloc else (0.0, 0.0))
                    best = max(comm.allgather(cand), key=lambda q: q[0])
                    ext[f"{name}{comp}_{tag}"] = (sign * best[0], best[1])
        # per ply region: the extreme fibre stress
        cells_of_dof = np.repeat(np.arange(W.dofmap.list.shape[0]), W.dofmap.list.shape[1])
        dof_of = W.dofmap.list.reshape(-1)
        s11 = f_s.x.array.reshape(-1, 6)[dof_of, 0]
        tag_of = disc.cell_tags[cells_of_dof]
        own = dof_of < nloc
        per = {}
        for tag in sorted(disc.smesh.tag_material):
            sel = own & (tag_of == tag)
            lo = float(s11[sel].min()) if sel.any() else np.inf
            hi = float(s11[sel].max()) if sel.any() else -np.inf
            lo = comm.allreduce(lo, op=MPI.MIN)
            hi = comm.allreduce(hi, op=MPI.MAX)
            ridx = disc.smesh.tag_region.get(tag, -1)
            label = (disc.spec.regions[ridx].label if ridx is not None and ridx >= 0
                     else f"tag {tag}")
            per[label] = (lo, hi)
        return PlyStressResults(resultants=r, extremes=ext, fibre_stress_by_ply=per)

    def fields(self, resultants: Mapping[str, float]) -> dict[str, dolfinx.fem.Function]:
        """Copies of the ply strain and stress fields for the resultants."""
        self.evaluate(resultants)
        return {"ply_strain": self.ply_strain.copy(), "ply_stress": self.ply_stress.copy()}
