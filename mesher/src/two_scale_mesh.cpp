// Thesis Algorithm 3.7.1 (Create Multi-scale DFN Mesh) and the output groups of docs/mesher.md.
#include "dfnkit/mesher/two_scale_mesh.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>

#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/orient.h"
#include "dfnkit/kernel/polygon_intersection.h"
#include "dfnkit/kernel/quality.h"
#include "dfnkit/mesher/fracture_insertion.h"
#include "dfnkit/mesher/skeleton_mesh.h"
#include "dfnkit/mesher/tetrahedral_split.h"
#include "dfnkit/tetgen/tetrahedralize_shell.h"

namespace dfn::mesher {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

using Tri = std::array<Index, 3>;
using EdgeKey = std::uint64_t;
EdgeKey edge_key(Index a, Index b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
}

const char* limit_name(FractureLimit l) {
  switch (l) {
    case FractureLimit::Recovered: return "recovered";
    case FractureLimit::Extended: return "extended";
    case FractureLimit::Truncated: return "truncated";
  }
  return "?";
}

// Is polyhedron p still exactly its coarse element (no face refined, no face added)?
bool untouched(const SkeletonMesh& sk, Index p) {
  const Polyhedron& ph = sk.polyhedron(p);
  const CoarseElement& el = sk.coarse(ph.coarse);
  const auto shell = sk.shell(p);
  const int nf = side_count(el.topology, 2);
  if (int(shell.size()) != nf) return false;
  for (OrientedFace o : shell) {
    const Index f = face_of(o);
    if (std::size_t(f) >= sk.coarse_face_count() || !sk.face(f).is_youngest()) return false;
  }
  for (int j = 0; j < nf; ++j)
    if (std::find_if(shell.begin(), shell.end(), [&](OrientedFace o) { return face_of(o) == el.faces[j]; }) == shell.end())
      return false;
  return true;
}

// Cone tilings. A closed, outward-oriented shell is tiled by the cones from one point a to
// its triangles exactly when every cone tetrahedron is positively oriented (the winding
// number of every interior point is one and all pieces count positively); a shell vertex
// as apex skips the triangles touching it. Validity alone is not enough: a shell face on a
// fracture plane holds many nodes that are on the plane only up to rounding, so a vertex
// of that face sees the face's other triangles with a positive volume of ~1e-16, a valid
// sliver. The apexes are therefore ranked by the worst gamma of their cones, and a tiling
// is good enough by Parameters::cone_gamma and cone_ratio.
using ShellTri = std::array<std::int32_t, 3>;

// kernel::tetrahedron_gamma_gmsh without its power-of-two scaling of the edges, which
// guards against overflow and underflow and takes most of its time: the same formula, for
// ranking cones. Edges far from unit scale go to the kernel's function.
double cone_gamma(const kernel::Point3& a, const kernel::Point3& b, const kernel::Point3& c, const kernel::Point3& d) {
  const kernel::Point3 e[6] = {kernel::sub_inexact(b, a), kernel::sub_inexact(c, a), kernel::sub_inexact(d, a),
                               kernel::sub_inexact(c, b), kernel::sub_inexact(d, b), kernel::sub_inexact(d, c)};
  double l2 = 0;
  for (const auto& v : e) l2 = std::max(l2, kernel::dot_inexact(v, v));
  if (!(l2 > 1e-150 && l2 < 1e150)) return kernel::tetrahedron_gamma_gmsh(a, b, c, d);
  const double v6 = std::fabs(kernel::dot_inexact(e[0], kernel::cross_inexact(e[1], e[2])));
  const double faces2 = kernel::norm_inexact(kernel::cross_inexact(e[0], e[1])) +
                        kernel::norm_inexact(kernel::cross_inexact(e[0], e[2])) +
                        kernel::norm_inexact(kernel::cross_inexact(e[1], e[2])) +
                        kernel::norm_inexact(kernel::cross_inexact(e[3], e[4]));
  if (!(v6 > 0 && faces2 > 0)) return 0;
  return std::min(1.0, 2 * std::sqrt(6.0) * v6 / (faces2 * std::sqrt(l2)));
}

// The worst Gmsh gamma of the cones from a to the triangles not touching vertex `skip`
// (-1: none skipped), or -1 when a cone is not positively oriented (exactly). Orientations
// first (cheap, and most rejected apexes fail there), then gammas, stopping as soon as one
// is at most `floor`, which is returned: the caller only wants apexes better than floor
// (pass -1 to evaluate fully).
double cone_quality(const std::vector<kernel::Point3>& pts, const std::vector<ShellTri>& tris,
                    const kernel::Point3& a, int skip, double floor) {
  for (const auto& t : tris) {
    if (t[0] == skip || t[1] == skip || t[2] == skip) continue;
    // Outward triangle: the apex is on its inner side, so (t0, t2, t1, a) is positive.
    if (kernel::orient3d(pts[t[0]], pts[t[2]], pts[t[1]], a) != kernel::Sign::Positive) return -1;
  }
  double worst = 1;
  for (const auto& t : tris) {
    if (t[0] == skip || t[1] == skip || t[2] == skip) continue;
    const double g = cone_gamma(pts[t[0]], pts[t[2]], pts[t[1]], a);
    if (g <= floor) return g;
    worst = std::min(worst, g);
  }
  return worst;
}

// The worst Gmsh alpha of the shell's triangles.
double worst_triangle_alpha(const std::vector<kernel::Point3>& pts, const std::vector<ShellTri>& tris) {
  double worst = 1;
  for (const auto& t : tris) worst = std::min(worst, kernel::triangle_alpha_gmsh(pts[t[0]], pts[t[1]], pts[t[2]]));
  return worst;
}

// The shell vertex whose cone tiling has the best worst gamma, that gamma in `quality`;
// -1 (quality -1) when the shell is not star-shaped from any of its vertices.
int vertex_star(const std::vector<kernel::Point3>& pts, const std::vector<ShellTri>& tris, double& quality) {
  quality = -1;
  int best_v = -1;
  for (int v = 0; v < int(pts.size()); ++v) {
    const double q = cone_quality(pts, tris, pts[v], v, quality);
    if (q > quality) {
      quality = q;
      best_v = v;
    }
  }
  return best_v;
}

// The best of two interior apexes, rounded: the centroid of the vertices, then (when that
// one's worst gamma is below `good`, Parameters::cone_gamma) the centroid of the volume.
// Cones from an interior point tile a convex polyhedron whose faces hold collinear corners
// (where no vertex sees every face strictly), and any shell star-shaped from it; they reach
// every triangle, including those a vertex apex would see edge-on. Returns whether one
// beats `floor` (its gamma in `quality`, the point in `centre`).
bool centre_star(const std::vector<kernel::Point3>& pts, const std::vector<ShellTri>& tris, double floor,
                 double good, kernel::Point3& centre, double& quality) {
  double x = 0, y = 0, z = 0;
  for (const auto& p : pts) {
    x += p.x;
    y += p.y;
    z += p.z;
  }
  const double n = double(pts.size());
  const kernel::Point3 c0{x / n, y / n, z / n};
  quality = floor;
  bool found = false;
  if (const double q = cone_quality(pts, tris, c0, -1, quality); q > quality) {
    quality = q;
    centre = c0;
    found = true;
  }
  if (quality >= good) return found;
  // Volume centroid: the signed cones from c0 (any closed shell), relative to c0.
  double vol = 0, vx = 0, vy = 0, vz = 0;
  for (const auto& t : tris) {
    const kernel::Point3 &a = pts[t[0]], &b = pts[t[2]], &c = pts[t[1]];
    const double v = kernel::tetrahedron_volume_inexact(a, b, c, c0);
    vol += v;
    vx += v * (a.x + b.x + c.x - 3 * c0.x);
    vy += v * (a.y + b.y + c.y - 3 * c0.y);
    vz += v * (a.z + b.z + c.z - 3 * c0.z);
  }
  if (!(vol > 0)) return found;
  const kernel::Point3 c1{c0.x + vx / (4 * vol), c0.y + vy / (4 * vol), c0.z + vz / (4 * vol)};
  if (const double q = cone_quality(pts, tris, c1, -1, quality); q > quality) {
    quality = q;
    centre = c1;
    found = true;
  }
  return found;
}

struct SurfaceEdges {
  std::vector<Tri> triangles;
  std::unordered_map<EdgeKey, int> edge_uses;
};

}  // namespace

