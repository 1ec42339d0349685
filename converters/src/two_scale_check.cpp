#include "dfnkit/io/two_scale_check.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <tuple>
#include <iterator>
#include <unordered_map>
#include <utility>

#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/fracture_polygon.h"
#include "dfnkit/kernel/orient.h"
#include "dfnkit/kernel/quality.h"
#include "dfnkit/kernel/rolodex.h"
#include "dfnkit/mesh/cell_type.h"

namespace dfn::io {


bool FractureSurfaceReport::ok() const {
  return non_triangles == 0 && not_tet_faces == 0 && duplicate_triangles == 0 && nonmanifold_edges == 0 &&
         vertices_beyond_tol == 0 && boundary_non_lines == 0 && boundary_duplicates == 0 &&
         boundary_missing == 0 && boundary_extra == 0 && boundary_not_tet_edges == 0;
}

bool IntersectionReport::ok() const {
  return non_lines == 0 && duplicates == 0 && not_on_i == 0 && not_on_j == 0 && not_tet_edges == 0 &&
         is_simple_path();
}

bool TwoScaleCheckReport::ok() const {
  for (const auto& f : fractures)
    if (!f.ok()) return false;
  for (const auto& x : intersections)
    if (!x.ok()) return false;
  return non_tetrahedra == 0 && inverted_tetrahedra == 0 && unknown_coarse_id == 0 && overshared_faces == 0 &&
         open_boundary_edges == 0 && misoriented_boundary_edges == 0 && folded_boundary_edges == 0 &&
         coarse_nonconvex_elements == 0 && coarse_id_out_of_range == 0 && empty_coarse_elements == 0 &&
         vertices_outside_coarse == 0 && boundary_faces_off_coarse_boundary == 0 && volume_mismatches == 0 &&
         orphan_boundary_groups == 0 && intersections_with_missing_fracture == 0 &&
         (has_skeleton_group || skeleton_expected == 0) && skeleton_missing == 0 && skeleton_extra == 0 &&
         skeleton_duplicates == 0 && boundary_missing == 0 && boundary_extra == 0 && boundary_duplicates == 0 &&
         fractures_without_group.empty() && misnamed_groups == 0;
}

namespace {

using dfn::kernel::Point3;
using dfn::kernel::Side;
using dfn::kernel::Sign;
using dfn::kernel::orient2d;
using dfn::kernel::orient3d;
using i64 = std::int64_t;
using u32 = std::uint32_t;
using Edge = std::pair<i64, i64>;  // sorted node indices

constexpr u32 kNoNeighbour = 0xFFFFFFFFu;  // a boundary face
constexpr u32 kManyNeighbours = 0xFFFFFFFEu;  // a face of three or more tetrahedra

// Faces of a tetrahedron in Gmsh node order, outward for a positive one (the model's table); its edges.
const FaceTable& kTetFaces = outward_faces(CellType::Tetrahedron);
constexpr int kTetEdge[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  return std::string(buf, r.ptr);
}
std::string pt(const Point3& p) {
  std::string s(1, '(');  // appends, not "(" + ...: GCC 12 warns falsely on that (-Wrestrict)
  s += num(p.x);
  s += ", ";
  s += num(p.y);
  s += ", ";
  s += num(p.z);
  s += ')';
  return s;
}

std::array<i64, 3> sorted3(i64 a, i64 b, i64 c) {
  if (a > b) std::swap(a, b);
  if (b > c) std::swap(b, c);
  if (a > b) std::swap(a, b);
  return {a, b, c};
}
Edge edge(i64 a, i64 b) { return a < b ? Edge{a, b} : Edge{b, a}; }

// Problem lines, at most `limit` per kind; the counts live in the report.
class Problems {
 public:
  Problems(std::vector<std::string>& out, std::size_t limit) : out_(out), limit_(limit) {}
  void add(const std::string& kind, const std::string& message) {
    if (seen_[kind]++ < limit_) out_.push_back(message);
  }

 private:
  std::vector<std::string>& out_;
  std::size_t limit_;
  std::unordered_map<std::string, std::size_t> seen_;
};

// Every face of the tetrahedra, bucketed by its smallest node and sorted within buckets by
// the other two: a lookup is a binary search in one small bucket, and building it is linear
// plus tiny sorts (no hash map of tens of millions of keys).
struct FaceIndex {
  struct Rec {
    u32 b, c, face;  // face = 4 * tet + local face
  };
  std::vector<std::uint64_t> offsets;  // bucket of node a: [offsets[a], offsets[a+1])
  std::vector<Rec> recs;
  std::vector<u32> neighbour;  // per tet face: the other tet face, kNoNeighbour or kManyNeighbours

