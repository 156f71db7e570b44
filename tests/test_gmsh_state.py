"""gmsh's options are global and outlive a model: the section and the solid meshers leave none
behind and depend on none left before them.

Found by running tests/test_schema.py's solid runs before tests/test_sections_cli.py in one
process: the solid mesher had started gmsh and not finalized it, so its
``MeshSizeFromPoints`` and ``MeshSizeExtendFromBoundary`` of 0 stayed set, and a 1 x 2
rectangle's section mesh (size 0.25) came out with 84 cells instead of 112
(``MeshSizeFromPoints`` 0 alone does it). The expected values here are the same meshers' own
output in a gmsh of defaults, in the same test.
"""

from __future__ import annotations

import gmsh

from conftest import section_spec
from crosssections import analyze_spec
from rodfem.scene import run_scene

RECT = section_spec({"material": "m", "shape": "rectangle", "width": 1.0, "height": 2.0},
                    size=0.25)


def _solid():
    spec = {"materials": {"m": {"E": 1000.0, "nu": 0.3}},
            "regions": [{"material": "m", "shape": "circle", "radius": 0.5}]}
    return {"rod": {"centerline": {"kind": "straight", "start": [0, 0, 0], "end": [4, 0, 0]},
                    "elements": 2, "degree": 2}, "section": {"spec": spec},
            "supports": [{"at": "start", "clamp": True}],
            "loads": [{"at": "end", "force": [0, 0, 1e-3]}],
            "model": "solid", "solid": {"size": 0.3, "error_estimate": False}}


def _tip(out) -> tuple:
    return out["dofs"], tuple(out["tip"]["displacement"])


def _cells(spec) -> int:
    return analyze_spec(spec, analyses=["weighted"]).to_dict()["mesh"]["cells"]


def test_a_solid_leaves_gmsh_as_it_found_it():
    assert not gmsh.isInitialized()
    before = _cells(RECT)
    solid = run_scene(_solid())
    assert not gmsh.isInitialized()  # it started gmsh, so it finalized it
    assert _cells(RECT) == before
    assert _tip(run_scene(_solid())) == _tip(solid)


def test_options_left_in_a_callers_gmsh_change_no_section_mesh():
    """A caller's gmsh, already initialized, with the options a solid mesh leaves: the section
    mesher sets what it depends on, so its mesh is that of a gmsh of defaults, and it leaves
    the caller's gmsh initialized."""
    if gmsh.isInitialized():  # not this test's to judge (the test above's)
        gmsh.finalize()
    cells = _cells(RECT)
    gmsh.initialize()
    try:
        gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
        gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)
        assert _cells(RECT) == cells
        assert gmsh.isInitialized()
    finally:
        gmsh.finalize()
