// The HTML report (report_html.h): the document, its summary and fracture table, and the
// histograms. Everything shown comes from the check's report; only the view (report_view.cpp)
// reads the mesh's triangles.
#include "dfnkit/io/report_html.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "report_svg.h"

namespace dfn::io {

namespace report {

std::string escape(std::string_view text) {
  std::string s;
  s.reserve(text.size());
  for (const char c : text) {  // bounded: the text
    switch (c) {
      case '&': s += "&amp;"; break;
      case '<': s += "&lt;"; break;
      case '>': s += "&gt;"; break;
      case '"': s += "&quot;"; break;
      case '\'': s += "&#39;"; break;
      default: s += static_cast<unsigned char>(c) < 0x20 ? ' ' : c;
    }
  }
  return s;
}

std::string fmt(double value, int digits) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, value);
  return buf;
}

std::string fracture_colour(std::size_t row, double light) {
  // Golden-angle hues: neighbouring rows get distant colours, for any number of rows.
  const double hue = std::fmod(double(row) * 137.508 + 20.0, 360.0);
  const double l = 25 + 50 * std::clamp(light, 0.0, 1.0);
  return "hsl(" + fmt(hue, 4) + "," + (row % 2 ? "55" : "70") + "%," + fmt(l, 3) + "%)";
}

namespace {

// 1, 2 or 5 times a power of ten, at least `v` (>= 1).
double nice_ceiling(double v) {
  double p = 1;
  for (int k = 0; k < 30 && p * 10 < v; ++k) p *= 10;  // bounded: 30 decades
  for (const double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= v) return m * p;
  return 10 * p;
}

constexpr const char* kFractureBar = "#e4572e";
constexpr const char* kBulkBar = "#3b7dd8";

}  // namespace

std::string histogram_svg(const char* measure, const char* label, const kernel::QualityHistogram& at,
                          const kernel::QualityHistogram& bulk) {
  constexpr int kBins = kernel::QualityHistogram::bin_count;
  constexpr double W = 540, H = 250, left = 56, right = 12, top = 34, bottom = 42;
  const double pw = W - left - right, ph = H - top - bottom, bw = pw / kBins;
  std::size_t most = 1;
  for (int k = 0; k < kBins; ++k) most = std::max({most, at.bin(k), bulk.bin(k)});
  const double ymax = nice_ceiling(double(most));
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"histogram\" data-measure=\"" << measure << "\" width=\"" << W
    << "\" height=\"" << H << "\" viewBox=\"0 0 " << W << ' ' << H << "\" role=\"img\">\n";
  s << "<title>" << escape(label) << " histogram</title>\n";
  s << "<rect x=\"0\" y=\"0\" width=\"" << W << "\" height=\"" << H << "\" fill=\"#ffffff\"/>\n";
  s << "<text x=\"" << left << "\" y=\"16\" class=\"chart-title\">" << escape(label) << "</text>\n";
  // Legend, then the grid lines and their labels.
  const auto legend = [&](double x, const char* colour, const std::string& text) {
    s << "<rect x=\"" << x << "\" y=\"20\" width=\"10\" height=\"10\" fill=\"" << colour << "\"/><text x=\"" << x + 14
      << "\" y=\"29\" class=\"legend\">" << escape(text) << "</text>\n";
  };
  legend(left, kFractureBar, "at fractures (" + std::to_string(at.count()) + ")");
  legend(left + 220, kBulkBar, "bulk (" + std::to_string(bulk.count()) + ")");
  for (int t = 0; t <= 4; ++t) {
    const double y = top + ph - ph * t / 4;
    s << "<line x1=\"" << left << "\" y1=\"" << y << "\" x2=\"" << left + pw << "\" y2=\"" << y
      << "\" class=\"grid\"/><text x=\"" << left - 4 << "\" y=\"" << y + 4 << "\" class=\"tick\" text-anchor=\"end\">"
      << fmt(ymax * t / 4, 4) << "</text>\n";
  }
  for (int t = 0; t <= 4; ++t)
    s << "<text x=\"" << left + pw * t / 4 << "\" y=\"" << top + ph + 16 << "\" class=\"tick\" text-anchor=\"middle\">"
      << fmt(t / 4.0, 3) << "</text>\n";
  s << "<text x=\"" << left + pw / 2 << "\" y=\"" << H - 6 << "\" class=\"tick\" text-anchor=\"middle\">"
    << (std::string(measure) == "sicn" ? "SICN" : measure) << " (bins of " << fmt(kernel::QualityHistogram::bin_width, 3) << "); tetrahedra per bin</text>\n";
  // The bars: a bar of a non-empty bin is at least 1.5 px high, so that few bad tetrahedra show.
  for (int k = 0; k < kBins; ++k) {
    const double x0 = left + k * bw;
    for (int series = 0; series < 2; ++series) {
      const std::size_t n = (series == 0 ? at : bulk).bin(k);
      const double h = n == 0 ? 0 : std::max(1.5, ph * double(n) / ymax);
      s << "<rect x=\"" << fmt(x0 + 1 + series * (bw - 2) / 2, 6) << "\" y=\"" << fmt(top + ph - h, 6)
        << "\" width=\"" << fmt((bw - 2) / 2, 6) << "\" height=\"" << fmt(h, 6) << "\" fill=\""
        << (series == 0 ? kFractureBar : kBulkBar) << "\" data-series=\"" << (series == 0 ? "fractures" : "bulk")
        << "\" data-bin=\"" << k << "\" data-count=\"" << n << "\"><title>" << measure << ' '
        << fmt(kernel::QualityHistogram::bin_lower(k), 3) << " to " << fmt(kernel::QualityHistogram::bin_upper(k), 3)
        << ", " << (series == 0 ? "at fractures" : "bulk") << ": " << n << "</title></rect>\n";
    }
  }
  s << "<line x1=\"" << left << "\" y1=\"" << top + ph << "\" x2=\"" << left + pw << "\" y2=\"" << top + ph
    << "\" class=\"axis\"/>\n</svg>\n";
  return s.str();
}

}  // namespace report

