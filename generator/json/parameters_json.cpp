// The generator's parameter file and family specs (parameters_json.h).
#include "dfnkit/generator/parameters_json.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "dfnkit/generator/distributions.h"
#include "dfnkit/kernel/error.h"

namespace dfn::generator {

namespace {

using dfn::generator::FamilySpec;
using nlohmann::json;

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw dfn::kernel::InputError(where + ": " + what);
}

double number(const json& o, const char* key, const std::string& where);

// A whole number in [lo, hi].
int whole(const json& o, const char* key, const std::string& where, double lo, double hi) {
  const double n = number(o, key, where);
  if (n != std::floor(n) || n < lo || n > hi)
    fail(where, std::string(key) + " must be a whole number from " + std::to_string(std::int64_t(lo)) + " to " +
                    std::to_string(std::int64_t(hi)) + " (got " + o.at(key).dump() + ")");
  return int(n);
}

double number(const json& o, const char* key, const std::string& where) {
  const json& v = o.at(key);
  if (!v.is_number()) fail(where, std::string(key) + " must be a number (got " + v.dump() + ")");
  return v.get<double>();
}

std::string text(const json& o, const char* key, const std::string& where) {
  const json& v = o.at(key);
  if (!v.is_string()) fail(where, std::string(key) + " must be a string (got " + v.dump() + ")");
  std::string s = v.get<std::string>();
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The first of `keys` the object has, or nullptr.
const char* which(const json& o, std::initializer_list<const char*> keys) {
  for (const char* k : keys)
    if (o.contains(k)) return k;
  return nullptr;
}

void read_orientation(const json& o, FamilySpec& f, const std::string& where) {
  using dfn::generator::OrientationLaw;
  auto& ori = f.orientation;
  const bool has_mean = which(o, {"trend", "plunge", "theta", "phi", "strike", "dip"}) != nullptr;
  ori.law = (o.contains("kappa") || has_mean) ? OrientationLaw::Fisher : OrientationLaw::Uniform;
  if (o.contains("orientation")) {
    const std::string law = text(o, "orientation", where);
    if (law == "fisher") ori.law = OrientationLaw::Fisher;
    else if (law == "uniform") ori.law = OrientationLaw::Uniform;
    else fail(where, "orientation must be fisher or uniform (got " + law + ")");
  }
  if (o.contains("kappa")) ori.kappa = number(o, "kappa", where);
  if (o.contains("theta") || o.contains("phi")) {
    // dfnWorks' spherical coordinates of the mean pole: theta from +z, phi from +x, in degrees.
    const double deg = 3.14159265358979323846 / 180;
    const double t = o.contains("theta") ? number(o, "theta", where) * deg : 0.0;
    const double p = o.contains("phi") ? number(o, "phi", where) * deg : 0.0;
    dfn::generator::trend_plunge_from_pole({std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)},
                                           ori.trend, ori.plunge);
  } else if (o.contains("strike") || o.contains("dip")) {
    // Right-hand rule: the pole's trend is strike - 90, its plunge 90 - dip.
    const double strike = o.contains("strike") ? number(o, "strike", where) : 0.0;
    const double dip = o.contains("dip") ? number(o, "dip", where) : 0.0;
    ori.trend = std::fmod(strike - 90 + 360, 360);
    ori.plunge = 90 - dip;
  } else {
    if (o.contains("trend")) ori.trend = number(o, "trend", where);
    if (o.contains("plunge")) ori.plunge = number(o, "plunge", where);
  }
  if (o.contains("beta")) ori.beta = number(o, "beta", where);
}

void read_size(const json& o, FamilySpec& f, const std::string& where) {
  using dfn::generator::SizeLaw;
  auto& s = f.size;
  std::string law = o.contains("distribution") ? text(o, "distribution", where) : "";
  if (law.empty()) law = o.contains("alpha") ? "tpl" : (o.contains("log_mean") ? "lognormal" : "constant");
  if (law == "tpl" || law == "power_law" || law == "powerlaw") s.law = SizeLaw::PowerLaw;
  else if (law == "lognormal" || law == "log_normal") s.law = SizeLaw::LogNormal;
  else if (law == "constant") s.law = SizeLaw::Constant;
  else if (law == "exp" || law == "exponential") fail(where, "the exponential size law is not supported yet (use tpl, lognormal or constant)");
  else fail(where, "distribution must be tpl, lognormal or constant (got " + law + ")");
  if (s.law == SizeLaw::LogNormal) {
    s.r_min = 0;
    s.r_max = std::numeric_limits<double>::infinity();
    if (o.contains("log_mean")) s.log_mean = number(o, "log_mean", where);
    if (const char* k = which(o, {"log_std", "log_sd"})) s.log_sd = number(o, k, where);
  }
  if (s.law == SizeLaw::PowerLaw) {
    if (!o.contains("alpha") || !which(o, {"min_radius", "r_min"}) || !which(o, {"max_radius", "r_max"}))
      fail(where, "a truncated power law needs \"alpha\", \"min_radius\" and \"max_radius\"");
    s.alpha = number(o, "alpha", where);
  }
  if (const char* k = which(o, {"min_radius", "r_min"})) s.r_min = number(o, k, where);
  if (const char* k = which(o, {"max_radius", "r_max"})) s.r_max = number(o, k, where);
  if (s.law == SizeLaw::Constant) {
    // dfnWorks names the constant radius "constant".
    const char* k = which(o, {"radius", "constant"});
    if (!k) fail(where, "a constant size needs \"radius\"");
    s.r_min = s.r_max = number(o, k, where);
  }
}

void read_shape_and_intensity(const json& o, FamilySpec& f, const std::string& where) {
  using dfn::generator::ShapeKind;
  if (o.contains("shape")) {
    const std::string shape = text(o, "shape", where);
    if (shape == "ellipse" || shape == "ell") f.shape.kind = ShapeKind::Ellipse;
    else if (shape == "rectangle" || shape == "rect") f.shape.kind = ShapeKind::Rectangle;
    else fail(where, "shape must be ellipse or rectangle (got " + shape + ")");
  }
  if (const char* k = which(o, {"number_of_points", "n_vertices"})) f.shape.vertices = whole(o, k, where, 3, 64);
  if (const char* k = which(o, {"aspect_ratio", "aspect"})) f.shape.aspect_ratio = number(o, k, where);
  if (const char* k = which(o, {"count", "number"})) f.count = whole(o, k, where, 0, dfn::kMaxFractureIndex);
  if (o.contains("p32")) f.p32 = number(o, "p32", where);
  if (o.contains("domain")) f.domain = box_from_json(o["domain"], where + ": domain");
}

}  // namespace

