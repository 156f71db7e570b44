"""Sections that vary along the rod: 6x6 stiffness and mass tables interpolated in arc length.

A scene's ``section: {stations: [{s, spec | file | stiffness, mass}, ...]}`` gives the section at
a few arc lengths s_0 = 0 < s_1 < ... < s_n = L (each spec solved once,
:func:`rodfem.sections.resolve_section`); between stations the 6x6 matrices are interpolated
linearly in s, entry by entry,

    K(s) = (1 - t) K_k + t K_{k+1},   M(s) likewise,   t = (s - s_k) / (s_{k+1} - s_k),

which keeps both symmetric and positive (semi-)definite (a convex combination), and is what
BeamDyn does between its blade-file stations (OpenFAST BeamDyn user documentation, "Blade Input
File": linear interpolation of the sectional matrices along the reference axis). The rod's
energy psi = 1/2 g^T K(s) g (source 001 (6.28)) and kinetic energy 1/2 [V; W]^T M(s) [V; W]
read the tables at the quadrature points, where they are stored as quadrature functions
(values at the points, never interpolated from nodes): the same forms serve a uniform rod (a
Constant) and a varying one (a Function).

| field        | space                      | meaning                                       |
|--------------|----------------------------|-----------------------------------------------|
| ``K``        | quadrature, 6x6, degree q  | stiffness at the point's arc length           |
| ``A^-1, C, B``| quadrature, 3x3 each      | blocks of K for the mixed Cosserat form       |
| ``M``        | quadrature, 6x6            | mass matrix (v1, v2, v3, w1, w2, w3)          |
"""

from __future__ import annotations

import weakref
from typing import Any

import basix.ufl
import dolfinx
import ufl

import numpy as np

from crosssections import lean
from rodfem.errors import SectionError
from rodfem.laws import ConstitutiveLaw, check_stiffness

__all__ = ["StationTable", "StationLaw", "matrix_field", "mass_ufl", "mass_array"]


@lean.dataclass(frozen=True)
class StationTable:
    """6x6 matrices at increasing arc lengths, interpolated linearly between them.

    Attributes:
        s: (n,) arc lengths, strictly increasing (length unit).
        values: (n, 6, 6) the matrices there.
    """

    s: np.ndarray
    values: np.ndarray

    def __post_init__(self):
        s = np.asarray(self.s, dtype=float).reshape(-1)
        v = np.asarray(self.values, dtype=float)
        if v.shape != (s.size, 6, 6):
            raise SectionError(f"a station table needs one 6x6 per station, got {v.shape}")
        if s.size < 2 or np.any(np.diff(s) <= 0):
            raise SectionError(f"section.stations: the arc lengths must increase strictly, got "
                               f"{s.tolist()}")
        object.__setattr__(self, "s", s)
        object.__setattr__(self, "values", v)

    def at(self, s) -> np.ndarray:
        """The interpolated matrices at arc lengths s: (m, 6, 6) (constant beyond the ends)."""
        s = np.clip(np.asarray(s, dtype=float).reshape(-1), self.s[0], self.s[-1])
        k = np.clip(np.searchsorted(self.s, s, side="right") - 1, 0, self.s.size - 2)
        t = (s - self.s[k]) / (self.s[k + 1] - self.s[k])
        return (1 - t)[:, None, None] * self.values[k] + t[:, None, None] * self.values[k + 1]

    def mean(self) -> np.ndarray:
        """The length-weighted mean matrix (trapezoidal rule: exact for the linear table)."""
        ds = np.diff(self.s)
        mid = 0.5 * (self.values[:-1] + self.values[1:])
        return np.einsum("k,kij->ij", ds, mid) / ds.sum()


def matrix_field(state, table: StationTable, name: str = "K"):
    """The table at the quadrature points of a :class:`rodfem.state.RodState`: a quadrature
    Function of shape (6, 6)."""
    V = dolfinx.fem.functionspace(state.mesh, basix.ufl.quadrature_element(
        "interval", (6, 6), degree=state.qdeg, scheme="default"))
    f = dolfinx.fem.Function(V, name=name)
    f.x.array[:] = table.at(state.s_q).reshape(-1)
    return f


def _block_field(state, values: np.ndarray, name: str):
    V = dolfinx.fem.functionspace(state.mesh, basix.ufl.quadrature_element(
        "interval", (3, 3), degree=state.qdeg, scheme="default"))
    f = dolfinx.fem.Function(V, name=name)
    f.x.array[:] = np.ascontiguousarray(values).reshape(-1)
    return f


def mass_array(mass) -> np.ndarray | None:
    """A representative 6x6 of a section's mass (the matrix, or a table's length-weighted mean),
    for checks and weights that need numbers; None stays None."""
    if mass is None:
        return None
    if isinstance(mass, StationTable):
        return mass.mean()
    return np.asarray(mass, dtype=float)


def mass_ufl(state, mass, cache: dict | None = None):
    """The 6x6 mass as UFL for forms on ``state``: a Constant for a matrix, a quadrature
    Function for a :class:`StationTable` (one per state and table when ``cache`` is given)."""
    if isinstance(mass, StationTable):
        # the entry keeps its state and table: an id is unique only while its object lives
        key = ("mass", id(state), id(mass))
        hit = cache.get(key) if cache is not None else None
        if hit is not None and hit[0] is state and hit[1] is mass:
            return hit[2]
        f = matrix_field(state, mass, "mass")
        if cache is not None:
            cache[key] = (state, mass, f)
        return f
    return dolfinx.fem.Constant(state.mesh, np.ascontiguousarray(mass, dtype=float))


class StationLaw(ConstitutiveLaw):
    """psi = 1/2 g^T K(s) g with K(s) from a :class:`StationTable` (module docstring).

    Quadratic like :class:`rodfem.laws.QuadraticLaw`, so every rod model and formulation takes
    it; the mixed Cosserat form reads the blocks A^-1, C, B of K(s) at the quadrature points
    (A^-1 inverted point by point from the interpolated A, not interpolated itself).
    """

    name = "stations"

    def __init__(self, table: StationTable):
        for k, K in enumerate(table.values):
            check_stiffness(K, what=f"section.stations[{k}] stiffness")
        self.table = table
        # keyed by the state itself, weakly: one law (and its unbound() copies, which share this
        # dict) serves the solves of an accuracy loop, and an id(state) of a freed state can
        # come back for the next mesh's state
        self._fields: weakref.WeakKeyDictionary[Any, Any] = weakref.WeakKeyDictionary()

    def _field(self, state):
        f = self._fields.get(state)
        if f is None:
            f = matrix_field(state, self.table, "stiffness")
            self._fields[state] = f
        return f

    def energy(self, eta, nu, state):
        K = self._field(state)
        g = ufl.as_vector([eta[0], eta[1], eta[2], nu[0], nu[1], nu[2]])
        return 0.5 * ufl.dot(g, K * g)

    def stiffness_ufl(self, state):
        return self._field(state)

    def mixed_blocks(self, state):
        """(A^-1, C, B) of K(s) at the quadrature points (quadrature Functions)."""
        K = self.table.at(state.s_q)
        A, C, B = K[:, :3, :3], K[:, :3, 3:], K[:, 3:, 3:]
        return (_block_field(state, np.linalg.inv(A), "A_inv"), _block_field(state, C, "C"),
                _block_field(state, B, "B"))

    def stiffness_matrix(self) -> np.ndarray:
        """The length-weighted mean 6x6 (a representative for checks; the forms read K(s))."""
        return self.table.mean()

    def stiffness_matrices(self) -> np.ndarray:
        """Every station's 6x6."""
        return self.table.values.copy()
