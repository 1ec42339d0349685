#include "dfnkit/kernel/plane_classifier.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/orient.h"

namespace dfn::kernel {

namespace {
// CGAL's semi-static bound for its Orientation_3 filter (Static_filters/Orientation_3.h):
// |det| > kBound * X * Y * Z certifies the sign, where X, Y, Z bound the three groups of
// differences that enter the determinant in the same positions. We evaluate exactly CGAL's
// expression with the matrix transposed (groups are the vectors b - a, c - a, p - a), so the
// same bound and the same safe range [1e-97, 1e102) apply.
constexpr double kBound = 5.1107127829973299e-15;
constexpr double kMinSafe = 1e-97;
constexpr double kMaxSafe = 1e102;

double max_abs(double x, double y, double z) {
  return std::max({std::fabs(x), std::fabs(y), std::fabs(z)});
}
}  // namespace

PlaneClassifier::PlaneClassifier(const Point3& a, const Point3& b, const Point3& c)
    : a_(a), b_(b), c_(c) {
  DFN_PRECONDITION(is_finite(a) && is_finite(b) && is_finite(c), "plane corners must be finite");
  DFN_PRECONDITION(!are_collinear(a, b, c), "plane corners must not be collinear");
  const double qx = b.x - a.x, qy = b.y - a.y, qz = b.z - a.z;
  const double rx = c.x - a.x, ry = c.y - a.y, rz = c.z - a.z;
  // The minors of CGAL's determinant(q, r, p) taken column-wise: m01, m02, m12.
  nz_ = qx * ry - qy * rx;  // m01
  ny_ = qx * rz - qz * rx;  // m02 (enters with a minus sign)
  nx_ = qy * rz - qz * ry;  // m12
  const double A = max_abs(qx, qy, qz), B = max_abs(rx, ry, rz);
  const bool safe = std::min(A, B) >= kMinSafe && std::max(A, B) < kMaxSafe;
  if (safe) {
    bound_ = kBound * A * B;
    min_safe_ = kMinSafe;
    max_safe_ = kMaxSafe;
  } else {
    // Empty safe range: every query goes to the exact predicate.
    min_safe_ = std::numeric_limits<double>::infinity();
    max_safe_ = 0;
  }
  // Evaluate as CGAL does: (m01 * pz - m02 * py) + m12 * px. classify() writes it with
  // ny_ negated below so that the inline code reads as a dot product.
  ny_ = -ny_;
}

Side PlaneClassifier::classify_exact(const Point3& p) const { return side_of_plane(a_, b_, c_, p); }

void PlaneClassifier::classify(const Point3* points, std::size_t count, Side* out) const {
  for (std::size_t i = 0; i < count; ++i) out[i] = classify(points[i]);
}

}  // namespace dfn::kernel
