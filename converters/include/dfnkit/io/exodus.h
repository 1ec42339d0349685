#pragma once
/// \file exodus.h
/// Exodus II (.exo, .e): the netCDF-based format of Sandia's SEACAS tools, MOOSE, Cubit and
/// ParaView's IOSS reader. Written and read with the exodusII C library.
///
/// What dfnkit writes:
/// - coordinates (3D), in double precision;
/// - one element block per (dimension, physical tag, cell type) with cells, in the order the
///   blocks first appear in the mesh. Block id = the physical tag when it is positive and
///   names only this block, else a fresh id above all tags. Block name = the physical group's
///   name, or "block_<dim>_<tag>" for a tag without a named group. Every block carries the
///   property PHYSICAL = its physical tag (0 = none).
/// - element types TETRA, HEX8, WEDGE, PYRAMID, TRI3, QUAD4, BAR2, SPHERE (node orders of
///   Exodus and Gmsh agree for first-order cells, so no permutation is needed);
/// - side sets (ss_names = the group names), when the mesh has volume cells: one per named
///   2D group whose every face is a side of one or two volume cells (domain boundary groups,
///   fractures, the coarse skeleton), as (element, side) pairs in Exodus' side numbering.
///   An interior face lists one cell: the one on the side its normal points to once oriented
///   along +the group's dominant axis (exact predicates; docs/formats.md);
/// - node sets (ns_names): one per named group of dimension 0 or 1 and per fracture surface
///   (dfnkit/mesh/group_names.h, either scheme), the group's nodes ascending. A side set and a
///   node set of one group share an id; different groups never do;
///   (named group here: a name that is not only spaces nor the block's default name, and a
///   nonzero tag: the groups reading takes back from the blocks);
/// - element variables at one time step (t = 0): `coarse_id` (Mesh::cell_coarse_id, -1 when
///   unknown), `physical` (the physical tag) and `dim` (the cell's dimension) always,
///   `entity` (Mesh::cell_entity) when any entity is nonzero;
/// - node and element id maps (node_num_map, elem_num_map) when the mesh has node or cell tags;
/// - an element map named "dfnkit_cell_order" (cell index + 1 of each element in block order)
///   when blocking changed the cell order, so that reading restores it.
/// 64-bit integers are stored (netCDF-4 file) only when a tag or count needs them.
///
/// Reading skips the side sets and node sets that repeat a group of the blocks (dfnkit's
/// own) and turns the others into groups with fresh tags: a side set's sides into triangles
/// or quadrangles, a node set's nodes into point cells (docs/formats.md).
///
/// Reading takes blocks of the types above by their usual names (TETRA/TET, HEX, WEDGE,
/// PYRAMID/PYRA, TRI/TRIANGLE/TRISHELL, QUAD/SHELL, BAR/BEAM/TRUSS/EDGE, SPHERE/CIRCLE/POINT,
/// with or without the first-order node count suffix); a block with another node count (e.g.
/// HEX20) is a ParseError naming the block. Physical tag = PHYSICAL property, else the block
/// id; block names become physical groups unless they are "block_<dim>_<tag>" of their own
/// block. A round trip is exact except that: physical groups without cells are not stored;
/// groups come back in block order; node or element id maps equal to 1..N read back as empty
/// tags; coarse ids that are all -1 read back as an empty Mesh::cell_coarse_id.

#include <string>

#include "dfnkit/io/mesh.h"

namespace dfn::io {

/// Writes `mesh` to `path` as Exodus II. The library writes a temporary file beside `path`
/// that is renamed over it on success and removed on failure. Throws FileError when the
/// library reports an error (the message names the call), dfn::kernel::InputError when the
/// mesh cannot be represented (inconsistent arrays, a group name longer than 255 characters).
void write_exodus(const Mesh& mesh, const std::string& path);

/// Reads an Exodus II file. Throws FileError when it cannot be opened, ParseError (naming the
/// file, the block and what is wrong) when its content is not usable. The result satisfies
/// Mesh::is_valid().
Mesh read_exodus(const std::string& path);

}  // namespace dfn::io
