#pragma once
/// \file plane_classifier.h
/// Side of many points against one fixed plane: the node classification of thesis 3.2.2,
/// with exact answers. The plane's 2x2 minors are computed once; each point then costs a
/// 3-term dot product and a semi-static error bound (same shape as CGAL's static filter for
/// Orientation_3, transposed). Only when the bound cannot certify the sign, or the input is
/// outside the range where the bound is valid, does it fall back to CGAL's exact orientation.

#include <cstddef>

#include "dfnkit/kernel/point.h"
#include "dfnkit/kernel/sign.h"

namespace dfn::kernel {

/// An oriented plane through three points a, b, c (normal (b - a) x (c - a)) with a fast
/// exact side test. Precondition: a, b, c are finite and not collinear.
class PlaneClassifier {
 public:
  PlaneClassifier() = default;
  PlaneClassifier(const Point3& a, const Point3& b, const Point3& c);

  /// Side of p: exactly orient3d(a, b, c, p) as a Side.
  Side classify(const Point3& p) const {
    const double px = p.x - a_.x, py = p.y - a_.y, pz = p.z - a_.z;
    const double ax = px < 0 ? -px : px, ay = py < 0 ? -py : py, az = pz < 0 ? -pz : pz;
    const double m = ax > ay ? (ax > az ? ax : az) : (ay > az ? ay : az);
    if (m >= min_safe_ && m < max_safe_) {
      const double det = (nz_ * pz + ny_ * py) + nx_ * px;  // CGAL's order of operations
      const double eps = bound_ * m;
      if (det > eps) return Side::Above;
      if (det < -eps) return Side::Below;
    }
    return classify_exact(p);
  }

  /// Classifies `count` points into `out` (one Side per point).
  void classify(const Point3* points, std::size_t count, Side* out) const;

  const Point3& a() const { return a_; }
  const Point3& b() const { return b_; }
  const Point3& c() const { return c_; }

 private:
  Side classify_exact(const Point3& p) const;

  Point3 a_, b_, c_;
  double nx_ = 0, ny_ = 0, nz_ = 0;  // minors of (b - a, c - a): an inexact normal
  double bound_ = 0;                 // error bound per unit of max |p - a|
  double min_safe_ = 0, max_safe_ = 0;
};

}  // namespace dfn::kernel
