// kernel_fuzz: libFuzzer target for the exact geometry kernel (dfn::kernel).
//
// Bytes become a polygon and a list of queries (points, segments, dihedral configurations);
// the kernel's answers are checked against the exact rational reference
// tests/support/exact_reference.h and against symmetries that hold exactly (rotating or
// reversing the corners, swapping segment ends). A failed check prints what failed and the
// whole input in hex floats, then traps. The byte format is in fuzz/README.md; the seed
// corpus generator fuzz/make_kernel_corpus.py writes it.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/exact.h"
#include "dfnkit/kernel/fracture_polygon.h"
#include "dfnkit/kernel/orient.h"
#include "dfnkit/kernel/plane_classifier.h"
#include "dfnkit/kernel/point.h"
#include "dfnkit/kernel/point_in_polygon.h"
#include "dfnkit/kernel/polygon_intersection.h"
#include "dfnkit/kernel/rib_plane.h"
#include "dfnkit/kernel/rolodex.h"
#include "dfnkit/kernel/segment_polygon.h"
#include "dfnkit/kernel/sign.h"
#include "support/exact_reference.h"

namespace {

namespace k = dfn::kernel;
namespace ref = dfn::reference;
using k::Point3;

// ---------------------------------------------------------------------------------------
// Reporting. Everything the failure message needs is kept here as the input is decoded.

struct Trace {
  std::vector<Point3> corners;
  std::string polygon_note;  // accepted / rejected and why
  std::string query;         // the query being checked
};
Trace g_trace;
int g_crossings[5] = {};  // crossing kinds seen in this input, for DFNKIT_FUZZ_VERBOSE

std::string hex(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}
std::string hex(const Point3& p) { return "(" + hex(p.x) + ", " + hex(p.y) + ", " + hex(p.z) + ")"; }
std::string dec(const Point3& p) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "(%.17g, %.17g, %.17g)", p.x, p.y, p.z);
  return buf;
}

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "\n==== kernel_fuzz: check failed: %s\n", what.c_str());
  std::fprintf(stderr, "polygon (%zu corners; %s):\n", g_trace.corners.size(),
               g_trace.polygon_note.c_str());
  for (std::size_t i = 0; i < g_trace.corners.size(); ++i)
    std::fprintf(stderr, "  corner %zu: %s = %s\n", i, hex(g_trace.corners[i]).c_str(),
                 dec(g_trace.corners[i]).c_str());
  std::fprintf(stderr, "query: %s\n", g_trace.query.c_str());
  std::fflush(stderr);
  __builtin_trap();
}

#define FUZZ_CHECK(cond, msg)                                              \
  do {                                                                     \
    if (!(cond)) {                                                         \
      std::ostringstream fuzz_os_;                                         \
      fuzz_os_ << #cond << " -- " << msg;                                  \
      fail(fuzz_os_.str());                                                \
    }                                                                      \
  } while (false)

// A check with a name, which DFNKIT_FUZZ_SKIP=name1,name2 turns off: long runs use it to get
// past a finding already reported, so that they can find the next one.
bool skipped(const char* check) {
  static const std::string list = [] {
    const char* s = std::getenv("DFNKIT_FUZZ_SKIP");
    return "," + std::string(s ? s : "") + ",";
  }();
  return list.find("," + std::string(check) + ",") != std::string::npos;
}

#define FUZZ_CHECK_NAMED(check, cond, msg) \
  do {                                     \
    if (!skipped(check)) FUZZ_CHECK(cond, "[" check "] " << msg); \
  } while (false)

const char* name(k::Side s) { return k::to_string(s); }
const char* name(k::Sign s) { return k::to_string(s); }
const char* name(k::Comparison c) { return k::to_string(c); }
std::string name(const k::PointLocation& l) {
  return std::string(k::to_string(l.where)) + " " + std::to_string(l.index);
}
std::string name(const k::SegmentCrossing& c) {
  return std::string(k::to_string(c.kind)) + " " + std::to_string(c.index) + " at " +
         k::to_string(c.at) + " sides " + k::to_string(c.source_side) + "/" +
         k::to_string(c.target_side);
}
std::string name(const ref::LocationResult& l) {
  return std::string(ref::to_string(l.where)) + " " + std::to_string(l.index);
}
std::string name(const ref::CrossingResult& c) {
  return std::string(ref::to_string(c.kind)) + " " + std::to_string(c.index) + " at " +
         ref::to_string(c.at) + " sides " + std::to_string(c.source_side) + "/" +
         std::to_string(c.target_side);
}

// ---------------------------------------------------------------------------------------
// Byte reader: little-endian, reads zeros once the input is exhausted.

class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : p_(data), n_(size) {}
  bool empty() const { return n_ == 0; }
  std::uint8_t u8() {
    if (n_ == 0) return 0;
    --n_;
    return *p_++;
  }
  int i8() { return static_cast<std::int8_t>(u8()); }
  int i16() {
    const unsigned lo = u8(), hi = u8();
    return static_cast<std::int16_t>(static_cast<std::uint16_t>(lo | (hi << 8)));
  }
  std::uint64_t u64() {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= std::uint64_t(u8()) << (8 * i);
    return v;
  }

 private:
  const std::uint8_t* p_;
  std::size_t n_;
};

// ---------------------------------------------------------------------------------------
// Decoding doubles and points. The mode byte picks one of these for the whole input.

enum Mode : int { kRaw = 0, kSmallInt, kDyadic, kNearPlane, kMixed, kModeCount };

// A few ulps away from v (steps > 0 toward +inf); stays finite or gives up at infinity.
double nudge(double v, int steps) {
  for (int i = 0; i < steps; ++i) v = std::nextafter(v, HUGE_VAL);
  for (int i = 0; i > steps; --i) v = std::nextafter(v, -HUGE_VAL);
  return v;
}

// One perturbation byte: high bit clear = none; else `steps` ulps on one axis.
Point3 perturb(Point3 p, std::uint8_t b) {
  if (!(b & 0x80)) return p;
  const int axis = b % 3;
  const int steps = int((b >> 2) & 7) - 4;  // -4 .. 3
  double* c[3] = {&p.x, &p.y, &p.z};
  *c[axis] = nudge(*c[axis], steps == 0 ? 1 : steps);
  return p;
}

