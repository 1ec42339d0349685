"""dfnkit.generate: the generator library, as `dfnconvert generate` runs it."""
import json
import subprocess

import numpy as np
import pytest

import dfnkit

FAMILY = {"name": "steep", "kappa": 20, "trend": 30, "plunge": 10, "distribution": "constant", "radius": 0.2,
          "shape": "rectangle", "count": 6}


def test_the_same_seed_gives_the_same_network():
    a = dfnkit.generate(families=[FAMILY], domain=(0, 0, 0, 1, 1, 1), seed=7)
    b = dfnkit.generate(families=[FAMILY], domain=(0, 0, 0, 1, 1, 1), seed=7)
    c = dfnkit.generate(families=[FAMILY], domain=(0, 0, 0, 1, 1, 1), seed=8)
    assert len(a) == 6 and a.domain == (0, 0, 0, 1, 1, 1)
    assert all(np.array_equal(p, q) for p, q in zip(a.polygons, b.polygons))
    assert not all(np.array_equal(p, q) for p, q in zip(a.polygons, c.polygons))
    assert a.report["fractures"] == 6 and a.report["families"][0]["name"] == "steep"
    for p in a.polygons:
        assert p.shape == (4, 3)


def test_it_writes_what_the_cli_writes(dfnconvert, tmp_path):
    params = tmp_path / "p.json"
    params.write_text(json.dumps({"domain": [0, 0, 0, 2, 1, 1], "seed": 3, "min_distance": 0.02,
                                  "families": [FAMILY]}))
    cli = tmp_path / "cli.csv"
    subprocess.run([dfnconvert, "generate", str(params), "-o", str(cli), "--quiet"], check=True)
    net = dfnkit.generate(params=params)
    ours = tmp_path / "py.csv"
    net.write(ours)
    assert ours.read_text() == cli.read_text()
    # keyword arguments override the file, as the command's options do
    cli2 = tmp_path / "cli2.csv"
    subprocess.run([dfnconvert, "generate", str(params), "--seed", "4", "-o", str(cli2), "--quiet"], check=True)
    dfnkit.generate(params=params, seed=4).write(tmp_path / "py2.csv")
    assert (tmp_path / "py2.csv").read_text() == cli2.read_text()


def test_a_generated_network_meshes():
    net = dfnkit.generate(families=[dict(FAMILY, count=3)], domain=(0, 0, 0, 1, 1, 1), seed=2, min_distance=0.05)
    m = dfnkit.mesh(fractures=net, cells=(2, 2, 2), cell_type="tet", limit="truncated", tol_dist=0.01,
                    allow_partial=True, warn=False)
    assert dfnkit.check(m).ok
    assert any(name.startswith("fracture_") for name in m.groups)


def test_bad_parameters_are_input_errors():
    with pytest.raises(dfnkit.InputError, match='unknown key "kapa"'):
        dfnkit.generate(families=[{"kapa": 3, "count": 1}])
    with pytest.raises(dfnkit.InputError, match="seed"):
        dfnkit.generate(families=[FAMILY], seed=-1)