TwoScaleResult build_two_scale_mesh(const Mesh& coarse, const FractureList& list,
                                    const Parameters& options) {
  TwoScaleResult result;
  TwoScaleStats& st = result.stats;
  auto progress = [&](const std::string& s) {
    if (options.progress) options.progress(s);
  };

  // --- skeleton mesh and polyhedral volumes (thesis 3.1) ------------------------------
  auto t0 = Clock::now();
  progress("skeleton");
  SkeletonMesh sk = SkeletonMesh::from_coarse_mesh(coarse);
  st.seconds_skeleton = seconds_since(t0);
  st.coarse_elements = sk.coarse_count();
  st.coarse_nodes = sk.node_count();

  // --- fractures, one at a time --------------------------------------------------------
  t0 = Clock::now();
  std::vector<Fracture> fractures;
  fractures.reserve(list.fractures.size());
  std::size_t count = 0;
  for (const FractureSpec& spec : list.fractures) {
    const auto tf = Clock::now();
    // The reader's polygon, validated with the user's planarity tolerance; never rebuilt.
    fractures.emplace_back(validated_polygon(spec));
    Fracture& f = fractures.back();
    f.index = spec.index;
    f.material_id = spec.material_id;
    f.limit = spec.limit;
    insert_fracture(sk, f, options);
    for (auto& w : f.warnings) st.warnings.push_back(w);
    FractureStats fs;
    fs.index = f.index;
    fs.limit = limit_name(f.limit);
    fs.seconds = seconds_since(tf);
    fs.straddling_ribs = f.straddling_ribs;
    fs.in_bounds_ribs = f.in_bounds_ribs;
    fs.no_rib_crossing = f.no_rib_crossing;
    fs.cut_polyhedra = f.cut_polyhedra;
    fs.split_ribs = f.split_ribs;
    fs.snapped_points = f.snapped_points;
    fs.angle_snaps = f.angle_snaps;
    fs.refined_faces = f.refined_faces;
    fs.sub_polygons = f.sub_polygons;
    fs.collapsed_sub_polygons = f.collapsed_sub_polygons;
    fs.incorporated_faces = f.incorporated_faces;
    fs.new_triangles = f.new_triangles;
    fs.retried_polyhedra = f.retried_polyhedra;
    fs.retried_for_angle = f.retried_for_angle;
    st.fractures.push_back(fs);
    ++count;
    progress("fracture " + std::to_string(count) + "/" + std::to_string(list.fractures.size()) + " (index " +
             std::to_string(f.index) + ")");
  }
  st.seconds_fractures = seconds_since(t0);
#if defined(DFNKIT_CHECKS)
  {
    std::string why;
    if (!sk.is_valid(&why)) throw kernel::AssertionError("skeleton mesh invalid after fracture insertion: " + why);
  }
#endif

  // Fracture surfaces as triangles (youngest faces, quadrilaterals split by the id rule).
  std::vector<SurfaceEdges> surfaces(fractures.size());
  {
    std::vector<Index> leaves;
    for (std::size_t i = 0; i < fractures.size(); ++i) {
      leaves.clear();
      for (Index g : fractures[i].surface) sk.youngest_faces(g, leaves);
      std::sort(leaves.begin(), leaves.end());
      leaves.erase(std::unique(leaves.begin(), leaves.end()), leaves.end());
      for (Index g : leaves) face_triangles(sk.face(g), surfaces[i].triangles);
      for (const Tri& t : surfaces[i].triangles)
        for (int k = 0; k < 3; ++k) ++surfaces[i].edge_uses[edge_key(t[k], t[(k + 1) % 3])];
    }
  }

  // --- fracture-fracture intersections (thesis 3.5) -----------------------------------
  t0 = Clock::now();
  progress("intersections");
  struct Path {
    std::size_t i, j;
    std::vector<std::array<Index, 2>> edges;
  };
  std::vector<Path> paths;
  // Edges on two or more surfaces, by pair of fractures: one sort of all surface edges.
  std::map<std::pair<std::size_t, std::size_t>, std::vector<EdgeKey>> shared_edges;
  {
    std::vector<std::pair<EdgeKey, std::size_t>> all;
    for (std::size_t i = 0; i < fractures.size(); ++i)
      for (const auto& [key, uses] : surfaces[i].edge_uses) all.push_back({key, i});
    std::sort(all.begin(), all.end());
    for (std::size_t a = 0; a < all.size();) {
      std::size_t b = a;
      while (b < all.size() && all[b].first == all[a].first) ++b;
      for (std::size_t x = a; x < b; ++x)
        for (std::size_t y = x + 1; y < b; ++y) shared_edges[{all[x].second, all[y].second}].push_back(all[a].first);
      a = b;
    }
  }
  // Bounding boxes, to skip pairs that are obviously apart before the exact contact test,
  // with a margin of 2 TolDist and contact_box_margin of the diameter.
  std::vector<std::array<double, 6>> bbox(fractures.size());
  for (std::size_t i = 0; i < fractures.size(); ++i) {
    auto& b = bbox[i];
    b = {1e300, 1e300, 1e300, -1e300, -1e300, -1e300};
    for (const auto& p : fractures[i].polygon.corners()) {
      b[0] = std::min(b[0], p.x), b[1] = std::min(b[1], p.y), b[2] = std::min(b[2], p.z);
      b[3] = std::max(b[3], p.x), b[4] = std::max(b[4], p.y), b[5] = std::max(b[5], p.z);
    }
    const double diameter = std::max({b[3] - b[0], b[4] - b[1], b[5] - b[2]});
    const double margin = 2 * options.tol_dist + options.contact_box_margin * diameter;
    for (int k = 0; k < 3; ++k) b[k] -= margin, b[k + 3] += margin;
  }
  auto boxes_apart = [&](std::size_t i, std::size_t j) {
    for (int k = 0; k < 3; ++k)
      if (bbox[i][k + 3] < bbox[j][k] || bbox[j][k + 3] < bbox[i][k]) return true;
    return false;
  };
  for (std::size_t i = 0; i < fractures.size(); ++i) {
    for (std::size_t j = i + 1; j < fractures.size(); ++j) {
      if (surfaces[i].triangles.empty() || surfaces[j].triangles.empty()) continue;
      if (boxes_apart(i, j)) continue;
      const auto contact = kernel::find_polygon_contact(fractures[i].polygon, fractures[j].polygon, options.tol_dist);
      if (contact.kind == kernel::ContactKind::Apart) continue;
      IntersectionStats is;
      is.i = std::min(fractures[i].index, fractures[j].index);
      is.j = std::max(fractures[i].index, fractures[j].index);
      is.contact = contact.kind == kernel::ContactKind::Intersecting ? "intersecting" : "within tolerance";
      is.distance = contact.closest.distance;
      // The segment to approximate: the exact intersection, or the contact within tolerance.
      kernel::Point3 a{}, b{};
      bool have = false;
      if (contact.kind == kernel::ContactKind::Intersecting) {
        if (contact.intersection.shape == kernel::OverlapShape::Segment) {
          a = contact.intersection.ends[0].rounded;
          b = contact.intersection.ends[1].rounded;
          have = true;
        } else if (contact.contact.source == kernel::ContactSource::EdgeOnFace && !(contact.contact.a == contact.contact.b)) {
          a = contact.contact.a;
          b = contact.contact.b;
          have = true;
        } else if (contact.intersection.shape == kernel::OverlapShape::Polygon) {
          is.problem = "coplanar overlap: no intersection line";
        } else {
          is.problem = "the fractures touch at a point";
        }
      } else if (!(contact.contact.a == contact.contact.b)) {
        a = contact.contact.a;
        b = contact.contact.b;
        have = true;
      } else {
        is.problem = "the fractures come within tolerance at a point only";
      }
      if (have) {
        // Edges shared by both surfaces: a weighted graph, then Dijkstra between the
        // graph nodes nearest to the segment's ends.
        std::vector<std::array<Index, 2>> shared;
        if (const auto it = shared_edges.find({i, j}); it != shared_edges.end())
          for (EdgeKey key : it->second) shared.push_back({Index(key >> 32), Index(key & 0xffffffffu)});
        std::sort(shared.begin(), shared.end());
        if (shared.empty()) {
          is.problem = "the two surfaces share no edge";
        } else {
          std::vector<Index> verts;
          for (auto& e : shared) {
            verts.push_back(e[0]);
            verts.push_back(e[1]);
          }
          std::sort(verts.begin(), verts.end());
          verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
          auto local = [&](Index n) { return int(std::lower_bound(verts.begin(), verts.end(), n) - verts.begin()); };
          using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS, boost::no_property,
                                              boost::property<boost::edge_weight_t, double>>;
          Graph g(verts.size());
          for (auto& e : shared)
            boost::add_edge(local(e[0]), local(e[1]), kernel::distance_inexact(sk.node(e[0]), sk.node(e[1])), g);
          auto nearest = [&](const kernel::Point3& p, int skip = -1) {
            int best = 0;
            double bd = std::numeric_limits<double>::infinity();
            for (int v = 0; v < int(verts.size()); ++v) {
              if (v == skip) continue;
              const double d = kernel::distance_inexact(sk.node(verts[v]), p);
              if (d < bd) {
                bd = d;
                best = v;
              }
            }
            return best;
          };
          const int s = nearest(a);
          int e = nearest(b);
          // An intersection shorter than the edges around it: both ends are nearest to one
          // node. Approximate it by the path to the next nearest node to its far end.
          if (s == e && verts.size() >= 2) {
            e = nearest(b, s);
            st.warnings.push_back("intersection " + std::to_string(is.i) + "-" + std::to_string(is.j) +
                                  ": shorter than the mesh edges around it; approximated by the shared edges "
                                  "nearest to it");
          }
          std::vector<int> pred(verts.size());
          std::vector<double> dist(verts.size());
          boost::dijkstra_shortest_paths(g, s, boost::predecessor_map(pred.data()).distance_map(dist.data()));
          if (s == e) {
            is.problem = "both ends of the intersection are nearest to one node";
          } else if (pred[e] == e) {
            is.problem = "the shared edges do not connect the intersection's ends";
          } else {
            Path path{i, j, {}};
            for (int v = e; v != s; v = pred[v]) path.edges.push_back({verts[pred[v]], verts[v]});
            std::reverse(path.edges.begin(), path.edges.end());
            is.edges = path.edges.size();
            paths.push_back(std::move(path));
          }
        }
      }
      if (!is.problem.empty())
        st.warnings.push_back("intersection " + std::to_string(is.i) + "-" + std::to_string(is.j) + ": " + is.problem);
      st.intersections.push_back(is);
    }
  }
  st.seconds_intersections = seconds_since(t0);

  // --- volume mesh (thesis 3.7) ---------------------------------------------------------
  t0 = Clock::now();
  progress("volumes");
  Mesh& out = result.mesh;
  out.nodes = sk.nodes();
  std::vector<std::array<std::int64_t, 4>> tets;
  std::vector<std::int64_t> tet_coarse;
  // Sized once: growing vectors of millions of entries costs copies and fresh pages.
  tets.reserve(6 * sk.coarse_count() + 64);
  tet_coarse.reserve(6 * sk.coarse_count() + 64);
  {
    TetSplitOutput split;
    std::vector<std::int64_t> ids;
    std::vector<kernel::Point3> corners;
    std::vector<OrientedFace> shell;
    std::vector<Tri> tris;
    std::unordered_map<Index, std::int32_t> local;
    tetgen::TetrahedralizeOptions topt;
    topt.quality = options.quality;
    for (Index p = 0; p < Index(sk.polyhedron_count()); ++p) {
      const Polyhedron& ph = sk.polyhedron(p);
      if (!ph.alive) continue;
      ++st.polyhedra;
      if (!ph.convex) ++st.non_convex_polyhedra;
      if (untouched(sk, p)) {
        const CoarseElement& el = sk.coarse(ph.coarse);
        const int n = cell_node_count(el.topology);
        ids.assign(el.nodes.begin(), el.nodes.begin() + n);
        corners.clear();
        for (int k = 0; k < n; ++k) corners.push_back(sk.node(el.nodes[k]));
        split_cell_into_tetrahedra(el.topology, ids, corners, split);
        std::int64_t centre = -1;
        if (split.uses_centre) {
          centre = std::int64_t(out.nodes.size());
          out.nodes.push_back(split.centre);
        }
        for (int t = 0; t < split.tet_count; ++t) {
          std::array<std::int64_t, 4> tet;
          for (int k = 0; k < 4; ++k) tet[k] = split.tets[t][k] == n ? centre : ids[split.tets[t][k]];
          tets.push_back(tet);
          tet_coarse.push_back(ph.coarse);
        }
        ++st.untouched_elements;
        continue;
      }
      outward_shell_triangles(sk, p, shell, tris);
      tetgen::Shell ts;
      local.clear();
      for (Tri& t : tris) {
        std::array<std::int32_t, 3> lt;
        for (int k = 0; k < 3; ++k) {
          auto [it, inserted] = local.try_emplace(t[k], std::int32_t(ts.points.size()));
          if (inserted) ts.points.push_back(sk.node(t[k]));
          lt[k] = it->second;
        }
        ts.triangles.push_back(lt);
      }
      std::vector<Index> global(ts.points.size());
      for (const auto& [g, l] : local) global[l] = g;
      // Cone tilings first (no new point, or one interior point): the best vertex apex,
      // else the best interior apex, ranked by their worst gamma (see cone_quality). A
      // tiling below cone_gamma and below cone_ratio times the shell's worst triangle
      // quality (which bounds every tiling's) is compared with TetGen's mesh of the shell
      // (interior points only), and the better worst gamma wins; a shell that no cone
      // tiles goes to TetGen alone.
      double vertex_q = -1, centre_q = -1, cone_q = -1;  // -1: no such tiling
      int apex = -1;
      kernel::Point3 centre;
      bool use_centre = false;
      bool use_tetgen = true;
      if (!options.quality) {
        apex = vertex_star(ts.points, ts.triangles, vertex_q);
        if (vertex_q < options.cone_gamma)
          use_centre = centre_star(ts.points, ts.triangles, vertex_q, options.cone_gamma, centre, centre_q);
        cone_q = std::max(vertex_q, centre_q);
        use_tetgen = cone_q < 0 || (cone_q < options.cone_gamma &&
                                    cone_q < options.cone_ratio * worst_triangle_alpha(ts.points, ts.triangles));
      }
      tetgen::TetMesh tm;
      if (use_tetgen) {
        try {
          tm = tetgen::tetrahedralize_shell(ts, topt);
        } catch (const kernel::Error& e) {
          if (cone_q >= 0) {
            use_tetgen = false;
          } else {
            // Name the fracture that made this polyhedron: its snapping is what folded the shell.
            throw kernel::InputError("volume mesh of a polyhedron in coarse element " + std::to_string(ph.coarse) +
                                     (ph.fracture >= 0 ? ", made by fracture " + std::to_string(ph.fracture) +
                                                             " (snapping folded its shell; lower TolDist or TolAngle),"
                                                       : std::string(",")) +
                                     " failed: " + e.what());
          }
        }
        if (use_tetgen && cone_q >= 0) {
          double tetgen_q = 1;
          for (const auto& t : tm.tets)
            tetgen_q = std::min(tetgen_q, kernel::tetrahedron_gamma_gmsh(tm.points[t[0]], tm.points[t[1]],
                                                                         tm.points[t[2]], tm.points[t[3]]));
          use_tetgen = tetgen_q > cone_q;
        }
      }
      if (!use_tetgen) {
        Index c = -1;
        if (use_centre) {
          c = Index(out.nodes.size());
          out.nodes.push_back(centre);
          ++st.centre_star_polyhedra;
        } else {
          ++st.star_polyhedra;
        }
        for (const auto& t : ts.triangles) {
          if (!use_centre && (t[0] == apex || t[1] == apex || t[2] == apex)) continue;
          tets.push_back({global[t[0]], global[t[2]], global[t[1]], use_centre ? c : global[apex]});
          tet_coarse.push_back(ph.coarse);
        }
        continue;
      }
      ++st.tetgen_polyhedra;
      std::vector<std::int64_t> map(tm.points.size());
      for (std::size_t k = 0; k < tm.points.size(); ++k) {
        if (std::int32_t(k) < tm.shell_point_count) {
          map[k] = global[k];
        } else {
          map[k] = std::int64_t(out.nodes.size());
          out.nodes.push_back(tm.points[k]);
          ++st.steiner_points;
        }
      }
      for (const auto& t : tm.tets) {
        tets.push_back({map[t[0]], map[t[1]], map[t[2]], map[t[3]]});
        tet_coarse.push_back(ph.coarse);
      }
    }
  }
  st.seconds_volumes = seconds_since(t0);

  // --- output groups (docs/mesher.md, output groups) -------------------------------------------------------
  t0 = Clock::now();
  progress("output");
  const bool dfnmesh = options.names == OutputNames::Dfnmesh;
  // Used (dim, tag) pairs, to keep every group's tag unique.
  std::map<std::pair<int, int>, std::string> groups;
  auto fresh_tag = [&](int dim, int from) {
    int t = std::max(from, 1);
    while (groups.count({dim, t})) ++t;
    return t;
  };
  // 3D: the coarse mesh's volume groups, else "matrix"; dfnmesh: one group c<k> per element.
  std::map<int, std::string> coarse_names;
  for (const auto& g : coarse.physical_groups)
    if (g.dim == 3) coarse_names[g.tag] = g.name;
  {
    std::size_t tri_cells = 0;
    for (const auto& sf : surfaces) tri_cells += sf.triangles.size() + sf.edge_uses.size();
    const std::size_t cells = tets.size() + tri_cells + 2 * sk.face_count();
    out.cell_types.reserve(cells);
    out.cell_offsets.reserve(cells + 1);
    out.cell_physical.reserve(cells);
    out.cell_entity.reserve(cells);
    out.cell_coarse_id.reserve(cells);
    out.cell_nodes.reserve(4 * tets.size() + 3 * (tri_cells + 2 * sk.face_count()));
  }
  for (std::size_t t = 0; t < tets.size(); ++t) {
    const Index c = Index(tet_coarse[t]);
    int phys = dfnmesh ? c + 1 : sk.coarse(c).physical;
    if (!dfnmesh && phys <= 0) phys = 1;
    out.add_cell(CellType::Tetrahedron, tets[t].data(), phys, c + 1, -1, c);
  }
  if (dfnmesh) {
    for (Index c = 0; c < Index(sk.coarse_count()); ++c) groups[{3, c + 1}] = coarse_element_name(c);
  } else {
    std::set<int> used;
    for (Index c = 0; c < Index(sk.coarse_count()); ++c) used.insert(sk.coarse(c).physical <= 0 ? 1 : sk.coarse(c).physical);
    for (int tag : used) groups[{3, tag}] = coarse_names.count(tag) ? coarse_names[tag] : volume_group_name(tag);
  }
  // 2D coarse boundary groups keep their tags; claim them first.
  std::map<int, std::string> boundary_names;
  for (const auto& g : coarse.physical_groups)
    if (g.dim == 2) boundary_names[g.tag] = g.name;
  std::vector<Tri> tris;
  std::map<int, std::vector<Tri>> boundary;  // by tag, 0 = none
  std::vector<Tri> skeleton_tris;
  skeleton_tris.reserve(2 * sk.face_count());
  for (Index f = 0; f < Index(sk.face_count()); ++f) {
    const Face& fc = sk.face(f);
    if (!fc.is_youngest()) continue;
    if (sk.is_domain_boundary(f)) {
      tris.clear();
      face_triangles(fc, tris);
      auto& v = boundary[fc.boundary_physical];
      v.insert(v.end(), tris.begin(), tris.end());
    } else if (sk.is_coarse_skeleton(f)) {
      face_triangles(fc, skeleton_tris);
    }
  }
  for (auto& [tag, v] : boundary)
    if (tag > 0) groups[{2, tag}] = boundary_names.count(tag) ? boundary_names[tag] : "boundary_" + std::to_string(tag);
  // Fracture surfaces: MaterialID when free, else a fresh tag.
  std::vector<int> fracture_tag(fractures.size());
  for (std::size_t i = 0; i < fractures.size(); ++i) {
    int tag = fractures[i].material_id;
    if (groups.count({2, tag})) {
      const int t2 = fresh_tag(2, tag);
      st.warnings.push_back("fracture " + std::to_string(fractures[i].index) + ": MaterialID " + std::to_string(tag) +
                            " is taken by another group; its surface is tagged " + std::to_string(t2));
      tag = t2;
    }
    fracture_tag[i] = tag;
    groups[{2, tag}] = fracture_surface_name(fractures[i].index, options.names);
  }
  int entity2 = 1;
  for (std::size_t i = 0; i < fractures.size(); ++i) {
    for (const Tri& t : surfaces[i].triangles) {
      const std::int64_t n[3] = {t[0], t[1], t[2]};
      out.add_cell(CellType::Triangle, n, fracture_tag[i], entity2);
    }
    st.fracture_triangles += surfaces[i].triangles.size();
    st.fractures[i].surface_triangles = surfaces[i].triangles.size();
    ++entity2;
  }
  for (auto& [tag, v] : boundary) {
    int t = tag;
    if (t == 0) {
      t = fresh_tag(2, 1);
      groups[{2, t}] = kDomainBoundaryGroup;
    }
    for (const Tri& tr : v) {
      const std::int64_t n[3] = {tr[0], tr[1], tr[2]};
      out.add_cell(CellType::Triangle, n, t, entity2);
    }
    st.domain_boundary_triangles += v.size();
    ++entity2;
  }
  {
    const int t = fresh_tag(2, 1);
    groups[{2, t}] = kSkeletonGroup;
    for (const Tri& tr : skeleton_tris) {
      const std::int64_t n[3] = {tr[0], tr[1], tr[2]};
      out.add_cell(CellType::Triangle, n, t, entity2);
    }
    st.skeleton_triangles = skeleton_tris.size();
    ++entity2;
  }
  // 1D: fracture boundaries (edges of one surface triangle) and intersections.
  int entity1 = 1;
  for (std::size_t i = 0; i < fractures.size(); ++i) {
    if (surfaces[i].triangles.empty()) continue;
    const int t = fresh_tag(1, 1);
    groups[{1, t}] = fracture_boundary_name(fractures[i].index, options.names);
    std::vector<EdgeKey> keys;
    for (const auto& [key, uses] : surfaces[i].edge_uses)
      if (uses == 1) keys.push_back(key);
    std::sort(keys.begin(), keys.end());
    for (EdgeKey k : keys) {
      const std::int64_t n[2] = {std::int64_t(k >> 32), std::int64_t(k & 0xffffffffu)};
      out.add_cell(CellType::Line, n, t, entity1);
    }
    st.boundary_edges += keys.size();
    st.fractures[i].boundary_edges = keys.size();
    ++entity1;
  }
  for (const Path& path : paths) {
    const int a = std::min(fractures[path.i].index, fractures[path.j].index);
    const int b = std::max(fractures[path.i].index, fractures[path.j].index);
    const int t = fresh_tag(1, 1);
    groups[{1, t}] = intersection_name(a, b, options.names);
    for (const auto& e : path.edges) {
      const std::int64_t n[2] = {e[0], e[1]};
      out.add_cell(CellType::Line, n, t, entity1);
    }
    st.intersection_edges += path.edges.size();
    ++entity1;
  }
  for (const auto& [key, name] : groups) out.physical_groups.push_back({key.first, key.second, name});

  // Quality of the fine mesh (Gmsh's gamma, as the thesis' tables).
  kernel::QualityHistogram hist;
  for (const auto& t : tets)
    hist.add(kernel::tetrahedron_gamma_gmsh(out.nodes[t[0]], out.nodes[t[1]], out.nodes[t[2]], out.nodes[t[3]]));
  st.gamma_min = hist.min();
  st.gamma_mean = hist.mean();
  for (int k = 0; k < 20; ++k) st.gamma_histogram[k] = hist.bin(k);
  st.nodes = out.nodes.size();
  st.tetrahedra = tets.size();
  st.seconds_output = seconds_since(t0);
  return result;
}

