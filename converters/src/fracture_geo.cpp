// Gmsh .geo fracture lists (see fracture_geo.h): the points, lines, curve loops and plane
// surfaces of a .geo file, evaluated as Gmsh would (geo_expression.h); the fractures are the
// surfaces of the Physical Surfaces whose name matches a pattern, or else those not on the
// domain's box.

#include "dfnkit/io/fracture_geo.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "dfnkit/io/parse_error.h"
#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/point.h"
#include "fracture_common.h"
#include "geo_expression.h"

namespace dfn::io {

namespace {

using namespace detail;
using namespace detail::geo;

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

class Parser : ExpressionParser {
 public:
  Parser(std::string_view text, std::vector<Token> tokens, std::string file,
         const FractureReadOptions& options)
      : ExpressionParser(text, std::move(tokens), std::move(file)), options_(options) {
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

  // The box of all points.
  Box bounding_box() const {
    Box bbox{points_.begin()->second.p, points_.begin()->second.p};
    for (const auto& [id, pt] : points_)
      for (int axis = 0; axis < 3; ++axis) {
        double* lo = axis == 0 ? &bbox.min.x : axis == 1 ? &bbox.min.y : &bbox.min.z;
        double* hi = axis == 0 ? &bbox.max.x : axis == 1 ? &bbox.max.y : &bbox.max.z;
        *lo = std::min(*lo, pt.p[axis]);
        *hi = std::max(*hi, pt.p[axis]);
      }
    return bbox;
  }

  // The domain: the box between the outermost axis-aligned plane surfaces, when plane
  // surfaces cover its six faces. (Not simply the bounding box of the points: fracture
  // corners may stick out of the domain by rounding, as in the benchmark's case 4.)
  std::optional<Box> domain_box(const Box& bbox, double tolerance) const {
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
    if (!(found[0] && found[1] && found[2])) return std::nullopt;
    double covered[6] = {0, 0, 0, 0, 0, 0};
    for (const GeoSurface& s : surfaces_) {
      const int face = face_of(s, box, tolerance);
      if (face < 0) continue;
      double area = std::fabs(projected_area(corner_points(s), face / 2));
      for (std::size_t h = 1; h < s.loops.size(); ++h)
        area -= std::fabs(projected_area(corner_points(s, h), face / 2));
      covered[face] += area;
    }
    for (int face = 0; face < 6; ++face) {
      const int axis = face / 2, u = (axis + 1) % 3, v = (axis + 2) % 3;
      const double area = (box.max[u] - box.min[u]) * (box.max[v] - box.min[v]);
      if (!(area > 0 && std::fabs(covered[face] - area) <= 1e-9 * area)) return std::nullopt;
    }
    return box;
  }

  // A surface that is a fracture, and the matching group it came from (none when chosen by
  // position).
  struct Chosen {
    long surface;
    const GeoPhysical* group;
  };

  // The surfaces of the groups whose name matches, in order, each once; or, when no group
  // matches, every plane surface not on a face of `outer`.
  std::vector<Chosen> choose_fractures(const Box& outer, double tolerance, bool& by_name) const {
    std::vector<Chosen> chosen;
    std::set<long> taken;
    by_name = false;
    for (const GeoPhysical& g : physical_surfaces_) {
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
    return chosen;
  }

  // Indices from the names (FRACTURE_<i>) when every group is one surface with a number;
  // else empty, and the fractures are numbered in order.
  static std::vector<long> name_indices(const std::vector<Chosen>& chosen, bool by_name) {
    if (!by_name) return {};
    std::vector<long> index(chosen.size(), -1);
    for (std::size_t k = 0; k < chosen.size(); ++k) {
      const GeoPhysical& g = *chosen[k].group;
      std::size_t d = g.name.size();
      while (d > 0 && is_digit(g.name[d - 1])) --d;
      if (g.surfaces.size() != 1 || d == g.name.size() || g.name.size() - d > 9) return {};
      index[k] = std::stol(g.name.substr(d));
    }
    return index;
  }

  FractureSpec fracture(const GeoSurface& s, int index, IndexRegistry& registry,
                        std::vector<std::string>& warnings) const {
    FractureSpec f;
    f.index = index;
    f.limit = options_.limit_for(FractureFormat::Geo);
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
    if (const double moved = validate_fracture(f, {}, options_.geo_split_tolerance, options_, &names); moved > 0)
      warnings.push_back(projected_warning(f, moved));
    return f;
  }

  FractureList fractures() const {
    FractureList out;
    if (points_.empty()) fail(0, "no fractures: the file defines no points");
    const Box bbox = bounding_box();
    double tolerance = 1e-9 * dfn::kernel::distance_inexact(bbox.min, bbox.max);
    if (!std::isfinite(tolerance)) tolerance = 0;
    out.domain = domain_box(bbox, tolerance);
    const Box& outer = out.domain ? *out.domain : bbox;
    bool by_name = false;
    const std::vector<Chosen> chosen = choose_fractures(outer, tolerance, by_name);
    const std::vector<long> name_index = name_indices(chosen, by_name);
    IndexRegistry registry(options_);
    for (std::size_t k = 0; k < chosen.size(); ++k) {
      const GeoSurface& s = surfaces_[surface_index_.at(chosen[k].surface)];
      out.fractures.push_back(
          fracture(s, name_index.empty() ? int(k) : int(name_index[k]), registry, out.warnings));
    }
    return out;
  }

  std::regex pattern_;
  const FractureReadOptions& options_;
  std::map<long, GeoPoint> points_;
  std::map<long, GeoLine> lines_;
  std::map<long, GeoLoop> loops_;
  std::vector<GeoSurface> surfaces_;
  std::map<long, std::size_t> surface_index_;
  std::vector<GeoPhysical> physical_surfaces_;
};

}  // namespace

FractureList parse_fractures_geo(std::string_view text, const std::string& file,
                                 const FractureReadOptions& options) {
  Parser parser(text, tokenize(text, file), file, options);
  return parser.run();
}

}  // namespace dfn::io
