#pragma once
/// \file sides.h
/// The sides of the eight cell types, numbered as in NeoPZ (thesis 2.4.1): sides
/// 0..N-1 go from the corners to the edges, then the faces, and the last side is the
/// element's interior. Corner order is Gmsh's for every topology (it coincides with NeoPZ's),
/// so a cell of a Mesh needs no reordering.
///
/// The side tables are data, not code: `side_corners(t, s)` lists the local corners of side
/// s in the order NeoPZ uses (for faces this order is not always outward; see
/// `face_points_outward`).

#include <array>
#include <cstdint>
#include <span>

#include "dfnkit/mesh/cell_type.h"

namespace dfn {

/// Number of sides of all dimensions, the interior included (Table 2.1 of the thesis).
int side_count(CellType t);
/// Number of sides of dimension d (0..3).
int side_count(CellType t, int d);
/// Index of the first side of dimension d (the sides of one dimension are consecutive).
int first_side(CellType t, int d);
/// Dimension of side s.
int side_dimension(CellType t, int s);
/// Topology of side s (a corner is a Point, an edge a Line, ...).
CellType side_topology(CellType t, int s);
/// Local corners of side s, in NeoPZ's order. For the interior, all corners.
std::span<const std::uint8_t> side_corners(CellType t, int s);
/// The edge side joining local corners a and b, or -1 when they are not joined by an edge.
int edge_between(CellType t, int a, int b);

/// For a face side f of a 3D topology: does the normal of its corner loop (right-hand rule,
/// as side_corners lists them) point out of the reference element? Computed once from the
/// reference coordinates; a positively oriented element keeps it.
bool face_points_outward(CellType t, int f);

/// Coordinates of corner k in the reference element (unit cube [0,1]^3 for hexahedra; the
/// unit simplex, prism and pyramid otherwise), for tests and orientation tables.
std::array<double, 3> reference_corner(CellType t, int k);

}  // namespace dfn
