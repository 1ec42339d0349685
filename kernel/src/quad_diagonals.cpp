#include "dfnkit/kernel/quad_diagonals.h"

#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/orient.h"

namespace dfn::kernel {

const char* to_string(QuadDiagonals d) {
  switch (d) {
    case QuadDiagonals::None: return "none";
    case QuadDiagonals::First: return "first";
    case QuadDiagonals::Second: return "second";
    case QuadDiagonals::Both: return "both";
  }
  return "?";
}

QuadDiagonals projected_quad_diagonals(const Point3& p0, const Point3& p1, const Point3& p2,
                                       const Point3& p3, int axis) {
  DFN_PRECONDITION(axis >= 0 && axis <= 2, "a coordinate axis");
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  auto orient = [&](const Point3& a, const Point3& b, const Point3& c) {
    return orient2d(a[u], a[v], b[u], b[v], c[u], c[v]);
  };
  const Sign s012 = orient(p0, p1, p2), s023 = orient(p0, p2, p3);
  const Sign s123 = orient(p1, p2, p3), s130 = orient(p1, p3, p0);
  const bool first = s012 != Sign::Zero && s012 == s023;
  const bool second = s123 != Sign::Zero && s123 == s130;
  return first && second ? QuadDiagonals::Both
         : first         ? QuadDiagonals::First
         : second        ? QuadDiagonals::Second
                         : QuadDiagonals::None;
}

}  // namespace dfn::kernel
