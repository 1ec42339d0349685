#pragma once
/// \file quality.h
/// Shape quality of triangles and tetrahedra (thesis 2.3.1) and a histogram of it.
///
/// Every measure is dimensionless, in [0, 1], 1 for the equilateral triangle and the regular
/// tetrahedron, and 0 for a degenerate element. They are computed in doubles: they rank and
/// report elements, and never decide topology. Each is invariant under translation,
/// rotation, uniform scaling, reflection and vertex permutation, up to rounding. Elements are
/// scaled to unit size before squaring, so any finite coordinates work without overflow.
/// A non-finite coordinate (or an edge vector that overflows) gives 0, never NaN.

#include <array>
#include <cstddef>
#include <limits>

#include "dfnkit/kernel/point.h"
#include "dfnkit/kernel/sign.h"

namespace dfn::kernel {

/// Gmsh's triangle quality: 4 sin A sin B sin C / (sin A + sin B + sin C), A, B, C the
/// angles at the corners. Equal to twice the inradius over the circumradius.
/// Returns a value in [0, 1]; 0 when the corners are collinear or coincide.
double triangle_alpha_gmsh(const Point3& a, const Point3& b, const Point3& c);

/// Lo's triangle quality: 2 sqrt(3) |AB x AC| / (|AB|^2 + |AC|^2 + |BC|^2), the area over
/// the sum of squared edges, normalised. Returns a value in [0, 1]; 0 when degenerate.
double triangle_alpha_lo(const Point3& a, const Point3& b, const Point3& c);

/// Gmsh's tetrahedron gamma as the thesis defines it (eq. 2.3.6, older Gmsh releases):
/// 6 sqrt(6) |V| / (sum of the four face areas * longest edge), i.e. the inradius over the
/// longest edge, normalised. (Gmsh 4 reports 3 * inradius / circumradius under the same
/// name instead; the two differ on every non-regular tetrahedron.) The orientation of the
/// vertices does not matter. Returns a value in [0, 1]; 0 when the four points are coplanar
/// (within rounding of the volume) or coincide.
double tetrahedron_gamma_gmsh(const Point3& a, const Point3& b, const Point3& c,
                              const Point3& d);

/// Lo's tetrahedron gamma: 72 sqrt(3) |V| / s^(3/2), s the sum of the six squared edge
/// lengths. The orientation of the vertices does not matter. Returns a value in [0, 1];
/// 0 when degenerate.
double tetrahedron_gamma_lo(const Point3& a, const Point3& b, const Point3& c,
                            const Point3& d);

/// Gmsh's signed inverse condition number (SICN, `minSICN`) of a linear tetrahedron: with J
/// the Jacobian of the affine map from the regular tetrahedron of unit edges onto (a, b, c,
/// d) (Gmsh's "ideal" element), SICN = 3 det(J)^(2/3) / |J|_F^2, negative when the
/// tetrahedron is inverted (orient3d(a, b, c, d) < 0). It is constant over a linear element,
/// 1 for the regular tetrahedron, and tends to 0 as the element flattens (it is the mean
/// ratio). Returns a value in [-1, 1]; 0 when degenerate (the sign is the rounded volume's).
double tetrahedron_sicn_gmsh(const Point3& a, const Point3& b, const Point3& c, const Point3& d);

/// Signed volume det(b - a, c - a, d - a) / 6, rounded: positive when orient3d(a, b, c, d) is
/// (up to rounding, which can give the wrong sign or 0 on nearly flat tetrahedra; decide
/// orientation with tetrahedron_orientation). For measures and reports only.
double tetrahedron_volume_inexact(const Point3& a, const Point3& b, const Point3& c,
                                  const Point3& d);

/// Exact orientation of the tetrahedron: orient3d(a, b, c, d). Positive when d lies on the
/// side of the triangle (a, b, c) its right-hand normal points to, Zero when coplanar.
Sign tetrahedron_orientation(const Point3& a, const Point3& b, const Point3& c,
                             const Point3& d);

/// Counts of quality values in 20 bins of width 0.05 over [0, 1], with their count, minimum,
/// maximum and mean, as the thesis' result tables report them. Bin k holds the values v
/// with k <= 20 v < k + 1 (evaluated in doubles); the last bin also holds 1.
/// Histograms of parts of a mesh can be merged.
class QualityHistogram {
 public:
  /// Number of bins.
  static constexpr int bin_count = 20;
  /// Width of one bin.
  static constexpr double bin_width = 0.05;

  /// Bin of a value in [0, 1]: floor(20 v) computed in doubles, with 1 in the last bin.
  /// Values outside [0, 1] are clamped to the first or last bin (and NaN to the first).
  static int bin_of(double value);
  /// Lower edge of bin k: k / 20.
  static double bin_lower(int k) { return k / double(bin_count); }
  /// Upper edge of bin k: (k + 1) / 20.
  static double bin_upper(int k) { return (k + 1) / double(bin_count); }

  /// Counts one value. Precondition (DFN_PRECONDITION): 0 <= value <= 1 (so not NaN).
  void add(double value);
  /// Counts one value of a signed measure in [-1, 1] (SICN): a negative value is counted
  /// (and enters the minimum and mean) but falls in the first bin, and in negative().
  void add_signed(double value);
  /// Values counted by add_signed below 0.
  std::size_t negative() const { return negative_; }
  /// Adds every value counted by `other`.
  void merge(const QualityHistogram& other);

  /// Number of values counted.
  std::size_t count() const { return count_; }
  /// Number of values in bin k, 0 <= k < bin_count.
  std::size_t bin(int k) const { return bins_[static_cast<std::size_t>(k)]; }
  /// All bins.
  const std::array<std::size_t, bin_count>& bins() const { return bins_; }
  /// Smallest value counted; 0 when empty.
  double min() const { return count_ ? min_ : 0; }
  /// Largest value counted; 0 when empty.
  double max() const { return count_ ? max_ : 0; }
  /// Mean of the values counted (rounded sum over count); 0 when empty.
  double mean() const { return count_ ? sum_ / double(count_) : 0; }

 private:
  std::array<std::size_t, bin_count> bins_{};
  std::size_t count_ = 0;
  std::size_t negative_ = 0;
  double min_ = std::numeric_limits<double>::infinity();
  double max_ = -std::numeric_limits<double>::infinity();
  double sum_ = 0;
};

}  // namespace dfn::kernel
