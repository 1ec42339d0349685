#pragma once
/// \file fracture_polygon.h
/// A fracture: a convex planar polygon, validated and given a canonical plane.
///
/// The canonical plane passes exactly through three corners, chosen from the corner set
/// alone (so rotating or reversing the corner list chooses the same three): A = the
/// lexicographically smallest corner, B = the corner farthest from A, C = the corner farthest
/// from the line AB (distances measured in rounded arithmetic, scaled so that any magnitude
/// works; should rounding put C exactly on the line AB in a sliver polygon, the first corner
/// in lexicographic order that is exactly off that line is taken); they are stored in the polygon's cyclic order starting from the
/// lexicographically smallest of the three. Its normal follows the corner order by the
/// right-hand rule, so reversing the corners flips every side.
///
/// Corners of a polygon with more than three corners may lie off that plane by input
/// rounding. Such a corner is accepted when its distance to the plane is at most
/// `PolygonOptions::planarity_tolerance` times the polygon's diameter, and the fracture is
/// then *defined* as the polygon of the lifted corners: each corner moved exactly onto the
/// plane along the projection axis (the coordinate axis dropped for 2D tests, the one with
/// the largest normal component). A corner on the plane is its own lift, and lifting does not
/// change the projected 2D coordinates, so every 2D test uses the input doubles unchanged.

#include <array>
#include <cstddef>
#include <vector>

#include "dfnkit/kernel/exact.h"
#include "dfnkit/kernel/plane_classifier.h"
#include "dfnkit/kernel/point.h"
#include "dfnkit/kernel/sign.h"

namespace dfn::kernel {

/// Options of polygon validation.
struct PolygonOptions {
  /// Largest accepted distance of a corner from the canonical plane, as a fraction of the
  /// polygon's diameter (dimensionless). The default accepts corners printed with about
  /// seven significant digits.
  double planarity_tolerance = 1e-6;
};

/// A validated convex planar polygon. Construction throws PolygonError on bad input:
/// fewer than 3 corners, a non-finite coordinate, a repeated corner, three consecutive
/// collinear corners, all corners on one line, a corner off the plane beyond tolerance, or a
/// non-convex corner sequence (including self-overlapping "stars").
class FracturePolygon {
 public:
  explicit FracturePolygon(std::vector<Point3> corners, const PolygonOptions& options = {});

  std::size_t size() const { return corners_.size(); }
  const std::vector<Point3>& corners() const { return corners_; }
  const Point3& corner(std::size_t k) const { return corners_[k]; }
  /// Corner k + 1 modulo size: edge k runs from corner(k) to next_corner(k).
  std::size_t next(std::size_t k) const { return k + 1 == corners_.size() ? 0 : k + 1; }

  /// Indices of the three corners that define the canonical plane, in cyclic order.
  const std::array<std::size_t, 3>& plane_corners() const { return plane_corners_; }
  /// The canonical plane with its exact side test.
  const PlaneClassifier& plane() const { return plane_; }
  /// Exact side of p with respect to the canonical plane.
  Side side(const Point3& p) const { return plane_.classify(p); }
  /// Exact side of an exactly constructed point.
  Side side(const ExactPoint3& p) const;
  /// The canonical plane as an exact CGAL plane (same orientation).
  Epeck::Plane_3 exact_plane() const;

  /// Coordinate axis (0, 1, 2) dropped by 2D tests: the exact normal's largest component in
  /// absolute value (the first such axis on ties).
  int projection_axis() const { return axis_; }
  /// Orientation of the corners in the projection (coordinates axis+1, axis+2, cyclically).
  Sign projected_orientation() const { return projected_orientation_; }

  /// True when every corner lies exactly on the canonical plane.
  bool is_exactly_planar() const { return exactly_planar_; }
  /// Exact side of corner k with respect to the canonical plane.
  Side corner_side(std::size_t k) const { return corner_side_[k]; }
  /// Corner k moved exactly onto the canonical plane along the projection axis.
  const ExactPoint3& lifted_corner(std::size_t k) const { return lifted_[k]; }

  /// Unit normal (rounded), for reports and measures only.
  const Point3& normal_inexact() const { return normal_; }
  /// Largest distance between two corners (rounded).
  double diameter_inexact() const { return diameter_; }
  /// Largest distance of a corner from the canonical plane (rounded).
  double max_corner_offset_inexact() const { return max_offset_; }

 private:
  std::vector<Point3> corners_;
  std::array<std::size_t, 3> plane_corners_{};
  PlaneClassifier plane_;
  int axis_ = 2;
  Sign projected_orientation_ = Sign::Positive;
  bool exactly_planar_ = true;
  std::vector<Side> corner_side_;
  std::vector<ExactPoint3> lifted_;
  Point3 normal_;
  double diameter_ = 0;
  double max_offset_ = 0;
};

/// Removes, exactly, every corner that lies on the segment between its two neighbours
/// (as split edges in Gmsh .geo files leave them), and repeated consecutive corners.
/// Returns the remaining corners in their order. Non-finite input is left for validation.
std::vector<Point3> remove_collinear_corners(std::vector<Point3> corners);

}  // namespace dfn::kernel
