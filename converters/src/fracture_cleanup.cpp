// Nearly planar polygons moved onto their plane (when asked), and warnings for them and for
// duplicate fractures.

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "dfnkit/kernel/point.h"
#include "fracture_common.h"

namespace dfn::io::detail {

namespace {

std::string where(const FractureSpec& f) {
  return "fracture " + std::to_string(f.index) + " (" + f.file + ":" + std::to_string(f.line) + ")";
}

using CornerKey = std::vector<std::tuple<double, double, double>>;

// The corners as a set: the same for any starting corner and either orientation.
CornerKey corner_set(const FractureSpec& f) {
  CornerKey key;
  key.reserve(f.corners.size());
  for (const Point3& p : f.corners) key.emplace_back(p.x, p.y, p.z);
  std::sort(key.begin(), key.end());
  return key;
}

}  // namespace

std::optional<std::vector<Point3>> project_onto_best_fit_plane(const std::vector<Point3>& corners, double tolerance,
                                                              double& moved) {
  using namespace dfn::kernel;
  const std::size_t n = corners.size();
  if (n < 3) return std::nullopt;
  Point3 c{0, 0, 0};
  for (const Point3& p : corners) c = {c.x + p.x / double(n), c.y + p.y / double(n), c.z + p.z / double(n)};
  // Newell's normal: the polygon's vector area, exact for a planar polygon, the least-squares
  // sense for a nearly planar one; relative to the centroid to keep cancellation small.
  Point3 normal{0, 0, 0};
  double diameter = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Point3 a = sub_inexact(corners[i], c), b = sub_inexact(corners[(i + 1) % n], c);
    normal = {normal.x + (a.y - b.y) * (a.z + b.z), normal.y + (a.z - b.z) * (a.x + b.x),
              normal.z + (a.x - b.x) * (a.y + b.y)};
    for (std::size_t j = i + 1; j < n; ++j) diameter = std::max(diameter, distance_inexact(corners[i], corners[j]));
  }
  const double len = norm_inexact(normal);
  if (!(len > 0) || !std::isfinite(len) || !(diameter > 0)) return std::nullopt;
  normal = {normal.x / len, normal.y / len, normal.z / len};
  std::vector<Point3> out;
  out.reserve(n);
  moved = 0;
  for (const Point3& p : corners) {
    const double off = dot_inexact(sub_inexact(p, c), normal);
    moved = std::max(moved, std::fabs(off));
    out.push_back({p.x - off * normal.x, p.y - off * normal.y, p.z - off * normal.z});
  }
  if (!(moved <= tolerance * diameter)) return std::nullopt;
  return out;
}

std::string projected_warning(const FractureSpec& f, double moved) {
  return where(f) + " is not planar: projected onto its best-fit plane, corners moved by at most " + fmt(moved);
}

void warn_about_fractures(FractureList& list) {
  std::map<CornerKey, std::size_t> first;
  for (std::size_t k = 0; k < list.fractures.size(); ++k) {  // bounded: the fractures
    const FractureSpec& f = list.fractures[k];
    const auto [it, inserted] = first.emplace(corner_set(f), k);
    if (!inserted)
      list.warnings.push_back(where(f) + " has the same corners as " + where(list.fractures[it->second]) +
                              ": it meshes as a second group on the same surface");
  }
}

}  // namespace dfn::io::detail
