// The dfnconvert command line, run as a user would: exit codes, messages, no partial output.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/run_dfnconvert.h"

namespace fs = std::filesystem;

namespace {

using dfn::test_cli::Run;
using dfn::test_cli::run;

fs::path scratch() {
  fs::path d = fs::path(DFNKIT_TEST_SCRATCH) / "dfnconvert";
  fs::create_directories(d);
  return d;
}

using dfn::test_cli::write_file;

// Two hexahedra sharing a face, as Gmsh 2.2 ASCII.
const char* kTwoHexes =
    "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n"
    "$Nodes\n12\n"
    "1 0 0 0\n2 1 0 0\n3 2 0 0\n4 0 1 0\n5 1 1 0\n6 2 1 0\n"
    "7 0 0 1\n8 1 0 1\n9 2 0 1\n10 0 1 1\n11 1 1 1\n12 2 1 1\n"
    "$EndNodes\n$Elements\n2\n"
    "1 5 2 1 1 1 2 5 4 7 8 11 10\n"
    "2 5 2 1 2 2 3 6 5 8 9 12 11\n"
    "$EndElements\n";

}  // namespace

TEST_CASE("dfnconvert --help and --version tell the truth") {
  const Run help = run("--help");
  CHECK(help.code == 0);
  CHECK_THAT(help.out, Catch::Contains("convert") && Catch::Contains("check") &&
                           Catch::Contains("Exit codes"));
  CHECK_THAT(help.out, Catch::Contains("mesh"));
  const Run mesh_help = run("mesh --help");
  CHECK(mesh_help.code == 0);
  CHECK_THAT(mesh_help.out, Catch::Contains("--box") && Catch::Contains("--fractures") && Catch::Contains("--stats") &&
                                Catch::Contains("--tol-dist") && Catch::Contains("--limit"));
  const Run conv = run("convert --help");
  CHECK(conv.code == 0);
  CHECK_THAT(conv.out, Catch::Contains("--format") && Catch::Contains("--binary") &&
                           Catch::Contains("msh41"));
  const Run version = run("--version");
  CHECK(version.code == 0);
  CHECK_THAT(version.out, Catch::Contains("dfnkit"));
}

TEST_CASE("dfnconvert usage errors exit 2") {
  CHECK(run("").code == 2);
  CHECK(run("frobnicate").code == 2);
  CHECK(run("convert").code == 2);
  CHECK(run("convert /nonexistent/file.msh out.msh").code == 2);  // IN must exist
  const fs::path in = scratch() / "two_hexes_usage.msh";
  write_file(in, kTwoHexes);
  CHECK(run("convert " + in.string() + " out.vtu --binary --ascii").code == 2);
  CHECK(run("convert " + in.string() + " out.vtu --format stl").code == 2);
}

TEST_CASE("dfnconvert convert writes every format and check accepts the result") {
  const fs::path in = scratch() / "two_hexes.msh";
  write_file(in, kTwoHexes);
  for (const std::string& out : {"two_hexes_41.msh", "two_hexes.vtu", "two_hexes.exo"}) {
    const fs::path o = scratch() / out;
    fs::remove(o);
    const Run r = run("convert " + in.string() + " " + o.string());
    INFO(r.out);
    REQUIRE(r.code == 0);
    REQUIRE(fs::exists(o));
    const Run c = run("check " + o.string());
    INFO(c.out);
    CHECK(c.code == 0);
    CHECK_THAT(c.out, Catch::Contains("2 hexahedron") && Catch::Contains("check: ok"));
  }
  const fs::path bin = scratch() / "two_hexes_22b.msh";
  REQUIRE(run("convert " + in.string() + " " + bin.string() + " --format msh22 --binary").code == 0);
  CHECK(run("check " + bin.string()).code == 0);
}