class Decoder {
 public:
  Decoder(Bytes& in, int mode) : in_(in), mode_(mode) {}

  int mode() const { return mode_; }

  // Header bytes of the modes that have one.
  void read_header() {
    if (mode_ == kDyadic || mode_ == kMixed) dyadic_base_ = 3 * in_.i8();
    if (mode_ == kNearPlane) {
      Point3 a{double(in_.i8()), double(in_.i8()), double(in_.i8())};
      Point3 b{double(in_.i8()), double(in_.i8()), double(in_.i8())};
      Point3 c{double(in_.i8()), double(in_.i8()), double(in_.i8())};
      base_ = a;
      du_ = k::sub_inexact(b, a);  // exact: small integers
      dv_ = k::sub_inexact(c, a);
      const int e = in_.i8();
      // Usually a modest scale; with the flag, out to the subnormal and overflow ranges.
      scale_ = (e & 1) ? 16 * (e >> 1) : (e >> 1);
      generator_ = in_.u8();
      radius_ = 8 + in_.u8();
      phase_ = in_.u8();
    }
  }

  double coordinate(int how) {
    switch (how) {
      case kRaw: return std::bit_cast<double>(in_.u64());
      case kSmallInt: return double(in_.i8());
      default: {  // dyadic: 16-bit numerator, exponent near the input's base exponent
        const int num = in_.i16();
        const int e = dyadic_base_ + (in_.i8() >> 3);
        return std::ldexp(double(num), e);
      }
    }
  }

  // An exact point of the plane base + s du + t dv (then scaled by a power of two).
  Point3 on_plane(double s, double t) const {
    // Small integers times multiples of 1/8: every product and sum is exact.
    Point3 p{base_.x + s * du_.x + t * dv_.x, base_.y + s * du_.y + t * dv_.y,
             base_.z + s * du_.z + t * dv_.z};
    return {std::ldexp(p.x, scale_), std::ldexp(p.y, scale_), std::ldexp(p.z, scale_)};
  }

  Point3 point() {
    switch (mode_) {
      case kNearPlane: {
        const double s = in_.i8() / 8.0, t = in_.i8() / 8.0;
        return perturb(on_plane(s, t), in_.u8());
      }
      case kMixed: {
        Point3 p;
        double* c[3] = {&p.x, &p.y, &p.z};
        for (double* v : c) *v = coordinate(in_.u8() % 3);
        return p;
      }
      default: {
        Point3 p;
        p.x = coordinate(mode_);
        p.y = coordinate(mode_);
        p.z = coordinate(mode_);
        return p;
      }
    }
  }

  // Corner i of n. In the near-plane mode with the generator flag, a convex polygon around
  // the plane's base point (rounded to the 1/8 grid), each corner then perturbed.
  Point3 corner(int i, int n) {
    if (mode_ == kNearPlane && (generator_ & 1)) {
      const double pi = 3.14159265358979323846;
      const double angle = 2 * pi * (i + phase_ / 256.0) / n;
      const double r = radius_ / 16.0;
      const double s = std::round(8 * r * std::cos(angle)) / 8;
      const double t = std::round(8 * r * std::sin(angle)) / 8;
      return perturb(on_plane(s, t), in_.u8());
    }
    return point();
  }

  // A tolerance for snapping, relative to the rib length (or exactly 0).
  double tolerance(const Point3& s, const Point3& t) {
    const std::uint8_t b = in_.u8();
    if (b == 0) return 0;
    const double len = k::distance_inexact(s, t);
    const double tol = len * (b / 128.0);
    return std::isfinite(tol) ? tol : 0;
  }

 private:
  Bytes& in_;
  int mode_;
  int dyadic_base_ = 0;
  Point3 base_, du_, dv_;
  int scale_ = 0;
  std::uint8_t generator_ = 0, radius_ = 8, phase_ = 0;
};

// ---------------------------------------------------------------------------------------
// Conversions between the kernel's enums and the reference's.

int to_ref(k::Side s) { return k::to_int(s); }

ref::Location to_ref(k::PolygonLocation l) {
  switch (l) {
    case k::PolygonLocation::Outside: return ref::Location::Outside;
    case k::PolygonLocation::Interior: return ref::Location::Interior;
    case k::PolygonLocation::OnEdge: return ref::Location::OnEdge;
    case k::PolygonLocation::OnCorner: return ref::Location::OnCorner;
  }
  return ref::Location::Outside;
}
bool same(const k::PointLocation& a, const ref::LocationResult& b) {
  return to_ref(a.where) == b.where && a.index == b.index;
}
ref::Crossing to_ref(k::CrossingKind c) {
  switch (c) {
    case k::CrossingKind::None: return ref::Crossing::None;
    case k::CrossingKind::Interior: return ref::Crossing::Interior;
    case k::CrossingKind::OnEdge: return ref::Crossing::OnEdge;
    case k::CrossingKind::AtCorner: return ref::Crossing::AtCorner;
    case k::CrossingKind::Coplanar: return ref::Crossing::Coplanar;
  }
  return ref::Crossing::None;
}
ref::Part to_ref(k::SegmentPart p) {
  switch (p) {
    case k::SegmentPart::Source: return ref::Part::Source;
    case k::SegmentPart::Target: return ref::Part::Target;
    case k::SegmentPart::Inside: return ref::Part::Inside;
  }
  return ref::Part::Inside;
}
bool same(const k::SegmentCrossing& a, const ref::CrossingResult& b) {
  if (to_ref(a.kind) != b.kind || a.index != b.index) return false;
  if (to_ref(a.source_side) != b.source_side || to_ref(a.target_side) != b.target_side)
    return false;
  return !a.meets() || to_ref(a.at) == b.at;
}
int to_ref(k::Comparison c) { return static_cast<int>(c); }
int to_ref(k::NearerEnd e) {
  return e == k::NearerEnd::Source ? -1 : (e == k::NearerEnd::Target ? 1 : 0);
}

// The same location or crossing in a polygon whose corner c' = c[map(c)]: indices follow.
struct IndexMap {
  int n = 0, rotation = 0;
  bool reversed = false;
  int corner(int c) const {
    if (c < 0) return c;
    const int r = reversed ? n - 1 - c : c;
    return ((r - rotation) % n + n) % n;
  }
  int edge(int e) const {
    if (e < 0) return e;
    const int r = reversed ? n - 2 - e : e;
    return ((r - rotation) % n + n) % n;
  }
};

