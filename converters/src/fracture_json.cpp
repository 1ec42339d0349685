// JSON fracture lists and configurations (see fracture_json.h): the thesis' configuration
// ("Fractures", "PZGenGrid" or "Mesh", tolerances) and the list form ("fractures",
// "domain"). nlohmann::json parses; a light scan of the text gives each value's line.

#include "dfnkit/io/fracture_json.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "dfnkit/io/parse_error.h"
#include "fracture_common.h"

namespace dfn::io {

namespace {

using namespace detail;
using nlohmann::json;

bool is_json_digit(char c) { return c >= '0' && c <= '9'; }

// Skips the comment at text[i], if there is one ("//" to the end of the line, or "/* */"),
// counting the line breaks it holds.
bool skip_comment(std::string_view text, std::size_t& i, int& line) {
  const std::size_t n = text.size();
  if (text[i] != '/' || i + 1 >= n) return false;
  if (text[i + 1] == '/') {
    while (i < n && text[i] != '\n') ++i;
    return true;
  }
  if (text[i + 1] != '*') return false;
  for (i += 2; i < n && !(text[i] == '*' && i + 1 < n && text[i + 1] == '/'); ++i)
    if (text[i] == '\n') ++line;
  i += 2;
  return true;
}

// Skips the string that starts at text[i] (its '"'); returns what is between the quotes.
std::string_view skip_string(std::string_view text, std::size_t& i) {
  const std::size_t n = text.size();
  const std::size_t start = ++i;
  while (i < n && text[i] != '"') i += text[i] == '\\' ? 2 : 1;
  const std::string_view s = text.substr(start, std::min(i, n) - start);
  ++i;
  return s;
}

// The line of every value of a JSON text, by JSON pointer ("/Fractures/3/Nodes/1"), from a
// light scan of text that nlohmann::json has already accepted (comments allowed). Duplicate keys
// keep the last value, as nlohmann::json does.
class JsonLines {
 public:
  explicit JsonLines(std::string_view text) {
    const std::size_t n = text.size();
    std::size_t i = 0;
    while (i < n) {
      const char c = text[i];
      if (c == '\n') {
        ++line_, ++i;
      } else if (c == ' ' || c == '\t' || c == '\r') {
        ++i;
      } else if (skip_comment(text, i, line_)) {
        // i is past it
      } else if (c == '"') {
        string_value(skip_string(text, i));
      } else if (c == '{' || c == '[') {
        open(c == '{');
        ++i;
      } else if (c == '}' || c == ']') {
        close();
        ++i;
      } else if (c == ',') {
        comma();
        ++i;
      } else if (c == ':') {
        ++i;
      } else {  // a number or a literal
        if (!deep_) lines_[path_of_value()] = line_;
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
  struct Frame {
    bool object;
    std::string path;
    std::string key;
    int index = 0;
    bool expect_key = true;
  };

  std::string path_of_value() const {
    if (stack_.empty()) return "";
    const Frame& f = stack_.back();
    return f.path + "/" + (f.object ? f.key : std::to_string(f.index));
  }

  // A string is an object's key or a value.
  void string_value(std::string_view s) {
    if (deep_) return;
    if (!stack_.empty() && stack_.back().object && stack_.back().expect_key) {
      stack_.back().key = std::string(s);
      stack_.back().expect_key = false;
    } else {
      lines_[path_of_value()] = line_;
    }
  }

  void open(bool object) {
    if (deep_ || stack_.size() >= kDepth) {
      ++deep_;
      return;
    }
    std::string path = path_of_value();
    lines_[path] = line_;
    stack_.push_back({object, std::move(path), {}, 0, true});
  }

  void close() {
    if (deep_)
      --deep_;
    else if (!stack_.empty())
      stack_.pop_back();
  }

  void comma() {
    if (deep_ || stack_.empty()) return;
    if (stack_.back().object)
      stack_.back().expect_key = true;
    else
      ++stack_.back().index;
  }

  // Lines are kept for values at most kDepth levels deep: the readers ask about no deeper
  // ones, and deeper paths would cost memory quadratic in the nesting of bad input.
  static constexpr std::size_t kDepth = 8;
  std::vector<Frame> stack_;
  std::size_t deep_ = 0;  // open containers below kDepth, not on the stack
  int line_ = 1;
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
    } else if (skip_comment(text, i, line)) {
      // i is past it
    } else if (c == '"') {
      skip_string(text, i);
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

  /// Each ignored key once, with the line of its first occurrence, in file order.
  std::vector<std::pair<int, std::string>> ignored_with_lines() const {
    std::vector<std::pair<int, std::string>> sorted = ignored_;
    std::stable_sort(sorted.begin(), sorted.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<std::pair<int, std::string>> out;
    std::set<std::string> seen;
    for (const auto& [l, name] : sorted)
      if (seen.insert(name).second) out.emplace_back(l, name);
    return out;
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
// The box of PZGenGrid: from its origin (0 when not given) to its end point, or over its
// dimensions.
Box grid_box(JsonReader& r, const std::string& p, const json* origin, const std::string& origin_key,
             const json& end, const std::string& end_key) {
  const Point3 lo =
      origin ? r.point(*origin, p + "/" + origin_key, "PZGenGrid " + origin_key) : Point3{};
  const Point3 e = r.point(end, p + "/" + end_key, "PZGenGrid " + end_key);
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
  return {lo, hi};
}

CellType grid_cell_type(JsonReader& r, const json& type, const std::string& p) {
  const std::string tp = p + "/MMeshType";
  if (!type.is_string()) r.fail(tp, "MMeshType must be a string (got " + brief(type) + ")");
  const std::string name = type.get<std::string>();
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
  return *ct;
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
  grid.box = grid_box(r, p, origin, origin_key, *end, end_key);

  const std::string cp = p + "/" + cells_key;
  if (!cells->is_array() || cells->size() != 3)
    r.fail(cp, "PZGenGrid " + cells_key + " must be three integers [nx, ny, nz] (got " +
                   brief(*cells) + ")");
  for (std::size_t k = 0; k < 3; ++k)
    grid.cells[k] = r.integer((*cells)[k], cp + "/" + std::to_string(k),
                              "PZGenGrid " + cells_key + "[" + std::to_string(k) + "]", 1,
                              std::numeric_limits<int>::max());
  grid.cell_type = grid_cell_type(r, *type, p);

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

// A fracture object of either form, up to its index (`index_key`: "Index" or "id"), which
// is registered; `where` names it before its index is known.
FractureSpec begin_fracture(JsonReader& r, const json& fj, const std::string& fp, const std::string& where,
                            const char* index_key, IndexRegistry& registry) {
  if (!fj.is_object()) r.fail(fp, where + " must be an object {...} (got " + brief(fj) + ")");
  FractureSpec f;
  f.file = r.file();
  f.line = r.line(fp);
  const auto index = fj.find(index_key);
  if (index == fj.end()) r.fail(fp, where + " has no \"" + index_key + "\"");
  f.index = r.integer(*index, fp + "/" + index_key, where + ": " + index_key, 0, kMaxIndex);
  registry.add(f);
  return f;
}

// The corners of fracture f, from its array `key` ("Nodes" or "points"); returns their lines.
std::vector<int> read_corners(JsonReader& r, const json& fj, const std::string& fp, const char* key,
                              FractureSpec& f) {
  const std::string name = "fracture " + std::to_string(f.index);
  const auto nodes = fj.find(key);
  if (nodes == fj.end()) r.fail(fp, name + " has no \"" + key + "\" (its corners)");
  if (!nodes->is_array())
    r.fail(fp + "/" + key,
           name + ": " + key + " must be an array of [x, y, z] (got " + brief(*nodes) + ")");
  std::vector<int> corner_lines;
  for (std::size_t j = 0; j < nodes->size(); ++j) {
    const std::string np = fp + "/" + key + "/" + std::to_string(j);
    f.corners.push_back(r.point((*nodes)[j], np, name + ": corner " + std::to_string(j)));
    corner_lines.push_back(r.line(np));
  }
  return corner_lines;
}

// The thesis' "Fractures": Index, Limit, MaterialID (or MatID) and Nodes.
void read_config_fractures(DfnConfig& cfg, JsonReader& r, const json& list, const std::string& p,
                           const FractureReadOptions& options) {
  if (!list.is_array()) r.fail(p, "Fractures must be an array [...] (got " + brief(list) + ")");
  IndexRegistry registry(options);
  static const std::set<std::string> known = {"Index", "Limit", "MaterialID", "MatID", "Nodes"};
  for (std::size_t k = 0; k < list.size(); ++k) {
    const json& fj = list[k];
    const std::string fp = p + "/" + std::to_string(k);
    FractureSpec f = begin_fracture(r, fj, fp, "Fractures[" + std::to_string(k) + "]", "Index", registry);
    const std::string name = "fracture " + std::to_string(f.index);
    f.limit = options.limit_for(FractureFormat::Json);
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
    const std::vector<int> corner_lines = read_corners(r, fj, fp, "Nodes", f);
    for (const auto& [key, value] : fj.items())
      if (!known.count(key)) r.ignore(fp + "/" + key, "Fractures[]." + key);
    if (const double moved = validate_fracture(f, corner_lines, 0, options); moved > 0)
      cfg.fractures.warnings.push_back(projected_warning(f, moved));
    cfg.fractures.fractures.push_back(std::move(f));
  }
}

// The list form: "domain" {min, max} and "fractures" [{id, points}].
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
    FractureSpec f = begin_fracture(r, fj, fp, "fractures[" + std::to_string(k) + "]", "id", registry);
    f.limit = options.limit_for(FractureFormat::Json);
    f.material_id = default_material_id(f.index);
    const std::vector<int> corner_lines = read_corners(r, fj, fp, "points", f);
    for (const auto& [key, value] : fj.items())
      if (key != "id" && key != "points") r.ignore(fp + "/" + key, "fractures[]." + key);
    if (const double moved = validate_fracture(f, corner_lines, 0, options); moved > 0)
      cfg.fractures.warnings.push_back(projected_warning(f, moved));
    cfg.fractures.fractures.push_back(std::move(f));
  }
}
// The thesis form's settings: the coarse mesh (PZGenGrid or Mesh), tolerances, refinement,
// fractures.
void read_thesis_form(DfnConfig& cfg, JsonReader& r, const json& root, const DfnConfigOptions& options) {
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
}

// Unknown keys (a typo such as "TolDistance" is one): a warning in the list, one for all,
// or with `strict` an error at the first.
void report_ignored_keys(DfnConfig& cfg, const std::vector<std::pair<int, std::string>>& ignored, bool strict) {
  if (ignored.empty()) return;
  if (strict)
    throw ParseError(cfg.path, ignored.front().first,
                     "unknown key " + quote_text(ignored.front().second, 80) + " (unknown keys are errors in strict mode)");
  std::string text = cfg.path + ": unknown key" + (ignored.size() > 1 ? "s" : "") + " ignored:";
  for (std::size_t k = 0; k < ignored.size(); ++k)
    text += (k ? ", " : " ") + quote_text(ignored[k].second, 80) + " (line " + std::to_string(ignored[k].first) + ")";
  cfg.fractures.warnings.push_back(text);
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
  } else {
    read_thesis_form(cfg, r, root, options);
  }
  cfg.ignored_keys = r.ignored_keys();
  report_ignored_keys(cfg, r.ignored_with_lines(), options.fractures.strict_keys);
  if (options.fractures.renumber_duplicate_indices) renumber_duplicates(cfg.fractures);
  warn_about_fractures(cfg.fractures);
  return cfg;
}
}  // namespace

DfnConfig parse_dfn_config(std::string_view text, const std::string& path,
                           const DfnConfigOptions& options) {
  return parse_config(text, path, options, /*need_fractures=*/false);
}

DfnConfig read_dfn_config(const std::string& path, const DfnConfigOptions& options) {
  return parse_dfn_config(read_whole_file(path, "configuration file").view(), path, options);
}

FractureList parse_fractures_json(std::string_view text, const std::string& file,
                                  const FractureReadOptions& options) {
  DfnConfigOptions config_options;
  config_options.require_mesh_file = false;
  config_options.fractures = options;
  return parse_config(text, file, config_options, /*need_fractures=*/true).fractures;
}

}  // namespace dfn::io
