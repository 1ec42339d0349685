#pragma once
/// \file exact_reference.h
/// An independent reference for the kernel's predicates and constructions, in exact
/// rationals (GMP's mpq_class). Written from the definitions, not from the kernel's code: it
/// calls nothing in dfn::kernel except the Point3 struct, so tests and fuzz targets can
/// compare the kernel against it. Header-only; needs GMP (gmpxx) only.
///
/// Conventions (the same as the kernel's documented ones):
/// - orient3d(a, b, c, d) = sign det(b - a, c - a, d - a); orient2d likewise in 2D.
/// - A plane is given by three double points a, b, c; its normal is (b - a) x (c - a) and
///   "above" (+1) is the side the normal points to.
/// - A polygon is given by its double corners, the three points of its plane and a
///   projection axis (a coordinate axis along which the normal component is non-zero). Its
///   corners are *lifted*: moved along the projection axis exactly onto the plane (a corner
///   already on the plane is unchanged). The polygon is the convex polygon of the lifted
///   corners; its 2D view drops the projection axis and keeps coordinates (axis + 1) % 3,
///   (axis + 2) % 3.
/// - Every function requires finite inputs.

#include <gmp.h>
#include <gmpxx.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "dfnkit/kernel/point.h"

namespace dfn::reference {

using Q = mpq_class;
using dfn::kernel::Point3;

/// An exact rational point.
struct QPoint {
  Q x, y, z;
  const Q& operator[](int axis) const { return axis == 0 ? x : (axis == 1 ? y : z); }
  Q& operator[](int axis) { return axis == 0 ? x : (axis == 1 ? y : z); }
  friend bool operator==(const QPoint& a, const QPoint& b) {
    return a.x == b.x && a.y == b.y && a.z == b.z;
  }
  friend bool operator!=(const QPoint& a, const QPoint& b) { return !(a == b); }
};

inline void require(bool cond, const char* what) {
  if (!cond) throw std::logic_error(std::string("exact_reference: ") + what);
}

/// The exact value of a finite double.
inline Q to_q(double v) {
  require(std::isfinite(v), "non-finite input");
  return Q(v);  // mpq_set_d: exact for finite doubles
}
inline QPoint to_q(const Point3& p) { return {to_q(p.x), to_q(p.y), to_q(p.z)}; }

inline int sign(const Q& q) { return sgn(q); }

inline QPoint sub(const QPoint& a, const QPoint& b) {
  return {Q(a.x - b.x), Q(a.y - b.y), Q(a.z - b.z)};
}
inline QPoint add(const QPoint& a, const QPoint& b) {
  return {Q(a.x + b.x), Q(a.y + b.y), Q(a.z + b.z)};
}
inline QPoint scale(const Q& s, const QPoint& a) { return {Q(s * a.x), Q(s * a.y), Q(s * a.z)}; }
inline Q dot(const QPoint& a, const QPoint& b) { return Q(a.x * b.x + a.y * b.y + a.z * b.z); }
inline QPoint cross(const QPoint& a, const QPoint& b) {
  return {Q(a.y * b.z - a.z * b.y), Q(a.z * b.x - a.x * b.z), Q(a.x * b.y - a.y * b.x)};
}
inline Q squared_distance(const QPoint& a, const QPoint& b) {
  const QPoint d = sub(a, b);
  return dot(d, d);
}
/// a + t (b - a), exactly.
inline QPoint lerp(const QPoint& a, const QPoint& b, const Q& t) {
  return add(a, scale(t, sub(b, a)));
}

// ---------------------------------------------------------------------------------------
// Orientation.

/// Sign of det(b - a, c - a, d - a): +1, 0 or -1.
inline int orient3d(const QPoint& a, const QPoint& b, const QPoint& c, const QPoint& d) {
  return sign(dot(cross(sub(b, a), sub(c, a)), sub(d, a)));
}
inline int orient3d(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  return orient3d(to_q(a), to_q(b), to_q(c), to_q(d));
}

/// Sign of det(b - a, c - a) in 2D.
inline int orient2d(const Q& a0, const Q& a1, const Q& b0, const Q& b1, const Q& c0,
                    const Q& c1) {
  const Q det = (b0 - a0) * (c1 - a1) - (b1 - a1) * (c0 - a0);
  return sign(det);
}
inline int orient2d(double a0, double a1, double b0, double b1, double c0, double c1) {
  return orient2d(to_q(a0), to_q(a1), to_q(b0), to_q(b1), to_q(c0), to_q(c1));
}

/// a, b, c on one line (including coincident points): the cross product vanishes.
inline bool collinear(const QPoint& a, const QPoint& b, const QPoint& c) {
  const QPoint n = cross(sub(b, a), sub(c, a));
  return sign(n.x) == 0 && sign(n.y) == 0 && sign(n.z) == 0;
}
inline bool collinear(const Point3& a, const Point3& b, const Point3& c) {
  return collinear(to_q(a), to_q(b), to_q(c));
}

// ---------------------------------------------------------------------------------------
// Rounding, by hand with GMP integers (no MPFR, so it does not share the kernel's method).

/// The double nearest to q, ties to even; +-infinity beyond the overflow threshold.
inline double round_to_double(const Q& q) {
  const int s = sign(q);
  if (s == 0) return 0.0;
  mpz_class num = abs(q.get_num());
  const mpz_class& den = q.get_den();
  // e = floor(log2 |q|): start from the bit lengths, then correct by one.
  long e = long(mpz_sizeinbase(num.get_mpz_t(), 2)) - long(mpz_sizeinbase(den.get_mpz_t(), 2));
  auto at_least_pow2 = [&](long k) {  // |q| >= 2^k ?
    mpz_class l = num, r = den;
    if (k >= 0)
      mpz_mul_2exp(r.get_mpz_t(), r.get_mpz_t(), static_cast<mp_bitcnt_t>(k));
    else
      mpz_mul_2exp(l.get_mpz_t(), l.get_mpz_t(), static_cast<mp_bitcnt_t>(-k));
    return l >= r;
  };
  if (!at_least_pow2(e)) --e;
  // Quantum: 2^(e - 52) for normal numbers, 2^-1074 for subnormal ones.
  const long k = std::max(e - 52, -1074L);
  if (k > 1023) return s > 0 ? std::numeric_limits<double>::infinity()
                             : -std::numeric_limits<double>::infinity();
  // m = round_half_even(|q| / 2^k)
  mpz_class l = num, r = den;
  if (k >= 0)
    mpz_mul_2exp(r.get_mpz_t(), r.get_mpz_t(), static_cast<mp_bitcnt_t>(k));
  else
    mpz_mul_2exp(l.get_mpz_t(), l.get_mpz_t(), static_cast<mp_bitcnt_t>(-k));
  mpz_class m, rem;
  mpz_fdiv_qr(m.get_mpz_t(), rem.get_mpz_t(), l.get_mpz_t(), r.get_mpz_t());
  const int c = cmp(mpz_class(2 * rem), r);
  if (c > 0 || (c == 0 && mpz_odd_p(m.get_mpz_t()))) ++m;
  // m <= 2^53, so it converts exactly; ldexp is exact here or overflows to infinity.
  const double md = m.get_d();
  const double v = std::ldexp(md, int(k));
  return s > 0 ? v : -v;
}

inline Point3 round_to_double(const QPoint& p) {
  return {round_to_double(p.x), round_to_double(p.y), round_to_double(p.z)};
}

/// True when q is exactly a double.
inline bool is_double(const Q& q) {
  const double d = round_to_double(q);
  return std::isfinite(d) && to_q(d) == q;
}
inline bool is_double(const QPoint& p) { return is_double(p.x) && is_double(p.y) && is_double(p.z); }

/// The double equal to q; throws when q is not a double (for building exact test points).
inline double exact_double(const Q& q) {
  require(is_double(q), "value is not exactly a double");
  return round_to_double(q);
}
inline Point3 exact_double(const QPoint& p) {
  return {exact_double(p.x), exact_double(p.y), exact_double(p.z)};
}

// ---------------------------------------------------------------------------------------
// Planes.

/// An oriented plane through three points (normal (b - a) x (c - a)).
struct Plane {
  QPoint a, b, c;
  QPoint normal;

