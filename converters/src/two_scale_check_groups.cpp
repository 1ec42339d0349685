// The clauses of check_two_scale_mesh on the lower-dimensional groups: fracture surfaces and
// their boundaries, intersections, the coarse skeleton, the domain boundary and the fracture
// list (two_scale_check_detail.h).

#include <algorithm>
#include <limits>
#include <cmath>
#include <iterator>
#include <numeric>
#include <set>

#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/fracture_polygon.h"
#include "two_scale_check_detail.h"

namespace dfn::io::detail {

using dfn::kernel::Side;

namespace {

// A set of edges asked about; one pass over the tetrahedra says which are edges of them.
struct EdgeQuery {
  std::vector<Edge> edges;
  std::vector<char> found;
  void add(const Edge& e) { edges.push_back(e); }
  void run(const CheckData& d) {
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    found.assign(edges.size(), 0);
    if (edges.empty()) return;
    std::vector<char> touched(d.fine.node_count(), 0);
    for (const Edge& e : edges) touched[std::size_t(e.first)] = touched[std::size_t(e.second)] = 1;
    for (std::size_t t = 0; t < d.tets.size(); ++t) {
      const i64* n = d.tet(t);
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

// Lines of a 1D group as sorted unique edges; counts non-lines and duplicates.
std::vector<Edge> group_edges(const CheckData& d, const std::vector<i64>& cells, const std::string& gname,
                              std::size_t& non_lines, std::size_t& duplicates, Report& out) {
  std::vector<Edge> e;
  for (const i64 c : cells) {
    if (d.fine.cell_types[std::size_t(c)] != CellType::Line) {
      ++non_lines;
      out.problem("non_line", d.cell_name(c) + " in group " + gname + " is not a line");
      continue;
    }
    const i64* n = d.fine.cell(std::size_t(c));
    e.push_back(edge(n[0], n[1]));
  }
  std::sort(e.begin(), e.end());
  for (std::size_t i = 1; i < e.size(); ++i)
    if (e[i] == e[i - 1]) {
      ++duplicates;
      out.problem("duplicate_line", d.edge_name(e[i]) + " is listed twice in group " + gname);
    }
  e.erase(std::unique(e.begin(), e.end()), e.end());
  return e;
}

// A surface group's triangles (sorted nodes, cell), sorted.
using Triangles = std::vector<std::pair<std::array<i64, 3>, i64>>;

// The triangles of a surface group; counts other cells and triangles that are no tet face.
Triangles surface_triangles(const CheckData& d, std::size_t g, FractureSurfaceReport& fr, Report& out) {
  Triangles tris;
  for (const i64 c : d.groups.cells[g]) {
    if (d.fine.cell_types[std::size_t(c)] != CellType::Triangle) {
      ++fr.non_triangles;
      out.problem("non_triangle", d.cell_name(c) + " in " + fr.name + " is not a triangle");
      continue;
    }
    const i64* n = d.fine.cell(std::size_t(c));
    tris.push_back({sorted3(n[0], n[1], n[2]), c});
    if (d.faces.face_of(n[0], n[1], n[2]) == kNoNeighbour) {
      ++fr.not_tet_faces;
      out.problem("not_tet_face", d.cell_name(c) + " of " + fr.name + ", " + d.face_name(n[0], n[1], n[2]) +
                                      ", is not a face of the tetrahedra");
    }
  }
  fr.triangles = tris.size();
  std::sort(tris.begin(), tris.end());
  return tris;
}

// A surface's vertices, all edges and boundary edges (of one triangle); counts duplicated
// triangles and edges of three or more.
struct SurfaceTopology {
  std::vector<i64> vertices;
  std::vector<Edge> all, boundary;
};
SurfaceTopology surface_topology(const CheckData& d, const Triangles& tris, FractureSurfaceReport& fr, Report& out) {
  SurfaceTopology s;
  std::vector<Edge> e;
  for (std::size_t i = 0; i < tris.size(); ++i) {
    const auto& t = tris[i].first;
    if (i > 0 && t == tris[i - 1].first) {
      ++fr.duplicate_triangles;
      out.problem("duplicate_triangle", d.cell_name(tris[i].second) + " of " + fr.name + " repeats " +
                                            d.cell_name(tris[i - 1].second));
      continue;
    }
    e.insert(e.end(), {edge(t[0], t[1]), edge(t[1], t[2]), edge(t[0], t[2])});
    s.vertices.insert(s.vertices.end(), t.begin(), t.end());
  }
  std::sort(e.begin(), e.end());
  for (std::size_t i = 0; i < e.size();) {
    std::size_t j = i;
    while (j < e.size() && e[j] == e[i]) ++j;
    s.all.push_back(e[i]);
    if (j - i == 1) s.boundary.push_back(e[i]);
    else if (j - i > 2) {
      ++fr.nonmanifold_edges;
      out.problem("nonmanifold", d.edge_name(e[i]) + " is an edge of " + std::to_string(j - i) + " triangles of " +
                                     fr.name + ": the surface is not a manifold there");
    }
    i = j;
  }
  std::sort(s.vertices.begin(), s.vertices.end());
  s.vertices.erase(std::unique(s.vertices.begin(), s.vertices.end()), s.vertices.end());
  return s;
}

// How far a TolAngle snap may have moved a vertex: a snap moves a point along its rib by at
// most tan(TolAngle) x the rib's length (the mesher's bound), and a rib of the skeleton lies
// in the closure of one coarse element, so its length is at most that element's diameter.
// Later refinement (other fractures, the volume mesh, the quality pass) may split the rib,
// so the fine edges at the vertex do not bound it; the coarse elements around it do. An
// element's diameter is bounded by the diagonal of its fine tetrahedra's box (without coarse
// ids, by the longest fine edge at the vertex, which is then a weaker check). Both are
// computed once, on first use.
class SnapAllowance {
 public:
  explicit SnapAllowance(const CheckData& d) : d_(d) {}
  double at(i64 v, const Triangles& tris) {
    double longest = 0;  // the longest surface edge at v
    for (const auto& t : tris) {
      const auto& q = t.first;
      for (int a = 0; a < 3; ++a)
        if (q[a] == v)
          for (int b = 0; b < 3; ++b)
            if (b != a) longest = std::max(longest, dfn::kernel::distance_inexact(d_.P(q[a]), d_.P(q[b])));
    }
    if (reach_at_.empty()) prepare();
    longest = std::max(longest, reach_at_[std::size_t(v)]);
    return 2 * std::tan(std::min(d_.options.tol_angle, 1.4)) * longest;
  }

 private:
  // Per node: the largest diagonal of the coarse elements around it, and the longest
  // tetrahedron edge at it.
  void prepare() {
    using dfn::kernel::Point3;
    reach_at_.assign(d_.fine.node_count(), 0.0);
    std::vector<std::array<Point3, 2>> box;  // per coarse id
    auto grow = [](std::array<Point3, 2>& b, const Point3& p) {
      b[0] = {std::min(b[0].x, p.x), std::min(b[0].y, p.y), std::min(b[0].z, p.z)};
      b[1] = {std::max(b[1].x, p.x), std::max(b[1].y, p.y), std::max(b[1].z, p.z)};
    };
    const double inf = std::numeric_limits<double>::infinity();
    for (std::size_t t = 0; t < d_.tets.size(); ++t) {
      const i64 c = t < d_.coarse_id.size() ? d_.coarse_id[t] : -1;
      const i64* n = d_.tet(t);
      if (c >= 0) {
        if (std::size_t(c) >= box.size()) box.resize(std::size_t(c) + 1, {Point3{inf, inf, inf}, Point3{-inf, -inf, -inf}});
        for (int a = 0; a < 4; ++a) grow(box[std::size_t(c)], d_.P(n[a]));
      }
      for (int a = 0; a < 4; ++a)
        for (int b = a + 1; b < 4; ++b) {
          const double e = dfn::kernel::distance_inexact(d_.P(n[a]), d_.P(n[b]));
          double& la = reach_at_[std::size_t(n[a])];
          double& lb = reach_at_[std::size_t(n[b])];
          la = std::max(la, e);
          lb = std::max(lb, e);
        }
    }
    for (std::size_t t = 0; t < d_.tets.size() && t < d_.coarse_id.size(); ++t) {
      const i64 c = d_.coarse_id[t];
      if (c < 0) continue;
      const double diagonal = dfn::kernel::distance_inexact(box[std::size_t(c)][0], box[std::size_t(c)][1]);
      const i64* n = d_.tet(t);
      for (int a = 0; a < 4; ++a) reach_at_[std::size_t(n[a])] = std::max(reach_at_[std::size_t(n[a])], diagonal);
    }
  }

  const CheckData& d_;
  std::vector<double> reach_at_;
};

// Distances of a surface's vertices to its fracture's plane, against tol_dist and the
// TolAngle allowance.
void check_plane_distances(const CheckData& d, const FractureSpec& spec, const Triangles& tris,
                           const std::vector<i64>& verts, SnapAllowance& snap, FractureSurfaceReport& fr,
                           Report& out) {
  using namespace dfn::kernel;
  fr.plane_known = true;
  // The list was validated by its reader; accept its corners as they are (the plane is
  // canonical whatever the tolerance).
  std::optional<FracturePolygon> poly;
  try {
    poly.emplace(spec.corners, PolygonOptions{1.0});
  } catch (const PolygonError& err) {
    throw InputError("two-scale check: fracture " + std::to_string(fr.index) + ": " + err.what());
  }
  const auto& pl = poly->plane();
  const Point3 nrm = cross_inexact(sub_inexact(pl.b(), pl.a()), sub_inexact(pl.c(), pl.a()));
  const double len = norm_inexact(nrm);
  const double tol = d.options.tol_dist;
  for (const i64 v : verts) {
    if (poly->side(d.P(v)) == Side::On) {
      ++fr.vertices_on_plane;
      continue;
    }
    const double dist = std::abs(dot_inexact(nrm, sub_inexact(d.P(v), pl.a()))) / len;
    if (dist > fr.max_plane_distance || fr.farthest_node < 0) {
      fr.max_plane_distance = dist;
      fr.farthest_node = v;
    }
    if (dist <= tol) continue;
    if (dist <= tol + snap.at(v, tris)) {
      ++fr.vertices_angle_snapped;
      continue;
    }
    ++fr.vertices_beyond_tol;
    out.problem("plane_distance", d.node_name(v) + " of " + fr.name + " is " + num(dist) +
                                      " from the plane of fracture " + std::to_string(fr.index) + " (tol_dist " +
                                      num(tol) + ")");
  }
}

}  // namespace

void classify_groups(CheckData& d, Report& out) {
  const Mesh& fine = d.fine;
  const std::size_t G = fine.physical_groups.size();
  Groups& gr = d.groups;
  gr.kinds.resize(G);
  gr.cells.resize(G);
  std::map<std::pair<int, int>, std::size_t> group_of;  // (dim, tag) -> group
  for (std::size_t g = 0; g < G; ++g) {
    const PhysicalGroup& pg = fine.physical_groups[g];
    gr.kinds[g] = classify_group(pg.name, d.options.names);
    const auto kind = gr.kinds[g].kind;
    const int want = kind == GroupKind::Surface || kind == GroupKind::Skeleton ? 2 : kind == GroupKind::Other ? pg.dim : 1;
    if (pg.dim != want) {
      ++out.r.misnamed_groups;
      out.problem("misnamed", "group \"" + pg.name + "\" has dimension " + std::to_string(pg.dim) + ", expected " +
                                  std::to_string(want));
      gr.kinds[g] = GroupKind{};
    }
    group_of.emplace(std::pair{pg.dim, pg.tag}, g);
  }
  std::set<std::size_t> boundary_group_ids;
  for (std::size_t c = 0; c < fine.cell_count(); ++c) {
    const int dim = cell_dimension(fine.cell_types[c]);
    if (dim == 3 || dim == 0) continue;
    const auto it = group_of.find({dim, fine.cell_physical[c]});
    const std::size_t g = it == group_of.end() ? G : it->second;
    if (g < G && gr.kinds[g].kind != GroupKind::Other) gr.cells[g].push_back(i64(c));
    else if (dim == 2) {
      gr.boundary_cells.push_back(i64(c));
      if (g < G) boundary_group_ids.insert(g);
    }
  }
  for (std::size_t g : boundary_group_ids) out.r.boundary_groups.push_back(fine.physical_groups[g].name);
}

FractureEdges check_fracture_surfaces(const CheckData& d, Report& out) {
  FractureEdges fe;
  std::map<int, const FractureSpec*> listed;
  if (d.options.fractures) {
    out.r.fractures_checked = true;
    for (const FractureSpec& s : d.options.fractures->fractures) listed.emplace(s.index, &s);
  }
  SnapAllowance snap(d);
  for (std::size_t g = 0; g < d.groups.kinds.size(); ++g) {
    if (d.groups.kinds[g].kind != GroupKind::Surface) continue;
    const PhysicalGroup& pg = d.fine.physical_groups[g];
    const int index = d.groups.kinds[g].i;
    if (fe.surface_of.count(index)) {
      ++out.r.misnamed_groups;
      out.problem("misnamed", "group \"" + pg.name + "\" names fracture " + std::to_string(index) + " again");
      continue;
    }
    FractureSurfaceReport fr;
    fr.index = index;
    fr.name = pg.name;
    fr.tag = pg.tag;
    const Triangles tris = surface_triangles(d, g, fr, out);
    SurfaceTopology s = surface_topology(d, tris, fr, out);
    fr.surface_boundary_edges = s.boundary.size();
    fr.vertices = s.vertices.size();
    for (std::size_t t = 0; t < tris.size(); ++t)
      if (t == 0 || tris[t].first != tris[t - 1].first) {
        const auto& q = tris[t].first;
        fr.surface_area += dfn::kernel::norm_inexact(dfn::kernel::cross_inexact(
                               dfn::kernel::sub_inexact(d.P(q[1]), d.P(q[0])), dfn::kernel::sub_inexact(d.P(q[2]), d.P(q[0])))) /
                           2;
      }
    if (const auto it = listed.find(index); it != listed.end())
      check_plane_distances(d, *it->second, tris, s.vertices, snap, fr, out);
    fe.surface_of.emplace(index, out.r.fractures.size());
    out.r.fractures.push_back(fr);
    fe.surface_edges.push_back(std::move(s.all));
    fe.surface_boundary.push_back(std::move(s.boundary));
  }
  fe.listed_boundary.resize(out.r.fractures.size());
  return fe;
}

void check_fracture_boundaries(const CheckData& d, FractureEdges& fe, Report& out) {
  TwoScaleCheckReport& r = out.r;
  for (std::size_t g = 0; g < d.groups.kinds.size(); ++g) {
    if (d.groups.kinds[g].kind != GroupKind::Boundary) continue;
    const std::string& gname = d.fine.physical_groups[g].name;
    const auto it = fe.surface_of.find(d.groups.kinds[g].i);
    if (it == fe.surface_of.end()) {
      ++r.orphan_boundary_groups;
      out.problem("orphan_boundary", "group " + gname + " has no fracture surface group for fracture " +
                                         std::to_string(d.groups.kinds[g].i));
      continue;
    }
    FractureSurfaceReport& fr = r.fractures[it->second];
    if (fr.has_boundary_group) {
      ++r.misnamed_groups;
      out.problem("misnamed", "group \"" + gname + "\" is a second boundary group of fracture " + std::to_string(fr.index));
      continue;
    }
    fr.has_boundary_group = true;
    fe.listed_boundary[it->second] =
        group_edges(d, d.groups.cells[g], gname, fr.boundary_non_lines, fr.boundary_duplicates, out);
    fr.boundary_group_edges = fe.listed_boundary[it->second].size();
  }
  for (std::size_t f = 0; f < r.fractures.size(); ++f) {
    FractureSurfaceReport& fr = r.fractures[f];
    const std::string bname = fracture_boundary_name(fr.index, d.options.names);
    const auto& want = fe.surface_boundary[f];
    const auto& have = fe.listed_boundary[f];
    std::vector<Edge> missing, extra;
    std::set_difference(want.begin(), want.end(), have.begin(), have.end(), std::back_inserter(missing));
    std::set_difference(have.begin(), have.end(), want.begin(), want.end(), std::back_inserter(extra));
    fr.boundary_missing = missing.size();
    fr.boundary_extra = extra.size();
    if (!fr.has_boundary_group && !want.empty())
      out.problem("no_boundary_group", fr.name + " has " + std::to_string(want.size()) +
                                           " boundary edges but there is no group " + bname);
    else
      for (const Edge& e : missing)
        out.problem("boundary_missing", "boundary " + d.edge_name(e) + " of " + fr.name + " is not in " + bname);
    const auto& all = fe.surface_edges[f];
    for (const Edge& e : extra)
      out.problem("boundary_extra", d.edge_name(e) + " of " + bname + " is not a boundary edge of " + fr.name +
                                        " (it lies on " +
                                        (std::binary_search(all.begin(), all.end(), e) ? "two or more of its triangles)"
                                                                                       : "none of its triangles)"));
  }
}

namespace {

// Pieces, end nodes and branch nodes of an intersection's edges.
void count_path_shape(const std::vector<Edge>& e, IntersectionReport& x) {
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
}

}  // namespace

void check_intersections(const CheckData& d, FractureEdges& fe, Report& out) {
  for (std::size_t g = 0; g < d.groups.kinds.size(); ++g) {
    if (d.groups.kinds[g].kind != GroupKind::Intersection) continue;
    IntersectionReport x;
    x.i = d.groups.kinds[g].i;
    x.j = d.groups.kinds[g].j;
    x.name = d.fine.physical_groups[g].name;
    x.tag = d.fine.physical_groups[g].tag;
    const std::vector<Edge> e = group_edges(d, d.groups.cells[g], x.name, x.non_lines, x.duplicates, out);
    x.edges = e.size();
    // Edges of no triangle of fracture `index`; false when it has no surface group.
    const auto on = [&](int index, std::size_t& count) {
      const auto it = fe.surface_of.find(index);
      for (const Edge& ed : e)
        if (it == fe.surface_of.end() || !std::binary_search(fe.surface_edges[it->second].begin(),
                                                             fe.surface_edges[it->second].end(), ed)) {
          ++count;
          out.problem("intersection_off_surface", d.edge_name(ed) + " of " + x.name +
                                                      " is an edge of no triangle of fracture " + std::to_string(index));
        }
      return it != fe.surface_of.end();
    };
    const bool has_i = on(x.i, x.not_on_i), has_j = on(x.j, x.not_on_j);
    if (!has_i || !has_j || x.i == x.j) {
      ++out.r.intersections_with_missing_fracture;
      out.problem("intersection_fracture", "group " + x.name + " names fracture " + std::to_string(!has_i ? x.i : x.j) +
                                               (x.i == x.j ? " twice" : ", which has no surface group"));
    }
    count_path_shape(e, x);
    if (!x.is_simple_path())
      out.problem("intersection_path", "group " + x.name + " is not one simple path: " + std::to_string(x.edges) +
                                           " edges in " + std::to_string(x.pieces) + " pieces, " +
                                           std::to_string(x.end_nodes) + " end nodes, " +
                                           std::to_string(x.branch_nodes) + " branch nodes");
    auto& pair_edges = fe.intersection_edges[{x.i, x.j}];
    pair_edges.insert(pair_edges.end(), e.begin(), e.end());
    out.r.intersections.push_back(std::move(x));
  }
  for (auto& [key, v] : fe.intersection_edges) std::sort(v.begin(), v.end());
}

void note_unlisted_shared_edges(const CheckData& d, const FractureEdges& fe, Report& out) {
  TwoScaleCheckReport& r = out.r;
  std::vector<std::pair<Edge, int>> owners;
  for (const auto& [index, f] : fe.surface_of)
    for (const Edge& e : fe.surface_edges[f]) owners.push_back({e, index});
  std::sort(owners.begin(), owners.end());
  for (std::size_t i = 0; i < owners.size();) {
    std::size_t j = i;
    while (j < owners.size() && owners[j].first == owners[i].first) ++j;
    for (std::size_t a = i; a < j; ++a)
      for (std::size_t b = a + 1; b < j; ++b) {
        const auto it = fe.intersection_edges.find({owners[a].second, owners[b].second});
        if (it != fe.intersection_edges.end() && std::binary_search(it->second.begin(), it->second.end(), owners[i].first))
          continue;
        // A note: extended limits and snapping may make two surfaces share edges away from
        // the polygons' intersection, which the mesher deliberately leaves out (thesis 3.5).
        if (++r.unlisted_shared_edges <= d.options.max_messages_per_kind)
          r.notes.push_back(d.edge_name(owners[i].first) + " is an edge of both fracture " +
                            std::to_string(owners[a].second) + " and fracture " + std::to_string(owners[b].second) +
                            " surfaces but is in no intersection group of the two");
      }
    i = j;
  }
}

void check_group_edges_are_tet_edges(const CheckData& d, const FractureEdges& fe, Report& out) {
  EdgeQuery tet_edges;
  for (const auto& listed : fe.listed_boundary)
    for (const Edge& e : listed) tet_edges.add(e);
  for (const auto& [pair, edges] : fe.intersection_edges)
    for (const Edge& e : edges) tet_edges.add(e);
  tet_edges.run(d);
  for (std::size_t f = 0; f < out.r.fractures.size(); ++f)
    for (const Edge& e : fe.listed_boundary[f])
      if (!tet_edges.has(e)) {
        ++out.r.fractures[f].boundary_not_tet_edges;
        out.problem("not_tet_edge", d.edge_name(e) + " of the boundary of " + out.r.fractures[f].name +
                                        " is not an edge of the tetrahedra");
      }
  for (IntersectionReport& x : out.r.intersections)
    for (const Edge& e : fe.intersection_edges.at({x.i, x.j}))
      if (!tet_edges.has(e)) {
        ++x.not_tet_edges;
        out.problem("not_tet_edge", d.edge_name(e) + " of " + x.name + " is not an edge of the tetrahedra");
      }
}

namespace {

// Faces listed by the skeleton and domain boundary groups, marked on the lowest tet face id of
// each face, against the faces the tetrahedra define.
class FaceMarks {
 public:
  static constexpr std::uint8_t kSkeleton = 1, kBoundary = 2;
  explicit FaceMarks(const CheckData& d) : d_(d), mark_(d.faces.neighbour.size(), 0) {}

  // The face's lowest tet face id.
  u32 canonical(u32 f) const {
    const u32 o = d_.faces.neighbour[f];
    return o < kManyNeighbours && o < f ? o : f;
  }
  // A face between tetrahedra of different coarse ids.
  bool is_skeleton(u32 f) const {
    const u32 o = d_.faces.neighbour[f];
    if (o >= kManyNeighbours) return false;
    const i64 a = d_.coarse_id[f / 4], b = d_.coarse_id[o / 4];
    return a >= 0 && b >= 0 && a != b;
  }
  bool marked(u32 f, std::uint8_t bit) const { return mark_[f] & bit; }

  // Marks a group's cells; counts them, the cells that are no face of the right kind, and
  // the faces listed twice.
  void mark(const std::vector<i64>& cells, std::uint8_t bit, const std::string& gname, std::size_t& count,
            std::size_t& extra, std::size_t& duplicates, const char* what, Report& out) {
    for (const i64 c : cells) {
      ++count;
      const i64* n = d_.fine.cell(std::size_t(c));
      const u32 f =
          d_.fine.cell_types[std::size_t(c)] == CellType::Triangle ? d_.faces.face_of(n[0], n[1], n[2]) : kNoNeighbour;
      if (f == kNoNeighbour) {
        ++extra;
        out.problem(std::string("extra_") + what, d_.cell_name(c) + " of " + gname + " is not a face of the tetrahedra");
        continue;
      }
      const u32 k = canonical(f);
      const bool right = bit == kSkeleton ? is_skeleton(f) : d_.faces.neighbour[f] == kNoNeighbour;
      if (!right) {
        ++extra;
        out.problem(std::string("extra_") + what,
                    d_.cell_name(c) + " of " + gname + ", " + d_.face_name(n[0], n[1], n[2]) + ", is not " + what);
      } else if (mark_[k] & bit) {
        ++duplicates;
        out.problem(std::string("duplicate_") + what, d_.cell_name(c) + " of " + gname + " is listed twice");
      }
      mark_[k] |= bit;
    }
  }

 private:
  const CheckData& d_;
  std::vector<std::uint8_t> mark_;
};

}  // namespace

void check_skeleton_and_domain_boundary(const CheckData& d, Report& out) {
  TwoScaleCheckReport& r = out.r;
  FaceMarks marks(d);
  const std::size_t F = d.faces.neighbour.size();
  for (std::size_t f = 0; f < F; ++f)
    if (marks.canonical(u32(f)) == f && marks.is_skeleton(u32(f))) ++r.skeleton_expected;
  for (std::size_t g = 0; g < d.groups.kinds.size(); ++g)
    if (d.groups.kinds[g].kind == GroupKind::Skeleton) {
      r.has_skeleton_group = true;
      marks.mark(d.groups.cells[g], FaceMarks::kSkeleton, d.fine.physical_groups[g].name, r.skeleton_triangles,
                 r.skeleton_extra, r.skeleton_duplicates, "a face between two coarse elements", out);
    }
  marks.mark(d.groups.boundary_cells, FaceMarks::kBoundary, "the domain boundary", r.boundary_triangles,
             r.boundary_extra, r.boundary_duplicates, "a boundary face", out);
  if (!r.has_skeleton_group && r.skeleton_expected > 0)
    out.problem("no_skeleton", "there is no coarse_skeleton group, but " + std::to_string(r.skeleton_expected) +
                                   " faces lie between tetrahedra of different coarse elements");
  for (std::size_t f = 0; f < F; ++f) {
    if (marks.canonical(u32(f)) != f) continue;
    if (marks.is_skeleton(u32(f)) && !marks.marked(u32(f), FaceMarks::kSkeleton) && r.has_skeleton_group) {
      ++r.skeleton_missing;
      out.problem("skeleton_missing", d.face_name(d.face_nodes(f)) + " between coarse elements " +
                                          std::to_string(d.coarse_id[f / 4]) + " and " +
                                          std::to_string(d.coarse_id[d.faces.neighbour[f] / 4]) +
                                          " is not in coarse_skeleton");
    }
    if (d.faces.neighbour[f] == kNoNeighbour && !marks.marked(u32(f), FaceMarks::kBoundary)) {
      ++r.boundary_missing;
      out.problem("boundary_missing", "boundary " + d.face_name(d.face_nodes(f)) + " of " +
                                          d.cell_name(d.tets[f / 4]) + " is in no domain boundary group");
    }
  }
}

void check_against_fracture_list(const CheckData& d, const FractureEdges& fe, Report& out) {
  if (!d.options.fractures) return;
  for (const FractureSpec& s : d.options.fractures->fractures)
    if (!fe.surface_of.count(s.index)) {
      out.r.fractures_without_group.push_back(s.index);
      out.problem("no_group", "fracture " + std::to_string(s.index) + " (" + s.file + ":" + std::to_string(s.line) +
                                  ") has no surface group");
    }
  for (const auto& fr : out.r.fractures)
    if (!fr.plane_known) {
      out.r.groups_not_in_list.push_back(fr.index);
      out.r.notes.push_back("group " + fr.name + " names fracture " + std::to_string(fr.index) +
                            ", which the fracture list does not have");
    }
}

}  // namespace dfn::io::detail
