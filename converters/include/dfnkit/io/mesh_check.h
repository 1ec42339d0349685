#pragma once
/// \file mesh_check.h
/// Forwarding header, kept for one release: check_mesh is part of the mesh model now
/// (dfnkit/mesh/mesh_check.h, namespace dfn).

#include "dfnkit/io/mesh.h"
#include "dfnkit/mesh/mesh_check.h"

namespace dfn::io {
using dfn::check_mesh;
using dfn::format_report;
using dfn::MeshCheckReport;
}  // namespace dfn::io