TEST_CASE("dfnconvert bad input exits 1 with the file and line, and writes nothing") {
  const fs::path in = scratch() / "truncated.msh";
  std::string text = kTwoHexes;
  text = text.substr(0, text.find("$EndNodes"));  // cut inside $Nodes
  write_file(in, text);
  const fs::path out = scratch() / "never_written.vtu";
  fs::remove(out);
  const Run r = run("convert " + in.string() + " " + out.string());
  CHECK(r.code == 1);
  CHECK_THAT(r.out, Catch::StartsWith("dfnconvert: ") && Catch::Contains("truncated.msh"));
  CHECK_FALSE(fs::exists(out));
  for (const auto& e : fs::directory_iterator(scratch()))  // no temporary left behind
    CHECK(e.path().filename().string().find("never_written.vtu.tmp") == std::string::npos);

  const fs::path junk = scratch() / "junk.msh";
  write_file(junk, "hello\n");
  const Run j = run("check " + junk.string());
  CHECK(j.code == 1);
  CHECK_THAT(j.out, Catch::Contains("junk.msh") && Catch::Contains("not a mesh file"));

  const Run ext = run("convert " + (scratch() / "two_hexes.msh").string() + " out.stl");
  CHECK(ext.code == 1);
  CHECK_THAT(ext.out, Catch::Contains("unknown mesh file extension"));
}

TEST_CASE("dfnconvert check exits 1 on a non-conforming mesh and says why") {
  // The second hexahedron is inverted (its bottom and top swapped).
  std::string text = kTwoHexes;
  text.replace(text.find("2 5 2 1 2 2 3 6 5 8 9 12 11"), 27, "2 5 2 1 2 8 9 12 11 2 3 6 5");
  const fs::path in = scratch() / "inverted.msh";
  write_file(in, text);
  const Run r = run("check " + in.string());
  CHECK(r.code == 1);
  CHECK_THAT(r.out, Catch::Contains("inverted") && Catch::Contains("check: FAILED"));
}

namespace {

// A two-scale mesh of [0,1]^3 as Gmsh 2.2 text, built here without dfnkit: 2x2x2 cells, each
// one coarse element (elementary tag = coarse id + 1) split into six Kuhn tetrahedra; fracture
// 0 = z 0.5 and fracture 1 = x 0.5 as triangles, their perimeters and their intersection as
// lines, the skeleton (x, y or z = 0.5) and the outer faces as triangles. `mutate` may change
// the tetrahedra before the groups are made; node `moved_node` is moved by `dz` in the file
// only (the groups are those of the unmoved mesh).
struct TwoScaleText {
  std::vector<std::array<double, 3>> nodes;
  std::vector<std::array<int, 5>> tets;  // 4 nodes (0-based) and the coarse id
  void (*mutate)(TwoScaleText&) = nullptr;
  int moved_node = -1;
  double dz = 0;

