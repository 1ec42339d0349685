"""A PorePy-style workflow: the fracture list as NumPy arrays (PorePy's CSV layout, Berre et
al. 2021 case 2, at the thesis' tolerances), a mesh with named fracture groups out, checked
by dfnkit.check and by meshio."""
import numpy as np
import pytest

meshio = pytest.importorskip("meshio")
import dfnkit


@pytest.fixture(scope="module")
def case2(data_dir):
    rows = [np.array(line.split(","), dtype=float)
            for line in (data_dir / "berre2021" / "csv" / "case2.csv").read_text().splitlines() if line.strip()]
    domain, polygons = rows[0], [r.reshape(-1, 3) for r in rows[1:]]
    return domain, polygons


@pytest.fixture(scope="module")
def m(case2):
    domain, polygons = case2
    return dfnkit.mesh(box=domain, cells=(3, 2, 2), cell_type="tet", fractures=polygons, limit="recovered",
                       tol_dist=0.1, tol_angle=0.1)


def plane_distance(points, polygon):
    c = polygon.mean(axis=0)
    n = np.cross(polygon[1] - polygon[0], polygon[2] - polygon[0])
    n /= np.linalg.norm(n)
    return np.abs((points - c) @ n)


def test_every_fracture_is_a_named_group_on_its_plane(m, case2):
    _, polygons = case2
    assert len(polygons) == 9
    for k, polygon in enumerate(polygons):
        g = m.groups["fracture_%d" % k]
        assert g.dim == 2 and g.cell_type == "triangle" and len(g.elements) > 0
        assert plane_distance(m.points[g.nodes], polygon).max() <= 0.1
        b = m.groups["fracture_%d_boundary" % k]
        assert b.dim == 1 and np.isin(b.nodes, g.nodes).all()
    intersections = [n for n in m.groups if n.startswith("intersection_")]
    assert intersections  # case 2's fractures cross
    assert m.stats["counts"]["fracture_triangles"] == sum(len(m.groups["fracture_%d" % k].elements) for k in range(9))


def test_group_elements_index_the_cells_by_type(m):
    g = m.groups["fracture_3"]
    assert np.array_equal(m.cell_indices("triangle")[g.elements], g.cells)
    start = m.cell_offsets[g.cells]
    assert np.array_equal(m.cell_nodes[start[:, None] + np.arange(3)], m.triangles[g.elements])


def test_dfnkit_check_accepts_it(m, case2):
    report = dfnkit.check(m)  # the fractures, coarse mesh and tolerances it was made with
    assert report.ok, report.text
    two = report.two_scale
    assert two["coarse_checked"] and two["fractures_checked"]
    assert len(two["fractures"]) == 9 and all(f["ok"] for f in two["fractures"])
    assert two["missing_intersections"] == 0
    # the same with the arrays given again, and a copy of the list as a CSV file read by dfnkit
    assert dfnkit.check(m, fractures=case2[1], tol_dist=0.1).ok


def test_meshio_sees_the_groups(m, tmp_path):
    path = tmp_path / "case2.msh"
    m.write(path)
    mm = meshio.read(path)
    tri_blocks = [k for k, b in enumerate(mm.cells) if b.type == "triangle"]
    phys = np.concatenate([mm.cell_data["gmsh:physical"][k] for k in tri_blocks])
    tris = np.concatenate([mm.cells[k].data for k in tri_blocks])
    for k in range(9):
        tag, dim = mm.field_data["fracture_%d" % k]
        assert dim == 2
        ours = m.triangles[m.groups["fracture_%d" % k].elements]
        assert np.array_equal(np.sort(tris[phys == tag], axis=1), np.sort(ours, axis=1))
    assert dfnkit.check(str(path), fractures=m.fractures, tol_dist=0.1, tol_angle=0.1).ok


def test_as_a_file_it_gives_the_same_mesh(m, data_dir):
    from_file = dfnkit.mesh(fractures=data_dir / "berre2021" / "csv" / "case2.csv", cells=(3, 2, 2),
                            cell_type="tet", tol_dist=0.1, tol_angle=0.1)
    assert np.array_equal(from_file.points, m.points)
    assert np.array_equal(from_file.cell_nodes, m.cell_nodes)


def test_check_fails_against_other_fractures(m, case2):
    _, polygons = case2
    n = np.cross(polygons[4][1] - polygons[4][0], polygons[4][2] - polygons[4][0])
    moved = [p - 0.4 * n / np.linalg.norm(n) if k == 4 else p for k, p in enumerate(polygons)]  # off its plane
    report = dfnkit.check(m, fractures=moved)  # the mesh's tolerances: 0.1 and its TolAngle allowance
    assert not report.ok and not report
    assert report.problems and "FAILED" in report.text
    bad = [f for f in report.two_scale["fractures"] if not f["ok"]]
    assert [f["index"] for f in bad] == [4]


def test_progress_lines(case2):
    domain, polygons = case2
    lines = []
    dfnkit.mesh(box=domain, cells=2, cell_type="tet", fractures=polygons[:2], tol_dist=0.1, tol_angle=0.1,
                progress=lines.append)
    assert any("fracture" in line for line in lines), lines
