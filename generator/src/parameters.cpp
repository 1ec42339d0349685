// Validation of the generator's parameters (parameters.h): every error names the family and
// the field, as a user wrote them.
#include "dfnkit/generator/parameters.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "dfnkit/kernel/error.h"

namespace dfn::generator {

namespace {

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw kernel::InputError(where + ": " + what);
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

void check_box(const Box& box, const std::string& where) {
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(box.min[a]) || !std::isfinite(box.max[a]))
      fail(where, "domain coordinates must be finite");
    if (!(box.min[a] < box.max[a]))
      fail(where, std::string("domain min must be below max on ") + char('x' + a) + " (" + number(box.min[a]) +
                      " >= " + number(box.max[a]) + ")");
  }
}

void check_size(const SizeSpec& s, const std::string& where) {
  switch (s.law) {
    case SizeLaw::Constant:
      if (!(s.r_min > 0 && std::isfinite(s.r_min))) fail(where, "radius must be > 0 (got " + number(s.r_min) + ")");
      return;
    case SizeLaw::PowerLaw:
      if (!(s.alpha > 0 && std::isfinite(s.alpha))) fail(where, "alpha must be > 0 (got " + number(s.alpha) + ")");
      if (!(s.r_min > 0 && std::isfinite(s.r_max) && s.r_max >= s.r_min))
        fail(where, "power law needs 0 < min_radius <= max_radius < infinity (got " + number(s.r_min) + ", " +
                        number(s.r_max) + ")");
      return;
    case SizeLaw::LogNormal:
      if (!(s.log_sd > 0 && std::isfinite(s.log_sd))) fail(where, "log_std must be > 0 (got " + number(s.log_sd) + ")");
      if (!std::isfinite(s.log_mean)) fail(where, "log_mean must be finite");
      if (!(s.r_min >= 0 && s.r_max > s.r_min))
        fail(where, "log-normal truncation needs 0 <= min_radius < max_radius (got " + number(s.r_min) + ", " +
                        number(s.r_max) + ")");
      return;
  }
}

void check_family(const FamilySpec& f, const std::string& where) {
  if (f.orientation.law == OrientationLaw::Fisher) {
    if (!(f.orientation.kappa > 0 && std::isfinite(f.orientation.kappa)))
      fail(where, "kappa must be > 0 (got " + number(f.orientation.kappa) + ")");
    if (!std::isfinite(f.orientation.trend) || !std::isfinite(f.orientation.plunge))
      fail(where, "trend and plunge must be finite");
  }
  if (f.orientation.beta && !std::isfinite(*f.orientation.beta)) fail(where, "beta must be finite");
  check_size(f.size, where);
  if (f.shape.kind == ShapeKind::Ellipse && (f.shape.vertices < 3 || f.shape.vertices > 64))
    fail(where, "number_of_points must be 3 to 64 (got " + std::to_string(f.shape.vertices) + ")");
  if (!(f.shape.aspect_ratio > 0 && std::isfinite(f.shape.aspect_ratio)))
    fail(where, "aspect_ratio must be > 0 (got " + number(f.shape.aspect_ratio) + ")");
  if (f.count.has_value() == f.p32.has_value()) fail(where, "give exactly one intensity: a count or p32");
  if (f.count && *f.count < 0) fail(where, "count must be >= 0 (got " + std::to_string(*f.count) + ")");
  if (f.p32 && !(*f.p32 > 0 && std::isfinite(*f.p32))) fail(where, "p32 must be > 0 (got " + number(*f.p32) + ")");
  if (f.domain) check_box(*f.domain, where);
}

}  // namespace

void validate(const GeneratorParameters& p) {
  check_box(p.domain, "generator");
  if (p.families.empty()) fail("generator", "no fracture family");
  for (std::size_t k = 0; k < p.families.size(); ++k) {
    const FamilySpec& f = p.families[k];
    check_family(f, "family " + std::to_string(k) + (f.name.empty() ? "" : " (" + f.name + ")"));
  }
  if (!(p.rejection.min_distance >= 0 && std::isfinite(p.rejection.min_distance)))
    fail("generator", "min distance h must be >= 0 (got " + number(p.rejection.min_distance) + ")");
  if (p.max_attempts_per_fracture < 1) fail("generator", "max attempts per fracture must be >= 1");
  if (p.max_fractures < 0 || p.max_fractures > kMaxFractureIndex) fail("generator", "max fractures out of range");
}

}  // namespace dfn::generator
