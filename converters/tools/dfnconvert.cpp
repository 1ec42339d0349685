// dfnconvert: mesh format conversion and mesh checks (the `mesh` subcommand comes with the
// mesher). Exit codes: 0 success, 1 bad input (unreadable file, invalid content, a check
// that found problems), 2 usage error, 3 internal error (a bug: please report it).

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "dfnkit/io/mesh_check.h"
#include "dfnkit/io/mesh_io.h"
#include "dfnkit/io/parse_error.h"
#include "dfnkit/kernel/error.h"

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

}  // namespace

int main(int argc, char** argv) {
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
  std::string check_path;
  auto* check = app.add_subcommand("check", "Check a volume mesh: positive volumes, conformity, no duplicate nodes");
  check->add_option("MESH", check_path, "Mesh to check (any readable format)")->required()->check(CLI::ExistingFile);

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
    if (check->parsed()) {
      const dfn::io::Mesh mesh = read_with_progress(check_path);
      const dfn::io::MeshCheckReport report = dfn::io::check_mesh(mesh);
      std::cout << check_path << ":\n" << dfn::io::format_report(report);
      return report.ok() ? kOk : kBadInput;
    }
  } catch (const dfn::kernel::InputError& e) {
    std::cerr << "dfnconvert: " << e.what() << '\n';
    return kBadInput;
  } catch (const dfn::io::FileError& e) {
    std::cerr << "dfnconvert: " << e.what() << '\n';
    return kBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "dfnconvert: out of memory\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "dfnconvert: internal error: " << e.what() << '\n';
    return kInternal;
  }
  return kUsage;
}
