#pragma once
// dfnconvert's subcommands: for each, what its command line holds, the function that
// declares its options on the app (in help order), and the function that runs it and
// returns the exit code (common.h). Errors are thrown; main maps them to exit codes.

#include <optional>
#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "dfnkit/io/fracture_json.h"
#include "dfnkit/io/report_html.h"
#include "dfnkit/io/two_scale_check.h"
#include "dfnkit/mesher/parameters.h"

namespace dfnconvert {

// --- convert ------------------------------------------------------------------------------
struct ConvertCommandLine {
  std::string in, out, format;
  std::string vtu_compression;  ///< --vtu-compression (vtk_output.h); empty: not given
  bool binary = false, ascii = false;
};
CLI::App* add_convert_command(CLI::App& app, ConvertCommandLine& cli);
int run_convert(const ConvertCommandLine& cli);

// --- check --------------------------------------------------------------------------------
struct CheckCommandLine {
  std::string mesh, fractures, coarse, names = "dfnkit", limit;
  std::string fracture_format;           ///< --fracture-format; empty: by extension
  double tol_dist = -1, tol_angle = -1;  ///< -1: not given
  double min_gamma = -1;                 ///< -1: not given
  bool two_scale = false, renumber = false;
  double planarity_tol = -1;        ///< --planarity-tol; -1: the reader's default
  bool project_to_plane = false;    ///< --project-to-plane (as mesh's)
};
CLI::App* add_check_command(CLI::App& app, CheckCommandLine& cli);
/// --fracture-format (json, csv, geo, dfnworks): the fracture list's format whatever its
/// extension (`--format` names the output mesh's). Shared by mesh and check.
void add_fracture_format_option(CLI::App& command, std::string& format);
/// Reads --fractures in --fracture-format, else by its extension.
dfn::io::FractureList read_fracture_option(const std::string& path, const std::string& format,
                                           const dfn::io::FractureReadOptions& options);
int run_check(const CheckCommandLine& cli);
/// The two-scale check's options (--fractures, --coarse, tolerances, --names, ...) on
/// `command`: shared by check and report.
void add_two_scale_check_options(CLI::App& command, CheckCommandLine& cli);
/// What those options make the check read; it must outlive the options made from it.
struct TwoScaleCheckInputs {
  std::optional<dfn::io::Mesh> coarse;
  dfn::io::FractureList fractures;
  std::string tol_source = "default";  ///< where tol_dist came from, for messages
};
/// Reads the coarse mesh and fracture list the options name into `in`, and returns the
/// check's options.
dfn::io::TwoScaleCheckOptions two_scale_check_options(const CheckCommandLine& cli, TwoScaleCheckInputs& in);

// --- report (report_command.cpp) ----------------------------------------------------------
struct ReportCommandLine {
  CheckCommandLine check;  ///< MESH and the two-scale check's options
  std::string out, title;
  std::size_t max_view_triangles = dfn::io::HtmlReportOptions{}.max_view_triangles;
};
CLI::App* add_report_command(CLI::App& app, ReportCommandLine& cli);
int run_report(const ReportCommandLine& cli);

// --- info (info_command.cpp) -----------------------------------------------------------------
struct InfoCommandLine {
  std::string mesh;
};
CLI::App* add_info_command(CLI::App& app, InfoCommandLine& cli);
int run_info(const InfoCommandLine& cli);

// --- mesh ---------------------------------------------------------------------------------
struct MeshCommandLine {
  std::string config, coarse, box, cells, cell_type = "hex", fractures, out, limit, names = "dfnkit", stats, format;
  std::string max_memory;  ///< --max-memory; empty: the available memory
  std::string vtu_compression;  ///< --vtu-compression (vtk_output.h); empty: not given
  double planarity_tol = -1;                 ///< --planarity-tol; -1: the reader's default
  bool project_to_plane = false, strict = false, allow_no_fractures = false;
  std::string fracture_format;                              ///< --fracture-format; empty: by extension
  double tol_dist = -1, tol_angle = -1, min_dihedral = -1;  ///< -1: not given
  int pre_refine = -1;                                      ///< -1: not given
  bool binary = false, quality = false, renumber = false, allow_empty = false;
  bool no_optimize = false;                                 ///< --no-optimize
  int optimize_passes = -1;                                 ///< -1: not given
  double optimize_gamma = -1;                               ///< -1: not given
  int threads = 0;                                          ///< --threads; 0: all cores
};
CLI::App* add_mesh_command(CLI::App& app, MeshCommandLine& cli);
int run_mesh(const MeshCommandLine& cli);

// --- generate (generate_command.cpp) -----------------------------------------------------
struct GenerateCommandLine {
  std::string params, domain, limit, out, cells, cell_type = "hex", report;
  std::vector<std::string> families;
  std::optional<std::uint64_t> seed;
  double min_distance = -1, tol_dist = -1, tol_angle = -1;  ///< -1: not given
  int max_attempts = 0;                                     ///< 0: not given
  bool quiet = false;
};
CLI::App* add_generate_command(CLI::App& app, GenerateCommandLine& cli);
int run_generate(const GenerateCommandLine& cli);

/// The mesher's parameters: the defaults, then the configuration file's values (TolDist,
/// TolAngle), then the command line's. No progress callback.
dfn::mesher::Parameters mesh_parameters(const std::optional<dfn::io::DfnConfig>& config, const MeshCommandLine& cli);

}  // namespace dfnconvert
