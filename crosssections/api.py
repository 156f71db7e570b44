"""The section workflow: spec -> mesh -> discretisation -> the analyses asked for.

``Section`` keeps the mesh, the discretisation (spaces, material fields, factorisations) and
every solution and result it has computed, so that several requests (results, stresses,
plots) share one mesh and one factorisation per operator and nothing is solved twice;
``analyze_spec`` is the one-call form.

Data flow. Every analysis is a function of the discretisation and of the solutions and
results it needs, passed as arguments; it returns one frozen value. :data:`STEPS` lists them
with their arguments; a request computes what it asks for and what that depends on, once, in
dependency order:

    step                from                                   computed by (crosssections.analysis.)
    weighted            -                                      weighted.compute_weighted
    torsion_solution    -                                      torsion.solve_torsion (phi)
    torsion             torsion_solution                       torsion.compute_torsion
    warping             torsion_solution                       warping.compute_warping
    flexure_solution    weighted                               shear.solve_flexure
    shear               weighted, torsion, torsion_solution,   shear.compute_shear
                        flexure_solution
    mass                weighted                               matrices.section_mass_matrix
    classical           weighted, torsion                      matrices.section_classical_matrix
    stiffness           weighted, torsion, shear               matrices.section_stiffness_matrix
    stress_recovery     weighted, torsion, shear,              stress.StressRecovery
                        torsion_solution, flexure_solution
    design              weighted                               design.compute_design
    unit_solutions      -                                      anisotropic.solve_unit_resultants
    anisotropic         unit_solutions                         anisotropic.anisotropic_properties
    ply_recovery        unit_solutions                         anisotropic.PlyStressRecovery
    design_anisotropic  anisotropic                            design.compute_design_anisotropic

The scalar solves share the discretisation's one LU factorisation, the anisotropic ones its
one Cholesky factorisation. :data:`DEPENDS` is the request-level table: which analyses a
request for one of them reports alongside (``warping`` is reported with its ``torsion``).

Error estimates (:mod:`crosssections.accuracy`): :meth:`Section.finer` is the same section
meshed at half the size, a Section of its own (its own mesh, factorisations and solutions, each
computed once), built on first use and destroyed with this one; :meth:`Section.estimate`
compares the two results, :meth:`Section.stress_estimate` the two sets of extreme stresses.
``mesh.accuracy`` runs :func:`crosssections.accuracy.refine` before the first result, and the
Section then holds the level reported.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable, Iterable, Mapping
from dataclasses import replace
from pathlib import Path
from typing import Any

from mpi4py import MPI

import dolfinx

import numpy as np

from crosssections.analysis.anisotropic import (
    PlyStressRecovery,
    PlyStressResults,
    anisotropic_properties,
    needs_anisotropic,
    solve_unit_resultants,
    warping_functions,
)
from crosssections.analysis.design import compute_design, compute_design_anisotropic
from crosssections.analysis.discretisation import SectionDiscretisation
from crosssections.analysis.matrices import (
    section_classical_matrix,
    section_mass_matrix,
    section_stiffness_matrix,
)
from crosssections.analysis.shear import compute_shear, solve_flexure
from crosssections.analysis.stress import StressRecovery, StressResults
from crosssections.analysis.torsion import compute_torsion, solve_torsion
from crosssections.analysis.warping import compute_warping
from crosssections.analysis.weighted import compute_weighted
from crosssections.checks import MeshSizeError, check_magnitudes, check_mesh_size
from crosssections.errors import SpecError
from crosssections.frame import local_resultants, results_about_origin, stresses_about_origin
from crosssections.geometry import Polygon
from crosssections.lean import dataclass
from crosssections.mesh import build_mesh, default_size
from crosssections.placement import shift_mesh, spec_offset, translated_spec
from crosssections.results import MeshInfo, SectionResults
from crosssections.spec import SectionSpec, parse_spec

log = logging.getLogger(__name__)

#: the p+1 estimate of a mesh read from a file goes up to this degree
MAX_P_DEGREE = 4


@dataclass(frozen=True)
class Step:
    """How one solution or result is computed: ``run(disc, *needs)``, or ``run(*needs)`` when
    it does not read the mesh (``on_mesh=False``)."""

    needs: tuple[str, ...]
    run: Callable[..., Any]
    on_mesh: bool = True


#: every solution and result a Section computes, with the steps it is computed from
STEPS: dict[str, Step] = {
    "weighted": Step((), compute_weighted),
    "torsion_solution": Step((), solve_torsion),
    "torsion": Step(("torsion_solution",), compute_torsion),
    "warping": Step(("torsion_solution",), compute_warping),
    "flexure_solution": Step(("weighted",), solve_flexure),
    "shear": Step(("weighted", "torsion", "torsion_solution", "flexure_solution"), compute_shear),
    "mass": Step(("weighted",), section_mass_matrix, on_mesh=False),
    "classical": Step(("weighted", "torsion"), section_classical_matrix, on_mesh=False),
    "stiffness": Step(("weighted", "torsion", "shear"), section_stiffness_matrix, on_mesh=False),
    "stress_recovery": Step(("weighted", "torsion", "shear", "torsion_solution",
                             "flexure_solution"), StressRecovery),
    "design": Step(("weighted",), compute_design),
    # the fully coupled anisotropic analysis (issue 4)
    "unit_solutions": Step((), solve_unit_resultants),
    "anisotropic": Step(("unit_solutions",), anisotropic_properties),
    "ply_recovery": Step(("unit_solutions",), PlyStressRecovery),
    "design_anisotropic": Step(("anisotropic",), compute_design_anisotropic),
}

#: analysis -> analyses a request for it reports too (the requests of ``results``)
DEPENDS = {
    "weighted": (),
    "torsion": ("weighted",),
    "shear": ("weighted", "torsion"),
    "warping": ("torsion",),
    "mass": ("weighted",),
    "classical": ("weighted", "torsion"),
    "stiffness": ("weighted", "torsion", "shear"),
    "design": ("weighted",),
}
ALL = ("weighted", "torsion", "shear", "warping", "mass", "classical", "stiffness", "design")
#: the fully coupled anisotropic analysis (issue 4): run on its own, or in place of the scalar
#: analyses when the spec needs it (:func:`needs_anisotropic`)
DEPENDS["anisotropic"] = ()


def resolve(analyses: Iterable[str] | None) -> list[str]:
    """The analyses asked for plus those reported with them, in dependency order."""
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


def _readonly(a):
    if a is None:
        return None
    a = np.array(a)
    a.setflags(write=False)
    return a


class Section:
    """A meshed section and its analyses.

    Args:
        spec: a spec dict, a path to a JSON/YAML spec, or a parsed :class:`SectionSpec`.
        comm: MPI communicator (the mesh is built on rank 0 and distributed).

    Attributes:
        spec: the parsed spec.
        smesh: its mesh.
        discretisation: the spaces, fields, measures and factorisations every analysis shares.
        anisotropic: True when the scalar Saint-Venant analyses do not apply (orthotropic or
            anisotropic materials, fibre angles, plies): the anisotropic analysis gives every
            result.
        timings: seconds per stage: mesh, and each step of :data:`STEPS` computed (its own
            time, without the steps it needs; ``anisotropic_*`` break the anisotropic chain
            down as before).
        offset: (2,) the section's own centre when it lies far from the origin
            (:mod:`crosssections.frame`): the mesh and the discretisation are then about it,
            and :meth:`results` and :meth:`stresses` move everything back to the origin;
            (0, 0) otherwise.
        force: build a mesh even when its size estimate exceeds this machine's memory
            (:func:`crosssections.checks.check_mesh_size`).
        measured: (cells, size) of a mesh of the same section already made (the finer meshes
            of the error estimate): the size check scales that count instead of estimating.
    """

    def __init__(self, spec: SectionSpec | Mapping[str, Any] | str | Path,
                 comm: MPI.Comm | None = None, *, force: bool = False,
                 measured: tuple[int, float] | None = None):
        comm = MPI.COMM_WORLD if comm is None else comm
        self.timings: dict[str, float] = {}
        t0 = time.perf_counter()
        self.spec = spec if isinstance(spec, SectionSpec) else parse_spec(spec)
        self.anisotropic = needs_anisotropic(self.spec)
        local, self.offset = self.spec, spec_offset(self.spec)
        if self.spec.mesh.file is None:
            b = np.array([r.shape.bbox() for r in self.spec.regions])
            check_magnitudes(self.spec.materials, max(self.spec.characteristic_length(),
                                                      float(np.abs(b).max())))
            check_mesh_size(self.spec, self.spec.mesh.size or default_size(self.spec),
                            anisotropic=self.anisotropic, force=force, ranks=comm.size,
                            measured=measured)
        if np.any(self.offset):
            local = translated_spec(self.spec, -self.offset)
        if comm.rank == 0:
            log.info("meshing%s", "" if self.spec.mesh.file is None else
                     f" (reading {self.spec.mesh.file})")
        self.smesh = build_mesh(local, comm)
        if self.spec.mesh.file is not None:
            self.offset = shift_mesh(self.smesh)
            check_magnitudes(self.spec.materials, _mesh_extent(self.smesh))
        if np.any(self.offset) and comm.rank == 0:
            log.info("the section lies far from the origin: analysed about its own centre "
                     "(%.9g, %.9g), reported about the origin", *self.offset)
        self.timings["mesh"] = time.perf_counter() - t0
        if comm.rank == 0:
            log.info("mesh: %s cells in %.2f s", f"{self.smesh.num_cells_global():,}",
                     self.timings["mesh"])
        from crosssections.clikit import compiling
        compiling()
        self._local = local
        self.discretisation = SectionDiscretisation(local, self.smesh)
        self._solved: dict[str, Any] = {}
        self.force = force
        self._finer: Section | None = None
        self._estimate: dict[str, Any] | None = None
        self._accuracy: dict[str, Any] | None = None

    # -- error estimates and accuracy on demand (crosssections.accuracy) ----------------------
    @property
    def mesh_size(self) -> float | None:
        """The size of a generated mesh (the spec's or the default); None for a read mesh."""
        if self.spec.mesh.file is not None:
            return self.spec.mesh.size
        return float(self.spec.mesh.size or default_size(self.spec))

    @property
    def estimable(self) -> bool:
        """The spec asks for the error estimate, and there is a finer solution to compare with:
        a generated mesh (h/2), or a mesh read from a file below degree 4 (p+1)."""
        if not self.spec.mesh.error_estimate:
            return False
        return self.spec.mesh.file is None or self.discretisation.degree < MAX_P_DEGREE

    def with_size(self, size: float) -> Section:
        """The same section meshed at another size (a new mesh and discretisation; no estimate
        of its own unless asked)."""
        from crosssections.accuracy import with_mesh_size

        spec = with_mesh_size(self.spec, size)
        h = self.mesh_size
        measured = (self.smesh.num_cells_global(), h) if self.estimable and h else None
        return Section(spec, self.comm, force=self.force, measured=measured)

    def finer(self) -> Section:
        """The h/2 section of the error estimate (built on first use and kept; destroyed with
        this one)."""
        if self._finer is None and self.spec.mesh.file is not None:
            # a mesh read from a file is its own geometry: degree p + 1 on it (p+1)
            p = self.discretisation.degree
            if p >= MAX_P_DEGREE:
                raise SpecError(f"mesh.file: a degree-{p} analysis of a mesh read from a file "
                                "has no error estimate (p+1 goes up to degree "
                                f"{MAX_P_DEGREE}); give mesh.degree {MAX_P_DEGREE - 1} or "
                                "less, or mesh.error_estimate: false")
            spec = replace(self.spec, mesh=replace(self.spec.mesh, degree=p + 1))
            self._finer = Section(spec, self.comm, force=self.force)
        if self._finer is None:
            size = self.mesh_size
            assert size is not None
            # gmsh may mesh finer than asked (a small section, a short edge, a tight curve):
            # then half the asked size is barely finer and Richardson's factor, which needs a
            # real refinement, would be wrong (a 1x2 rectangle at size 0.4 has 112 cells, at
            # 0.2 128). Halve again until the cells at least double (rho >= sqrt 2), at most
            # four times.
            cells = self.smesh.num_cells_global()
            fine = self.with_size(0.5 * size)
            for _ in range(3):
                if fine.smesh.num_cells_global() >= 2 * cells:
                    break
                size *= 0.5
                fine.destroy()
                fine = self.with_size(0.5 * size)
            self._finer = fine
        return self._finer

    def detach_finer(self) -> Section:
        """The h/2 section, no longer destroyed with this one (the accuracy loop's next level)."""
        f = self.finer()
        self._finer = None
        return f

    def estimate(self, analyses: Iterable[str] | None = None) -> dict[str, Any]:
        """The ``error_estimate`` of :meth:`results` (:func:`crosssections.accuracy.estimate`):
        the h/2 section solves the same analyses; kept for later requests of the same set."""
        from crosssections.accuracy import estimate

        key = tuple(sorted(resolve(analyses)))
        if self._estimate is not None and self._estimate.get("_analyses") == key:
            return self._estimate
        own = self.results(analyses, estimate=False).to_dict()
        t0 = time.perf_counter()
        try:
            finer = self.finer()
        except MeshSizeError as e:
            if self.comm.rank == 0:
                log.warning("no error estimate: the h/2 mesh would not fit in memory")
            self._estimate = {"max": None, "method": "h/2", "time": 0.0, "_analyses": key,
                              "note": f"not estimated: the h/2 mesh would not fit in memory "
                                      f"({e}); mesh.error_estimate: false skips the estimate"}
            return self._estimate
        fine = finer.results(analyses, estimate=False).to_dict()
        seconds = time.perf_counter() - t0
        from crosssections.accuracy import METHOD, P_METHOD

        read = self.spec.mesh.file is not None  # its cells are the geometry: exact integrals
        exact = read or all(isinstance(r.shape, Polygon) for r in self.spec.regions)
        length = _mesh_extent(self.smesh) if read else self.spec.characteristic_length()
        est = estimate(own, fine, degree=self.discretisation.degree,
                       length=length, exact_geometry=exact,
                       anisotropic=self.anisotropic,
                       seconds=seconds, method=P_METHOD if read else METHOD)
        self.timings["error_estimate"] = seconds
        self._estimate = {**est, "_analyses": key}
        return self._estimate

    def stress_estimate(self, resultants: Mapping[str, float]) -> float | None:
        """The relative error estimate of the extremes of :meth:`stresses` (h/2, as
        :meth:`estimate`); None without an estimate."""
        if not self.estimable:
            return None
        from crosssections.accuracy import size_ratio, stress_estimate
        from crosssections.results import _jsonable

        try:
            fine = self.finer()
        except MeshSizeError:
            return None
        rho = None if self.spec.mesh.file is not None else size_ratio(
            self.smesh.num_cells_global(), fine.smesh.num_cells_global())
        return stress_estimate(_jsonable(self.stresses(resultants)),
                               _jsonable(fine.stresses(resultants)),
                               degree=self.discretisation.degree, rho=rho)

    def adopt(self, other: Section) -> None:
        """Take the mesh, discretisation, solutions and h/2 section of ``other`` (the accuracy
        loop's reported level), freeing this one's."""
        self.discretisation.destroy()
        if self._finer is not None and self._finer is not other:
            self._finer.destroy()
        for k in ("spec", "_local", "offset", "smesh", "discretisation", "_solved", "_finer",
                  "_estimate"):
            setattr(self, k, getattr(other, k))
        self.timings = {**other.timings, "mesh": other.timings.get("mesh", 0.0)}

    @property
    def comm(self) -> MPI.Comm:
        return self.discretisation.comm

    def mesh_info(self) -> MeshInfo:
        size = self.spec.mesh.size if self.spec.mesh.file else (
            self.spec.mesh.size or default_size(self.spec))
        disc = self.discretisation
        if self.anisotropic:  # three warping components
            dofs = disc.V3.dofmap.index_map.size_global * 3
        else:
            dofs = disc.V.dofmap.index_map.size_global
        return MeshInfo(cells=self.smesh.num_cells_global(),
                        dofs=dofs, degree=disc.degree,
                        geometry_order=self.smesh.geometry_order, size=size,
                        ranks=self.comm.size, parts=self.smesh.num_parts,
                        mesher="file" if self.spec.mesh.file else self.spec.mesh.mesher)

    def compute(self, name: str) -> Any:
        """The solution or result ``name`` of :data:`STEPS`, with what it needs first; each is
        computed once and kept."""
        if name in self._solved:
            return self._solved[name]
        if name not in STEPS:
            raise SpecError(f"unknown step {name!r}; choose from {list(STEPS)}")
        step = STEPS[name]
        args = [self.compute(n) for n in step.needs]
        t0 = time.perf_counter()
        value = step.run(self.discretisation, *args) if step.on_mesh else step.run(*args)
        self.timings[name] = time.perf_counter() - t0
        if name == "anisotropic":
            self.timings.update({f"anisotropic_{k}": v for k, v in value.timings.items()})
        if self.comm.rank == 0:
            log.info("%s: %.3f s", name, self.timings[name])
        self._solved[name] = value
        return value

    def results(self, analyses: Iterable[str] | None = None, *,
                estimate: bool | None = None,
                resultants: Mapping[str, float] | None = None) -> SectionResults:
        """Run the analyses asked for (None: all) and what they need; skip the rest. The
        results hold every analysis this section has run so far.

        With ``mesh.accuracy`` the mesh is first refined until the error estimate is below it
        (:func:`crosssections.accuracy.refine`; the section then holds the finer mesh; with
        ``resultants``, the estimate of the stresses under them is part of the criterion); the
        results carry ``error_estimate`` (h/2, :mod:`crosssections.accuracy`) unless
        ``estimate`` is False or the spec's ``mesh.error_estimate`` is false (default: the
        spec's; a mesh read from a file is estimated at degree p + 1 on the same mesh).

        For a spec that needs the anisotropic analysis every request is answered by it: the
        6x6, 4x4 and mass matrices and the contract scalars (see
        :class:`~crosssections.analysis.anisotropic.AnisotropicProperties`).
        """
        if estimate is None:
            estimate = self.spec.mesh.error_estimate
        if estimate and self.spec.mesh.accuracy is not None and self._accuracy is None:
            from crosssections.accuracy import refine

            self._accuracy = refine(self, analyses, self.spec.mesh.accuracy, resultants)
        if not estimate:
            return self._results(analyses)
        if not self.estimable:  # a degree-4 analysis of a mesh read from a file
            if self.comm.rank == 0:
                log.info("no error estimate: a degree-%d analysis of a mesh read from a file "
                         "has no p+1", self.discretisation.degree)
            return self._results(analyses)
        est = {k: v for k, v in self.estimate(analyses).items() if k != "_analyses"}
        return replace(self._results(analyses), error_estimate=est, accuracy=self._accuracy)

    def _results(self, analyses: Iterable[str] | None) -> SectionResults:
        want = list(resolve(analyses))
        if analyses is not None and "anisotropic" in analyses:
            want.append("anisotropic")
        if self.anisotropic:
            want = ["anisotropic"] + (["design_anisotropic"] if "design" in want else [])
        for a in want:
            self.compute(a)
        d = self._solved
        if np.any(self.offset):
            d = {**d, **results_about_origin(d, self.offset)}
        an = d.get("anisotropic")
        name = self.spec.name or (Path(self.spec.source).stem if self.spec.source else "")
        common = dict(name=name, mesh=self.mesh_info(), timings=dict(self.timings),
                      units=self.spec.units, drawing=self.drawing())
        if self.anisotropic:
            assert an is not None  # computed above
            return SectionResults(
                anisotropic=an, stiffness_matrix=an.stiffness_matrix,
                classical_stiffness_matrix=an.classical_stiffness_matrix,
                mass_matrix=an.mass_matrix, design=d.get("design_anisotropic"), **common)
        return SectionResults(
            weighted=d.get("weighted"), torsion=d.get("torsion"), shear=d.get("shear"),
            warping=d.get("warping"), design=d.get("design"),
            stiffness_matrix=_readonly(d.get(
                "stiffness", None if an is None else an.stiffness_matrix)),
            classical_stiffness_matrix=_readonly(d.get(
                "classical", None if an is None else an.classical_stiffness_matrix)),
            mass_matrix=_readonly(d.get("mass", None if an is None else an.mass_matrix)),
            anisotropic=an, **common)

    def drawing(self):
        """What a picture of the section needs, on rank 0 (None elsewhere): the gathered cells,
        their materials and the offset to the spec's axes (:class:`crosssections.pictures.
        SectionDrawing`). Collective on first use."""
        from crosssections.pictures import SectionDrawing

        g = self.discretisation.gathered
        if g is None:
            return None
        return SectionDrawing(cells=g, tag_material=dict(self.smesh.tag_material),
                              materials=tuple(self.spec.materials), offset=self.offset,
                              name=self.spec.name or (Path(self.spec.source).stem
                                                      if self.spec.source else ""),
                              units=self.spec.units)

    def stresses(self, resultants: Mapping[str, float]) -> StressResults | PlyStressResults:
        """Extreme stresses for resultants (N, V1, V2, M1, M2, T) at the origin.

        For sections that need the anisotropic analysis: the stresses and strains in ply axes
        (:meth:`~crosssections.analysis.anisotropic.PlyStressRecovery.evaluate`).
        """
        local = local_resultants(resultants, self.offset)
        if self.anisotropic:
            res = self.compute("ply_recovery").evaluate(local)
        else:
            res = self.compute("stress_recovery").evaluate(local)
        return stresses_about_origin(res, self.offset, resultants)

    def stress_fields(self, resultants: Mapping[str, float]) -> dict[str, dolfinx.fem.Function]:
        """The stress fields for resultants at the origin (copies): ``sigma33``, ``tau``
        (|tau|), ``von_mises``; for anisotropic sections ``ply_strain``, ``ply_stress`` (Voigt
        in ply axes)."""
        local = local_resultants(resultants, self.offset)
        if self.anisotropic:
            return self.compute("ply_recovery").fields(local)
        return self.compute("stress_recovery").fields(local)

    def warping_function(self) -> dolfinx.fem.Function:
        """The Saint-Venant warping function phi of the scalar torsion analysis."""
        return self.compute("torsion_solution")

    def anisotropic_warping(self) -> list[dolfinx.fem.Function]:
        """The three-component warping of the six unit resultants (anisotropic analysis)."""
        return warping_functions(self.discretisation, self.compute("unit_solutions"))

    def destroy(self) -> None:
        """Free the PETSc objects (collective)."""
        finer = getattr(self, "_finer", None)
        if finer is not None:
            finer.destroy()
            self._finer = None
        self.discretisation.destroy()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.destroy()


def _mesh_extent(smesh) -> float:
    """The largest extent of a mesh (all ranks)."""
    x = smesh.mesh.geometry.x[:, :2]
    comm = smesh.mesh.comm
    lo = comm.allreduce(x.min(axis=0) if len(x) else np.full(2, np.inf), op=MPI.MIN)
    hi = comm.allreduce(x.max(axis=0) if len(x) else np.full(2, -np.inf), op=MPI.MAX)
    return float(np.max(hi - lo))


def analyze_spec(spec: SectionSpec | Mapping[str, Any] | str | Path, *,
                 analyses: Iterable[str] | None = None,
                 comm: MPI.Comm | None = None, force: bool = False,
                 estimate: bool | None = None) -> SectionResults:
    """Mesh a section spec and run the analyses asked for (None: all).

    Analyses: ``weighted`` (A, EA, centroids, EI, principal axes, mass), ``torsion`` (GJ, J),
    ``shear`` (shear centre, shear stiffness), ``warping`` (warping constant), ``mass`` (6x6 mass
    matrix), ``classical`` (4x4 stiffness, rigid shear), ``stiffness`` (6x6 stiffness).
    ``estimate``: the error estimate (:meth:`Section.results`; default: the spec's
    ``mesh.error_estimate``).
    """
    with Section(spec, comm, force=force) as s:
        return s.results(analyses, estimate=estimate)
