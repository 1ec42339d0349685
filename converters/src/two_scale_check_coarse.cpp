// The clauses of check_two_scale_mesh against the coarse mesh (two_scale_check_detail.h).

#include <algorithm>
#include <cmath>
#include <limits>

#include "dfnkit/kernel/orient.h"
#include "dfnkit/kernel/point_in_triangle.h"
#include "dfnkit/kernel/quality.h"
#include "two_scale_check_detail.h"

namespace dfn::io::detail {

using dfn::kernel::CellFacet;
using dfn::kernel::CellLocation;
using dfn::kernel::Sign;
using dfn::kernel::orient3d;

namespace {

// Face f of coarse cell n (outward), with its bounding planes, and the triangles of its cone
// from corner 0 that add up the cell's volume.
struct FaceWithCone {
  CoarseFace face;
  std::array<std::array<i64, 3>, 2> cone{};
  int cone_count = 1;
};
FaceWithCone coarse_face(const std::vector<Point3>& X, const i64* n, const FaceTable& ft, int f) {
  const auto P = [&](i64 i) -> const Point3& { return X[std::size_t(i)]; };
  FaceWithCone out;
  CoarseFace& face = out.face;
  face.count = ft.size(f);
  for (int j = 0; j < face.count; ++j) face.corners[std::size_t(j)] = n[ft.nodes[f][j]];
  const auto& q = face.corners;
  if (face.count == 3) {
    face.planes[0] = {q[0], q[1], q[2]};
    out.cone[0] = face.planes[0];
    return out;
  }
  out.cone_count = 2;
  const Sign s = orient3d(P(q[0]), P(q[1]), P(q[2]), P(q[3]));
  if (s == Sign::Zero) {
    // Plane through three corners that are not collinear (a degenerate quad is caught later).
    face.planes[0] = {q[0], q[1], q[2]};
    for (std::size_t j = 0; j < 4; ++j)
      if (!dfn::kernel::are_collinear(P(q[j]), P(q[(j + 1) % 4]), P(q[(j + 2) % 4]))) {
        face.planes[0] = {q[j], q[(j + 1) % 4], q[(j + 2) % 4]};
        break;
      }
    out.cone = {{{q[0], q[1], q[2]}, {q[0], q[2], q[3]}}};
    return out;
  }
  // Non-planar: the diagonal whose opposite corners lie inside the other triangle's plane
  // bulges outward; its two triangles bound the convex hull here.
  face.planar = false;
  face.plane_count = 2;
  if (s == Sign::Negative) face.planes = {{{q[0], q[1], q[2]}, {q[0], q[2], q[3]}}};
  else face.planes = {{{q[1], q[2], q[3]}, {q[1], q[3], q[0]}}};
  out.cone = face.planes;
  return out;
}

// Marks the faces listed once (by their sorted corners) as boundary faces.
void mark_boundary_faces(std::vector<CoarseFace>& faces) {
  std::vector<std::pair<std::array<i64, 4>, std::size_t>> keys;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    std::array<i64, 4> key{-1, -1, -1, -1};
    for (int j = 0; j < faces[f].count; ++j) key[std::size_t(j)] = faces[f].corners[std::size_t(j)];
    std::sort(key.begin(), key.end());
    keys.push_back({key, f});
  }
  std::sort(keys.begin(), keys.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i;
    while (j < keys.size() && keys[j].first == keys[i].first) ++j;
    if (j - i == 1) faces[keys[i].second].boundary = true;
    i = j;
  }
}

// How far a node constructed on a coarse rib or face (rounded once) may lie off it: 64 ulps
// of the largest coordinate involved. Only used after an exact test has said "off".
double rounding_allowance(const Point3& q, const Point3& a, const Point3& b, const Point3& c) {
  double m = 0;
  for (const Point3* p : {&q, &a, &b, &c}) m = std::max({m, std::abs(p->x), std::abs(p->y), std::abs(p->z)});
  return 64 * std::numeric_limits<double>::epsilon() * m;
}

// Signed distance of q from the plane (a, b, c), positive on the side its normal points to.
double plane_distance(const Point3& a, const Point3& b, const Point3& c, const Point3& q) {
  using dfn::kernel::cross_inexact;
  using dfn::kernel::dot_inexact;
  using dfn::kernel::norm_inexact;
  using dfn::kernel::sub_inexact;
  const Point3 n = cross_inexact(sub_inexact(b, a), sub_inexact(c, a));
  const double l = norm_inexact(n);
  return l > 0 ? dot_inexact(n, sub_inexact(q, a)) / l : 0;
}

enum class Containment { Inside, WithinRounding, Outside };

// Is q inside or on the (convex) coarse element? Exactly, then within the rounding allowance.
Containment in_coarse_element(const CoarseCells& cm, std::size_t k, const Point3& q) {
  const auto facets = cm.facets_of(k);
  if (dfn::kernel::locate_in_convex_cell(facets, q) != CellLocation::Outside) return Containment::Inside;
  for (const CellFacet& f : facets)
    if (orient3d(f.a, f.b, f.c, q) == Sign::Positive && plane_distance(f.a, f.b, f.c, q) > rounding_allowance(q, f.a, f.b, f.c))
      return Containment::Outside;
  return Containment::WithinRounding;
}

// Exactly: is p in the closed triangle (a, b, c)? False for a flat triangle.
bool in_triangle(const Point3& a, const Point3& b, const Point3& c, const Point3& p) {
  return orient3d(a, b, c, p) == Sign::Zero &&
         dfn::kernel::locate_in_triangle(a, b, c, p).where != dfn::kernel::PolygonLocation::Outside;
}

// Exactly: do the points all lie on the coarse face? A planar face is the union of the
// triangles (0, 1, 2) and (0, 2, 3) of its corners (the first alone for a triangle; either may
// be flat, at a repeated or straight corner); a non-planar quadrilateral is taken as the
// triangles of either diagonal.
bool on_coarse_face(const CoarseFace& f, const std::vector<Point3>& X, const Point3* q, int nq) {
  const auto C = [&](int j) -> const Point3& { return X[std::size_t(f.corners[std::size_t(j)])]; };
  if (f.planar) {
    for (int k = 0; k < nq; ++k)
      if (!in_triangle(C(0), C(1), C(2), q[k]) && !(f.count == 4 && in_triangle(C(0), C(2), C(3), q[k])))
        return false;
    return true;
  }
  static const int tris[4][3] = {{0, 1, 2}, {0, 2, 3}, {1, 2, 3}, {1, 3, 0}};
  for (const auto& t : tris) {
    bool all = true;
    for (int k = 0; k < nq && all; ++k) all = in_triangle(C(t[0]), C(t[1]), C(t[2]), q[k]);
    if (all) return true;
  }
  return false;
}

// Are the points on the planar coarse face up to the rounding allowance (in its plane and
// inside its edges)? For the fallback after the exact test.
bool near_planar_face(const CoarseFace& f, const std::vector<Point3>& X, const Point3* q, int nq) {
  using dfn::kernel::cross_inexact;
  using dfn::kernel::dot_inexact;
  using dfn::kernel::norm_inexact;
  using dfn::kernel::sub_inexact;
  const auto P = [&](i64 i) -> const Point3& { return X[std::size_t(i)]; };
  const auto& t = f.planes[0];
  const Point3 n = cross_inexact(sub_inexact(P(t[1]), P(t[0])), sub_inexact(P(t[2]), P(t[0])));
  for (int i = 0; i < nq; ++i) {
    const double allow = rounding_allowance(q[i], P(t[0]), P(t[1]), P(t[2]));
    if (std::abs(plane_distance(P(t[0]), P(t[1]), P(t[2]), q[i])) > allow) return false;
    for (int k = 0; k < f.count; ++k) {
      const Point3& p0 = P(f.corners[std::size_t(k)]);
      const Point3& p1 = P(f.corners[std::size_t((k + 1) % f.count)]);
      const Point3 outward = cross_inexact(sub_inexact(p1, p0), n);  // in the plane, away from the face
      const double l = norm_inexact(outward);
      if (l > 0 && dot_inexact(outward, sub_inexact(q[i], p0)) / l > allow) return false;
    }
  }
  return true;
}

}  // namespace

