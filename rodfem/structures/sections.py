"""Rods of different sections in one form: the section law and inertia cell by cell.

The single rod holds its law in Constants (one compiled form serves every section,
:mod:`rodfem.laws`). Rods of one structure that share a section share that law. Rods with
different quadratic sections (numbers, 6x6, file, spec; the offset law of source 003 is the
quadratic form of its 6x6) get :class:`CellwiseLaw`: psi = 1/2 g^T K(x) g (source 001 (6.28))
with K a DG0 field that holds each cell's rod's 6x6, so the form is still compiled once, for
any number of rods; every matrix the models derive from K (the mixed form's A^-1, C, B, the
damping) is a DG0 field likewise (:func:`law_coefficient`). The nonlinear law of source 002
is a law per rod only when every rod has the same one.
"""

from __future__ import annotations

import dolfinx
import ufl

import numpy as np

from rodfem.errors import SceneError
from rodfem.laws import ConstitutiveLaw

__all__ = ["CellwiseLaw", "cellwise", "law_coefficient"]


def cellwise(mesh, values, cell_group: np.ndarray):
    """A Constant holding ``values[0]`` if all entries are equal, else a DG0 field (of their
    shape) holding ``values[cell_group[c]]`` on local cell c."""
    vals = [np.array(v, dtype=float) for v in values]  # (np.ascontiguousarray makes 0-d 1-d)
    if all(np.array_equal(v, vals[0]) for v in vals[1:]):
        return dolfinx.fem.Constant(mesh, vals[0])
    shape = vals[0].shape
    V = dolfinx.fem.functionspace(mesh, ("DG", 0, shape) if shape else ("DG", 0))
    f = dolfinx.fem.Function(V)
    bs = int(np.prod(shape)) if shape else 1
    table = np.stack([v.reshape(-1) for v in vals])  # (groups, bs)
    cells = V.dofmap.list[:, 0]
    arr = f.x.array.reshape(-1, bs)
    arr[cells] = table[np.asarray(cell_group)[:cells.size]]
    f.x.scatter_forward()
    return f


class CellwiseLaw(ConstitutiveLaw):
    """psi = 1/2 [eta; nu]^T K(x) [eta; nu] with K the 6x6 of each cell's rod (module
    docstring). ``laws``: one quadratic law per group; ``cell_group``: group of each local
    cell (owned and ghost)."""

    name = "quadratic"

    def __init__(self, laws, cell_group: np.ndarray):
        mats = []
        for law in laws:
            if law.name == "nonlinear":
                raise SceneError("rods with different sections need quadratic section laws "
                                 "(numbers, stiffness, file or spec); law: nonlinear must be "
                                 "the same section for every rod")
            mats.append(np.asarray(law.stiffness_matrix(), dtype=float))
        self.matrices = mats
        self.cell_group = np.asarray(cell_group)
        self._cache = {}

    def stiffness_matrices(self) -> list[np.ndarray]:
        return [K.copy() for K in self.matrices]

    def stiffness_matrix(self):
        raise NotImplementedError("the rods' sections differ: use law_coefficient")

    def coefficient(self, mesh, fn, key=None):
        """fn(K) of each cell's 6x6 as a Constant or DG0 field (cached by ``key``)."""
        hit = self._cache.get(key) if key is not None else None
        if hit is not None and hit[0] is mesh:  # a field of this mesh, never of an earlier one
            return hit[1]
        c = cellwise(mesh, [fn(K) for K in self.matrices], self.cell_group)
        if key is not None:
            self._cache[key] = (mesh, c)
        return c

    def energy(self, eta, nu, state):
        K = self.coefficient(state.mesh, lambda K: K, key="K")
        g = ufl.as_vector([eta[0], eta[1], eta[2], nu[0], nu[1], nu[2]])
        return 0.5 * ufl.dot(g, K * g)


def law_coefficient(law, mesh, fn, key=None):
    """fn(the law's 6x6) as a Constant, or for a :class:`CellwiseLaw` the cellwise field."""
    if isinstance(law, CellwiseLaw):
        return law.coefficient(mesh, fn, key)
    return dolfinx.fem.Constant(mesh, np.ascontiguousarray(fn(law.stiffness_matrix()),
                                                           dtype=float))
