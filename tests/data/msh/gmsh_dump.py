# Prints what Gmsh's own reader (its Python API) sees in a .msh file, in a plain text form
# that tests/test_msh.cpp compares with dfnkit's reader:
#   nodes N / TAG X Y Z            (coordinates as repr(): shortest round-trip decimal)
#   elements M / TAG TYPE DIM ENTITY PHYSICALS NODE_TAGS...   (PHYSICALS: comma list or -)
#   groups G / DIM TAG NAME        (named physical groups only)
#   data K / TAG VALUE             (the view named "coarse_id", if any)
# Usage: python3 gmsh_dump.py FILE.msh
import sys

import gmsh

gmsh.initialize()
gmsh.option.setNumber("General.Terminal", 0)
gmsh.open(sys.argv[1])
out = []
tags, coords, _ = gmsh.model.mesh.getNodes(-1, -1, False, False)
out.append("nodes %d" % len(tags))
for i, t in enumerate(tags):
    out.append("%d %r %r %r" % (t, coords[3 * i], coords[3 * i + 1], coords[3 * i + 2]))
elements = []
for dim, etag in gmsh.model.getEntities():
    phys = list(gmsh.model.getPhysicalGroupsForEntity(dim, etag))
    ptext = ",".join(str(p) for p in phys) if phys else "-"
    types, etags, enodes = gmsh.model.mesh.getElements(dim, etag)
    for ty, et, en in zip(types, etags, enodes):
        k = len(en) // len(et) if len(et) else 0
        for j, t in enumerate(et):
            nodes = " ".join(str(n) for n in en[j * k:(j + 1) * k])
            elements.append("%d %d %d %d %s %s" % (t, ty, dim, etag, ptext, nodes))
out.append("elements %d" % len(elements))
out.extend(elements)
groups = []
for dim, ptag in gmsh.model.getPhysicalGroups():
    name = gmsh.model.getPhysicalName(dim, ptag)
    if not name and gmsh.model.getPhysicalName(dim, -ptag):
        # Gmsh lists a negative physical tag (the file's "2 -3 outlet") as 3 but keeps its
        # name under -3.
        ptag, name = -ptag, gmsh.model.getPhysicalName(dim, -ptag)
    if name:
        groups.append("%d %d %s" % (dim, ptag, name))
out.append("groups %d" % len(groups))
out.extend(groups)
data = []
for v in gmsh.view.getTags():
    name = gmsh.option.getString("View[%d].Name" % gmsh.view.getIndex(v))
    if name == "coarse_id":
        _, dtags, values, _, _ = gmsh.view.getModelData(v, 0)
        for t, val in zip(dtags, values):
            data.append("%d %r" % (t, val[0]))
out.append("data %d" % len(data))
out.extend(data)
gmsh.finalize()
sys.stdout.write("\n".join(out) + "\n")
