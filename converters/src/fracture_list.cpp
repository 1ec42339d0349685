// Fracture lists: what the readers share (fracture_common.h: messages, corner cleaning and
// validation, unique indices), and the choice of reader by file extension. The readers are
// fracture_csv.cpp, fracture_json.cpp, fracture_geo.cpp and fracture_dfnworks.cpp.

#include "dfnkit/io/fracture_list.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <memory>
#include <set>
#include <utility>

#include "dfnkit/io/fracture_csv.h"
#include "dfnkit/io/fracture_dfnworks.h"
#include "dfnkit/io/fracture_geo.h"
#include "dfnkit/io/fracture_json.h"
#include "dfnkit/io/parse_error.h"
#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/fracture_polygon.h"
#include "fracture_common.h"
#include "mapped_file.h"

namespace dfn::io {

using namespace detail;

// =========================================================================================
// Common: names, formatting, validation.

namespace detail {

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
  return std::string("(") + fmt(p.x) + ", " + fmt(p.y) + ", " + fmt(p.z) + ")";
}

std::string quote_text(std::string_view s, std::size_t max) {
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

namespace {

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

}  // namespace

double validate_fracture(FractureSpec& f, const std::vector<int>& corner_lines,
                         double split_tolerance, const FractureReadOptions& options,
                         const std::vector<std::string>* corner_names) {
  double moved = 0;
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
    try {
      // Kept with the fracture: the mesher uses this polygon, validated with the user's tolerance.
      f.polygon = std::make_shared<const dfn::kernel::FracturePolygon>(
          corners, dfn::kernel::PolygonOptions{options.planarity_tolerance});
    } catch (const dfn::kernel::PolygonError& e) {
      // A nearly planar polygon, when asked: onto its plane, then the same validation.
      std::optional<std::vector<Point3>> projected;
      if (e.defect() == dfn::kernel::PolygonDefect::NotPlanar && options.project_to_plane > 0)
        projected = project_onto_best_fit_plane(corners, options.project_to_plane, moved);
      if (!projected) throw;
      f.polygon = std::make_shared<const dfn::kernel::FracturePolygon>(
          *projected, dfn::kernel::PolygonOptions{options.planarity_tolerance});
      corners = std::move(*projected);
    }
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
  return moved;
}

void IndexRegistry::add(const FractureSpec& f) {
  const auto [it, inserted] = lines_.emplace(f.index, f.line);
  if (!inserted && !renumber_)
    throw ParseError(f.file, f.line,
                     "fracture " + std::to_string(f.index) + ": duplicate index (fracture " +
                         std::to_string(f.index) + " is also defined at line " +
                         std::to_string(it->second) + ")");
}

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

MappedFile read_whole_file(const std::string& path, const char* what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw FileError(std::string("cannot read ") + what + " '" + path + "': it is a directory");
  MappedFile file(path);
  if (file.failure() == MappedFile::Failure::Open)
    throw FileError(std::string("cannot open ") + what + " '" + path +
                    "': " + std::strerror(file.error()));
  if (file.failure() == MappedFile::Failure::Read)
    throw FileError(std::string("cannot read ") + what + " '" + path + "'");
  return file;
}

}  // namespace detail

FractureLimit default_limit(FractureFormat format) {
  return format == FractureFormat::Json ? FractureLimit::Truncated : FractureLimit::Recovered;
}

FractureLimit FractureReadOptions::limit_for(FractureFormat format) const {
  return default_limit.value_or(dfn::io::default_limit(format));
}

const char* to_string(FractureFormat format) {
  switch (format) {
    case FractureFormat::Json: return "json";
    case FractureFormat::Csv: return "csv";
    case FractureFormat::Geo: return "geo";
    case FractureFormat::Dfnworks: return "dfnworks";
  }
  return "?";
}

std::optional<FractureFormat> parse_fracture_format(std::string_view name) {
  for (FractureFormat f : {FractureFormat::Json, FractureFormat::Csv, FractureFormat::Geo, FractureFormat::Dfnworks})
    if (name == to_string(f)) return f;
  return std::nullopt;
}

std::optional<FractureFormat> fracture_format_from_path(const std::string& path) {
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  if (ext == ".json" || ext == ".jsonc") return FractureFormat::Json;
  if (ext == ".csv") return FractureFormat::Csv;
  if (ext == ".geo") return FractureFormat::Geo;
  if (ext == ".dat") return FractureFormat::Dfnworks;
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
    case FractureFormat::Dfnworks:
      list = parse_fractures_dfnworks(text, file, options);
      break;
  }
  if (options.renumber_duplicate_indices && format != FractureFormat::Json) renumber_duplicates(list);
  if (format != FractureFormat::Json) warn_about_fractures(list);  // the JSON reader does both
  return list;
}

FractureList read_fractures(const std::string& path, const FractureReadOptions& options) {
  const std::optional<FractureFormat> format = fracture_format_from_path(path);
  if (!format)
    throw ParseError(path, 0,
                     "unknown fracture list format " +
                         quote_text(std::filesystem::path(path).extension().string()) +
                         " (expected .json, .csv, .geo or .dat for dfnWorks polygons; or name the format)");
  return read_fractures(path, *format, options);
}

FractureList read_fractures(const std::string& path, FractureFormat format, const FractureReadOptions& options) {
  return parse_fractures(read_whole_file(path, "fracture file").view(), format, path, options);
}

}  // namespace dfn::io
