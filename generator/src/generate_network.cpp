// The stochastic network generator (generate_network.h).
#include "dfnkit/generator/generate_network.h"

#include <algorithm>
#include <limits>
#include <cmath>
#include <memory>
#include <numbers>

#include "box_grid.h"
#include "dfnkit/generator/distributions.h"
#include "dfnkit/generator/random.h"
#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/error.h"

namespace dfn::generator {

using kernel::FracturePolygon;
using kernel::Point3;

std::int64_t FamilyReport::rejected_total() const {
  std::int64_t n = 0;
  for (std::int64_t r : rejected) n += r;
  return n;
}

std::vector<Point3> fracture_corners(const ShapeSpec& shape, double r, const Point3& pole, double beta,
                                     const Point3& centre) {
  Point3 first, second;
  plane_axes(pole, first, second);
  const double b = beta * std::numbers::pi / 180.0, cb = std::cos(b), sb = std::sin(b);
  const Point3 u{cb * first.x + sb * second.x, cb * first.y + sb * second.y, cb * first.z + sb * second.z};
  const Point3 v{cb * second.x - sb * first.x, cb * second.y - sb * first.y, cb * second.z - sb * first.z};
  const double ry = shape.aspect_ratio * r;
  std::vector<std::array<double, 2>> local;
  if (shape.kind == ShapeKind::Rectangle) {
    local = {{r, ry}, {-r, ry}, {-r, -ry}, {r, -ry}};
  } else {
    local.reserve(std::size_t(shape.vertices));
    for (int k = 0; k < shape.vertices; ++k) {
      const double t = 2 * std::numbers::pi * k / shape.vertices;
      local.push_back({r * std::cos(t), ry * std::sin(t)});
    }
  }
  std::vector<Point3> corners;
  corners.reserve(local.size());
  for (const auto& [x, y] : local)
    corners.push_back({centre.x + x * u.x + y * v.x, centre.y + x * u.y + y * v.y, centre.z + x * u.z + y * v.z});
  return corners;
}

namespace {

double polygon_area(const std::vector<Point3>& c) {
  Point3 sum{0, 0, 0};
  for (std::size_t k = 1; k + 1 < c.size(); ++k) {
    const Point3 t = kernel::cross_inexact(kernel::sub_inexact(c[k], c[0]), kernel::sub_inexact(c[k + 1], c[0]));
    sum = {sum.x + t.x, sum.y + t.y, sum.z + t.z};
  }
  return 0.5 * kernel::norm_inexact(sum);
}

double volume(const Box& b) { return (b.max.x - b.min.x) * (b.max.y - b.min.y) * (b.max.z - b.min.z); }

Box grown_bounds(const std::vector<Point3>& c, double h) {
  Box b{c[0], c[0]};
  for (const Point3& p : c) {
    b.min = {std::min(b.min.x, p.x), std::min(b.min.y, p.y), std::min(b.min.z, p.z)};
    b.max = {std::max(b.max.x, p.x), std::max(b.max.y, p.y), std::max(b.max.z, p.z)};
  }
  b.min = {b.min.x - h, b.min.y - h, b.min.z - h};
  b.max = {b.max.x + h, b.max.y + h, b.max.z + h};
  return b;
}

// A typical half extent of a family's fractures, for the grid's cell size.
double typical_radius(const FamilySpec& f) {
  const double scale = std::max(1.0, f.shape.aspect_ratio);
  return scale * size_quantile(f.size, 0.5);
}

Box grid_extent(const GeneratorParameters& p) {
  Box e = p.domain;
  for (const FamilySpec& f : p.families) {
    if (!f.domain) continue;
    e.min = {std::min(e.min.x, f.domain->min.x), std::min(e.min.y, f.domain->min.y), std::min(e.min.z, f.domain->min.z)};
    e.max = {std::max(e.max.x, f.domain->max.x), std::max(e.max.y, f.domain->max.y), std::max(e.max.z, f.domain->max.z)};
  }
  return e;
}

// The network being built: accepted polygons, their grown boxes and the grid over them.
struct Network {
  GeneratedNetwork out;
  std::vector<Box> boxes;
  detail::BoxGrid grid;
  double h;
};

// The first reason the candidate cannot join the network (None: it can).
RejectionReason judge_candidate(Network& net, const FracturePolygon& candidate, const Box& box) {
  RejectionReason reason = RejectionReason::None;
  net.grid.query(box, [&](std::uint32_t id) {
    if (!detail::boxes_meet(box, net.boxes[id])) return true;
    ++net.out.report.pair_tests;
    reason = judge_pair(candidate, *net.out.fractures.fractures[id].polygon, net.h);
    return reason == RejectionReason::None;
  });
  return reason;
}

// The cheap pass before the candidate's polygon is built: a neighbour on the other side of a
// plane and closer than h rejects it (most rejections, when h is large).
bool too_close_cheaply(Network& net, const std::vector<Point3>& corners, const Box& box) {
  bool close = false;
  net.grid.query(box, [&](std::uint32_t id) {
    if (!detail::boxes_meet(box, net.boxes[id])) return true;
    close = too_close_across_a_plane(corners, *net.out.fractures.fractures[id].polygon, net.h);
    return !close;
  });
  return close;
}

void accept(Network& net, const GeneratorParameters& p, int family, std::shared_ptr<const FracturePolygon> polygon,
            const Box& box) {
  FractureSpec f;
  f.index = int(net.out.fractures.fractures.size());
  f.limit = p.limit;
  f.material_id = default_material_id(f.index);
  f.corners = polygon->corners();
  const FamilySpec& spec = p.families[std::size_t(family)];
  f.file = "generated:" + (spec.name.empty() ? "family " + std::to_string(family) : spec.name);
  f.line = family + 1;
  f.polygon = std::move(polygon);
  net.out.fractures.fractures.push_back(std::move(f));
  net.out.family.push_back(family);
  net.boxes.push_back(box);
  net.grid.insert(box);
}

// One family: candidates until its intensity is reached, max_attempts_per_fracture
// consecutive rejections, or max_fractures in the network. The loop runs at most
// (max_fractures + 1) x max_attempts_per_fracture times.
FamilyReport generate_family(Network& net, const GeneratorParameters& p, int family) {
  const FamilySpec& spec = p.families[std::size_t(family)];
  const Box domain = spec.domain.value_or(p.domain);
  const double target_area = spec.p32 ? *spec.p32 * volume(domain) : 0.0;
  RandomStream random(p.seed, std::uint64_t(family));
  FamilyReport report;
  report.name = spec.name.empty() ? "family " + std::to_string(family) : spec.name;
  auto reached = [&] { return spec.count ? report.accepted >= *spec.count : report.area >= target_area; };
  int consecutive = 0;
  while (!(report.reached = reached())) {
    if (int(net.out.fractures.fractures.size()) >= p.max_fractures || consecutive >= p.max_attempts_per_fracture) break;
    const Point3 centre{random.uniform(domain.min.x, domain.max.x), random.uniform(domain.min.y, domain.max.y),
                        random.uniform(domain.min.z, domain.max.z)};
    const Point3 pole = sample_pole(spec.orientation, random);
    const double beta = spec.orientation.beta ? *spec.orientation.beta : random.uniform(0, 360);
    const double r = sample_radius(spec.size, random);
    std::vector<Point3> corners = fracture_corners(spec.shape, r, pole, beta, centre);
    ++report.candidates;
    ++consecutive;
    const Box box = grown_bounds(corners, net.h);
    if (net.h > 0 && too_close_cheaply(net, corners, box)) {
      ++report.rejected[std::size_t(RejectionReason::TooClose)];
      continue;
    }
    std::shared_ptr<const FracturePolygon> polygon;
    try {
      polygon = std::make_shared<const FracturePolygon>(corners);
    } catch (const kernel::PolygonError&) {
      ++report.rejected[std::size_t(RejectionReason::InvalidPolygon)];
      continue;
    }
    if (net.h > 0) {
      const RejectionReason reason = judge_candidate(net, *polygon, box);
      if (reason != RejectionReason::None) {
        ++report.rejected[std::size_t(reason)];
        continue;
      }
    }
    report.area += polygon_area(corners);
    ++report.accepted;
    consecutive = 0;
    accept(net, p, family, std::move(polygon), box);
  }
  report.p32 = report.area / volume(domain);
  return report;
}

}  // namespace

GeneratedNetwork generate_network(const GeneratorParameters& p) {
  validate(p);
  double cell = std::numeric_limits<double>::infinity();
  for (const FamilySpec& f : p.families) cell = std::min(cell, 2 * typical_radius(f) + 2 * p.rejection.min_distance);
  Network net{{}, {}, detail::BoxGrid(grid_extent(p), cell), p.rejection.min_distance};
  net.out.fractures.domain = p.domain;
  for (int family = 0; family < int(p.families.size()); ++family) {
    FamilyReport r = generate_family(net, p, family);
    GeneratorReport& total = net.out.report;
    total.candidates += r.candidates;
    total.rejected += r.rejected_total();
    total.complete = total.complete && r.reached;
    total.families.push_back(std::move(r));
  }
  net.out.report.fractures = int(net.out.fractures.fractures.size());
  DFN_ASSERT(net.out.family.size() == net.out.fractures.fractures.size(), "one family per fracture");
  return std::move(net.out);
}

}  // namespace dfn::generator
