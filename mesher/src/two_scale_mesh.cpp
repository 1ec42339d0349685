// Thesis Algorithm 3.7.1 (Create Multi-scale DFN Mesh): the steps in order
// (two_scale_steps.h), and the first two of them: the skeleton mesh (3.1) and the fracture
// loop (3.2-3.4).
#include "dfnkit/mesher/two_scale_mesh.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "dfnkit/kernel/error.h"
#include "parallel.h"
#include "two_scale_steps.h"

namespace dfn::mesher {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Wall seconds from one step to the next.
class Stopwatch {
 public:
  double lap() {
    const auto now = Clock::now();
    const double s = std::chrono::duration<double>(now - start_).count();
    start_ = now;
    return s;
  }

 private:
  Clock::time_point start_ = Clock::now();
};

// What insert_fracture found, for the stats (the surface counts come with the surfaces).
FractureStats fracture_stats(const Fracture& f) {
  FractureStats fs;
  fs.index = f.index;
  fs.limit = to_string(f.limit);
  static_cast<InsertionCounts&>(fs) = f;  // the insertion's report, as it is
  fs.warnings = f.warnings;
  return fs;
}

// Every fracture's final surface (its faces' youngest descendants, once each) as triangles
// with their edge uses; the counts go to the fracture's stats.
void collect_surfaces(TwoScaleState& state, InsertionReport& report) {
  const SkeletonMesh& sk = state.skeleton;
  state.surfaces.assign(state.fractures.size(), {});
  std::vector<Index> leaves;
  for (std::size_t i = 0; i < state.fractures.size(); ++i) {
    FractureSurface& surface = state.surfaces[i];
    leaves.clear();
    for (Index g : state.fractures[i].surface) sk.youngest_faces(g, leaves);
    std::sort(leaves.begin(), leaves.end());
    leaves.erase(std::unique(leaves.begin(), leaves.end()), leaves.end());
    for (Index g : leaves) face_triangles(sk.face(g), surface.triangles);
    for (const Tri& t : surface.triangles)
      for (int k = 0; k < 3; ++k) ++surface.edge_uses[edge_key(t[k], t[(k + 1) % 3])];
    report.fractures[i].surface_triangles = surface.triangles.size();
    report.fractures[i].boundary_edges =
        std::size_t(std::count_if(surface.edge_uses.begin(), surface.edge_uses.end(),
                                  [](const auto& e) { return e.second == 1; }));
  }
}

// One step's report into the stats (TwoScaleStats has each report as a base).
template <class Report>
void put(TwoScaleStats& stats, Report report) {
  static_cast<Report&>(stats) = std::move(report);
}

}  // namespace

SkeletonReport build_skeleton(const Mesh& coarse, TwoScaleState& state) {
  state.skeleton = SkeletonMesh::from_coarse_mesh(coarse);
  SkeletonReport report;
  report.coarse_elements = state.skeleton.coarse_count();
  report.coarse_nodes = state.skeleton.node_count();
  return report;
}

InsertionReport insert_fractures(const FractureList& list, TwoScaleState& state, const Parameters& parameters) {
  InsertionReport report;
  state.fractures.reserve(list.fractures.size());
  InsertionWorkspace workspace(state.skeleton);  // the spatial index, kept across fractures
  for (const FractureSpec& spec : list.fractures) {
    const auto t0 = Clock::now();
    // The reader's polygon, validated with the user's planarity tolerance; never rebuilt.
    Fracture& f = state.fractures.emplace_back(validated_polygon(spec));
    f.index = spec.index;
    f.material_id = spec.material_id;
    f.limit = spec.limit;
    insert_fracture(state.skeleton, f, parameters, workspace);
    state.warnings.insert(state.warnings.end(), f.warnings.begin(), f.warnings.end());
    report.fractures.push_back(fracture_stats(f));
    report.fractures.back().seconds = seconds_since(t0);
    report_progress(parameters, "fracture " + std::to_string(state.fractures.size()) + "/" +
                                    std::to_string(list.fractures.size()) + " (index " + std::to_string(f.index) + ")");
  }
#if defined(DFNKIT_CHECKS)
  std::string why;
  if (!state.skeleton.is_valid(&why)) throw kernel::AssertionError("skeleton mesh invalid after fracture insertion: " + why);
#endif
  collect_surfaces(state, report);
  return report;
}

namespace {

// The process's peak resident set size so far, in bytes (Linux reports ru_maxrss in KiB).
std::size_t peak_rss_bytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
  return std::size_t(usage.ru_maxrss) * 1024;
}