k::PointLocation mapped(const k::PointLocation& l, const IndexMap& m) {
  k::PointLocation r = l;
  if (l.where == k::PolygonLocation::OnCorner) r.index = m.corner(l.index);
  if (l.where == k::PolygonLocation::OnEdge) r.index = m.edge(l.index);
  return r;
}

k::SegmentCrossing mapped(const k::SegmentCrossing& c, const IndexMap& m) {
  k::SegmentCrossing r = c;
  if (c.kind == k::CrossingKind::AtCorner) r.index = m.corner(c.index);
  if (c.kind == k::CrossingKind::OnEdge) r.index = m.edge(c.index);
  if (m.reversed) r.source_side = k::opposite(c.source_side), r.target_side = k::opposite(c.target_side);
  return r;
}

bool same(const k::SegmentCrossing& a, const k::SegmentCrossing& b) {
  return a.kind == b.kind && a.index == b.index && a.source_side == b.source_side &&
         a.target_side == b.target_side && (!a.meets() || a.at == b.at);
}

// ---------------------------------------------------------------------------------------
// The polygon under test, its rotations and reversals, and the references.

struct Variant {
  k::FracturePolygon polygon;
  IndexMap map;  // original index -> index in this variant
};

struct Subject {
  const k::FracturePolygon* polygon = nullptr;
  std::vector<Variant> variants;
  std::optional<ref::Plane> plane;
  std::optional<ref::Polygon> reference;  // lifted along the kernel's projection axis
};

std::vector<Point3> transformed(const std::vector<Point3>& c, const IndexMap& m) {
  std::vector<Point3> out(c.size());
  for (int i = 0; i < int(c.size()); ++i) out[m.corner(i)] = c[i];
  return out;
}

std::string corners_note(const k::FracturePolygon& p) {
  std::ostringstream s;
  s << "accepted; plane corners " << p.plane_corners()[0] << ", " << p.plane_corners()[1]
    << ", " << p.plane_corners()[2] << "; axis " << p.projection_axis()
    << (p.is_exactly_planar() ? "; exactly planar" : "; lifted corners");
  return s.str();
}

// Invariants of one accepted polygon that need no query.
void check_polygon(const k::FracturePolygon& p, const ref::Plane& plane, const ref::Polygon& rp) {
  const std::size_t n = p.size();
  const auto& pc = p.plane_corners();
  FUZZ_CHECK(pc[0] < n && pc[1] < n && pc[2] < n && pc[0] != pc[1] && pc[1] != pc[2] &&
                 pc[0] != pc[2],
             "plane corners are three distinct corners");
  FUZZ_CHECK(p.plane().a() == p.corner(pc[0]) && p.plane().b() == p.corner(pc[1]) &&
                 p.plane().c() == p.corner(pc[2]),
             "the classifier's plane goes through the plane corners");
  // Cyclic order from the smallest of the three.
  const auto pos = [&](std::size_t j) { return (j + n - pc[0]) % n; };
  FUZZ_CHECK(pos(pc[1]) < pos(pc[2]), "plane corners in cyclic order");
  bool planar = true;
  for (std::size_t i = 0; i < n; ++i) {
    const k::Side s = p.corner_side(i);
    FUZZ_CHECK(to_ref(s) == plane.side(p.corner(i)),
               "corner_side(" << i << ") = " << name(s) << ", reference " << plane.side(p.corner(i)));
    planar = planar && s == k::Side::On;
    FUZZ_CHECK(p.side(p.lifted_corner(i)) == k::Side::On, "lifted corner " << i << " is on the plane");
    const int u = (p.projection_axis() + 1) % 3, v = (p.projection_axis() + 2) % 3;
    const k::ExactPoint3& l = p.lifted_corner(i);
    FUZZ_CHECK(l[u] == p.corner(i)[u] && l[v] == p.corner(i)[v],
               "lifting keeps the projected coordinates of corner " << i);
    const ref::QPoint& rl = rp.corners[i];
    FUZZ_CHECK_NAMED("rounding", k::round_to_nearest(l) == ref::round_to_double(rl) &&
                   (s != k::Side::On || k::round_to_nearest(l) == p.corner(i)),
               "lifted corner " << i << " matches the reference lift");
  }
  for (std::size_t i = 0; i < 3; ++i)
    FUZZ_CHECK(p.corner_side(pc[i]) == k::Side::On, "a plane corner is on the plane");
  FUZZ_CHECK(planar == p.is_exactly_planar(), "is_exactly_planar matches the corner sides");
  const int axis = p.projection_axis();
  FUZZ_CHECK(axis >= 0 && axis < 3 && ref::sign(plane.normal[axis]) != 0,
             "the projection axis has a non-zero normal component");
  FUZZ_CHECK(k::to_int(p.projected_orientation()) == ref::sign(plane.normal[axis]),
             "projected orientation is the sign of the normal component");
  FUZZ_CHECK(rp.is_strictly_convex(), "an accepted polygon is strictly convex (reference)");
}

// The planarity contract, exactly and with a factor 2 of slack for the rounded distances the
// kernel compares: every corner is within tolerance x diameter of the canonical plane, i.e.
// height^2 <= (2 tol)^2 diameter^2 |normal|^2 with height = normal . (corner - a).
void check_planarity(const k::FracturePolygon& p, const ref::Plane& plane) {
  const double tol = k::PolygonOptions{}.planarity_tolerance;
  ref::Q diameter2 = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const ref::Q d2 = ref::squared_distance(ref::to_q(p.corner(i)), ref::to_q(p.corner(j)));
      if (d2 > diameter2) diameter2 = d2;
    }
  const ref::Q n2 = ref::dot(plane.normal, plane.normal);
  const ref::Q slack = ref::Q(4) * ref::to_q(tol) * ref::to_q(tol);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const ref::Q h = plane.height(ref::to_q(p.corner(i)));
    FUZZ_CHECK_NAMED("planarity", h * h <= slack * diameter2 * n2,
                     "accepted corner " << i << " is "
                         << std::sqrt(ref::Q(h * h / n2).get_d()) / std::sqrt(diameter2.get_d())
                         << " x diameter off the canonical plane (tolerance " << tol << ")");
  }
}

