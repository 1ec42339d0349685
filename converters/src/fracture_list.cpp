// Fracture-list readers: common validation, CSV, JSON (thesis configuration and list form)
// and Gmsh .geo. One translation unit for now (see fracture_list.h for the split headers).

#include "dfnkit/io/fracture_list.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <regex>
#include <set>
#include <sstream>
#include <unordered_map>
#include <utility>

#include "dfnkit/io/fracture_csv.h"
#include "dfnkit/io/fracture_geo.h"
#include "dfnkit/io/fracture_json.h"
#include "dfnkit/io/parse_error.h"
#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/fracture_polygon.h"

namespace dfn::io {

// =========================================================================================
// Common: names, formatting, validation.

namespace {

constexpr int kMaxIndex = kMaxFractureIndex;

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = char(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r'))
    s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

// Shortest text that reads back as the same double.
std::string fmt(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string fmt(const Point3& p) {
  return "(" + fmt(p.x) + ", " + fmt(p.y) + ", " + fmt(p.z) + ")";
}

// A piece of user text in a message: quoted, printable, at most `max` characters.
std::string quote_text(std::string_view s, std::size_t max = 40) {
  std::string out = "\"";
  for (std::size_t i = 0; i < s.size() && i < max; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += char(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  if (s.size() > max) out += "...";
  return out + "\"";
}

// Parses a whole field as a double (from_chars syntax, plus a leading '+'). Values beyond the
// double range become +-inf or 0 as strtod gives them, so that the polygon check names them.
bool parse_double(std::string_view s, double& out) {
  if (s.size() > 1 && s[0] == '+' && s[1] != '-' && s[1] != '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, out);
  if (r.ptr != end) return false;
  if (r.ec == std::errc::result_out_of_range) {
    const std::string copy(s);
    out = std::strtod(copy.c_str(), nullptr);
    return true;
  }
  return r.ec == std::errc();
}

bool same_bits(const Point3& a, const Point3& b) {
  return std::memcmp(&a, &b, sizeof(Point3)) == 0;
}

// Keeps `origin` (input index of each current corner) in step when `corners` is replaced by
// a subsequence of itself.
void follow_subsequence(const std::vector<Point3>& before, std::vector<std::size_t>& origin,
                        const std::vector<Point3>& after) {
  std::vector<std::size_t> next;
  next.reserve(after.size());
  std::size_t j = 0;
  for (const Point3& p : after) {
    while (j < before.size() && !same_bits(before[j], p)) ++j;
    DFN_ASSERT(j < before.size(), "corner cleaning keeps a subsequence of the corners");
    next.push_back(origin[j++]);
  }
  origin = std::move(next);
}

// Removes, one at a time and nearest first, corners whose distance to the segment between
// their neighbours is at most `tolerance` times the bounding-box diagonal (inexact: this is
// input cleaning of points that a writer rounded off an edge, not a topological decision).
void remove_split_points(std::vector<Point3>& corners, std::vector<std::size_t>& origin,
                         double tolerance) {
  if (!(tolerance > 0) || corners.size() <= 3) return;
  for (const Point3& p : corners)
    if (!dfn::kernel::is_finite(p)) return;  // left for validation to name
  Point3 lo = corners[0], hi = corners[0];
  for (const Point3& p : corners) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  const double allowed = tolerance * dfn::kernel::distance_inexact(lo, hi);
  if (!std::isfinite(allowed)) return;  // coordinates near the double range: measure nothing
  while (corners.size() > 3) {
    const std::size_t n = corners.size();
    std::size_t best = n;
    double best_distance = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const Point3& a = corners[(k + n - 1) % n];
      const Point3& b = corners[(k + 1) % n];
      const Point3 ab = dfn::kernel::sub_inexact(b, a);
      const Point3 ap = dfn::kernel::sub_inexact(corners[k], a);
      const double len2 = dfn::kernel::dot_inexact(ab, ab);
      if (!(len2 > 0)) continue;
      const double t = dfn::kernel::dot_inexact(ab, ap) / len2;
      if (!(t > 0 && t < 1)) continue;
      const double d =
          dfn::kernel::norm_inexact(dfn::kernel::cross_inexact(ab, ap)) / std::sqrt(len2);
      if (std::isfinite(d) && d <= allowed && (best == n || d < best_distance))
        best = k, best_distance = d;
    }
    if (best == n) return;
    corners.erase(corners.begin() + std::ptrdiff_t(best));
    origin.erase(origin.begin() + std::ptrdiff_t(best));
  }
}

// Cleans and validates a fracture's corners; on failure throws a ParseError naming the file,
// the line (of the offending corner when `corner_lines` gives it), the fracture and the
// kernel's reason. `corner_names` (optional) says what each input corner is, e.g. "Point(7)".
void validate_fracture(FractureSpec& f, const std::vector<int>& corner_lines,
                       double split_tolerance, const FractureReadOptions& options,
                       const std::vector<std::string>* corner_names = nullptr) {
  const std::vector<Point3> input = f.corners;
  std::vector<std::size_t> origin(input.size());
  for (std::size_t k = 0; k < origin.size(); ++k) origin[k] = k;
  std::vector<Point3> corners = dfn::kernel::remove_collinear_corners(input);
  follow_subsequence(input, origin, corners);
  if (split_tolerance > 0) {
    remove_split_points(corners, origin, split_tolerance);
    const std::vector<Point3> before = corners;
    corners = dfn::kernel::remove_collinear_corners(before);
    follow_subsequence(before, origin, corners);
  }
  try {
    // Kept with the fracture: the mesher uses this polygon, validated with the user's tolerance.
    f.polygon = std::make_shared<const dfn::kernel::FracturePolygon>(
        corners, dfn::kernel::PolygonOptions{options.planarity_tolerance});
  } catch (const dfn::kernel::PolygonError& e) {
    std::string what = e.what();
    const std::string prefix = "fracture polygon: ";
    if (what.compare(0, prefix.size(), prefix) == 0) what.erase(0, prefix.size());
    int line = f.line;
    const int corner = e.corner();
    const bool known = corner >= 0 && std::size_t(corner) < origin.size();
    if (known && origin[std::size_t(corner)] < corner_lines.size())
      line = corner_lines[origin[std::size_t(corner)]];
    if (corners.size() != input.size())
      what += " (corners numbered after removing " + std::to_string(input.size() - corners.size()) +
              " repeated or collinear corner(s) of " + std::to_string(input.size()) + ")";
    if (known && corner_names && origin[std::size_t(corner)] < corner_names->size())
      what += "; corner " + std::to_string(corner) + " is " +
              (*corner_names)[origin[std::size_t(corner)]];
    throw ParseError(f.file, line, "fracture " + std::to_string(f.index) + ": " + what);
  }
  f.corners = std::move(corners);
}

// Fracture indices seen so far, with the line that defined each.
class IndexRegistry {
 public:
  explicit IndexRegistry(const FractureReadOptions& options) : renumber_(options.renumber_duplicate_indices) {}
  void add(const FractureSpec& f) {
    const auto [it, inserted] = lines_.emplace(f.index, f.line);
    if (!inserted && !renumber_)
      throw ParseError(f.file, f.line,
                       "fracture " + std::to_string(f.index) + ": duplicate index (fracture " +
                           std::to_string(f.index) + " is also defined at line " +
                           std::to_string(it->second) + ")");
  }

 private:
  bool renumber_;
  std::map<int, int> lines_;
};

// Later repetitions of an index get the smallest index the list does not use.
void renumber_duplicates(FractureList& list) {
  std::set<int> used;
  for (const FractureSpec& f : list.fractures) used.insert(f.index);
  std::map<int, int> first_line;
  int candidate = 0;
  for (FractureSpec& f : list.fractures) {
    const auto [it, inserted] = first_line.emplace(f.index, f.line);
    if (inserted) continue;
    while (used.count(candidate)) ++candidate;
    list.warnings.push_back(f.file + ":" + std::to_string(f.line) + ": fracture index " + std::to_string(f.index) +
                            " repeats the one at line " + std::to_string(it->second) + "; renumbered " +
                            std::to_string(candidate));
    f.index = candidate;
    used.insert(candidate);
    first_line.emplace(candidate, f.line);
  }
}

std::string read_whole_file(const std::string& path, const char* what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw FileError(std::string("cannot read ") + what + " '" + path + "': it is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw FileError(std::string("cannot open ") + what + " '" + path +
                    "': " + std::strerror(errno));
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw FileError(std::string("cannot read ") + what + " '" + path + "'");
  return s.str();
}

}  // namespace

std::optional<FractureFormat> fracture_format_from_path(const std::string& path) {
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  if (ext == ".json" || ext == ".jsonc") return FractureFormat::Json;
  if (ext == ".csv") return FractureFormat::Csv;
  if (ext == ".geo") return FractureFormat::Geo;
  return std::nullopt;
}

FractureList parse_fractures(std::string_view text, FractureFormat format, const std::string& file,
                             const FractureReadOptions& options) {
  FractureList list;
  switch (format) {
    case FractureFormat::Json:
      list = parse_fractures_json(text, file, options);
      break;
    case FractureFormat::Csv:
      list = parse_fractures_csv(text, file, options);
      break;
    case FractureFormat::Geo:
      list = parse_fractures_geo(text, file, options);
      break;
  }
  if (options.renumber_duplicate_indices) renumber_duplicates(list);
  return list;
}

FractureList read_fractures(const std::string& path, const FractureReadOptions& options) {
  const std::optional<FractureFormat> format = fracture_format_from_path(path);
  if (!format)
    throw ParseError(path, 0,
                     "unknown fracture list format " +
                         quote_text(std::filesystem::path(path).extension().string()) +
                         " (expected .json, .csv or .geo)");
  return parse_fractures(read_whole_file(path, "fracture file"), *format, path, options);
}

// =========================================================================================
// CSV (PorePy).

FractureList parse_fractures_csv(std::string_view text, const std::string& file,
                                 const FractureReadOptions& options) {
  FractureList out;
  IndexRegistry registry(options);
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  bool first_row = true;
  int line = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view row = trim(text.substr(pos, end - pos));
    pos = end + 1;
    ++line;
    if (row.empty() || row[0] == '#') continue;

    std::vector<std::string_view> fields;
    for (std::size_t start = 0;;) {
      const std::size_t comma = row.find(',', start);
      fields.push_back(
          trim(row.substr(start, comma == std::string_view::npos ? row.npos : comma - start)));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    while (!fields.empty() && fields.back().empty()) fields.pop_back();  // spreadsheet padding
    if (fields.empty()) continue;

    const bool is_domain = first_row && fields.size() == 6;
    first_row = false;
    const int index = int(out.fractures.size());
    const std::string what = is_domain ? "domain row" : "fracture " + std::to_string(index);
    std::vector<double> values(fields.size());
    for (std::size_t k = 0; k < fields.size(); ++k) {
      if (fields[k].empty())
        throw ParseError(file, line, what + ": field " + std::to_string(k + 1) + " is empty");
      if (!parse_double(fields[k], values[k]))
        throw ParseError(file, line,
                         what + ": field " + std::to_string(k + 1) + " is not a number (" +
                             quote_text(fields[k]) + ")");
    }

    if (is_domain) {
      for (std::size_t k = 0; k < 6; ++k)
        if (!std::isfinite(values[k]))
          throw ParseError(file, line,
                           what + ": field " + std::to_string(k + 1) + " is not finite (" +
                               fmt(values[k]) + ")");
      const Box box{{values[0], values[1], values[2]}, {values[3], values[4], values[5]}};
      for (int axis = 0; axis < 3; ++axis)
        if (!(box.min[axis] < box.max[axis]))
          throw ParseError(file, line,
                           what + ": min must be below max on every axis (" +
                               std::string(1, char('x' + axis)) + ": " + fmt(box.min[axis]) +
                               " >= " + fmt(box.max[axis]) + ")");
      out.domain = box;
      continue;
    }
    if (index > kMaxIndex) throw ParseError(file, line, "too many fractures");
    if (values.size() % 3 != 0)
      throw ParseError(file, line,
                       what + ": " + std::to_string(values.size()) +
                           " numbers do not make whole corners (3 coordinates each)");
    FractureSpec f;
    f.index = index;
    f.limit = options.default_limit;
    f.material_id = default_material_id(index);
    f.file = file;
    f.line = line;
    for (std::size_t k = 0; k + 2 < values.size(); k += 3)
      f.corners.push_back({values[k], values[k + 1], values[k + 2]});
    registry.add(f);
    validate_fracture(f, {}, 0, options);
    out.fractures.push_back(std::move(f));
  }
  return out;
}

// =========================================================================================
// JSON: the thesis' configuration and the list form.

namespace {

using nlohmann::json;

bool is_json_digit(char c) { return c >= '0' && c <= '9'; }

// The line of every value of a JSON text, by JSON pointer ("/Fractures/3/Nodes/1"), from a
// light scan of text that nlohmann::json has already accepted (comments allowed). Duplicate keys
// keep the last value, as nlohmann::json does.
class JsonLines {
 public:
  explicit JsonLines(std::string_view text) {
    struct Frame {
      bool object;
      std::string path;
      std::string key;
      int index = 0;
      bool expect_key = true;
    };
    // Lines are kept for values at most kDepth levels deep: the readers ask about no deeper
    // ones, and deeper paths would cost memory quadratic in the nesting of bad input.
    constexpr std::size_t kDepth = 8;
    std::vector<Frame> stack;
    std::size_t deep = 0;  // open containers below kDepth, not on the stack
    auto path_of_value = [&]() -> std::string {
      if (stack.empty()) return "";
      const Frame& f = stack.back();
      return f.path + "/" + (f.object ? f.key : std::to_string(f.index));
    };
    int line = 1;
    const std::size_t n = text.size();
    std::size_t i = 0;
    while (i < n) {
      const char c = text[i];
      if (c == '\n') {
        ++line, ++i;
      } else if (c == ' ' || c == '\t' || c == '\r') {
        ++i;
      } else if (c == '/' && i + 1 < n && text[i + 1] == '/') {
        while (i < n && text[i] != '\n') ++i;
      } else if (c == '/' && i + 1 < n && text[i + 1] == '*') {
        i += 2;
        while (i < n && !(text[i] == '*' && i + 1 < n && text[i + 1] == '/')) {
          if (text[i] == '\n') ++line;
          ++i;
        }
        i += 2;
      } else if (c == '"') {
        const std::size_t start = ++i;
        while (i < n && text[i] != '"') i += text[i] == '\\' ? 2 : 1;
        const std::string_view s = text.substr(start, std::min(i, n) - start);
        ++i;
        if (deep) continue;
        if (!stack.empty() && stack.back().object && stack.back().expect_key) {
          stack.back().key = std::string(s);
          stack.back().expect_key = false;
        } else {
          lines_[path_of_value()] = line;
        }
      } else if (c == '{' || c == '[') {
        if (deep || stack.size() >= kDepth) {
          ++deep;
        } else {
          std::string path = path_of_value();
          lines_[path] = line;
          stack.push_back({c == '{', std::move(path), {}, 0, true});
        }
        ++i;
      } else if (c == '}' || c == ']') {
        if (deep)
          --deep;
        else if (!stack.empty())
          stack.pop_back();
        ++i;
      } else if (c == ',') {
        if (!deep && !stack.empty()) {
          if (stack.back().object)
            stack.back().expect_key = true;
          else
            ++stack.back().index;
        }
        ++i;
      } else if (c == ':') {
        ++i;
      } else {  // a number or a literal
        if (!deep) lines_[path_of_value()] = line;
        const std::size_t start = i;
        while (i < n && !std::strchr(" \t\r\n,:[]{}\"/", text[i])) ++i;
        if (i == start) ++i;
      }
    }
  }

  /// 1-based line of the value at `pointer`, or 0 when unknown.
  int line(const std::string& pointer) const {
    const auto it = lines_.find(pointer);
    return it == lines_.end() ? 0 : it->second;
  }

 private:
  std::unordered_map<std::string, int> lines_;
};

// The line and text of the first number literal of a JSON text that is not a finite double
// (outside strings and comments), or {0, ""}.
std::pair<int, std::string> overflowing_number(std::string_view text) {
  int line = 1;
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n;) {
    const char c = text[i];
    if (c == '\n') {
      ++line, ++i;
    } else if (c == '/' && i + 1 < n && text[i + 1] == '/') {
      while (i < n && text[i] != '\n') ++i;
    } else if (c == '/' && i + 1 < n && text[i + 1] == '*') {
      for (i += 2; i < n && !(text[i] == '*' && i + 1 < n && text[i + 1] == '/'); ++i)
        if (text[i] == '\n') ++line;
      i += 2;
    } else if (c == '"') {
      for (++i; i < n && text[i] != '"'; i += text[i] == '\\' ? 2 : 1) {
      }
      ++i;
    } else if (c == '-' || is_json_digit(c)) {
      const std::size_t start = i;
      while (i < n && (is_json_digit(text[i]) || std::strchr("+-.eE", text[i]))) ++i;
      double v = 0;
      const std::string_view literal = text.substr(start, i - start);
      if (parse_double(literal, v) && !std::isfinite(v)) return {line, quote_text(literal)};
    } else {
      ++i;
    }
  }
  return {0, ""};
}

json parse_json_text(std::string_view text, const std::string& file) {
  try {
    return json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/true,
                       /*ignore_comments=*/true);
  } catch (const json::parse_error& e) {
    std::size_t at = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
    if (at >= text.size())  // at the end of the input: name the last line with text
      while (at > 0 && std::strchr(" \t\r\n", text[at - 1])) --at;
    const int line = 1 + int(std::count(text.begin(), text.begin() + std::ptrdiff_t(at), '\n'));
    std::string what = e.what();
    const std::size_t column = what.find("column ");
    if (column != std::string::npos) {
      const std::size_t colon = what.find(": ", column);
      if (colon != std::string::npos) what.erase(0, colon + 2);
    }
    throw ParseError(file, line, "invalid JSON: " + what);
  } catch (const json::out_of_range& e) {
    // A number beyond the double range (nlohmann::json says which, not where).
    if (const auto [line, literal] = overflowing_number(text); line > 0)
      throw ParseError(file, line, "number out of the double range (" + literal + ")");
    throw ParseError(file, 0, std::string("invalid JSON: ") + e.what());
  } catch (const json::exception& e) {
    throw ParseError(file, 0, std::string("invalid JSON: ") + e.what());
  }
}

// A JSON value in a message: compact, short, and at most two levels deep (dump() recurses
// without a limit, and values in bad input can be nested arbitrarily).
void brief_into(const json& v, std::string& out, int depth) {
  if (out.size() > 40) return;
  if (v.is_array() || v.is_object()) {
    out += v.is_array() ? '[' : '{';
    if (depth >= 2 && !v.empty()) out += "...";
    bool first = true;
    for (auto it = v.begin(); depth < 2 && it != v.end() && out.size() <= 40; ++it) {
      if (!first) out += ',';
      first = false;
      if (v.is_object())
        out += json(it.key()).dump(-1, ' ', false, json::error_handler_t::replace) + ":";
      brief_into(*it, out, depth + 1);
    }
    out += v.is_array() ? ']' : '}';
    return;
  }
  out += v.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string brief(const json& v) {
  std::string s;
  brief_into(v, s, 0);
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

// Reading one document: typed access that fails with the line of the value concerned.
class JsonReader {
 public:
  JsonReader(std::string file, std::string_view text) : file_(std::move(file)), lines_(text) {}

  const std::string& file() const { return file_; }
  int line(const std::string& pointer) const {
    // The nearest enclosing value that has a line (every value has one; this is defensive).
    std::string p = pointer;
    for (;;) {
      if (const int l = lines_.line(p)) return l;
      const std::size_t slash = p.rfind('/');
      if (slash == std::string::npos) return 0;
      p.erase(slash);
    }
  }
  [[noreturn]] void fail(const std::string& pointer, const std::string& message) const {
    throw ParseError(file_, line(pointer), message);
  }

  double number(const json& v, const std::string& pointer, const std::string& what) const {
    if (!v.is_number()) fail(pointer, what + " must be a number (got " + brief(v) + ")");
    return v.get<double>();
  }
  double finite_number(const json& v, const std::string& pointer, const std::string& what) const {
    const double d = number(v, pointer, what);
    if (!std::isfinite(d)) fail(pointer, what + " must be finite (got " + fmt(d) + ")");
    return d;
  }
  int integer(const json& v, const std::string& pointer, const std::string& what, long long lo,
              long long hi) const {
    const std::string range =
        " must be an integer from " + std::to_string(lo) + " to " + std::to_string(hi);
    long long value = 0;
    if (v.is_number_unsigned()) {
      const auto u = v.get<std::uint64_t>();
      if (u > std::uint64_t(hi)) fail(pointer, what + range + " (got " + brief(v) + ")");
      value = (long long)u;
    } else if (v.is_number_integer()) {
      value = v.get<std::int64_t>();
    } else if (v.is_number_float()) {
      const double d = v.get<double>();
      if (!(d >= double(lo) && d <= double(hi) && d == std::floor(d)))
        fail(pointer, what + range + " (got " + brief(v) + ")");
      value = (long long)d;
    } else {
      fail(pointer, what + range + " (got " + brief(v) + ")");
    }
    if (value < lo || value > hi) fail(pointer, what + range + " (got " + brief(v) + ")");
    return int(value);
  }
  Point3 point(const json& v, const std::string& pointer, const std::string& what) const {
    if (!v.is_array() || v.size() != 3)
      fail(pointer, what + " must be [x, y, z] (got " + brief(v) + ")");
    const char* axis[3] = {"x", "y", "z"};
    double c[3];
    for (int k = 0; k < 3; ++k) {
      if (!v[std::size_t(k)].is_number())
        fail(pointer,
             what + ": " + axis[k] + " must be a number (got " + brief(v[std::size_t(k)]) + ")");
      c[k] = v[std::size_t(k)].get<double>();
    }
    return {c[0], c[1], c[2]};
  }

  // The one key of `names` present in `object` (nullptr when none); two present is an error.
  const json* one_of(const json& object, const std::string& pointer,
                     std::initializer_list<const char*> names, std::string* found) const {
    const json* hit = nullptr;
    for (const char* name : names) {
      const auto it = object.find(name);
      if (it == object.end()) continue;
      if (hit)
        fail(pointer + "/" + name,
             "both " + quote_text(*found) + " and " + quote_text(name) + " are given; give one");
      hit = &*it;
      *found = name;
    }
    return hit;
  }

  void ignore(const std::string& pointer, std::string name) {
    ignored_.emplace_back(line(pointer), std::move(name));
  }

  std::vector<std::string> ignored_keys() const {
    std::vector<std::pair<int, std::string>> sorted = ignored_;
    std::stable_sort(sorted.begin(), sorted.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<std::string> out;
    std::set<std::string> seen;
    for (const auto& [l, name] : sorted)
      if (seen.insert(name).second) out.push_back(name);
    return out;
  }

 private:
  std::string file_;
  JsonLines lines_;
  std::vector<std::pair<int, std::string>> ignored_;
};

Box read_box(const JsonReader& r, const json& min, const std::string& pmin, const json& max,
             const std::string& pmax, const std::string& what) {
  const Box box{r.point(min, pmin, what + " min"), r.point(max, pmax, what + " max")};
  for (int axis = 0; axis < 3; ++axis) {
    if (!std::isfinite(box.min[axis]) || !std::isfinite(box.max[axis]))
      r.fail(pmin, what + ": coordinates must be finite (min " + fmt(box.min) + ", max " +
                       fmt(box.max) + ")");
    if (!(box.min[axis] < box.max[axis]))
      r.fail(pmin, what + ": min must be below max on every axis (" +
                       std::string(1, char('x' + axis)) + ": " + fmt(box.min[axis]) +
                       " >= " + fmt(box.max[axis]) + ")");
  }
  return box;
}

std::optional<CellType> parse_grid_cell_type(std::string_view text) {
  std::string s = lower(text);
  if (s.size() > 1 && s[0] == 'e') s.erase(0, 1);  // no name below starts with 'e'
  if (s == "hexahedral" || s == "hexahedron" || s == "hex") return CellType::Hexahedron;
  if (s == "tetrahedral" || s == "tetrahedron" || s == "tet") return CellType::Tetrahedron;
  if (s == "prismatic" || s == "prism") return CellType::Prism;
  if (s == "pyramidal" || s == "pyramid") return CellType::Pyramid;
  return std::nullopt;
}

GridSpec read_grid(JsonReader& r, const json& g, const std::string& p) {
  if (!g.is_object()) r.fail(p, "PZGenGrid must be an object {...} (got " + brief(g) + ")");
  GridSpec grid;
  grid.line = r.line(p);
  std::string origin_key, end_key, cells_key, unused;
  const json* origin = r.one_of(g, p, {"minX", "x0", "Origin"}, &origin_key);
  const json* end = r.one_of(g, p, {"maxX", "xf", "Endpoint", "Dimensions"}, &end_key);
  const json* cells = r.one_of(g, p, {"Nels", "nelDiv"}, &cells_key);
  const json* type = r.one_of(g, p, {"MMeshType"}, &unused);
  if (!end) r.fail(p, "PZGenGrid needs \"Dimensions\" or \"maxX\" (or \"xf\", \"Endpoint\")");
  if (!cells) r.fail(p, "PZGenGrid needs \"Nels\": the number of cells along x, y and z");
  if (!type)
    r.fail(p,
           "PZGenGrid needs \"MMeshType\" (EHexahedral, ETetrahedral, EPrismatic or EPyramidal)");

  const Point3 lo =
      origin ? r.point(*origin, p + "/" + origin_key, "PZGenGrid " + origin_key) : Point3{};
  const Point3 e = r.point(*end, p + "/" + end_key, "PZGenGrid " + end_key);
  const Point3 hi = end_key == "Dimensions" ? Point3{lo.x + e.x, lo.y + e.y, lo.z + e.z} : e;
  const std::string ep = p + "/" + end_key;
  for (int axis = 0; axis < 3; ++axis) {
    if (!std::isfinite(lo[axis]) || !std::isfinite(hi[axis]))
      r.fail(ep,
             "PZGenGrid: box coordinates must be finite (from " + fmt(lo) + " to " + fmt(hi) + ")");
    if (!(lo[axis] < hi[axis]))
      r.fail(ep, "PZGenGrid: the box is empty along " + std::string(1, char('x' + axis)) +
                     " (from " + fmt(lo[axis]) + " to " + fmt(hi[axis]) + ")");
  }
  grid.box = {lo, hi};

  const std::string cp = p + "/" + cells_key;
  if (!cells->is_array() || cells->size() != 3)
    r.fail(cp, "PZGenGrid " + cells_key + " must be three integers [nx, ny, nz] (got " +
                   brief(*cells) + ")");
  for (std::size_t k = 0; k < 3; ++k)
    grid.cells[k] = r.integer((*cells)[k], cp + "/" + std::to_string(k),
                              "PZGenGrid " + cells_key + "[" + std::to_string(k) + "]", 1,
                              std::numeric_limits<int>::max());

  const std::string tp = p + "/MMeshType";
  if (!type->is_string()) r.fail(tp, "MMeshType must be a string (got " + brief(*type) + ")");
  const std::string name = type->get<std::string>();
  const std::optional<CellType> ct = parse_grid_cell_type(name);
  if (!ct) {
    const std::string l = lower(name);
    if (l == "equadrilateral" || l == "etriangular" || l == "etriangle")
      r.fail(tp,
             "MMeshType " + quote_text(name) +
                 " is a 2D element type; dfnkit meshes 3D domains (use EHexahedral, ETetrahedral, "
                 "EPrismatic or EPyramidal)");
    r.fail(tp, "unsupported MMeshType " + quote_text(name) +
                   " (use EHexahedral, ETetrahedral, EPrismatic or EPyramidal)");
  }
  grid.cell_type = *ct;

  static const std::set<std::string> known = {"minX",   "x0",       "Origin",     "maxX",
                                              "xf",     "Endpoint", "Dimensions", "Nels",
                                              "nelDiv", "MMeshType"};
  for (const auto& [key, value] : g.items())
    if (!known.count(key)) r.ignore(p + "/" + key, "PZGenGrid." + key);
  return grid;
}

// The directory of `path` as an absolute, normal path (or "." when that fails).
std::filesystem::path folder_of(const std::string& path) {
  std::error_code ec;
  std::filesystem::path abs = std::filesystem::absolute(std::filesystem::path(path), ec);
  if (ec) return std::filesystem::path(".");
  return abs.lexically_normal().parent_path();
}

void read_mesh_path(DfnConfig& cfg, JsonReader& r, const json& v, const std::string& p,
                    const DfnConfigOptions& options) {
  if (!v.is_string() || v.get<std::string>().empty())
    r.fail(p, "Mesh must be the path of a coarse .msh file (got " + brief(v) + ")");
  cfg.mesh_as_written = v.get<std::string>();
  cfg.mesh_line = r.line(p);
  const std::filesystem::path written(cfg.mesh_as_written);
  std::error_code ec;
  if (written.is_absolute()) {
    cfg.mesh = written.lexically_normal().string();
    if (options.require_mesh_file && !std::filesystem::is_regular_file(written, ec))
      r.fail(p, "Mesh file " + quote_text(cfg.mesh_as_written, 200) + " not found");
    return;
  }
  // The file's folder first, then its parents: the original tool ran from its repository root.
  const std::filesystem::path first = folder_of(cfg.path);
  for (std::filesystem::path dir = first;;) {
    const std::filesystem::path candidate = (dir / written).lexically_normal();
    if (std::filesystem::is_regular_file(candidate, ec)) {
      cfg.mesh = candidate.string();
      return;
    }
    if (!dir.has_parent_path() || dir.parent_path() == dir) break;
    dir = dir.parent_path();
  }
  if (options.require_mesh_file)
    r.fail(p, "Mesh file " + quote_text(cfg.mesh_as_written, 200) + " not found (looked in " +
                  quote_text(first.string(), 200) + " and its parent folders)");
  cfg.mesh = (first / written).lexically_normal().string();
}

void read_config_fractures(DfnConfig& cfg, JsonReader& r, const json& list, const std::string& p,
                           const FractureReadOptions& options) {
  if (!list.is_array()) r.fail(p, "Fractures must be an array [...] (got " + brief(list) + ")");
  IndexRegistry registry(options);
  static const std::set<std::string> known = {"Index", "Limit", "MaterialID", "MatID", "Nodes"};
  for (std::size_t k = 0; k < list.size(); ++k) {
    const json& fj = list[k];
    const std::string fp = p + "/" + std::to_string(k);
    const std::string where = "Fractures[" + std::to_string(k) + "]";
    if (!fj.is_object()) r.fail(fp, where + " must be an object {...} (got " + brief(fj) + ")");
    FractureSpec f;
    f.file = r.file();
    f.line = r.line(fp);
    const auto index = fj.find("Index");
    if (index == fj.end()) r.fail(fp, where + " has no \"Index\"");
    f.index = r.integer(*index, fp + "/Index", where + ": Index", 0, kMaxIndex);
    const std::string name = "fracture " + std::to_string(f.index);
    registry.add(f);

    f.limit = options.default_limit;
    if (const auto limit = fj.find("Limit"); limit != fj.end()) {
      if (!limit->is_string())
        r.fail(fp + "/Limit", name + ": Limit must be a string (got " + brief(*limit) + ")");
      const std::optional<FractureLimit> l = parse_fracture_limit(limit->get<std::string>());
      if (!l)
        r.fail(fp + "/Limit", name + ": unknown Limit " + quote_text(limit->get<std::string>()) +
                                  " (use Erecovered, Eextended or Etruncated)");
      f.limit = *l;
    }
    std::string material_key;
    if (const json* m = r.one_of(fj, fp, {"MaterialID", "MatID"}, &material_key))
      f.material_id = r.integer(*m, fp + "/" + material_key, name + ": " + material_key, 1,
                                std::numeric_limits<int>::max());
    else
      f.material_id = default_material_id(f.index);

    const auto nodes = fj.find("Nodes");
    if (nodes == fj.end()) r.fail(fp, name + " has no \"Nodes\" (its corners)");
    if (!nodes->is_array())
      r.fail(fp + "/Nodes",
             name + ": Nodes must be an array of [x, y, z] (got " + brief(*nodes) + ")");
    std::vector<int> corner_lines;
    for (std::size_t j = 0; j < nodes->size(); ++j) {
      const std::string np = fp + "/Nodes/" + std::to_string(j);
      f.corners.push_back(r.point((*nodes)[j], np, name + ": corner " + std::to_string(j)));
      corner_lines.push_back(r.line(np));
    }
    for (const auto& [key, value] : fj.items())
      if (!known.count(key)) r.ignore(fp + "/" + key, "Fractures[]." + key);
    validate_fracture(f, corner_lines, 0, options);
    cfg.fractures.fractures.push_back(std::move(f));
  }
}

void read_list_form(DfnConfig& cfg, JsonReader& r, const json& root,
                    const FractureReadOptions& options) {
  if (const auto d = root.find("domain"); d != root.end()) {
    if (!d->is_object() || !d->contains("min") || !d->contains("max"))
      r.fail("/domain",
             "domain must be {\"min\": [x, y, z], \"max\": [x, y, z]} (got " + brief(*d) + ")");
    cfg.fractures.domain =
        read_box(r, (*d)["min"], "/domain/min", (*d)["max"], "/domain/max", "domain");
    for (const auto& [key, value] : d->items())
      if (key != "min" && key != "max") r.ignore("/domain/" + key, "domain." + key);
  }
  const json& list = root["fractures"];
  if (!list.is_array())
    r.fail("/fractures", "fractures must be an array [...] (got " + brief(list) + ")");
  IndexRegistry registry(options);
  for (std::size_t k = 0; k < list.size(); ++k) {
    const json& fj = list[k];
    const std::string fp = "/fractures/" + std::to_string(k);
    const std::string where = "fractures[" + std::to_string(k) + "]";
    if (!fj.is_object()) r.fail(fp, where + " must be an object {...} (got " + brief(fj) + ")");
    FractureSpec f;
    f.file = r.file();
    f.line = r.line(fp);
    const auto id = fj.find("id");
    if (id == fj.end()) r.fail(fp, where + " has no \"id\"");
    f.index = r.integer(*id, fp + "/id", where + ": id", 0, kMaxIndex);
    const std::string name = "fracture " + std::to_string(f.index);
    registry.add(f);
    f.limit = options.default_limit;
    f.material_id = default_material_id(f.index);
    const auto points = fj.find("points");
    if (points == fj.end()) r.fail(fp, name + " has no \"points\" (its corners)");
    if (!points->is_array())
      r.fail(fp + "/points",
             name + ": points must be an array of [x, y, z] (got " + brief(*points) + ")");
    std::vector<int> corner_lines;
    for (std::size_t j = 0; j < points->size(); ++j) {
      const std::string pp = fp + "/points/" + std::to_string(j);
      f.corners.push_back(r.point((*points)[j], pp, name + ": corner " + std::to_string(j)));
      corner_lines.push_back(r.line(pp));
    }
    for (const auto& [key, value] : fj.items())
      if (key != "id" && key != "points") r.ignore(fp + "/" + key, "fractures[]." + key);
    validate_fracture(f, corner_lines, 0, options);
    cfg.fractures.fractures.push_back(std::move(f));
  }
}

DfnConfig parse_config(std::string_view text, const std::string& path,
                       const DfnConfigOptions& options, bool need_fractures) {
  const json root = parse_json_text(text, path);
  JsonReader r(path, text);
  DfnConfig cfg;
  cfg.path = path;
  if (!root.is_object())
    r.fail("", "the top level must be an object {...} (got " + brief(root) + ")");

  const bool thesis_form = root.contains("Fractures");
  const bool list_form = root.contains("fractures");
  if (thesis_form && list_form)
    r.fail("/fractures", "both \"Fractures\" and \"fractures\" are given; give one");
  if (need_fractures && !thesis_form && !list_form)
    r.fail("",
           "no fractures: expected a \"Fractures\" array (thesis format) or a \"fractures\" array "
           "(list format)");
  if (list_form) {
    read_list_form(cfg, r, root, options.fractures);
    for (const auto& [key, value] : root.items())
      if (key != "domain" && key != "fractures") r.ignore("/" + key, key);
    cfg.ignored_keys = r.ignored_keys();
    if (options.fractures.renumber_duplicate_indices) renumber_duplicates(cfg.fractures);
    return cfg;
  }

  std::string key;
  const json* grid = r.one_of(root, "", {"PZGenGrid"}, &key);
  const json* mesh = r.one_of(root, "", {"Mesh"}, &key);
  if (grid && mesh)
    r.fail("/Mesh", "both \"PZGenGrid\" and \"Mesh\" are given; give one coarse mesh");
  if (grid) {
    cfg.grid = read_grid(r, *grid, "/PZGenGrid");
    cfg.fractures.domain = cfg.grid->box;
  }
  if (mesh) read_mesh_path(cfg, r, *mesh, "/Mesh", options);

  if (const json* v = r.one_of(root, "", {"TolDist", "toldist", "Tolerable Distance"}, &key)) {
    const double d = r.finite_number(*v, "/" + key, key);
    if (!(d >= 0)) r.fail("/" + key, key + " must be >= 0 (got " + fmt(d) + ")");
    cfg.tol_dist = d;
  }
  if (const json* v = r.one_of(root, "", {"TolAngle", "tolangle", "Tolerable Angle"}, &key)) {
    const double a = r.finite_number(*v, "/" + key, key);
    if (!(a >= 0 && a <= std::numbers::pi / 2))
      r.fail("/" + key, key + " must be an angle in radians from 0 to pi/2 (got " + fmt(a) + ")");
    cfg.tol_angle = a;
  }
  if (const json* v = r.one_of(root, "", {"PreRefine", "prerefine"}, &key))
    cfg.pre_refine = r.integer(*v, "/" + key, key, 0, 100);
  if (const auto f = root.find("Fractures"); f != root.end())
    read_config_fractures(cfg, r, *f, "/Fractures", options.fractures);

  static const std::set<std::string> known = {"$schema",   "PZGenGrid", "Mesh",
                                              "TolDist",   "toldist",   "Tolerable Distance",
                                              "TolAngle",  "tolangle",  "Tolerable Angle",
                                              "PreRefine", "prerefine", "Fractures"};
  for (const auto& [k, value] : root.items())
    if (!known.count(k)) r.ignore("/" + k, k);
  cfg.ignored_keys = r.ignored_keys();
  if (options.fractures.renumber_duplicate_indices) renumber_duplicates(cfg.fractures);
  return cfg;
}

}  // namespace

DfnConfig parse_dfn_config(std::string_view text, const std::string& path,
                           const DfnConfigOptions& options) {
  return parse_config(text, path, options, /*need_fractures=*/false);
}

DfnConfig read_dfn_config(const std::string& path, const DfnConfigOptions& options) {
  return parse_dfn_config(read_whole_file(path, "configuration file"), path, options);
}

FractureList parse_fractures_json(std::string_view text, const std::string& file,
                                  const FractureReadOptions& options) {
  DfnConfigOptions config_options;
  config_options.require_mesh_file = false;
  config_options.fractures = options;
  return parse_config(text, file, config_options, /*need_fractures=*/true).fractures;
}

// =========================================================================================
// Gmsh .geo.

namespace {
namespace geo {

enum class Kind { Ident, Number, String, Punct, End };

struct Token {
  Kind kind = Kind::End;
  std::string text;
  double number = 0;
  int line = 0;
  std::size_t offset = 0;  // where it starts in the file's text
};

bool is_ident_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool is_ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

std::vector<Token> tokenize(std::string_view text, const std::string& file) {
  std::vector<Token> out;
  int line = 1;
  const std::size_t n = text.size();
  std::size_t i = 0;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") i = 3;
  static const char* const two_char[] = {"==", "!=", "<=", ">=", "&&", "||",
                                         "+=", "-=", "*=", "/=", "++", "--"};
  while (i < n) {
    const char c = text[i];
    if (c == '\n') {
      ++line, ++i;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      ++i;
      continue;
    }
    if (c == '/' && i + 1 < n && text[i + 1] == '/') {
      while (i < n && text[i] != '\n') ++i;
      continue;
    }
    if (c == '/' && i + 1 < n && text[i + 1] == '*') {
      const std::size_t close = text.find("*/", i + 2);
      if (close == std::string_view::npos) throw ParseError(file, line, "unterminated /* comment");
      line += int(
          std::count(text.begin() + std::ptrdiff_t(i), text.begin() + std::ptrdiff_t(close), '\n'));
      i = close + 2;
      continue;
    }
    Token t;
    t.line = line;
    t.offset = i;
    if (is_ident_start(c)) {
      const std::size_t start = i;
      while (i < n && is_ident_char(text[i])) ++i;
      t.kind = Kind::Ident;
      t.text = std::string(text.substr(start, i - start));
    } else if (is_digit(c) || (c == '.' && i + 1 < n && is_digit(text[i + 1]))) {
      const std::size_t start = i;
      while (i < n && is_digit(text[i])) ++i;
      if (i < n && text[i] == '.') {
        ++i;
        while (i < n && is_digit(text[i])) ++i;
      }
      if (i < n && (text[i] == 'e' || text[i] == 'E')) {
        std::size_t k = i + 1;
        if (k < n && (text[k] == '+' || text[k] == '-')) ++k;
        if (k < n && is_digit(text[k])) {
          i = k;
          while (i < n && is_digit(text[i])) ++i;
        }
      }
      t.kind = Kind::Number;
      t.text = std::string(text.substr(start, i - start));
      if (!parse_double(t.text, t.number))
        throw ParseError(file, line, "bad number " + quote_text(t.text));
    } else if (c == '"') {
      ++i;
      std::string s;
      while (i < n && text[i] != '"') {
        if (text[i] == '\n') throw ParseError(file, line, "unterminated string");
        if (text[i] == '\\' && i + 1 < n) ++i;
        s += text[i++];
      }
      if (i >= n) throw ParseError(file, line, "unterminated string");
      ++i;
      t.kind = Kind::String;
      t.text = std::move(s);
    } else {
      t.kind = Kind::Punct;
      for (const char* op : two_char)
        if (text.substr(i, 2) == op) t.text = op;
      if (t.text.empty()) {
        if (!std::strchr("(){}[],;=+-*/^%<>!?:.#&|~", c) || c == '\0')
          throw ParseError(file, line,
                           "unexpected character " + quote_text(std::string_view(&c, 1)));
        t.text = std::string(1, c);
      }
      i += t.text.size();
    }
    out.push_back(std::move(t));
  }
  Token end;
  end.line = line;
  end.offset = n;
  out.push_back(end);
  return out;
}

struct GeoPoint {
  Point3 p;
  int line;
};
struct GeoLine {
  long a, b;
  int line;
};
struct GeoLoop {
  std::vector<long> lines;  // signed: negative = reversed
  int line;
};
struct GeoSurface {
  long id;
  std::vector<long> loops;  // outer loop first (signed), then holes
  int line;
};
struct GeoPhysical {
  std::string name;
  std::vector<long> surfaces;
  int line;
};

constexpr int kMaxDepth = 200;
constexpr std::size_t kMaxListSize = 1000000;  // list entries in a whole file

class Parser {
 public:
  Parser(std::string_view text, std::vector<Token> tokens, std::string file,
         const FractureReadOptions& options)
      : text_(text), t_(std::move(tokens)), file_(std::move(file)), options_(options) {
    try {
      pattern_ =
          std::regex(options_.geo_fracture_pattern, std::regex::ECMAScript | std::regex::icase);
    } catch (const std::regex_error& e) {
      throw dfn::kernel::InputError("invalid .geo fracture pattern " +
                                    quote_text(options_.geo_fracture_pattern) + ": " + e.what());
    }
  }

  FractureList run() {
    while (peek().kind != Kind::End) statement();
    return fractures();
  }

 private:
  // ---------------------------------------------------------------- tokens
  const Token& peek(std::size_t k = 0) const { return t_[std::min(pos_ + k, t_.size() - 1)]; }
  const Token& take() {
    const Token& t = t_[pos_];
    if (pos_ + 1 < t_.size()) ++pos_;
    return t;
  }
  static bool is(const Token& t, std::string_view punct) {
    return t.kind == Kind::Punct && t.text == punct;
  }
  static bool is_word(const Token& t, std::string_view word) {
    return t.kind == Kind::Ident && t.text == word;
  }
  static std::string show(const Token& t) {
    switch (t.kind) {
      case Kind::End:
        return "the end of the file";
      case Kind::String:
        return quote_text("\"" + t.text + "\"");
      default:
        return quote_text(t.text);
    }
  }
  [[noreturn]] void fail(int line, const std::string& message) const {
    throw ParseError(file_, line, message);
  }
  void expect(std::string_view punct) {
    if (!is(peek(), punct))
      fail(peek().line,
           "expected " + quote_text(punct) + " in " + statement_ + ", got " + show(peek()));
    take();
  }
  void expect_word(std::string_view word) {
    if (!is_word(peek(), word))
      fail(peek().line,
           "expected " + quote_text(word) + " in " + statement_ + ", got " + show(peek()));
    take();
  }
  // The statement from the current token to its ';' as written (spaces collapsed), for
  // messages.
  std::string describe_statement() const {
    std::size_t end = pos_;
    while (t_[end].kind != Kind::End && !is(t_[end], ";")) ++end;
    const std::size_t from = t_[pos_].offset;
    const std::string_view raw = text_.substr(from, t_[end].offset - from);
    std::string s;
    for (char c : raw) {
      const bool space = c == ' ' || c == '\t' || c == '\n' || c == '\r';
      if (space && (s.empty() || s.back() == ' ')) continue;
      s += space ? ' ' : c;
    }
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return quote_text(s, 60);
  }
  void skip_statement() {
    int depth = 0;
    while (peek().kind != Kind::End) {
      const Token& t = take();
      if (is(t, "{") || is(t, "(") || is(t, "[")) ++depth;
      if (is(t, "}") || is(t, ")") || is(t, "]")) --depth;
      if (is(t, ";") && depth <= 0) return;
    }
    fail(peek().line, "missing ';' at the end of " + statement_);
  }

  // ---------------------------------------------------------------- statements
  void statement() {
    const Token& t = peek();
    statement_ = "the statement at line " + std::to_string(t.line);
    if (is(t, ";")) {
      take();
      return;
    }
    if (t.kind != Kind::Ident)
      fail(t.line, "unexpected " + show(t) + " at the start of a statement");
    const Token& t1 = peek(1);
    const std::string& w = t.text;

    if (t1.kind == Kind::Punct &&
        (t1.text == "=" || t1.text == "+=" || t1.text == "-=" || t1.text == "*=" ||
         t1.text == "/=" || t1.text == "++" || t1.text == "--"))
      return assignment();
    if (is(t1, ".")) {
      static const std::set<std::string> categories = {
          "Mesh", "Geometry", "General", "Print", "Solver", "PostProcessing", "View", "Plugin"};
      if (!categories.count(w)) fail(t.line, "unsupported statement " + describe_statement());
      return skip_statement();  // an option: it does not change the geometry
    }
    if (w == "Point" && is(t1, "(")) return point();
    if ((w == "Line" || w == "Curve") && is_word(t1, "Loop")) return curve_loop();
    if (w == "Line" && is(t1, "(")) return line();
    if (w == "Plane" && is_word(t1, "Surface")) return plane_surface();
    if (w == "Surface" && is_word(t1, "Loop")) return counted(max_surface_loop_, 2);
    if (w == "Volume" && is(t1, "(")) return counted(max_volume_, 1);
    if (w == "Physical") return physical();
    if ((w == "Point" || w == "Line" || w == "Curve" || w == "Surface" || w == "Volume") &&
        is(t1, "{"))
      return embedded();
    static const std::set<std::string> mesh_only = {
        "Transfinite",   "Recombine",  "Smoother",   "Coherence", "Characteristic", "MeshSize",
        "MeshAlgorithm", "Field",      "Background", "Periodic",  "Compound",       "Reverse",
        "ReverseMesh",   "SetFactory", "Printf",     "Mesh",      "Hide",           "Show",
        "Color",         "Save",       "Sleep",      "Geometry"};
    if (mesh_only.count(w)) return skip_statement();
    if (w == "Surface" && is(t1, "("))
      fail(t.line,
           "Surface(...) (a surface filling) is not supported: fractures must be Plane Surface");
    fail(t.line, "unsupported statement " + describe_statement());
  }

  void assignment() {
    const Token& name = take();
    const std::string op = take().text;
    statement_ = "the assignment to " + quote_text(name.text);
    if (reserved(name.text)) fail(name.line, "cannot assign to " + quote_text(name.text));
    double value = 1;
    if (op != "++" && op != "--") {
      if (peek().kind == Kind::String)
        fail(peek().line, "string variables are not supported (" + quote_text(name.text) + ")");
      if (is(peek(), "{"))
        fail(peek().line, "list variables are not supported (" + quote_text(name.text) + ")");
      value = expression();
    }
    expect(";");
    if (op == "=") {
      vars_[name.text] = value;
      return;
    }
    const auto it = vars_.find(name.text);
    if (it == vars_.end()) fail(name.line, "undefined variable " + quote_text(name.text));
    if (op == "+=" || op == "++") it->second += value;
    if (op == "-=" || op == "--") it->second -= value;
    if (op == "*=") it->second *= value;
    if (op == "/=") it->second /= value;
  }

  static bool reserved(const std::string& name) {
    static const std::set<std::string> names = {"Pi",    "newp",  "newl",  "newc", "news",
                                                "newll", "newcl", "newsl", "newv", "newreg"};
    return names.count(name) > 0;
  }

  // `Keyword(id) = {list};` — returns the id and the list.
  std::pair<long, std::vector<double>> definition(const std::string& what, int words) {
    const int line = peek().line;
    statement_ = what + " at line " + std::to_string(line);
    for (int k = 0; k < words; ++k) take();
    expect("(");
    const long id = entity_id(expression(), line, what);
    expect(")");
    statement_ = what + " " + std::to_string(id);
    expect("=");
    std::vector<double> items = list();
    expect(";");
    return {id, std::move(items)};
  }

  void point() {
    const int line = peek().line;
    auto [id, v] = definition("Point", 1);
    if (v.size() != 3 && v.size() != 4)
      fail(line, "Point " + std::to_string(id) + " needs {x, y, z} or {x, y, z, size} (got " +
                     std::to_string(v.size()) + " values)");
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(v[std::size_t(k)]))
        fail(line, "Point " + std::to_string(id) + ": " + std::string(1, char('x' + k)) +
                       " is not finite (" + fmt(v[std::size_t(k)]) + ")");
    if (const auto it = points_.find(id); it != points_.end())
      fail(line, "Point " + std::to_string(id) + " is defined twice (first at line " +
                     std::to_string(it->second.line) + ")");
    points_[id] = {{v[0], v[1], v[2]}, line};
    max_point_ = std::max(max_point_, id);
  }

  void line() {
    const int at = peek().line;
    auto [id, v] = definition("Line", 1);
    const std::string name = "Line " + std::to_string(id);
    if (v.size() != 2)
      fail(at,
           name + " needs {start point, end point} (got " + std::to_string(v.size()) + " values)");
    long ends[2];
    for (int k = 0; k < 2; ++k) {
      ends[k] = entity_id(v[std::size_t(k)], at, name + " point");
      if (!points_.count(ends[k])) fail(at, name + ": undefined point " + std::to_string(ends[k]));
    }
    if (const auto it = lines_.find(id); it != lines_.end())
      fail(at, name + " is defined twice (first at line " + std::to_string(it->second.line) + ")");
    lines_[id] = {ends[0], ends[1], at};
    max_curve_ = std::max(max_curve_, id);
  }

  void curve_loop() {
    const int at = peek().line;
    const std::string keyword = peek().text + " Loop";
    auto [id, v] = definition(keyword, 2);
    const std::string name = keyword + " " + std::to_string(id);
    if (v.empty()) fail(at, name + " is empty");
    GeoLoop loop{{}, at};
    for (double x : v) {
      const long signed_id = signed_id_of(x, at, name + " line");
      if (!lines_.count(std::labs(signed_id)))
        fail(at, name + ": undefined line " + std::to_string(std::labs(signed_id)));
      loop.lines.push_back(signed_id);
    }
    // Gmsh sorts the (oriented) lines of a loop into a chain, as files rely on: each next
    // line is the first of the remaining ones that starts where the chain ends. Orientations
    // are kept, and the chain must be one closed loop.
    auto start = [&](long l) {
      const GeoLine& g = lines_.at(std::labs(l));
      return l > 0 ? g.a : g.b;
    };
    auto end = [&](long l) {
      const GeoLine& g = lines_.at(std::labs(l));
      return l > 0 ? g.b : g.a;
    };
    std::vector<long> rest(loop.lines.begin() + 1, loop.lines.end());
    std::vector<long> chain{loop.lines.front()};
    while (!rest.empty()) {
      const long last = chain.back();
      if (end(last) == start(chain.front()))
        fail(at, name + " is not one loop: it closes at point " + std::to_string(end(last)) +
                     " before line " + std::to_string(rest.front()) + " is used");
      const auto next =
          std::find_if(rest.begin(), rest.end(), [&](long l) { return start(l) == end(last); });
      if (next == rest.end())
        fail(at, name + " does not close: no line of it starts at point " +
                     std::to_string(end(last)) + ", where line " + std::to_string(last) + " ends");
      chain.push_back(*next);
      rest.erase(next);
    }
    if (end(chain.back()) != start(chain.front()))
      fail(at, name + " does not close: line " + std::to_string(chain.back()) + " ends at point " +
                   std::to_string(end(chain.back())) + " but the first, line " +
                   std::to_string(chain.front()) + ", starts at point " +
                   std::to_string(start(chain.front())));
    loop.lines = std::move(chain);
    if (const auto it = loops_.find(id); it != loops_.end())
      fail(at, name + " is defined twice (first at line " + std::to_string(it->second.line) + ")");
    loops_[id] = std::move(loop);
    max_loop_ = std::max(max_loop_, id);
  }

  void plane_surface() {
    const int at = peek().line;
    auto [id, v] = definition("Plane Surface", 2);
    const std::string name = "Plane Surface " + std::to_string(id);
    if (v.empty()) fail(at, name + " has no curve loop");
    GeoSurface s{id, {}, at};
    for (double x : v) {
      const long l = signed_id_of(x, at, name + " curve loop");
      if (!loops_.count(std::labs(l)))
        fail(at, name + ": undefined curve loop " + std::to_string(std::labs(l)));
      s.loops.push_back(l);
    }
    if (const auto it = surface_index_.find(id); it != surface_index_.end())
      fail(at, name + " is defined twice (first at line " +
                   std::to_string(surfaces_[it->second].line) + ")");
    surface_index_[id] = surfaces_.size();
    surfaces_.push_back(std::move(s));
    max_surface_ = std::max(max_surface_, id);
  }

  // Surface Loop / Volume: only their ids matter (for newsl / newv).
  void counted(long& max_id, int words) {
    const std::string what = words == 2 ? "Surface Loop" : "Volume";
    auto [id, v] = definition(what, words);
    (void)v;
    max_id = std::max(max_id, id);
  }

  void physical() {
    const int at = peek().line;
    take();
    const Token& kind = take();
    static const std::set<std::string> kinds = {"Point", "Line", "Curve", "Surface", "Volume"};
    if (kind.kind != Kind::Ident || !kinds.count(kind.text))
      fail(at, "expected Point, Line, Curve, Surface or Volume after Physical, got " + show(kind));
    statement_ = "Physical " + kind.text + " at line " + std::to_string(at);
    expect("(");
    std::string name;
    if (peek().kind == Kind::String) {
      name = take().text;
      if (is(peek(), ",")) {
        take();
        (void)entity_id(expression(), at, "Physical " + kind.text + " tag");
      }
    } else {
      (void)entity_id(expression(), at, "Physical " + kind.text + " tag");
    }
    expect(")");
    if (!is(peek(), "=") && !is(peek(), "+="))
      fail(peek().line, "expected '=' or '+=' in " + statement_ + ", got " + show(peek()));
    take();
    const std::vector<double> items = list();
    expect(";");
    // Only the groups that name fractures are kept.
    if (kind.text != "Surface" || name.empty() || !std::regex_search(name, pattern_)) return;
    std::vector<long> ids;
    for (double x : items) ids.push_back(std::labs(signed_id_of(x, at, "Physical Surface entry")));
    for (GeoPhysical& g : physical_surfaces_)
      if (!name.empty() && g.name == name) {
        g.surfaces.insert(g.surfaces.end(), ids.begin(), ids.end());
        return;
      }
    physical_surfaces_.push_back({name, std::move(ids), at});
  }

  // `Line{...} In Surface{...};` and the like: embedded entities, no effect on the polygons.
  void embedded() {
    statement_ = peek().text + "{...} In ... at line " + std::to_string(peek().line);
    take();
    (void)list();
    expect_word("In");
    if (!is_word(peek(), "Surface") && !is_word(peek(), "Volume"))
      fail(peek().line, "expected Surface or Volume after In, got " + show(peek()));
    take();
    (void)list();
    expect(";");
  }

  // ---------------------------------------------------------------- lists and ids
  std::vector<double> list() {
    expect("{");
    std::vector<double> out;
    if (is(peek(), "}")) {
      take();
      return out;
    }
    for (;;) {
      const int at = peek().line;
      const double a = expression();
      if (is(peek(), ":")) {  // a range a:b or a:b:step
        take();
        const double b = expression();
        double step = 1;
        if (is(peek(), ":")) {
          take();
          step = expression();
        }
        if (!std::isfinite(a) || !std::isfinite(b) || !std::isfinite(step) || step == 0)
          fail(at, "bad range " + fmt(a) + ":" + fmt(b) + ":" + fmt(step) + " in " + statement_);
        const double count = std::floor((b - a) / step + 1e-9) + 1;
        if (count > double(kMaxListSize - list_entries_))
          fail(at, "range too long in " + statement_);
        list_entries_ += count > 0 ? std::size_t(count) : 0;
        for (double k = 0; k < count; ++k) out.push_back(a + k * step);
      } else {
        if (++list_entries_ > kMaxListSize)
          fail(at, "too many list entries in the file (more than " + std::to_string(kMaxListSize) +
                       ") in " + statement_);
        out.push_back(a);
      }
      if (is(peek(), "}")) {
        take();
        return out;
      }
      expect(",");
    }
  }

  long entity_id(double v, int line, const std::string& what) const {
    if (!(v >= 1 && v <= 2147483647.0 && v == std::floor(v)))
      fail(line, what + " tag must be a positive integer (got " + fmt(v) + ")");
    return long(v);
  }
  long signed_id_of(double v, int line, const std::string& what) const {
    if (!(std::fabs(v) >= 1 && std::fabs(v) <= 2147483647.0 && v == std::floor(v)))
      fail(line, what + " must be a non-zero integer (got " + fmt(v) + ")");
    return long(v);
  }

  // ---------------------------------------------------------------- expressions
  struct Depth {
    Parser& p;
    explicit Depth(Parser& parser) : p(parser) {
      if (++p.depth_ > kMaxDepth)
        p.fail(p.peek().line, "expression nested too deeply in " + p.statement_);
    }
    ~Depth() { --p.depth_; }
  };

  double expression() {
    Depth guard(*this);
    const double c = logical_or();
    if (!is(peek(), "?")) return c;
    take();
    const double a = expression();
    expect(":");
    const double b = expression();
    return c != 0 ? a : b;
  }
  double logical_or() {
    double v = logical_and();
    while (is(peek(), "||")) {
      take();
      const double w = logical_and();
      v = (v != 0 || w != 0) ? 1 : 0;
    }
    return v;
  }
  double logical_and() {
    double v = equality();
    while (is(peek(), "&&")) {
      take();
      const double w = equality();
      v = (v != 0 && w != 0) ? 1 : 0;
    }
    return v;
  }
  double equality() {
    double v = relation();
    while (is(peek(), "==") || is(peek(), "!=")) {
      const bool eq = take().text == "==";
      const double w = relation();
      v = ((v == w) == eq) ? 1 : 0;
    }
    return v;
  }
  double relation() {
    double v = sum();
    while (is(peek(), "<") || is(peek(), ">") || is(peek(), "<=") || is(peek(), ">=")) {
      const std::string op = take().text;
      const double w = sum();
      v = (op == "<" ? v < w : op == ">" ? v > w : op == "<=" ? v <= w : v >= w) ? 1 : 0;
    }
    return v;
  }
  double sum() {
    double v = product();
    while (is(peek(), "+") || is(peek(), "-")) {
      const bool plus = take().text == "+";
      const double w = product();
      v = plus ? v + w : v - w;
    }
    return v;
  }
  double product() {
    double v = unary();
    while (is(peek(), "*") || is(peek(), "/") || is(peek(), "%")) {
      const std::string op = take().text;
      const double w = unary();
      v = op == "*" ? v * w : op == "/" ? v / w : std::fmod(v, w);
    }
    return v;
  }
  double unary() {
    Depth guard(*this);
    if (is(peek(), "-")) return take(), -unary();
    if (is(peek(), "+")) return take(), unary();
    if (is(peek(), "!")) return take(), (unary() == 0 ? 1.0 : 0.0);
    const double base = primary();
    if (!is(peek(), "^")) return base;
    take();
    return std::pow(base,
                    unary());  // right-associative, binds tighter than unary minus on its left
  }
  double primary() {
    const Token& t = peek();
    if (t.kind == Kind::Number) return take().number;
    if (is(t, "(")) {
      take();
      const double v = expression();
      expect(")");
      return v;
    }
    if (t.kind != Kind::Ident)
      fail(t.line, "expected a number or a name in " + statement_ + ", got " + show(t));
    const Token& name = take();
    if (is(peek(), "(") || is(peek(), "[")) return call(name);
    if (name.text == "Pi") return std::numbers::pi;
    if (name.text == "newp") return double(max_point_ + 1);
    if (name.text == "newl" || name.text == "newc") return double(max_curve_ + 1);
    if (name.text == "news") return double(max_surface_ + 1);
    if (name.text == "newll" || name.text == "newcl") return double(max_loop_ + 1);
    if (name.text == "newsl") return double(max_surface_loop_ + 1);
    if (name.text == "newv") return double(max_volume_ + 1);
    if (name.text == "newreg")
      return double(std::max({max_point_, max_curve_, max_surface_, max_loop_, max_surface_loop_,
                              max_volume_}) +
                    1);
    const auto it = vars_.find(name.text);
    if (it == vars_.end())
      fail(name.line, "undefined variable " + quote_text(name.text) + " in " + statement_);
    return it->second;
  }
  double call(const Token& name) {
    using F1 = double (*)(double);
    using F2 = double (*)(double, double);
    static const std::map<std::string, F1> one = {
        {"Sqrt", [](double x) { return std::sqrt(x); }},
        {"Sin", [](double x) { return std::sin(x); }},
        {"Cos", [](double x) { return std::cos(x); }},
        {"Tan", [](double x) { return std::tan(x); }},
        {"Asin", [](double x) { return std::asin(x); }},
        {"Acos", [](double x) { return std::acos(x); }},
        {"Atan", [](double x) { return std::atan(x); }},
        {"Sinh", [](double x) { return std::sinh(x); }},
        {"Cosh", [](double x) { return std::cosh(x); }},
        {"Tanh", [](double x) { return std::tanh(x); }},
        {"Exp", [](double x) { return std::exp(x); }},
        {"Log", [](double x) { return std::log(x); }},
        {"Log10", [](double x) { return std::log10(x); }},
        {"Fabs", [](double x) { return std::fabs(x); }},
        {"Abs", [](double x) { return std::fabs(x); }},
        {"Floor", [](double x) { return std::floor(x); }},
        {"Ceil", [](double x) { return std::ceil(x); }},
        {"Round", [](double x) { return std::round(x); }},
    };
    static const std::map<std::string, F2> two = {
        {"Atan2", [](double y, double x) { return std::atan2(y, x); }},
        {"Fmod", [](double a, double b) { return std::fmod(a, b); }},
        {"Modulo", [](double a, double b) { return std::fmod(a, b); }},
        {"Hypot", [](double a, double b) { return std::hypot(a, b); }},
        {"Min", [](double a, double b) { return std::min(a, b); }},
        {"Max", [](double a, double b) { return std::max(a, b); }},
    };
    const auto f1 = one.find(name.text);
    const auto f2 = two.find(name.text);
    if (f1 == one.end() && f2 == two.end())
      fail(name.line, "unknown function " + quote_text(name.text) + " in " + statement_);
    const std::string close = is(take(), "(") ? ")" : "]";
    std::vector<double> args;
    if (!is(peek(), close)) {
      args.push_back(expression());
      while (is(peek(), ",")) take(), args.push_back(expression());
    }
    expect(close);
    const std::size_t arity = f1 != one.end() ? 1 : 2;
    if (args.size() != arity)
      fail(name.line, quote_text(name.text) + " takes " + std::to_string(arity) +
                          " argument(s), got " + std::to_string(args.size()));
    return arity == 1 ? f1->second(args[0]) : f2->second(args[0], args[1]);
  }

  // ---------------------------------------------------------------- fractures
  std::vector<long> corner_points(const GeoSurface& s, std::size_t loop = 0) const {
    const long signed_loop = s.loops[loop];
    std::vector<long> out;
    for (long l : loops_.at(std::labs(signed_loop)).lines) {
      const GeoLine& g = lines_.at(std::labs(l));
      out.push_back(l > 0 ? g.a : g.b);
    }
    if (signed_loop < 0) std::reverse(out.begin(), out.end());
    return out;
  }

  // Twice the signed area of a loop projected along `axis` (inexact; a coverage measure).
  double projected_area(const std::vector<long>& pts, int axis) const {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    double a = 0;
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const Point3& p = points_.at(pts[k]).p;
      const Point3& q = points_.at(pts[(k + 1) % pts.size()]).p;
      a += p[u] * q[v] - q[u] * p[v];
    }
    return a / 2;
  }

  // Face 2*axis + side of `box` that every corner of s lies on, within `tolerance`, or -1.
  // (Recognising the domain's boundary is bookkeeping, not a topological decision: domain
  // faces that carry fracture corners rounded off them still count.)
  int face_of(const GeoSurface& s, const Box& box, double tolerance) const {
    const std::vector<long> pts = corner_points(s);
    for (int axis = 0; axis < 3; ++axis)
      for (int side = 0; side < 2; ++side) {
        const double value = side ? box.max[axis] : box.min[axis];
        if (std::all_of(pts.begin(), pts.end(), [&](long id) {
              return std::fabs(points_.at(id).p[axis] - value) <= tolerance;
            }))
          return 2 * axis + side;
      }
    return -1;
  }

  // The coordinate along `axis` of the plane of s when s is perpendicular to the axis within
  // `tolerance`: the value most of its corners have.
  std::optional<double> axis_plane(const GeoSurface& s, int axis, double tolerance) const {
    const std::vector<long> pts = corner_points(s);
    std::map<double, int> count;
    double lo = points_.at(pts[0]).p[axis], hi = lo;
    for (long id : pts) {
      const double v = points_.at(id).p[axis];
      lo = std::min(lo, v), hi = std::max(hi, v);
      ++count[v];
    }
    if (!(hi - lo <= tolerance)) return std::nullopt;
    return std::max_element(count.begin(), count.end(),
                            [](const auto& a, const auto& b) { return a.second < b.second; })
        ->first;
  }

  FractureList fractures() {
    FractureList out;
    if (points_.empty()) fail(0, "no fractures: the file defines no points");
    Box bbox{points_.begin()->second.p, points_.begin()->second.p};
    for (const auto& [id, pt] : points_)
      for (int axis = 0; axis < 3; ++axis) {
        double* lo = axis == 0 ? &bbox.min.x : axis == 1 ? &bbox.min.y : &bbox.min.z;
        double* hi = axis == 0 ? &bbox.max.x : axis == 1 ? &bbox.max.y : &bbox.max.z;
        *lo = std::min(*lo, pt.p[axis]);
        *hi = std::max(*hi, pt.p[axis]);
      }

    // The domain: the box between the outermost axis-aligned plane surfaces, when plane
    // surfaces cover its six faces. (Not simply the bounding box of the points: fracture
    // corners may stick out of the domain by rounding, as in the benchmark's case 4.)
    double tolerance = 1e-9 * dfn::kernel::distance_inexact(bbox.min, bbox.max);
    if (!std::isfinite(tolerance)) tolerance = 0;
    {
      Box box = bbox;
      bool found[3] = {false, false, false};
      for (const GeoSurface& s : surfaces_) {
        for (int axis = 0; axis < 3; ++axis) {
          const std::optional<double> plane = axis_plane(s, axis, tolerance);
          if (!plane) continue;
          const double value = *plane;
          double* lo = axis == 0 ? &box.min.x : axis == 1 ? &box.min.y : &box.min.z;
          double* hi = axis == 0 ? &box.max.x : axis == 1 ? &box.max.y : &box.max.z;
          if (!found[axis]) *lo = *hi = value;
          found[axis] = true;
          *lo = std::min(*lo, value);
          *hi = std::max(*hi, value);
        }
      }
      double covered[6] = {0, 0, 0, 0, 0, 0};
      if (found[0] && found[1] && found[2])
        for (const GeoSurface& s : surfaces_) {
          const int face = face_of(s, box, tolerance);
          if (face < 0) continue;
          double area = std::fabs(projected_area(corner_points(s), face / 2));
          for (std::size_t h = 1; h < s.loops.size(); ++h)
            area -= std::fabs(projected_area(corner_points(s, h), face / 2));
          covered[face] += area;
        }
      bool is_box = found[0] && found[1] && found[2];
      for (int face = 0; face < 6 && is_box; ++face) {
        const int axis = face / 2, u = (axis + 1) % 3, v = (axis + 2) % 3;
        const double area = (box.max[u] - box.min[u]) * (box.max[v] - box.min[v]);
        if (!(area > 0 && std::fabs(covered[face] - area) <= 1e-9 * area)) is_box = false;
      }
      if (is_box) out.domain = box;
    }
    const Box& outer = out.domain ? *out.domain : bbox;

    // Which surfaces are fractures, and their indices.
    struct Chosen {
      long surface;
      const GeoPhysical* group;
    };
    std::vector<Chosen> chosen;
    std::set<long> taken;
    bool by_name = false;
    std::string how;
    for (const GeoPhysical& g : physical_surfaces_) {  // the groups whose name matches
      by_name = true;
      for (long s : g.surfaces) {
        if (!surface_index_.count(s))
          fail(g.line, "Physical Surface " + quote_text(g.name) + " refers to surface " +
                           std::to_string(s) + ", which is not a Plane Surface of this file");
        if (taken.insert(s).second) chosen.push_back({s, &g});
      }
    }
    if (!by_name)
      for (const GeoSurface& s : surfaces_)
        if (face_of(s, outer, tolerance) < 0) chosen.push_back({s.id, nullptr});
    if (chosen.empty())
      fail(0, "no fractures: no Physical Surface name matches " +
                  quote_text(options_.geo_fracture_pattern) +
                  " and every plane surface lies on a face of the domain box");

    // Indices from the names (FRACTURE_<i>) when every group is one surface with a number.
    std::vector<long> name_index(chosen.size(), -1);
    bool numbered = by_name;
    for (std::size_t k = 0; k < chosen.size() && numbered; ++k) {
      const GeoPhysical& g = *chosen[k].group;
      std::size_t d = g.name.size();
      while (d > 0 && is_digit(g.name[d - 1])) --d;
      if (g.surfaces.size() != 1 || d == g.name.size() || g.name.size() - d > 9) {
        numbered = false;
        break;
      }
      name_index[k] = std::stol(g.name.substr(d));
    }

    IndexRegistry registry(options_);
    for (std::size_t k = 0; k < chosen.size(); ++k) {
      const GeoSurface& s = surfaces_[surface_index_.at(chosen[k].surface)];
      FractureSpec f;
      f.index = numbered ? int(name_index[k]) : int(k);
      f.limit = options_.default_limit;
      f.material_id = default_material_id(f.index);
      f.file = file_;
      f.line = s.line;
      registry.add(f);
      if (s.loops.size() > 1)
        fail(s.line, "fracture " + std::to_string(f.index) + ": Plane Surface " +
                         std::to_string(s.id) + " has a hole (curve loop " +
                         std::to_string(std::labs(s.loops[1])) +
                         "); a fracture with a hole is not convex");
      std::vector<std::string> names;
      for (long id : corner_points(s)) {
        f.corners.push_back(points_.at(id).p);
        names.push_back("Point(" + std::to_string(id) + ")");
      }
      validate_fracture(f, {}, options_.geo_split_tolerance, options_, &names);
      out.fractures.push_back(std::move(f));
    }
    return out;
  }

  std::string_view text_;
  std::regex pattern_;
  std::size_t list_entries_ = 0;  // over the whole file, bounded (ranges make lists cheap to write)
  std::vector<Token> t_;
  std::size_t pos_ = 0;
  std::string file_;
  const FractureReadOptions& options_;
  std::string statement_;
  int depth_ = 0;

  std::map<std::string, double> vars_;
  std::map<long, GeoPoint> points_;
  std::map<long, GeoLine> lines_;
  std::map<long, GeoLoop> loops_;
  std::vector<GeoSurface> surfaces_;
  std::map<long, std::size_t> surface_index_;
  std::vector<GeoPhysical> physical_surfaces_;
  long max_point_ = 0, max_curve_ = 0, max_loop_ = 0, max_surface_ = 0, max_surface_loop_ = 0,
       max_volume_ = 0;
};

}  // namespace geo
}  // namespace

FractureList parse_fractures_geo(std::string_view text, const std::string& file,
                                 const FractureReadOptions& options) {
  geo::Parser parser(text, geo::tokenize(text, file), file, options);
  return parser.run();
}

}  // namespace dfn::io
