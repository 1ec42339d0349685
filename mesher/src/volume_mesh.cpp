// Thesis 3.7: the volume mesh, one alive polyhedron at a time, its shell kept. A coarse cell
// no fracture touched is split by table (tetrahedral_split.h); any other polyhedron is
// tiled by the cones from its best apex (a shell vertex, or an interior point) or meshed by
// TetGen, whichever has the better worst gamma.
#include <oneapi/tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <optional>
#include <unordered_map>

#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/orient.h"
#include "dfnkit/kernel/quality.h"
#include "dfnkit/mesher/tetrahedral_split.h"
#include "dfnkit/tetgen/tetrahedralize_shell.h"
#include "parallel.h"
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

// Buffers reused from one polyhedron to the next (one set per thread).
struct Scratch {
  TetSplitOutput split;
  std::vector<std::int64_t> ids;
  std::vector<kernel::Point3> corners;
  std::vector<OrientedFace> shell;
  std::vector<Tri> tris;
  std::unordered_map<Index, std::int32_t> local;
  std::vector<Index> global;  // shell point -> skeleton node
  std::vector<std::int64_t> map;  // TetGen point -> node
  tetgen::TetrahedralizeOptions tetgen;
};

// What one chunk of polyhedra made, in polyhedron order: its tetrahedra and their coarse
// elements, and its new nodes (centres, Steiner points), which its tetrahedra name as
// -1 - k (the chunk's k-th) until they are numbered in chunk order (append_chunks). The
// first failure stops the chunk.
struct ChunkVolumes {
  std::vector<std::array<std::int64_t, 4>> tets;
  std::vector<std::int64_t> tet_coarse;
  std::vector<kernel::Point3> nodes;
  VolumeReport report;
  std::exception_ptr failure;

  void clear() {
    tets.clear();
    tet_coarse.clear();
    nodes.clear();
    report = {};
    failure = nullptr;
  }
  std::int64_t new_node(const kernel::Point3& x) {
    nodes.push_back(x);
    return -std::int64_t(nodes.size());
  }
  void add_tet(const std::array<std::int64_t, 4>& tet, Index coarse) {
    tets.push_back(tet);
    tet_coarse.push_back(coarse);
  }
};