namespace {

using report::escape;
using report::fmt;

constexpr const char* kStyle = R"(
body { font-family: sans-serif; margin: 24px; color: #222; max-width: 1150px; }
h1 { font-size: 22px; margin-bottom: 4px; } h2 { font-size: 18px; margin-top: 28px; }
table { border-collapse: collapse; font-size: 13px; }
td, th { border: 1px solid #ccc; padding: 3px 8px; text-align: right; }
th { background: #f0f0f0; } td.name, th.name, table.summary td { text-align: left; }
.ok { color: #1a7f37; font-weight: bold; } .failed { color: #c62828; font-weight: bold; }
.source { color: #555; font-size: 13px; } .problems { font-size: 12px; color: #7a1f1f; }
.swatch { display: inline-block; width: 14px; height: 14px; border: 1px solid #555; vertical-align: middle; }
.charts { display: flex; flex-wrap: wrap; gap: 12px; }
svg text { font-family: sans-serif; } .chart-title { font-size: 14px; font-weight: bold; }
.legend, .tick { font-size: 11px; fill: #333; } .grid { stroke: #e3e3e3; } .axis { stroke: #333; }
.caption { font-size: 12px; color: #555; }
)";

std::string row(const std::string& name, const std::string& value) {
  return "<tr><td class=\"name\">" + escape(name) + "</td><td>" + value + "</td></tr>\n";
}

std::string quality_cells(const kernel::QualityHistogram& h) {
  if (h.count() == 0) return "<td>0</td><td></td><td></td><td></td>";
  const std::size_t below = h.bin(0) + h.bin(1);
  return "<td>" + std::to_string(h.count()) + "</td><td>" + fmt(h.min()) + "</td><td>" + fmt(h.mean()) + "</td><td>" +
         std::to_string(below) + " (" + fmt(100.0 * double(below) / double(h.count()), 3) + " %)</td>";
}

std::string summary(const Mesh& mesh, const TwoScaleCheckReport& r, const HtmlReportOptions& options) {
  std::size_t triangles = 0, edges = 0;
  for (const auto& f : r.fractures) triangles += f.triangles;
  for (const auto& x : r.intersections) edges += x.edges;
  std::ostringstream s;
  s << "<table class=\"summary\">\n";
  s << row("nodes", std::to_string(mesh.node_count())) << row("cells", std::to_string(mesh.cell_count()));
  s << row("tetrahedra", std::to_string(r.tetrahedra) + (r.non_tetrahedra ? ", and " + std::to_string(r.non_tetrahedra) + " other 3D cells" : ""));
  s << row("fracture surfaces", std::to_string(r.fractures.size()) + " groups, " + std::to_string(triangles) + " triangles");
  s << row("intersections", std::to_string(r.intersections.size()) + " groups, " + std::to_string(edges) + " edges");
  s << row("volume", fmt(r.fine_volume, 6));
  s << row("gamma min / mean", fmt(r.gamma.min()) + " / " + fmt(r.gamma.mean()));
  s << row("SICN min / mean", fmt(r.sicn.min()) + " / " + fmt(r.sicn.mean()));
  s << row("near-degenerate tetrahedra", std::to_string(r.degenerate_tetrahedra) + " (gamma below " + fmt(r.min_gamma) + ")");
  s << row("check", r.ok() ? "<span class=\"ok\">two-scale check: ok</span>"
                           : "<span class=\"failed\">two-scale check: FAILED</span>");
  if (!options.check_settings.empty()) s << row("checked with", escape(options.check_settings));
  s << row("problem lines (the first of each kind) / notes",
           std::to_string(r.problems.size()) + " / " + std::to_string(r.notes.size()));
  s << "</table>\n";
  if (!r.problems.empty()) {
    s << "<ul class=\"problems\">\n";
    for (const auto& p : r.problems) s << "<li>" << escape(p) << "</li>\n";  // bounded: a few per kind
    s << "</ul>\n";
  }
  return s.str();
}

std::string quality(const TwoScaleCheckReport& r) {
  std::ostringstream s;
  s << "<div class=\"charts\">\n"
    << report::histogram_svg("gamma", "gamma (Gmsh, thesis eq. 2.3.6)", r.gamma_at_fractures, r.gamma_elsewhere)
    << report::histogram_svg("sicn", "SICN (Gmsh)", r.sicn_at_fractures, r.sicn_elsewhere) << "</div>\n";
  s << "<p class=\"caption\">At fractures: tetrahedra with a vertex on a fracture surface; bulk: the others.";
  if (r.sicn.negative()) s << " " << r.sicn.negative() << " tetrahedra have a negative SICN (inverted), counted in the first bin.";
  s << "</p>\n<table class=\"quality\">\n<tr><th class=\"name\">measure</th><th>tetrahedra</th><th>min</th><th>mean</th>"
       "<th>below 0.1</th></tr>\n";
  const std::pair<const char*, const kernel::QualityHistogram*> rows[] = {
      {"gamma", &r.gamma}, {"gamma at fractures", &r.gamma_at_fractures}, {"gamma bulk", &r.gamma_elsewhere},
      {"SICN", &r.sicn},   {"SICN at fractures", &r.sicn_at_fractures},   {"SICN bulk", &r.sicn_elsewhere}};
  for (const auto& [name, h] : rows) s << "<tr><td class=\"name\">" << name << "</td>" << quality_cells(*h) << "</tr>\n";
  s << "</table>\n";
  return s.str();
}

// The intersections fracture `index` takes part in: "3 (12 edges), 5 (4 edges)".
std::string intersections_of(const TwoScaleCheckReport& r, int index) {
  std::string s;
  for (const auto& x : r.intersections) {  // bounded: the intersection groups
    if (x.i != index && x.j != index) continue;
    if (!s.empty()) s += ", ";
    s += std::to_string(x.i == index ? x.j : x.i) + " (" + std::to_string(x.edges) + (x.edges == 1 ? " edge" : " edges") +
         (x.ok() ? "" : ", FAILED") + ")";
  }
  return s.empty() ? "none" : s;
}

std::string fracture_table(const TwoScaleCheckReport& r) {
  std::ostringstream s;
  s << "<table class=\"fractures\">\n<tr><th></th><th class=\"name\">group</th><th>triangles</th><th>area</th>"
       "<th>polygon in domain</th><th>area ratio</th><th>max distance to plane</th><th class=\"name\">intersections "
       "with</th><th class=\"name\">check</th></tr>\n";
  for (std::size_t k = 0; k < r.fractures.size(); ++k) {
    const FractureSurfaceReport& f = r.fractures[k];
    s << "<tr data-fracture=\"" << f.index << "\" data-triangles=\"" << f.triangles << "\"><td><span class=\"swatch\" style=\"background:"
      << report::fracture_colour(k) << "\"></span></td><td class=\"name\">" << escape(f.name) << "</td><td>" << f.triangles
      << "</td><td>" << fmt(f.surface_area) << "</td>";
    if (f.area_checked)
      s << "<td>" << fmt(f.allowed_area) << "</td><td>" << fmt(f.area_ratio, 6) << "</td>";
    else
      s << "<td colspan=\"2\">" << (f.limit.empty() ? "no fracture list" : "limit " + escape(f.limit) + ": not compared") << "</td>";
    s << "<td>" << (f.plane_known ? fmt(f.max_plane_distance) : std::string("no fracture list")) << "</td><td class=\"name\">"
      << intersections_of(r, f.index) << "</td><td class=\"name\">"
      << (f.ok() ? "<span class=\"ok\">ok</span>" : std::string("<span class=\"failed\">FAILED</span>") + (f.partial ? " partial" : "") +
                                                         (f.hole_rim_edges ? " holes" : "") + (f.vertices_beyond_tol ? " off plane" : ""))
      << "</td></tr>\n";
  }
  s << "</table>\n";
  if (!r.fractures_without_group.empty()) {
    s << "<p class=\"failed\">Fractures of the list without a surface group:";
    for (const int i : r.fractures_without_group) s << ' ' << i;
    s << "</p>\n";
  }
  return s.str();
}

}  // namespace

std::string html_report(const Mesh& mesh, const TwoScaleCheckReport& check, const HtmlReportOptions& options) {
  std::ostringstream s;
  s << "<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n<title>"
    << escape(options.title) << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n<h1>" << escape(options.title)
    << "</h1>\n";
  if (!options.mesh_name.empty() || !options.fractures_name.empty()) {
    s << "<p class=\"source\">";
    if (!options.mesh_name.empty()) s << "mesh " << escape(options.mesh_name);
    if (!options.fractures_name.empty()) s << (options.mesh_name.empty() ? "" : ", ") << "fractures " << escape(options.fractures_name);
    s << "</p>\n";
  }
  s << "<h2>Summary</h2>\n" << summary(mesh, check, options);
  s << "<h2>Fracture surfaces</h2>\n" << report::view_svg(mesh, check, options);
  s << "<h2>Quality</h2>\n" << quality(check);
  s << "<h2>Fractures</h2>\n" << fracture_table(check);
  s << "</body>\n</html>\n";
  return s.str();
}

}  // namespace dfn::io
