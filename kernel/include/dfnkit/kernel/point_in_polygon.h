#pragma once
/// \file point_in_polygon.h
/// Exact location of a point in a fracture polygon (thesis 3.2.4, without its failure
/// cases): the 2D test on the polygon's projection, with exact orientation signs.

#include "dfnkit/kernel/exact.h"
#include "dfnkit/kernel/fracture_polygon.h"
#include "dfnkit/kernel/point.h"

namespace dfn::kernel {

/// Where a point lies relative to a polygon's corners and edges.
enum class PolygonLocation : std::uint8_t {
  Outside,   ///< strictly outside
  Interior,  ///< strictly inside
  OnEdge,    ///< in the relative interior of edge `index` (from corner index to index + 1)
  OnCorner,  ///< equal to corner `index`
};

const char* to_string(PolygonLocation l);

/// A location with the edge or corner it names (index is -1 for Outside and Interior).
struct PointLocation {
  PolygonLocation where = PolygonLocation::Outside;
  int index = -1;
  friend bool operator==(const PointLocation& a, const PointLocation& b) {
    return a.where == b.where && a.index == b.index;
  }
};

/// Location of p in the polygon. For p on the canonical plane (side(p) == On) this is the
/// exact location in the fracture. For any other p it is the location of p's projection
/// along the polygon's projection axis.
PointLocation locate_in_polygon(const FracturePolygon& polygon, const Point3& p);
/// Same, for an exactly constructed point (e.g. a rib-plane intersection before rounding).
PointLocation locate_in_polygon(const FracturePolygon& polygon, const ExactPoint3& p);

}  // namespace dfn::kernel
