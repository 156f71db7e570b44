"""Runs a batch of rectangles with sectionproperties in one process (run by
benchmarks/throughput.py under the peers' venv).

argv[1]: JSON {"mesh_size": max cell area, "sections": [[b, d], ...]}. Prints one JSON line:
the import time, each section's J and cells, and the whole batch's time after the imports.
Geometric and warping properties (torsion, shear centre, shear areas), E = 1, nu = 0, as our
``--analyses torsion,shear``.
"""

import json
import sys
import time

t0 = time.perf_counter()
from sectionproperties.analysis import Section  # noqa: E402
from sectionproperties.pre import library  # noqa: E402
from sectionproperties.pre.pre import Material  # noqa: E402

t_import = time.perf_counter() - t0
c = json.loads(sys.argv[1])
mat = Material(name="m", elastic_modulus=1.0, poissons_ratio=0.0, yield_strength=1.0,
               density=1.0, color="grey")
t1 = time.perf_counter()
out = []
for b, d in c["sections"]:
    g = library.rectangular_section(d=d, b=b, material=mat)
    g.create_mesh(mesh_sizes=[c["mesh_size"]])
    sec = Section(geometry=g)
    sec.calculate_geometric_properties()
    sec.calculate_warping_properties()
    out.append({"J": sec.get_ej(), "cells": len(sec.mesh["triangles"])})
print(json.dumps({"t_import": t_import, "t_batch": time.perf_counter() - t1, "sections": out}))
