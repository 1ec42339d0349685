// dfnconvert: two-scale DFN meshing, mesh format conversion and mesh checks. Exit codes:
// 0 success, 1 bad input (unreadable file, invalid content, a check that found problems,
// a fracture that cannot be inserted), 2 usage error, 3 internal error (a bug: please
// report it).

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "dfnkit/io/atomic_file.h"
#include "dfnkit/io/box.h"
#include "dfnkit/io/fracture_json.h"
#include "dfnkit/io/fracture_list.h"
#include "dfnkit/io/mesh_check.h"
#include "dfnkit/io/mesh_io.h"
#include "dfnkit/io/parse_error.h"
#include "dfnkit/io/two_scale_check.h"
#include "dfnkit/kernel/error.h"
#include "dfnkit/mesher/coarse_mesh.h"
#include "dfnkit/mesher/two_scale_mesh.h"
#include "dfnkit/mesher/uniform_refinement.h"

#ifndef DFNKIT_VERSION
#define DFNKIT_VERSION "unknown"
#endif

namespace {

constexpr int kOk = 0, kBadInput = 1, kUsage = 2, kInternal = 3;

// A progress line on stderr, only when stderr is a terminal; redrawn at most every 1%.
class Progress {
 public:
  Progress(std::string what) : what_(std::move(what)), enabled_(::isatty(2)) {}
  ~Progress() {
    if (enabled_ && shown_) std::fprintf(stderr, "\r\033[K");
  }
  std::function<void(double)> callback() {
    if (!enabled_) return {};
    return [this](double f) {
      const int pct = int(f * 100);
      if (pct == last_) return;
      last_ = pct;
      shown_ = true;
      std::fprintf(stderr, "\r%s %3d%%", what_.c_str(), pct);
      std::fflush(stderr);
    };
  }

 private:
  std::string what_;
  bool enabled_;
  bool shown_ = false;
  int last_ = -1;
};

dfn::io::Mesh read_with_progress(const std::string& path) {
  Progress p("reading " + path);
  return dfn::io::read_mesh(path, p.callback());
}

// "a,b,c" into three numbers.
template <class T>
std::array<T, 3> triple(const std::string& text, const char* option) {
  std::array<T, 3> v{};
  std::size_t pos = 0;
  for (int k = 0; k < 3; ++k) {
    std::size_t end = text.find(',', pos);
    if ((k < 2) != (end != std::string::npos)) throw CLI::ValidationError(option, "expects three comma-separated numbers");
    const std::string part = text.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    try {
      std::size_t used = 0;
      if constexpr (std::is_integral_v<T>) v[k] = T(std::stoll(part, &used));
      else v[k] = T(std::stod(part, &used));
      if (used != part.size()) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      throw CLI::ValidationError(option, "'" + part + "' is not a number");
    }
    pos = end + 1;
  }
  return v;
}

}  // namespace

// Large meshes spend most of their time in page faults on this kind of machine (fresh pages
// of multi-hundred-megabyte arrays). glibc backs malloc with transparent huge pages when the
// tunable glibc.malloc.hugetlb=1 is set before the process starts, so set it and start
// again once. DFNKIT_NO_HUGE_PAGES=1 turns this off.
void use_huge_pages(char** argv) {
  if (std::getenv("DFNKIT_NO_HUGE_PAGES")) return;
  const char* t = std::getenv("GLIBC_TUNABLES");
  const std::string tunables = t ? t : "";
  if (tunables.find("glibc.malloc.hugetlb") != std::string::npos) return;
  const std::string value = tunables.empty() ? "glibc.malloc.hugetlb=1" : tunables + ":glibc.malloc.hugetlb=1";
  if (::setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0) return;
  ::execv("/proc/self/exe", argv);  // returns only on failure: then run as we are
}