// remove_collinear_corners: a subsequence of the input without repeated consecutive
// corners and, above three corners, without a corner strictly between its neighbours;
// applying it again changes nothing.
bool same_bits(const Point3& a, const Point3& b) {  // NaN corners are compared too
  return std::bit_cast<std::uint64_t>(a.x) == std::bit_cast<std::uint64_t>(b.x) &&
         std::bit_cast<std::uint64_t>(a.y) == std::bit_cast<std::uint64_t>(b.y) &&
         std::bit_cast<std::uint64_t>(a.z) == std::bit_cast<std::uint64_t>(b.z);
}

void check_remove_collinear(const std::vector<Point3>& c) {
  const std::vector<Point3> r = k::remove_collinear_corners(c);
  std::size_t j = 0;
  for (const Point3& p : r) {
    while (j < c.size() && !same_bits(c[j], p)) ++j;
    FUZZ_CHECK(j < c.size(), "remove_collinear_corners returns a subsequence of its input");
    ++j;
  }
  const std::size_t n = r.size();
  for (std::size_t i = 0; n > 1 && i < n; ++i)
    FUZZ_CHECK(!(r[i] == r[(i + 1) % n]), "no repeated consecutive corner is left (" << i << ")");
  bool finite = true;
  for (const Point3& p : r) finite = finite && k::is_finite(p);
  if (finite && n > 3)
    for (std::size_t i = 0; i < n; ++i) {
      const ref::QPoint a = ref::to_q(r[(i + n - 1) % n]), b = ref::to_q(r[i]), d = ref::to_q(r[(i + 1) % n]);
      const bool between = ref::collinear(a, b, d) && ref::sign(ref::dot(ref::sub(b, a), ref::sub(d, b))) > 0;
      FUZZ_CHECK(!between, "corner " << i << " of the result lies strictly between its neighbours");
    }
  const std::vector<Point3> again = k::remove_collinear_corners(r);
  FUZZ_CHECK(again.size() == r.size() && std::equal(r.begin(), r.end(), again.begin(), same_bits),
             "remove_collinear_corners is idempotent");
}

// A rejection must be true where it can be checked without the canonical plane.
void check_rejection(const std::vector<Point3>& c, const k::PolygonError& e) {
  const int n = int(c.size());
  const int i = e.corner();
  switch (e.defect()) {
    case k::PolygonDefect::NonFiniteCorner:
      FUZZ_CHECK(i >= 0 && i < n && !k::is_finite(c[i]), "the corner named is not finite");
      break;
    case k::PolygonDefect::RepeatedCorner: {
      bool found = false;
      for (int j = 0; j < n; ++j) found = found || (j != i && i >= 0 && i < n && c[j] == c[i]);
      FUZZ_CHECK(found, "the corner named is repeated");
      break;
    }
    case k::PolygonDefect::Degenerate: {
      bool all = true;
      for (int j = 2; j < n; ++j) all = all && ref::collinear(c[0], c[1], c[j]);
      FUZZ_CHECK_NAMED("degenerate", all,
                       "rejected as degenerate (all corners on one line) but corners 0, 1 and "
                       "another are not collinear: " << e.what());
      break;
    }
    default:
      break;  // needs the canonical plane or its projection
  }
}

// ---------------------------------------------------------------------------------------
// Queries.


void check_point(const Subject& sub, const Point3& p) {
  if (!k::is_finite(p)) return;
  g_trace.query = "point " + hex(p) + " = " + dec(p);
  const k::FracturePolygon& poly = *sub.polygon;
  const k::PlaneClassifier& pl = poly.plane();
  const k::Side side = poly.side(p);
  const k::Sign o = k::orient3d(pl.a(), pl.b(), pl.c(), p);
  FUZZ_CHECK(side == k::to_side(o), "side() = " << name(side) << ", orient3d = " << name(o));
  const int rs = sub.plane->side(p);
  FUZZ_CHECK(to_ref(side) == rs, "side() = " << name(side) << ", reference " << rs);
  k::Side batch = k::Side::On;
  pl.classify(&p, 1, &batch);
  FUZZ_CHECK(batch == side, "batch classify = " << name(batch) << ", single " << name(side));
  FUZZ_CHECK(poly.side(k::to_exact(p)) == side, "side of the exact point equals side()");

  const k::PointLocation loc = k::locate_in_polygon(poly, p);
  const k::PointLocation loc_exact = k::locate_in_polygon(poly, k::to_exact(p));
  FUZZ_CHECK(loc == loc_exact, "locate " << name(loc) << ", exact overload " << name(loc_exact));
  const ref::LocationResult rl = sub.reference->locate(p);
  FUZZ_CHECK(same(loc, rl), "locate " << name(loc) << ", reference " << name(rl));

  for (const Variant& v : sub.variants) {
    const k::Side vs = v.polygon.side(p);
    const k::Side want = v.map.reversed ? k::opposite(side) : side;
    FUZZ_CHECK(vs == want, "side in the polygon rotated by " << v.map.rotation
                               << (v.map.reversed ? ", reversed" : "") << " is " << name(vs)
                               << ", original " << name(side));
    const k::PointLocation vl = k::locate_in_polygon(v.polygon, p);
    FUZZ_CHECK(vl == mapped(loc, v.map), "locate in the polygon rotated by "
                                             << v.map.rotation << (v.map.reversed ? ", reversed" : "")
                                             << " is " << name(vl) << ", original " << name(loc));
  }
}

k::PolygonLocation to_location(k::CrossingKind c) {
  switch (c) {
    case k::CrossingKind::Interior: return k::PolygonLocation::Interior;
    case k::CrossingKind::OnEdge: return k::PolygonLocation::OnEdge;
    case k::CrossingKind::AtCorner: return k::PolygonLocation::OnCorner;
    default: return k::PolygonLocation::Outside;
  }
}

k::SegmentPart swapped(k::SegmentPart p) {
  return p == k::SegmentPart::Source ? k::SegmentPart::Target
                                     : (p == k::SegmentPart::Target ? k::SegmentPart::Source : p);
}

k::Comparison reversed(k::Comparison c) { return static_cast<k::Comparison>(-static_cast<int>(c)); }