  std::string text() {
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) nodes.push_back({i * 0.5, j * 0.5, k * 0.5});
    static const int kuhn[6][4] = {{0, 1, 3, 7}, {0, 5, 1, 7}, {0, 3, 2, 7}, {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 6, 4, 7}};
    for (int c = 0; c < 8; ++c) {
      const int ci = c % 2, cj = (c / 2) % 2, ck = c / 4;
      for (const auto& t : kuhn) {
        std::array<int, 5> tet{};
        for (int v = 0; v < 4; ++v) {
          const int b = t[v];
          tet[std::size_t(v)] = (ci + (b & 1)) + 3 * ((cj + ((b >> 1) & 1)) + 3 * (ck + ((b >> 2) & 1)));
        }
        tet[4] = c;
        tets.push_back(tet);
      }
    }
    if (mutate) mutate(*this);
    std::map<std::array<int, 3>, int> faces;
    for (const auto& t : tets)
      for (const auto& f : {std::array<int, 3>{t[0], t[1], t[2]}, {t[0], t[1], t[3]}, {t[0], t[2], t[3]}, {t[1], t[2], t[3]}}) {
        auto s = f;
        std::sort(s.begin(), s.end());
        ++faces[s];
      }
    std::ostringstream e;
    int count = 0;
    const auto put = [&](int type, int phys, int ent, std::initializer_list<int> n) {
      e << ++count << ' ' << type << " 2 " << phys << ' ' << ent;
      for (int v : n) e << ' ' << v + 1;
      e << '\n';
    };
    for (const auto& t : tets) put(4, 1, t[4] + 1, {t[0], t[1], t[2], t[3]});
    const auto X = [&](int v, int a) { return nodes[std::size_t(v)][std::size_t(a)]; };
    const auto all = [&](const std::array<int, 3>& f, int a, double v) {
      return X(f[0], a) == v && X(f[1], a) == v && X(f[2], a) == v;
    };
    std::set<std::pair<int, int>> e0, e1;
    for (const auto& [f, n] : faces) {
      if (all(f, 2, 0.5)) {
        put(2, 100, 100, {f[0], f[1], f[2]});
        e0.insert({f[0], f[1]}), e0.insert({f[1], f[2]}), e0.insert({f[0], f[2]});
      }
      if (all(f, 0, 0.5)) {
        put(2, 101, 101, {f[0], f[1], f[2]});
        e1.insert({f[0], f[1]}), e1.insert({f[1], f[2]}), e1.insert({f[0], f[2]});
      }
      if (all(f, 0, 0.5) || all(f, 1, 0.5) || all(f, 2, 0.5)) put(2, 500, 500, {f[0], f[1], f[2]});
      for (int a = 0; a < 3; ++a)
        if (all(f, a, 0) || all(f, a, 1)) put(2, 400, 400, {f[0], f[1], f[2]});
    }
    const auto both = [&](const std::pair<int, int>& p, int a, double v) { return X(p.first, a) == v && X(p.second, a) == v; };
    for (const auto& p : e0) {
      if (both(p, 0, 0) || both(p, 0, 1) || both(p, 1, 0) || both(p, 1, 1)) put(1, 200, 200, {p.first, p.second});
      if (both(p, 0, 0.5)) put(1, 300, 300, {p.first, p.second});
    }
    for (const auto& p : e1)
      if (both(p, 1, 0) || both(p, 1, 1) || both(p, 2, 0) || both(p, 2, 1)) put(1, 201, 201, {p.first, p.second});
    std::ostringstream s;
    s << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n8\n3 1 \"matrix\"\n2 100 \"fracture_0\"\n"
         "2 101 \"fracture_1\"\n1 200 \"fracture_0_boundary\"\n1 201 \"fracture_1_boundary\"\n"
         "1 300 \"intersection_0_1\"\n2 400 \"domain_boundary\"\n2 500 \"coarse_skeleton\"\n$EndPhysicalNames\n";
    s << "$Nodes\n" << nodes.size() << '\n';
    for (std::size_t v = 0; v < nodes.size(); ++v)
      s << v + 1 << ' ' << nodes[v][0] << ' ' << nodes[v][1] << ' ' << nodes[v][2] + (int(v) == moved_node ? dz : 0.0) << '\n';
    s << "$EndNodes\n$Elements\n" << count << '\n' << e.str() << "$EndElements\n";
    return s.str();
  }
};

// The coarse mesh: the eight hexahedra, as Gmsh 2.2 text.
std::string coarse_text() {
  std::ostringstream s;
  s << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n27\n";
  for (int v = 0; v < 27; ++v) s << v + 1 << ' ' << (v % 3) * 0.5 << ' ' << (v / 3 % 3) * 0.5 << ' ' << (v / 9) * 0.5 << '\n';
  s << "$EndNodes\n$Elements\n8\n";
  static const int order[8] = {0, 1, 3, 2, 4, 5, 7, 6};
  for (int c = 0; c < 8; ++c) {
    const int ci = c % 2, cj = (c / 2) % 2, ck = c / 4;
    s << c + 1 << " 5 2 1 " << c + 1;
    for (int b : order) s << ' ' << (ci + (b & 1)) + 3 * ((cj + ((b >> 1) & 1)) + 3 * (ck + ((b >> 2) & 1))) + 1;
    s << '\n';
  }
  s << "$EndElements\n";
  return s.str();
}

const char* kTwoFracturesCsv = "0,0,0.5,1,0,0.5,1,1,0.5,0,1,0.5\n0.5,0,0,0.5,1,0,0.5,1,1,0.5,0,1\n";

