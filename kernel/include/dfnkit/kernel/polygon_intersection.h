#pragma once
/// \file polygon_intersection.h
/// Where two fracture polygons meet (thesis 3.5): the exact intersection of two convex
/// polygons in 3D, and contact within a user distance tolerance (TolDist) for input that
/// was rounded before it reached us.
///
/// A fracture is the polygon of its lifted corners (fracture_polygon.h), so every decision
/// here is taken on those exact points; doubles appear only in rounded outputs and in the
/// inexact distances of the tolerance query.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dfnkit/kernel/exact.h"
#include "dfnkit/kernel/fracture_polygon.h"
#include "dfnkit/kernel/point.h"
#include "dfnkit/kernel/point_in_polygon.h"

namespace dfn::kernel {

/// How the planes of two polygons relate, and what the polygons share.
enum class IntersectionKind : std::uint8_t {
  Empty,            ///< no common point, and the planes are not the same plane
  Point,            ///< the planes cross; the polygons share exactly one point
  Segment,          ///< the planes cross; the polygons share a segment of positive length
  CoplanarOverlap,  ///< the canonical planes are the same plane; `shape` says what is shared
};

/// The shape of the common set of two polygons.
enum class OverlapShape : std::uint8_t {
  Empty,    ///< nothing in common
  Point,    ///< one point
  Segment,  ///< a segment of positive length
  Polygon,  ///< a convex polygon of positive area (only for CoplanarOverlap)
};

const char* to_string(IntersectionKind k);
const char* to_string(OverlapShape s);

/// A point of an intersection: exact, rounded once, and located in both polygons.
struct IntersectionPoint {
  ExactPoint3 exact;         ///< exact point (its lazy DAG already resolved to a leaf)
  Point3 rounded;            ///< each coordinate of `exact` rounded to the nearest double
  PointLocation in_first;    ///< interior, on edge k or at corner k of the first polygon
  PointLocation in_second;   ///< same, in the second polygon (never Outside)
};

/// Result of intersect_polygons.
struct PolygonIntersection {
  IntersectionKind kind = IntersectionKind::Empty;
  /// What the polygons share: Empty for kind Empty, Point for Point, Segment for Segment;
  /// any of the four for CoplanarOverlap.
  OverlapShape shape = OverlapShape::Empty;
  /// Number of valid entries in `ends`: 1 for shape Point, 2 for shape Segment, else 0.
  std::size_t count = 0;
  /// The point, or the two ends of the segment in lexicographic (x, y, z) order of their
  /// exact coordinates (so the order does not depend on which polygon is first).
  std::array<IntersectionPoint, 2> ends{};
  /// For shape Polygon only: the corners of the overlap, in the cyclic order and
  /// orientation of the first polygon's corners, with no three consecutive on one line.
  std::vector<IntersectionPoint> polygon;

