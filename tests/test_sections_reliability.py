"""Reliability of sections (issue 10): checks relative to the section's own size and stiffness.

* A valid rectangle centred 1e4 or 1e9 from the origin is the same section as at the origin:
  analysed about its own centre (crosssections.frame), its results reported about the spec's
  origin. Expected values: the calculator's own results at the origin (the same mesh, moved),
  with the rigid translation of the 6x6 (K_O = T^T K_c T, T the strain transform of the
  translation, source 001 (6.28): eta3 + x2 nu1 - x1 nu2) and moments m - o x n.
* Dense airfoil points (NACA 0012, Abbott & von Doenhoff sec. 6.4, 600 cosine-spaced points)
  are not taken for a self-intersection; its area is the shoelace sum of the same points.
* Absurd magnitudes (E = 1e308) are refused with their cause; a mesh of about 5e8 cells is
  refused before meshing with the estimate and the key; garbage mesh files exit 2 with our
  message naming mesh.file.
"""

from __future__ import annotations

import contextlib
import io
import math

import numpy as np
import pytest

from conftest import section_spec
from crosssections import Section, SpecError, analyze_spec, parse_spec
from crosssections.analysis.anisotropic.compliance import translation_transform
from crosssections.checks import MeshSizeError, estimate_cells
from crosssections.cli import main


def _rect(center, **kw):
    return section_spec({"material": "m", "shape": "rectangle", "width": 1.0, "height": 2.0,
                         "center": list(center)},
                        materials={"m": {"E": 2.0e11, "nu": 0.3, "rho": 7850.0}}, size=0.25, **kw)


LOAD = {"N": 1e5, "V1": 2e3, "V2": -3e3, "M1": 4e3, "M2": 5e3, "T": 6e3}


@pytest.mark.parametrize("far", [1e4, 1e9])
def test_a_far_rectangle_is_the_rectangle_at_the_origin(far):
    o = np.array([far, -0.5 * far])
    with Section(_rect((0.0, 0.0))) as s0:
        r0, st0 = s0.results(), s0.stresses(LOAD)
    with Section(_rect(o)) as s:
        assert s.offset == pytest.approx(o, rel=1e-15)
        r = s.results()
        moved = dict(LOAD, M1=LOAD["M1"] + o[1] * LOAD["N"], M2=LOAD["M2"] - o[0] * LOAD["N"],
                     T=LOAD["T"] + o[0] * LOAD["V2"] - o[1] * LOAD["V1"])  # m_O = m_c + o x n
        st = s.stresses(moved)
    for k in ("area", "EA", "GJ", "EGamma", "mass_per_length", "EI1", "EI2"):
        assert getattr(r, k) == pytest.approx(getattr(r0, k), rel=1e-12), k
    for k in ("centroid", "elastic_centroid", "shear_center", "mass_centroid"):
        assert np.asarray(getattr(r, k)) - o == pytest.approx(np.asarray(getattr(r0, k)),
                                                              abs=1e-12 * far), k
    T = translation_transform(o)
    K = T.T @ np.asarray(r0.stiffness_matrix) @ T
    assert np.abs(np.asarray(r.stiffness_matrix) - K).max() <= 1e-12 * np.abs(K).max()
    M = T.T @ np.asarray(r0.mass_matrix) @ T
    assert np.abs(np.asarray(r.mass_matrix) - M).max() <= 1e-12 * np.abs(M).max()
    assert r.plastic_moduli == pytest.approx(r0.plastic_moduli, rel=1e-12)
    for k in ("sigma33_max", "sigma33_min", "tau_max", "von_mises_max"):
        assert getattr(st, k) == pytest.approx(getattr(st0, k), rel=1e-9), k
    assert np.asarray(st.sigma33_max_at) - o == pytest.approx(np.asarray(st0.sigma33_max_at),
                                                              abs=1e-9 * far)
    assert st.resultants == moved


