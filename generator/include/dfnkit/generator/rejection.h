#pragma once
/// \file rejection.h
/// The FRAM-like rule (after Hyman et al. 2014, "Fracture size and transmissivity
/// correlations", and dfnWorks' FRAM) that decides whether a candidate fracture may join a
/// network at minimum feature size h. Whether two polygons meet, and where, is decided exactly
/// by the kernel (intersect_polygons); the distances compared with h are user-tolerance
/// measures in doubles, as TolDist is in the kernel's find_polygon_contact (whose
/// WithinTolerance is a distance of at most tol; its contact segment is not needed here).

#include <cstdint>
#include <vector>

#include "dfnkit/kernel/fracture_polygon.h"

namespace dfn::generator {

/// Why a candidate is refused next to an accepted fracture (None: it may stay).
enum class RejectionReason : std::uint8_t {
  None,
  TooClose,            ///< exactly disjoint, but closer than h (kernel ContactKind::WithinTolerance)
  Touching,            ///< they share a single point, or overlap in a common plane
  ShortIntersection,   ///< they cross along a segment shorter than h
  VertexClose,         ///< they cross, and a corner of one lies within h of the other
  EndNearEdge,         ///< they cross, and an end of the intersection lies inside a polygon within h of its boundary
  InvalidPolygon,      ///< the candidate's corners did not pass the kernel's polygon validation
};
inline constexpr int kRejectionReasons = 7;

const char* to_string(RejectionReason reason);

/// The rule, for a candidate and one accepted fracture:
/// - every corner of one farther than h from the other's plane, on one side: None (no exact
///   arithmetic);
/// - exactly disjoint: TooClose when their distance (corner against polygon, edge against
///   edge) is below h, else None;
/// - Intersecting in a point or a coplanar overlap: Touching; in a segment shorter than h:
///   ShortIntersection; a corner of either polygon within h of the other polygon (and not
///   on it, or on it: a corner on the other fracture is within 0): VertexClose; an end of the
///   intersection segment that is interior to a polygon but within h of its boundary, or
///   on the boundaries of both: EndNearEdge;
/// - else None.
/// The rule is symmetric in its two polygons. h must be > 0.
RejectionReason judge_pair(const kernel::FracturePolygon& candidate, const kernel::FracturePolygon& accepted,
                           double h);

/// The cheap part of the rule, for a candidate whose polygon is not built yet: true when the
/// candidate's corners and the accepted polygon lie on the two sides of a plane of one of
/// them (so they are exactly disjoint) and their distance is below h. judge_pair then says
/// TooClose too (up to rounding at the threshold).
bool too_close_across_a_plane(const std::vector<kernel::Point3>& candidate, const kernel::FracturePolygon& accepted,
                              double h);

/// Distance from p to the polygon (the lifted corners' polygon, measured in doubles).
double distance_to_polygon(const kernel::Point3& p, const kernel::FracturePolygon& polygon);

/// Distance from p, assumed in the polygon's plane, to the polygon's boundary (doubles).
double distance_to_boundary(const kernel::Point3& p, const kernel::FracturePolygon& polygon);

}  // namespace dfn::generator