  /// True when the polygons have no common point (shape Empty).
  bool is_empty() const { return shape == OverlapShape::Empty; }
};

/// Exact intersection of two fracture polygons, taken on their lifted corners.
///
/// Crossing planes: each polygon meets the other's plane in a chord (a segment or a point)
/// on the common line; the intersection is the overlap of the two chords, compared exactly
/// along that line. Distinct parallel planes give Empty. The same plane gives
/// CoplanarOverlap, computed by clipping the first polygon with the second in exact
/// arithmetic (every corner of the result is a corner of either polygon or one
/// edge-edge construction, never a construction on a construction).
///
/// Cost: O(n + m) exact side tests and at most four constructions when the planes cross;
/// O(n m) in the coplanar case.
PolygonIntersection intersect_polygons(const FracturePolygon& first,
                                       const FracturePolygon& second);

/// Outcome of a contact query with a distance tolerance.
enum class ContactKind : std::uint8_t {
  Intersecting,     ///< the exact intersection is not empty
  WithinTolerance,  ///< exactly disjoint, but closer than the tolerance
  Apart,            ///< farther apart than the tolerance
};

/// Where a contact segment comes from (see PolygonContact::contact).
enum class ContactSource : std::uint8_t {
  None,             ///< no contact segment (kind Intersecting or Apart)
  EdgeOnFace,       ///< an edge lying within tolerance of the other polygon's plane
  ClosestApproach,  ///< a single point between the two closest points
};

const char* to_string(ContactKind k);
const char* to_string(ContactSource s);

/// The two closest points of two polygons, inexact (doubles).
struct ClosestApproach {
  Point3 on_first;      ///< a point of the first polygon
  Point3 on_second;     ///< a point of the second polygon
  /// The distance measured: |on_first - on_second| up to rounding (for a corner over a
  /// face, the corner's plane offset, accurate even when far below the coordinates' ulp);
  /// 0 when the polygons intersect.
  double distance = 0;
};

/// A segment along which two exactly disjoint polygons touch within tolerance.
struct ContactSegment {
  ContactSource source = ContactSource::None;
  Point3 a;  ///< first end (rounded); a == b for a point contact
  Point3 b;  ///< second end (rounded)
  /// For EdgeOnFace: 0 when the edge belongs to the first polygon (projected onto the
  /// second's plane), 1 when it belongs to the second; -1 otherwise.
  int polygon = -1;
  /// For EdgeOnFace: index of that edge in its polygon; -1 otherwise.
  int edge = -1;
  /// For EdgeOnFace: the larger distance of the edge's two (lifted) ends from the other
  /// polygon's canonical plane, rounded. 0 otherwise.
  double offset_inexact = 0;

  /// Length |b - a| (rounded).
  double length_inexact() const { return distance_inexact(a, b); }
};

/// Result of find_polygon_contact.
struct PolygonContact {
  ContactKind kind = ContactKind::Apart;
  /// The exact intersection; not empty exactly when kind is Intersecting.
  PolygonIntersection intersection;
  /// The closest approach, always filled. For Intersecting: distance 0 and both points the
  /// first point of the intersection (rounded).
  ClosestApproach closest;
  /// The contact segment. Apart: source None. Intersecting: EdgeOnFace when such a piece
  /// exists (a T-termination that rounding made cross the plane, or that lies on it
  /// exactly), else None; the exact intersection is `intersection`. WithinTolerance: one
  /// of the following, never None.
  ///
  /// EdgeOnFace: among the edges of either polygon whose two lifted ends both lie within
  /// tol of the other polygon's canonical plane, project each orthogonally onto that plane
  /// and clip it by that polygon (projection and clipping exact, ends rounded once); the
  /// contact is the longest non-empty piece (ties: first polygon first, then lowest edge).
  /// It lies on the other polygon, and each of its points is within tol of the edge it
  /// came from. This is the T-termination: the edge meant to end on the other fracture.
  ///
  /// ClosestApproach: when no such piece exists (two edges passing close, a corner near a
  /// face, a chord that stops short of the other polygon), the contact is the single point
  /// midway between `closest.on_first` and `closest.on_second` (a == b).
  ///
  /// For nearly coplanar overlapping polygons the true contact is two-dimensional; only the
  /// longest edge piece is reported.
  ContactSegment contact;
};

/// Do two polygons touch within the distance tolerance tol (TolDist, in model units)?
///
/// Intersecting is decided exactly (intersect_polygons). Otherwise the polygons are
/// WithinTolerance when an EdgeOnFace piece exists (see PolygonContact::contact) or their
/// closest approach is at most tol, and Apart otherwise. These two are user-tolerance
/// answers, from distances measured in doubles: they must not decide topology. Distances
/// below about 1e-5 of the coordinates' magnitude (plane offsets of corners, and the
/// closest edge pairs) are recomputed from the exact lifted corners and rounded, so even a
/// 1e-16 m gap between coordinates of 1e3 m is measured to a few ulps of itself; larger
/// ones carry the rounding of double arithmetic (about 1e-15 of the coordinates).
///
/// Throws InputError when tol is negative, infinite or NaN.
/// Cost: one intersect_polygons and O(n + m) plane offsets (exact only for the small ones);
/// when not intersecting, O(n m) inexact edge-edge distances.
PolygonContact find_polygon_contact(const FracturePolygon& first, const FracturePolygon& second,
                                    double tol);

}  // namespace dfn::kernel