  Plane(const Point3& pa, const Point3& pb, const Point3& pc)
      : a(to_q(pa)), b(to_q(pb)), c(to_q(pc)), normal(cross(sub(b, a), sub(c, a))) {
    require(!collinear(a, b, c), "plane through collinear points");
  }
  /// Exact value whose sign is the side of p: normal . (p - a).
  Q height(const QPoint& p) const { return dot(normal, sub(p, a)); }
  /// +1 above, 0 on, -1 below.
  int side(const QPoint& p) const { return sign(height(p)); }
  int side(const Point3& p) const { return side(to_q(p)); }
};

/// The exact point where segment [s, t] meets the plane. Requires the ends not strictly on
/// one side and not both on the plane.
inline QPoint rib_plane_intersection(const Plane& plane, const Point3& s, const Point3& t) {
  const QPoint qs = to_q(s), qt = to_q(t);
  const Q hs = plane.height(qs), ht = plane.height(qt);
  require(!(sign(hs) * sign(ht) > 0), "rib does not cross the plane");
  require(!(sign(hs) == 0 && sign(ht) == 0), "rib lies in the plane");
  const Q u = hs / (hs - ht);
  return lerp(qs, qt, u);
}

/// The parameter u of that point: x = s + u (t - s).
inline Q rib_plane_parameter(const Plane& plane, const Point3& s, const Point3& t) {
  const Q hs = plane.height(to_q(s)), ht = plane.height(to_q(t));
  require(!(sign(hs) * sign(ht) > 0), "rib does not cross the plane");
  require(!(sign(hs) == 0 && sign(ht) == 0), "rib lies in the plane");
  return Q(hs / (hs - ht));
}

/// Snapping comparisons for rib [s, t] against the plane: nearer end (-1 source, 0 equal,
/// +1 target) and sign(|x - s| - tol), sign(|x - t| - tol), from the constructed point.
struct SnapReference {
  int nearer = 0;
  int source_vs_tol = 0;
  int target_vs_tol = 0;
};
inline SnapReference rib_snap(const Plane& plane, const Point3& s, const Point3& t, double tol) {
  const QPoint x = rib_plane_intersection(plane, s, t);
  const Q ds = squared_distance(x, to_q(s)), dt = squared_distance(x, to_q(t));
  const Q tol2 = to_q(tol) * to_q(tol);
  SnapReference r;
  r.nearer = cmp(ds, dt) < 0 ? -1 : (cmp(ds, dt) > 0 ? 1 : 0);
  r.source_vs_tol = cmp(ds, tol2) < 0 ? -1 : (cmp(ds, tol2) > 0 ? 1 : 0);
  r.target_vs_tol = cmp(dt, tol2) < 0 ? -1 : (cmp(dt, tol2) > 0 ? 1 : 0);
  return r;
}

// ---------------------------------------------------------------------------------------
// Polygons.

/// Axis of the normal's largest absolute component (the first one on ties).
inline int dominant_axis(const QPoint& normal) {
  int best = 0;
  for (int axis = 1; axis < 3; ++axis)
    if (cmp(abs(normal[axis]), abs(normal[best])) > 0) best = axis;
  return best;
}

enum class Location { Outside, Interior, OnEdge, OnCorner };

inline const char* to_string(Location l) {
  switch (l) {
    case Location::Outside: return "outside";
    case Location::Interior: return "interior";
    case Location::OnEdge: return "on edge";
    case Location::OnCorner: return "on corner";
  }
  return "?";
}

struct LocationResult {
  Location where = Location::Outside;
  int index = -1;  ///< edge k (corner k to k + 1) or corner k; -1 otherwise
  friend bool operator==(const LocationResult& a, const LocationResult& b) {
    return a.where == b.where && a.index == b.index;
  }
};

inline std::ostream& operator<<(std::ostream& os, const LocationResult& l) {
  return os << to_string(l.where) << ' ' << l.index;
}

/// A polygon of lifted corners in an exact plane.
struct Polygon {
  Plane plane;
  int axis;                     ///< projection axis
  std::vector<QPoint> corners;  ///< lifted corners, exactly on the plane