def test_a_far_composite_box_with_plies():
    lay = [{"material": "gr", "thickness": 0.05, "angle_deg": 20.0}]
    ortho = {"E1": 140e9, "E2": 10e9, "E3": 10e9, "G12": 5e9, "G13": 5e9, "G23": 3.5e9,
             "nu12": 0.3, "nu13": 0.3, "nu23": 0.45}

    def spec(c):
        return {"materials": {"gr": {"orthotropic": ortho, "rho": 1600.0}},
                "regions": [{"shape": "box", "width": 1.0, "height": 0.5, "center": list(c),
                             "layup": lay}], "mesh": {"size": 0.1, "order": 2}}

    o = np.array([-3e4, 2e4])
    r0, r = analyze_spec(spec((0, 0))), analyze_spec(spec(o))
    T = translation_transform(o)
    K = T.T @ np.asarray(r0.stiffness_matrix) @ T
    assert np.abs(np.asarray(r.stiffness_matrix) - K).max() <= 1e-10 * np.abs(K).max()
    assert r.GJ == pytest.approx(r0.GJ, rel=1e-10)
    assert np.asarray(r.shear_center) - o == pytest.approx(np.asarray(r0.shear_center),
                                                           abs=1e-10 * 3e4)


def test_dense_airfoil_points_are_one_simple_polygon():
    n = 300  # per surface: 598 distinct points, clustered at both ends
    beta = np.linspace(0.0, np.pi, n)
    x = 0.5 * (1.0 - np.cos(beta))
    yt = 5 * 0.12 * (0.2969 * np.sqrt(x) - 0.1260 * x - 0.3516 * x**2 + 0.2843 * x**3
                     - 0.1036 * x**4)
    P = np.vstack([np.c_[x, yt][::-1], np.c_[x, -yt][1:-1]])
    spec = section_spec({"material": "m", "polygon": P.tolist()}, size=0.01)
    parse_spec(spec)  # accepted
    r = analyze_spec(spec, analyses=["weighted"])
    Q = P - P.mean(axis=0)
    shoelace = 0.5 * abs(np.dot(Q[:, 0], np.roll(Q[:, 1], -1)) - np.dot(np.roll(Q[:, 0], -1),
                                                                       Q[:, 1]))
    assert r.area == pytest.approx(shoelace, rel=1e-12)
    with pytest.raises(SpecError, match="self-intersecting"):  # a real crossing still is one
        parse_spec(section_spec({"material": "m", "polygon": [[0, 0], [1, 1], [1, 0], [0, 1]]}))


@pytest.mark.parametrize("E,words", [(1e308, "too large"), (1e-300, "too small")])
def test_absurd_magnitudes_are_refused_with_their_cause(E, words):
    spec = section_spec({"material": "m", "shape": "rectangle", "width": 1, "height": 2},
                        materials={"m": {"E": E, "nu": 0.3}})
    with pytest.raises(SpecError, match=rf"^materials\.m\.E = .* is {words} for double "
                                        "precision"):
        Section(spec)


def test_a_huge_mesh_is_refused_before_meshing():
    spec = section_spec({"material": "m", "shape": "rectangle", "width": 1, "height": 2},
                        size=1e-4)
    with pytest.raises(MeshSizeError) as e:
        Section(spec)
    msg = str(e.value)
    assert msg.startswith("mesh.size = 0.0001 would give about 4.62e+08 cells")
    assert "make mesh.size larger" in msg and "--force" in msg
    # the estimate against gmsh's count: area / (sqrt(3)/4 h^2) = 2 / (0.433 * 0.05^2) = 1848
    with Section(section_spec({"material": "m", "shape": "rectangle", "width": 1, "height": 2},
                              size=0.05)) as s:
        cells = s.smesh.num_cells_global()
        assert estimate_cells(s.spec, 0.05) == pytest.approx(cells, rel=0.1)


def test_the_mesh_estimate_of_a_blade_counts_its_plies_not_their_bounding_boxes():
    """A blade's skin plies are thin strips along the airfoil: the area estimate is their
    thickness times the contour inside their segment. The bounding box of each ply (the whole
    airfoil) gave 422,149 cells for the blade example's 7,290 and refused its h/2 error
    estimate for memory. Against gmsh's own count: within a factor 2 (the mesh of a thin ply
    has extra cells across it); the finer mesh's check scales the measured count."""
    from crosssections.cli import example_path

    with Section(example_path("blade")) as s:
        cells = s.smesh.num_cells_global()
        size = s.mesh_size
        assert 0.5 * cells < estimate_cells(s.spec, size) < 2 * cells
        from crosssections.checks import check_mesh_size
        assert check_mesh_size(s.spec, 0.5 * size, measured=(cells, size)) == 4 * cells


