// dfnconvert report: the two-scale check of a mesh as one HTML page to look at (histograms of
// gamma and SICN, a table per fracture, a view of the fracture surfaces; report_html.h).
#include <iostream>

#include "commands.h"
#include "common.h"
#include "dfnkit/io/atomic_file.h"
#include "dfnkit/io/report_html.h"

namespace dfnconvert {

CLI::App* add_report_command(CLI::App& app, ReportCommandLine& cli) {
  auto* report = app.add_subcommand(
      "report",
      "Write an HTML report of a two-scale mesh: summary and check verdict, histograms of gamma and SICN at "
      "fractures and in the bulk, a table per fracture, a view of the fracture surfaces (one self-contained file)");
  report->add_option("MESH", cli.check.mesh, "Mesh to report on (any readable format)")->required()->check(CLI::ExistingFile);
  report->add_option("-o,--output", cli.out, "HTML file to write (\"-\": standard output)")->required();
  report->add_option("--title", cli.title, "Heading of the page (default: \"dfnkit report: MESH\")");
  report->add_option("--max-view-triangles", cli.max_view_triangles,
                     "Fracture triangles the view draws one by one; above this it draws patches of them, each its "
                     "outline (default " + std::to_string(cli.max_view_triangles) + ")")
      ->check(CLI::PositiveNumber);
  add_two_scale_check_options(*report, cli.check);
  report->footer(
      "The check runs as `dfnconvert check MESH` with the same options; the report is written (exit 0)\n"
      "whatever its verdict, which the page shows.\n"
      "Examples:\n"
      "  dfnconvert -q mesh --fractures examples/two_fractures.csv --cells 4,4,4 -o report_example.msh\n"
      "  dfnconvert report report_example.msh --fractures examples/two_fractures.csv -o report_example.html");
  return report;
}

int run_report(const ReportCommandLine& cli) {
  dfn::io::AtomicOutputFile out(cli.out);  // fails before the work when the folder is missing
  const dfn::io::Mesh mesh = read_with_progress(cli.check.mesh);
  TwoScaleCheckInputs in;
  const dfn::io::TwoScaleCheckOptions o = two_scale_check_options(cli.check, in);
  const dfn::io::TwoScaleCheckReport check = dfn::io::check_two_scale_mesh(mesh, o);
  dfn::io::HtmlReportOptions ro;
  ro.title = cli.title.empty() ? "dfnkit report: " + cli.check.mesh : cli.title;
  ro.mesh_name = cli.check.mesh;
  ro.fractures_name = cli.check.fractures;
  ro.max_view_triangles = cli.max_view_triangles;
  ro.check_settings = "tol_dist " + default_text(o.tol_dist) + " (" + in.tol_source + "), tol_angle " +
                      default_text(o.tol_angle) + ", min_gamma " + default_text(o.min_gamma) + ", " +
                      dfn::io::to_string(o.names) + " names" + (o.limit ? ", limit " + cli.check.limit : "") +
                      (cli.check.coarse.empty() ? "" : ", coarse mesh " + cli.check.coarse);
  out.stream() << dfn::io::html_report(mesh, check, ro);
  out.commit();
  if (verbosity() > 0)
    std::cerr << "dfnconvert: wrote " << dfn::io::output_name(cli.out) << ": " << check.tetrahedra << " tetrahedra, "
              << check.fractures.size() << " fracture groups, gamma min " << check.gamma.min() << ", two-scale check "
              << (check.ok() ? "ok" : "FAILED (" + std::to_string(check.problems.size()) + " problems)") << '\n';
  return kOk;
}

}  // namespace dfnconvert
