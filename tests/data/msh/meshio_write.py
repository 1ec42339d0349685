# Rewrites a .msh file with meshio's own writers, adding a cell field "coarse_id"
# (cell index modulo 7, as floats), so that tests/test_msh.cpp can read what meshio writes.
# Usage: python3 meshio_write.py IN.msh OUT.msh gmsh22|gmsh ascii|binary
import sys
import warnings

import meshio
import numpy as np

warnings.simplefilter("ignore")
m = meshio.read(sys.argv[1], file_format="gmsh")
k = 0
coarse = []
for block in m.cells:
    coarse.append((np.arange(k, k + len(block.data)) % 7).astype(float))
    k += len(block.data)
m.cell_data["coarse_id"] = coarse
meshio.write(sys.argv[2], m, file_format=sys.argv[3], binary=(sys.argv[4] == "binary"))
