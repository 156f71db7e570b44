"""gmsh meshes a serial section's surfaces on several threads (crosssections.mesh._mesh_threads).

Reference: the mesh made on one thread. Each surface is meshed on its own once the curves are,
so the threads must change nothing: the same nodes, in the same order, and the same cells (the
blade example's 38 ply pieces, node for node and bit for bit).
"""

from __future__ import annotations

import json

import numpy as np

import crosssections.mesh as M
from crosssections.cli import example_path
from crosssections.schema import load_yaml
from crosssections.spec import parse_spec


def test_threads_make_the_same_mesh(monkeypatch):
    spec = json.loads(json.dumps(load_yaml(example_path("blade").read_text())))
    spec["mesh"] = {"size": 0.02, "order": 2, "error_estimate": False}
    ss = parse_spec(spec)
    meshes = []
    for threads in (1, 2):
        monkeypatch.setattr(M, "_mesh_threads", lambda comm, n=threads: n)
        sm = M.generate_mesh(ss)
        meshes.append((sm.mesh.geometry.x.copy(), sm.mesh.geometry.dofmap.copy(),
                       sm.cell_tags.values.copy()))
    (x1, c1, t1), (x2, c2, t2) = meshes
    assert c1.shape[0] > 1000  # a mesh with many cells over many surfaces
    np.testing.assert_array_equal(x1, x2)
    np.testing.assert_array_equal(c1, c2)
    np.testing.assert_array_equal(t1, t2)


def test_serial_runs_use_the_free_cores_and_mpi_runs_one(monkeypatch):
    from mpi4py import MPI

    class Two:
        size = 2

    monkeypatch.setattr(M.os, "sched_getaffinity", lambda pid: {0, 1, 2, 3, 4, 5, 6, 7})
    assert M._mesh_threads(MPI.COMM_SELF) == 4  # capped at 4
    assert M._mesh_threads(Two()) == 1
    monkeypatch.setattr(M.os, "sched_getaffinity", lambda pid: {0})
    assert M._mesh_threads(MPI.COMM_SELF) == 1
