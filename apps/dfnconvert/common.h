#pragma once
// What the subcommands of dfnconvert share: exit codes, the progress line, reading a mesh
// with it, number parsing and printing for options.

#include <array>
#include <functional>
#include <string>

#include "dfnkit/io/mesh_io.h"

namespace dfnconvert {

/// Exit codes: success, bad input (unreadable file, invalid content, a check that found
/// problems, a fracture that cannot be inserted), usage error, internal error (a bug).
inline constexpr int kOk = 0, kBadInput = 1, kUsage = 2, kInternal = 3;

/// A progress line on stderr, only when stderr is a terminal; redrawn at most every 1%.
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
  bool shown_ = false;
  int last_ = -1;
};

/// Is stderr a terminal (progress lines are drawn only then)?
bool stderr_is_terminal();

/// read_mesh with a progress line.
dfn::io::Mesh read_with_progress(const std::string& path);

/// "a,b,c" into three numbers; CLI::ValidationError naming `option` when it is not that.
std::array<double, 3> number_triple(const std::string& text, const char* option);
std::array<int, 3> integer_triple(const std::string& text, const char* option);

/// A default for help texts, shortest first: 1e-4 as "1e-4", 0 as "0".
std::string default_text(double value);

}  // namespace dfnconvert