// An untouched coarse cell by its table, with the centre node when the table needs one.
void split_untouched(const SkeletonMesh& sk, const Polyhedron& ph, Scratch& s, ChunkVolumes& out) {
  const CoarseElement& el = sk.coarse(ph.coarse);
  const int n = cell_node_count(el.topology);
  s.ids.assign(el.nodes.begin(), el.nodes.begin() + n);
  s.corners.clear();
  for (int k = 0; k < n; ++k) s.corners.push_back(sk.node(el.nodes[k]));
  split_cell_into_tetrahedra(el.topology, s.ids, s.corners, s.split);
  const std::int64_t centre = s.split.uses_centre ? out.new_node(s.split.centre) : 0;
  for (int t = 0; t < s.split.tet_count; ++t) {
    std::array<std::int64_t, 4> tet;
    for (int k = 0; k < 4; ++k) tet[k] = s.split.tets[t][k] == n ? centre : s.ids[s.split.tets[t][k]];
    out.add_tet(tet, ph.coarse);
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
void add_cones(const Polyhedron& ph, const tetgen::Shell& ts, const ConeTiling& cones, const std::vector<Index>& global,
               ChunkVolumes& out) {
  const std::int64_t c = cones.use_centre ? out.new_node(cones.centre) : std::int64_t(global[cones.apex]);
  for (const auto& t : ts.triangles) {
    if (!cones.use_centre && (t[0] == cones.apex || t[1] == cones.apex || t[2] == cones.apex)) continue;
    out.add_tet({global[t[0]], global[t[2]], global[t[1]], c}, ph.coarse);
  }
}

// TetGen's tetrahedra, its Steiner points as new nodes (counted in the report).
void add_tetgen(const Polyhedron& ph, const tetgen::TetMesh& tm, Scratch& s, ChunkVolumes& out) {
  s.map.resize(tm.points.size());
  for (std::size_t k = 0; k < tm.points.size(); ++k) {
    if (std::int32_t(k) < tm.shell_point_count) {
      s.map[k] = s.global[k];
    } else {
      s.map[k] = out.new_node(tm.points[k]);
      ++out.report.steiner_points;
    }
  }
  for (const auto& t : tm.tets) out.add_tet({s.map[t[0]], s.map[t[1]], s.map[t[2]], s.map[t[3]]}, ph.coarse);
}

// One alive polyhedron: by table, by cones or by TetGen.
void mesh_polyhedron(const SkeletonMesh& sk, Index p, const Parameters& parameters, Scratch& s, ChunkVolumes& out) {
  const Polyhedron& ph = sk.polyhedron(p);
  VolumeReport& report = out.report;
  ++report.polyhedra;
  if (!ph.convex) ++report.non_convex_polyhedra;
  if (untouched(sk, p)) {
    split_untouched(sk, ph, s, out);
    ++report.untouched_elements;
    return;
  }
  const tetgen::Shell ts = local_shell(sk, p, s);
  const ConeTiling cones = best_cone_tiling(ts, parameters);
  if (const auto tm = tetgen_mesh(ts, cones, ph, s.tetgen)) {
    add_tetgen(ph, *tm, s, out);
    ++report.tetgen_polyhedra;
  } else {
    add_cones(ph, ts, cones, s.global, out);
    ++(cones.use_centre ? report.centre_star_polyhedra : report.star_polyhedra);
  }
}

void add_counts(VolumeReport& into, const VolumeReport& r) {
  into.polyhedra += r.polyhedra;
  into.non_convex_polyhedra += r.non_convex_polyhedra;
  into.untouched_elements += r.untouched_elements;
  into.tetgen_polyhedra += r.tetgen_polyhedra;
  into.star_polyhedra += r.star_polyhedra;
  into.centre_star_polyhedra += r.centre_star_polyhedra;
  into.steiner_points += r.steiner_points;
}

// The chunks' tetrahedra and new nodes after the state's, in chunk order: the numbering a
// run over the polyhedra in order gives. The first failed chunk's failure is rethrown.
void append_chunks(std::vector<ChunkVolumes>& chunks, std::size_t count, TwoScaleState& state, VolumeReport& report) {
  for (std::size_t k = 0; k < count; ++k)
    if (chunks[k].failure) std::rethrow_exception(chunks[k].failure);
  std::vector<std::size_t> tet_at(count + 1), node_at(count + 1);
  tet_at[0] = state.tets.size();
  node_at[0] = state.mesh.nodes.size();
  for (std::size_t k = 0; k < count; ++k) {
    tet_at[k + 1] = tet_at[k] + chunks[k].tets.size();
    node_at[k + 1] = node_at[k] + chunks[k].nodes.size();
    add_counts(report, chunks[k].report);
  }
  state.tets.resize(tet_at[count]);
  state.tet_coarse.resize(tet_at[count]);
  state.mesh.nodes.resize(node_at[count]);
  for_each_chunk(count, 1, [&](std::size_t k, std::size_t, std::size_t) {
    const ChunkVolumes& c = chunks[k];
    const std::int64_t first_node = std::int64_t(node_at[k]);
    for (std::size_t t = 0; t < c.tets.size(); ++t) {  // bounded: the chunk's tetrahedra
      std::array<std::int64_t, 4> tet = c.tets[t];
      for (auto& v : tet)
        if (v < 0) v = first_node + (-1 - v);
      state.tets[tet_at[k] + t] = tet;
    }
    std::copy(c.tet_coarse.begin(), c.tet_coarse.end(), state.tet_coarse.begin() + std::ptrdiff_t(tet_at[k]));
    std::copy(c.nodes.begin(), c.nodes.end(), state.mesh.nodes.begin() + std::ptrdiff_t(node_at[k]));
  });
}

// Polyhedra per chunk, and chunks per wave: a wave's chunks are meshed in parallel, then
// appended, so that the buffers hold one wave, not the whole mesh twice.
constexpr std::size_t kChunkPolyhedra = 512;
constexpr std::size_t kWaveChunks = 64;

}  // namespace

VolumeReport mesh_volumes(TwoScaleState& state, const Parameters& parameters) {
  VolumeReport report;
  const SkeletonMesh& sk = state.skeleton;
  state.mesh.nodes = sk.nodes();
  // Sized once: growing vectors of millions of entries costs copies and fresh pages.
  state.tets.reserve(6 * sk.coarse_count() + 64);
  state.tet_coarse.reserve(6 * sk.coarse_count() + 64);
  Scratch exemplar;
  exemplar.tetgen.quality = parameters.quality;
  tbb::enumerable_thread_specific<Scratch> scratch(exemplar);
  std::vector<ChunkVolumes> chunks(kWaveChunks);
  const std::size_t n = sk.polyhedron_count(), wave = kChunkPolyhedra * kWaveChunks;
  for (std::size_t first = 0; first < n; first += wave) {  // bounded: n / wave waves
    const std::size_t size = std::min(wave, n - first);
    for_each_chunk(size, kChunkPolyhedra, [&](std::size_t k, std::size_t begin, std::size_t end) {
      ChunkVolumes& out = chunks[k];
      out.clear();
      Scratch& s = scratch.local();
      try {
        for (std::size_t p = first + begin; p < first + end; ++p)
          if (sk.polyhedron(Index(p)).alive) mesh_polyhedron(sk, Index(p), parameters, s, out);
      } catch (...) {
        out.failure = std::current_exception();
      }
    });
    append_chunks(chunks, chunk_count(size, kChunkPolyhedra), state, report);
  }
  return report;
}

}  // namespace dfn::mesher