// The steps in order (inside the thread arena).
TwoScaleResult run_steps(const Mesh& coarse, const FractureList& list, const Parameters& parameters) {
  TwoScaleResult result;
  TwoScaleStats& st = result.stats;
  TwoScaleState state;
  Stopwatch clock;
  report_progress(parameters, "skeleton");
  put(st, build_skeleton(coarse, state));
  st.seconds_skeleton = clock.lap();
  st.peak_memory_bytes[0] = peak_rss_bytes();
  {
    InsertionReport inserted = insert_fractures(list, state, parameters);
    measure_fracture_areas(coarse, state, parameters, inserted);
    put(st, std::move(inserted));
  }
  st.seconds_fractures = clock.lap();
  st.peak_memory_bytes[1] = peak_rss_bytes();
  report_progress(parameters, "intersections");
  put(st, find_intersections(state, parameters));
  st.seconds_intersections = clock.lap();
  st.peak_memory_bytes[2] = peak_rss_bytes();
  report_progress(parameters, "volumes");
  put(st, mesh_volumes(state, parameters));
  st.seconds_volumes = clock.lap();
  st.peak_memory_bytes[3] = peak_rss_bytes();
  if (parameters.optimize) report_progress(parameters, "quality");
  put(st, improve_quality(state, parameters));
  clock.lap();  // the step times itself (seconds_quality)
  st.peak_memory_bytes[4] = peak_rss_bytes();
  report_progress(parameters, "output");
  put(st, build_output_groups(coarse, state, parameters));
  put(st, measure_quality(state));
  st.seconds_output = clock.lap();
  st.peak_memory_bytes[5] = peak_rss_bytes();
  st.warnings = std::move(state.warnings);
  result.mesh = std::move(state.mesh);
  return result;
}

}  // namespace

TwoScaleResult build_two_scale_mesh(const Mesh& coarse, const FractureList& list, const Parameters& parameters) {
  if (parameters.threads < 0)
    throw kernel::InputError("threads is " + std::to_string(parameters.threads) + "; give 0 (all cores) or more");
  return in_thread_arena(parameters.threads, [&] { return run_steps(coarse, list, parameters); });
}

namespace {

// A warning without its leading "fracture N" (the message names the fracture once).
std::string without_name(const std::string& warning, int index) {
  const std::string name = "fracture " + std::to_string(index);
  if (warning.compare(0, name.size(), name) != 0) return warning;
  std::size_t k = name.size();
  while (k < warning.size() && (warning[k] == ':' || warning[k] == ' ')) ++k;
  return warning.substr(k);
}

// Why a fracture has no surface: the insertion's warnings, else what its counts show.
std::string why_empty(const FractureStats& fs) {
  std::string why;
  for (const std::string& w : fs.warnings) {
    if (!why.empty()) why.append("; ");
    why.append(without_name(w, fs.index));
  }
  if (!why.empty()) return why;
  if (fs.cut_polyhedra == 0)
    return fs.limit == to_string(FractureLimit::Truncated) ? "truncated: no coarse cell is covered"
                                                           : "crosses no coarse cell";
  return "its sub-polygons in " + std::to_string(fs.cut_polyhedra) + " polyhedra left no triangle (" +
         std::to_string(fs.collapsed_sub_polygons) + " collapsed, " + std::to_string(fs.skipped_sub_polygons) +
         " skipped)";
}

}  // namespace

namespace {

// "fracture 3 (case3.csv:5, limit truncated)": the fracture, where it came from, its limit.
std::string fracture_name(const FractureList& fractures, std::size_t k, const FractureStats& fs) {
  std::string where;
  if (k < fractures.fractures.size() && !fractures.fractures[k].file.empty()) {
    const FractureSpec& spec = fractures.fractures[k];
    where = spec.file;
    if (spec.line > 0) where.append(":").append(std::to_string(spec.line));
    where.append(", ");
  }
  return "fracture " + std::to_string(fs.index) + " (" + where + "limit " + fs.limit + ")";
}

// Why a fracture with a surface is partial; empty when it is not.
std::string why_partial(const FractureStats& fs) {
  std::string why;
  if (fs.limit != to_string(FractureLimit::Truncated) && fs.allowed_area - fs.surface_area > fs.area_deficit_bound) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "area %.6g of %.6g allowed (ratio %.4g, below by more than the snapping bound %.3g)",
                  fs.surface_area, fs.allowed_area, fs.area_ratio, fs.area_deficit_bound);
    why = buf;
  }
  if (fs.skipped_sub_polygons > 0) {
    if (!why.empty()) why.append("; ");
    why.append(std::to_string(fs.skipped_sub_polygons)).append(" sub-polygons left out (holes)");
  }
  return why;
}

}  // namespace

std::vector<EmptyFracture> incomplete_fractures(const FractureList& fractures, const TwoScaleStats& stats) {
  std::vector<EmptyFracture> out;
  for (std::size_t k = 0; k < stats.fractures.size(); ++k) {
    const FractureStats& fs = stats.fractures[k];
    if (fs.surface_triangles == 0) {
      out.push_back({k, fs.index, false, fracture_name(fractures, k, fs) + " has no surface: " + why_empty(fs)});
      continue;
    }
    const std::string why = why_partial(fs);
    if (!why.empty()) out.push_back({k, fs.index, true, fracture_name(fractures, k, fs) + " is partial: " + why});
  }
  return out;
}

std::vector<EmptyFracture> empty_fractures(const FractureList& fractures, const TwoScaleStats& stats) {
  std::vector<EmptyFracture> out = incomplete_fractures(fractures, stats);
  std::erase_if(out, [](const EmptyFracture& e) { return e.partial; });
  return out;
}

}  // namespace dfn::mesher
