"""Where and how a distributed load acts: parts of the rod, piecewise-linear profiles, and the
follower pressure normal to the deformed centreline.

* :func:`window`: the indicator chi(s) of a part [from, to] of the rod, evaluated at the
  quadrature points. The builder puts mesh vertices at ``from`` and ``to`` (and at a table's
  rows), so every element lies wholly inside or outside the part and the integrand is smooth on
  each element: the quadrature is that of a smooth load (no half-covered elements).
* :func:`profile`: the piecewise-linear load f(s) through the rows [[s0, f0], [s1, f1], ...] of
  a table, zero outside [s0, s_n]; the rows live in Constants, so one compiled form serves every
  table with the same number of rows.
* :class:`Pressure`: ``pressure: p`` with ``plane: n``, the follower force per unit reference
  length p n x r' (r' = R' + u' the current, stretched tangent): normal to the deformed rod in
  the plane normal to n, p per unit current length. This is the hydrostatic pressure on a ring
  or an arch, which stays normal to the deformed centreline (Timoshenko and Gere, *Theory of
  Elastic Stability*, 2nd ed., sec. 7.4: a ring buckles at p = 3 EI/R^3). For a curve running
  anticlockwise about n, p > 0 pushes towards the centre of curvature (external pressure).
  Virtual work lam p (n x r') . delta u; its tangent lam p (n x delta u') . delta u, not
  symmetric pointwise (it is, after integration by parts, on a closed ring), is left to
  ``ufl.derivative``, as every follower load's.

Loads that bring their own forms (:class:`Pressure`, :class:`rodfem.fluid.FluidLoad`) implement
``terms(problem, spin, lam) -> (potential, virtual work)``, ``lam`` the load factor times their
factor of time, ``in_plane(axis)`` (may the planar reduction keep them) and ``breaks`` (arc
lengths the mesh needs vertices at).
"""

from __future__ import annotations

import dolfinx
import ufl

import numpy as np

from crosssections import lean

__all__ = ["Table", "window", "profile", "Pressure"]

#: a piecewise-linear profile [[s0, (fx, fy, fz)], [s1, (...)], ...], s increasing
Table = tuple[tuple[float, tuple[float, float, float]], ...]

History = tuple[tuple[float, float], ...]


@lean.dataclass(frozen=True)
class Pressure:
    """``pressure`` p per unit current length normal to the deformed rod in the plane normal to
    ``plane`` (module docstring): the follower force p n x r' per unit reference length."""

    p: float
    plane: tuple[float, float, float]
    s_from: float | None = None
    s_to: float | None = None
    label: str = ""
    history: History | None = None

    def __post_init__(self):
        n = np.asarray(self.plane, float)
        if not (n.shape == (3,) and np.all(np.isfinite(n)) and np.linalg.norm(n) > 0):
            raise ValueError(f"plane must be a non-zero 3-vector, got {list(self.plane)}")
        object.__setattr__(self, "plane", tuple((n / np.linalg.norm(n)).tolist()))

    @property
    def breaks(self) -> tuple[float, ...]:
        return tuple(x for x in (self.s_from, self.s_to) if x is not None)

    def in_plane(self, axis: int) -> bool:
        n = self.plane
        return abs(abs(n[axis]) - 1) <= 1e-12

    def terms(self, problem, spin, lam):
        m = problem.model
        p = dolfinx.fem.Constant(m.mesh, float(self.p))
        n = dolfinx.fem.Constant(m.mesh, np.asarray(self.plane, float))
        chi = window(m, self.s_from, self.s_to)
        f = p * ufl.cross(n, m.tangent())
        return 0, lam * chi * ufl.dot(f, m.tests[0]) * m.state.dx


def window(model, s_from, s_to):
    """1 on [s_from, s_to], 0 elsewhere (UFL, at the quadrature points; an element lies wholly
    on one side of each end since the mesh has a vertex there); 1 if neither is given."""
    if s_from is None and s_to is None:
        return 1
    L = model.rodmesh.length
    ab = dolfinx.fem.Constant(model.mesh, np.array([s_from if s_from is not None else -L,
                                                    s_to if s_to is not None else 2 * L]))
    s = model.state.s1
    return ufl.conditional(ufl.And(ufl.ge(s, ab[0]), ufl.le(s, ab[1])), 1.0, 0.0)


def profile(model, table: Table):
    """The piecewise-linear function of s through the table's rows, zero outside its range
    (UFL vector; the rows live in Constants, so one compiled form serves every table of the
    same length)."""
    S = dolfinx.fem.Constant(model.mesh, np.array([float(p[0]) for p in table]))
    F = dolfinx.fem.Constant(model.mesh, np.array([p[1] for p in table], dtype=float))
    s = model.state.s1
    out = ufl.as_vector([0.0, 0.0, 0.0])
    for i in range(len(table) - 1):
        a, b = S[i], S[i + 1]
        xi = (s - a) / (b - a)
        fi = ufl.as_vector([F[i, k] + xi * (F[i + 1, k] - F[i, k]) for k in range(3)])
        last = ufl.le(s, b) if i == len(table) - 2 else ufl.lt(s, b)
        out = out + ufl.conditional(ufl.And(ufl.ge(s, a), last), 1.0, 0.0) * fi
    return out
