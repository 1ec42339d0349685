#pragma once
/// \file mesh.h
/// Forwarding header, kept for one release: the mesh model moved to the `dfnkit::mesh`
/// target (dfnkit/mesh/mesh.h, namespace dfn). Include that instead.

#include "dfnkit/mesh/mesh.h"

namespace dfn::io {
using dfn::CellType;
using dfn::kCellTypeCount;
using dfn::Mesh;
using dfn::PhysicalGroup;
using dfn::Point3;
using dfn::cell_dimension;
using dfn::cell_node_count;
using dfn::from_gmsh_type;
using dfn::from_vtk_type;
using dfn::gmsh_type;
using dfn::to_string;
using dfn::vtk_type;
}  // namespace dfn::io
