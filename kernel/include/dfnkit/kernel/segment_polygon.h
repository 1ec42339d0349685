#pragma once
/// \file segment_polygon.h
/// Does a rib (segment) cross a fracture polygon, and where? Decided exactly from
/// orientation predicates on the inputs: no intersection point is constructed.

#include "dfnkit/kernel/fracture_polygon.h"
#include "dfnkit/kernel/point.h"
#include "dfnkit/kernel/sign.h"

namespace dfn::kernel {

/// What a segment does with a polygon.
enum class CrossingKind : std::uint8_t {
  None,      ///< no common point (plane not reached, or reached outside the polygon)
  Interior,  ///< meets the polygon's interior at one point
  OnEdge,    ///< meets the relative interior of edge `index` (corner index to index + 1)
  AtCorner,  ///< passes through corner `index`
  Coplanar,  ///< lies in the polygon's plane (both ends On); locate the ends for more
};

/// Which point of the segment meets the polygon.
enum class SegmentPart : std::uint8_t {
  Source,  ///< the segment's first end lies on the plane
  Target,  ///< its second end lies on the plane
  Inside,  ///< a point strictly between the ends (the ends are on opposite sides)
};

const char* to_string(CrossingKind k);
const char* to_string(SegmentPart p);

/// Result of segment_crosses_polygon.
struct SegmentCrossing {
  CrossingKind kind = CrossingKind::None;
  int index = -1;                      ///< edge or corner for OnEdge / AtCorner, else -1
  SegmentPart at = SegmentPart::Inside;  ///< meaningful for Interior, OnEdge, AtCorner
  Side source_side = Side::On;         ///< exact side of the first end
  Side target_side = Side::On;         ///< exact side of the second end

  /// True for Interior, OnEdge and AtCorner: the segment and the polygon share one point.
  bool meets() const {
    return kind == CrossingKind::Interior || kind == CrossingKind::OnEdge ||
           kind == CrossingKind::AtCorner;
  }
};

/// Exact crossing test of the segment [s, t] with the polygon. Precondition: s != t, both
/// finite (checked in Debug).
SegmentCrossing segment_crosses_polygon(const FracturePolygon& polygon, const Point3& s,
                                        const Point3& t);

/// Same, with the sides of s and t already known (from a node classification pass).
SegmentCrossing segment_crosses_polygon(const FracturePolygon& polygon, const Point3& s,
                                        const Point3& t, Side s_side, Side t_side);

}  // namespace dfn::kernel
