// The HTML report (report_html.h) on meshes of the mesher: Berre et al.'s case 2 in a prism
// box and case 3's fractures in a pyramid box. What the page shows is held against counts
// made here from the mesh itself (tetrahedra, their gamma and bins, fracture triangles per
// group), and the page against a small XML well-formedness check.
#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "dfnkit/io/box.h"
#include "dfnkit/io/fracture_list.h"
#include "dfnkit/io/report_html.h"
#include "dfnkit/io/two_scale_check.h"
#include "dfnkit/kernel/quality.h"
#include "dfnkit/mesh/group_names.h"
#include "dfnkit/mesher/two_scale_mesh.h"

using namespace dfn::io;

namespace {

// Well-formed XML (the subset the report uses: a doctype, elements, attributes in double
// quotes, text, entity and character references). Returns "" or what is wrong and where.
std::string xml_problem(const std::string& s) {
  std::vector<std::string> open;
  std::size_t i = 0, roots = 0;
  const auto at = [&](std::size_t k) { return " at offset " + std::to_string(k); };
  if (s.rfind("<!DOCTYPE html>", 0) == 0) i = 15;
  const std::regex name(R"([A-Za-z][A-Za-z0-9:_-]*)"), attr(R"(\s+([A-Za-z][A-Za-z0-9:_-]*)="([^"<]*)\"|\s*)");
  const auto references_ok = [](const std::string& text) {
    static const std::regex bad(R"(&(?!(amp|lt|gt|quot|apos|#[0-9]+|#x[0-9a-fA-F]+);))");
    return !std::regex_search(text, bad);
  };
  while (i < s.size()) {
    const std::size_t lt = s.find('<', i);
    const std::string text = s.substr(i, lt == std::string::npos ? std::string::npos : lt - i);
    if (!references_ok(text)) return "bad reference in text" + at(i);
    if (open.empty() && text.find_first_not_of(" \n\t\r") != std::string::npos) return "text outside the root" + at(i);
    if (lt == std::string::npos) break;
    const std::size_t gt = s.find('>', lt);
    if (gt == std::string::npos) return "unclosed tag" + at(lt);
    std::string tag = s.substr(lt + 1, gt - lt - 1);
    i = gt + 1;
    if (tag.rfind('/', 0) == 0) {
      if (open.empty() || open.back() != tag.substr(1)) return "</" + tag.substr(1) + "> closes nothing open" + at(lt);
      open.pop_back();
      continue;
    }
    const bool empty = !tag.empty() && tag.back() == '/';
    if (empty) tag.pop_back();
    std::smatch m;
    if (!std::regex_search(tag, m, name, std::regex_constants::match_continuous)) return "bad tag name" + at(lt);
    const std::string element = m.str();
    std::string rest = tag.substr(element.size());
    std::set<std::string> seen;
    while (!rest.empty()) {
      if (!std::regex_search(rest, m, attr, std::regex_constants::match_continuous) || m.length() == 0)
        return "bad attributes in <" + element + ">" + at(lt);
      if (m[1].matched && !seen.insert(m[1].str()).second) return "repeated attribute " + m[1].str() + at(lt);
      if (m[2].matched && !references_ok(m[2].str())) return "bad reference in an attribute" + at(lt);
      rest = rest.substr(std::size_t(m.length()));
    }
    if (open.empty()) ++roots;
    if (!empty) open.push_back(element);
  }
  if (!open.empty()) return "<" + open.back() + "> never closed";
  return roots == 1 ? "" : std::to_string(roots) + " root elements";
}

// The value of every `attribute` in the elements matching `element_pattern` (a regex on
// the whole start tag).
std::vector<std::string> attribute_values(const std::string& html, const std::string& element_pattern,
                                          const std::string& attribute) {
  std::vector<std::string> v;
  const std::regex tag("<" + element_pattern + "[^>]*>"), value(" " + attribute + "=\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), tag); it != std::sregex_iterator(); ++it) {
    std::smatch m;
    const std::string t = it->str();
    if (std::regex_search(t, m, value)) v.push_back(m[1].str());
  }
  return v;
}

// The part of the page between `start` and the next "</svg>".
std::string svg_section(const std::string& html, const std::string& start) {
  const std::size_t a = html.find(start);
  REQUIRE(a != std::string::npos);
  return html.substr(a, html.find("</svg>", a) - a);
}

Mesh mesh_of(const std::string& csv, dfn::CellType type, std::array<int, 3> cells, Point3 max, double tol_dist,
             double tol_angle) {
  BoxSpec s;
  s.min = {0, 0, 0};
  s.max = max;
  s.cells = cells;
  s.type = type;
  const Mesh coarse = generate_box(s);
  FractureReadOptions fo;
  const FractureList list = read_fractures(std::string(DFNKIT_TEST_DATA) + "/berre2021/csv/" + csv, fo);
  dfn::mesher::Parameters prm;
  prm.tol_dist = tol_dist;
  prm.tol_angle = tol_angle;
  return dfn::mesher::build_two_scale_mesh(coarse, list, prm).mesh;
}

struct Counted {
  std::map<int, std::size_t> triangles;        // fracture index -> triangles of its group
  std::size_t tetrahedra = 0;
  std::array<std::size_t, 20> at{}, bulk{};    // gamma bins, split as the page says
};

// Counts made from the mesh: groups by name, triangles by physical tag, tetrahedra, and gamma
// bins of those with a vertex on a fracture triangle and of the rest.
Counted count(const Mesh& m) {
  Counted c;
  std::map<int, int> index_of_tag;
  for (const auto& g : m.physical_groups) {
    const dfn::GroupKind k = dfn::classify_group(g.name, dfn::GroupNames::Dfnkit);
    if (g.dim == 2 && k.kind == dfn::GroupKind::Surface) index_of_tag[g.tag] = k.i, c.triangles[k.i] = 0;
  }
  std::vector<char> on(m.node_count(), 0);
  for (std::size_t e = 0; e < m.cell_count(); ++e) {
    if (m.cell_types[e] != dfn::CellType::Triangle || !index_of_tag.count(m.cell_physical[e])) continue;
    ++c.triangles[index_of_tag[m.cell_physical[e]]];
    for (int k = 0; k < 3; ++k) on[std::size_t(m.cell(e)[k])] = 1;
  }
  for (std::size_t e = 0; e < m.cell_count(); ++e) {
    if (m.cell_types[e] != dfn::CellType::Tetrahedron) continue;
    const std::int64_t* n = m.cell(e);
    const double g = dfn::kernel::tetrahedron_gamma_gmsh(m.nodes[std::size_t(n[0])], m.nodes[std::size_t(n[1])],
                                                         m.nodes[std::size_t(n[2])], m.nodes[std::size_t(n[3])]);
    const int bin = std::min(19, int(g * 20));
    ++(on[std::size_t(n[0])] || on[std::size_t(n[1])] || on[std::size_t(n[2])] || on[std::size_t(n[3])] ? c.at : c.bulk)[std::size_t(bin)];
    ++c.tetrahedra;
  }
  return c;
}

void check_page(const Mesh& m, const std::string& html, const Counted& c) {
  INFO(html.substr(0, 400));
  CHECK(xml_problem(html) == "");
  // Self-contained: no script, no external resource, no link.
  CHECK(html.find("<script") == std::string::npos);
  CHECK(html.find(" src=") == std::string::npos);
  CHECK(html.find(" href=") == std::string::npos);
  CHECK(html.find("url(") == std::string::npos);
  // The gamma histogram: per series and bin as counted here, summing to the tetrahedra.
  const std::string gamma = svg_section(html, "data-measure=\"gamma\"");
  for (const char* series : {"fractures", "bulk"}) {
    const auto counts = attribute_values(gamma, std::string("rect[^>]*data-series=\"") + series + "\"", "data-count");
    REQUIRE(counts.size() == 20);
    for (std::size_t k = 0; k < 20; ++k)
      CHECK(std::stoul(counts[k]) == (std::string(series) == "fractures" ? c.at : c.bulk)[k]);
  }
  std::size_t total = 0;
  for (const auto& v : attribute_values(gamma, "rect[^>]*data-series", "data-count")) total += std::stoul(v);
  CHECK(total == c.tetrahedra);
  std::size_t sicn_total = 0;
  for (const auto& v : attribute_values(svg_section(html, "data-measure=\"sicn\""), "rect[^>]*data-series", "data-count"))
    sicn_total += std::stoul(v);
  CHECK(sicn_total == c.tetrahedra);
  // One row per fracture group, with its triangles.
  const auto rows = attribute_values(html, "tr[^>]*data-fracture", "data-fracture");
  const auto row_triangles = attribute_values(html, "tr[^>]*data-fracture", "data-triangles");
  REQUIRE(rows.size() == c.triangles.size());
  std::size_t all = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    INFO("fracture " << rows[k]);
    REQUIRE(c.triangles.count(std::stoi(rows[k])));
    CHECK(std::stoul(row_triangles[k]) == c.triangles.at(std::stoi(rows[k])));
    all += c.triangles.at(std::stoi(rows[k]));
  }
  // The view: every fracture triangle.
  const auto view = attribute_values(html, "svg[^>]*class=\"view\"", "data-triangles");
  REQUIRE(view.size() == 1);
  CHECK(std::stoul(view[0]) == all);
  CHECK(m.node_count() > 0);
}

}  // namespace

TEST_CASE("Berre case 2 in a prism box, every triangle drawn, counts as the mesh's") {
  const Mesh m = mesh_of("case2.csv", dfn::CellType::Prism, {3, 2, 3}, {1, 1, 1}, 0.1, 0.1);
  const FractureList list = read_fractures(std::string(DFNKIT_TEST_DATA) + "/berre2021/csv/case2.csv");
  TwoScaleCheckOptions o;
  o.fractures = &list;
  o.tol_dist = 0.1;
  o.tol_angle = 0.1;
  const TwoScaleCheckReport r = check_two_scale_mesh(m, o);
  const Counted c = count(m);
  REQUIRE(c.triangles.size() == list.fractures.size());
  const std::string html = html_report(m, r, {});
  check_page(m, html, c);
  std::size_t all = 0;
  for (const auto& [i, n] : c.triangles) all += n;
  CHECK(std::regex_search(html, std::regex("data-patches=\"0\"")));
  const std::string view = svg_section(html, "class=\"view\"");
  const std::regex polygon("<polygon ");
  CHECK(std::size_t(std::distance(std::sregex_iterator(view.begin(), view.end(), polygon), std::sregex_iterator())) == all);
  // With the list, each row compares the area with the polygon's in the domain.
  CHECK(html.find("no fracture list") == std::string::npos);
  CHECK(html.find(r.ok() ? "two-scale check: ok" : "two-scale check: FAILED") != std::string::npos);
}

TEST_CASE("case 3's fractures in a pyramid box, drawn as patches under a small budget") {
  const Mesh m = mesh_of("case3.csv", dfn::CellType::Pyramid, {2, 3, 2}, {1, 2.25, 1}, 0.0022, 0.012);
  const TwoScaleCheckReport r = check_two_scale_mesh(m, {});  // no fracture list
  const Counted c = count(m);
  HtmlReportOptions ro;
  ro.max_view_triangles = 40;
  ro.title = "case <3> & \"pyramids\"";
  const std::string html = html_report(m, r, ro);
  check_page(m, html, c);
  CHECK(html.find("<title>case &lt;3&gt; &amp; &quot;pyramids&quot;</title>") != std::string::npos);
  CHECK(html.find("no fracture list") != std::string::npos);
  const auto patches = attribute_values(html, "svg[^>]*class=\"view\"", "data-patches");
  REQUIRE(patches.size() == 1);
  const std::size_t p = std::stoul(patches[0]);
  CHECK(p > 0);
  CHECK(p <= std::max<std::size_t>(40, c.triangles.size()));
  // Each patch is a path of closed loops.
  const std::string view = svg_section(html, "class=\"view\"");
  const auto paths = attribute_values(view, "path", "d");
  CHECK(paths.size() == p);
  for (const auto& d : paths) {
    INFO(d);
    CHECK(!d.empty());
    CHECK(d.front() == 'M');
    CHECK(d.back() == 'Z');
    CHECK(std::count(d.begin(), d.end(), 'M') == std::count(d.begin(), d.end(), 'Z'));
  }
}

TEST_CASE("a box without fractures gives a page with empty tables and an empty view") {
  BoxSpec s;
  s.min = {-1, 0, 0};
  s.max = {1, 3, 0.5};
  s.cells = {2, 3, 1};
  s.type = dfn::CellType::Tetrahedron;
  const Mesh m = generate_box(s);
  const TwoScaleCheckReport r = check_two_scale_mesh(m, {});
  const Counted c = count(m);
  CHECK(c.tetrahedra == 36);
  const std::string html = html_report(m, r, {});
  check_page(m, html, c);
  CHECK(attribute_values(html, "svg[^>]*class=\"view\"", "data-triangles") == std::vector<std::string>{"0"});
}

TEST_CASE("the well-formedness check of the tests refuses broken pages") {
  CHECK(xml_problem("<!DOCTYPE html>\n<html><body><p>a</p></body></html>\n") == "");
  CHECK(xml_problem("<html><p>a</html>") != "");
  CHECK(xml_problem("<html><p a=\"1\" a=\"2\"/></html>") != "");
  CHECK(xml_problem("<html>a & b</html>") != "");
  CHECK(xml_problem("<html><p a=1/></html>") != "");
  CHECK(xml_problem("<html/><html/>") != "");
  CHECK(xml_problem("<html><svg") != "");
}