def _cli(*argv):
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = main(list(argv))
    return code, err.getvalue()


GARBAGE = [("a.msh", bytes(range(256)) * 8), ("b.vtu", b"\x00garbage" * 50),
           ("c.xdmf", b"hello"), ("d.msh", b""),
           ("e.msh", b"$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 2 3\n"),
           ("f.xdmf", b'<Xdmf><Domain><Grid Name="a"/><Grid Name="b"><Attribute/></Grid>'
                      b'</Domain></Xdmf>')]


@pytest.mark.parametrize("name,content", GARBAGE, ids=[g[0] for g in GARBAGE])
def test_garbage_mesh_files_exit_2_with_our_message(tmp_path, name, content):
    (tmp_path / name).write_bytes(content)
    spec = tmp_path / "s.yaml"
    spec.write_text("materials: {m: {E: 1, nu: 0.3}}\n"
                    f"mesh: {{file: {name}, tags: {{1: m}}}}\n")
    code, err = _cli("analyze", str(spec))
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1, err
    assert lines[0].startswith(f"crosssections: error: mesh.file: {tmp_path / name}")


def test_a_far_mesh_file(tmp_path):
    import meshio  # installed by scripts/install (python3-meshio)
    n = 8  # the unit square in 2 n^2 triangles
    g = np.linspace(0.0, 1.0, n + 1)
    X, Y = np.meshgrid(g, g)
    pts = np.c_[X.ravel(), Y.ravel()]
    idx = np.arange((n + 1) ** 2).reshape(n + 1, n + 1)
    tri = np.vstack([np.c_[idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, 1:].ravel()],
                     np.c_[idx[:-1, :-1].ravel(), idx[1:, 1:].ravel(), idx[1:, :-1].ravel()]])
    res = {}
    for far in (0.0, 1e9):
        f = tmp_path / f"sq{int(far)}.vtu"
        meshio.write(f, meshio.Mesh(np.c_[pts + far, np.zeros(len(pts))], [("triangle", tri)],
                                    cell_data={"tag": [np.ones(len(tri), dtype=int)]}))
        res[far] = analyze_spec({"materials": {"m": {"E": 1.0, "nu": 0.3}},
                                 "mesh": {"file": str(f), "tags": {1: "m"}}},
                                analyses=["weighted", "torsion"])
    assert res[1e9].area == pytest.approx(1.0, rel=1e-12)
    assert res[1e9].GJ == pytest.approx(res[0.0].GJ, rel=1e-9)
    assert res[1e9].centroid == pytest.approx([1e9 + 0.5] * 2, rel=1e-15)
    assert math.isfinite(res[1e9].EI1)


def test_tiny_and_huge_sections_are_the_unit_section_scaled():
    """A section of size 1e-9 or 1e9 is meshed at unit size and scaled back (gmsh's tolerances
    are absolute) and judged positive definite on its own stiffness scale: area / L^2,
    GJ / L^4 and EGamma / L^6 (E = 1) are the numbers of the section of size 1. gmsh may place
    the nodes of a curved intersection differently for coordinates that differ in their last
    bits, so the meshes agree to the discretisation error of this coarse mesh (1e-5), not to
    round-off."""
    out = {}
    for L in (1e-9, 1.0, 1e9):
        spec = section_spec({"material": "m", "shape": "rectangle", "width": L, "height": L},
                            {"material": "m", "shape": "circle", "radius": 0.3 * L,
                             "center": [0.5 * L, 0.5 * L]}, size=0.2 * L)  # over a corner
        r = analyze_spec(spec)
        out[L] = (r.area / L**2, r.GJ / L**4, r.EGamma / L**6, r.perimeter / L,
                  r.shear_stiffness[0][0] / L**2)
    assert out[1e-9] == pytest.approx(out[1.0], rel=1e-5)
    assert out[1e9] == pytest.approx(out[1.0], rel=1e-5)
    # the square and three quarters of the disk outside it
    assert out[1e9][0] == pytest.approx(1.0 + 0.75 * math.pi * 0.09, rel=1e-4)