std::string two_fractures_json(double tol_dist) {
  std::ostringstream s;
  s << "{\"TolDist\": " << tol_dist << ", \"Mesh\": \"not_here.msh\", \"Fractures\": ["
    << "{\"Index\": 0, \"Nodes\": [[0,0,0.5],[1,0,0.5],[1,1,0.5],[0,1,0.5]]},"
    << "{\"Index\": 1, \"Nodes\": [[0.5,0,0],[0.5,1,0],[0.5,1,1],[0.5,0,1]]}]}\n";
  return s.str();
}

}  // namespace

TEST_CASE("dfnconvert check --fractures --coarse passes a two-scale mesh in .msh 4.1 and .vtu") {
  const fs::path d = scratch();
  TwoScaleText t;
  write_file(d / "two_scale_22.msh", t.text());
  write_file(d / "coarse_22.msh", coarse_text());
  write_file(d / "two_fractures.csv", kTwoFracturesCsv);
  write_file(d / "two_fractures.json", two_fractures_json(1e-4));
  REQUIRE(run("convert " + (d / "two_scale_22.msh").string() + " " + (d / "two_scale_41.msh").string()).code == 0);
  REQUIRE(run("convert " + (d / "two_scale_22.msh").string() + " " + (d / "two_scale.vtu").string()).code == 0);
  for (const std::string mesh : {"two_scale_41.msh", "two_scale.vtu"}) {
    const std::string m = (d / mesh).string();
    const Run plain = run("check " + m);  // the coarse-mesh check alone, as before
    INFO(plain.out);
    CHECK(plain.code == 0);
    CHECK_THAT(plain.out, Catch::Contains("check: ok") && !Catch::Contains("two-scale"));
    for (const std::string f : {"two_fractures.csv", "two_fractures.json"}) {
      const Run r = run("check " + m + " --fractures " + (d / f).string() + " --coarse " + (d / "coarse_22.msh").string());
      INFO(r.out);
      CHECK(r.code == 0);
      CHECK_THAT(r.out, Catch::Contains("\ncheck: ok") && Catch::Contains("two-scale check: ok") &&
                            Catch::Contains("fracture_0 (tag 100): 8 triangles") &&
                            Catch::Contains("intersection_0_1 (tag 300): 2 edges in 1 pieces") &&
                            Catch::Contains("coarse: 8 elements"));
    }
    const Run alone = run("check " + m + " --two-scale");
    INFO(alone.out);
    CHECK(alone.code == 0);
    CHECK_THAT(alone.out, Catch::Contains("two-scale check: ok"));
  }
}

TEST_CASE("dfnconvert check fails a broken two-scale mesh and says why") {
  const fs::path d = scratch();
  write_file(d / "coarse_22.msh", coarse_text());
  write_file(d / "two_fractures.csv", kTwoFracturesCsv);
  const std::string coarse = " --coarse " + (d / "coarse_22.msh").string();
  const std::string csv = " --fractures " + (d / "two_fractures.csv").string();

  // A tetrahedron given coarse element 1 instead of 0: both checks run, the second fails.
  TwoScaleText wrong_id;
  wrong_id.mutate = [](TwoScaleText& t) { t.tets[0][4] = 1; };
  write_file(d / "wrong_id_22.msh", wrong_id.text());
  REQUIRE(run("convert " + (d / "wrong_id_22.msh").string() + " " + (d / "wrong_id.vtu").string()).code == 0);
  const Run w = run("check " + (d / "wrong_id.vtu").string() + csv + coarse);
  INFO(w.out);
  CHECK(w.code == 1);
  CHECK_THAT(w.out, Catch::Contains("\ncheck: ok") && Catch::Contains("two-scale check: FAILED") &&
                        Catch::Contains("lies outside its coarse element 1") &&
                        Catch::Contains("is not in coarse_skeleton"));

  // A fracture node 1e-3 off its plane: fails at the default 1e-4 and at --tol-dist 1e-4,
  // passes with a JSON TolDist of 1e-2, and fails again when --tol-dist overrides it.
  TwoScaleText moved;
  moved.moved_node = 9;  // (0, 0, 0.5)
  moved.dz = 1e-3;
  write_file(d / "moved_22.msh", moved.text());
  const std::string m41 = (d / "moved_41.msh").string();
  REQUIRE(run("convert " + (d / "moved_22.msh").string() + " " + m41).code == 0);
  write_file(d / "loose.json", two_fractures_json(1e-2));
  const std::string loose = " --fractures " + (d / "loose.json").string();
  const Run def = run("check " + m41 + csv);
  INFO(def.out);
  CHECK(def.code == 1);
  CHECK_THAT(def.out, Catch::Contains("from the plane of fracture 0 (tol_dist 1e-04)") &&
                          Catch::Contains("tol_dist 0.0001 from default"));
  const Run json = run("check " + m41 + loose);
  INFO(json.out);
  CHECK(json.code == 0);
  CHECK_THAT(json.out, Catch::Contains("two-scale check: ok") && Catch::Contains("from TolDist of"));
  const Run over = run("check " + m41 + loose + " --tol-dist 1e-4");
  INFO(over.out);
  CHECK(over.code == 1);
  CHECK_THAT(over.out, Catch::Contains("from --tol-dist"));

  // An inverted tetrahedron fails both checks.
  TwoScaleText flipped;
  flipped.mutate = [](TwoScaleText& t) { std::swap(t.tets[0][1], t.tets[0][2]); };
  write_file(d / "flipped_22.msh", flipped.text());
  const Run f = run("check " + (d / "flipped_22.msh").string() + csv);
  INFO(f.out);
  CHECK(f.code == 1);
  CHECK_THAT(f.out, Catch::Contains("\ncheck: FAILED") && Catch::Contains("two-scale check: FAILED") &&
                        Catch::Contains("is inverted or degenerate"));
}

