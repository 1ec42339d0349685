"""dfnkit's meshes through meshio (an independent reader and writer) and back."""
import numpy as np
import pytest

meshio = pytest.importorskip("meshio")
import dfnkit

FRACTURES = [np.array([[0.5, 0.1, 0.1], [0.5, 0.9, 0.1], [0.5, 0.9, 0.9], [0.5, 0.1, 0.9]]),
             np.array([[0.1, 0.5, 0.2], [0.9, 0.5, 0.2], [0.9, 0.5, 0.8], [0.1, 0.5, 0.8]])]


@pytest.fixture(scope="module")
def m():
    return dfnkit.mesh(box=(0, 0, 0, 1, 1, 1), cells=(2, 2, 2), cell_type="pyramid", fractures=FRACTURES,
                       tol_dist=0.01, tol_angle=0.1)


def sorted_rows(a):
    a = np.sort(np.asarray(a), axis=1)
    return a[np.lexsort(a.T[::-1])]


def test_to_meshio_has_the_cells_groups_and_data(m):
    mm = m.to_meshio()
    assert np.array_equal(mm.points, m.points)
    blocks = {b.type: b.data for b in mm.cells}
    assert np.array_equal(blocks["tetra"], m.tetrahedra)
    assert np.array_equal(blocks["triangle"], m.triangles)
    assert set(mm.field_data) == set(m.groups)
    for name, g in m.groups.items():
        assert list(mm.field_data[name]) == [g.tag, g.dim]
    k = [b.type for b in mm.cells].index("tetra")
    assert np.array_equal(mm.cell_data["coarse_id"][k], m.coarse_ids)


@pytest.mark.parametrize("ext", ["msh", "vtu", "exo"])
def test_dfnkit_writes_what_meshio_reads(m, tmp_path, ext):
    path = tmp_path / ("m." + ext)
    m.write(path)
    mm = meshio.read(path)
    assert np.allclose(mm.points, m.points, rtol=0, atol=0)
    tets = np.concatenate([b.data for b in mm.cells if b.type == "tetra"])
    assert np.array_equal(sorted_rows(tets), sorted_rows(m.tetrahedra))
    tris = np.concatenate([b.data for b in mm.cells if b.type == "triangle"])
    assert len(tris) == len(m.triangles)
    if ext == "msh":
        assert set(mm.field_data) == set(m.groups)


def test_meshio_writes_what_dfnkit_reads(m, tmp_path):
    path = tmp_path / "via_meshio.msh"
    meshio.write(path, m.to_meshio(), file_format="gmsh22", binary=False)
    back = dfnkit.read(path)
    assert np.array_equal(back.points, m.points)
    assert np.array_equal(back.tetrahedra, m.tetrahedra)
    assert set(back.groups) == set(m.groups)
    for name, g in m.groups.items():
        assert back.groups[name].cell_type == g.cell_type, name
        assert np.array_equal(back.groups[name].elements, g.elements), name
        assert np.array_equal(back.groups[name].cells, g.cells), name  # to_meshio keeps the cell order
        assert np.array_equal(back.groups[name].nodes, g.nodes), name
    # the coarse ids travel as the elementary tags (entity - 1), as in dfnkit's own .msh
    assert np.array_equal(back.coarse_ids, m.coarse_ids)
    assert dfnkit.check(back, fractures=FRACTURES, coarse=m.coarse).ok


def test_read_write_read_is_exact(m, tmp_path):
    for ext in ("msh", "vtu"):
        path = tmp_path / ("a." + ext)
        m.write(path)
        back = dfnkit.read(path)
        path2 = tmp_path / ("b." + ext)
        back.write(path2)
        again = dfnkit.read(path2)
        assert np.array_equal(again.points, back.points) and np.array_equal(again.cell_nodes, back.cell_nodes)
        assert np.array_equal(back.tetrahedra, m.tetrahedra)