void build_coarse_mesh(CheckData& d) {
  const Mesh& coarse = *d.options.coarse;
  const auto& X = coarse.nodes;
  CoarseCells& cm = d.coarse.emplace();
  for (std::size_t c = 0; c < coarse.cell_count(); ++c)
    if (cell_dimension(coarse.cell_types[c]) == 3) cm.cells.push_back(i64(c));
  const std::size_t K = cm.cells.size();
  cm.face_offsets.assign(K + 1, 0);
  cm.facet_offsets.assign(K + 1, 0);
  cm.volume.assign(K, 0);
  cm.nonplanar.assign(K, 0);
  for (std::size_t k = 0; k < K; ++k) {
    const std::size_t c = std::size_t(cm.cells[k]);
    const i64* n = coarse.cell(c);
    const FaceTable& ft = outward_faces(coarse.cell_types[c]);
    for (int f = 0; f < ft.count; ++f) {
      const auto [face, cone, cone_count] = coarse_face(X, n, ft, f);
      for (int t = 0; t < cone_count; ++t) {
        const auto& v = cone[std::size_t(t)];
        cm.volume[k] += dfn::kernel::tetrahedron_volume_inexact(X[std::size_t(n[0])], X[std::size_t(v[0])],
                                                                X[std::size_t(v[1])], X[std::size_t(v[2])]);
      }
      for (int p = 0; p < face.plane_count; ++p) {
        const auto& t = face.planes[std::size_t(p)];
        cm.facets.push_back({X[std::size_t(t[0])], X[std::size_t(t[1])], X[std::size_t(t[2])]});
      }
      if (!face.planar) cm.nonplanar[k] = 1;
      cm.faces.push_back(face);
    }
    cm.face_offsets[k + 1] = cm.faces.size();
    cm.facet_offsets[k + 1] = cm.facets.size();
  }
  mark_boundary_faces(cm.faces);
}

