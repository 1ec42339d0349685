"""The arrays of a mesh are views of the C++ vectors (no copies), read-only, and keep the
mesh alive."""
import gc

import numpy as np
import pytest

import dfnkit

QUAD = np.array([[0.3, 0.1, 0.1], [0.3, 0.9, 0.2], [0.3, 0.8, 0.9], [0.3, 0.2, 0.8]])


@pytest.fixture(scope="module")
def m():
    return dfnkit.mesh(box=(0, 0, 0, 1, 1, 1), cells=(2, 1, 1), cell_type="prism", fractures=[QUAD],
                       tol_dist=0.01, tol_angle=0.1)


def data_address(a):
    return a.__array_interface__["data"][0]


def test_points_are_a_view_of_the_nodes(m):
    p = m.points
    assert p.shape == (m.stats["counts"]["nodes"], 3) and p.dtype == np.float64
    assert data_address(p) == m._h.address("nodes")
    assert np.shares_memory(p, m.points)  # a second call: the same memory, not a second copy
    assert isinstance(p.base, dfnkit._dfnkit.MeshHandle)


def test_tetrahedra_and_coarse_ids_are_views(m):
    t = m.tetrahedra
    assert t.shape[1] == 4 and t.dtype == np.int64
    # dfnkit.mesh writes the tetrahedra first: their connectivity starts the cell-node array
    assert data_address(t) == m._h.address("cell_nodes")
    assert np.shares_memory(t, m.cell_nodes)
    c = m.coarse_ids
    assert data_address(c) == m._h.address("cell_coarse_id")
    assert c.shape == (t.shape[0],)
    assert set(np.unique(c)) == set(range(4))  # 2 hexahedra of 2 prisms each
    tri = m.triangles
    assert np.shares_memory(tri, m.cell_nodes)


def test_views_are_read_only(m):
    for a in (m.points, m.tetrahedra, m.coarse_ids, m.cell_physical):
        assert not a.flags.writeable
        with pytest.raises(ValueError):
            a[0] = 0


def test_arrays_keep_the_mesh_alive():
    m = dfnkit.mesh(box=(0, 0, 0, 1, 1, 1), cells=1, cell_type="tet", fractures=[QUAD])
    points, tets = m.points, m.tetrahedra
    expected_points, expected_tets = points.copy(), tets.copy()
    del m
    gc.collect()
    junk = [np.full(1000, 7.0) for _ in range(100)]  # reuse freed memory, if any was freed
    assert np.array_equal(points, expected_points) and np.array_equal(tets, expected_tets)
    del junk


def test_fracture_corners_are_views():
    f = dfnkit.Fractures.from_arrays([QUAD])
    c = f[0]
    assert np.array_equal(c, QUAD) and not c.flags.writeable
    assert isinstance(c.base, dfnkit._dfnkit.FracturesHandle)
    assert np.shares_memory(c, f[0])