  /// The corners are lifted along `axis`; the normal must have a non-zero component there.
  Polygon(const std::vector<Point3>& input, const Point3& pa, const Point3& pb,
          const Point3& pc, int projection_axis)
      : plane(pa, pb, pc), axis(projection_axis) {
    require(axis >= 0 && axis < 3, "bad axis");
    require(sign(plane.normal[axis]) != 0, "normal has no component along the projection axis");
    for (const Point3& p : input) corners.push_back(lift(to_q(p)));
  }
  /// Same, projecting along the dominant axis of the exact normal.
  Polygon(const std::vector<Point3>& input, const Point3& pa, const Point3& pb,
          const Point3& pc)
      : Polygon(input, pa, pb, pc, dominant_axis(Plane(pa, pb, pc).normal)) {}

  std::size_t size() const { return corners.size(); }
  std::size_t next(std::size_t k) const { return (k + 1) % corners.size(); }
  int u() const { return (axis + 1) % 3; }
  int v() const { return (axis + 2) % 3; }

  /// p moved along the projection axis onto the plane.
  QPoint lift(const QPoint& p) const {
    // normal . (p' - a) = 0 with p' = p except along axis.
    Q rest = 0;
    for (int i = 0; i < 3; ++i)
      if (i != axis) rest += plane.normal[i] * (p[i] - plane.a[i]);
    QPoint r = p;
    r[axis] = plane.a[axis] - rest / plane.normal[axis];
    return r;
  }

  /// Twice the signed area of the projected lifted corners (shoelace).
  Q projected_area2() const {
    Q s = 0;
    for (std::size_t k = 0; k < size(); ++k) {
      const QPoint& p = corners[k];
      const QPoint& q = corners[next(k)];
      s += p[u()] * q[v()] - q[u()] * p[v()];
    }
    return s;
  }