void check_coarse_cells(const CheckData& d, Report& out) {
  const Mesh& coarse = *d.options.coarse;
  const CoarseCells& cm = *d.coarse;
  TwoScaleCheckReport& r = out.r;
  r.coarse_checked = true;
  for (std::size_t k = 0; k < cm.cells.size(); ++k) {
    // Convex: every bounding plane has one, and every corner is inside or on all of them (exact).
    const std::size_t c = std::size_t(cm.cells[k]);
    const auto facets = cm.facets_of(k);
    bool convex = std::none_of(facets.begin(), facets.end(),
                               [](const CellFacet& f) { return dfn::kernel::are_collinear(f.a, f.b, f.c); });
    for (int j = 0; j < coarse.cell_size(c) && convex; ++j)
      convex = dfn::kernel::locate_in_convex_cell(facets, coarse.nodes[std::size_t(coarse.cell(c)[j])]) !=
               CellLocation::Outside;
    if (!convex) {
      ++r.coarse_nonconvex_elements;
      out.problem("coarse_nonconvex", "coarse element " + std::to_string(k) + " (" + to_string(coarse.cell_types[c]) +
                                          " " + std::to_string(coarse.cell_tag(c)) +
                                          ") is not convex, degenerate or inverted: containment cannot be checked");
    }
  }
  r.coarse_elements = cm.cells.size();
  for (double v : cm.volume) r.coarse_volume += v;
  r.coarse_nonplanar_faces = std::size_t(
      std::count_if(cm.faces.begin(), cm.faces.end(), [](const CoarseFace& f) { return !f.planar; }));
  if (r.coarse_nonplanar_faces)
    r.notes.push_back(std::to_string(r.coarse_nonplanar_faces) +
                      " coarse quadrilateral faces are not planar: containment uses the two triangles on "
                      "each one's outward-bulging diagonal (the cell's convex hull there), boundary faces may "
                      "lie on either diagonal's triangles, and volume mismatches there are notes");
}

