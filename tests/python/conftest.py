"""pytest set-up for the Python package's tests: the data directory and dfnconvert.

ctest runs them with the build tree's package on PYTHONPATH (tests/CMakeLists.txt) and sets
DFNKIT_TEST_DATA and DFNCONVERT; run by hand:
    PYTHONPATH=build/ci/python /usr/bin/python3 -m pytest tests/python
"""
import os
import pathlib

import pytest

HERE = pathlib.Path(__file__).resolve().parent


@pytest.fixture(scope="session")
def data_dir():
    return pathlib.Path(os.environ.get("DFNKIT_TEST_DATA", HERE.parent / "data"))


@pytest.fixture(scope="session")
def dfnconvert():
    path = os.environ.get("DFNCONVERT")
    if not path:
        for preset in ("ci", "release"):
            candidate = HERE.parents[1] / "build" / preset / "apps" / "dfnconvert" / "dfnconvert"
            if candidate.exists():
                path = str(candidate)
                break
    if not path:
        pytest.skip("dfnconvert not built")
    return path