  /// True when the projected corners form a strictly convex polygon (every corner strictly
  /// on the inner side of every edge it is not on), in either orientation.
  bool is_strictly_convex() const {
    const int o = sign(projected_area2());
    if (o == 0 || size() < 3) return false;
    for (std::size_t k = 0; k < size(); ++k)
      for (std::size_t j = 0; j < size(); ++j) {
        if (j == k || j == next(k)) continue;
        const QPoint& a = corners[k];
        const QPoint& b = corners[next(k)];
        if (o * orient2d(a[u()], a[v()], b[u()], b[v()], corners[j][u()], corners[j][v()]) <= 0)
          return false;
      }
    return true;
  }

  /// Location of p's projection (along the projection axis) in the projected polygon; for
  /// p on the plane, the location of p itself. Corner and edge first, then the interior.
  LocationResult locate(const QPoint& p) const {
    const int iu = u(), iv = v();
    for (std::size_t k = 0; k < size(); ++k)
      if (corners[k][iu] == p[iu] && corners[k][iv] == p[iv])
        return {Location::OnCorner, int(k)};
    for (std::size_t k = 0; k < size(); ++k) {
      const QPoint& a = corners[k];
      const QPoint& b = corners[next(k)];
      if (orient2d(a[iu], a[iv], b[iu], b[iv], p[iu], p[iv]) != 0) continue;
      // On the line: inside the segment when (p - a) . (b - a) is in (0, |b - a|^2).
      const Q du = b[iu] - a[iu], dv = b[iv] - a[iv];
      const Q t = (p[iu] - a[iu]) * du + (p[iv] - a[iv]) * dv;
      const Q len2 = du * du + dv * dv;
      if (sign(t) > 0 && cmp(t, len2) < 0) return {Location::OnEdge, int(k)};
    }
    const int o = sign(projected_area2());
    for (std::size_t k = 0; k < size(); ++k) {
      const QPoint& a = corners[k];
      const QPoint& b = corners[next(k)];
      if (o * orient2d(a[iu], a[iv], b[iu], b[iv], p[iu], p[iv]) <= 0)
        return {Location::Outside, -1};
    }
    return {Location::Interior, -1};
  }
  LocationResult locate(const Point3& p) const { return locate(to_q(p)); }
};

// ---------------------------------------------------------------------------------------
// Segment against polygon, by constructing the meeting point and locating it.

enum class Crossing { None, Interior, OnEdge, AtCorner, Coplanar };
enum class Part { Source, Target, Inside };

inline const char* to_string(Crossing c) {
  switch (c) {
    case Crossing::None: return "none";
    case Crossing::Interior: return "interior";
    case Crossing::OnEdge: return "on edge";
    case Crossing::AtCorner: return "at corner";
    case Crossing::Coplanar: return "coplanar";
  }
  return "?";
}
inline const char* to_string(Part p) {
  switch (p) {
    case Part::Source: return "source";
    case Part::Target: return "target";
    case Part::Inside: return "inside";
  }
  return "?";
}

struct CrossingResult {
  Crossing kind = Crossing::None;
  int index = -1;            ///< edge or corner for OnEdge / AtCorner
  Part at = Part::Inside;    ///< meaningful when kind is Interior, OnEdge or AtCorner
  int source_side = 0, target_side = 0;
  bool meets() const {
    return kind == Crossing::Interior || kind == Crossing::OnEdge || kind == Crossing::AtCorner;
  }
};

inline std::ostream& operator<<(std::ostream& os, const CrossingResult& c) {
  return os << to_string(c.kind) << ' ' << c.index << ' ' << to_string(c.at) << " sides "
            << c.source_side << ' ' << c.target_side;
}

inline CrossingResult segment_crossing(const Polygon& polygon, const Point3& s, const Point3& t) {
  require(s != t, "degenerate segment");
  CrossingResult r;
  r.source_side = polygon.plane.side(s);
  r.target_side = polygon.plane.side(t);
  if (r.source_side == 0 && r.target_side == 0) {
    r.kind = Crossing::Coplanar;
    return r;
  }
  if (r.source_side * r.target_side > 0) return r;
  QPoint x;
  if (r.source_side == 0) {
    x = to_q(s);
    r.at = Part::Source;
  } else if (r.target_side == 0) {
    x = to_q(t);
    r.at = Part::Target;
  } else {
    x = rib_plane_intersection(polygon.plane, s, t);
    r.at = Part::Inside;
  }
  require(polygon.plane.side(x) == 0, "constructed point is on the plane");
  const LocationResult loc = polygon.locate(x);
  switch (loc.where) {
    case Location::Outside: r.kind = Crossing::None; break;
    case Location::Interior: r.kind = Crossing::Interior; break;
    case Location::OnEdge: r.kind = Crossing::OnEdge; break;
    case Location::OnCorner: r.kind = Crossing::AtCorner; break;
  }
  r.index = loc.index;
  return r;
}

}  // namespace dfn::reference
