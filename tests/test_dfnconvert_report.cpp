// dfnconvert report: the page is written to a file or standard output, with the verdict of
// the same check `dfnconvert check` runs, and nothing is written when the input is bad.
#include <catch2/catch.hpp>

#include <filesystem>
#include <regex>
#include <string>

#include "support/run_dfnconvert.h"

namespace fs = std::filesystem;
using namespace dfn::test_cli;

namespace {

const std::string kCase2 = std::string(DFNKIT_TEST_DATA) + "/berre2021/csv/case2.csv";

// Berre case 2 in a 3 x 3 x 2 tetrahedral box, at the thesis' tolerances.
fs::path case2_mesh(const fs::path& d) {
  const fs::path m = d / "case2.msh";
  const Run r = run("-q mesh --box 0,0,0,1,1,1 --cells 3,3,2 --cell-type tet --fractures '" + kCase2 +
                    "' --tol-dist 0.1 --tol-angle 0.1 -o " + q(m));
  INFO(r.out);
  REQUIRE(r.code == 0);
  return m;
}

std::size_t occurrences(const std::string& text, const std::string& pattern) {
  const std::regex re(pattern);
  return std::size_t(std::distance(std::sregex_iterator(text.begin(), text.end(), re), std::sregex_iterator()));
}

}  // namespace

TEST_CASE("dfnconvert report writes one page with a row per fracture and the check's verdict") {
  const fs::path d = scratch("report_file");
  const fs::path m = case2_mesh(d);
  const Run check = run("check " + q(m) + " --fractures '" + kCase2 + "' --tol-dist 0.1 --tol-angle 0.1");
  const Run r = run("report " + q(m) + " --fractures '" + kCase2 + "' --tol-dist 0.1 --tol-angle 0.1 -o " + q(d / "r.html"));
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK(r.out.find("wrote") != std::string::npos);
  const std::string html = read_file(d / "r.html");
  CHECK(html.rfind("<!DOCTYPE html>", 0) == 0);
  CHECK(html.find("</html>") != std::string::npos);
  CHECK(occurrences(html, "<tr data-fracture=") == 9);  // case 2 has 9 fractures
  CHECK(occurrences(html, "<svg [^>]*class=\"histogram\"") == 2);
  CHECK(occurrences(html, "<svg [^>]*class=\"view\"") == 1);
  const bool ok = check.code == 0;
  CHECK(html.find(ok ? "two-scale check: ok" : "two-scale check: FAILED") != std::string::npos);
  CHECK(html.find("dfnkit report: " + m.string()) != std::string::npos);
  CHECK(html.find("tol_dist 0.1 (--tol-dist), tol_angle 0.1, min_gamma 1e-6, dfnkit names") != std::string::npos);
}

TEST_CASE("dfnconvert report against another fracture list writes the page with the check's FAILED verdict") {
  const fs::path d = scratch("report_failed");
  const fs::path m = case2_mesh(d);
  const std::string case1 = std::string(DFNKIT_TEST_DATA) + "/berre2021/csv/case1.csv";
  const Run r = run("report " + q(m) + " --fractures '" + case1 + "' -o " + q(d / "r.html"));
  INFO(r.out);
  CHECK(r.code == 0);
  CHECK(r.out.find("two-scale check FAILED") != std::string::npos);
  const std::string html = read_file(d / "r.html");
  CHECK(html.find("two-scale check: FAILED") != std::string::npos);
  CHECK(occurrences(html, "<li>") > 0);
  CHECK(occurrences(html, "<span class=\"failed\">FAILED</span>") > 0);
}

TEST_CASE("dfnconvert report -o - writes the page to standard output, and -q keeps stderr quiet") {
  const fs::path d = scratch("report_stdout");
  const fs::path m = case2_mesh(d);
  const Run r = run("-q report " + q(m) + " --title 'Case 2' -o - 2>" + q(d / "err.txt"));
  REQUIRE(r.code == 0);
  CHECK(r.out.rfind("<!DOCTYPE html>", 0) == 0);
  CHECK(r.out.find("<h1>Case 2</h1>") != std::string::npos);
  CHECK(read_file(d / "err.txt").empty());
  CHECK(!fs::exists(d / "-"));
}

TEST_CASE("dfnconvert report writes nothing for a bad fracture list or a missing folder") {
  const fs::path d = scratch("report_bad");
  const fs::path m = case2_mesh(d);
  write_file(d / "bad.csv", "0,0,0,1,1,1\n0.5,0,0,0.5,1\n");
  const Run bad = run("report " + q(m) + " --fractures " + q(d / "bad.csv") + " -o " + q(d / "r.html"));
  CHECK(bad.code == 1);
  CHECK(!fs::exists(d / "r.html"));
  const Run missing = run("report " + q(m) + " -o " + q(d / "no" / "r.html"));
  CHECK(missing.code == 1);
  CHECK(!fs::exists(d / "no"));
  for (const auto& e : fs::directory_iterator(d)) CHECK(e.path().filename().string().find(".tmp-") == std::string::npos);
  const Run usage = run("report " + q(m));
  CHECK(usage.code == 2);
}

TEST_CASE("dfnconvert report --help has an example") {
  const Run r = run("report --help");
  CHECK(r.code == 0);
  CHECK(r.out.find("Examples:") != std::string::npos);
  CHECK(r.out.find("dfnconvert report ") != std::string::npos);
}
