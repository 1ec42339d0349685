// dfnconvert mesh: thesis Algorithm 3.7.1 on a coarse mesh (a file, a box, or the thesis
// configuration's) and a fracture list (a file, or the configuration's); the configuration's
// values first, then the command line's.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>

#include "common.h"
#include "commands.h"
#include "memory_estimate.h"
#include "dfnkit/io/atomic_file.h"
#include "dfnkit/io/box.h"
#include "dfnkit/io/fracture_list.h"
#include "dfnkit/kernel/error.h"
#include "dfnkit/mesher/coarse_mesh.h"
#include "dfnkit/mesher/stats_json.h"
#include "dfnkit/mesher/two_scale_mesh.h"
#include "dfnkit/mesher/uniform_refinement.h"
#include "vtk_output.h"

namespace dfnconvert {

CLI::App* add_mesh_command(CLI::App& app, MeshCommandLine& cli) {
  auto* mesh = app.add_subcommand(
      "mesh", "Insert fractures into a coarse mesh and write the two-scale tetrahedral mesh (thesis Algorithm 3.7.1)");
  mesh->add_option("CONFIG", cli.config,
                   "Thesis JSON configuration (Appendix A: PZGenGrid or Mesh, TolDist, TolAngle, PreRefine, Fractures)")
      ->check(CLI::ExistingFile);
  auto* coarse_opt = mesh->add_option("--coarse", cli.coarse, "Coarse mesh file (.msh, .vtu, .exo); overrides the config")
                         ->check(CLI::ExistingFile);
  mesh->add_option("--box", cli.box,
                   "Generate a box coarse mesh: X0,Y0,Z0,X1,Y1,Z1 (default without --coarse and CONFIG: the fracture "
                   "list's domain, e.g. a CSV's six-number first row)")
      ->excludes(coarse_opt);
  mesh->add_option("--cells", cli.cells,
                   "Cells of the box (--box, or the fracture list's domain) along x, y, z: NX,NY,NZ (default 1,1,1)");
  mesh->add_option("--cell-type", cli.cell_type, "Box cells: hex, tet, prism or pyramid")
      ->check(CLI::IsMember({"hex", "tet", "prism", "pyramid"}))
      ->capture_default_str();
  mesh->add_option("--fractures", cli.fractures, "Fracture list (.json, .csv, .geo, .dat of dfnWorks); overrides the config's")
      ->check(CLI::ExistingFile);
  add_fracture_format_option(*mesh, cli.fracture_format);
  mesh->add_option("--limit", cli.limit, "Limit of every fracture: recovered, extended or truncated (default: CSV and .geo recovered; "
                   "JSON a fracture's Limit, else truncated)")
      ->check(CLI::IsMember({"recovered", "extended", "truncated"}));
  mesh->add_option("--tol-dist", cli.tol_dist,
                   "TolDist: snap intersections closer than this to a rib end (default: config, else " +
                       default_text(dfn::kDefaultTolDist) + ")")
      ->check(CLI::NonNegativeNumber);
  mesh->add_option("--tol-angle", cli.tol_angle,
                   "TolAngle in radians: snap points that would make smaller angles (default: config, else " +
                       default_text(dfn::kDefaultTolAngle) + ")")
      ->check(CLI::Range(0.0, 1.5707963267948966));
  mesh->add_option("--min-dihedral", cli.min_dihedral,
                   "Radians: a polyhedron whose cut would make a smaller internal dihedral angle with its faces "
                   "is broken down to tetrahedra and its cut meshed again (thesis 3.3.2; default " +
                       default_text(dfn::mesher::kDefaultMinDihedral) + ": only cuts that cannot be meshed are)")
      ->check(CLI::Range(0.0, 1.5707963267948966));
  mesh->add_option("--pre-refine", cli.pre_refine, "Uniform refinements of the coarse mesh first (default: config, else 0)")
      ->check(CLI::Range(0, 6));
  mesh->add_option("--names", cli.names, "Group names: dfnkit, or dfnmesh (the original tool's)")
      ->check(CLI::IsMember({"dfnkit", "dfnmesh"}))
      ->capture_default_str();
  mesh->add_option("--planarity-tol", cli.planarity_tol,
                   "Largest distance of a fracture corner from its plane, as a fraction of the fracture's diameter "
                   "(default " + default_text(dfn::io::FractureReadOptions{}.planarity_tolerance) + ")")
      ->check(CLI::Range(0.0, 0.1));
  mesh->add_flag("--project-to-plane", cli.project_to_plane,
                 "Move the corners of a fracture that is not planar, but within 1e-3 x its diameter of its best-fit "
                 "plane, onto that plane (with a warning); farther ones are still refused");
  mesh->add_flag("--strict", cli.strict, "Unknown keys in a JSON file are errors (default: warnings)");
  mesh->add_flag("--allow-no-fractures", cli.allow_no_fractures,
                 "Accept an empty fracture list (the coarse mesh is then only cut into tetrahedra)");
  mesh->add_flag("--renumber-duplicates", cli.renumber,
                 "Give repeated fracture indices the smallest unused index (with a warning) instead of failing");
  mesh->add_flag("--allow-partial-fractures,--allow-empty-fractures", cli.allow_empty,
                 "Write the mesh even when a fracture ends with no surface or a partial one (less area than its "
                 "polygon inside the domain, or sub-polygons left out): a warning instead of exit 1");
  mesh->add_flag("--quality", cli.quality, "Quality refinement inside polyhedra (TetGen -q, interior points only)");
  mesh->add_flag("--no-optimize", cli.no_optimize, "Skip the quality pass after the volume mesh (flips, smoothing, sliding, splits)");
  mesh->add_option("--optimize-passes", cli.optimize_passes,
                   "Most sweeps of the quality pass (default " + std::to_string(dfn::mesher::Parameters{}.optimize_passes) + ")")
      ->check(CLI::Range(0, 100));
  mesh->add_option("--optimize-gamma", cli.optimize_gamma,
                   "Gmsh gamma below which the quality pass works on a tetrahedron (default " +
                       default_text(dfn::mesher::Parameters{}.optimize_gamma) + ")")
      ->check(CLI::Range(0.0, 1.0));
  mesh->add_option("--threads", cli.threads,
                   "Worker threads of the parallel stages and the writer (default 0: all cores); the output is the "
                   "same for every count")
      ->check(CLI::Range(0, 1024));
  mesh->add_option("-o,--output", cli.out, "Output mesh (.msh, .vtu, .exo, .vtk; - for standard output; default: CONFIG with .msh)");
  mesh->add_option("--format", cli.format, "Output format: msh22, msh41, vtu, exo or vtk (default: from the extension)")
      ->check(CLI::IsMember({"msh22", "msh41", "vtu", "exo", "vtk"}));
  mesh->add_flag("--binary", cli.binary, "Binary .msh");
  add_vtu_compression_option(*mesh, cli.vtu_compression);
  mesh->add_option("--max-memory", cli.max_memory,
                   "Refuse a run whose estimated memory exceeds this size (e.g. 4G, 500M; default: MemAvailable of "
                   "/proc/meminfo)");
  mesh->footer(
      "Examples:\n"
      "  dfnconvert mesh examples/appendix_a.json -o appendix_a.msh --stats appendix_a_stats.json\n"
      "  dfnconvert mesh --fractures examples/two_fractures.csv --cells 4,4,4 --cell-type tet -o two.vtu\n"
      "  dfnconvert mesh --box 0,0,0,1,1,1 --cells 3,3,3 --fractures examples/two_fractures.csv --limit extended "
      "-o - > two.msh\n"
      "  dfnconvert mesh --coarse examples/coarse.msh --fractures examples/two_fractures.csv -o two.exo -q\n"
      "Defaults: limit recovered for CSV and .geo, a JSON fracture's Limit else truncated; tolerances\n"
      "from CONFIG, else TolDist " + default_text(dfn::kDefaultTolDist) + " and TolAngle " +
      default_text(dfn::kDefaultTolAngle) + "; the box from --box, else CONFIG, else the fracture list's domain.");
  mesh->add_option("--stats", cli.stats, "Write timings per stage, counts and quality to this JSON file (- for standard output)");
  return mesh;
}

dfn::mesher::Parameters mesh_parameters(const std::optional<dfn::io::DfnConfig>& config, const MeshCommandLine& cli) {
  dfn::mesher::Parameters p;
  if (config && config->tol_dist) p.tol_dist = *config->tol_dist;
  if (config && config->tol_angle) p.tol_angle = *config->tol_angle;
  if (cli.tol_dist >= 0) p.tol_dist = cli.tol_dist;
  if (cli.tol_angle >= 0) p.tol_angle = cli.tol_angle;
  if (cli.min_dihedral >= 0) p.min_dihedral = cli.min_dihedral;
  p.names = cli.names == "dfnmesh" ? dfn::mesher::OutputNames::Dfnmesh : dfn::mesher::OutputNames::Dfnkit;
  p.quality = cli.quality;
  p.optimize = !cli.no_optimize;
  if (cli.optimize_passes >= 0) p.optimize_passes = cli.optimize_passes;
  if (cli.optimize_gamma >= 0) p.optimize_gamma = cli.optimize_gamma;
  p.threads = cli.threads;
  return p;
}

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The coarse mesh to refine, what to call it in the summary, and the preparation's warnings.
struct CoarseInput {
  dfn::io::Mesh mesh;
  std::string name;
  bool generated = false;  // by the box generator: valid by construction, not re-checked
  std::vector<std::string> warnings;
};

// Refuses, before allocating, a box whose two-scale mesh would not fit in memory.
void check_box_memory(const dfn::io::BoxSpec& spec, int pre_refine, const std::string& max_memory) {
  dfn::io::check_box_spec(spec);  // its limits first: they bound the products below
  const std::int64_t hex = (std::int64_t(spec.cells[0]) * spec.cells[1] * spec.cells[2]) << (3 * pre_refine);
  const std::int64_t cells = hex * dfn::io::box_cells_per_hexahedron(spec.type);
  const std::int64_t need = box_mesh_bytes(hex, spec.type) + mesher_bytes(cells, spec.type);
  check_memory(need, "the two-scale mesh of " + std::to_string(cells) + " coarse " + dfn::to_string(spec.type) + " cells",
               max_memory);
}

// Refuses a coarse mesh read from a file whose two-scale mesh would not fit in memory.
void check_coarse_memory(const dfn::io::Mesh& mesh, const std::string& max_memory) {
  std::int64_t need = 0, cells = 0;
  for (std::size_t c = 0; c < mesh.cell_count(); ++c) {  // bounded: the cells
    if (dfn::cell_dimension(mesh.cell_types[c]) != 3) continue;
    need += mesher_bytes(1, mesh.cell_types[c]);
    ++cells;
  }
  check_memory(need, "the two-scale mesh of " + std::to_string(cells) + " coarse cells", max_memory);
}

// --box X0,Y0,Z0,X1,Y1,Z1: the lower corner, then the upper one.
dfn::Box parse_box(const std::string& text) {
  std::size_t third = 0;
  for (int k = 0; k < 3 && third != std::string::npos; ++k) {
    third = text.find(',', third);
    if (third != std::string::npos) ++third;
  }
  if (third == std::string::npos) throw CLI::ValidationError("--box", "expects X0,Y0,Z0,X1,Y1,Z1");
  const auto lo = number_triple(text.substr(0, third - 1), "--box");
  const auto hi = number_triple(text.substr(third), "--box");
  return {{lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}};
}

std::string box_text(const dfn::Box& b) {
  return default_text(b.min.x) + "," + default_text(b.min.y) + "," + default_text(b.min.z) + "," +
         default_text(b.max.x) + "," + default_text(b.max.y) + "," + default_text(b.max.z);
}

// A box coarse mesh of `box` with --cells and --cell-type, refused before allocating when
// it would not fit in memory.
dfn::io::Mesh box_mesh(const MeshCommandLine& cli, const dfn::Box& box, int pre_refine) {
  dfn::io::BoxSpec spec;
  spec.min = box.min;
  spec.max = box.max;
  if (!cli.cells.empty()) spec.cells = integer_triple(cli.cells, "--cells");
  spec.type = dfn::io::cell_type_from_box_name(cli.cell_type);
  check_box_memory(spec, pre_refine, cli.max_memory);
  return dfn::io::generate_box(spec);
}

// What the fracture readers take from the command line.
dfn::io::FractureReadOptions fracture_read_options(const MeshCommandLine& cli) {
  dfn::io::FractureReadOptions o;
  o.renumber_duplicate_indices = cli.renumber;
  if (cli.planarity_tol >= 0) o.planarity_tolerance = cli.planarity_tol;
  if (cli.project_to_plane) o.project_to_plane = kProjectToPlaneTolerance;
  o.strict_keys = cli.strict;
  return o;
}

// The coarse mesh: --coarse, --box, the config's PZGenGrid or Mesh, or the fracture list's
// domain; then PreRefine. A file is checked as mesher input (orientation, conformity); a
// generated box is not.
CoarseInput coarse_mesh(const MeshCommandLine& cli, const std::optional<dfn::io::DfnConfig>& cfg,
                        const dfn::io::FractureList& fractures) {
  CoarseInput c;
  const int pre_refine = cli.pre_refine >= 0 ? cli.pre_refine : (cfg ? cfg->pre_refine : 0);
  const std::string list_name = cli.fractures.empty() ? cli.config : cli.fractures;
  bool cells_used = false;  // --cells applies to --box and to the list's domain only
  if (!cli.coarse.empty()) {
    c.mesh = read_with_progress(cli.coarse);
    c.name = cli.coarse;
  } else if (!cli.box.empty()) {
    const dfn::Box box = parse_box(cli.box);
    if (fractures.domain && !(box == *fractures.domain))
      c.warnings.push_back("--box " + cli.box + " differs from the domain of " + list_name + " (" +
                           box_text(*fractures.domain) + "); meshing --box");
    c.mesh = box_mesh(cli, box, pre_refine);
    c.name = "box " + cli.box;
    c.generated = cells_used = true;
  } else if (cfg && cfg->grid) {
    dfn::io::BoxSpec spec;
    spec.min = cfg->grid->box.min;
    spec.max = cfg->grid->box.max;
    spec.cells = cfg->grid->cells;
    spec.type = cfg->grid->cell_type;
    check_box_memory(spec, pre_refine, cli.max_memory);
    c.mesh = dfn::io::generate_box(spec);
    c.name = cli.config + " (PZGenGrid)";
    c.generated = true;
  } else if (cfg && !cfg->mesh.empty()) {
    c.mesh = read_with_progress(cfg->mesh);
    c.name = cfg->mesh;
  } else if (fractures.domain) {
    c.mesh = box_mesh(cli, *fractures.domain, pre_refine);
    c.name = "box " + box_text(*fractures.domain) + ", the domain of " + list_name;
    c.generated = cells_used = true;
  } else {
    throw CLI::ValidationError("mesh",
                               "no coarse mesh: give CONFIG with PZGenGrid or Mesh, --coarse, --box, or a fracture "
                               "list with a domain (a CSV's six-number first row)");
  }
  if (!cli.cells.empty() && !cells_used)
    throw CLI::ValidationError("--cells", "applies to --box or the fracture list's domain, not to " + c.name);
  if (pre_refine > 0) c.mesh = dfn::mesher::refine_uniformly(c.mesh, pre_refine);
  if (!c.generated) {
    check_coarse_memory(c.mesh, cli.max_memory);
    c.warnings = dfn::mesher::prepare_coarse_mesh(c.mesh).warnings;
  }
  return c;
}

// The fractures: --fractures, else the config's; every limit set by --limit when given. An
// empty list is refused unless --allow-no-fractures.
dfn::io::FractureList fracture_list(const MeshCommandLine& cli, const std::optional<dfn::io::DfnConfig>& cfg) {
  dfn::io::FractureList fractures;
  if (!cli.fractures.empty()) fractures = read_fracture_option(cli.fractures, cli.fracture_format, fracture_read_options(cli));
  else if (cfg) fractures = cfg->fractures;
  else throw CLI::ValidationError("mesh", "no fractures: give CONFIG or --fractures");
  if (fractures.fractures.empty() && !cli.allow_no_fractures) {
    for (const auto& w : fractures.warnings) std::cerr << "dfnconvert: warning: " << w << '\n';
    throw dfn::kernel::InputError((cli.fractures.empty() ? cli.config : cli.fractures) +
                                  ": no fractures in the list (--allow-no-fractures meshes the coarse mesh alone)");
  }
  if (!cli.limit.empty()) {
    const dfn::FractureLimit limit = *dfn::parse_fracture_limit(cli.limit);  // --limit checked the name
    for (auto& f : fractures.fractures) f.limit = limit;
  }
  return fractures;
}

// -o OUT, else CONFIG with .msh.
std::string output_path(const MeshCommandLine& cli) {
  if (!cli.out.empty()) return cli.out;
  if (cli.config.empty()) throw CLI::ValidationError("mesh", "-o OUT is required without CONFIG");
  const std::size_t dot = cli.config.find_last_of('.');
  return (dot == std::string::npos ? cli.config : cli.config.substr(0, dot)) + ".msh";
}

// --stats: the mesher's stats with the reader's and writer's times first in "seconds" (they
// belong to the command, not the library).
void write_stats(const std::string& path, const dfn::mesher::TwoScaleStats& stats, double seconds_read,
                 double seconds_write) {
  nlohmann::ordered_json json = dfn::mesher::stats_json(stats);
  nlohmann::ordered_json seconds = {{"read", seconds_read}, {"write", seconds_write}};
  seconds.update(json["seconds"]);
  json["seconds"] = std::move(seconds);
  dfn::io::AtomicOutputFile f(path);
  f.stream() << dfn::mesher::json_text(json);
  f.commit();
}

void print_summary(const std::string& out_path, const CoarseInput& coarse, const dfn::io::FractureList& fractures,
                   const dfn::mesher::TwoScaleStats& st, const std::vector<dfn::mesher::EmptyFracture>& incomplete) {
  for (const auto& w : fractures.warnings) std::cerr << "dfnconvert: warning: " << w << '\n';
  for (const auto& w : coarse.warnings) std::cerr << "dfnconvert: warning: " << w << '\n';
  for (const auto& w : st.warnings) std::cerr << "dfnconvert: warning: " << w << '\n';
  for (const auto& e : incomplete) std::cerr << "dfnconvert: warning: " << e.message << '\n';
  if (verbosity() == 0) return;  // -q: warnings only
  const auto partial = std::size_t(std::count_if(incomplete.begin(), incomplete.end(), [](const auto& e) { return e.partial; }));
  const std::size_t dropped = incomplete.size() - partial;
  std::cerr << "dfnconvert: " << out_path << ": " << st.tetrahedra << " tetrahedra in " << st.coarse_elements
            << " coarse elements (" << coarse.name << "), " << fractures.fractures.size() << " fractures ("
            << fractures.fractures.size() - dropped << " meshed, " << partial << " partial, " << dropped << " dropped), "
            << st.fracture_triangles << " fracture triangles, " << st.intersection_edges
            << " intersection edges; gamma min " << st.gamma_min << " mean " << st.gamma_mean << '\n';
}

}  // namespace