std::string stats_to_json(const TwoScaleStats& s) {
  std::ostringstream o;
  o.precision(17);
  auto esc = [](const std::string& x) {
    std::string r;
    for (char c : x) {
      if (c == '"' || c == '\\') r += '\\';
      if (static_cast<unsigned char>(c) < 0x20) { r += ' '; continue; }
      r += c;
    }
    return r;
  };
  o << "{\n  \"seconds\": {\"skeleton\": " << s.seconds_skeleton << ", \"fractures\": " << s.seconds_fractures
    << ", \"intersections\": " << s.seconds_intersections << ", \"volumes\": " << s.seconds_volumes
    << ", \"output\": " << s.seconds_output << "},\n";
  o << "  \"coarse\": {\"elements\": " << s.coarse_elements << ", \"nodes\": " << s.coarse_nodes << "},\n";
  o << "  \"polyhedra\": {\"final\": " << s.polyhedra << ", \"untouched_elements\": " << s.untouched_elements
    << ", \"vertex_stars\": " << s.star_polyhedra << ", \"centre_stars\": " << s.centre_star_polyhedra << ", \"meshed_by_tetgen\": " << s.tetgen_polyhedra << ", \"steiner_points\": " << s.steiner_points
    << ", \"non_convex\": " << s.non_convex_polyhedra << "},\n";
  o << "  \"counts\": {\"nodes\": " << s.nodes << ", \"tetrahedra\": " << s.tetrahedra
    << ", \"fracture_triangles\": " << s.fracture_triangles << ", \"fracture_boundary_edges\": " << s.boundary_edges
    << ", \"intersection_edges\": " << s.intersection_edges << ", \"coarse_skeleton_triangles\": "
    << s.skeleton_triangles << ", \"domain_boundary_triangles\": " << s.domain_boundary_triangles << "},\n";
  o << "  \"quality\": {\"measure\": \"gamma (Gmsh)\", \"min\": " << s.gamma_min << ", \"mean\": " << s.gamma_mean
    << ", \"bin_width\": 0.05, \"histogram\": [";
  for (int k = 0; k < 20; ++k) o << (k ? ", " : "") << s.gamma_histogram[k];
  o << "]},\n  \"fractures\": [";
  for (std::size_t i = 0; i < s.fractures.size(); ++i) {
    const auto& f = s.fractures[i];
    o << (i ? ",\n    " : "\n    ") << "{\"index\": " << f.index << ", \"limit\": \"" << f.limit << "\", \"seconds\": "
      << f.seconds << ", \"straddling_ribs\": " << f.straddling_ribs << ", \"in_bounds_ribs\": " << f.in_bounds_ribs
      << ", \"no_rib_crossing\": " << (f.no_rib_crossing ? "true" : "false")
      << ", \"cut_polyhedra\": " << f.cut_polyhedra << ", \"split_ribs\": " << f.split_ribs
      << ", \"snapped_points\": " << f.snapped_points << ", \"angle_snaps\": " << f.angle_snaps << ", \"refined_faces\": " << f.refined_faces
      << ", \"sub_polygons\": " << f.sub_polygons << ", \"collapsed_sub_polygons\": " << f.collapsed_sub_polygons
      << ", \"incorporated_faces\": " << f.incorporated_faces << ", \"new_triangles\": " << f.new_triangles
      << ", \"retried_polyhedra\": " << f.retried_polyhedra << ", \"retried_for_angle\": " << f.retried_for_angle
      << ", \"surface_triangles\": " << f.surface_triangles << ", \"boundary_edges\": " << f.boundary_edges << "}";
  }
  o << (s.fractures.empty() ? "" : "\n  ") << "],\n  \"intersections\": [";
  for (std::size_t i = 0; i < s.intersections.size(); ++i) {
    const auto& x = s.intersections[i];
    o << (i ? ",\n    " : "\n    ") << "{\"fractures\": [" << x.i << ", " << x.j << "], \"contact\": \"" << x.contact
      << "\", \"distance\": " << x.distance << ", \"edges\": " << x.edges << ", \"problem\": \"" << esc(x.problem)
      << "\"}";
  }
  o << (s.intersections.empty() ? "" : "\n  ") << "],\n  \"warnings\": [";
  for (std::size_t i = 0; i < s.warnings.size(); ++i) o << (i ? ", " : "") << "\"" << esc(s.warnings[i]) << "\"";
  o << "]\n}\n";
  return o.str();
}

}  // namespace dfn::mesher
