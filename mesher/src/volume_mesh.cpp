// Thesis 3.7: the volume mesh, one alive polyhedron at a time, its shell kept. A coarse cell
// no fracture touched is split by table (tetrahedral_split.h); any other polyhedron is
// tiled by the cones from its best apex (a shell vertex, or an interior point) or meshed by
// TetGen, whichever has the better worst gamma.
#include <algorithm>
#include <cmath>
#include <optional>
#include <unordered_map>

#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/orient.h"
#include "dfnkit/kernel/quality.h"
#include "dfnkit/mesher/tetrahedral_split.h"
#include "dfnkit/tetgen/tetrahedralize_shell.h"
#include "two_scale_steps.h"

namespace dfn::mesher {
namespace {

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

// The best cone tiling of a shell: the best vertex apex, else the best interior apex,
// ranked by their worst gamma (see cone_quality), and whether TetGen is to be tried: when
// no cone tiles the shell, or the tiling is below cone_gamma and below cone_ratio times the
// shell's worst triangle quality (which bounds every tiling's). With Parameters::quality
// only TetGen is used.
struct ConeTiling {
  double quality = -1;  // worst gamma; -1: no tiling
  int apex = -1;        // the shell vertex apex, when not use_centre
  bool use_centre = false;
  kernel::Point3 centre;
  bool try_tetgen = true;
};

ConeTiling best_cone_tiling(const tetgen::Shell& ts, const Parameters& parameters) {
  ConeTiling c;
  if (parameters.quality) return c;
  double vertex_q = -1, centre_q = -1;
  c.apex = vertex_star(ts.points, ts.triangles, vertex_q);
  if (vertex_q < parameters.cone_gamma)
    c.use_centre = centre_star(ts.points, ts.triangles, vertex_q, parameters.cone_gamma, c.centre, centre_q);
  c.quality = std::max(vertex_q, centre_q);
  c.try_tetgen = c.quality < 0 || (c.quality < parameters.cone_gamma &&
                                   c.quality < parameters.cone_ratio * worst_triangle_alpha(ts.points, ts.triangles));
  return c;
}

// TetGen's mesh of the shell, and when TetGen fails (some near-degenerate shells stop it on
// an internal assertion), its mesh of the same shell with the points in reverse order: the
// order of insertion decides which degenerate configurations it meets. Defects of the shell
// itself (ShellError) fail at once. The result lists the shell's points in their order.
tetgen::TetMesh tetrahedralize_either_order(const tetgen::Shell& ts, const tetgen::TetrahedralizeOptions& options) {
  try {
    return tetgen::tetrahedralize_shell(ts, options);
  } catch (const tetgen::ShellError&) {
    throw;
  } catch (const kernel::Error&) {
    const std::int32_t n = std::int32_t(ts.points.size());
    tetgen::Shell reversed;
    reversed.points.assign(ts.points.rbegin(), ts.points.rend());
    for (const auto& t : ts.triangles) reversed.triangles.push_back({n - 1 - t[0], n - 1 - t[1], n - 1 - t[2]});
    tetgen::TetMesh tm = tetgen::tetrahedralize_shell(reversed, options);
    std::reverse(tm.points.begin(), tm.points.begin() + n);
    for (auto& t : tm.tets)
      for (auto& k : t)
        if (k < n) k = n - 1 - k;
    return tm;
  }
}

// TetGen's mesh of the shell (interior points only) when it is to be used: tried as the
// cones say, kept when it has the better worst gamma or when there are no cones. A shell
// that neither tiles is an input error naming the fracture that made the polyhedron.
std::optional<tetgen::TetMesh> tetgen_mesh(const tetgen::Shell& ts, const ConeTiling& cones, const Polyhedron& ph,
                                           const tetgen::TetrahedralizeOptions& options) {
  if (!cones.try_tetgen) return std::nullopt;
  tetgen::TetMesh tm;
  try {
    tm = tetrahedralize_either_order(ts, options);
  } catch (const kernel::Error& e) {
    if (cones.quality >= 0) return std::nullopt;
    // Name the fracture that made this polyhedron: its snapping is what folded the shell.
    throw kernel::InputError("volume mesh of a polyhedron in coarse element " + std::to_string(ph.coarse) +
                             (ph.fracture >= 0 ? ", made by fracture " + std::to_string(ph.fracture) +
                                                     " (snapping folded its shell; lower TolDist or TolAngle),"
                                               : std::string(",")) +
                             " failed: " + e.what());
  }
  if (cones.quality >= 0) {
    double tetgen_q = 1;
    for (const auto& t : tm.tets)
      tetgen_q = std::min(tetgen_q, kernel::tetrahedron_gamma_gmsh(tm.points[t[0]], tm.points[t[1]], tm.points[t[2]],
                                                                   tm.points[t[3]]));
    if (!(tetgen_q > cones.quality)) return std::nullopt;
  }
  return tm;
}

// Buffers reused from one polyhedron to the next.
struct Scratch {
  TetSplitOutput split;
  std::vector<std::int64_t> ids;
  std::vector<kernel::Point3> corners;
  std::vector<OrientedFace> shell;
  std::vector<Tri> tris;
  std::unordered_map<Index, std::int32_t> local;
  std::vector<Index> global;  // shell point -> skeleton node
  tetgen::TetrahedralizeOptions tetgen;
};

void add_tet(TwoScaleState& state, const std::array<std::int64_t, 4>& tet, Index coarse) {
  state.tets.push_back(tet);
  state.tet_coarse.push_back(coarse);
}

// An untouched coarse cell by its table, with the centre node when the table needs one.
void split_untouched(TwoScaleState& state, const Polyhedron& ph, Scratch& s) {
  const CoarseElement& el = state.skeleton.coarse(ph.coarse);
  const int n = cell_node_count(el.topology);
  s.ids.assign(el.nodes.begin(), el.nodes.begin() + n);
  s.corners.clear();
  for (int k = 0; k < n; ++k) s.corners.push_back(state.skeleton.node(el.nodes[k]));
  split_cell_into_tetrahedra(el.topology, s.ids, s.corners, s.split);
  std::int64_t centre = -1;
  if (s.split.uses_centre) {
    centre = std::int64_t(state.mesh.nodes.size());
    state.mesh.nodes.push_back(s.split.centre);
  }
  for (int t = 0; t < s.split.tet_count; ++t) {
    std::array<std::int64_t, 4> tet;
    for (int k = 0; k < 4; ++k) tet[k] = s.split.tets[t][k] == n ? centre : s.ids[s.split.tets[t][k]];
    add_tet(state, tet, ph.coarse);
  }
}

// Polyhedron p's outward shell with local point numbers (s.global maps them back).
tetgen::Shell local_shell(const SkeletonMesh& sk, Index p, Scratch& s) {
  outward_shell_triangles(sk, p, s.shell, s.tris);
  tetgen::Shell ts;
  s.local.clear();
  for (Tri& t : s.tris) {
    std::array<std::int32_t, 3> lt;
    for (int k = 0; k < 3; ++k) {
      auto [it, inserted] = s.local.try_emplace(t[k], std::int32_t(ts.points.size()));
      if (inserted) ts.points.push_back(sk.node(t[k]));
      lt[k] = it->second;
    }
    ts.triangles.push_back(lt);
  }
  s.global.assign(ts.points.size(), 0);
  for (const auto& [g, l] : s.local) s.global[l] = g;
  return ts;
}

// The cones of the tiling, to a new node at its centre or to its shell vertex apex.
void add_cones(TwoScaleState& state, const Polyhedron& ph, const tetgen::Shell& ts, const ConeTiling& cones,
               const std::vector<Index>& global) {
  Index c = -1;
  if (cones.use_centre) {
    c = Index(state.mesh.nodes.size());
    state.mesh.nodes.push_back(cones.centre);
  }
  for (const auto& t : ts.triangles) {
    if (!cones.use_centre && (t[0] == cones.apex || t[1] == cones.apex || t[2] == cones.apex)) continue;
    add_tet(state, {global[t[0]], global[t[2]], global[t[1]], cones.use_centre ? c : global[cones.apex]}, ph.coarse);
  }
}

// TetGen's tetrahedra, its Steiner points as new nodes (counted in the report).
void add_tetgen(TwoScaleState& state, const Polyhedron& ph, const tetgen::TetMesh& tm, const std::vector<Index>& global,
                VolumeReport& report) {
  std::vector<std::int64_t> map(tm.points.size());
  for (std::size_t k = 0; k < tm.points.size(); ++k) {
    if (std::int32_t(k) < tm.shell_point_count) {
      map[k] = global[k];
    } else {
      map[k] = std::int64_t(state.mesh.nodes.size());
      state.mesh.nodes.push_back(tm.points[k]);
      ++report.steiner_points;
    }
  }
  for (const auto& t : tm.tets) add_tet(state, {map[t[0]], map[t[1]], map[t[2]], map[t[3]]}, ph.coarse);
}

}  // namespace

VolumeReport mesh_volumes(TwoScaleState& state, const Parameters& parameters) {
  VolumeReport report;
  const SkeletonMesh& sk = state.skeleton;
  state.mesh.nodes = sk.nodes();
  // Sized once: growing vectors of millions of entries costs copies and fresh pages.
  state.tets.reserve(6 * sk.coarse_count() + 64);
  state.tet_coarse.reserve(6 * sk.coarse_count() + 64);
  Scratch s;
  s.tetgen.quality = parameters.quality;
  for (Index p = 0; p < Index(sk.polyhedron_count()); ++p) {
    const Polyhedron& ph = sk.polyhedron(p);
    if (!ph.alive) continue;
    ++report.polyhedra;
    if (!ph.convex) ++report.non_convex_polyhedra;
    if (untouched(sk, p)) {
      split_untouched(state, ph, s);
      ++report.untouched_elements;
      continue;
    }
    const tetgen::Shell ts = local_shell(sk, p, s);
    const ConeTiling cones = best_cone_tiling(ts, parameters);
    if (const auto tm = tetgen_mesh(ts, cones, ph, s.tetgen)) {
      add_tetgen(state, ph, *tm, s.global, report);
      ++report.tetgen_polyhedra;
    } else {
      add_cones(state, ph, ts, cones, s.global);
      ++(cones.use_centre ? report.centre_star_polyhedra : report.star_polyhedra);
    }
  }
  return report;
}

}  // namespace dfn::mesher