void check_rib_plane(const Subject& sub, const Point3& s, const Point3& t,
                     const k::SegmentCrossing& c, double tol) {
  const k::FracturePolygon& poly = *sub.polygon;
  const k::PlaneClassifier& pl = poly.plane();
  const bool crosses = c.source_side != c.target_side &&
                       !(c.source_side == k::Side::On && c.target_side == k::Side::On);
  if (!crosses) {
    bool threw = false;
    try {
      (void)k::construct_rib_plane_intersection(pl, s, t);
    } catch (const k::InputError&) {
      threw = true;
    }
    FUZZ_CHECK(threw, "construct_rib_plane_intersection refuses a rib that does not cross");
    return;
  }
  const k::ExactPoint3 xe = k::construct_rib_plane_intersection_exact(pl, s, t);
  FUZZ_CHECK(poly.side(xe) == k::Side::On, "the exact rib-plane point is on the plane");
  const k::PointLocation xl = k::locate_in_polygon(poly, xe);
  FUZZ_CHECK(xl.where == to_location(c.kind) && (c.kind == k::CrossingKind::None || xl.index == c.index),
             "crossing " << name(c) << " but the exact rib-plane point is " << name(xl));
  const Point3 x = k::construct_rib_plane_intersection(pl, s, t);
  const Point3 rx = ref::round_to_double(ref::rib_plane_intersection(*sub.plane, s, t));
  FUZZ_CHECK_NAMED("rounding", x == rx,
                   "rib-plane point " << hex(x) << ", reference (correctly rounded) " << hex(rx));
  FUZZ_CHECK(std::min(s.x, t.x) <= x.x && x.x <= std::max(s.x, t.x) && std::min(s.y, t.y) <= x.y &&
                 x.y <= std::max(s.y, t.y) && std::min(s.z, t.z) <= x.z && x.z <= std::max(s.z, t.z),
             "the rounded rib-plane point " << hex(x) << " lies in the rib's bounding box");
  if (c.source_side == k::Side::On) FUZZ_CHECK(x == s, "a source on the plane is the point");
  if (c.target_side == k::Side::On) FUZZ_CHECK(x == t, "a target on the plane is the point");
  // The point does not depend on the plane's orientation or on the rib's direction.
  for (const Variant& v : sub.variants) {
    if (!v.map.reversed || v.map.rotation != 0) continue;
    const Point3 xr = k::construct_rib_plane_intersection(v.polygon.plane(), s, t);
    FUZZ_CHECK(xr == x, "rib-plane point with the reversed plane " << hex(xr) << " vs " << hex(x));
  }
  const Point3 xt = k::construct_rib_plane_intersection(pl, t, s);
  FUZZ_CHECK(xt == x, "rib-plane point of the reversed rib " << hex(xt) << " vs " << hex(x));

  const k::RibSnapQuery q = k::query_rib_snap(pl, s, t, tol);
  const ref::SnapReference rq = ref::rib_snap(*sub.plane, s, t, tol);
  FUZZ_CHECK(to_ref(q.nearer) == rq.nearer && to_ref(q.source_distance_vs_tol) == rq.source_vs_tol &&
                 to_ref(q.target_distance_vs_tol) == rq.target_vs_tol,
             "query_rib_snap(tol " << hex(tol) << ") = nearer " << k::to_string(q.nearer)
                                   << ", source " << name(q.source_distance_vs_tol) << ", target "
                                   << name(q.target_distance_vs_tol) << "; reference " << rq.nearer
                                   << ", " << rq.source_vs_tol << ", " << rq.target_vs_tol);
  FUZZ_CHECK(q.parameter_inexact >= 0 && q.parameter_inexact <= 1, "parameter in [0, 1]");
  const k::RibSnapQuery qt = k::query_rib_snap(pl, t, s, tol);
  FUZZ_CHECK(to_ref(qt.nearer) == -to_ref(q.nearer) &&
                 qt.source_distance_vs_tol == q.target_distance_vs_tol &&
                 qt.target_distance_vs_tol == q.source_distance_vs_tol,
             "query_rib_snap of the reversed rib swaps the ends");
}

void check_segment(const Subject& sub, const Point3& s, const Point3& t, double tol) {
  if (!k::is_finite(s) || !k::is_finite(t) || s == t) return;
  check_point(sub, s);
  check_point(sub, t);
  g_trace.query = "segment " + hex(s) + " -> " + hex(t) + " = " + dec(s) + " -> " + dec(t) +
                  ", tol " + hex(tol);
  const k::FracturePolygon& poly = *sub.polygon;
  const k::SegmentCrossing c = k::segment_crosses_polygon(poly, s, t);
  ++g_crossings[int(c.kind)];
  FUZZ_CHECK(c.source_side == poly.side(s) && c.target_side == poly.side(t), "crossing sides are side()");
  const k::SegmentCrossing cs = k::segment_crosses_polygon(poly, s, t, c.source_side, c.target_side);
  FUZZ_CHECK(same(c, cs), "crossing with given sides " << name(cs) << " vs " << name(c));
  const ref::CrossingResult rc = ref::segment_crossing(*sub.reference, s, t);
  FUZZ_CHECK(same(c, rc), "crossing " << name(c) << ", reference " << name(rc));

  const k::SegmentCrossing ct = k::segment_crosses_polygon(poly, t, s);
  FUZZ_CHECK(ct.kind == c.kind && ct.index == c.index && ct.source_side == c.target_side &&
                 ct.target_side == c.source_side && (!c.meets() || ct.at == swapped(c.at)),
             "crossing of the reversed segment " << name(ct) << " vs " << name(c));
  for (const Variant& v : sub.variants) {
    const k::SegmentCrossing vc = k::segment_crosses_polygon(v.polygon, s, t);
    FUZZ_CHECK(same(vc, mapped(c, v.map)), "crossing in the polygon rotated by "
                                               << v.map.rotation << (v.map.reversed ? ", reversed" : "")
                                               << " is " << name(vc) << ", original " << name(c));
  }
  check_rib_plane(sub, s, t, c, tol);
}

// The reference's angle range about the axis (o, d) from the half-plane of r: 0 = zero,
// 1 = (0, pi), 2 = pi, 3 = (pi, 2 pi).
int ref_range(const ref::QPoint& o, const ref::QPoint& d, const ref::QPoint& r, const ref::QPoint& p) {
  const int s = ref::orient3d(o, d, r, p);
  if (s > 0) return 1;
  if (s < 0) return 3;
  const ref::QPoint a = ref::sub(d, o);
  const int same_half = ref::sign(ref::dot(ref::cross(a, ref::sub(r, o)), ref::cross(a, ref::sub(p, o))));
  return same_half > 0 ? 0 : 2;
}