TEST_CASE("dfnconvert check: two-scale options are validated") {
  const fs::path d = scratch();
  TwoScaleText t;
  write_file(d / "two_scale_22.msh", t.text());
  const std::string m = (d / "two_scale_22.msh").string();
  CHECK(run("check " + m + " --tol-dist 1e-3").code == 2);  // needs --fractures
  CHECK(run("check " + m + " --two-scale --names gmsh").code == 2);
  CHECK(run("check " + m + " --fractures /nonexistent.csv").code == 2);
  write_file(d / "bad.csv", "0,0,0,1,0,0\n0,0,0, 1,1,1, 2,2,2\n");  // collinear corners
  const Run bad = run("check " + m + " --fractures " + (d / "bad.csv").string());
  CHECK(bad.code == 1);
  CHECK_THAT(bad.out, Catch::Contains("bad.csv"));
  const Run help = run("check --help");
  CHECK_THAT(help.out, Catch::Contains("--fractures") && Catch::Contains("--coarse") &&
                           Catch::Contains("--tol-dist") && Catch::Contains("1e-4") && Catch::Contains("--names"));
}

TEST_CASE("dfnconvert mesh: a box and a CSV fracture list to a two-scale mesh that passes check") {
  const fs::path d = scratch() / "mesh_cli";
  fs::create_directories(d);
  const std::string csv = (d / "f.csv").string();
  {
    std::ofstream f(csv);
    f << "-0.5,-0.5,0.3,1.5,-0.5,0.3,1.5,1.5,0.3,-0.5,1.5,0.3\n"
      << "0.45,-0.5,-0.5,0.45,1.5,-0.5,0.45,1.5,1.5,0.45,-0.5,1.5\n";
  }
  const std::string out = (d / "out.msh").string(), stats = (d / "stats.json").string();
  fs::remove(out);
  const Run r = run("mesh --box 0,0,0,1,1,1 --cells 3,3,3 --fractures " + csv + " --limit extended -o " + out +
                    " --stats " + stats);
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK(fs::exists(out));
  std::ifstream sj(stats);
  const std::string json((std::istreambuf_iterator<char>(sj)), std::istreambuf_iterator<char>());
  CHECK_THAT(json, Catch::Contains("\"histogram\"") && Catch::Contains("\"read\"") && Catch::Contains("\"write\""));
  const Run c = run("check " + out + " --fractures " + csv);
  INFO(c.out);
  CHECK(c.code == 0);
  CHECK_THAT(c.out, Catch::Contains("intersection_0_1"));
  // The same mesh in the other formats passes the same check.
  for (const std::string ext : {".vtu", ".exo"}) {
    const std::string o2 = (d / ("out" + ext)).string();
    const Run m2 = run("mesh --box 0,0,0,1,1,1 --cells 3,3,3 --fractures " + csv + " --limit extended -o " + o2);
    INFO(m2.out);
    REQUIRE(m2.code == 0);
    const Run c2 = run("check " + o2 + " --fractures " + csv);
    INFO(c2.out);
    CHECK(c2.code == 0);
  }
}

