#pragma once
/// \file rolodex.h
/// Faces sorted around an oriented edge (thesis 3.1.2: the rolodex and its cards), exactly.
///
/// The edge is the axis from o to d. A face around it is represented by any one of its points
/// p off the axis line: the face lies in the half-plane bounded by the axis that contains p.
/// The angle of a face is measured right-handed about the direction d - o, starting at the
/// half-plane that contains a reference point r (angle 0), and lies in [0, 2 pi).
///
/// Every decision here is made from orientation signs of the input doubles (orient3d, and
/// orient2d on a coordinate projection of the reference plane); no angle and no point is
/// constructed. Faces in the same half-plane have equal angles; that is the only tie.

#include <cstddef>
#include <cstdint>
#include <span>

#include "dfnkit/kernel/point.h"
#include "dfnkit/kernel/sign.h"

namespace dfn::kernel {

/// Where a face's angle lies, relative to the reference half-plane.
enum class AngleRange : std::uint8_t {
  Zero,     ///< angle 0: the face is in the reference half-plane
  BelowPi,  ///< angle in the open interval (0, pi)
  Pi,       ///< angle pi: the face is in the half-plane opposite the reference
  AbovePi,  ///< angle in the open interval (pi, 2 pi)
};

/// A short lower-case name of the range, for messages.
const char* to_string(AngleRange r);

/// The right-handed turn about the axis from one face to another, as the convexity check of
/// polyhedron assembly needs it.
enum class DihedralTurn : std::uint8_t {
  Zero,        ///< both faces in the same half-plane (angle 0): they overlap along the edge
  LessThanPi,  ///< angle in (0, pi): a convex wedge
  Pi,          ///< angle exactly pi: the two faces are flat across the edge
  MoreThanPi,  ///< angle in (pi, 2 pi): a reflex wedge, the volume is not convex here
};

/// A short lower-case name of the turn, for messages.
const char* to_string(DihedralTurn t);

/// The angular order of faces around the oriented axis (o, d), with reference point r.
/// It is a strict weak order usable with std::sort: operator()(p, q) is "angle(p) <
/// angle(q)". Cheap to copy; it holds the three points and one precomputed projection.
///
/// Preconditions (DFN_PRECONDITION): all points finite, o != d, r off the axis line, and
/// every face point given to a member off the axis line.
class DihedralOrder {
 public:
  /// The order about the axis from o to d, with angle 0 at the half-plane containing r.
  DihedralOrder(const Point3& o, const Point3& d, const Point3& r);

  /// In which quarter-open range the angle of face point p lies (exact).
  AngleRange range(const Point3& p) const;

  /// Exact comparison of the angles of p and q. Smaller: angle(p) < angle(q); Equal: p and q
  /// lie in the same half-plane bounded by the axis; Larger: angle(p) > angle(q).
  Comparison compare(const Point3& p, const Point3& q) const;

  /// Comparison of two face points already known to lie in the same range (`range(p) ==
  /// range(q) == common`): one orientation predicate at most. Same meaning as compare().
  Comparison compare_in_range(const Point3& p, const Point3& q, AngleRange common) const;

  /// angle(p) < angle(q), exactly: the strict weak order for std::sort.
  bool operator()(const Point3& p, const Point3& q) const {
    return compare(p, q) == Comparison::Smaller;
  }

  const Point3& origin() const { return o_; }       ///< axis start o
  const Point3& destination() const { return d_; }  ///< axis end d
  const Point3& reference() const { return r_; }    ///< reference point r (angle 0)

 private:
  Point3 o_, d_, r_;
  int drop_ = 2;               // coordinate dropped to project the plane (o, d, r) onto 2D
  Sign r_side_ = Sign::Zero;  // side of r's projection against the projected axis
};

/// Exact range of the angle of face point p about the axis (o, d), reference r.
/// Same preconditions as DihedralOrder.
AngleRange classify_dihedral_angle(const Point3& o, const Point3& d, const Point3& r,
                                   const Point3& p);

/// Exact comparison of the angles of face points p and q about the axis (o, d), reference r.
/// Smaller / Equal / Larger as in DihedralOrder::compare. Same preconditions as
/// DihedralOrder. To compare many faces against one axis, build a DihedralOrder once.
Comparison compare_dihedral_angles(const Point3& o, const Point3& d, const Point3& r,
                                   const Point3& p, const Point3& q);

/// Sorts faces, given as indices into `points`, by increasing angle about the axis (o, d)
/// from the half-plane of r. Faces with equal angles (same half-plane) are ordered by
/// increasing index, so the result does not depend on the input order. In place, no heap
/// allocation; one range classification per face, then one orientation predicate per
/// comparison. Preconditions: those of DihedralOrder, and every index < points.size().
void sort_around_axis(const Point3& o, const Point3& d, const Point3& r,
                      std::span<const Point3> points, std::span<std::size_t> faces);
/// Same, for 32-bit indices.
void sort_around_axis(const Point3& o, const Point3& d, const Point3& r,
                      std::span<const Point3> points, std::span<std::uint32_t> faces);
/// Same, with an order built beforehand.
void sort_around_axis(const DihedralOrder& order, std::span<const Point3> points,
                      std::span<std::size_t> faces);
/// Same, with an order built beforehand, for 32-bit indices.
void sort_around_axis(const DihedralOrder& order, std::span<const Point3> points,
                      std::span<std::uint32_t> faces);

/// The right-handed turn about the axis (o, d) from the face of p to the face of q, exactly:
/// Zero when both lie in one half-plane, LessThanPi, Pi or MoreThanPi otherwise. Swapping p
/// and q, or o and d, exchanges LessThanPi and MoreThanPi. Preconditions: all points finite,
/// o != d, p and q off the axis line.
DihedralTurn dihedral_turn(const Point3& o, const Point3& d, const Point3& p, const Point3& q);

/// The angle of face point p about the axis (o, d) from the half-plane of r, in radians in
/// [0, 2 pi). Rounded: for reports only, never for decisions (use DihedralOrder). An angle
/// within rounding of 2 pi is reported as 0. Same preconditions as DihedralOrder (not
/// checked here); returns 0 when the computation overflows.
double dihedral_angle_inexact(const Point3& o, const Point3& d, const Point3& r,
                              const Point3& p);

}  // namespace dfn::kernel
