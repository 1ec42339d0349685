#include <sstream>

#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/sign.h"

namespace dfn::kernel {

const char* to_string(Sign s) {
  switch (s) {
    case Sign::Negative: return "negative";
    case Sign::Zero: return "zero";
    case Sign::Positive: return "positive";
  }
  return "?";
}

const char* to_string(Side s) {
  switch (s) {
    case Side::Below: return "below";
    case Side::On: return "on";
    case Side::Above: return "above";
  }
  return "?";
}

const char* to_string(Comparison c) {
  switch (c) {
    case Comparison::Smaller: return "smaller";
    case Comparison::Equal: return "equal";
    case Comparison::Larger: return "larger";
  }
  return "?";
}

const char* to_string(PolygonDefect d) {
  switch (d) {
    case PolygonDefect::TooFewCorners: return "too few corners";
    case PolygonDefect::NonFiniteCorner: return "non-finite corner";
    case PolygonDefect::RepeatedCorner: return "repeated corner";
    case PolygonDefect::CollinearCorners: return "collinear corners";
    case PolygonDefect::Degenerate: return "degenerate polygon";
    case PolygonDefect::NotPlanar: return "not planar";
    case PolygonDefect::NotConvex: return "not convex";
  }
  return "?";
}

namespace detail {
void fail_check(const char* kind, const char* expr, const char* file, int line, const char* msg) {
  std::ostringstream s;
  s << "dfnkit internal " << kind << " failed: " << expr << " (" << msg << ") at " << file << ':'
    << line;
  throw AssertionError(s.str());
}
}  // namespace detail

}  // namespace dfn::kernel
