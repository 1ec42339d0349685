// dfnconvert generate: a stochastic fracture network from families (dfnkit::generator),
// written as a PorePy CSV or thesis JSON fracture list.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "common.h"
#include "dfnkit/generator/generate_network.h"
#include "dfnkit/io/atomic_file.h"
#include "dfnkit/io/box.h"
#include "dfnkit/io/fracture_write.h"
#include "dfnkit/generator/parameters_json.h"

namespace dfnconvert {

namespace {

const char* kGenerateExamples = R"(Examples:
  # 200 fractures of one Fisher family, power-law radii, in a 10 m box:
  dfnconvert generate --domain 0,0,0,10,10,10 --seed 7 --family kappa=20,trend=45,plunge=30,alpha=2.5,min_radius=0.5,max_radius=5,count=200 -o net.csv
  # Families from a parameter file (examples/families.json), FRAM-like rejection at h = 0.05,
  # written as a thesis JSON that `dfnconvert mesh net.json` meshes on a 10x10x10 grid:
  dfnconvert generate examples/families.json --min-distance 0.05 --cells 10,10,10 -o net.json
Family keys (file "families" entries or --family key=value,...): name; orientation (fisher|uniform),
kappa, trend+plunge or theta+phi (dfnWorks) or strike+dip, beta (in-plane rotation, default
random); distribution (tpl|lognormal|constant), alpha, min_radius, max_radius, log_mean, log_std,
radius; shape (ellipse|rectangle), number_of_points, aspect_ratio; count or p32; domain.
Angles in degrees. See docs/dfnconvert.md.)";

dfn::Box domain_option(const std::string& text) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(part, &used));
      if (used != part.size()) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      throw CLI::ValidationError("--domain", "'" + part + "' is not a number");
    }
  }
  if (v.size() != 6) throw CLI::ValidationError("--domain", "expects six numbers X0,Y0,Z0,X1,Y1,Z1");
  return {{v[0], v[1], v[2]}, {v[3], v[4], v[5]}};
}

dfn::generator::GeneratorParameters generator_parameters(const GenerateCommandLine& cli) {
  dfn::generator::GeneratorParameters p;
  if (!cli.params.empty()) p = dfn::generator::read_generator_file(cli.params);
  for (std::size_t k = 0; k < cli.families.size(); ++k)
    p.families.push_back(dfn::generator::family_from_json(dfn::generator::family_spec_object(cli.families[k]), "--family " + cli.families[k]));
  if (!cli.domain.empty()) p.domain = domain_option(cli.domain);
  if (cli.seed) p.seed = *cli.seed;
  if (cli.min_distance >= 0) p.rejection.min_distance = cli.min_distance;
  if (cli.max_attempts > 0) p.max_attempts_per_fracture = cli.max_attempts;
  if (!cli.limit.empty()) p.limit = *dfn::parse_fracture_limit(cli.limit);
  return p;
}

nlohmann::json report_json(const dfn::generator::GeneratorReport& r, double seconds) {
  nlohmann::json j = dfn::generator::report_json(r);
  j["seconds"] = seconds;
  return j;
}

void print_report(const dfn::generator::GeneratorReport& r, double seconds) {
  std::printf("generated %d fractures from %lld candidates (%lld rejected, %lld pair tests) in %.3f s\n", r.fractures,
              (long long)r.candidates, (long long)r.rejected, (long long)r.pair_tests, seconds);
  for (const auto& f : r.families) {
    std::printf("  %s: %d accepted of %lld, P32 %.6g, %s", f.name.c_str(), f.accepted, (long long)f.candidates, f.p32,
                f.reached ? "intensity reached" : "STOPPED SHORT of its intensity");
    for (int k = 1; k < dfn::generator::kRejectionReasons; ++k)
      if (f.rejected[std::size_t(k)])
        std::printf(", %s %lld", dfn::generator::to_string(dfn::generator::RejectionReason(k)),
                    (long long)f.rejected[std::size_t(k)]);
    std::printf("\n");
  }
}

}  // namespace