int run_mesh(const MeshCommandLine& cli) {
  const auto t_read = Clock::now();
  const bool tty = stderr_is_terminal();
  // Every output is staged before any work, so that a path that cannot be written fails
  // now, and none appears unless all were written.
  const std::string out_path = output_path(cli);
  check_distinct_outputs({{"--output", out_path}, {"--stats", cli.stats}});
  dfn::io::MeshWriteOptions wo;
  wo.format = !cli.format.empty() ? *dfn::io::parse_mesh_format(cli.format) : output_format(out_path);
  wo.binary = cli.binary;
  wo.threads = cli.threads;
  apply_vtu_compression(cli.vtu_compression, wo);
  dfn::io::StagedOutput mesh_out(out_path);
  std::optional<dfn::io::StagedOutput> stats_out;
  if (!cli.stats.empty()) stats_out.emplace(cli.stats);
  if (!cli.box.empty()) (void)parse_box(cli.box);  // usage errors before reading any file
  if (!cli.cells.empty()) (void)integer_triple(cli.cells, "--cells");
  std::optional<dfn::io::DfnConfig> cfg;
  if (!cli.config.empty()) {
    dfn::io::DfnConfigOptions co;
    co.require_mesh_file = cli.coarse.empty() && cli.box.empty();
    co.fractures = fracture_read_options(cli);
    cfg = dfn::io::read_dfn_config(cli.config, co);
  }
  const dfn::io::FractureList fractures = fracture_list(cli, cfg);
  const CoarseInput coarse = coarse_mesh(cli, cfg, fractures);
  dfn::mesher::Parameters parameters = mesh_parameters(cfg, cli);
  parameters.progress = stage_reporter();
  const double seconds_read = seconds_since(t_read);
  const dfn::mesher::TwoScaleResult result = dfn::mesher::build_two_scale_mesh(coarse.mesh, fractures, parameters);
  if (tty && verbosity() == 1) std::fprintf(stderr, "\r\033[K");
  // A fracture the user gave that ended with no surface or a partial one fails the run,
  // before anything is written, unless --allow-partial-fractures (or -empty-).
  const std::vector<dfn::mesher::EmptyFracture> incomplete = dfn::mesher::incomplete_fractures(fractures, result.stats);
  if (!incomplete.empty() && !cli.allow_empty) {
    for (const auto& e : incomplete) std::cerr << "dfnconvert: " << e.message << '\n';
    const auto partial = std::count_if(incomplete.begin(), incomplete.end(), [](const auto& e) { return e.partial; });
    std::cerr << "dfnconvert: " << incomplete.size() - std::size_t(partial) << " of " << fractures.fractures.size()
              << " fractures have no surface and " << partial
              << " a partial one; nothing written (--allow-partial-fractures writes the mesh anyway)\n";
    return kBadInput;
  }
  const auto t_write = Clock::now();
  {
    Progress p("writing " + dfn::io::output_name(out_path));
    wo.progress = p.callback();
    dfn::io::write_mesh(result.mesh, mesh_out.write_path(), wo);
  }
  const double seconds_write = seconds_since(t_write);
  if (stats_out) write_stats(stats_out->write_path(), result.stats, seconds_read, seconds_write);
  mesh_out.commit();
  if (stats_out) stats_out->commit();
  print_summary(dfn::io::output_name(out_path), coarse, fractures, result.stats, incomplete);
  return kOk;
}

}  // namespace dfnconvert
