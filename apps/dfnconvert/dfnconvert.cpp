// dfnconvert: two-scale DFN meshing, mesh format conversion and mesh checks. Exit codes:
// 0 success, 1 bad input (unreadable file, invalid content, a check that found problems,
// a fracture that cannot be inserted), 2 usage error, 3 internal error (a bug: please
// report). The subcommands are in convert_command.cpp, check_command.cpp, mesh_command.cpp
// and generate_command.cpp (commands.h).

#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "commands.h"
#include "common.h"
#include "dfnkit/io/parse_error.h"
#include "dfnkit/io/temporary_files.h"
#include "dfnkit/kernel/error.h"

#ifndef DFNKIT_VERSION
#define DFNKIT_VERSION "unknown"
#endif

using namespace dfnconvert;

namespace {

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

// Runs `command`, mapping what it throws to a message on stderr and an exit code.
template <class Command>
int run_reporting_errors(Command command) {
  try {
    return command();
  } catch (const dfn::kernel::InputError& e) {
    std::cerr << "dfnconvert: " << e.what() << '\n';
    if (const std::string hint = hint_for(e.what()); !hint.empty()) std::cerr << "dfnconvert: hint: " << hint << '\n';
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
}

}  // namespace

int main(int argc, char** argv) {
  use_huge_pages(argv);
  dfn::io::remove_temporaries_on_signals();
  CLI::App app{"dfnconvert: convert and check meshes for discrete fracture network models (dfnkit " DFNKIT_VERSION ")"};
  app.set_version_flag("--version", std::string("dfnconvert (dfnkit) ") + DFNKIT_VERSION);
  app.require_subcommand(1);
  app.fallthrough();  // -q and -v after the subcommand too
  bool quiet = false, verbose = false;
  auto* quiet_flag = app.add_flag("-q,--quiet", quiet, "Errors and warnings only: no progress, no summary");
  app.add_flag("-v,--verbose", verbose, "Every stage of the mesher on its own line, with the seconds since the start")
      ->excludes(quiet_flag);
  app.footer(
      "Examples:\n"
      "  dfnconvert mesh --fractures examples/two_fractures.csv --cells 4,4,4 -o two_fractures.msh\n"
      "  dfnconvert check two_fractures.msh --fractures examples/two_fractures.csv\n"
      "  dfnconvert info two_fractures.msh\n"
      "  dfnconvert convert two_fractures.msh two_fractures.vtu\n"
      "  dfnconvert report two_fractures.msh --fractures examples/two_fractures.csv -o two_fractures.html\n"
      "Run dfnconvert SUBCOMMAND --help for its options and examples.\n\n"
      "Exit codes: 0 success, 1 bad input or a failed check, 2 usage error, 3 internal error.\n"
      "Messages go to stderr. Output files are written to a temporary name beside the target\n"
      "and renamed (through a symbolic link: the link stays), so a failed or interrupted run\n"
      "leaves no partial file; \"-\" is standard output, and devices and FIFOs are written\n"
      "directly. With several outputs (-o and --stats) none appears unless all were written.");
  ConvertCommandLine convert_cli;
  CheckCommandLine check_cli;
  MeshCommandLine mesh_cli;
  InfoCommandLine info_cli;
  CLI::App* convert = add_convert_command(app, convert_cli);
  CLI::App* check = add_check_command(app, check_cli);
  CLI::App* mesh = add_mesh_command(app, mesh_cli);
  GenerateCommandLine generate_cli;
  CLI::App* generate = add_generate_command(app, generate_cli);
  CLI::App* info = add_info_command(app, info_cli);
  ReportCommandLine report_cli;
  CLI::App* report = add_report_command(app, report_cli);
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
  set_verbosity(quiet ? 0 : verbose ? 2 : 1);
  return run_reporting_errors([&] {
    if (convert->parsed()) return run_convert(convert_cli);
    if (mesh->parsed()) return run_mesh(mesh_cli);
    if (check->parsed()) return run_check(check_cli);
    if (generate->parsed()) return run_generate(generate_cli);
    if (info->parsed()) return run_info(info_cli);
    if (report->parsed()) return run_report(report_cli);
    return kUsage;
  });
}
