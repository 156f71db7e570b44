"""The section workflow: spec -> mesh -> model -> the analyses asked for.

``Section`` keeps the mesh and the model so that several requests (results, stresses, plots)
share one mesh and one factorisation; ``analyze_spec`` is the one-call form.
"""

from __future__ import annotations

import logging
import time
from pathlib import Path
from typing import Any, Iterable, Mapping

import numpy as np
from mpi4py import MPI

from crosssections.analysis import matrices
from crosssections.analysis.model import SectionModel
from crosssections.analysis.shear import compute_shear
from crosssections.analysis.stress import StressResults, compute_stresses
from crosssections.analysis.torsion import compute_torsion
from crosssections.analysis.warping import compute_warping
from crosssections.analysis.weighted import compute_weighted
from crosssections.errors import SpecError
from crosssections.mesh import build_mesh, default_size
from crosssections.results import MeshInfo, SectionResults
from crosssections.spec import SectionSpec, parse_spec

log = logging.getLogger(__name__)

#: analysis -> analyses it needs first
DEPENDS = {
    "weighted": (),
    "torsion": ("weighted",),
    "shear": ("weighted", "torsion"),
    "warping": ("torsion",),
    "mass": ("weighted",),
    "classical": ("weighted", "torsion"),
    "stiffness": ("weighted", "torsion", "shear"),
}
ALL = ("weighted", "torsion", "shear", "warping", "mass", "classical", "stiffness")
#: the fully coupled anisotropic analysis (issue 4): run on its own, or in place of the scalar
#: analyses when the spec needs it (:func:`needs_anisotropic`)
DEPENDS["anisotropic"] = ()


def resolve(analyses: Iterable[str] | None) -> list[str]:
    """The analyses asked for plus what they need, in dependency order."""
    want = set(ALL if analyses is None else analyses)
    unknown = want - set(DEPENDS)
    if unknown:
        raise SpecError(f"unknown analyses {sorted(unknown)}; choose from {list(ALL)}")
    todo: set[str] = set()

    def add(a):
        for d in DEPENDS[a]:
            add(d)
        todo.add(a)

    for a in want:
        add(a)
    return [a for a in ALL if a in todo]


