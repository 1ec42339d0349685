#include "common.h"

#include <unistd.h>

#include <charconv>
#include <chrono>
#include <memory>
#include <filesystem>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <type_traits>

#include <CLI/CLI.hpp>

#include "dfnkit/io/fracture_list.h"
#include "dfnkit/io/output_target.h"

namespace dfnconvert {

namespace {

int g_verbosity = 1;
const auto g_start = std::chrono::steady_clock::now();
constexpr double kLogInterval = 2.0;  // seconds between progress lines in a batch log

double seconds_since_start() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - g_start).count();
}

}  // namespace

void set_verbosity(int level) { g_verbosity = level; }
int verbosity() { return g_verbosity; }

std::function<void(const std::string&)> stage_reporter() {
  if (g_verbosity == 0) return {};
  if (stderr_is_terminal() && g_verbosity == 1)
    return [](const std::string& s) { std::fprintf(stderr, "\r\033[Kdfnconvert: %s", s.c_str()); };
  // A log: one line per stage; the reports within a stage ("fracture 3/40") every 2 s.
  auto last_stage = std::make_shared<std::string>();
  auto last_line = std::make_shared<double>(-kLogInterval);
  return [last_stage, last_line](const std::string& s) {
    const std::string stage = s.substr(0, s.find(' '));
    const double now = seconds_since_start();
    if (g_verbosity < 2 && stage == *last_stage && now - *last_line < kLogInterval) return;
    *last_stage = stage;
    *last_line = now;
    std::fprintf(stderr, "dfnconvert: [%.1f s] %s\n", now, s.c_str());
  };
}

Progress::Progress(std::string what)
    : what_(std::move(what)), enabled_(g_verbosity > 0), tty_(stderr_is_terminal()) {}

Progress::~Progress() {
  if (enabled_ && tty_ && shown_) std::fprintf(stderr, "\r\033[K");
}

std::function<void(double)> Progress::callback() {
  if (!enabled_) return {};
  return [this](double f) {
    const int pct = int(f * 100);
    if (pct == last_) return;
    last_ = pct;
    if (!tty_) {
      const double now = seconds_since_start();
      if (now - last_line_ < kLogInterval) return;
      last_line_ = now;
      std::fprintf(stderr, "dfnconvert: [%.1f s] %s %d%%\n", now, what_.c_str(), pct);
      return;
    }
    shown_ = true;
    std::fprintf(stderr, "\r%s %3d%%", what_.c_str(), pct);
    std::fflush(stderr);
  };
}

bool stderr_is_terminal() { return ::isatty(2); }

dfn::io::Mesh read_with_progress(const std::string& path) {
  Progress p("reading " + path);
  return dfn::io::read_mesh(path, p.callback());
}

namespace {

template <class T>
std::array<T, 3> triple(const std::string& text, const char* option) {
  std::array<T, 3> v{};
  std::size_t pos = 0;
  for (int k = 0; k < 3; ++k) {
    std::size_t end = text.find(',', pos);
    if ((k < 2) != (end != std::string::npos)) throw CLI::ValidationError(option, "expects three comma-separated numbers");
    const std::string part = text.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    if constexpr (std::is_integral_v<T>) {
      // Whole text, no wraparound: 4294967298 must not become 2.
      long long x = 0;
      const auto r = std::from_chars(part.data(), part.data() + part.size(), x);
      if (r.ec == std::errc::result_out_of_range ||
          (r.ec == std::errc() && r.ptr == part.data() + part.size() &&
           (x > std::numeric_limits<T>::max() || x < std::numeric_limits<T>::min())))
        throw CLI::ValidationError(option, "'" + part + "' is out of range (at most " +
                                               std::to_string(std::numeric_limits<T>::max()) + ")");
      if (r.ec != std::errc() || r.ptr != part.data() + part.size() || part.empty())
        throw CLI::ValidationError(option, "'" + part + "' is not an integer");
      v[k] = T(x);
    } else {
      try {
        std::size_t used = 0;
        v[k] = T(std::stod(part, &used));
        if (used != part.size()) throw std::invalid_argument(part);
      } catch (const std::exception&) {
        throw CLI::ValidationError(option, "'" + part + "' is not a number");
      }
    }
    pos = end + 1;
  }
  return v;
}

}  // namespace

std::array<double, 3> number_triple(const std::string& text, const char* option) { return triple<double>(text, option); }
std::array<int, 3> integer_triple(const std::string& text, const char* option) { return triple<int>(text, option); }

dfn::io::MeshFormat output_format(const std::string& path) {
  return path == "-" ? dfn::io::MeshFormat::Msh41 : dfn::io::format_from_extension(path);
}

void check_distinct_outputs(const std::vector<std::pair<std::string, std::string>>& outputs) {
  std::vector<std::pair<std::string, std::string>> seen;  // option, resolved path
  for (const auto& [option, path] : outputs) {  // bounded: the outputs given
    if (path.empty()) continue;
    const dfn::io::OutputTarget t = dfn::io::resolve_output(path);
    std::error_code ec;
    const std::string key = t.kind == dfn::io::OutputKind::File ? std::filesystem::weakly_canonical(t.path, ec).string()
                                                                : t.path;
    for (const auto& [other, other_key] : seen)
      if (other_key == key && t.kind != dfn::io::OutputKind::Special)
        throw CLI::ValidationError(option, "writes to the same place as " + other + " (" + dfn::io::output_name(path) + ")");
    seen.emplace_back(option, key);
  }
}

std::string hint_for(const std::string& message) {
  if (message.find(" off the plane of corners ") != std::string::npos)
    return "--planarity-tol REL accepts corners up to REL x the fracture's diameter off its plane (default " +
           default_text(dfn::io::FractureReadOptions{}.planarity_tolerance) +
           "); --project-to-plane moves nearly planar fractures onto their best-fit plane";
  if (message.find(": duplicate index (") != std::string::npos)
    return "--renumber-duplicates gives each repeated index the smallest unused one (with a warning)";
  return {};
}

std::string default_text(double value) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, value);
  std::string s(buf, r.ptr);
  // to_chars writes at least two exponent digits ("1e-04").
  if (const auto e = s.find('e'); e != std::string::npos) {
    std::size_t digits = e + 1 + (s[e + 1] == '-' || s[e + 1] == '+');
    while (digits + 1 < s.size() && s[digits] == '0') s.erase(digits, 1);
  }
  return s;
}

}  // namespace dfnconvert
