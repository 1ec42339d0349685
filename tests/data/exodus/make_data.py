#!/usr/bin/env python3
"""Generates the Exodus II test files in this folder (Debian's python3: meshio, netCDF4).

The mesh is the reference mesh of tests/test_vtu.cpp and tests/test_exodus.cpp (one cell of
every first-order type, Gmsh = Exodus node order). Files:
  meshio_reference.exo   written by meshio (netCDF-4, block ids from 0, no names, no maps)
  bad_hex20.exo          a HEX20 block (second order)
  bad_nsided.exo         a block of element type NSIDED
  bad_node_index.exo     connectivity refers to node 13 of 12
  bad_nan.exo            a NaN coordinate
  not_exodus.exo         a text file
"""
import os
import sys

import meshio
import netCDF4
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))

POINTS = [
    (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (1.0, 1.0, 0.0), (0.0, 1.0, 0.0),
    (0.0, 0.0, 1.0), (1.0, 0.0, 1.0), (1.0, 1.0, 1.0), (0.0, 1.0, 1.0),
    (2.0, 0.0, 0.0), (2.0, 0.0, 1.0), (0.5, 0.5, -1.0), (0.1, 1.0 / 3.0, 2.5),
]
CELLS = [
    ("hexahedron", [0, 1, 2, 3, 4, 5, 6, 7]),
    ("wedge", [1, 8, 2, 5, 9, 6]),
    ("pyramid", [0, 3, 2, 1, 10]),
    ("tetra", [4, 5, 7, 11]),
    ("triangle", [4, 5, 6]),
    ("quad", [0, 1, 5, 4]),
    ("line", [0, 8]),
    ("vertex", [11]),
]


def mesh(points=POINTS, cells=CELLS):
    return meshio.Mesh(np.array(points, dtype=np.float64),
                       [(t, np.array([n], dtype=np.int64)) for t, n in cells])


def path(name):
    return os.path.join(HERE, name)


def main():
    meshio.write(path("meshio_reference.exo"), mesh(), file_format="exodus")
    meshio.write(path("bad_hex20.exo"), mesh(POINTS + [(3.0, 3.0, 3.0)] * 8, [("hexahedron20", list(range(20)))]),
                 file_format="exodus")
    meshio.write(path("bad_nsided.exo"), mesh(), file_format="exodus")
    with netCDF4.Dataset(path("bad_nsided.exo"), "a") as nc:
        nc.variables["connect3"].elem_type = "NSIDED"
    meshio.write(path("bad_node_index.exo"), mesh(POINTS, CELLS[:3] + [("tetra", [4, 5, 7, 12])]), file_format="exodus")
    nan = list(POINTS)
    nan[5] = (1.0, float("nan"), 1.0)
    meshio.write(path("bad_nan.exo"), mesh(nan), file_format="exodus")
    with open(path("not_exodus.exo"), "w") as f:
        f.write("this is not a netCDF file\n")


if __name__ == "__main__":
    sys.exit(main())
