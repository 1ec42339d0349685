// The quality of the fine mesh (Gmsh's gamma, as the thesis' tables) and the stats as JSON.
#include <algorithm>

#include "dfnkit/kernel/quality.h"
#include "dfnkit/mesher/stats_json.h"
#include "parallel.h"
#include "two_scale_steps.h"

namespace dfn::mesher {

namespace {

// The measures of one chunk of tetrahedra.
struct ChunkQuality {
  kernel::QualityHistogram gamma, gamma_at_fractures, gamma_elsewhere, sicn, sicn_at_fractures, sicn_elsewhere;
};

// Tetrahedra per chunk of measure_quality: the histograms' sums are rounded chunk by chunk,
// then chunk after chunk, whatever the thread count.
constexpr std::size_t kQualityChunk = 1 << 14;

void measure_chunk(const TwoScaleState& state, const std::vector<char>& on_fracture, std::size_t begin,
                   std::size_t end, ChunkQuality& q) {
  const auto& nodes = state.mesh.nodes;
  for (std::size_t k = begin; k < end; ++k) {
    const auto& t = state.tets[k];
    const auto& a = nodes[t[0]];
    const auto& b = nodes[t[1]];
    const auto& c = nodes[t[2]];
    const auto& d = nodes[t[3]];
    const double gamma = kernel::tetrahedron_gamma_gmsh(a, b, c, d), sicn = kernel::tetrahedron_sicn_gmsh(a, b, c, d);
    q.gamma.add(gamma);
    q.sicn.add_signed(sicn);
    const bool touches = on_fracture[t[0]] || on_fracture[t[1]] || on_fracture[t[2]] || on_fracture[t[3]];
    (touches ? q.gamma_at_fractures : q.gamma_elsewhere).add(gamma);
    (touches ? q.sicn_at_fractures : q.sicn_elsewhere).add_signed(sicn);
  }
}

}  // namespace

QualityReport measure_quality(const TwoScaleState& state) {
  std::vector<char> on_fracture(state.mesh.nodes.size(), 0);
  for (const FractureSurface& s : state.surfaces)
    for (const Tri& t : s.triangles)
      for (Index v : t) on_fracture[std::size_t(v)] = 1;
  std::vector<ChunkQuality> chunks(chunk_count(state.tets.size(), kQualityChunk));
  for_each_chunk(state.tets.size(), kQualityChunk, [&](std::size_t k, std::size_t begin, std::size_t end) {
    measure_chunk(state, on_fracture, begin, end, chunks[k]);
  });
  ChunkQuality all;
  for (const ChunkQuality& q : chunks) {  // in chunk order: the same sums for any thread count
    all.gamma.merge(q.gamma);
    all.gamma_at_fractures.merge(q.gamma_at_fractures);
    all.gamma_elsewhere.merge(q.gamma_elsewhere);
    all.sicn.merge(q.sicn);
    all.sicn_at_fractures.merge(q.sicn_at_fractures);
    all.sicn_elsewhere.merge(q.sicn_elsewhere);
  }
  QualityReport report;
  report.gamma_at_fractures = all.gamma_at_fractures;
  report.gamma_elsewhere = all.gamma_elsewhere;
  report.sicn = all.sicn;
  report.sicn_at_fractures = all.sicn_at_fractures;
  report.sicn_elsewhere = all.sicn_elsewhere;
  report.gamma_min = all.gamma.min();
  report.gamma_mean = all.gamma.mean();
  for (int k = 0; k < 20; ++k) report.gamma_histogram[k] = all.gamma.bin(k);
  return report;
}

namespace {

using Json = nlohmann::ordered_json;

// A message on one line: control characters become spaces.
std::string one_line(std::string text) {
  for (char& c : text)
    if (static_cast<unsigned char>(c) < 0x20) c = ' ';
  return text;
}

Json to_json(const SkeletonReport& r) { return {{"elements", r.coarse_elements}, {"nodes", r.coarse_nodes}}; }

Json to_json(const VolumeReport& r) {
  return {{"final", r.polyhedra},
          {"untouched_elements", r.untouched_elements},
          {"vertex_stars", r.star_polyhedra},
          {"centre_stars", r.centre_star_polyhedra},
          {"meshed_by_tetgen", r.tetgen_polyhedra},
          {"steiner_points", r.steiner_points},
          {"non_convex", r.non_convex_polyhedra}};
}

Json to_json(const OutputReport& r) {
  return {{"nodes", r.nodes},
          {"tetrahedra", r.tetrahedra},
          {"fracture_triangles", r.fracture_triangles},
          {"fracture_boundary_edges", r.boundary_edges},
          {"intersection_edges", r.intersection_edges},
          {"coarse_skeleton_triangles", r.skeleton_triangles},
          {"domain_boundary_triangles", r.domain_boundary_triangles}};
}

Json to_json(const kernel::QualityHistogram& h) {
  return {{"count", h.count()}, {"min", h.min()}, {"mean", h.mean()}, {"histogram", h.bins()}};
}

// "quality": gamma of all tetrahedra first (as before), then each measure split by where.
Json to_json(const QualityReport& r) {
  Json sicn = to_json(r.sicn);
  sicn["negative"] = r.sicn.negative();
  return {{"measure", "gamma (Gmsh)"},
          {"min", r.gamma_min},
          {"mean", r.gamma_mean},
          {"bin_width", kernel::QualityHistogram::bin_width},
          {"histogram", r.gamma_histogram},
          {"gamma_at_fractures", to_json(r.gamma_at_fractures)},
          {"gamma_elsewhere", to_json(r.gamma_elsewhere)},
          {"sicn", sicn},
          {"sicn_at_fractures", to_json(r.sicn_at_fractures)},
          {"sicn_elsewhere", to_json(r.sicn_elsewhere)}};
}

Json to_json(const OperationCount& c) { return {{"accepted", c.accepted}, {"rejected", c.rejected}}; }

Json to_json(const QualityPassReport& r) {
  return {{"optimized", r.optimized},
          {"seconds", r.seconds_quality},
          {"passes_run", r.passes_run},
          {"region_tetrahedra", r.region_tetrahedra},
          {"before", {{"min", r.gamma_min_before}, {"mean", r.gamma_mean_before},
                      {"below_target", r.below_target_before}, {"below_0.1", r.below_0_1_before}}},
          {"after", {{"min", r.gamma_min_after}, {"mean", r.gamma_mean_after},
                     {"below_target", r.below_target_after}, {"below_0.1", r.below_0_1_after}}},
          {"operations", {{"flip_2_3", to_json(r.flips_2_3)}, {"flip_3_2", to_json(r.flips_3_2)},
                          {"flip_4_4", to_json(r.flips_4_4)}, {"smoothing", to_json(r.smoothing)},
                          {"fracture_sliding", to_json(r.fracture_sliding)},
                          {"face_sliding", to_json(r.face_sliding)}, {"edge_split", to_json(r.edge_splits)}}}};
}

// One fracture: its insertion's counts, then its fidelity. Counters added to
// InsertionCounts go in this list, in its order.
Json to_json(const FractureStats& f) {
  return {{"index", f.index},
          {"limit", f.limit},
          {"seconds", f.seconds},
          {"straddling_ribs", f.straddling_ribs},
          {"in_bounds_ribs", f.in_bounds_ribs},
          {"no_rib_crossing", f.no_rib_crossing},
          {"cut_polyhedra", f.cut_polyhedra},
          {"split_ribs", f.split_ribs},
          {"snapped_points", f.snapped_points},
          {"angle_snaps", f.angle_snaps},
          {"snap_attempts", f.snap_attempts},
          {"declined_snaps", f.declined_snaps},
          {"snapping_abandoned", f.snapping_abandoned},
          {"refined_faces", f.refined_faces},
          {"sub_polygons", f.sub_polygons},
          {"collapsed_sub_polygons", f.collapsed_sub_polygons},
          {"incorporated_faces", f.incorporated_faces},
          {"new_triangles", f.new_triangles},
          {"retried_polyhedra", f.retried_polyhedra},
          {"retried_for_angle", f.retried_for_angle},
          {"surface_triangles", f.surface_triangles},
          {"boundary_edges", f.boundary_edges},
          {"skipped_sub_polygons", f.skipped_sub_polygons},
          {"surface_area", f.surface_area},
          {"allowed_area", f.allowed_area},
          {"area_ratio", f.area_ratio},
          {"area_deficit_bound", f.area_deficit_bound},
          {"max_plane_distance", f.max_plane_distance}};
}

Json to_json(const IntersectionStats& x) {
  return {{"fractures", {x.i, x.j}},
          {"contact", x.contact},
          {"distance", x.distance},
          {"edges", x.edges},
          {"problem", one_line(x.problem)}};
}

}  // namespace

Json stats_json(const TwoScaleStats& s) {
  Json j;
  j["seconds"] = {{"skeleton", s.seconds_skeleton},
                  {"fractures", s.seconds_fractures},
                  {"intersections", s.seconds_intersections},
                  {"volumes", s.seconds_volumes},
                  {"quality_pass", s.seconds_quality},
                  {"output", s.seconds_output}};
  const auto& pk = s.peak_memory_bytes;
  j["peak_memory_bytes"] = {{"skeleton", pk[0]},     {"fractures", pk[1]},    {"intersections", pk[2]},
                            {"volumes", pk[3]},      {"quality_pass", pk[4]}, {"output", pk[5]},
                            {"peak", *std::max_element(pk.begin(), pk.end())}};
  j["coarse"] = to_json(static_cast<const SkeletonReport&>(s));
  j["polyhedra"] = to_json(static_cast<const VolumeReport&>(s));
  j["counts"] = to_json(static_cast<const OutputReport&>(s));
  j["quality"] = to_json(static_cast<const QualityReport&>(s));
  j["quality_pass"] = to_json(static_cast<const QualityPassReport&>(s));
  j["fractures"] = Json::array();
  for (const auto& f : s.fractures) j["fractures"].push_back(to_json(f));
  j["intersections"] = Json::array();
  for (const auto& x : s.intersections) j["intersections"].push_back(to_json(x));
  j["warnings"] = Json::array();
  for (const auto& w : s.warnings) j["warnings"].push_back(one_line(w));
  return j;
}

std::string json_text(const Json& json) { return json.dump(2, ' ', false, Json::error_handler_t::replace) + "\n"; }

std::string stats_to_json(const TwoScaleStats& stats) { return json_text(stats_json(stats)); }

}  // namespace dfn::mesher
