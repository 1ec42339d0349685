#include "common.h"

#include <unistd.h>

#include <charconv>
#include <cstdio>
#include <stdexcept>
#include <type_traits>

#include <CLI/CLI.hpp>

namespace dfnconvert {

Progress::Progress(std::string what) : what_(std::move(what)), enabled_(stderr_is_terminal()) {}

Progress::~Progress() {
  if (enabled_ && shown_) std::fprintf(stderr, "\r\033[K");
}

std::function<void(double)> Progress::callback() {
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

std::array<double, 3> number_triple(const std::string& text, const char* option) { return triple<double>(text, option); }
std::array<int, 3> integer_triple(const std::string& text, const char* option) { return triple<int>(text, option); }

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