TEST_CASE("dfnconvert mesh refuses bad input without writing anything") {
  const fs::path d = scratch() / "mesh_cli_bad";
  fs::create_directories(d);
  const std::string csv = (d / "bent.csv").string();
  {
    std::ofstream f(csv);
    f << "0,0,0.3,1,0,0.3,1,1,0.6,0,1,0.3\n";  // not planar
  }
  const std::string out = (d / "never.msh").string();
  fs::remove(out);
  const Run r = run("mesh --box 0,0,0,1,1,1 --fractures " + csv + " -o " + out);
  CHECK(r.code == 1);
  CHECK_THAT(r.out, Catch::Contains("bent.csv:1") && Catch::Contains("off the plane"));
  CHECK_FALSE(fs::exists(out));
  // Without a coarse mesh the list is read first (its domain would be the box): its error.
  const Run none = run("mesh --fractures " + csv + " -o " + out);
  CHECK(none.code == 1);
  CHECK_THAT(none.out, Catch::Contains("off the plane"));
  const Run badbox = run("mesh --box 0,0,0,1,1 --fractures " + csv + " -o " + out);
  CHECK(badbox.code == 2);
  CHECK_FALSE(fs::exists(out));
}

namespace {
// The "surface_triangles" of every fracture in a --stats file, in list order.
std::vector<long> surface_triangles(const std::string& stats) {
  std::ifstream f(stats);
  const std::string json((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::vector<long> out;
  const std::string key = "\"surface_triangles\":";
  for (std::size_t at = json.find(key); at != std::string::npos; at = json.find(key, at + 1))
    out.push_back(std::stol(json.substr(at + key.size())));
  return out;
}
}  // namespace

TEST_CASE("dfnconvert mesh: CSV fractures default to recovered, and Berre case 3 keeps all 8") {
  const fs::path d = scratch() / "mesh_keep";
  fs::create_directories(d);
  const std::string csv = std::string(DFNKIT_TEST_DATA) + "/berre2021/csv/case3.csv";
  const std::string box = "mesh --box 0,0,0,1,2.25,1 --cells 4,9,4 --fractures " + csv;
  const std::string out = (d / "case3.msh").string(), stats = (d / "case3.json").string();
  fs::remove(out);
  const Run r = run(box + " -o " + out + " --stats " + stats);
  INFO(r.out);
  REQUIRE(r.code == 0);
  const std::vector<long> tri = surface_triangles(stats);
  REQUIRE(tri.size() == 8);
  for (long t : tri) CHECK(t > 0);
  CHECK_THAT(r.out, Catch::Contains("8 fractures (8 meshed, 0 partial, 0 dropped)"));
  // Truncated, 5 of them cover no coarse cell: exit 1, each named, nothing written.
  const std::string out_t = (d / "case3_truncated.msh").string();
  fs::remove(out_t);
  const Run t = run(box + " --limit truncated -o " + out_t);
  INFO(t.out);
  CHECK(t.code == 1);
  CHECK_THAT(t.out, Catch::Contains("fracture 1 (" + csv + ":3, limit truncated) has no surface: truncated") &&
                        Catch::Contains("fracture 7 (" + csv + ":9, limit truncated)") &&
                        Catch::Contains("5 of 8 fractures have no surface and"));
  CHECK_FALSE(fs::exists(out_t));
  // --help says which limit applies by default.
  const Run help = run("mesh --help");
  CHECK_THAT(help.out, Catch::Contains("CSV and .geo recovered") && Catch::Contains("--allow-empty-fractures"));
}

TEST_CASE("dfnconvert mesh: a fracture outside the box is an error unless --allow-empty-fractures") {
  const fs::path d = scratch() / "mesh_empty";
  fs::create_directories(d);
  const std::string csv = (d / "outside.csv").string();
  write_file(csv,
             "0.1,0.1,0.5,0.9,0.1,0.5,0.9,0.9,0.5,0.1,0.9,0.5\n"
             "2.1,0.1,0.5,2.9,0.1,0.5,2.9,0.9,0.5,2.1,0.9,0.5\n");  // beyond x = 1
  const std::string out = (d / "out.msh").string(), stats = (d / "stats.json").string();
  fs::remove(out);
  const std::string cmd = "mesh --box 0,0,0,1,1,1 --cells 2,2,2 --fractures " + csv + " -o " + out;
  const Run r = run(cmd);
  INFO(r.out);
  CHECK(r.code == 1);
  CHECK_THAT(r.out, Catch::Contains("fracture 1 (" + csv + ":2, limit recovered) has no surface:") &&
                        Catch::Contains("outside the domain"));
  CHECK_THAT(r.out, !Catch::Contains("fracture 0 ("));
  CHECK_FALSE(fs::exists(out));
  const Run a = run(cmd + " --allow-empty-fractures --stats " + stats);
  INFO(a.out);
  CHECK(a.code == 0);
  CHECK(fs::exists(out));
  CHECK_THAT(a.out, Catch::Contains("warning: fracture 1 (" + csv + ":2, limit recovered) has no surface") &&
                        Catch::Contains("2 fractures (1 meshed, 0 partial, 1 dropped)"));
  const std::vector<long> tri = surface_triangles(stats);
  REQUIRE(tri.size() == 2);
  CHECK(tri[0] > 0);
  CHECK(tri[1] == 0);
}

TEST_CASE("dfnconvert mesh: dfnWorks' example polygons.dat, by extension or --fracture-format, meshes and passes check") {
  const fs::path d = scratch() / "dfnworks";
  fs::create_directories(d);
  const std::string dat = std::string(DFNKIT_TEST_DATA) + "/dfnworks/user_polygons.dat";
  // dfnWorks' domain of size 20 is centred on the origin.
  const std::string mesh = "mesh --box -10,-10,-10,10,10,10 --cells 4,4,4 --tol-dist 0.5 --tol-angle 0.1 --fractures ";
  const std::string out = (d / "user_polygons.exo").string();
  fs::remove(out);
  const Run r = run(mesh + dat + " -o " + out);
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("9 fractures (9 meshed, 0 partial, 0 dropped)"));
  const Run c = run("check " + out + " --fractures " + dat + " --tol-dist 0.5 --tol-angle 0.1");
  INFO(c.out);
  CHECK(c.code == 0);
  CHECK_THAT(c.out, Catch::Contains("two-scale check: ok"));
  // Another extension: refused unless the format is named.
  const fs::path txt = d / "polygons.txt";
  fs::copy_file(dat, txt, fs::copy_options::overwrite_existing);
  const std::string out2 = (d / "named.msh").string();
  fs::remove(out2);
  const Run bad = run(mesh + txt.string() + " -o " + out2);
  CHECK(bad.code == 1);
  CHECK_THAT(bad.out, Catch::Contains("unknown fracture list format \".txt\""));
  CHECK_FALSE(fs::exists(out2));
  const Run named = run(mesh + txt.string() + " --fracture-format dfnworks -o " + out2);
  INFO(named.out);
  CHECK(named.code == 0);
  CHECK_THAT(named.out, Catch::Contains("9 fractures (9 meshed"));
  const Run checked = run("check " + out2 + " --fractures " + txt.string() + " --fracture-format dfnworks --tol-dist 0.5 --tol-angle 0.1");
  INFO(checked.out);
  CHECK(checked.code == 0);
  // A dfnWorks error names the file and the line.
  const fs::path broken = d / "broken.dat";
  write_file(broken, "nPolygons: 1\n3 {0, 0, 0} {1, 0} {0, 1, 0}\n");
  const Run e = run(mesh + broken.string() + " -o " + (d / "broken.msh").string());
  CHECK(e.code == 1);
  CHECK_THAT(e.out, Catch::Contains(broken.string() + ":2: fracture 1, vertex 2: expected ','"));
  CHECK_THAT(run("mesh --help").out, Catch::Contains("--fracture-format") && Catch::Contains("dfnworks"));
}
