#include "dfnkit/mesh/polygon_area_in_mesh.h"

#include <algorithm>
#include <cmath>

#include "dfnkit/kernel/orient.h"
#include "dfnkit/kernel/polygon_area.h"

namespace dfn {

using kernel::Point3;
using kernel::Side;

namespace {

constexpr double kHuge = 1e300;

std::array<double, 6> empty_box() { return {kHuge, kHuge, kHuge, -kHuge, -kHuge, -kHuge}; }
void grow(std::array<double, 6>& b, const Point3& p) {
  for (int k = 0; k < 3; ++k) b[k] = std::min(b[k], p[k]), b[k + 3] = std::max(b[k + 3], p[k]);
}
bool overlap(const std::array<double, 6>& a, const std::array<double, 6>& b) {
  for (int k = 0; k < 3; ++k)
    if (a[k + 3] < b[k] || b[k + 3] < a[k]) return false;
  return true;
}

}  // namespace

DomainIndex::DomainIndex(const Mesh& mesh) : mesh_(mesh), domain_(empty_box()) {
  for (std::size_t c = 0; c < mesh.cell_count(); ++c) {
    if (cell_dimension(mesh.cell_types[c]) != 3) continue;
    Box b = empty_box();
    const std::int64_t* n = mesh.cell(c);
    for (int k = 0; k < mesh.cell_size(c); ++k) grow(b, mesh.nodes[std::size_t(n[k])]);
    cells_.push_back(c);
    boxes_.push_back(b);
    for (int k = 0; k < 3; ++k) domain_[k] = std::min(domain_[k], b[k]), domain_[k + 3] = std::max(domain_[k + 3], b[k + 3]);
  }
  if (cells_.empty()) return;
  // About one cell per grid box: a box side h with (extent / h) boxes per axis.
  std::array<double, 3> ext{};
  double volume = 1;
  int flat = 0;
  for (int k = 0; k < 3; ++k) {
    ext[k] = domain_[k + 3] - domain_[k];
    if (ext[k] > 0) volume *= ext[k];
    else ++flat;
  }
  const double h = flat == 3 ? 1 : std::pow(volume / double(cells_.size()), 1.0 / (3 - flat));
  std::size_t total = 1;
  for (int k = 0; k < 3; ++k) {
    n_[k] = ext[k] > 0 ? int(std::clamp(std::ceil(ext[k] / h), 1.0, 1024.0)) : 1;
    step_[k] = ext[k] > 0 ? ext[k] / n_[k] : 1;
    total *= std::size_t(n_[k]);
  }
  // Two passes over the cells' grid ranges: counts, then entries (CSR).
  offsets_.assign(total + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::uint32_t> fill;
    if (pass == 1) {
      for (std::size_t g = 0; g < total; ++g) offsets_[g + 1] += offsets_[g];
      entries_.resize(offsets_[total]);
      fill.assign(offsets_.begin(), offsets_.end() - 1);
    }
    for (std::size_t e = 0; e < cells_.size(); ++e) {
      const auto lo = grid_cell({boxes_[e][0], boxes_[e][1], boxes_[e][2]});
      const auto hi = grid_cell({boxes_[e][3], boxes_[e][4], boxes_[e][5]});
      for (int i = lo[0]; i <= hi[0]; ++i)
        for (int j = lo[1]; j <= hi[1]; ++j)
          for (int k = lo[2]; k <= hi[2]; ++k) {
            const std::size_t g = (std::size_t(i) * std::size_t(n_[1]) + std::size_t(j)) * std::size_t(n_[2]) + std::size_t(k);
            if (pass == 0) ++offsets_[g + 1];
            else entries_[fill[g]++] = std::uint32_t(e);
          }
    }
  }
}

std::array<int, 3> DomainIndex::grid_cell(const Point3& p) const {
  std::array<int, 3> g{};
  for (int k = 0; k < 3; ++k) {
    const double x = std::floor((p[k] - domain_[k]) / step_[k]);
    g[k] = int(std::clamp(x, 0.0, double(n_[k] - 1)));
  }
  return g;
}

template <class Skip>
void DomainIndex::candidates(const Box& box, Skip skip, std::vector<std::uint32_t>& out) const {
  out.clear();
  if (cells_.empty() || !overlap(box, domain_)) return;
  const auto lo = grid_cell({box[0], box[1], box[2]});
  const auto hi = grid_cell({box[3], box[4], box[5]});
  for (int i = lo[0]; i <= hi[0]; ++i)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int k = lo[2]; k <= hi[2]; ++k) {
        // The grid box, a little larger than its cells' registration (the cull is only a
        // shortcut: it must never leave out a cell the query needs).
        const std::array<int, 3> ijk{i, j, k};
        Point3 glo, ghi;
        double g_lo[3], g_hi[3];
        for (int a = 0; a < 3; ++a) {
          const double margin = 1e-6 * step_[a];
          g_lo[a] = domain_[a] + ijk[a] * step_[a] - margin;
          g_hi[a] = domain_[a] + (ijk[a] + 1) * step_[a] + margin;
        }
        glo = {g_lo[0], g_lo[1], g_lo[2]};
        ghi = {g_hi[0], g_hi[1], g_hi[2]};
        if (skip(glo, ghi)) continue;
        const std::size_t g = (std::size_t(i) * std::size_t(n_[1]) + std::size_t(j)) * std::size_t(n_[2]) + std::size_t(k);
        for (std::uint32_t x = offsets_[g]; x < offsets_[g + 1]; ++x)
          if (overlap(boxes_[entries_[x]], box)) out.push_back(entries_[x]);
      }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

DomainArea DomainIndex::polygon_area(const kernel::FracturePolygon& polygon) const {
  DomainArea r;
  Box box = empty_box();
  for (const Point3& p : polygon.corners()) grow(box, p);
  // Lifted corners are off the input ones by at most their plane offset along one axis.
  const double margin = 2 * polygon.max_corner_offset_inexact() + 1e-12 * polygon.diameter_inexact();
  for (int k = 0; k < 3; ++k) box[k] -= margin, box[k + 3] += margin;
  // A grid box wholly on one side of the plane (its corners, exactly) holds no section.
  const auto one_side = [&](const Point3& lo, const Point3& hi) {
    int above = 0, below = 0;
    for (int c = 0; c < 8; ++c) {
      const Point3 p{c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z};
      const Side s = polygon.side(p);
      above += s == Side::Above, below += s == Side::Below;
    }
    return above == 8 || below == 8;
  };
  std::vector<std::uint32_t> near;
  candidates(box, one_side, near);
  for (const std::uint32_t e : near) {
    const std::size_t c = cells_[e];
    const std::int64_t* n = mesh_.cell(c);
    const VolumeTetrahedra& vt = volume_tetrahedra(mesh_.cell_types[c]);
    double cell_area = 0;
    for (int t = 0; t < vt.count; ++t) {
      const auto& q = vt.tets[t];
      const auto P = [&](int k) -> const Point3& { return mesh_.nodes[std::size_t(n[q[k]])]; };
      const kernel::TetrahedronSection s = kernel::polygon_in_tetrahedron(polygon, P(0), P(1), P(2), P(3));
      if (s.kind == kernel::SectionKind::Crossing) r.area_above += s.area, r.area_below += s.area;
      else if (s.kind == kernel::SectionKind::InFace) (s.side == Side::Above ? r.area_above : r.area_below) += s.area;
      cell_area += s.area;
    }
    if (cell_area > 0) {
      ++r.cells;
      for (int a = 0; a < mesh_.cell_size(c); ++a)
        for (int b = a + 1; b < mesh_.cell_size(c); ++b)
          r.largest_cell_diameter = std::max(
              r.largest_cell_diameter, kernel::distance_inexact(mesh_.nodes[std::size_t(n[a])], mesh_.nodes[std::size_t(n[b])]));
    }
  }
  r.area = std::max(r.area_above, r.area_below);
  return r;
}

namespace {

// Length of [a, b] inside the closed tetrahedron t (orientation free): the parameter
// interval kept by each face's half-space. Which end is out is exact; the cuts are rounded.
double segment_in_tetrahedron(const Point3& a, const Point3& b, const std::array<Point3, 4>& t) {
  static constexpr int face[4][4] = {{1, 2, 3, 0}, {0, 3, 2, 1}, {0, 1, 3, 2}, {0, 2, 1, 3}};
  double lo = 0, hi = 1;
  for (const auto& f : face) {
    const Point3 &p = t[f[0]], &q = t[f[1]], &r = t[f[2]];
    const int inside = to_int(kernel::orient3d(p, q, r, t[f[3]]));
    if (inside == 0) return 0;  // a flat tetrahedron
    const int sa = inside * to_int(kernel::orient3d(p, q, r, a)), sb = inside * to_int(kernel::orient3d(p, q, r, b));
    if (sa < 0 && sb < 0) return 0;
    if (sa >= 0 && sb >= 0) continue;
    const Point3 nrm = kernel::cross_inexact(kernel::sub_inexact(q, p), kernel::sub_inexact(r, p));
    const double va = kernel::dot_inexact(nrm, kernel::sub_inexact(a, p)), vb = kernel::dot_inexact(nrm, kernel::sub_inexact(b, p));
    const double cut = std::clamp(va / (va - vb), 0.0, 1.0);
    if (sa < 0) lo = std::max(lo, cut);
    else hi = std::min(hi, cut);
  }
  return hi > lo ? (hi - lo) * kernel::distance_inexact(a, b) : 0;
}

}  // namespace

bool DomainIndex::contains(const Point3& p) const {
  static constexpr int face[4][4] = {{1, 2, 3, 0}, {0, 3, 2, 1}, {0, 1, 3, 2}, {0, 2, 1, 3}};
  Box box = empty_box();
  grow(box, p);
  std::vector<std::uint32_t> near;
  candidates(box, [](const Point3&, const Point3&) { return false; }, near);
  for (const std::uint32_t e : near) {
    const std::size_t c = cells_[e];
    const std::int64_t* n = mesh_.cell(c);
    const VolumeTetrahedra& vt = volume_tetrahedra(mesh_.cell_types[c]);
    for (int t = 0; t < vt.count; ++t) {
      bool in = true;
      for (const auto& f : face) {
        const auto P = [&](int k) -> const Point3& { return mesh_.nodes[std::size_t(n[vt.tets[t][f[k]]])]; };
        const int inside = to_int(kernel::orient3d(P(0), P(1), P(2), P(3)));
        if (inside == 0 || inside * to_int(kernel::orient3d(P(0), P(1), P(2), p)) < 0) {
          in = false;
          break;
        }
      }
      if (in) return true;
    }
  }
  return false;
}

double DomainIndex::segment_length(const Point3& a, const Point3& b) const {
  Box box = empty_box();
  grow(box, a);
  grow(box, b);
  std::vector<std::uint32_t> near;
  candidates(box, [](const Point3&, const Point3&) { return false; }, near);
  double length = 0;
  for (const std::uint32_t e : near) {
    const std::size_t c = cells_[e];
    const std::int64_t* n = mesh_.cell(c);
    const VolumeTetrahedra& vt = volume_tetrahedra(mesh_.cell_types[c]);
    for (int t = 0; t < vt.count; ++t) {
      std::array<Point3, 4> q;
      for (int k = 0; k < 4; ++k) q[k] = mesh_.nodes[std::size_t(n[vt.tets[t][k]])];
      length += segment_in_tetrahedron(a, b, q);
    }
  }
  return length;
}

}  // namespace dfn