dfn::Box box_from_json(const json& v, const std::string& where) {
  std::vector<double> c;
  if (v.is_array() && v.size() == 6) {
    for (const json& x : v) c.push_back(x.is_number() ? x.get<double>() : NAN);
  } else if (v.is_object() && v.contains("min") && v.contains("max") && v["min"].is_array() && v["max"].is_array() &&
             v["min"].size() == 3 && v["max"].size() == 3) {
    for (const char* k : {"min", "max"})
      for (const json& x : v[k]) c.push_back(x.is_number() ? x.get<double>() : NAN);
  } else {
    fail(where, "a box is [x0, y0, z0, x1, y1, z1] or {\"min\": [x, y, z], \"max\": [x, y, z]} (got " + v.dump() + ")");
  }
  for (double x : c)
    if (!std::isfinite(x)) fail(where, "box coordinates must be finite numbers (got " + v.dump() + ")");
  return {{c[0], c[1], c[2]}, {c[3], c[4], c[5]}};
}

FamilySpec family_from_json(const json& o, const std::string& where) {
  if (!o.is_object()) fail(where, "a family must be an object {...} (got " + o.dump() + ")");
  static const std::set<std::string> known = {
      "name",     "orientation", "kappa",  "trend",      "plunge",     "theta",        "phi",
      "strike",   "dip",         "beta",   "distribution", "alpha",    "min_radius",   "r_min",
      "max_radius", "r_max",     "log_mean", "log_std",  "log_sd",     "radius",   "constant",       "shape",
      "number_of_points", "n_vertices", "aspect_ratio", "aspect", "count", "number", "p32", "domain"};
  for (const auto& [key, value] : o.items())
    if (!known.count(key)) fail(where, "unknown key \"" + key + "\"");
  FamilySpec f;
  if (o.contains("name")) {
    if (!o["name"].is_string()) fail(where, "name must be a string");
    f.name = o["name"].get<std::string>();
  }
  read_orientation(o, f, where);
  read_size(o, f, where);
  read_shape_and_intensity(o, f, where);
  return f;
}

