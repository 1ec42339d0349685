#pragma once
/// \file small_fracture.h
/// Fractures that cross no rib of the mesh (the first limitation of thesis chapter 5): the
/// plane of such a polygon may cut ribs, but every rib with ends on both sides misses the
/// polygon, so the usual selection of intersected polyhedra finds none.
///
/// The polyhedra such a polygon touches are found instead
/// - by its edges: the polyhedra on both sides of every youngest face that a polygon edge
///   meets (the exact segment–triangle test of the insertion, over faces with a straddling
///   rib, the only ones that can meet the plane);
/// - when no face is met, the polygon lies inside one polyhedron (or outside the mesh): the
///   alive polyhedra whose closure contains its centroid (then a corner), by exact point
///   location among the polyhedra around the straddling ribs.
/// Every straddling rib of their shells is then taken as intersected, without the
/// point-in-polygon test, and the insertion goes on as for an extended limit restricted to
/// these polyhedra: their whole cross-sections become the surface, which a recovered limit
/// then cuts back to the polygon. A truncated limit keeps only polyhedra the polygon
/// covers, so a small truncated fracture is left out (with a warning).
///
/// Why only polyhedra around straddling ribs are located: a point of the plane strictly inside
/// a polyhedron has shell nodes strictly above and strictly below the plane near it, and the
/// shell's edge graph is connected, so one of its ribs straddles the plane (binary sides). A
/// polyhedron without a straddling rib can contain the polygon only on its boundary, and then
/// has no cross-section to mesh anyway.

#include <cstdint>
#include <span>
#include <vector>

#include "dfnkit/kernel/point.h"
#include "dfnkit/mesher/fracture_insertion.h"
#include "dfnkit/mesher/skeleton_mesh.h"

namespace dfn::mesher {

/// Where a point lies with respect to a polyhedron, exactly.
enum class PointLocation : std::uint8_t { Outside, Boundary, Inside };

/// Location of q with respect to alive polyhedron p: its youngest shell, each quadrilateral
/// taken as the two triangles of the volume mesh's smallest-id diagonal (quad_diagonal), so
/// neighbours agree. A convex polyhedron whose quadrilaterals are exactly planar: q is on the
/// inner side of (or on) every shell triangle's plane (kernel::orient3d). Otherwise, or with
/// `force_parity`: q on a shell triangle is Boundary, else the parity of the crossings of a
/// segment from q to a point beyond the shell's bounding box decides; when the segment meets
/// a triangle's edge or vertex, or lies in a triangle's plane, another direction is tried.
/// Throws kernel::AssertionError if 64 directions all are degenerate.
PointLocation locate_in_polyhedron(const SkeletonMesh& m, Index p, const kernel::Point3& q,
                                   bool force_parity = false);

/// The polyhedra among `candidates` (alive) whose closure contains q: a bounding-box filter,
/// then locate_in_polyhedron. Sorted, without repeats.
std::vector<Index> polyhedra_containing(const SkeletonMesh& m, std::span<const Index> candidates,
                                        const kernel::Point3& q);

// The selection itself, small_fracture_polyhedra, is private to the insertion
// (mesher/src/insertion_steps.h): it reads the insertion's scratch and spatial index.

}  // namespace dfn::mesher
