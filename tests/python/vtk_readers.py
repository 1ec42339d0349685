"""Reads the .vtu and .vtk files dfnconvert writes with VTK's own readers, the ones ParaView
uses (vtkXMLUnstructuredGridReader, vtkUnstructuredGridReader; Debian python3-vtk9), and
compares them, cell by cell, with meshio's reading of the .msh of the same mesh: points,
cell types and nodes, the cell data coarse_id, physical, dim and entity, and the groups
(field data name -> (tag, dim)). The files: .vtu uncompressed and zlib (dfnconvert convert),
.vtk ASCII and BINARY (convert), and .vtk and zlib .vtu straight from dfnconvert mesh.

usage: vtk_readers.py DFNCONVERT DATA_DIR SCRATCH_DIR
Exit status 77 (skipped) when python3-vtk9, python3-meshio or numpy is missing.
"""
import os
import subprocess
import sys

try:
    import numpy as np
    import meshio
    import vtk
except ImportError as e:  # CI installs them (scripts/install-deps.sh)
    print("skipped: %s" % e)
    sys.exit(77)

# meshio cell type -> VTK cell type, and the VTK node order of a wedge (docs/formats.md).
VTK_TYPE = {"vertex": 1, "line": 3, "triangle": 5, "quad": 9, "tetra": 10, "hexahedron": 12, "wedge": 13, "pyramid": 14}
DIM = {1: 0, 3: 1, 5: 2, 9: 2, 10: 3, 12: 3, 13: 3, 14: 3}
WEDGE_VTK = [0, 2, 1, 3, 5, 4]

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL: " + what)
    return ok


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        print(r.stdout, r.stderr)
        sys.exit("failed: " + " ".join(cmd))


def read_vtk(path):
    """What VTK reads: points, [(type, nodes)], {array: values} for cells, points, field data."""
    reader = vtk.vtkUnstructuredGridReader() if path.endswith(".vtk") else vtk.vtkXMLUnstructuredGridReader()
    events = []
    for ev in ("ErrorEvent", "WarningEvent"):
        reader.AddObserver(ev, lambda obj, e: events.append(e))
    reader.SetFileName(path)
    if path.endswith(".vtk"):
        reader.ReadAllFieldsOn()
    reader.Update()
    check(not events, "%s: VTK reported %s" % (path, events))
    g = reader.GetOutput()
    points = np.array([g.GetPoint(i) for i in range(g.GetNumberOfPoints())])
    ids = vtk.vtkIdList()
    cells = []
    for c in range(g.GetNumberOfCells()):
        g.GetCellPoints(c, ids)
        cells.append((g.GetCellType(c), tuple(ids.GetId(k) for k in range(ids.GetNumberOfIds()))))

    def arrays(data):
        out = {}
        for i in range(data.GetNumberOfArrays()):
            a = data.GetAbstractArray(i)
            out[a.GetName()] = [int(a.GetTuple(t)[k]) for t in range(a.GetNumberOfTuples())
                                for k in range(a.GetNumberOfComponents())]
        return out

    return points, cells, arrays(g.GetCellData()), arrays(g.GetPointData()), arrays(g.GetFieldData())


def reference(msh):
    """meshio's reading of the .msh, in the terms of read_vtk."""
    m = meshio.read(msh)
    cells = []
    for b in m.cells:
        t = VTK_TYPE[b.type]
        for row in b.data:
            nodes = [int(v) for v in row]
            if b.type == "wedge":
                nodes = [nodes[k] for k in WEDGE_VTK]
            cells.append((t, tuple(nodes)))
    cat = lambda name: [int(v) for v in np.concatenate(m.cell_data[name])]
    cell_data = {"physical": cat("gmsh:physical"), "entity": cat("gmsh:geometrical"), "coarse_id": cat("coarse_id"),
                 "dim": [DIM[t] for t, _ in cells]}
    groups = {name: [int(v[0]), int(v[1])] for name, v in m.field_data.items()}
    return m.points, cells, cell_data, groups


def compare(path, ref):
    points, cells, cell_data, groups = ref
    got_points, got_cells, got_cd, got_pd, got_fd = read_vtk(path)
    print("%s: %d points, %d cells, cell data %s, %d groups" % (os.path.basename(path), len(got_points), len(got_cells),
                                                               sorted(got_cd), len(got_fd)))
    check(got_points.shape == points.shape and np.array_equal(got_points, points), path + ": points")
    check(len(got_cells) == len(cells), "%s: %d cells, expected %d" % (path, len(got_cells), len(cells)))
    bad = [c for c in range(min(len(cells), len(got_cells))) if got_cells[c] != cells[c]]
    check(not bad, "%s: %d cells differ in type or nodes, first %s" % (path, len(bad), bad[:1]))
    check(sorted(got_cd) == sorted(cell_data), "%s: cell data %s, expected %s" % (path, sorted(got_cd), sorted(cell_data)))
    for name, values in cell_data.items():
        check(got_cd.get(name) == values, "%s: cell data %s" % (path, name))
    check(got_pd == {}, "%s: point data %s, expected none" % (path, sorted(got_pd)))
    check(got_fd == groups, "%s: groups %s, expected %s" % (path, got_fd, groups))
    return got_points, got_cells, got_cd, got_fd


def main():
    dfnconvert, data, scratch = sys.argv[1:4]
    os.makedirs(scratch, exist_ok=True)
    fractures = os.path.join(data, "berre2021", "csv", "case2.csv")
    mesh = [dfnconvert, "-q", "mesh", "--box", "0,0,0,1,1,1", "--cells", "2,2,2", "--fractures", fractures,
            "--tol-dist", "0.1", "--tol-angle", "0.1"]
    msh = os.path.join(scratch, "case2.msh")
    run(mesh + ["-o", msh])
    ref = reference(msh)
    check(any(t == 10 for t, _ in ref[1]) and any(t == 5 for t, _ in ref[1]), "the mesh has tetrahedra and triangles")
    check(any(name.startswith("fracture") for name in ref[3]), "the mesh has fracture groups: %s" % sorted(ref[3]))

    outputs = {
        "case2.vtu": [],
        "case2_zlib.vtu": ["--vtu-compression", "zlib"],
        "case2_ascii.vtk": ["--ascii"],
        "case2_binary.vtk": [],
    }
    seen = {}
    for name, extra in outputs.items():
        path = os.path.join(scratch, name)
        run([dfnconvert, "-q", "convert", msh, path] + extra)
        seen[name] = compare(path, ref)
    with open(os.path.join(scratch, "case2_zlib.vtu"), "rb") as f:
        check(b'compressor="vtkZLibDataCompressor"' in f.read(400), "case2_zlib.vtu names its compressor")
    with open(os.path.join(scratch, "case2_binary.vtk"), "rb") as f:
        check(f.read(60).split(b"\n")[2] == b"BINARY", "case2_binary.vtk is BINARY")

    # The mesh command writes the same mesh straight to .vtk and zlib .vtu.
    for name, extra in {"direct.vtk": [], "direct_zlib.vtu": ["--vtu-compression", "zlib"]}.items():
        path = os.path.join(scratch, name)
        run(mesh + ["-o", path] + extra)
        compare(path, ref)

    sizes = {n: os.path.getsize(os.path.join(scratch, n)) for n in outputs}
    print("sizes: " + ", ".join("%s %d" % kv for kv in sizes.items()))
    if failures:
        sys.exit("%d checks failed" % len(failures))
    print("all checks passed")


if __name__ == "__main__":
    main()
