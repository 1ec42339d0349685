// The report's view of the fracture surfaces (report_svg.h): an orthographic projection of
// the fracture triangles along a direction given by azimuth and elevation, shaded by the
// angle of each to the light, drawn far to near (painter's order) inside the outline of the
// mesh's bounding box. Small surfaces are drawn triangle by triangle; large ones as patches
// (the triangles of one fracture in one cell of a grid), each the outline of its triangles.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <unordered_map>
#include <vector>

#include "report_svg.h"

namespace dfn::io::report {

namespace {

using dfn::kernel::Point3;
using dfn::kernel::cross_inexact;
using dfn::kernel::dot_inexact;
using dfn::kernel::norm_inexact;
using dfn::kernel::sub_inexact;

constexpr double kWidth = 640, kHeight = 500, kMargin = 24;

Point3 scaled(const Point3& p, double s) { return {p.x * s, p.y * s, p.z * s}; }
Point3 unit(const Point3& p) {
  const double n = norm_inexact(p);
  return n > 0 ? scaled(p, 1 / n) : Point3{0, 0, 0};
}

// The view: screen axes, the direction towards the viewer, and the map to SVG pixels.
struct Camera {
  Point3 right, up, toward, light;
  double scale = 1, ox = 0, oy = 0;
  std::array<double, 2> screen(const Point3& p) const {
    return {ox + scale * dot_inexact(p, right), oy - scale * dot_inexact(p, up)};
  }
  double depth(const Point3& p) const { return dot_inexact(p, toward); }  // larger: nearer
};

Camera make_camera(double azimuth, double elevation, const Point3& lo, const Point3& hi) {
  Camera c;
  const double ca = std::cos(azimuth), sa = std::sin(azimuth), ce = std::cos(elevation), se = std::sin(elevation);
  c.toward = {ce * ca, ce * sa, se};
  c.right = {-sa, ca, 0};
  c.up = {-se * ca, -se * sa, ce};
  c.light = unit({c.toward.x + 0.4 * c.up.x + 0.3 * c.right.x, c.toward.y + 0.4 * c.up.y + 0.3 * c.right.y,
                  c.toward.z + 0.4 * c.up.z + 0.3 * c.right.z});
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (int k = 0; k < 8; ++k) {  // the box's corners bound the picture
    const Point3 q{k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z};
    const double x = dot_inexact(q, c.right), y = dot_inexact(q, c.up);
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  const double w = std::max(x1 - x0, 1e-300), h = std::max(y1 - y0, 1e-300);
  c.scale = std::min((kWidth - 2 * kMargin) / w, (kHeight - 2 * kMargin) / h);
  c.ox = kWidth / 2 - c.scale * (x0 + x1) / 2;
  c.oy = kHeight / 2 + c.scale * (y0 + y1) / 2;
  return c;
}

// One thing to draw: its depth for the painter's order, its fracture row and shade, and
// where its outline is (a triangle's three nodes, or a patch's range of `loops`).
struct Piece {
  double depth;
  std::uint32_t row;
  float shade;
  std::uint32_t first, last;  // triangles: indices into Triangles::nodes; patches: into Patches::outline
};

struct Triangles {
  std::vector<std::int64_t> nodes;  // 3 per triangle
  std::vector<std::uint32_t> row;   // fracture row per triangle
};

Triangles fracture_triangles(const Mesh& mesh, const TwoScaleCheckReport& check) {
  std::unordered_map<int, std::uint32_t> row_of_tag;
  for (std::size_t k = 0; k < check.fractures.size(); ++k) row_of_tag.emplace(check.fractures[k].tag, std::uint32_t(k));
  Triangles t;
  for (std::size_t c = 0; c < mesh.cell_count(); ++c) {  // bounded: the cells
    if (mesh.cell_types[c] != CellType::Triangle || mesh.cell_physical[c] == 0) continue;
    const auto it = row_of_tag.find(mesh.cell_physical[c]);
    if (it == row_of_tag.end()) continue;
    const std::int64_t* n = mesh.cell(c);
    t.nodes.insert(t.nodes.end(), n, n + 3);
    t.row.push_back(it->second);
  }
  return t;
}

// Unit normal (0 when degenerate) and centroid of triangle k.
std::pair<Point3, Point3> normal_centroid(const Mesh& mesh, const Triangles& t, std::size_t k) {
  const Point3& a = mesh.nodes[std::size_t(t.nodes[3 * k])];
  const Point3& b = mesh.nodes[std::size_t(t.nodes[3 * k + 1])];
  const Point3& c = mesh.nodes[std::size_t(t.nodes[3 * k + 2])];
  return {cross_inexact(sub_inexact(b, a), sub_inexact(c, a)),
          {(a.x + b.x + c.x) / 3, (a.y + b.y + c.y) / 3, (a.z + b.z + c.z) / 3}};
}

float shade_of(const Camera& cam, const Point3& normal) {
  return float(0.2 + 0.6 * std::abs(dot_inexact(unit(normal), cam.light)));
}

std::string xy(const std::array<double, 2>& p) { return fmt(p[0], 5) + "," + fmt(p[1], 5); }

// Patches: the triangles of one fracture in one cell of a g x g x g grid over the box.
struct Patches {
  std::vector<Piece> pieces;
  std::vector<std::int64_t> outline;  // per patch: closed loops, each node run ending in -1
};

std::vector<std::uint64_t> patch_keys(const Mesh& mesh, const Triangles& t, const Point3& lo, const Point3& hi, int g) {
  std::vector<std::uint64_t> key(t.row.size());
  const auto cell = [&](double v, double a, double b) {
    return std::uint64_t(std::clamp(int(std::floor((v - a) / std::max(b - a, 1e-300) * g)), 0, g - 1));
  };
  for (std::size_t k = 0; k < t.row.size(); ++k) {  // bounded: the triangles
    const Point3 m = normal_centroid(mesh, t, k).second;
    key[k] = (std::uint64_t(t.row[k]) << 24) | (cell(m.x, lo.x, hi.x) << 16) | (cell(m.y, lo.y, hi.y) << 8) |
             cell(m.z, lo.z, hi.z);
  }
  return key;
}

// Appends the outline of the triangles order[first, last) (the edges of an odd number of
// them, chained into closed loops: the mod-2 boundary of a set of triangles is a union of
// cycles) to `outline`. Buffers are reused from patch to patch.
void append_outline(const Triangles& t, const std::vector<std::uint32_t>& order, std::size_t first, std::size_t last,
                    std::vector<std::pair<std::int64_t, std::int64_t>>& edges,
                    std::vector<std::pair<std::int64_t, std::uint32_t>>& at, std::vector<char>& used,
                    std::vector<std::int64_t>& outline) {
  edges.clear();
  for (std::size_t i = first; i < last; ++i)
    for (int e = 0; e < 3; ++e) {
      const std::int64_t a = t.nodes[3 * order[i] + std::size_t(e)], b = t.nodes[3 * order[i] + std::size_t((e + 1) % 3)];
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  std::size_t kept = 0;
  for (std::size_t i = 0; i < edges.size();) {  // keep edges of odd multiplicity
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if ((j - i) % 2) edges[kept++] = edges[i];
    i = j;
  }
  edges.resize(kept);
  at.clear();
  for (std::uint32_t e = 0; e < kept; ++e) at.emplace_back(edges[e].first, e), at.emplace_back(edges[e].second, e);
  std::sort(at.begin(), at.end());
  used.assign(kept, 0);
  const auto unused_at = [&](std::int64_t v) -> std::int64_t {
    for (auto it = std::lower_bound(at.begin(), at.end(), std::pair{v, std::uint32_t(0)}); it != at.end() && it->first == v; ++it)
      if (!used[it->second]) return it->second;
    return -1;
  };
  for (std::uint32_t e0 = 0; e0 < kept; ++e0) {
    if (used[e0]) continue;
    used[e0] = 1;
    const std::int64_t start = edges[e0].first;
    std::int64_t cur = edges[e0].second;
    outline.push_back(start);
    for (std::size_t step = 0; step < kept && cur != start; ++step) {  // bounded: each edge once
      outline.push_back(cur);
      const std::int64_t e = unused_at(cur);
      if (e < 0) break;  // an open chain (cannot happen for a mod-2 boundary): drawn as it is
      used[std::size_t(e)] = 1;
      cur = edges[std::size_t(e)].first == cur ? edges[std::size_t(e)].second : edges[std::size_t(e)].first;
    }
    outline.push_back(-1);
  }
}

Patches make_patches(const Mesh& mesh, const Triangles& t, const Camera& cam, const Point3& lo, const Point3& hi,
                     std::size_t budget) {
  int g = 64;
  std::vector<std::uint64_t> key;
  std::vector<std::uint32_t> order(t.row.size());
  for (int round = 0; round < 7; ++round, g /= 2) {  // bounded: g from 64 down to 1
    key = patch_keys(mesh, t, lo, hi, g);
    std::vector<std::uint64_t> distinct = key;
    std::sort(distinct.begin(), distinct.end());
    if (std::size_t(std::unique(distinct.begin(), distinct.end()) - distinct.begin()) <= budget || g == 1) break;
  }
  for (std::uint32_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
  Patches p;
  std::vector<std::pair<std::int64_t, std::int64_t>> edges;
  std::vector<std::pair<std::int64_t, std::uint32_t>> at;
  std::vector<char> used;
  for (std::size_t i = 0; i < order.size();) {  // bounded: the triangles, once each
    std::size_t j = i;
    Point3 normal{0, 0, 0};
    double depth = 0, area = 0;
    for (; j < order.size() && key[order[j]] == key[order[i]]; ++j) {
      auto [n, m] = normal_centroid(mesh, t, order[j]);
      if (dot_inexact(n, normal) < 0) n = scaled(n, -1);  // a group's triangles need not agree in orientation
      normal = {normal.x + n.x, normal.y + n.y, normal.z + n.z};
      const double w = norm_inexact(n);
      depth += w * cam.depth(m), area += w;
    }
    const std::uint32_t first = std::uint32_t(p.outline.size());
    append_outline(t, order, i, j, edges, at, used, p.outline);
    if (p.outline.size() == first) {  // no outline: triangles that cancel in pairs draw nothing
      i = j;
      continue;
    }
    p.pieces.push_back({area > 0 ? depth / area : cam.depth(normal_centroid(mesh, t, order[i]).second), t.row[order[i]],
                        shade_of(cam, normal), first, std::uint32_t(p.outline.size())});
    i = j;
  }
  return p;
}

void box_outline(std::ostringstream& s, const Camera& cam, const Point3& lo, const Point3& hi, bool hidden) {
  const auto corner = [&](int k) { return Point3{k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z}; };
  int far = 0;
  for (int k = 1; k < 8; ++k)
    if (cam.depth(corner(k)) < cam.depth(corner(far))) far = k;
  for (int k = 0; k < 8; ++k)
    for (const int bit : {1, 2, 4}) {
      if (k & bit) continue;
      const bool back = k == far || (k | bit) == far;
      if (back != hidden) continue;
      s << "<line x1=\"" << fmt(cam.screen(corner(k))[0], 5) << "\" y1=\"" << fmt(cam.screen(corner(k))[1], 5) << "\" x2=\""
        << fmt(cam.screen(corner(k | bit))[0], 5) << "\" y2=\"" << fmt(cam.screen(corner(k | bit))[1], 5) << "\" stroke=\"#444\""
        << (hidden ? " stroke-dasharray=\"4 3\" stroke-opacity=\"0.6\"" : "") << "/>\n";
    }
  if (hidden) return;
  // Each axis is named beside the visible edge along it that is lowest on the page (for z:
  // leftmost), pushed away from the picture's centre.
  const auto mid = [&](int k, int bit) {
    const auto a = cam.screen(corner(k)), b = cam.screen(corner(k | bit));
    return std::array<double, 2>{(a[0] + b[0]) / 2, (a[1] + b[1]) / 2};
  };
  const char* names[] = {"x", "y", "z"};
  for (int axis = 0; axis < 3; ++axis) {
    const int bit = 1 << axis;
    std::array<double, 2> best{0, 0};
    bool found = false;
    for (int k = 0; k < 8; ++k) {
      if (k & bit || k == far || (k | bit) == far) continue;
      const auto m = mid(k, bit);
      if (!found || (axis == 2 ? m[0] < best[0] : m[1] > best[1])) best = m, found = true;
    }
    const double dx = best[0] - kWidth / 2, dy = best[1] - kHeight / 2, d = std::max(std::hypot(dx, dy), 1.0);
    s << "<text x=\"" << fmt(best[0] + 14 * dx / d, 5) << "\" y=\"" << fmt(best[1] + 14 * dy / d + 4, 5)
      << "\" class=\"legend\" text-anchor=\"middle\">" << names[axis] << "</text>\n";
  }
}

}  // namespace

std::string view_svg(const Mesh& mesh, const TwoScaleCheckReport& check, const HtmlReportOptions& options) {
  Point3 lo{0, 0, 0}, hi{1, 1, 1};
  if (!mesh.nodes.empty()) {
    lo = hi = mesh.nodes[0];
    for (const Point3& p : mesh.nodes)  // bounded: the nodes
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)},
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  const Camera cam = make_camera(options.azimuth, options.elevation, lo, hi);
  const Triangles t = fracture_triangles(mesh, check);
  const bool patches = t.row.size() > std::max<std::size_t>(options.max_view_triangles, 1);
  Patches p;
  if (patches) {
    p = make_patches(mesh, t, cam, lo, hi, options.max_view_triangles);
  } else {
    for (std::uint32_t k = 0; k < t.row.size(); ++k) {
      const auto [n, m] = normal_centroid(mesh, t, k);
      p.pieces.push_back({cam.depth(m), t.row[k], shade_of(cam, n), 3 * k, 3 * k + 3});
    }
  }
  // Far to near; ties by the order made above, so the file is the same on every run.
  std::stable_sort(p.pieces.begin(), p.pieces.end(), [](const Piece& a, const Piece& b) { return a.depth < b.depth; });

  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"view\" width=\"" << kWidth << "\" height=\"" << kHeight
    << "\" viewBox=\"0 0 " << kWidth << ' ' << kHeight << "\" data-triangles=\"" << t.row.size() << "\" data-patches=\""
    << (patches ? p.pieces.size() : 0) << "\" role=\"img\">\n<title>fracture surfaces</title>\n"
    << "<rect x=\"0\" y=\"0\" width=\"" << kWidth << "\" height=\"" << kHeight << "\" fill=\"#ffffff\"/>\n";
  box_outline(s, cam, lo, hi, true);
  const double edge_opacity = t.row.size() <= 3000 ? 0.35 : 0.12;
  if (patches) s << "<g stroke-width=\"0.6\" stroke-linejoin=\"round\" fill-rule=\"evenodd\">\n";
  else s << "<g stroke=\"#000000\" stroke-opacity=\"" << edge_opacity << "\" stroke-width=\"0.4\" stroke-linejoin=\"round\">\n";
  for (const Piece& q : p.pieces) {  // bounded: the pieces
    const std::string colour = fracture_colour(q.row, q.shade);
    if (!patches) {
      s << "<polygon points=\"";
      for (std::uint32_t i = q.first; i < q.last; ++i)
        s << (i == q.first ? "" : " ") << xy(cam.screen(mesh.nodes[std::size_t(t.nodes[i])]));
      s << "\" fill=\"" << colour << "\"/>\n";
      continue;
    }
    s << "<path d=\"";
    bool start = true;
    for (std::uint32_t i = q.first; i < q.last; ++i) {
      if (p.outline[i] < 0) {
        s << "Z";
        start = true;
        continue;
      }
      s << (start ? "M" : "L") << xy(cam.screen(mesh.nodes[std::size_t(p.outline[i])]));
      start = false;
    }
    s << "\" fill=\"" << colour << "\" stroke=\"" << colour << "\"/>\n";
  }
  s << "</g>\n";
  box_outline(s, cam, lo, hi, false);
  s << "</svg>\n<p class=\"caption\">" << t.row.size() << " fracture triangles";
  if (patches) s << " drawn as " << p.pieces.size() << " patches (their outlines; more than " << options.max_view_triangles << " triangles)";
  s << ", coloured by fracture as in the table below, in the bounding box of the mesh; orthographic view from azimuth "
    << fmt(options.azimuth * 180 / 3.141592653589793, 3) << "&#176;, elevation " << fmt(options.elevation * 180 / 3.141592653589793, 3)
    << "&#176;.</p>\n";
  return s.str();
}

}  // namespace dfn::io::report
