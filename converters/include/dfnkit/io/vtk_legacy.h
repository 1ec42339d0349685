#pragma once
/// \file vtk_legacy.h
/// Legacy VTK files (.vtk, "# vtk DataFile Version 4.2", DATASET UNSTRUCTURED_GRID), for
/// tools that read no XML: written only (dfnkit reads .vtu, not .vtk).
///
/// The file holds what a .vtu from write_vtu holds (vtu.h), as the legacy format spells it:
/// - POINTS as double; CELLS (a count, then the node indices, VTK node order: prisms are
///   permuted as in .vtu) and CELL_TYPES;
/// - CELL_DATA as one FIELD of the arrays coarse_id (-1 everywhere when
///   Mesh::cell_coarse_id is empty), physical (int), dim (unsigned_char), entity (int) and,
///   when Mesh::cell_tags is not empty, element_tag;
/// - POINT_DATA node_tag when Mesh::node_tags is not empty. coarse_id, element_tag and
///   node_tag are int when all their values fit 32 bits (readers of 4.2 that lack
///   vtktypeint64, such as meshio 5.0, read them then), else vtktypeint64;
/// - the physical groups as dataset FIELD data, one int array of (tag, dim) per group named
///   after it (meshio's field_data convention). Legacy names cannot hold blanks: bytes below
///   '!' or above '~', '"' and '%' are written %XX (two hex digits), which VTK's reader
///   (vtkDataReader::DecodeString, used by ParaView) turns back into the byte.
///
/// ASCII writes the shortest digits that read back exactly; BINARY writes big-endian values,
/// as the format requires. Version 4.2 (not 5.1) is read by every VTK-based tool, old ones
/// too; it stores CELLS as 32-bit integers, so a mesh whose node count or CELLS size exceeds
/// 2^31 - 1 is refused (write a .vtu).

#include <functional>
#include <iosfwd>
#include <string>

#include "dfnkit/io/mesh.h"

namespace dfn::io {

/// Options of write_vtk_legacy.
struct VtkLegacyWriteOptions {
  bool binary = true;  ///< BINARY (big-endian), else ASCII
  /// Called with the fraction written so far, in [0, 1]; may throw to cancel.
  std::function<void(double)> progress;
};

/// Writes `mesh` to `path` as a legacy .vtk; the file appears whole or not at all. Throws
/// FileError when it cannot be written, dfn::kernel::InputError when the mesh's arrays are
/// inconsistent or it cannot be a legacy file (a group with an empty name, sizes above 2^31 - 1).
void write_vtk_legacy(const Mesh& mesh, const std::string& path, const VtkLegacyWriteOptions& options = {});

/// The same bytes to a stream.
void write_vtk_legacy(const Mesh& mesh, std::ostream& out, const VtkLegacyWriteOptions& options = {});

}  // namespace dfn::io