void check_containment(const CheckData& d, Report& out) {
  const CoarseCells& cm = *d.coarse;
  const std::size_t K = cm.cells.size();
  std::vector<i64> last_checked(d.fine.node_count(), -1);  // skip repeated (node, coarse) pairs
  for (std::size_t t = 0; t < d.tets.size(); ++t) {
    const i64 k = d.coarse_id[t];
    if (k < 0) continue;
    if (std::size_t(k) >= K) {
      ++out.r.coarse_id_out_of_range;
      out.problem("coarse_range", d.cell_name(d.tets[t]) + " has coarse id " + std::to_string(k) +
                                      " but the coarse mesh has " + std::to_string(K) + " elements");
      continue;
    }
    const i64* n = d.tet(t);
    for (int v = 0; v < 4; ++v) {
      if (last_checked[std::size_t(n[v])] == k) continue;
      last_checked[std::size_t(n[v])] = k;
      const Containment where = in_coarse_element(cm, std::size_t(k), d.P(n[v]));
      if (where == Containment::WithinRounding) ++out.r.vertices_within_rounding;
      if (where == Containment::Outside) {
        ++out.r.vertices_outside_coarse;
        out.problem("outside_coarse", d.node_name(n[v]) + " of " + d.cell_name(d.tets[t]) +
                                          " lies outside its coarse element " + std::to_string(k));
      }
    }
  }
}

void check_volumes(const CheckData& d, Report& out) {
  const CoarseCells& cm = *d.coarse;
  TwoScaleCheckReport& r = out.r;
  const std::size_t K = cm.cells.size();
  std::vector<double> fine_volume(K, 0);
  std::vector<std::size_t> fine_count(K, 0);
  for (std::size_t t = 0; t < d.tets.size(); ++t) {
    const i64 k = d.coarse_id[t];
    if (k < 0 || std::size_t(k) >= K) continue;
    const i64* n = d.tet(t);
    ++fine_count[std::size_t(k)];
    fine_volume[std::size_t(k)] += dfn::kernel::tetrahedron_volume_inexact(d.P(n[0]), d.P(n[1]), d.P(n[2]), d.P(n[3]));
  }
  for (std::size_t k = 0; k < K; ++k) {
    if (fine_count[k] == 0) {
      ++r.empty_coarse_elements;
      out.problem("empty_coarse", "coarse element " + std::to_string(k) + " has no fine tetrahedra");
    }
    const double ref = std::abs(cm.volume[k]);
    const double rel = ref > 0 ? std::abs(fine_volume[k] - cm.volume[k]) / ref : (fine_volume[k] != 0 ? 1.0 : 0.0);
    if (rel > r.worst_volume_relative_difference || r.worst_volume_element < 0) {
      r.worst_volume_relative_difference = rel;
      r.worst_volume_element = i64(k);
    }
    if (rel <= kVolumeRelativeTolerance) continue;
    const std::string m = "coarse element " + std::to_string(k) + " has volume " + num(cm.volume[k]) +
                          " but its fine tetrahedra sum to " + num(fine_volume[k]) + " (relative difference " +
                          num(rel) + ")";
    if (cm.nonplanar[k]) {
      ++r.volume_mismatches_nonplanar;
      r.notes.push_back(m + "; it has non-planar faces, so this depends on the diagonals chosen");
    } else {
      ++r.volume_mismatches;
      out.problem("volume", m);
    }
  }
}

void check_boundary_on_coarse_boundary(const CheckData& d, Report& out) {
  const CoarseCells& cm = *d.coarse;
  const auto& X = d.options.coarse->nodes;
  for (std::size_t f = 0; f < d.faces.neighbour.size(); ++f) {
    if (d.faces.neighbour[f] != kNoNeighbour) continue;
    const i64 k = d.coarse_id[f / 4];
    if (k < 0 || std::size_t(k) >= cm.cells.size()) continue;
    const auto n = d.face_nodes(f);
    const Point3 q[3] = {d.P(n[0]), d.P(n[1]), d.P(n[2])};
    const std::size_t first = cm.face_offsets[std::size_t(k)], last = cm.face_offsets[std::size_t(k) + 1];
    bool found = false;
    for (std::size_t cf = first; cf < last && !found; ++cf)
      found = cm.faces[cf].boundary && on_coarse_face(cm.faces[cf], X, q, 3);
    for (std::size_t cf = first; cf < last && !found; ++cf)
      if (cm.faces[cf].boundary && cm.faces[cf].planar && near_planar_face(cm.faces[cf], X, q, 3)) {
        found = true;
        ++out.r.boundary_faces_within_rounding;
      }
    if (!found) {
      ++out.r.boundary_faces_off_coarse_boundary;
      out.problem("off_coarse_boundary", "boundary " + d.face_name(n) + " of " + d.cell_name(d.tets[f / 4]) +
                                             " lies on no boundary face of its coarse element " + std::to_string(k));
    }
  }
}

}  // namespace dfn::io::detail