class Section:
    """A meshed section and its analyses.

    Args:
        spec: a spec dict, a path to a JSON/YAML spec, or a parsed :class:`SectionSpec`.
        comm: MPI communicator (the mesh is built on rank 0 and distributed).
    """

    def __init__(self, spec: SectionSpec | Mapping[str, Any] | str | Path,
                 comm: MPI.Comm | None = None):
        comm = MPI.COMM_WORLD if comm is None else comm
        self.timings: dict[str, float] = {}
        t0 = time.perf_counter()
        self.spec = spec if isinstance(spec, SectionSpec) else parse_spec(spec)
        self.smesh = build_mesh(self.spec, comm)
        self.timings["mesh"] = time.perf_counter() - t0
        self.model = SectionModel(self.spec, self.smesh)
        self._done: dict[str, Any] = {}
        from crosssections.analysis.anisotropic import needs_anisotropic

        #: True when the scalar Saint-Venant analyses do not apply (orthotropic or anisotropic
        #: materials, fibre angles, plies): the anisotropic analysis gives every result
        self.anisotropic = needs_anisotropic(self.spec)
        self._aniso = None

    def anisotropic_section(self):
        """The anisotropic section problem on this mesh (made once, shared by every request)."""
        if self._aniso is None:
            from crosssections.analysis.anisotropic import AnisotropicSection

            self._aniso = AnisotropicSection(self.spec, self.smesh, degree=self.model.degree)
        return self._aniso

    @property
    def comm(self) -> MPI.Comm:
        return self.model.comm

    def mesh_info(self) -> MeshInfo:
        size = self.spec.mesh.size if self.spec.mesh.file else (
            self.spec.mesh.size or default_size(self.spec))
        dofs = self.model.V.dofmap.index_map.size_global
        if self.anisotropic:
            dofs *= 3  # three warping components
        return MeshInfo(cells=self.smesh.num_cells_global(),
                        dofs=dofs, degree=self.model.degree,
                        geometry_order=self.smesh.geometry_order, size=size,
                        ranks=self.comm.size, parts=self.smesh.num_parts)

    def _run(self, name: str):
        if name in self._done:
            return self._done[name]
        t0 = time.perf_counter()
        m, d = self.model, self._done
        if name == "anisotropic":
            r = self.anisotropic_section().properties()
            self.timings.update({f"anisotropic_{k}": v for k, v in r.timings.items()})
        elif name == "weighted":
            r = compute_weighted(m)
        elif name == "torsion":
            r = compute_torsion(m)
        elif name == "shear":
            r = compute_shear(m, d["weighted"], d["torsion"])
        elif name == "warping":
            r = compute_warping(m)
        elif name == "mass":
            w = d["weighted"]
            r = matrices.mass_matrix(m=w.mass_per_length, mass_centroid=w.mass_centroid,
                                     mass_inertia=w.mass_inertia)
        elif name == "classical":
            w, t = d["weighted"], d["torsion"]
            r = matrices.classical_stiffness_matrix(EA=w.EA, EI=w.EI, GJ=t.GJ,
                                                    elastic_centroid=w.elastic_centroid)
        elif name == "stiffness":
            w, t, s = d["weighted"], d["torsion"], d["shear"]
            r = matrices.stiffness_matrix(EA=w.EA, EI=w.EI, GJ=t.GJ,
                                          elastic_centroid=w.elastic_centroid,
                                          shear_center=s.shear_center,
                                          shear_flexibility=s.shear_flexibility)
        else:  # pragma: no cover - resolve() rejects unknown names
            raise SpecError(name)
        self.timings[name] = time.perf_counter() - t0
        d[name] = r
        return r

    def results(self, analyses: Iterable[str] | None = None) -> SectionResults:
        """Run the analyses asked for (None: all) and what they need; skip the rest.

        For a spec that needs the anisotropic analysis every request is answered by it: the
        6x6, 4x4 and mass matrices and the contract scalars (see
        :class:`~crosssections.analysis.anisotropic.AnisotropicProperties`).
        """
        want = list(resolve(analyses))
        if analyses is not None and "anisotropic" in analyses:
            want.append("anisotropic")
        if self.anisotropic:
            want = ["anisotropic"]
        for a in want:
            self._run(a)
        d = self._done
        an = d.get("anisotropic")
        if self.anisotropic:
            return SectionResults(
                name=self.spec.name or (Path(self.spec.source).stem if self.spec.source else ""),
                mesh=self.mesh_info(), anisotropic=an, stiffness_matrix=an.stiffness_matrix,
                classical_stiffness_matrix=an.classical_stiffness_matrix,
                mass_matrix=an.mass_matrix, timings=dict(self.timings))

        def ro(a):
            if a is None:
                return None
            a = np.array(a)
            a.setflags(write=False)
            return a

        return SectionResults(
            name=self.spec.name or (Path(self.spec.source).stem if self.spec.source else ""),
            mesh=self.mesh_info(), weighted=d.get("weighted"), torsion=d.get("torsion"),
            shear=d.get("shear"), warping=d.get("warping"),
            stiffness_matrix=ro(d.get("stiffness", None if an is None else an.stiffness_matrix)),
            classical_stiffness_matrix=ro(d.get(
                "classical", None if an is None else an.classical_stiffness_matrix)),
            mass_matrix=ro(d.get("mass", None if an is None else an.mass_matrix)),
            timings=dict(self.timings), anisotropic=an,
        )

    def stresses(self, resultants: Mapping[str, float]) -> StressResults:
        """Extreme stresses for resultants (N, V1, V2, M1, M2, T) at the origin.

        For sections that need the anisotropic analysis: the stresses and strains in ply axes
        (:meth:`~crosssections.analysis.anisotropic.AnisotropicSection.ply_stresses`).
        """
        if self.anisotropic:
            return self.anisotropic_section().ply_stresses(resultants)
        for a in resolve(["shear"]):
            self._run(a)
        d = self._done
        return compute_stresses(self.model, d["weighted"], d["torsion"], d["shear"],
                                dict(resultants))

    def destroy(self) -> None:
        self.model.destroy()
        if self._aniso is not None:
            self._aniso.destroy()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.destroy()


def analyze_spec(spec: SectionSpec | Mapping[str, Any] | str | Path, *,
                 analyses: Iterable[str] | None = None, comm: MPI.Comm | None = None) -> SectionResults:
    """Mesh a section spec and run the analyses asked for (None: all).

    Analyses: ``weighted`` (A, EA, centroids, EI, principal axes, mass), ``torsion`` (GJ, J),
    ``shear`` (shear centre, shear stiffness), ``warping`` (warping constant), ``mass`` (6x6 mass
    matrix), ``classical`` (4x4 stiffness, rigid shear), ``stiffness`` (6x6 stiffness).
    """
    with Section(spec, comm) as s:
        return s.results(analyses)