int ref_compare(const ref::QPoint& o, const ref::QPoint& d, const ref::QPoint& r, const ref::QPoint& p,
                const ref::QPoint& q) {
  const int rp = ref_range(o, d, r, p), rq = ref_range(o, d, r, q);
  if (rp != rq) return rp < rq ? -1 : 1;
  if (rp == 0 || rp == 2) return 0;
  return -ref::orient3d(o, d, p, q);  // the sine of the turn from p to q
}

int ref_turn(const ref::QPoint& o, const ref::QPoint& d, const ref::QPoint& p, const ref::QPoint& q) {
  const int s = ref::orient3d(o, d, p, q);
  if (s > 0) return 1;
  if (s < 0) return 3;
  return ref_range(o, d, p, q);
}

void check_dihedral(const Point3& o, const Point3& d, const Point3& r, const std::vector<Point3>& faces) {
  if (!k::is_finite(o) || !k::is_finite(d) || !k::is_finite(r) || o == d) return;
  const ref::QPoint qo = ref::to_q(o), qd = ref::to_q(d), qr = ref::to_q(r);
  if (ref::collinear(qo, qd, qr)) return;
  std::vector<Point3> pts;
  std::vector<ref::QPoint> qpts;
  for (const Point3& p : faces) {
    if (!k::is_finite(p)) continue;
    const ref::QPoint qp = ref::to_q(p);
    if (ref::collinear(qo, qd, qp)) continue;
    pts.push_back(p);
    qpts.push_back(qp);
  }
  if (pts.empty()) return;
  g_trace.query = "dihedral axis " + hex(o) + " -> " + hex(d) + ", reference " + hex(r) + ", faces";
  for (const Point3& p : pts) g_trace.query += " " + hex(p);

  const k::DihedralOrder order(o, d, r);
  const k::DihedralOrder back(d, o, r);
  std::vector<k::AngleRange> ranges;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const k::AngleRange rg = order.range(pts[i]);
    ranges.push_back(rg);
    const int want = ref_range(qo, qd, qr, qpts[i]);
    FUZZ_CHECK(int(rg) == want, "range of face " << i << " = " << k::to_string(rg) << ", reference " << want);
    FUZZ_CHECK(k::classify_dihedral_angle(o, d, r, pts[i]) == rg, "classify_dihedral_angle = range");
    const int mirrored = want == 1 ? 3 : (want == 3 ? 1 : want);
    FUZZ_CHECK(int(back.range(pts[i])) == mirrored, "reversing the axis mirrors the range of face " << i);
    FUZZ_CHECK(order.compare(pts[i], pts[i]) == k::Comparison::Equal, "compare(p, p) is Equal");
  }
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (std::size_t j = 0; j < pts.size(); ++j) {
      if (i == j) continue;
      const k::Comparison c = order.compare(pts[i], pts[j]);
      const int want = ref_compare(qo, qd, qr, qpts[i], qpts[j]);
      FUZZ_CHECK(to_ref(c) == want, "compare(face " << i << ", face " << j << ") = " << name(c)
                                                    << ", reference " << want);
      FUZZ_CHECK(order.compare(pts[j], pts[i]) == reversed(c), "compare is antisymmetric");
      FUZZ_CHECK(order(pts[i], pts[j]) == (c == k::Comparison::Smaller), "operator() is compare < 0");
      FUZZ_CHECK(k::compare_dihedral_angles(o, d, r, pts[i], pts[j]) == c, "compare_dihedral_angles = compare");
      if (ranges[i] == ranges[j])
        FUZZ_CHECK(order.compare_in_range(pts[i], pts[j], ranges[i]) == c, "compare_in_range = compare");
      const k::DihedralTurn turn = k::dihedral_turn(o, d, pts[i], pts[j]);
      const int want_turn = ref_turn(qo, qd, qpts[i], qpts[j]);
      FUZZ_CHECK(int(turn) == want_turn, "dihedral_turn(face " << i << ", face " << j << ") = "
                                             << k::to_string(turn) << ", reference " << want_turn);
      const int mirrored = want_turn == 1 ? 3 : (want_turn == 3 ? 1 : want_turn);
      FUZZ_CHECK(int(k::dihedral_turn(d, o, pts[i], pts[j])) == mirrored, "reversing the axis mirrors the turn");
    }
  // sort_around_axis: nondecreasing angles, equal angles by index.
  std::vector<std::size_t> idx(pts.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = idx.size() - 1 - i;
  k::sort_around_axis(order, pts, idx);
  std::vector<std::uint32_t> idx32(pts.size());
  for (std::size_t i = 0; i < idx32.size(); ++i) idx32[i] = std::uint32_t(i);
  k::sort_around_axis(o, d, r, pts, idx32);
  for (std::size_t i = 0; i < idx.size(); ++i) {
    FUZZ_CHECK(idx[i] == idx32[i], "sort_around_axis does not depend on the input order");
    if (i == 0) continue;
    const int c = ref_compare(qo, qd, qr, qpts[idx[i - 1]], qpts[idx[i]]);
    FUZZ_CHECK(c < 0 || (c == 0 && idx[i - 1] < idx[i]), "sort_around_axis order at position " << i);
  }
}

// ---------------------------------------------------------------------------------------
// Two polygons: intersect_polygons is symmetric in its arguments, and every point it
// returns lies on both planes, in both polygons where it says.