CLI::App* add_generate_command(CLI::App& app, GenerateCommandLine& cli) {
  auto* g = app.add_subcommand("generate",
                               "Generate a stochastic fracture network (families: Fisher or uniform orientations, "
                               "power-law, log-normal or constant sizes, P32 or counts) as a .csv or .json list");
  g->add_option("PARAMS", cli.params, "Parameter file (JSON: domain, seed, min_distance, families)")->check(CLI::ExistingFile);
  g->add_option("--family", cli.families, "A family as key=value,... (repeatable; added after the file's)")
      ->allow_extra_args(false);
  g->add_option("--domain", cli.domain, "Domain box X0,Y0,Z0,X1,Y1,Z1 (default: the file's, else 0,0,0,1,1,1)");
  g->add_option("--seed", cli.seed, "Random seed: the same seed gives the same network (default: the file's, else 1)")
      ->check(CLI::NonNegativeNumber);
  g->add_option("--min-distance,--h", cli.min_distance,
                "FRAM-like rejection at this distance h (0: off; default: the file's, else 0)")
      ->check(CLI::NonNegativeNumber);
  g->add_option("--max-attempts", cli.max_attempts,
                "Consecutive rejections after which a family stops short (default: the file's, else 1000)")
      ->check(CLI::PositiveNumber);
  g->add_option("--limit", cli.limit, "Limit the fractures carry in JSON output (default recovered)")
      ->check(CLI::IsMember({"recovered", "extended", "truncated"}));
  g->add_option("-o,--output", cli.out, "Output fracture list: .csv (PorePy, with the domain row) or .json (thesis form)")
      ->required();
  g->add_option("--cells", cli.cells, "JSON output: add a PZGenGrid of the domain with NX,NY,NZ cells");
  g->add_option("--cell-type", cli.cell_type, "Cells of that grid: hex, tet, prism or pyramid")
      ->check(CLI::IsMember({"hex", "tet", "prism", "pyramid"}))
      ->capture_default_str();
  g->add_option("--tol-dist", cli.tol_dist, "JSON output: TolDist to write (default: none)")->check(CLI::NonNegativeNumber);
  g->add_option("--tol-angle", cli.tol_angle, "JSON output: TolAngle to write, radians (default: none)")
      ->check(CLI::Range(0.0, 1.5707963267948966));
  g->add_option("--report", cli.report, "Write the generation report (counts, rejections by reason, P32) as JSON");
  g->add_flag("--quiet", cli.quiet, "Do not print the report");
  g->footer(kGenerateExamples);
  return g;
}

int run_generate(const GenerateCommandLine& cli) {
  const dfn::generator::GeneratorParameters p = generator_parameters(cli);
  const auto start = std::chrono::steady_clock::now();
  const dfn::generator::GeneratedNetwork net = dfn::generator::generate_network(p);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  dfn::io::FractureJsonWriteOptions json;
  if (!cli.cells.empty()) {
    dfn::io::GridSpec grid;
    grid.box = p.domain;
    grid.cells = integer_triple(cli.cells, "--cells");
    for (int n : grid.cells)
      if (n < 1) throw CLI::ValidationError("--cells", "every count must be at least 1");
    grid.cell_type = dfn::io::cell_type_from_box_name(cli.cell_type);
    json.grid = grid;
  }
  if (cli.tol_dist >= 0) json.tol_dist = cli.tol_dist;
  if (cli.tol_angle >= 0) json.tol_angle = cli.tol_angle;
  dfn::io::write_fractures(net.fractures, cli.out, json);
  if (!cli.report.empty()) {
    dfn::io::AtomicOutputFile file(cli.report);
    file.stream() << report_json(net.report, seconds).dump(2) << '\n';
    file.commit();
  }
  if (!cli.quiet) print_report(net.report, seconds);
  std::fflush(stdout);
  if (!net.report.complete)
    std::cerr << "dfnconvert: warning: a family stopped short of its intensity (see the report)\n";
  return kOk;
}

}  // namespace dfnconvert
