// dfnconvert check: a volume mesh's validity and, with fractures, a coarse mesh or
// --two-scale, the two-scale mesh contract.
#include <iostream>

#include "common.h"
#include "commands.h"
#include "dfnkit/io/fracture_list.h"
#include "dfnkit/io/mesh_check.h"
#include "dfnkit/io/two_scale_check.h"

namespace dfnconvert {

CLI::App* add_check_command(CLI::App& app, CheckCommandLine& cli) {
  auto* check = app.add_subcommand(
      "check",
      "Check a volume mesh: positive volumes, conformity, no duplicate nodes; with --fractures, --coarse or "
      "--two-scale also the two-scale mesh contract (fracture groups, boundaries, intersections, coarse ids, "
      "skeleton, domain boundary)");
  check->add_option("MESH", cli.mesh, "Mesh to check (any readable format)")->required()->check(CLI::ExistingFile);
  add_two_scale_check_options(*check, cli);
  check->add_flag("--two-scale", cli.two_scale,
                  "Run the two-scale check on the mesh alone (implied by --fractures and --coarse)");
  check->footer(
      "Examples:\n"
      "  dfnconvert check examples/coarse.msh\n"
      "  dfnconvert mesh --coarse examples/coarse.msh --fractures examples/two_fractures.csv -o check_example.msh\n"
      "  dfnconvert check check_example.msh --fractures examples/two_fractures.csv --coarse examples/coarse.msh\n"
      "Default --tol-dist: the JSON configuration's TolDist, else " +
      default_text(dfn::io::kDefaultCheckTolDist) + ".");
  return check;
}

void add_two_scale_check_options(CLI::App& command, CheckCommandLine& cli) {
  CLI::App* check = &command;
  auto* fractures_opt =
      check->add_option("--fractures", cli.fractures,
                        "Fracture list the mesh was made from (.json thesis configuration or list, .csv, .geo, .dat of dfnWorks): "
                        "every fracture needs a surface group whose vertices lie within --tol-dist of its plane")
          ->check(CLI::ExistingFile);
  add_fracture_format_option(*check, cli.fracture_format);
  check->add_option("--coarse", cli.coarse, "Coarse mesh the fine mesh refines: coarse ids, volumes, containment, boundary")
      ->check(CLI::ExistingFile);
  check->add_option("--tol-angle", cli.tol_angle,
                    "TolAngle the mesh was made with, in radians (default: the JSON file's, else " +
                        default_text(dfn::kDefaultTolAngle) +
                        "): vertices that a TolAngle snap moved are accepted within 2 tan(TolAngle) x their longest "
                        "edge")
      ->check(CLI::Range(0.0, 1.5707963267948966));
  check->add_option("--tol-dist", cli.tol_dist,
                    "Largest distance of a fracture vertex to its plane (default: the JSON file's TolDist, else " +
                        default_text(dfn::io::kDefaultCheckTolDist) + ")")
      ->check(CLI::NonNegativeNumber)
      ->needs(fractures_opt);
  check->add_option("--limit", cli.limit,
                    "Limit every fracture was meshed with (as `mesh --limit`; default: each fracture's own): "
                    "recovered and extended surfaces are held against the polygon's area inside the domain")
      ->check(CLI::IsMember({"recovered", "extended", "truncated"}))
      ->needs(fractures_opt);
  check->add_option("--min-gamma", cli.min_gamma,
                    "Tetrahedra with gamma below this are near-degenerate errors (default " +
                        default_text(dfn::io::kDefaultCheckMinGamma) + ")")
      ->check(CLI::Range(0.0, 1.0));
  check->add_option("--names", cli.names,
                    "Group names: dfnkit (fracture_<i>, fracture_<i>_boundary, intersection_<i>_<j>) or dfnmesh "
                    "(Fracture<i>, BCfrac<i>, fracIntersection_<i>_<j>); default dfnkit")
      ->check(CLI::IsMember({"dfnkit", "dfnmesh"}));
  check->add_flag("--renumber-duplicates", cli.renumber,
                  "Renumber repeated fracture indices as `mesh --renumber-duplicates` does");
  check->add_option("--planarity-tol", cli.planarity_tol,
                    "Largest distance of a fracture corner from its plane, as a fraction of its diameter (as `mesh "
                    "--planarity-tol`)")
      ->check(CLI::Range(0.0, 0.1));
  check->add_flag("--project-to-plane", cli.project_to_plane,
                  "Project nearly planar fractures onto their best-fit plane, as `mesh --project-to-plane`");
}

namespace {

// The fracture list of --fractures. A thesis configuration also carries TolDist and
// TolAngle, which go to `o` (`tol_source` then names the file); its "Mesh" need not exist.
dfn::io::FractureList read_check_fractures(const CheckCommandLine& cli, dfn::io::TwoScaleCheckOptions& o,
                                           std::string& tol_source) {
  dfn::io::FractureReadOptions fo;
  fo.renumber_duplicate_indices = cli.renumber;
  if (cli.planarity_tol >= 0) fo.planarity_tolerance = cli.planarity_tol;
  if (cli.project_to_plane) fo.project_to_plane = kProjectToPlaneTolerance;
  const auto format = cli.fracture_format.empty() ? dfn::io::fracture_format_from_path(cli.fractures)
                                                  : dfn::io::parse_fracture_format(cli.fracture_format);
  if (format != dfn::io::FractureFormat::Json) return read_fracture_option(cli.fractures, cli.fracture_format, fo);
  dfn::io::DfnConfigOptions co;
  co.require_mesh_file = false;
  co.fractures = fo;
  dfn::io::DfnConfig cfg = dfn::io::read_dfn_config(cli.fractures, co);
  if (cfg.tol_dist) {
    o.tol_dist = *cfg.tol_dist;
    tol_source = "TolDist of " + cli.fractures;
  }
  if (cfg.tol_angle) o.tol_angle = *cfg.tol_angle;
  return std::move(cfg.fractures);
}

}  // namespace

dfn::io::TwoScaleCheckOptions two_scale_check_options(const CheckCommandLine& cli, TwoScaleCheckInputs& in) {
  dfn::io::TwoScaleCheckOptions o;
  o.names = cli.names == "dfnmesh" ? dfn::io::GroupNames::Dfnmesh : dfn::io::GroupNames::Dfnkit;
  if (!cli.coarse.empty()) {
    in.coarse = read_with_progress(cli.coarse);
    o.coarse = &*in.coarse;
  }
  if (!cli.fractures.empty()) {
    in.fractures = read_check_fractures(cli, o, in.tol_source);
    o.fractures = &in.fractures;
  }
  if (cli.tol_angle >= 0) o.tol_angle = cli.tol_angle;
  if (cli.min_gamma >= 0) o.min_gamma = cli.min_gamma;
  if (!cli.limit.empty()) o.limit = dfn::parse_fracture_limit(cli.limit);
  if (cli.tol_dist >= 0) {
    o.tol_dist = cli.tol_dist;
    in.tol_source = "--tol-dist";
  }
  return o;
}

int run_check(const CheckCommandLine& cli) {
  const dfn::io::Mesh mesh = read_with_progress(cli.mesh);
  const dfn::io::MeshCheckReport report = dfn::io::check_mesh(mesh);
  std::cout << cli.mesh << ":\n" << dfn::io::format_report(report);
  if (!cli.two_scale && cli.fractures.empty() && cli.coarse.empty()) return report.ok() ? kOk : kBadInput;
  TwoScaleCheckInputs in;
  const dfn::io::TwoScaleCheckOptions o = two_scale_check_options(cli, in);
  const dfn::io::TwoScaleCheckReport two = dfn::io::check_two_scale_mesh(mesh, o);
  std::cout << "two-scale check of " << cli.mesh;
  if (!cli.coarse.empty()) std::cout << " against coarse mesh " << cli.coarse;
  if (!cli.fractures.empty())
    std::cout << " with fractures " << cli.fractures << " (" << in.fractures.fractures.size() << " fractures, tol_dist "
              << o.tol_dist << " from " << in.tol_source << ")";
  std::cout << ", " << dfn::io::to_string(o.names) << " names:\n" << dfn::io::format_report(two);
  return report.ok() && two.ok() ? kOk : kBadInput;
}

}  // namespace dfnconvert
