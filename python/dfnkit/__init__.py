"""dfnkit: two-scale tetrahedral meshes of discrete fracture networks, from Python.

    import dfnkit, numpy as np
    fractures = [np.array([[0.5, 0, 0], [0.5, 1, 0], [0.5, 1, 1], [0.5, 0, 1]])]
    m = dfnkit.mesh(box=(0, 0, 0, 1, 1, 1), cells=(2, 2, 2), cell_type="tet", fractures=fractures)
    m.points, m.tetrahedra, m.coarse_ids, m.groups["fracture_0"].elements
    m.write("out.msh"); dfnkit.check(m).ok

The arrays are NumPy views of the C++ mesh (no copies, read-only); they keep it alive.
Licence: AGPL-3.0-or-later (the extension links dfnkit's mesher; LICENSES.md). API: docs/python.md.
"""
from ._dfnkit import Error, FileError, InputError
from ._mesh import Group, Mesh, read
from ._fractures import Fractures, generate, read_fractures
from ._api import CheckReport, MeshWarning, check, mesh

__all__ = ["mesh", "read", "check", "generate", "read_fractures", "Mesh", "Group", "Fractures", "CheckReport",
           "Error", "InputError", "FileError", "MeshWarning"]
__version__ = "0.1.0"
