#pragma once
/// \file msh.h
/// Gmsh .msh files, format versions 2.2 and 4.1, ASCII and binary: read into a Mesh, write a
/// Mesh.
///
/// What is read and written:
/// - `$MeshFormat` (version, ASCII/binary, the binary endianness word; byte-swapped binary
///   files are read), `$PhysicalNames` (-> Mesh::physical_groups, in file order),
///   `$Entities` (4.1: the physical tags of each entity; bounding boxes are read and checked
///   for syntax only), `$Nodes`, `$Elements`, and `$ElementData` with the string tag
///   "coarse_id" (-> Mesh::cell_coarse_id: one integer-valued real per element, 0-based,
///   -1 = unknown). Every other section ($Comments, $NodeData, $Periodic, ...) is skipped.
/// - First-order elements of the types in mesh.h only. Second-order or unknown element types
///   are rejected with a ParseError naming the type and where it is.
/// - Node and element tags are kept as the file has them (any positive, unique values, in
///   any order); a reader leaves Mesh::node_tags / Mesh::cell_tags empty when the tags are
///   exactly 1..N in order, which is what "empty" means in mesh.h, so that reading what was
///   written gives back an equal Mesh.
///
/// Physical and elementary tags:
/// - 2.2: each element carries (physical, elementary) tags -> cell_physical, cell_entity
///   (missing tags read as 0). Gmsh writes a cell that belongs to several physical groups
///   once per group, with different element tags; those copies are read as separate cells.
/// - 4.1: the element's entity (dim, tag) gives cell_entity = tag and cell_physical = the
///   entity's first physical tag (0 when it has none, or when the entity is not listed in
///   `$Entities`, as Gmsh itself allows). A cell in several physical groups keeps the
///   first one.
/// - Writing 4.1: one entity per (dimension, entity tag) with its physical tag. When cells
///   of one (dimension, entity tag) carry different physical tags (which 4.1 cannot express),
///   the first physical tag seen keeps the entity tag and each other one gets a new entity
///   tag above the largest used in that dimension, so physical tags always survive; entity
///   tags then change for those cells. Nodes are written as one block on the entity of the
///   first cell of the highest dimension (node order is kept exactly), so node-to-entity
///   classification is not preserved.
///
/// Not taken (each a ParseError that says so): MSH 1, 3 and 4.0 files, partitioned 4.1 meshes
/// (`$PartitionedEntities`), a data size other than 8 (32-bit machines' binary files).
/// Lenient: tokens may be spread over lines, blank lines and CRLF line ends and
/// a UTF-8 byte order mark are accepted, header min/max tags are not checked, an element
/// block's entity need not be listed in `$Entities`.
///
/// Errors: bad input throws ParseError (file and line, or byte offset in binary files);
/// a file that cannot be opened throws FileError. Counts in headers are checked against the
/// bytes left before anything is allocated, so a corrupt count cannot exhaust memory.

#include <functional>
#include <string>
#include <string_view>

#include "dfnkit/io/mesh.h"

namespace dfn::io {

/// Progress of a long read or write: called with the fraction done, in [0, 1],
/// nondecreasing, about every 1 % of the work and once with exactly 1 at the end.
/// Exceptions it throws propagate out of the reader or writer (a writer then leaves no file).
using ProgressCallback = std::function<void(double fraction)>;

/// Options of read_msh and read_msh_buffer.
struct MshReadOptions {
  /// Optional progress report (fraction of the file parsed). Empty = none.
  ProgressCallback progress;
};

/// The .msh format version a writer produces.
enum class MshVersion {
  V22,  ///< MSH 2.2: elements carry (physical, elementary) tags; tags must fit in an int
  V41,  ///< MSH 4.1: entity blocks, 64-bit tags; what dfnkit writes by default
};

/// Options of write_msh and write_msh_buffer.
struct MshWriteOptions {
  MshVersion version = MshVersion::V41;
  /// Binary (native byte order, as Gmsh writes it) instead of ASCII.
  bool binary = false;
  /// Optional progress report (fraction of nodes and elements written). Empty = none.
  ProgressCallback progress;
  /// Threads formatting the long sections (0: all cores); the bytes are the same for any.
  int threads = 0;
};

/// Reads a Gmsh .msh file of version 2.2 (also 2.0 and 2.1, which share its layout) or 4.1,
/// ASCII or binary (detected from `$MeshFormat`).
/// \param path the file; error messages name it as given.
/// \returns a mesh with Mesh::is_valid() true.
/// \throws FileError when the file cannot be opened or read.
/// \throws ParseError on any bad content: other versions (the message names the version),
///   truncation, wrong counts, unknown or second-order element types, non-finite
///   coordinates, duplicate or undefined node/element tags, missing `$End...` lines, ...
Mesh read_msh(const std::string& path, const MshReadOptions& options = {});

/// Reads .msh content held in memory; the same as read_msh otherwise.
/// \param data the whole file's bytes.
/// \param name_for_messages the file name ParseError messages give.
/// \throws ParseError on bad content.
Mesh read_msh_buffer(std::string_view data, const std::string& name_for_messages,
                     const MshReadOptions& options = {});

/// Writes `mesh` as a Gmsh .msh file; the file appears whole or not at all
/// (AtomicOutputFile). Coordinates are written exactly (shortest round-trip decimal in
/// ASCII, raw doubles in binary), so read_msh gives back an equal Mesh, up to the entity
/// tag changes described in the file comment for 4.1.
/// \param path the output file.
/// \param options version, ASCII/binary, progress.
/// \throws dfn::kernel::InputError (before anything is written) when the mesh cannot be
///   written: it is not Mesh::is_valid(), a physical name contains a double quote or a line
///   break, a tag does not fit the format (2.2: node, element, physical and entity tags are
///   ints; element data tags are ints in both versions), or a coarse id is below -1 or
///   above 2^53.
/// \throws FileError when the file cannot be written.
void write_msh(const Mesh& mesh, const std::string& path, const MshWriteOptions& options = {});

/// Like write_msh, into memory.
/// \returns the file's bytes.
/// \throws dfn::kernel::InputError as write_msh.
std::string write_msh_buffer(const Mesh& mesh, const MshWriteOptions& options = {});

}  // namespace dfn::io
