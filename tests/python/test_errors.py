"""dfnkit's C++ exceptions are Python exceptions with dfnconvert's messages."""
import subprocess

import numpy as np
import pytest

import dfnkit

SQUARE = np.array([[0.5, 0.1, 0.1], [0.5, 0.9, 0.1], [0.5, 0.9, 0.9], [0.5, 0.1, 0.9]])


def cli_message(dfnconvert, *args):
    r = subprocess.run([dfnconvert, *args], capture_output=True, text=True)
    assert r.returncode != 0
    return [line[len("dfnconvert: "):] for line in r.stderr.splitlines() if not line.startswith("dfnconvert: hint:")]


def test_the_hierarchy():
    assert issubclass(dfnkit.InputError, dfnkit.Error) and issubclass(dfnkit.InputError, ValueError)
    assert issubclass(dfnkit.FileError, dfnkit.Error) and issubclass(dfnkit.FileError, OSError)
    assert issubclass(dfnkit.Error, RuntimeError)


def test_a_bad_file_gives_the_cli_message(dfnconvert, tmp_path):
    bad = tmp_path / "bent.csv"
    # the fourth corner 0.01 off the plane of the first three
    bad.write_text("0,0,0,1,1,1\n0.5,0.1,0.1,0.5,0.9,0.1,0.5,0.9,0.9,0.51,0.1,0.9\n")
    with pytest.raises(dfnkit.InputError) as e:
        dfnkit.mesh(fractures=bad, cells=2)
    expected = cli_message(dfnconvert, "mesh", "--fractures", str(bad), "--cells", "2,2,2", "-o",
                           str(tmp_path / "x.msh"))
    assert str(e.value) == expected[0]
    assert "bent.csv:2" in str(e.value) and "plane" in str(e.value)
    assert not (tmp_path / "x.msh").exists()


def test_arrays_are_named_by_position():
    bent = SQUARE.copy()
    bent[3, 0] += 0.01
    with pytest.raises(ValueError, match=r"fractures:2: .*plane"):
        dfnkit.mesh(box=(0, 0, 0, 1, 1, 1), fractures=[SQUARE, bent])
    with pytest.raises(dfnkit.InputError, match=r"fractures\[0\]: expected an \(n, 3\) array"):
        dfnkit.mesh(box=(0, 0, 0, 1, 1, 1), fractures=[SQUARE.ravel()])


def test_the_check_errors_of_the_mesh_command(dfnconvert, tmp_path):
    csv = tmp_path / "one.csv"
    csv.write_text(",".join("%r" % x for x in SQUARE.ravel()) + "\n")
    out = str(tmp_path / "x.msh")
    # no coarse mesh: the list has no domain row
    with pytest.raises(dfnkit.InputError, match="no coarse mesh"):
        dfnkit.mesh(fractures=csv)
    # an inverted box: the box generator's message, as the CLI prints it
    with pytest.raises(dfnkit.InputError) as e:
        dfnkit.mesh(box=(1, 0, 0, 0, 1, 1), fractures=csv)
    assert str(e.value) in cli_message(dfnconvert, "mesh", "--box", "1,0,0,0,1,1", "--fractures", str(csv), "-o", out)
    with pytest.raises(dfnkit.InputError, match="no fractures"):
        dfnkit.mesh(box=(0, 0, 0, 1, 1, 1), fractures=[])
    with pytest.raises(dfnkit.InputError, match="limit must be"):
        dfnkit.mesh(box=(0, 0, 0, 1, 1, 1), fractures=csv, limit="clipped")
    with pytest.raises(dfnkit.InputError, match="cells"):
        dfnkit.mesh(box=(0, 0, 0, 1, 1, 1), fractures=csv, cells=(4294967298, 2, 2))
    with pytest.raises(dfnkit.InputError, match="cells: expected three counts"):
        dfnkit.mesh(box=(0, 0, 0, 1, 1, 1), fractures=csv, cells=(2, 2))
    with pytest.raises(dfnkit.InputError, match="box: expected six numbers"):
        dfnkit.mesh(box=(0, 0, 0, 1, 1), fractures=csv)


def test_a_fracture_outside_the_domain_is_refused_unless_partial_is_allowed(dfnconvert, tmp_path):
    outside = SQUARE + np.array([5.0, 0, 0])
    with pytest.raises(dfnkit.InputError) as e:
        dfnkit.mesh(box=(0, 0, 0, 1, 1, 1), fractures=[SQUARE, outside])
    assert "fracture 1" in str(e.value) and "allow_partial=True" in str(e.value)
    with pytest.warns(dfnkit.MeshWarning, match="fracture 1"):
        m = dfnkit.mesh(box=(0, 0, 0, 1, 1, 1), fractures=[SQUARE, outside], allow_partial=True)
    assert "fracture_0" in m.groups


def test_missing_files(tmp_path):
    with pytest.raises(dfnkit.FileError, match="nothing.msh"):
        dfnkit.read(tmp_path / "nothing.msh")
    with pytest.raises(dfnkit.Error):
        dfnkit.read_fractures(tmp_path / "nothing.csv")
    m = dfnkit.mesh(box=(0, 0, 0, 1, 1, 1), fractures=[SQUARE])
    with pytest.raises(dfnkit.Error, match="unknown|extension|\\.txt"):
        m.write(tmp_path / "m.txt")


def test_threads_give_the_same_mesh_and_a_negative_count_is_refused(data_dir):
    csv = str(data_dir / "berre2021" / "csv" / "case2.csv")
    one = dfnkit.mesh(fractures=csv, cells=(5, 5, 5), cell_type="tet", tol_dist=0.1, tol_angle=0.1, threads=1)
    two = dfnkit.mesh(fractures=csv, cells=(5, 5, 5), cell_type="tet", tol_dist=0.1, tol_angle=0.1, threads=2)
    for a, b in ((one.points, two.points), (one.cell_nodes, two.cell_nodes), (one.cell_physical, two.cell_physical),
                 (one.coarse_ids, two.coarse_ids)):
        assert a.tobytes() == b.tobytes()
    with pytest.raises(dfnkit.InputError, match="threads"):
        dfnkit.mesh(fractures=csv, cells=2, threads=-1)