  // Records of the face with sorted nodes a < b < c, as [first, last).
  std::pair<std::size_t, std::size_t> find(i64 a, i64 b, i64 c) const {
    const auto lo = recs.begin() + std::ptrdiff_t(offsets[std::size_t(a)]);
    const auto hi = recs.begin() + std::ptrdiff_t(offsets[std::size_t(a) + 1]);
    auto it = std::lower_bound(lo, hi, std::pair<i64, i64>{b, c}, [](const Rec& r, const std::pair<i64, i64>& k) {
      return std::pair<i64, i64>{r.b, r.c} < k;
    });
    auto jt = it;
    while (jt != hi && jt->b == b && jt->c == c) ++jt;
    return {std::size_t(it - recs.begin()), std::size_t(jt - recs.begin())};
  }
  // A tet face id of the face (the lowest), or kNoNeighbour when it is no face.
  u32 face_of(i64 a, i64 b, i64 c) const {
    const auto s = sorted3(a, b, c);
    if (s[0] == s[1] || s[1] == s[2]) return kNoNeighbour;
    const auto [f, l] = find(s[0], s[1], s[2]);
    return f == l ? kNoNeighbour : recs[f].face;
  }
};

// A set of edges asked about; one pass over the tetrahedra says which are edges of them.
struct EdgeQuery {
  std::vector<Edge> edges;
  std::vector<char> found;
  void add(const Edge& e) { edges.push_back(e); }
  void run(const Mesh& m, const std::vector<i64>& tets) {
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    found.assign(edges.size(), 0);
    if (edges.empty()) return;
    std::vector<char> touched(m.node_count(), 0);
    for (const Edge& e : edges) touched[std::size_t(e.first)] = touched[std::size_t(e.second)] = 1;
    for (const i64 c : tets) {
      const i64* n = m.cell(std::size_t(c));
      for (const auto& ke : kTetEdge) {
        const i64 a = n[ke[0]], b = n[ke[1]];
        if (!touched[std::size_t(a)] || !touched[std::size_t(b)]) continue;
        const auto it = std::lower_bound(edges.begin(), edges.end(), edge(a, b));
        if (it != edges.end() && *it == edge(a, b)) found[std::size_t(it - edges.begin())] = 1;
      }
    }
  }
  bool has(const Edge& e) const {
    const auto it = std::lower_bound(edges.begin(), edges.end(), e);
    return it != edges.end() && *it == e && found[std::size_t(it - edges.begin())];
  }
};

// One face of a coarse cell, prepared for exact containment and on-face tests.
struct CoarseFace {
  std::array<i64, 4> corners{-1, -1, -1, -1};  // outward cyclic order
  int count = 0;                               // 3 or 4
  bool planar = true;
  bool boundary = false;
  // Planes whose inner closed half-spaces bound the cell here: one (triangles, planar quads)
  // or two (a non-planar quad's triangles on its outward-bulging diagonal).
  std::array<std::array<i64, 3>, 2> planes{};
  int plane_count = 1;
};

struct CoarseMesh {
  std::vector<i64> cells;                 // 3D cell index of coarse element k
  std::vector<std::size_t> face_offsets;  // faces of element k: [face_offsets[k], face_offsets[k+1])
  std::vector<CoarseFace> faces;
  std::vector<double> volume;
  std::vector<char> nonplanar;  // element has a non-planar face
};

// Projection axis for 2D tests in the plane of (a, b, c): the largest component of an
// inexact normal. Only a choice of view: every test in it is exact, and a non-degenerate
// triangle never projects to a segment along its largest normal component.
int projection_axis(const Point3& a, const Point3& b, const Point3& c) {
  using dfn::kernel::cross_inexact;
  using dfn::kernel::sub_inexact;
  const Point3 n = cross_inexact(sub_inexact(b, a), sub_inexact(c, a));
  const double ax = std::abs(n.x), ay = std::abs(n.y), az = std::abs(n.z);
  return ax >= ay && ax >= az ? 0 : (ay >= az ? 1 : 2);
}

Sign orient2d_axis(int axis, const Point3& a, const Point3& b, const Point3& c) {
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  return orient2d(a[u], a[v], b[u], b[v], c[u], c[v]);
}

// Exactly: is q in the closed convex polygon `poly` (given with its plane through poly[0..2]
// non-collinear), q being on that plane?
bool in_planar_polygon(const Point3* poly, int count, int axis, Sign orientation, const Point3& q) {
  for (int k = 0; k < count; ++k) {
    const Sign s = orient2d_axis(axis, poly[k], poly[(k + 1) % count], q);
    if (s != Sign::Zero && s != orientation) return false;
  }
  return true;
}

// Exactly: do the points all lie in the closed triangle (a, b, c)? Precondition: not collinear.
bool all_in_triangle(const Point3& a, const Point3& b, const Point3& c, const Point3* q, int nq) {
  const Point3 tri[3] = {a, b, c};
  const int axis = projection_axis(a, b, c);
  const Sign o = orient2d_axis(axis, a, b, c);
  if (o == Sign::Zero) return false;
  for (int k = 0; k < nq; ++k)
    if (orient3d(a, b, c, q[k]) != Sign::Zero || !in_planar_polygon(tri, 3, axis, o, q[k])) return false;
  return true;
}

// Exactly: do the points all lie on the coarse face?
bool on_coarse_face(const CoarseFace& f, const std::vector<Point3>& X, const Point3* q, int nq) {
  const auto P = [&](i64 i) -> const Point3& { return X[std::size_t(i)]; };
  const auto& c = f.corners;
  if (f.planar) {
    const auto& t = f.planes[0];
    Point3 poly[4];
    for (int k = 0; k < f.count; ++k) poly[k] = P(c[std::size_t(k)]);
    const int axis = projection_axis(P(t[0]), P(t[1]), P(t[2]));
    const Sign o = orient2d_axis(axis, P(t[0]), P(t[1]), P(t[2]));
    for (int k = 0; k < nq; ++k)
      if (orient3d(P(t[0]), P(t[1]), P(t[2]), q[k]) != Sign::Zero || !in_planar_polygon(poly, f.count, axis, o, q[k]))
        return false;
    return true;
  }
  // Non-planar quadrilateral: the fine face lies on a triangle of either diagonal.
  static const int tris[4][3] = {{0, 1, 2}, {0, 2, 3}, {1, 2, 3}, {1, 3, 0}};
  for (const auto& t : tris)
    if (all_in_triangle(P(c[std::size_t(t[0])]), P(c[std::size_t(t[1])]), P(c[std::size_t(t[2])]), q, nq)) return true;
  return false;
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
Containment in_coarse_element(const CoarseMesh& cm, std::size_t k, const std::vector<Point3>& X, const Point3& q) {
  Containment result = Containment::Inside;
  for (std::size_t f = cm.face_offsets[k]; f < cm.face_offsets[k + 1]; ++f) {
    const CoarseFace& face = cm.faces[f];
    for (int p = 0; p < face.plane_count; ++p) {
      const auto& t = face.planes[std::size_t(p)];
      const Point3 &a = X[std::size_t(t[0])], &b = X[std::size_t(t[1])], &c = X[std::size_t(t[2])];
      if (orient3d(a, b, c, q) != Sign::Positive) continue;
      if (plane_distance(a, b, c, q) > rounding_allowance(q, a, b, c)) return Containment::Outside;
      result = Containment::WithinRounding;
    }
  }
  return result;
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
      const Point3 out = cross_inexact(sub_inexact(p1, p0), n);  // in the plane, away from the face
      const double l = norm_inexact(out);
      if (l > 0 && dot_inexact(out, sub_inexact(q[i], p0)) / l > allow) return false;
    }
  }
  return true;
}

CoarseMesh prepare_coarse(const Mesh& coarse, TwoScaleCheckReport& r, Problems& problems) {
  CoarseMesh cm;
  const auto& X = coarse.nodes;
  const auto P = [&](i64 i) -> const Point3& { return X[std::size_t(i)]; };
  for (std::size_t c = 0; c < coarse.cell_count(); ++c)
    if (cell_dimension(coarse.cell_types[c]) == 3) cm.cells.push_back(i64(c));
  const std::size_t K = cm.cells.size();
  cm.face_offsets.assign(K + 1, 0);
  cm.volume.assign(K, 0);
  cm.nonplanar.assign(K, 0);
  struct Key {
    std::array<i64, 4> nodes;
    std::size_t face;
  };
  std::vector<Key> keys;
  for (std::size_t k = 0; k < K; ++k) {
    const std::size_t c = std::size_t(cm.cells[k]);
    const i64* n = coarse.cell(c);
    const FaceTable& ft = outward_faces(coarse.cell_types[c]);
    const Point3& o = P(n[0]);
    for (int f = 0; f < ft.count; ++f) {
      CoarseFace face;
      face.count = ft.size(f);
      for (int j = 0; j < face.count; ++j) face.corners[std::size_t(j)] = n[ft.nodes[f][j]];
      const auto& q = face.corners;
      std::array<std::array<i64, 3>, 2> vol_tris{};  // triangles for the volume sum
      int vol_count = 1;
      if (face.count == 3) {
        face.planes[0] = {q[0], q[1], q[2]};
        vol_tris[0] = face.planes[0];
      } else {
        const Sign s = orient3d(P(q[0]), P(q[1]), P(q[2]), P(q[3]));
        if (s == Sign::Zero) {
          // Plane through three corners that are not collinear (a degenerate quad is caught below).
          face.planes[0] = {q[0], q[1], q[2]};
          for (int j = 0; j < 4; ++j)
            if (!dfn::kernel::are_collinear(P(q[std::size_t(j)]), P(q[std::size_t((j + 1) % 4)]), P(q[std::size_t((j + 2) % 4)]))) {
              face.planes[0] = {q[std::size_t(j)], q[std::size_t((j + 1) % 4)], q[std::size_t((j + 2) % 4)]};
              break;
            }
          vol_tris = {{{q[0], q[1], q[2]}, {q[0], q[2], q[3]}}};
        } else {
          // Non-planar: the diagonal whose opposite corners lie inside the other triangle's
          // plane bulges outward; its two triangles bound the convex hull here.
          face.planar = false;
          face.plane_count = 2;
          if (s == Sign::Negative) face.planes = {{{q[0], q[1], q[2]}, {q[0], q[2], q[3]}}};
          else face.planes = {{{q[1], q[2], q[3]}, {q[1], q[3], q[0]}}};
          vol_tris = face.planes;
          cm.nonplanar[k] = 1;
          ++r.coarse_nonplanar_faces;
        }
        vol_count = 2;
      }
      for (int t = 0; t < vol_count; ++t) {
        const auto& v = vol_tris[std::size_t(t)];
        cm.volume[k] += dfn::kernel::tetrahedron_volume_inexact(o, P(v[0]), P(v[1]), P(v[2]));
      }
      Key key{{-1, -1, -1, -1}, cm.faces.size()};
      for (int j = 0; j < face.count; ++j) key.nodes[std::size_t(j)] = face.corners[std::size_t(j)];
      std::sort(key.nodes.begin(), key.nodes.end());
      keys.push_back(key);
      cm.faces.push_back(face);
    }
    cm.face_offsets[k + 1] = cm.faces.size();
    // Convexity: every corner inside or on every bounding plane (exact).
    bool convex = true;
    for (std::size_t f = cm.face_offsets[k]; f < cm.face_offsets[k + 1] && convex; ++f)
      for (int p = 0; p < cm.faces[f].plane_count && convex; ++p) {
        const auto& t = cm.faces[f].planes[std::size_t(p)];
        if (dfn::kernel::are_collinear(P(t[0]), P(t[1]), P(t[2]))) convex = false;
        for (int j = 0; j < coarse.cell_size(c) && convex; ++j)
          if (orient3d(P(t[0]), P(t[1]), P(t[2]), P(n[j])) == Sign::Positive) convex = false;
      }
    if (!convex) {
      ++r.coarse_nonconvex_elements;
      problems.add("coarse_nonconvex", "coarse element " + std::to_string(k) + " (" +
                                           to_string(coarse.cell_types[c]) + " " + std::to_string(coarse.cell_tag(c)) +
                                           ") is not convex, degenerate or inverted: containment cannot be checked");
    }
  }
  std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) { return a.nodes < b.nodes; });
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i;
    while (j < keys.size() && keys[j].nodes == keys[i].nodes) ++j;
    if (j - i == 1) cm.faces[keys[i].face].boundary = true;
    i = j;
  }
  r.coarse_elements = K;
  for (double v : cm.volume) r.coarse_volume += v;
  if (r.coarse_nonplanar_faces)
    r.notes.push_back(std::to_string(r.coarse_nonplanar_faces) +
                      " coarse quadrilateral faces are not planar: containment uses the two triangles on "
                      "each one's outward-bulging diagonal (the cell's convex hull there), boundary faces may "
                      "lie on either diagonal's triangles, and volume mismatches there are notes");
  return cm;
}

