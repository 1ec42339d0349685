"""Prints Gmsh's inverse condition number of each tetrahedron of a text file.

Input: one tetrahedron per line, 12 numbers (four corners x, y, z). Output: one number per
line, Gmsh's AnalyseMeshQuality "ICN" of that element (Gmsh 4.8 reports its magnitude; the
sign of SICN is the orientation's). Used by tests/test_quality.cpp.
"""
import sys

import gmsh

tets = [[float(v) for v in line.split()] for line in open(sys.argv[1]) if line.strip()]
gmsh.initialize()
gmsh.option.setNumber("General.Terminal", 0)
gmsh.model.add("tets")
volume = gmsh.model.addDiscreteEntity(3)
coords, nodes, elements = [], [], []
for i, t in enumerate(tets):
    coords += t
    nodes += [4 * i + k + 1 for k in range(4)]
    elements.append(i + 1)
gmsh.model.mesh.addNodes(3, volume, nodes, coords)
gmsh.model.mesh.addElements(3, volume, [4], [elements], [nodes])
gmsh.plugin.setNumber("AnalyseMeshQuality", "ICNMeasure", 1)
gmsh.plugin.setNumber("AnalyseMeshQuality", "CreateView", 1)
gmsh.plugin.setNumber("AnalyseMeshQuality", "DimensionOfElements", 3)
gmsh.plugin.run("AnalyseMeshQuality")
view = gmsh.view.getTags()[-1]
_, tags, data, _, _ = gmsh.view.getModelData(view, 0)
values = dict(zip(tags, (d[0] for d in data)))
for e in elements:
    print(repr(values[e]))
gmsh.finalize()
