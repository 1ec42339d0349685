#!/usr/bin/env python3
"""Generates the .vtu test files in this folder (run with Debian's python3, which has meshio).

The reference mesh below is the one tests/test_vtu.cpp builds as reference_mesh(): one cell
of every first-order type, node order Gmsh's (meshio's), with tags and the cell fields dfnkit
writes. Files:
  meshio_ascii.vtu, meshio_binary_uint32.vtu, meshio_binary_uint64.vtu  written by meshio
  meshio_zlib.vtu                      meshio's default (zlib-compressed, UInt32 headers)
  vtk_appended_base64.vtu              appended base64, header and data encoded apart (VTK)
  big_endian_raw.vtu                   BigEndian, UInt32 headers, raw appended, Float32 points
  paraview_ascii.vtu                   ASCII with comments, InformationKey children, no header_type
  two_pieces.vtu                       the mesh split in two Pieces
  bad_*.vtu                            one defect each (see tests/test_vtu.cpp)
"""
import base64
import os
import struct
import sys

import meshio
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))

POINTS = [
    (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (1.0, 1.0, 0.0), (0.0, 1.0, 0.0),
    (0.0, 0.0, 1.0), (1.0, 0.0, 1.0), (1.0, 1.0, 1.0), (0.0, 1.0, 1.0),
    (2.0, 0.0, 0.0), (2.0, 0.0, 1.0), (0.5, 0.5, -1.0), (0.1, 1.0 / 3.0, 2.5),
]
# (meshio type, VTK type, nodes in Gmsh order)
CELLS = [
    ("hexahedron", 12, [0, 1, 2, 3, 4, 5, 6, 7]),
    ("wedge", 13, [1, 8, 2, 5, 9, 6]),
    ("pyramid", 14, [0, 3, 2, 1, 10]),
    ("tetra", 10, [4, 5, 7, 11]),
    ("triangle", 5, [4, 5, 6]),
    ("quad", 9, [0, 1, 5, 4]),
    ("line", 3, [0, 8]),
    ("vertex", 1, [11]),
]
PHYSICAL = [1, 1, 2, 2, 10, 11, 20, 0]
ENTITY = [5, 6, 7, 8, 9, 10, 11, 12]
COARSE = [0, 0, 1, 2, -1, -1, -1, -1]
ELEMENT_TAG = [10, 11, 12, 13, 14, 15, 16, 17]
NODE_TAG = [101 + i for i in range(len(POINTS))]
WEDGE_VTK = [0, 2, 1, 3, 5, 4]


def meshio_mesh():
    cells = [(t, np.array([n], dtype=np.int64)) for t, _, n in CELLS]
    one = lambda v, dt: [np.array([x], dtype=dt) for x in v]
    return meshio.Mesh(
        np.array(POINTS, dtype=np.float64),
        cells,
        point_data={"node_tag": np.array(NODE_TAG, dtype=np.int64)},
        cell_data={
            "coarse_id": one(COARSE, np.int64),
            "physical": one(PHYSICAL, np.int32),
            "entity": one(ENTITY, np.int32),
            "element_tag": one(ELEMENT_TAG, np.int64),
        },
    )


def vtk_connectivity(cells):
    conn, offsets, types = [], [], []
    for _, vtk, nodes in cells:
        if vtk == 13:
            nodes = [nodes[i] for i in WEDGE_VTK]
        conn += nodes
        offsets.append(len(conn))
        types.append(vtk)
    return conn, offsets, types


def write(name, text):
    mode = "wb" if isinstance(text, bytes) else "w"
    with open(os.path.join(HERE, name), mode) as f:
        f.write(text)


def ascii_file(points, cells, extra_cell_data="", header='<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian">',
               npoints=None, ncells=None):
    conn, offsets, types = vtk_connectivity(cells)
    npoints = len(points) if npoints is None else npoints
    ncells = len(cells) if ncells is None else ncells
    pts = "\n".join(" ".join(repr(c) for c in p) for p in points)
    return f"""<?xml version="1.0"?>
{header}
  <UnstructuredGrid>
    <Piece NumberOfPoints="{npoints}" NumberOfCells="{ncells}">
      <Points>
        <DataArray type="Float64" Name="Points" NumberOfComponents="3" format="ascii">
{pts}
        </DataArray>
      </Points>
      <Cells>
        <DataArray type="Int64" Name="connectivity" format="ascii">
{" ".join(map(str, conn))}
        </DataArray>
        <DataArray type="Int64" Name="offsets" format="ascii">
{" ".join(map(str, offsets))}
        </DataArray>
        <DataArray type="UInt8" Name="types" format="ascii">
{" ".join(map(str, types))}
        </DataArray>
      </Cells>{extra_cell_data}
    </Piece>
  </UnstructuredGrid>
</VTKFile>
"""


def main():
    m = meshio_mesh()
    meshio.write(os.path.join(HERE, "meshio_ascii.vtu"), m, binary=False)
    meshio.write(os.path.join(HERE, "meshio_binary_uint32.vtu"), meshio_mesh(), binary=True, compression=None)
    meshio.write(os.path.join(HERE, "meshio_binary_uint64.vtu"), meshio_mesh(), binary=True, compression=None,
                 header_type="UInt64")
    meshio.write(os.path.join(HERE, "meshio_zlib.vtu"), meshio_mesh(), binary=True)

    conn, offsets, types = vtk_connectivity(CELLS)
    flat = [c for p in POINTS for c in p]

    # Appended base64, VTK style: each block's UInt32 header encoded apart from its data.
    arrays = [
        ("Points", "Float64", 3, struct.pack("<%dd" % len(flat), *flat)),
        ("connectivity", "Int64", 1, struct.pack("<%dq" % len(conn), *conn)),
        ("offsets", "Int64", 1, struct.pack("<%dq" % len(offsets), *offsets)),
        ("types", "UInt8", 1, struct.pack("<%dB" % len(types), *types)),
        ("physical", "Int32", 1, struct.pack("<%di" % len(PHYSICAL), *PHYSICAL)),
    ]
    text, tags = "", {}
    for name, typ, nc, data in arrays:
        tags[name] = len(text)
        text += base64.b64encode(struct.pack("<I", len(data))).decode() + base64.b64encode(data).decode()

    def da(name):
        typ, nc = next((t, n) for a, t, n, _ in arrays if a == name)
        comp = f' NumberOfComponents="{nc}"' if nc != 1 else ""
        return f'<DataArray type="{typ}" Name="{name}"{comp} format="appended" offset="{tags[name]}"/>'

    write("vtk_appended_base64.vtu", f"""<?xml version="1.0"?>
<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian" header_type="UInt32">
  <UnstructuredGrid>
    <Piece NumberOfPoints="{len(POINTS)}" NumberOfCells="{len(CELLS)}">
      <PointData>
      </PointData>
      <CellData Scalars="physical">
        {da("physical")}
      </CellData>
      <Points>
        {da("Points")}
      </Points>
      <Cells>
        {da("connectivity")}
        {da("offsets")}
        {da("types")}
      </Cells>
    </Piece>
  </UnstructuredGrid>
  <AppendedData encoding="base64">
   _{text}
  </AppendedData>
</VTKFile>
""")

    # Big-endian raw appended with UInt32 headers, Float32 points, Int32 connectivity.
    flat32 = [float(np.float32(c)) for c in flat]
    arrays = [
        ("Points", "Float32", 3, struct.pack(">%df" % len(flat), *flat32)),
        ("connectivity", "Int32", 1, struct.pack(">%di" % len(conn), *conn)),
        ("offsets", "Int32", 1, struct.pack(">%di" % len(offsets), *offsets)),
        ("types", "UInt8", 1, struct.pack(">%dB" % len(types), *types)),
        ("coarse_id", "Int64", 1, struct.pack(">%dq" % len(COARSE), *COARSE)),
    ]
    raw, offs = b"", {}
    for name, typ, nc, data in arrays:
        offs[name] = len(raw)
        raw += struct.pack(">I", len(data)) + data

    def rda(name):
        typ, nc = next((t, n) for a, t, n, _ in arrays if a == name)
        comp = f' NumberOfComponents="{nc}"' if nc != 1 else ""
        return f'<DataArray type="{typ}" Name="{name}"{comp} format="appended" offset="{offs[name]}"/>'

    head = f"""<?xml version="1.0"?>
<VTKFile type="UnstructuredGrid" version="0.1" byte_order="BigEndian">
  <UnstructuredGrid>
    <Piece NumberOfPoints="{len(POINTS)}" NumberOfCells="{len(CELLS)}">
      <CellData>
        {rda("coarse_id")}
      </CellData>
      <Points>
        {rda("Points")}
      </Points>
      <Cells>
        {rda("connectivity")}
        {rda("offsets")}
        {rda("types")}
      </Cells>
    </Piece>
  </UnstructuredGrid>
  <AppendedData encoding="raw">
   _"""
    write("big_endian_raw.vtu", head.encode() + raw + b"\n  </AppendedData>\n</VTKFile>\n")

    # ParaView-like ASCII: comments, InformationKey children inside DataArrays, no header_type.
    pv = ascii_file(POINTS, CELLS, extra_cell_data="""
      <CellData>
        <!-- a comment between arrays -->
        <DataArray type="Int32" Name="gmsh:physical" format="ascii" RangeMin="0" RangeMax="20">
          <InformationKey name="COMPONENT_RANGE" location="vtkDataArray" length="2">
            <Value index="0">0</Value>
            <Value index="1">20</Value>
          </InformationKey>
          """ + " ".join(map(str, PHYSICAL)) + """
        </DataArray>
        <DataArray type="Float64" Name="temperature" format="ascii">1 2 3 4 5 6 7 8</DataArray>
      </CellData>""")
    write("paraview_ascii.vtu", pv.replace('<?xml version="1.0"?>\n', '<?xml version="1.0"?>\n<!-- written by hand, ParaView style -->\n'))

    # Two pieces: cells 0..3 with points 0..11, cells 4..7 with points 0..11 again.
    p1 = ascii_file(POINTS, CELLS[:4])
    p2 = ascii_file(POINTS, CELLS[4:])
    piece = lambda s: s[s.index("    <Piece"):s.index("  </UnstructuredGrid>")]
    write("two_pieces.vtu", p1[:p1.index("    <Piece")] + piece(p1) + piece(p2) + p1[p1.index("  </UnstructuredGrid>"):])

    # Bad files.
    quadratic = [("tetra10", 24, list(range(10)))]
    write("bad_celltype.vtu", ascii_file(POINTS, quadratic))
    nan_points = list(POINTS)
    nan_points[5] = (1.0, float("nan"), 1.0)
    write("bad_nan.vtu", ascii_file(nan_points, CELLS))
    write("bad_sizes.vtu", ascii_file(POINTS, CELLS, npoints=len(POINTS) + 1))
    bad_index = list(CELLS)
    bad_index[3] = ("tetra", 10, [4, 5, 7, 12])
    write("bad_index.vtu", ascii_file(POINTS, bad_index))
    write("bad_polydata.vtu", ascii_file(POINTS, CELLS).replace('type="UnstructuredGrid"', 'type="PolyData"'))
    b64 = open(os.path.join(HERE, "meshio_binary_uint32.vtu")).read()
    i = b64.index('Name="Points"')
    i = b64.index(">", i) + 20
    write("bad_base64.vtu", b64[:i] + "!" + b64[i + 1:])
    offs = ascii_file(POINTS, CELLS)
    i = offs.index('Name="offsets"')
    i = offs.index("\n", i) + 1
    j = offs.index(" ", i)
    write("bad_offsets.vtu", offs[:i] + "7" + offs[j:])  # the hexahedron ends at 7, not 8


if __name__ == "__main__":
    sys.exit(main())
