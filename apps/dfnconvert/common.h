#pragma once
// What the subcommands of dfnconvert share: exit codes, the progress line, reading a mesh
// with it, number parsing and printing for options.

#include <array>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "dfnkit/io/mesh_io.h"

namespace dfnconvert {

/// Exit codes: success, bad input (unreadable file, invalid content, a check that found
/// problems, a fracture that cannot be inserted), usage error, internal error (a bug).
inline constexpr int kOk = 0, kBadInput = 1, kUsage = 2, kInternal = 3;

/// How much goes to stderr besides errors: 0 (-q: nothing), 1 (default: warnings, the
/// summary, progress), 2 (-v: also every stage of the mesher, with times).
void set_verbosity(int level);
int verbosity();

/// The mesher's stage reports: on a terminal one line redrawn in place; otherwise (a batch
/// log) one line per stage, and within a long stage (fracture i/n) at most one line every
/// 2 seconds, each with the seconds since the start; -v prints every report, -q none.
std::function<void(const std::string&)> stage_reporter();

/// Progress on stderr: on a terminal a line redrawn at most every 1%; otherwise a line at
/// most every 2 seconds ("reading FILE 40%"); nothing with -q.
class Progress {
 public:
  explicit Progress(std::string what);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  /// The callback to hand to a reader or writer (empty when stderr is not a terminal).
  std::function<void(double)> callback();

 private:
  std::string what_;
  bool enabled_;
  bool tty_;
  bool shown_ = false;
  int last_ = -1;
  double last_line_ = 0;  // seconds since the start, when not on a terminal
};

/// --project-to-plane (mesh, check) moves corners at most this fraction of the fracture's diameter.
inline constexpr double kProjectToPlaneTolerance = 1e-3;

/// Is stderr a terminal (progress lines are drawn only then)?
bool stderr_is_terminal();

/// read_mesh with a progress line.
dfn::io::Mesh read_with_progress(const std::string& path);

/// "a,b,c" into three numbers; CLI::ValidationError naming `option` when it is not that.
std::array<double, 3> number_triple(const std::string& text, const char* option);
std::array<int, 3> integer_triple(const std::string& text, const char* option);

/// The format an output name asks for: "-" is .msh 4.1, else format_from_extension.
dfn::io::MeshFormat output_format(const std::string& path);

/// Throws CLI::ValidationError when two of the given outputs (option, path; empty paths
/// are not given) name the same file or both standard output.
void check_distinct_outputs(const std::vector<std::pair<std::string, std::string>>& outputs);

/// The options that answer an input error, for a second line after its message: the
/// reader's messages name what is wrong, not the command line ("" when none applies).
std::string hint_for(const std::string& message);

/// A default for help texts, shortest first: 1e-4 as "1e-4", 0 as "0".
std::string default_text(double value);

}  // namespace dfnconvert