void check_intersection_points(const k::FracturePolygon& p, const k::FracturePolygon& q,
                               const k::PolygonIntersection& r, const char* which) {
  const auto check_one = [&](const k::IntersectionPoint& x, int i) {
    FUZZ_CHECK(p.side(x.exact) == k::Side::On && q.side(x.exact) == k::Side::On,
               which << " point " << i << " lies on both canonical planes");
    FUZZ_CHECK(x.rounded == k::round_to_nearest(x.exact), which << " point " << i << " rounded once");
    const k::PointLocation a = k::locate_in_polygon(p, x.exact), b = k::locate_in_polygon(q, x.exact);
    FUZZ_CHECK(a == x.in_first && b == x.in_second,
               which << " point " << i << " is " << name(x.in_first) << " / " << name(x.in_second)
                     << ", located " << name(a) << " / " << name(b));
    FUZZ_CHECK(a.where != k::PolygonLocation::Outside && b.where != k::PolygonLocation::Outside,
               which << " point " << i << " is in both polygons");
  };
  const std::size_t want = r.shape == k::OverlapShape::Point ? 1 : (r.shape == k::OverlapShape::Segment ? 2 : 0);
  FUZZ_CHECK(r.count == want, which << ": count " << r.count << " for shape " << k::to_string(r.shape));
  FUZZ_CHECK(r.is_empty() == (r.shape == k::OverlapShape::Empty), which << ": is_empty");
  switch (r.kind) {
    case k::IntersectionKind::Empty: FUZZ_CHECK(r.shape == k::OverlapShape::Empty, which << ": kind/shape"); break;
    case k::IntersectionKind::Point: FUZZ_CHECK(r.shape == k::OverlapShape::Point, which << ": kind/shape"); break;
    case k::IntersectionKind::Segment: FUZZ_CHECK(r.shape == k::OverlapShape::Segment, which << ": kind/shape"); break;
    case k::IntersectionKind::CoplanarOverlap: break;
  }
  for (std::size_t i = 0; i < r.count && i < 2; ++i) check_one(r.ends[i], int(i));
  if (r.count == 2) FUZZ_CHECK(r.ends[0].exact < r.ends[1].exact, which << ": segment ends in lexicographic order");
  if (r.shape == k::OverlapShape::Polygon) {
    FUZZ_CHECK(r.polygon.size() >= 3, which << ": an overlap polygon has 3 corners or more");
    for (std::size_t i = 0; i < r.polygon.size(); ++i) check_one(r.polygon[i], int(i));
  }
}

void check_polygon_pair(const k::FracturePolygon& p, const std::vector<Point3>& second_corners, double tol) {
  std::optional<k::FracturePolygon> q;
  try {
    q.emplace(second_corners);
  } catch (const k::PolygonError&) {
    return;
  }
  g_trace.query = "second polygon";
  for (const Point3& c : second_corners) g_trace.query += " " + hex(c);
  const k::PolygonIntersection pq = k::intersect_polygons(p, *q);
  const k::PolygonIntersection qp = k::intersect_polygons(*q, p);
  check_intersection_points(p, *q, pq, "intersect(first, second)");
  check_intersection_points(*q, p, qp, "intersect(second, first)");
  FUZZ_CHECK(pq.kind == qp.kind && pq.shape == qp.shape && pq.count == qp.count,
             "intersect_polygons is symmetric: " << k::to_string(pq.kind) << "/" << k::to_string(pq.shape)
                                                 << " vs " << k::to_string(qp.kind) << "/" << k::to_string(qp.shape));
  for (std::size_t i = 0; i < pq.count && i < 2; ++i)
    FUZZ_CHECK(pq.ends[i].exact == qp.ends[i].exact && pq.ends[i].in_first == qp.ends[i].in_second &&
                   pq.ends[i].in_second == qp.ends[i].in_first,
               "intersect_polygons is symmetric: end " << i << " " << hex(pq.ends[i].rounded) << " vs "
                                                       << hex(qp.ends[i].rounded));
  if (pq.shape == k::OverlapShape::Polygon) {
    FUZZ_CHECK(pq.polygon.size() == qp.polygon.size(), "the overlap polygon has the same corners both ways");
    for (const k::IntersectionPoint& x : pq.polygon) {
      bool found = false;
      for (const k::IntersectionPoint& y : qp.polygon) found = found || x.exact == y.exact;
      FUZZ_CHECK(found, "overlap corner " << hex(x.rounded) << " is found both ways");
    }
  }
  const k::PolygonContact c = k::find_polygon_contact(p, *q, tol);
  FUZZ_CHECK((c.kind == k::ContactKind::Intersecting) == !pq.is_empty(),
             "find_polygon_contact says " << int(c.kind) << " but the intersection is "
                                          << k::to_string(pq.shape));
  FUZZ_CHECK(c.kind != k::ContactKind::WithinTolerance || c.contact.source != k::ContactSource::None,
             "a contact within tolerance has a contact segment");
}

// ---------------------------------------------------------------------------------------
// The input: mode, corners, queries.

constexpr int kMaxQueries = 16;
constexpr int kKinds = 11;

// A point on or near a corner or an edge of the polygon, from two bytes.
Point3 feature(Bytes& in, const std::vector<Point3>& corners, bool perturbed) {
  const std::uint8_t sel = in.u8();
  const std::size_t n = corners.size();
  const std::size_t i = (sel >> 1) % n;
  Point3 p = corners[i];
  if (!(sel & 1)) {  // an edge point, rounded: on or next to the edge
    const Point3& a = corners[i];
    const Point3& b = corners[(i + 1) % n];
    const double f = (in.u8() % 17) / 16.0;
    p = {a.x + (b.x - a.x) * f, a.y + (b.y - a.y) * f, a.z + (b.z - a.z) * f};
  }
  return perturbed ? perturb(p, in.u8()) : p;
}