// Union-find for counting the pieces of an edge set.
struct Pieces {
  std::vector<std::size_t> parent;
  explicit Pieces(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  std::size_t root(std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void join(std::size_t a, std::size_t b) { parent[root(a)] = root(b); }
};

}  // namespace

TwoScaleCheckReport check_two_scale_mesh(const Mesh& fine, const TwoScaleCheckOptions& options) {
  TwoScaleCheckReport r;
  r.tol_dist = options.tol_dist;
  Problems problems(r.problems, options.max_messages_per_kind);
  const auto& X = fine.nodes;
  const auto P = [&](i64 i) -> const Point3& { return X[std::size_t(i)]; };
  const auto node_name = [&](i64 i) { return "node " + std::to_string(fine.node_tag(std::size_t(i))) + " " + pt(P(i)); };
  const auto cell_name = [&](i64 c) {
    return std::string(to_string(fine.cell_types[std::size_t(c)])) + " " + std::to_string(fine.cell_tag(std::size_t(c)));
  };
  const auto face_name = [&](i64 a, i64 b, i64 c) {
    return "face " + pt(P(a)) + " " + pt(P(b)) + " " + pt(P(c));
  };
  const auto edge_name = [&](const Edge& e) { return "edge " + pt(P(e.first)) + " - " + pt(P(e.second)); };

  if (fine.node_count() >= std::size_t(std::numeric_limits<u32>::max()))
    throw dfn::kernel::InputError("two-scale check: the mesh has " + std::to_string(fine.node_count()) +
                                  " nodes; at most 4294967294 are supported");

  // (a) tetrahedra, orientation, coarse ids.
  std::vector<i64> tets;  // cell index of each tetrahedron
  for (std::size_t c = 0; c < fine.cell_count(); ++c) {
    const CellType t = fine.cell_types[c];
    if (cell_dimension(t) != 3) continue;
    if (t != CellType::Tetrahedron) {
      ++r.non_tetrahedra;
      problems.add("non_tet", cell_name(i64(c)) + " is not a tetrahedron (a two-scale fine mesh has only tetrahedra)");
      continue;
    }
    tets.push_back(i64(c));
  }
  r.tetrahedra = tets.size();
  if (tets.size() >= (std::size_t(1) << 30))
    throw dfn::kernel::InputError("two-scale check: the mesh has " + std::to_string(tets.size()) +
                                  " tetrahedra; at most 2^30 - 1 are supported");
  const std::size_t T = tets.size();
  std::vector<double> longest_edge_at;  // per node, the longest tetrahedron edge at it (when needed)
  std::vector<i64> coarse_id(T, -1);
  for (std::size_t t = 0; t < T; ++t) {
    const std::size_t c = std::size_t(tets[t]);
    const i64* n = fine.cell(c);
    if (orient3d(P(n[0]), P(n[1]), P(n[2]), P(n[3])) != Sign::Positive) {
      ++r.inverted_tetrahedra;
      problems.add("inverted", cell_name(i64(c)) + " is inverted or degenerate (exact orientation <= 0), nodes " +
                                   pt(P(n[0])) + " " + pt(P(n[1])) + " " + pt(P(n[2])) + " " + pt(P(n[3])));
    }
    if (!fine.cell_coarse_id.empty() && fine.cell_coarse_id[c] >= 0) coarse_id[t] = fine.cell_coarse_id[c];
    else if (fine.cell_entity[c] > 0) coarse_id[t] = i64(fine.cell_entity[c]) - 1;
    if (coarse_id[t] < 0) {
      ++r.unknown_coarse_id;
      problems.add("no_coarse_id", cell_name(i64(c)) + " has no coarse id (no coarse_id data, entity tag " +
                                       std::to_string(fine.cell_entity[c]) + ")");
    }
    const Point3& a = P(n[0]);
    r.fine_volume += dfn::kernel::tetrahedron_volume_inexact(a, P(n[1]), P(n[2]), P(n[3]));
  }

  // (b) faces: bucket by smallest node, sort buckets, pair up.
  FaceIndex fx;
  {
    const std::size_t N = fine.node_count();
    fx.offsets.assign(N + 1, 0);
    for (std::size_t t = 0; t < T; ++t) {
      const i64* n = fine.cell(std::size_t(tets[t]));
      for (int l = 0; l < 4; ++l) {
        const int* f = kTetFaces.nodes[l];
        ++fx.offsets[std::size_t(sorted3(n[f[0]], n[f[1]], n[f[2]])[0]) + 1];
      }
    }
    for (std::size_t i = 0; i < N; ++i) fx.offsets[i + 1] += fx.offsets[i];
    fx.recs.resize(4 * T);
    std::vector<std::uint64_t> pos(fx.offsets.begin(), fx.offsets.end() - 1);
    for (std::size_t t = 0; t < T; ++t) {
      const i64* n = fine.cell(std::size_t(tets[t]));
      for (int l = 0; l < 4; ++l) {
        const auto s = sorted3(n[kTetFaces.nodes[l][0]], n[kTetFaces.nodes[l][1]], n[kTetFaces.nodes[l][2]]);
        fx.recs[pos[std::size_t(s[0])]++] = {u32(s[1]), u32(s[2]), u32(4 * t + std::size_t(l))};
      }
    }
    std::vector<std::uint64_t>().swap(pos);
    fx.neighbour.assign(4 * T, kNoNeighbour);
    for (std::size_t a = 0; a < N; ++a) {
      const auto lo = fx.recs.begin() + std::ptrdiff_t(fx.offsets[a]);
      const auto hi = fx.recs.begin() + std::ptrdiff_t(fx.offsets[a + 1]);
      std::sort(lo, hi, [](const FaceIndex::Rec& x, const FaceIndex::Rec& y) {
        return std::tie(x.b, x.c, x.face) < std::tie(y.b, y.c, y.face);
      });
      for (auto i = lo; i != hi;) {
        auto j = i;
        while (j != hi && j->b == i->b && j->c == i->c) ++j;
        const auto uses = j - i;
        if (uses == 2) {
          fx.neighbour[i->face] = (i + 1)->face;
          fx.neighbour[(i + 1)->face] = i->face;
          ++r.interior_faces;
        } else if (uses == 1) {
          ++r.boundary_faces;
        } else {
          for (auto k = i; k != j; ++k) fx.neighbour[k->face] = kManyNeighbours;
          ++r.overshared_faces;
          problems.add("overshared", face_name(i64(a), i->b, i->c) + " is shared by " + std::to_string(uses) +
                                         " tetrahedra (first " + cell_name(tets[i->face / 4]) + ")");
        }
        i = j;
      }
    }
  }

  // (b) the boundary faces form a closed, consistently oriented surface without folds.
  {
    struct BEdge {
      i64 lo, hi, a, b, p;
      u32 face;
    };
    std::vector<BEdge> be;
    for (std::size_t f = 0; f < 4 * T; ++f) {
      if (fx.neighbour[f] != kNoNeighbour) continue;
      const i64* n = fine.cell(std::size_t(tets[f / 4]));
      const int* l = kTetFaces.nodes[f % 4];
      for (int k = 0; k < 3; ++k) {
        const i64 a = n[l[k]], b = n[l[(k + 1) % 3]], p = n[l[(k + 2) % 3]];
        be.push_back({std::min(a, b), std::max(a, b), a, b, p, u32(f)});
      }
    }
    std::sort(be.begin(), be.end(), [](const BEdge& x, const BEdge& y) {
      return std::tie(x.lo, x.hi, x.face) < std::tie(y.lo, y.hi, y.face);
    });
    for (std::size_t i = 0; i < be.size();) {
      std::size_t j = i;
      while (j < be.size() && be[j].lo == be[i].lo && be[j].hi == be[i].hi) ++j;
      const std::string en = edge_name({be[i].lo, be[i].hi});
      if (j - i != 2) {
        ++r.open_boundary_edges;
        problems.add("open_boundary", "boundary " + en + " lies on " + std::to_string(j - i) +
                                          " boundary faces, not 2: the boundary is not a closed surface there");
      } else if (be[i].a == be[i + 1].a) {
        ++r.misoriented_boundary_edges;
        problems.add("misoriented_boundary", "boundary " + en + ": its two boundary faces (of " +
                                                 cell_name(tets[be[i].face / 4]) + " and " +
                                                 cell_name(tets[be[i + 1].face / 4]) + ") run it the same way");
      } else {
        const Point3 &a = P(be[i].a), &b = P(be[i].b), &p = P(be[i].p), &q = P(be[i + 1].p);
        if (a != b && !dfn::kernel::are_collinear(a, b, p) && !dfn::kernel::are_collinear(a, b, q) &&
            dfn::kernel::dihedral_turn(a, b, p, q) == dfn::kernel::DihedralTurn::Zero) {
          ++r.folded_boundary_edges;
          problems.add("folded_boundary", "boundary " + en + ": two boundary faces (of " +
                                              cell_name(tets[be[i].face / 4]) + " and " +
                                              cell_name(tets[be[i + 1].face / 4]) + ") overlap");
        }
      }
      i = j;
    }
  }

  // (b, c) against the coarse mesh.
  std::optional<CoarseMesh> cm;
  if (options.coarse) {
    r.coarse_checked = true;
    const Mesh& coarse = *options.coarse;
    cm = prepare_coarse(coarse, r, problems);
    const std::size_t K = cm->cells.size();
    std::vector<double> fine_volume(K, 0);
    std::vector<std::size_t> fine_count(K, 0);
    std::vector<i64> last_checked(fine.node_count(), -1);  // skip repeated (node, coarse) pairs
    for (std::size_t t = 0; t < T; ++t) {
      const i64 k = coarse_id[t];
      if (k < 0) continue;
      const i64* n = fine.cell(std::size_t(tets[t]));
      if (std::size_t(k) >= K) {
        ++r.coarse_id_out_of_range;
        problems.add("coarse_range", cell_name(tets[t]) + " has coarse id " + std::to_string(k) +
                                         " but the coarse mesh has " + std::to_string(K) + " elements");
        continue;
      }
      ++fine_count[std::size_t(k)];
      fine_volume[std::size_t(k)] += dfn::kernel::tetrahedron_volume_inexact(P(n[0]), P(n[1]), P(n[2]), P(n[3]));
      for (int v = 0; v < 4; ++v) {
        if (last_checked[std::size_t(n[v])] == k) continue;
        last_checked[std::size_t(n[v])] = k;
        const Containment where = in_coarse_element(*cm, std::size_t(k), coarse.nodes, P(n[v]));
        if (where == Containment::WithinRounding) ++r.vertices_within_rounding;
        if (where == Containment::Outside) {
          ++r.vertices_outside_coarse;
          problems.add("outside_coarse", node_name(n[v]) + " of " + cell_name(tets[t]) +
                                             " lies outside its coarse element " + std::to_string(k));
        }
      }
    }
    for (std::size_t k = 0; k < K; ++k) {
      if (fine_count[k] == 0) {
        ++r.empty_coarse_elements;
        problems.add("empty_coarse", "coarse element " + std::to_string(k) + " has no fine tetrahedra");
      }
      const double ref = std::abs(cm->volume[k]);
      const double rel = ref > 0 ? std::abs(fine_volume[k] - cm->volume[k]) / ref : (fine_volume[k] != 0 ? 1.0 : 0.0);
      if (rel > r.worst_volume_relative_difference || r.worst_volume_element < 0) {
        r.worst_volume_relative_difference = rel;
        r.worst_volume_element = i64(k);
      }
      if (rel > kVolumeRelativeTolerance) {
        const std::string m = "coarse element " + std::to_string(k) + " has volume " + num(cm->volume[k]) +
                              " but its fine tetrahedra sum to " + num(fine_volume[k]) + " (relative difference " +
                              num(rel) + ")";
        if (cm->nonplanar[k]) {
          ++r.volume_mismatches_nonplanar;
          r.notes.push_back(m + "; it has non-planar faces, so this depends on the diagonals chosen");
        } else {
          ++r.volume_mismatches;
          problems.add("volume", m);
        }
      }
    }
    // Fine boundary faces on the coarse boundary faces of their element.
    for (std::size_t f = 0; f < 4 * T; ++f) {
      if (fx.neighbour[f] != kNoNeighbour) continue;
      const i64 k = coarse_id[f / 4];
      if (k < 0 || std::size_t(k) >= K) continue;
      const i64* n = fine.cell(std::size_t(tets[f / 4]));
      const int* l = kTetFaces.nodes[f % 4];
      const Point3 q[3] = {P(n[l[0]]), P(n[l[1]]), P(n[l[2]])};
      bool found = false;
      for (std::size_t cf = cm->face_offsets[std::size_t(k)]; cf < cm->face_offsets[std::size_t(k) + 1] && !found; ++cf)
        found = cm->faces[cf].boundary && on_coarse_face(cm->faces[cf], coarse.nodes, q, 3);
      for (std::size_t cf = cm->face_offsets[std::size_t(k)]; cf < cm->face_offsets[std::size_t(k) + 1] && !found; ++cf)
        if (cm->faces[cf].boundary && cm->faces[cf].planar && near_planar_face(cm->faces[cf], coarse.nodes, q, 3)) {
          found = true;
          ++r.boundary_faces_within_rounding;
        }
      if (!found) {
        ++r.boundary_faces_off_coarse_boundary;
        problems.add("off_coarse_boundary", "boundary " + face_name(n[l[0]], n[l[1]], n[l[2]]) + " of " +
                                                cell_name(tets[f / 4]) +
                                                " lies on no boundary face of its coarse element " + std::to_string(k));
      }
    }
  }

  // Groups: classify names, collect their cells.
  const std::size_t G = fine.physical_groups.size();
  std::vector<GroupKind> kinds(G);
  std::map<std::pair<int, int>, std::size_t> group_of;  // (dim, tag) -> group
  for (std::size_t g = 0; g < G; ++g) {
    const PhysicalGroup& pg = fine.physical_groups[g];
    kinds[g] = classify_group(pg.name, options.names);
    const int want = kinds[g].kind == GroupKind::Surface || kinds[g].kind == GroupKind::Skeleton ? 2
                     : kinds[g].kind == GroupKind::Other                                         ? pg.dim
                                                                                                  : 1;
    if (pg.dim != want) {
      ++r.misnamed_groups;
      problems.add("misnamed", "group \"" + pg.name + "\" has dimension " + std::to_string(pg.dim) + ", expected " +
                                   std::to_string(want));
      kinds[g] = GroupKind{};
    }
    group_of.emplace(std::pair{pg.dim, pg.tag}, g);
  }
  std::vector<std::vector<i64>> group_cells(G);
  std::vector<i64> boundary_cells;  // 2D cells in no fracture or skeleton group
  std::set<std::size_t> boundary_group_ids;
  for (std::size_t c = 0; c < fine.cell_count(); ++c) {
    const int d = cell_dimension(fine.cell_types[c]);
    if (d == 3 || d == 0) continue;
    const auto it = group_of.find({d, fine.cell_physical[c]});
    const std::size_t g = it == group_of.end() ? G : it->second;
    if (g < G && kinds[g].kind != GroupKind::Other) group_cells[g].push_back(i64(c));
    else if (d == 2) {
      boundary_cells.push_back(i64(c));
      if (g < G) boundary_group_ids.insert(g);
    }
  }
  for (std::size_t g : boundary_group_ids) r.boundary_groups.push_back(fine.physical_groups[g].name);

  // Lines of a 1D group as sorted unique edges; counts non-lines and duplicates.
  const auto group_edges = [&](const std::vector<i64>& cells, const std::string& gname, std::size_t& non_lines,
                               std::size_t& duplicates) {
    std::vector<Edge> e;
    for (const i64 c : cells) {
      if (fine.cell_types[std::size_t(c)] != CellType::Line) {
        ++non_lines;
        problems.add("non_line", cell_name(c) + " in group " + gname + " is not a line");
        continue;
      }
      const i64* n = fine.cell(std::size_t(c));
      e.push_back(edge(n[0], n[1]));
    }
    std::sort(e.begin(), e.end());
    for (std::size_t i = 1; i < e.size(); ++i)
      if (e[i] == e[i - 1]) {
        ++duplicates;
        problems.add("duplicate_line", edge_name(e[i]) + " is listed twice in group " + gname);
      }
    e.erase(std::unique(e.begin(), e.end()), e.end());
    return e;
  };

  EdgeQuery tet_edges;

  // (d) fracture surfaces.
  std::map<int, std::size_t> surface_of;  // fracture index -> report
  std::vector<std::vector<Edge>> surface_edges;      // per report: all edges, sorted unique
  std::vector<std::vector<Edge>> boundary_edge_sets;  // per report: its boundary group's edges
  std::map<int, const FractureSpec*> listed;
  if (options.fractures) {
    r.fractures_checked = true;
    for (const FractureSpec& s : options.fractures->fractures) listed.emplace(s.index, &s);
  }
  for (std::size_t g = 0; g < G; ++g) {
    if (kinds[g].kind != GroupKind::Surface) continue;
    const int index = kinds[g].i;
    if (surface_of.count(index)) {
      ++r.misnamed_groups;
      problems.add("misnamed", "group \"" + fine.physical_groups[g].name + "\" names fracture " +
                                   std::to_string(index) + " again");
      continue;
    }
    FractureSurfaceReport fr;
    fr.index = index;
    fr.name = fine.physical_groups[g].name;
    fr.tag = fine.physical_groups[g].tag;
    std::vector<std::pair<std::array<i64, 3>, i64>> tris;
    for (const i64 c : group_cells[g]) {
      if (fine.cell_types[std::size_t(c)] != CellType::Triangle) {
        ++fr.non_triangles;
        problems.add("non_triangle", cell_name(c) + " in " + fr.name + " is not a triangle");
        continue;
      }
      const i64* n = fine.cell(std::size_t(c));
      tris.push_back({sorted3(n[0], n[1], n[2]), c});
      if (fx.face_of(n[0], n[1], n[2]) == kNoNeighbour) {
        ++fr.not_tet_faces;
        problems.add("not_tet_face", cell_name(c) + " of " + fr.name + ", " + face_name(n[0], n[1], n[2]) +
                                         ", is not a face of the tetrahedra");
      }
    }
    fr.triangles = tris.size();
    std::sort(tris.begin(), tris.end());
    std::vector<Edge> e;
    std::vector<i64> verts;
    for (std::size_t i = 0; i < tris.size(); ++i) {
      const auto& s = tris[i].first;
      if (i > 0 && s == tris[i - 1].first) {
        ++fr.duplicate_triangles;
        problems.add("duplicate_triangle", cell_name(tris[i].second) + " of " + fr.name + " repeats " +
                                               cell_name(tris[i - 1].second));
        continue;
      }
      e.push_back(edge(s[0], s[1]));
      e.push_back(edge(s[1], s[2]));
      e.push_back(edge(s[0], s[2]));
      verts.insert(verts.end(), s.begin(), s.end());
    }
    std::sort(e.begin(), e.end());
    std::vector<Edge> boundary, all;
    for (std::size_t i = 0; i < e.size();) {
      std::size_t j = i;
      while (j < e.size() && e[j] == e[i]) ++j;
      all.push_back(e[i]);
      if (j - i == 1) boundary.push_back(e[i]);
      else if (j - i > 2) {
        ++fr.nonmanifold_edges;
        problems.add("nonmanifold", edge_name(e[i]) + " is an edge of " + std::to_string(j - i) + " triangles of " +
                                        fr.name + ": the surface is not a manifold there");
      }
      i = j;
    }
    fr.surface_boundary_edges = boundary.size();
    std::sort(verts.begin(), verts.end());
    verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
    fr.vertices = verts.size();
    if (const auto it = listed.find(index); it != listed.end()) {
      fr.plane_known = true;
      // The list was validated by its reader; accept its corners as they are (the plane is
      // canonical whatever the tolerance).
      std::optional<dfn::kernel::FracturePolygon> poly;
      try {
        poly.emplace(it->second->corners, dfn::kernel::PolygonOptions{1.0});
      } catch (const dfn::kernel::PolygonError& err) {
        throw dfn::kernel::InputError("two-scale check: fracture " + std::to_string(index) + ": " + err.what());
      }
      const auto& pl = poly->plane();
      using dfn::kernel::cross_inexact;
      using dfn::kernel::dot_inexact;
      using dfn::kernel::norm_inexact;
      using dfn::kernel::sub_inexact;
      const Point3 nrm = cross_inexact(sub_inexact(pl.b(), pl.a()), sub_inexact(pl.c(), pl.a()));
      const double len = norm_inexact(nrm);
      for (const i64 v : verts) {
        if (poly->side(P(v)) == Side::On) {
          ++fr.vertices_on_plane;
          continue;
        }
        const double d = std::abs(dot_inexact(nrm, sub_inexact(P(v), pl.a()))) / len;
        if (d > fr.max_plane_distance || fr.farthest_node < 0) {
          fr.max_plane_distance = d;
          fr.farthest_node = v;
        }
        if (d > options.tol_dist) {
          // The longest surface edge at v: how far a TolAngle snap along a rib can have moved it.
          double longest = 0;
          for (const auto& t : tris) {
            const auto& q = t.first;
            for (int a = 0; a < 3; ++a)
              if (q[a] == v)
                for (int b = 0; b < 3; ++b)
                  if (b != a) longest = std::max(longest, dfn::kernel::distance_inexact(P(q[a]), P(q[b])));
          }
          // A TolAngle snap moves a point along its rib by at most tan(TolAngle) x the rib's
          // length (the mesher's bound); the rib, or its first piece, is an edge of a
          // tetrahedron at v. Allowance: twice that bound with the longest edge at v.
          if (longest_edge_at.empty()) {
            longest_edge_at.assign(fine.node_count(), 0.0);
            for (std::size_t t = 0; t < T; ++t) {
              const i64* n = fine.cell(std::size_t(tets[t]));
              for (int a = 0; a < 4; ++a)
                for (int b = a + 1; b < 4; ++b) {
                  const double e = dfn::kernel::distance_inexact(P(n[a]), P(n[b]));
                  double& la = longest_edge_at[std::size_t(n[a])];
                  double& lb = longest_edge_at[std::size_t(n[b])];
                  la = std::max(la, e);
                  lb = std::max(lb, e);
                }
            }
          }
          longest = std::max(longest, longest_edge_at[std::size_t(v)]);
          if (d <= options.tol_dist + 2 * std::tan(std::min(options.tol_angle, 1.4)) * longest) {
            ++fr.vertices_angle_snapped;
            continue;
          }
          ++fr.vertices_beyond_tol;
          problems.add("plane_distance", node_name(v) + " of " + fr.name + " is " + num(d) +
                                             " from the plane of fracture " + std::to_string(index) + " (tol_dist " +
                                             num(options.tol_dist) + ")");
        }
      }
    }
    surface_of.emplace(index, r.fractures.size());
    r.fractures.push_back(fr);
    surface_edges.push_back(std::move(all));
    boundary_edge_sets.push_back(std::move(boundary));  // the surface's own, compared below
  }

  // (e) fracture boundary groups.
  std::vector<std::vector<Edge>> listed_boundary(r.fractures.size());
  for (std::size_t g = 0; g < G; ++g) {
    if (kinds[g].kind != GroupKind::Boundary) continue;
    const std::string& gname = fine.physical_groups[g].name;
    const auto it = surface_of.find(kinds[g].i);
    if (it == surface_of.end()) {
      ++r.orphan_boundary_groups;
      problems.add("orphan_boundary", "group " + gname + " has no fracture surface group for fracture " +
                                          std::to_string(kinds[g].i));
      continue;
    }
    FractureSurfaceReport& fr = r.fractures[it->second];
    if (fr.has_boundary_group) {
      ++r.misnamed_groups;
      problems.add("misnamed", "group \"" + gname + "\" is a second boundary group of fracture " + std::to_string(fr.index));
      continue;
    }
    fr.has_boundary_group = true;
    listed_boundary[it->second] = group_edges(group_cells[g], gname, fr.boundary_non_lines, fr.boundary_duplicates);
    fr.boundary_group_edges = listed_boundary[it->second].size();
    for (const Edge& e : listed_boundary[it->second]) tet_edges.add(e);
  }
  for (std::size_t f = 0; f < r.fractures.size(); ++f) {
    FractureSurfaceReport& fr = r.fractures[f];
    const std::string bname = fracture_boundary_name(fr.index, options.names);
    const auto& want = boundary_edge_sets[f];
    const auto& have = listed_boundary[f];
    std::vector<Edge> missing, extra;
    std::set_difference(want.begin(), want.end(), have.begin(), have.end(), std::back_inserter(missing));
    std::set_difference(have.begin(), have.end(), want.begin(), want.end(), std::back_inserter(extra));
    fr.boundary_missing = missing.size();
    fr.boundary_extra = extra.size();
    if (!fr.has_boundary_group && !want.empty())
      problems.add("no_boundary_group", fr.name + " has " + std::to_string(want.size()) +
                                            " boundary edges but there is no group " + bname);
    else
      for (const Edge& e : missing)
        problems.add("boundary_missing", "boundary " + edge_name(e) + " of " + fr.name + " is not in " + bname);
    for (const Edge& e : extra)
      problems.add("boundary_extra", edge_name(e) + " of " + bname + " is not a boundary edge of " + fr.name +
                                         " (it lies on " +
                                         (std::binary_search(surface_edges[f].begin(), surface_edges[f].end(), e)
                                              ? "two or more of its triangles)"
                                              : "none of its triangles)"));
  }

  // (f) intersection groups.
  std::map<std::pair<int, int>, std::vector<Edge>> intersection_edges;
  for (std::size_t g = 0; g < G; ++g) {
    if (kinds[g].kind != GroupKind::Intersection) continue;
    IntersectionReport x;
    x.i = kinds[g].i;
    x.j = kinds[g].j;
    x.name = fine.physical_groups[g].name;
    x.tag = fine.physical_groups[g].tag;
    std::vector<Edge> e = group_edges(group_cells[g], x.name, x.non_lines, x.duplicates);
    x.edges = e.size();
    const auto on = [&](int index, std::size_t& count) {
      const auto it = surface_of.find(index);
      for (const Edge& ed : e)
        if (it == surface_of.end() ||
            !std::binary_search(surface_edges[it->second].begin(), surface_edges[it->second].end(), ed)) {
          ++count;
          problems.add("intersection_off_surface", edge_name(ed) + " of " + x.name +
                                                       " is an edge of no triangle of fracture " + std::to_string(index));
        }
      return it != surface_of.end();
    };
    const bool has_i = on(x.i, x.not_on_i), has_j = on(x.j, x.not_on_j);
    if (!has_i || !has_j || x.i == x.j) {
      ++r.intersections_with_missing_fracture;
      problems.add("intersection_fracture", "group " + x.name + " names fracture " +
                                                std::to_string(!has_i ? x.i : x.j) +
                                                (x.i == x.j ? " twice" : ", which has no surface group"));
    }
    // Pieces and node degrees.
    std::vector<i64> nodes;
    for (const Edge& ed : e) nodes.insert(nodes.end(), {ed.first, ed.second});
    std::sort(nodes.begin(), nodes.end());
    std::vector<std::size_t> degree;
    std::vector<i64> uniq;
    for (std::size_t i = 0; i < nodes.size();) {
      std::size_t j = i;
      while (j < nodes.size() && nodes[j] == nodes[i]) ++j;
      uniq.push_back(nodes[i]);
      degree.push_back(j - i);
      i = j;
    }
    Pieces pieces(uniq.size());
    const auto id = [&](i64 v) { return std::size_t(std::lower_bound(uniq.begin(), uniq.end(), v) - uniq.begin()); };
    for (const Edge& ed : e) pieces.join(id(ed.first), id(ed.second));
    for (std::size_t v = 0; v < uniq.size(); ++v) {
      x.pieces += pieces.root(v) == v;
      x.end_nodes += degree[v] == 1;
      x.branch_nodes += degree[v] > 2;
    }
    if (!x.is_simple_path())
      problems.add("intersection_path", "group " + x.name + " is not one simple path: " + std::to_string(x.edges) +
                                            " edges in " + std::to_string(x.pieces) + " pieces, " +
                                            std::to_string(x.end_nodes) + " end nodes, " +
                                            std::to_string(x.branch_nodes) + " branch nodes");
    for (const Edge& ed : e) tet_edges.add(ed);
    intersection_edges[{x.i, x.j}].insert(intersection_edges[{x.i, x.j}].end(), e.begin(), e.end());
    r.intersections.push_back(std::move(x));
  }
  for (auto& [key, v] : intersection_edges) std::sort(v.begin(), v.end());

  // Edges shared by two fracture surfaces must be in their intersection group.
  {
    std::vector<std::pair<Edge, int>> owners;
    for (const auto& [index, f] : surface_of)
      for (const Edge& e : surface_edges[f]) owners.push_back({e, index});
    std::sort(owners.begin(), owners.end());
    for (std::size_t i = 0; i < owners.size();) {
      std::size_t j = i;
      while (j < owners.size() && owners[j].first == owners[i].first) ++j;
      for (std::size_t a = i; a < j; ++a)
        for (std::size_t b = a + 1; b < j; ++b) {
          const auto it = intersection_edges.find({owners[a].second, owners[b].second});
          if (it == intersection_edges.end() || !std::binary_search(it->second.begin(), it->second.end(), owners[i].first)) {
            // A note: extended limits and snapping may make two surfaces share edges away from
            // the polygons' intersection, which the mesher deliberately leaves out (thesis 3.5).
            if (++r.unlisted_shared_edges <= options.max_messages_per_kind)
              r.notes.push_back(edge_name(owners[i].first) + " is an edge of both fracture " +
                                std::to_string(owners[a].second) + " and fracture " +
                                std::to_string(owners[b].second) + " surfaces but is in no intersection group of the two");
          }
        }
      i = j;
    }
  }

  // Edges asked about above: edges of the tetrahedra?
  tet_edges.run(fine, tets);
  for (std::size_t f = 0; f < r.fractures.size(); ++f)
    for (const Edge& e : listed_boundary[f])
      if (!tet_edges.has(e)) {
        ++r.fractures[f].boundary_not_tet_edges;
        problems.add("not_tet_edge", edge_name(e) + " of the boundary of " + r.fractures[f].name +
                                         " is not an edge of the tetrahedra");
      }
  for (IntersectionReport& x : r.intersections)
    for (const Edge& e : intersection_edges[{x.i, x.j}])
      if (!tet_edges.has(e)) {
        ++x.not_tet_edges;
        problems.add("not_tet_edge", edge_name(e) + " of " + x.name + " is not an edge of the tetrahedra");
      }

  // (g) skeleton and domain boundary: mark the faces the groups list, compare with the faces
  // the tetrahedra define.
  {
    std::vector<std::uint8_t> mark(4 * T, 0);  // on the lowest tet face id of each face: 1 skeleton, 2 boundary
    const auto canonical = [&](u32 f) {
      const u32 o = fx.neighbour[f];
      return o < kManyNeighbours && o < f ? o : f;
    };
    const auto is_skeleton = [&](u32 f) {
      const u32 o = fx.neighbour[f];
      if (o >= kManyNeighbours) return false;
      const i64 a = coarse_id[f / 4], b = coarse_id[o / 4];
      return a >= 0 && b >= 0 && a != b;
    };
    for (std::size_t f = 0; f < 4 * T; ++f)
      if (canonical(u32(f)) == f && is_skeleton(u32(f))) ++r.skeleton_expected;
    const auto mark_group = [&](const std::vector<i64>& cells, std::uint8_t bit, const std::string& gname,
                                std::size_t& count, std::size_t& extra, std::size_t& duplicates, const char* what) {
      for (const i64 c : cells) {
        ++count;
        const i64* n = fine.cell(std::size_t(c));
        const u32 f = fine.cell_types[std::size_t(c)] == CellType::Triangle ? fx.face_of(n[0], n[1], n[2]) : kNoNeighbour;
        if (f == kNoNeighbour) {
          ++extra;
          problems.add(std::string("extra_") + what, cell_name(c) + " of " + gname + " is not a face of the tetrahedra");
          continue;
        }
        const u32 k = canonical(f);
        const bool right = bit == 1 ? is_skeleton(f) : fx.neighbour[f] == kNoNeighbour;
        if (!right) {
          ++extra;
          problems.add(std::string("extra_") + what, cell_name(c) + " of " + gname + ", " +
                                                         face_name(n[0], n[1], n[2]) + ", is not " + what);
        } else if (mark[k] & bit) {
          ++duplicates;
          problems.add(std::string("duplicate_") + what, cell_name(c) + " of " + gname + " is listed twice");
        }
        mark[k] |= bit;
      }
    };
    for (std::size_t g = 0; g < G; ++g)
      if (kinds[g].kind == GroupKind::Skeleton) {
        r.has_skeleton_group = true;
        mark_group(group_cells[g], 1, fine.physical_groups[g].name, r.skeleton_triangles, r.skeleton_extra,
                   r.skeleton_duplicates, "a face between two coarse elements");
      }
    mark_group(boundary_cells, 2, "the domain boundary", r.boundary_triangles, r.boundary_extra, r.boundary_duplicates,
               "a boundary face");
    if (!r.has_skeleton_group && r.skeleton_expected > 0)
      problems.add("no_skeleton", "there is no coarse_skeleton group, but " + std::to_string(r.skeleton_expected) +
                                      " faces lie between tetrahedra of different coarse elements");
    for (std::size_t f = 0; f < 4 * T; ++f) {
      if (canonical(u32(f)) != f) continue;
      const i64* n = fine.cell(std::size_t(tets[f / 4]));
      const int* l = kTetFaces.nodes[f % 4];
      if (is_skeleton(u32(f)) && !(mark[f] & 1) && r.has_skeleton_group) {
        ++r.skeleton_missing;
        problems.add("skeleton_missing", face_name(n[l[0]], n[l[1]], n[l[2]]) + " between coarse elements " +
                                             std::to_string(coarse_id[f / 4]) + " and " +
                                             std::to_string(coarse_id[fx.neighbour[f] / 4]) + " is not in coarse_skeleton");
      }
      if (fx.neighbour[f] == kNoNeighbour && !(mark[f] & 2)) {
        ++r.boundary_missing;
        problems.add("boundary_missing", "boundary " + face_name(n[l[0]], n[l[1]], n[l[2]]) + " of " +
                                             cell_name(tets[f / 4]) + " is in no domain boundary group");
      }
    }
  }

  // (h) surface groups against the fracture list.
  if (options.fractures) {
    for (const FractureSpec& s : options.fractures->fractures)
      if (!surface_of.count(s.index)) {
        r.fractures_without_group.push_back(s.index);
        problems.add("no_group", "fracture " + std::to_string(s.index) + " (" + s.file + ":" + std::to_string(s.line) +
                                     ") has no surface group");
      }
    for (const auto& fr : r.fractures)
      if (!fr.plane_known) {
        r.groups_not_in_list.push_back(fr.index);
        r.notes.push_back("group " + fr.name + " names fracture " + std::to_string(fr.index) +
                          ", which the fracture list does not have");
      }
  }
  return r;
}

std::string format_report(const TwoScaleCheckReport& r) {
  std::ostringstream s;
  s << "two-scale mesh: " << r.tetrahedra << " tetrahedra (" << r.non_tetrahedra << " other 3D cells, "
    << r.inverted_tetrahedra << " inverted or degenerate, " << r.unknown_coarse_id << " without coarse id), volume "
    << num(r.fine_volume) << "\n";
  s << "faces: " << r.interior_faces << " interior, " << r.boundary_faces << " boundary, " << r.overshared_faces
    << " shared by more than two tetrahedra; boundary surface: " << r.open_boundary_edges << " open, "
    << r.misoriented_boundary_edges << " misoriented, " << r.folded_boundary_edges << " folded edges\n";
  if (r.coarse_checked) {
    s << "coarse: " << r.coarse_elements << " elements, volume " << num(r.coarse_volume) << "; "
      << r.empty_coarse_elements << " without fine tetrahedra, " << r.coarse_id_out_of_range
      << " fine coarse ids out of range, " << r.vertices_outside_coarse << " fine vertices outside their element (" << r.vertices_within_rounding
      << " more within rounding), "
      << r.boundary_faces_off_coarse_boundary << " fine boundary faces off the coarse boundary ("
      << r.boundary_faces_within_rounding << " on it within rounding), "
      << r.coarse_nonconvex_elements << " non-convex elements, " << r.coarse_nonplanar_faces << " non-planar faces\n";
    s << "volumes: " << r.volume_mismatches << " mismatches (relative tolerance " << num(kVolumeRelativeTolerance)
      << "), worst relative difference " << num(r.worst_volume_relative_difference) << " at coarse element "
      << r.worst_volume_element << "\n";
  }
  s << "coarse_skeleton: " << (r.has_skeleton_group ? "" : "no group, ") << r.skeleton_triangles << " triangles, "
    << r.skeleton_expected << " expected, " << r.skeleton_missing << " missing, " << r.skeleton_extra << " extra, "
    << r.skeleton_duplicates << " duplicated\n";
  s << "domain boundary:";
  if (r.boundary_groups.empty()) s << " (no named group)";
  for (const auto& g : r.boundary_groups) s << ' ' << g;
  s << "; " << r.boundary_triangles << " cells, " << r.boundary_missing << " faces missing, " << r.boundary_extra
    << " extra, " << r.boundary_duplicates << " duplicated\n";
  for (const auto& f : r.fractures) {
    s << f.name << " (tag " << f.tag << "): " << f.triangles << " triangles, " << f.vertices << " vertices";
    if (f.plane_known)
      s << ", " << f.vertices_on_plane << " exactly on the plane, max distance to the plane "
        << num(f.max_plane_distance) << " (" << f.vertices_beyond_tol << " beyond tol_dist " << num(r.tol_dist) << " and the TolAngle allowance, " << f.vertices_angle_snapped
      << " within that allowance)";
    s << "; " << f.not_tet_faces << " not tet faces, " << f.duplicate_triangles << " duplicated, "
      << f.nonmanifold_edges << " non-manifold edges\n";
    s << "  boundary: " << f.surface_boundary_edges << " surface boundary edges, "
      << (f.has_boundary_group ? std::to_string(f.boundary_group_edges) + " in the group" : std::string("no group"))
      << ", " << f.boundary_missing << " missing, " << f.boundary_extra << " extra, " << f.boundary_not_tet_edges
      << " not tet edges\n";
  }
  for (const auto& x : r.intersections)
    s << x.name << " (tag " << x.tag << "): " << x.edges << " edges in " << x.pieces << " pieces, " << x.end_nodes
      << " end nodes, " << x.branch_nodes << " branch nodes" << (x.is_simple_path() ? " (a simple path)" : "")
      << "; " << x.not_on_i << " off fracture " << x.i << ", " << x.not_on_j << " off fracture " << x.j << ", "
      << x.not_tet_edges << " not tet edges\n";
  if (r.unlisted_shared_edges)
    s << "edges shared by two fracture surfaces in no intersection group (notes): " << r.unlisted_shared_edges << "\n";
  if (r.fractures_checked) {
    s << "fracture list: " << r.fractures_without_group.size() << " fractures without a surface group";
    for (int i : r.fractures_without_group) s << ' ' << i;
    s << "; " << r.groups_not_in_list.size() << " surface groups not in the list";
    for (int i : r.groups_not_in_list) s << ' ' << i;
    s << "\n";
  }
  if (r.misnamed_groups) s << "misnamed groups: " << r.misnamed_groups << "\n";
  for (const auto& n : r.notes) s << "note: " << n << "\n";
  for (const auto& p : r.problems) s << "problem: " << p << "\n";
  s << (r.ok() ? "two-scale check: ok\n" : "two-scale check: FAILED\n");
  return s.str();
}

}  // namespace dfn::io