int main(int argc, char** argv) {
  use_huge_pages(argv);
  CLI::App app{"dfnconvert: convert and check meshes for discrete fracture network models (dfnkit " DFNKIT_VERSION ")"};
  app.set_version_flag("--version", std::string("dfnconvert (dfnkit) ") + DFNKIT_VERSION);
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 success, 1 bad input or a failed check, 2 usage error, 3 internal error.\n"
      "Messages go to stderr. Output files are written to a temporary name and renamed, so a\n"
      "failed run never leaves a partial file.");

  // convert
  std::string in, out, format_name;
  bool binary = false, ascii = false;
  auto* convert = app.add_subcommand("convert", "Convert a mesh between .msh 2.2/4.1, .vtu and Exodus II");
  convert->add_option("IN", in, "Input mesh (.msh 2.2 or 4.1, ASCII or binary; .vtu; .exo); format detected from its content")
      ->required()
      ->check(CLI::ExistingFile);
  convert->add_option("OUT", out, "Output mesh")->required();
  convert->add_option("--format", format_name,
                      "Output format: msh22, msh41, vtu, exo (default: from OUT's extension, .msh = msh41)")
      ->check(CLI::IsMember({"msh22", "msh41", "msh", "vtu", "exo"}));
  auto* binary_flag = convert->add_flag("--binary", binary, "Binary .msh (default: ASCII .msh; VTU is binary by default)");
  convert->add_flag("--ascii", ascii, "ASCII VTU (default: raw appended binary)")->excludes(binary_flag);

  // check
  std::string check_path, check_fractures, check_coarse, check_names = "dfnkit";
  double check_tol_dist = -1, check_tol_angle = -1;
  bool check_two_scale = false, check_renumber = false;
  auto* check = app.add_subcommand(
      "check",
      "Check a volume mesh: positive volumes, conformity, no duplicate nodes; with --fractures, --coarse or "
      "--two-scale also the two-scale mesh contract (fracture groups, boundaries, intersections, coarse ids, "
      "skeleton, domain boundary)");
  check->add_option("MESH", check_path, "Mesh to check (any readable format)")->required()->check(CLI::ExistingFile);
  auto* fractures_opt =
      check->add_option("--fractures", check_fractures,
                        "Fracture list the mesh was made from (.json thesis configuration or list, .csv, .geo): "
                        "every fracture needs a surface group whose vertices lie within --tol-dist of its plane")
          ->check(CLI::ExistingFile);
  check->add_option("--coarse", check_coarse,
                    "Coarse mesh the fine mesh refines: coarse ids, volumes, containment, boundary")
      ->check(CLI::ExistingFile);
  check->add_option("--tol-angle", check_tol_angle,
                    "TolAngle the mesh was made with, in radians (default: the JSON file's, else 1e-4): "
                    "vertices that a TolAngle snap moved are accepted within 2 tan(TolAngle) x their longest edge")
      ->check(CLI::Range(0.0, 1.5707963267948966));
  check->add_option("--tol-dist", check_tol_dist,
                    "Largest distance of a fracture vertex to its plane (default: the JSON file's TolDist, "
                    "else 1e-4)")
      ->check(CLI::NonNegativeNumber)
      ->needs(fractures_opt);
  check->add_option("--names", check_names,
                    "Group names: dfnkit (fracture_<i>, fracture_<i>_boundary, intersection_<i>_<j>) or dfnmesh "
                    "(Fracture<i>, BCfrac<i>, fracIntersection_<i>_<j>); default dfnkit")
      ->check(CLI::IsMember({"dfnkit", "dfnmesh"}));
  check->add_flag("--renumber-duplicates", check_renumber,
                  "Renumber repeated fracture indices as `mesh --renumber-duplicates` does");
  check->add_flag("--two-scale", check_two_scale,
                  "Run the two-scale check on the mesh alone (implied by --fractures and --coarse)");

  // mesh
  std::string mesh_config, mesh_coarse, mesh_box, mesh_cells, mesh_cell_type = "hex", mesh_fractures, mesh_out,
      mesh_limit, mesh_names = "dfnkit", mesh_stats, mesh_format;
  double mesh_tol_dist = -1, mesh_tol_angle = -1, mesh_min_dihedral = -1;
  int mesh_pre_refine = -1;
  bool mesh_binary = false, mesh_quality = false, mesh_renumber = false;
  auto* mesh = app.add_subcommand(
      "mesh", "Insert fractures into a coarse mesh and write the two-scale tetrahedral mesh (thesis Algorithm 3.7.1)");
  mesh->add_option("CONFIG", mesh_config,
                   "Thesis JSON configuration (Appendix A: PZGenGrid or Mesh, TolDist, TolAngle, PreRefine, Fractures)")
      ->check(CLI::ExistingFile);
  auto* coarse_opt = mesh->add_option("--coarse", mesh_coarse, "Coarse mesh file (.msh, .vtu, .exo); overrides the config")
                         ->check(CLI::ExistingFile);
  auto* box_opt = mesh->add_option("--box", mesh_box, "Generate a box coarse mesh: X0,Y0,Z0,X1,Y1,Z1")->excludes(coarse_opt);
  mesh->add_option("--cells", mesh_cells, "Cells of the box along x, y, z: NX,NY,NZ (default 1,1,1)")->needs(box_opt);
  mesh->add_option("--cell-type", mesh_cell_type, "Box cells: hex, tet, prism or pyramid")
      ->check(CLI::IsMember({"hex", "tet", "prism", "pyramid"}))
      ->capture_default_str()
      ->needs(box_opt);
  mesh->add_option("--fractures", mesh_fractures, "Fracture list (.json, .csv, .geo); overrides the config's")
      ->check(CLI::ExistingFile);
  mesh->add_option("--limit", mesh_limit, "Limit of every fracture: recovered, extended or truncated (default: the file's)")
      ->check(CLI::IsMember({"recovered", "extended", "truncated"}));
  mesh->add_option("--tol-dist", mesh_tol_dist, "TolDist: snap intersections closer than this to a rib end (default: config, else 1e-4)")
      ->check(CLI::NonNegativeNumber);
  mesh->add_option("--tol-angle", mesh_tol_angle, "TolAngle in radians: snap points that would make smaller angles (default: config, else 1e-4)")
      ->check(CLI::Range(0.0, 1.5707963267948966));
  mesh->add_option("--min-dihedral", mesh_min_dihedral,
                   "Radians: a polyhedron whose cut would make a smaller internal dihedral angle with its faces "
                   "is broken down to tetrahedra and its cut meshed again (thesis 3.3.2; default 0: only cuts "
                   "that cannot be meshed are)")
      ->check(CLI::Range(0.0, 1.5707963267948966));
  mesh->add_option("--pre-refine", mesh_pre_refine, "Uniform refinements of the coarse mesh first (default: config, else 0)")
      ->check(CLI::Range(0, 6));
  mesh->add_option("--names", mesh_names, "Group names: dfnkit, or dfnmesh (the original tool's)")
      ->check(CLI::IsMember({"dfnkit", "dfnmesh"}))
      ->capture_default_str();
  mesh->add_flag("--renumber-duplicates", mesh_renumber,
                 "Give repeated fracture indices the smallest unused index (with a warning) instead of failing");
  mesh->add_flag("--quality", mesh_quality, "Quality refinement inside polyhedra (TetGen -q, interior points only)");
  mesh->add_option("-o,--output", mesh_out, "Output mesh (.msh, .vtu, .exo; default: CONFIG with .msh)");
  mesh->add_option("--format", mesh_format, "Output format: msh22, msh41, vtu or exo (default: from the extension)")
      ->check(CLI::IsMember({"msh22", "msh41", "vtu", "exo"}));
  mesh->add_flag("--binary", mesh_binary, "Binary .msh");
  mesh->add_option("--stats", mesh_stats, "Write timings per stage, counts and quality to this JSON file");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kUsage;
  }

  try {
    if (convert->parsed()) {
      dfn::io::MeshWriteOptions o;
      if (!format_name.empty()) o.format = *dfn::io::parse_mesh_format(format_name);
      else o.format = dfn::io::format_from_extension(out);
      o.binary = binary;
      o.ascii = ascii;
      const dfn::io::Mesh mesh = read_with_progress(in);
      Progress p("writing " + out);
      o.progress = p.callback();
      dfn::io::write_mesh(mesh, out, o);
      return kOk;
    }
    if (mesh->parsed()) {
      using Clock = std::chrono::steady_clock;
      const auto t_read = Clock::now();
      const bool tty = ::isatty(2);
      std::optional<dfn::io::DfnConfig> cfg;
      if (!mesh_config.empty()) {
        dfn::io::DfnConfigOptions co;
        co.require_mesh_file = mesh_coarse.empty() && mesh_box.empty();
        co.fractures.renumber_duplicate_indices = mesh_renumber;
        cfg = dfn::io::read_dfn_config(mesh_config, co);
      }
      // The coarse mesh: --coarse, --box, or the config's Mesh / PZGenGrid.
      dfn::io::Mesh coarse;
      std::string coarse_name;
      bool generated = false;  // by the box generator: valid by construction, not re-checked
      if (!mesh_coarse.empty()) {
        coarse = read_with_progress(mesh_coarse);
        coarse_name = mesh_coarse;
      } else if (!mesh_box.empty()) {
        // Six numbers: the lower corner, then the upper one.
        std::size_t third = 0;
        for (int k = 0; k < 3 && third != std::string::npos; ++k) {
          third = mesh_box.find(',', third);
          if (third != std::string::npos) ++third;
        }
        if (third == std::string::npos) throw CLI::ValidationError("--box", "expects X0,Y0,Z0,X1,Y1,Z1");
        const auto lo = triple<double>(mesh_box.substr(0, third - 1), "--box");
        const auto hi = triple<double>(mesh_box.substr(third), "--box");
        dfn::io::BoxSpec spec;
        spec.min = {lo[0], lo[1], lo[2]};
        spec.max = {hi[0], hi[1], hi[2]};
        if (!mesh_cells.empty()) spec.cells = triple<int>(mesh_cells, "--cells");
        spec.type = dfn::io::cell_type_from_box_name(mesh_cell_type);
        coarse = dfn::io::generate_box(spec);
        coarse_name = "box " + mesh_box;
        generated = true;
      } else if (cfg && cfg->grid) {
        dfn::io::BoxSpec spec;
        spec.min = cfg->grid->box.min;
        spec.max = cfg->grid->box.max;
        spec.cells = cfg->grid->cells;
        spec.type = cfg->grid->cell_type;
        coarse = dfn::io::generate_box(spec);
        coarse_name = mesh_config + " (PZGenGrid)";
        generated = true;
      } else if (cfg && !cfg->mesh.empty()) {
        coarse = read_with_progress(cfg->mesh);
        coarse_name = cfg->mesh;
      } else {
        throw CLI::ValidationError("mesh", "no coarse mesh: give CONFIG with PZGenGrid or Mesh, --coarse, or --box");
      }
      const int pre_refine = mesh_pre_refine >= 0 ? mesh_pre_refine : (cfg ? cfg->pre_refine : 0);
      if (pre_refine > 0) coarse = dfn::mesher::refine_uniformly(coarse, pre_refine);
      // A file is checked as mesher input (orientation, conformity); a generated box is not.
      std::vector<std::string> coarse_warnings;
      if (!generated) {
        dfn::mesher::CoarseMesh prepared = dfn::mesher::prepare_coarse_mesh(coarse);
        coarse_warnings = std::move(prepared.warnings);
      }
      // Fractures: --fractures, else the config's.
      dfn::io::FractureList fractures;
      dfn::io::FractureReadOptions fro;
      fro.renumber_duplicate_indices = mesh_renumber;
      if (!mesh_fractures.empty()) fractures = dfn::io::read_fractures(mesh_fractures, fro);
      else if (cfg) fractures = cfg->fractures;
      else throw CLI::ValidationError("mesh", "no fractures: give CONFIG or --fractures");
      if (!mesh_limit.empty()) {
        const auto limit = mesh_limit == "recovered" ? dfn::io::FractureLimit::Recovered
                           : mesh_limit == "extended" ? dfn::io::FractureLimit::Extended
                                                      : dfn::io::FractureLimit::Truncated;
        for (auto& f : fractures.fractures) f.limit = limit;
      }
      dfn::mesher::TwoScaleOptions mo;
      mo.tol_dist = mesh_tol_dist >= 0 ? mesh_tol_dist : (cfg && cfg->tol_dist ? *cfg->tol_dist : 1e-4);
      mo.tol_angle = mesh_tol_angle >= 0 ? mesh_tol_angle : (cfg && cfg->tol_angle ? *cfg->tol_angle : 1e-4);
      if (mesh_min_dihedral >= 0) mo.min_dihedral = mesh_min_dihedral;
      mo.names = mesh_names == "dfnmesh" ? dfn::mesher::OutputNames::Dfnmesh : dfn::mesher::OutputNames::Dfnkit;
      mo.quality = mesh_quality;
      if (tty) mo.progress = [](const std::string& s) { std::fprintf(stderr, "\r\033[Kdfnconvert: %s", s.c_str()); };
      std::string out_path = mesh_out;
      if (out_path.empty()) {
        if (mesh_config.empty()) throw CLI::ValidationError("mesh", "-o OUT is required without CONFIG");
        const std::size_t dot = mesh_config.find_last_of('.');
        out_path = (dot == std::string::npos ? mesh_config : mesh_config.substr(0, dot)) + ".msh";
      }
      dfn::io::MeshWriteOptions wo;
      wo.format = !mesh_format.empty() ? *dfn::io::parse_mesh_format(mesh_format) : dfn::io::format_from_extension(out_path);
      wo.binary = mesh_binary;
      const double seconds_read = std::chrono::duration<double>(Clock::now() - t_read).count();
      dfn::mesher::TwoScaleResult result = dfn::mesher::build_two_scale_mesh(coarse, fractures, mo);
      if (tty) std::fprintf(stderr, "\r\033[K");
      const auto t_write = Clock::now();
      {
        Progress p("writing " + out_path);
        wo.progress = p.callback();
        dfn::io::write_mesh(result.mesh, out_path, wo);
      }
      const double seconds_write = std::chrono::duration<double>(Clock::now() - t_write).count();
      for (const auto& w : fractures.warnings) std::cerr << "dfnconvert: warning: " << w << '\n';
      for (const auto& w : coarse_warnings) std::cerr << "dfnconvert: warning: " << w << '\n';
      for (const auto& w : result.stats.warnings) std::cerr << "dfnconvert: warning: " << w << '\n';
      const auto& st = result.stats;
      std::cerr << "dfnconvert: " << out_path << ": " << st.tetrahedra << " tetrahedra in " << st.coarse_elements
                << " coarse elements (" << coarse_name << "), " << fractures.fractures.size() << " fractures, "
                << st.fracture_triangles << " fracture triangles, " << st.intersection_edges
                << " intersection edges; gamma min " << st.gamma_min << " mean " << st.gamma_mean << '\n';
      if (!mesh_stats.empty()) {
        std::string json = dfn::mesher::stats_to_json(st);
        // The reader's and writer's times belong to the command, not the library.
        const std::size_t at = json.find("\"seconds\": {") + 12;
        json.insert(at, "\"read\": " + std::to_string(seconds_read) + ", \"write\": " + std::to_string(seconds_write) + ", ");
        dfn::io::AtomicOutputFile f(mesh_stats);
        f.stream() << json;
        f.commit();
      }
      return kOk;
    }
    if (check->parsed()) {
      const dfn::io::Mesh mesh = read_with_progress(check_path);
      const dfn::io::MeshCheckReport report = dfn::io::check_mesh(mesh);
      std::cout << check_path << ":\n" << dfn::io::format_report(report);
      if (!check_two_scale && check_fractures.empty() && check_coarse.empty()) return report.ok() ? kOk : kBadInput;
      dfn::io::TwoScaleCheckOptions o;
      o.names = check_names == "dfnmesh" ? dfn::io::GroupNames::Dfnmesh : dfn::io::GroupNames::Dfnkit;
      std::optional<dfn::io::Mesh> coarse;
      if (!check_coarse.empty()) {
        coarse = read_with_progress(check_coarse);
        o.coarse = &*coarse;
      }
      dfn::io::FractureList fractures;
      std::string tol_source = "default";
      if (!check_fractures.empty()) {
        if (dfn::io::fracture_format_from_path(check_fractures) == dfn::io::FractureFormat::Json) {
          // A thesis configuration also carries TolDist; its "Mesh" need not exist here.
          dfn::io::DfnConfigOptions co;
          co.require_mesh_file = false;
          co.fractures.renumber_duplicate_indices = check_renumber;
          dfn::io::DfnConfig cfg = dfn::io::read_dfn_config(check_fractures, co);
          fractures = std::move(cfg.fractures);
          if (cfg.tol_dist) {
            o.tol_dist = *cfg.tol_dist;
            tol_source = "TolDist of " + check_fractures;
          }
          if (cfg.tol_angle) o.tol_angle = *cfg.tol_angle;
        } else {
          dfn::io::FractureReadOptions fo;
          fo.renumber_duplicate_indices = check_renumber;
          fractures = dfn::io::read_fractures(check_fractures, fo);
        }
        o.fractures = &fractures;
      }
      if (check_tol_angle >= 0) o.tol_angle = check_tol_angle;
      if (check_tol_dist >= 0) {
        o.tol_dist = check_tol_dist;
        tol_source = "--tol-dist";
      }
      const dfn::io::TwoScaleCheckReport two = dfn::io::check_two_scale_mesh(mesh, o);
      std::cout << "two-scale check of " << check_path;
      if (!check_coarse.empty()) std::cout << " against coarse mesh " << check_coarse;
      if (!check_fractures.empty())
        std::cout << " with fractures " << check_fractures << " (" << fractures.fractures.size()
                  << " fractures, tol_dist " << o.tol_dist << " from " << tol_source << ")";
      std::cout << ", " << dfn::io::to_string(o.names) << " names:\n" << dfn::io::format_report(two);
      return report.ok() && two.ok() ? kOk : kBadInput;
    }
  } catch (const dfn::kernel::InputError& e) {
    std::cerr << "dfnconvert: " << e.what() << '\n';
    return kBadInput;
  } catch (const dfn::io::FileError& e) {
    std::cerr << "dfnconvert: " << e.what() << '\n';
    return kBadInput;
  } catch (const CLI::ValidationError& e) {
    std::cerr << "dfnconvert: " << e.what() << '\n';
    return kUsage;
  } catch (const std::bad_alloc&) {
    std::cerr << "dfnconvert: out of memory\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "dfnconvert: internal error: " << e.what() << '\n';
    return kInternal;
  }
  return kUsage;
}