void run(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  const int mode = in.u8() % kModeCount;
  const int n = 3 + in.u8() % 6;
  Decoder dec(in, mode);
  dec.read_header();
  std::vector<Point3> corners;
  for (int i = 0; i < n; ++i) corners.push_back(dec.corner(i, n));
  g_trace = Trace{corners, "not built yet", "remove_collinear_corners"};
  std::fill(std::begin(g_crossings), std::end(g_crossings), 0);
  check_remove_collinear(corners);
  g_trace.query = "polygon construction";

  std::optional<k::FracturePolygon> poly;
  std::string why;
  try {
    poly.emplace(corners);
  } catch (const k::PolygonError& e) {
    why = e.what();  // bad input may be rejected, for the reason it gives
    g_trace.polygon_note = "rejected: " + why;
    check_rejection(corners, e);
  }
  g_trace.polygon_note = poly ? corners_note(*poly) : "rejected: " + why;

  Subject sub;
  if (poly) {
    sub.polygon = &*poly;
    sub.plane.emplace(poly->plane().a(), poly->plane().b(), poly->plane().c());
    sub.reference.emplace(corners, poly->plane().a(), poly->plane().b(), poly->plane().c(),
                          poly->projection_axis());
    check_polygon(*poly, *sub.plane, *sub.reference);
    // The axis is documented as the exact normal's largest component, the first on ties.
    const int axis = poly->projection_axis();
    FUZZ_CHECK_NAMED("axis", axis == ref::dominant_axis(sub.plane->normal),
                     "projection axis " << axis << ", the exact normal's largest component is "
                                        << ref::dominant_axis(sub.plane->normal));
    check_planarity(*poly, *sub.plane);
  }
  // Validity and the canonical plane do not depend on where the corner list starts or on
  // its direction. Three variants per input keep the executions fast: a rotation, the
  // reversal, and a reversed rotation, both rotations picked by the input's last byte.
  const int pick = size > 0 ? data[size - 1] : 0;
  const int r1 = 1 + pick % (n - 1), r2 = (pick / 8) % n;
  for (int reversed = 0; reversed < 2; ++reversed)
    for (int rotation = 0; rotation < n; ++rotation) {
      if (!reversed && rotation != r1) continue;
      if (reversed && rotation != 0 && rotation != r2) continue;
      const IndexMap m{n, rotation, reversed != 0};
      const std::vector<Point3> vc = transformed(corners, m);
      g_trace.query = "polygon rotated by " + std::to_string(rotation) + (reversed ? ", reversed" : "");
      std::optional<k::FracturePolygon> v;
      std::string vwhy;
      try {
        v.emplace(vc);
      } catch (const k::PolygonError& e) {
        vwhy = e.what();
      }
      FUZZ_CHECK(v.has_value() == poly.has_value(),
                 (v ? std::string("variant accepted") : "variant rejected: " + vwhy));
      if (!v) continue;
      const k::PlaneClassifier& a = poly->plane();
      const k::PlaneClassifier& b = v->plane();
      FUZZ_CHECK(a.a() == b.a() && (reversed ? (a.b() == b.c() && a.c() == b.b())
                                             : (a.b() == b.b() && a.c() == b.c())),
                 "the canonical plane corners follow the corner order");
      FUZZ_CHECK(v->projection_axis() == poly->projection_axis(), "same projection axis");
      FUZZ_CHECK(v->is_exactly_planar() == poly->is_exactly_planar(), "same planarity");
      sub.variants.push_back({std::move(*v), m});
    }

  int counts[kKinds] = {};
  for (int qn = 0; qn < kMaxQueries && !in.empty(); ++qn) {
    const int kind = in.u8() % kKinds;
    ++counts[kind];
    if (kind == 10) {  // a second polygon: corners are points or features of the first
      const int n2 = 3 + in.u8() % 6;
      std::vector<Point3> second;
      for (int i = 0; i < n2; ++i)
        second.push_back((in.u8() & 1) ? feature(in, corners, true) : dec.point());
      const std::uint8_t tb = in.u8();
      if (poly) {
        const double tol = poly->diameter_inexact() * (tb / 1024.0);
        check_polygon_pair(*poly, second, std::isfinite(tol) ? tol : 0.0);
      }
      continue;
    }
    if (kind >= 8) {  // dihedral order, with or without the polygon
      Point3 o, d, r;
      std::vector<Point3> faces;
      if (kind == 8) {
        const std::size_t i = in.u8() % corners.size();
        o = corners[i];
        d = corners[(i + 1) % corners.size()];
        r = dec.point();
        faces = {corners[(i + 2) % corners.size()], dec.point(), feature(in, corners, true)};
      } else {
        o = dec.point();
        d = dec.point();
        r = dec.point();
        faces = {dec.point(), dec.point(), dec.point()};
      }
      faces.push_back(r);
      check_dihedral(o, d, r, faces);
      continue;
    }
    if (!poly) {
      // Consume nothing more: without a polygon the remaining queries are not meaningful.
      break;
    }
    switch (kind) {
      case 0: check_point(sub, dec.point()); break;
      case 1: {
        const Point3 s = dec.point(), t = dec.point();
        check_segment(sub, s, t, dec.tolerance(s, t));
        break;
      }
      case 2:
      case 3: check_point(sub, feature(in, corners, true)); break;
      case 4: {  // a rib through (or next to) a corner or edge point
        const Point3 x = feature(in, corners, false);
        const int e = in.i8() >> 2;
        const Point3 dir{std::ldexp(double(in.i8()), e), std::ldexp(double(in.i8()), e),
                         std::ldexp(double(in.i8()), e)};
        const double m = 1 + in.u8() % 4;
        const Point3 s = perturb({x.x + dir.x, x.y + dir.y, x.z + dir.z}, in.u8());
        const Point3 t = perturb({x.x - m * dir.x, x.y - m * dir.y, x.z - m * dir.z}, in.u8());
        check_segment(sub, s, t, dec.tolerance(s, t));
        break;
      }
      case 5: {
        const Point3 s = feature(in, corners, true), t = dec.point();
        check_segment(sub, s, t, dec.tolerance(s, t));
        break;
      }
      case 6: {
        const Point3 s = feature(in, corners, true), t = feature(in, corners, true);
        check_segment(sub, s, t, dec.tolerance(s, t));
        break;
      }
      case 7: {  // a rib a few ulps long
        const Point3 s = dec.point();
        const Point3 t = perturb(perturb(s, in.u8() | 0x80), in.u8());
        check_segment(sub, s, t, dec.tolerance(s, t));
        break;
      }
    }
  }
  if (std::getenv("DFNKIT_FUZZ_VERBOSE")) {  // what an input exercises, for corpus work
    std::fprintf(stderr, "mode %d, %d corners, %s; queries by kind:", mode, n,
                 g_trace.polygon_note.c_str());
    for (int c : counts) std::fprintf(stderr, " %d", c);
    std::fprintf(stderr, "; crossings none/interior/edge/corner/coplanar:");
    for (int c : g_crossings) std::fprintf(stderr, " %d", c);
    std::fprintf(stderr, "\n");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    run(data, size);
  } catch (const dfn::kernel::AssertionError& e) {
    fail(std::string("AssertionError: ") + e.what());
  } catch (const dfn::kernel::Error& e) {
    fail(std::string("unexpected dfnkit exception: ") + e.what());
  } catch (const std::exception& e) {
    fail(std::string("unexpected exception: ") + e.what());
  }
  return 0;
}