json family_spec_object(const std::string& spec) {
  json o = json::object();
  std::stringstream in(spec);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) fail("--family " + spec, "expected key=value, got \"" + item + "\"");
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    double x = 0;
    const auto r = std::from_chars(value.data(), value.data() + value.size(), x);
    if (r.ec == std::errc() && r.ptr == value.data() + value.size()) o[key] = x;
    else o[key] = value;
  }
  return o;
}

nlohmann::json read_generator_json(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot read the file");
  json root;
  try {
    root = json::parse(in, nullptr, true, /*ignore_comments=*/true);
  } catch (const json::exception& e) {
    fail(path, std::string("not JSON: ") + e.what());
  }
  return root;
}

dfn::generator::GeneratorParameters generator_parameters_from_json(const json& root, const std::string& where) {
  if (!root.is_object()) fail(where, "the top level must be an object {...}");
  static const std::set<std::string> known = {"domain", "seed", "min_distance", "h", "max_attempts",
                                              "max_fractures", "limit", "families"};
  for (const auto& [key, value] : root.items())
    if (!known.count(key)) fail(where, "unknown key \"" + key + "\"");
  dfn::generator::GeneratorParameters p;
  if (root.contains("domain")) p.domain = box_from_json(root["domain"], where + ": domain");
  if (root.contains("seed")) {
    if (!root["seed"].is_number_unsigned()) fail(where, "seed must be a whole number >= 0");
    p.seed = root["seed"].get<std::uint64_t>();
  }
  if (const char* k = which(root, {"min_distance", "h"})) p.rejection.min_distance = number(root, k, where);
  if (root.contains("max_attempts")) p.max_attempts_per_fracture = whole(root, "max_attempts", where, 1, 1e9);
  if (root.contains("max_fractures")) p.max_fractures = whole(root, "max_fractures", where, 0, dfn::kMaxFractureIndex);
  if (root.contains("limit")) {
    const auto l = dfn::parse_fracture_limit(text(root, "limit", where));
    if (!l) fail(where, "limit must be recovered, extended or truncated");
    p.limit = *l;
  }
  if (root.contains("families")) {
    if (!root["families"].is_array()) fail(where, "families must be an array [...]");
    for (std::size_t k = 0; k < root["families"].size(); ++k)
      p.families.push_back(family_from_json(root["families"][k], where + ": families[" + std::to_string(k) + "]"));
  }
  return p;
}

dfn::generator::GeneratorParameters read_generator_file(const std::string& path) {
  return generator_parameters_from_json(read_generator_json(path), path);
}

nlohmann::json report_json(const GeneratorReport& r) {
  nlohmann::json families = nlohmann::json::array();
  for (const auto& f : r.families) {
    nlohmann::json rejected = nlohmann::json::object();
    for (int k = 1; k < kRejectionReasons; ++k) rejected[to_string(RejectionReason(k))] = f.rejected[std::size_t(k)];
    families.push_back({{"name", f.name}, {"accepted", f.accepted}, {"candidates", f.candidates},
                        {"rejected", rejected}, {"area", f.area}, {"p32", f.p32}, {"reached", f.reached}});
  }
  return {{"fractures", r.fractures}, {"candidates", r.candidates}, {"rejected", r.rejected},
          {"pair_tests", r.pair_tests}, {"complete", r.complete}, {"families", families}};
}

}  // namespace dfn::generator
