"""rodfem: geometrically exact Cosserat and Kirchhoff rods in UFL, solved with PETSc SNES.

Public API (see README: Rod scenes for the scene files of ``python -m rodfem run``):

* geometry: :mod:`rodfem.geometry` (Straight, Arc, Helix, PointsCurve, ReferenceTriad,
  build_rod_mesh);
* models: :mod:`rodfem.models` (CosseratModel, KirchhoffModel), laws :mod:`rodfem.laws`,
  rotation strategies :mod:`rodfem.rotations`;
* loads and solvers: :mod:`rodfem.loads`, :mod:`rodfem.solver`, :mod:`rodfem.buckling`;
* scenes: :func:`rodfem.scene.run_scene`.
"""

__version__ = "0.1.0"
