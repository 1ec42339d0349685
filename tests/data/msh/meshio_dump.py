# Prints what meshio reads from a .msh file, in file order, for tests/test_msh.cpp:
#   points N / X Y Z                         (repr(): shortest round-trip decimal)
#   cells M / TYPE PHYSICAL ENTITY NODE_INDICES...   (Gmsh type; 0-based nodes; - when absent)
#   groups G / DIM TAG NAME
#   data K / VALUE                           (cell data "coarse_id", if any, cell order)
# Usage: python3 meshio_dump.py FILE.msh
import sys
import warnings

import meshio
import meshio.gmsh._gmsh22 as _gmsh22

warnings.simplefilter("ignore")

# meshio 5.0's .msh 2.2 reader splits $ElementData with len() of (type, array) tuples (2 each)
# instead of the block sizes, so it cannot read element data; give it the sizes it meant.
_split = _gmsh22.cell_data_from_raw


def _split_by_block_sizes(cells, raw):
    return _split([meshio.CellBlock(*c) if isinstance(c, tuple) else c for c in cells], raw)


_gmsh22.cell_data_from_raw = _split_by_block_sizes

GMSH_TYPES = {"vertex": 15, "line": 1, "triangle": 2, "quad": 3, "tetra": 4,
              "hexahedron": 5, "wedge": 6, "pyramid": 7}
m = meshio.read(sys.argv[1], file_format="gmsh")
out = ["points %d" % len(m.points)]
for p in m.points:
    out.append("%r %r %r" % (float(p[0]), float(p[1]), float(p[2])))
rows = []
phys = m.cell_data.get("gmsh:physical")
geom = m.cell_data.get("gmsh:geometrical")
coarse = m.cell_data.get("coarse_id")
data = []
for b, block in enumerate(m.cells):
    for j, cell in enumerate(block.data):
        p = str(int(phys[b][j])) if phys is not None else "-"
        g = str(int(geom[b][j])) if geom is not None else "-"
        rows.append("%d %s %s %s" % (GMSH_TYPES[block.type], p, g, " ".join(str(int(i)) for i in cell)))
        if coarse is not None:
            data.append("%r" % float(coarse[b][j]))
out.append("cells %d" % len(rows))
out.extend(rows)
groups = []
for name, (tag, dim) in m.field_data.items():
    groups.append("%d %d %s" % (int(dim), int(tag), name))
out.append("groups %d" % len(groups))
out.extend(groups)
out.append("data %d" % len(data))
out.extend(data)
sys.stdout.write("\n".join(out) + "\n")
