// The quality pass after the volume mesh (mesher/src/quality_pass.cpp): each operation on
// small hand-built configurations (white box, through the mesher's private headers), then
// the whole pipeline on the Berre et al. inputs and on random networks.
#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

#include <cmath>
#include <map>

#include "dfnkit/io/box.h"
#include "dfnkit/io/fracture_list.h"
#include "dfnkit/io/two_scale_check.h"
#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/orient.h"
#include "dfnkit/kernel/plane_lift.h"
#include "dfnkit/kernel/quality.h"
#include "dfnkit/mesher/two_scale_mesh.h"
#include "support/random_fracture.h"
#include "quality_ops.h"
#include "two_scale_steps.h"

using namespace dfn;
using namespace dfn::mesher;
using kernel::Point3;
using quality::Local;
using quality::Outcome;
using quality::QualityMesh;
using quality::Scratch;

namespace {

// A state with hand-built tetrahedra and no coarse mesh (so no coarse constraint); fracture
// surfaces can be added as constraints.
TwoScaleState hand_state(std::vector<Point3> nodes, std::vector<std::array<std::int64_t, 4>> tets) {
  TwoScaleState s;
  s.skeleton = SkeletonMesh{};
  s.mesh.nodes = std::move(nodes);
  s.tets = std::move(tets);
  s.tet_coarse.assign(s.tets.size(), 0);
  // Positively oriented, as the volume mesh writes them.
  for (auto& t : s.tets) {
    const auto& P = s.mesh.nodes;
    if (kernel::orient3d(P[t[0]], P[t[1]], P[t[2]], P[t[3]]) == kernel::Sign::Negative) std::swap(t[1], t[2]);
  }
  return s;
}

// A fracture (a square around the origin in the plane z = 0 unless given) whose surface is
// `tris`.
void add_fracture(TwoScaleState& s, std::vector<Tri> tris, std::vector<Point3> corners = {}) {
  if (corners.empty()) corners = {{-5, -5, 0}, {5, -5, 0}, {5, 5, 0}, {-5, 5, 0}};
  s.fractures.emplace_back(kernel::FracturePolygon(corners));
  FractureSurface surface;
  surface.triangles = std::move(tris);
  for (const Tri& t : surface.triangles)
    for (int k = 0; k < 3; ++k) ++surface.edge_uses[edge_key(t[k], t[(k + 1) % 3])];
  s.surfaces.push_back(std::move(surface));
}

std::vector<double> gammas(const TwoScaleState& s) {
  std::vector<double> g;
  for (const auto& t : s.tets)
    g.push_back(kernel::tetrahedron_gamma_gmsh(s.mesh.nodes[t[0]], s.mesh.nodes[t[1]], s.mesh.nodes[t[2]],
                                               s.mesh.nodes[t[3]]));
  return g;
}

// The slot of node n in tetrahedron t of the state.
int slot(const TwoScaleState& s, std::size_t t, std::int64_t n) {
  return int(std::find(s.tets[t].begin(), s.tets[t].end(), n) - s.tets[t].begin());
}

double worst(const QualityMesh& m) {
  double w = 1;
  for (Local t = 0; t < Local(m.tet_count()); ++t)
    if (!m.dead(t)) w = std::min(w, m.gamma(t));
  return w;
}

bool all_positive(const QualityMesh& m) {
  for (Local t = 0; t < Local(m.tet_count()); ++t) {
    if (m.dead(t)) continue;
    const auto& q = m.tet(t);
    if (kernel::orient3d(m.nodes[q[0]], m.nodes[q[1]], m.nodes[q[2]], m.nodes[q[3]]) != kernel::Sign::Positive)
      return false;
  }
  return true;
}

std::size_t alive(const QualityMesh& m) {
  std::size_t n = 0;
  for (Local t = 0; t < Local(m.tet_count()); ++t) n += !m.dead(t);
  return n;
}

// A triangular bipyramid: the equilateral triangle a b c (side 1, plane z = 0) and apexes d
// above and e below its centroid at height h. Nodes a b c d e = 0..4.
std::vector<Point3> bipyramid(double h) {
  const double s3 = std::sqrt(3.0);
  return {{0, 0, 0}, {1, 0, 0}, {0.5, s3 / 2, 0}, {0.5, s3 / 6, h}, {0.5, s3 / 6, -h}};
}

}  // namespace

TEST_CASE("a 2-3 flip of two flat tetrahedra is taken") {
  // h = 0.1: the two tetrahedra on the triangle have gamma 0.24, the three around d-e 0.34.
  auto s = hand_state(bipyramid(0.1), {{0, 1, 2, 3}, {0, 2, 1, 4}});
  const auto g = gammas(s);
  QualityMesh m(s, g, 0.3);
  Scratch scratch;
  REQUIRE(quality::flip_2_3(m, 0, 3, scratch) == Outcome::Accepted);
  CHECK(alive(m) == 3);
  CHECK(all_positive(m));
  CHECK(worst(m) > std::min(g[0], g[1]));
}

TEST_CASE("a 2-3 flip across a constrained face is refused") {
  auto s = hand_state(bipyramid(0.1), {{0, 1, 2, 3}, {0, 2, 1, 4}});
  add_fracture(s, {{0, 1, 2}});
  const auto g = gammas(s);
  QualityMesh m(s, g, 0.3);
  Scratch scratch;
  CHECK(quality::flip_2_3(m, 0, 3, scratch) == Outcome::NotApplicable);
  // Nor is the edge a-b of the fracture triangle removed, nor split.
  std::size_t ring = 0;
  CHECK(quality::remove_edge(m, 0, 0, 1, scratch, ring) == Outcome::NotApplicable);
  CHECK(quality::split_edge(m, 0, 0, 1, scratch) == Outcome::NotApplicable);
  CHECK(alive(m) == 2);
  // The whole pass keeps the triangle as a face of both tetrahedra; it may move the free apexes.
  const auto r = improve_quality(s, Parameters{});
  REQUIRE(s.tets.size() == 2);
  for (const auto& t : s.tets) CHECK(std::count_if(t.begin(), t.end(), [](std::int64_t n) { return n < 3; }) == 3);
  CHECK(r.flips_2_3.accepted == 0);
  CHECK(r.gamma_min_after >= r.gamma_min_before);
}

TEST_CASE("a 2-3 flip that would not improve gamma, or between coarse elements, is not taken") {
  // h = 0.5: two good tetrahedra (0.82) against three at 0.61.
  auto s = hand_state(bipyramid(0.5), {{0, 1, 2, 3}, {0, 2, 1, 4}});
  auto g = gammas(s);
  {
    QualityMesh m(s, g, 1.0);
    Scratch scratch;
    CHECK(quality::flip_2_3(m, 0, 3, scratch) == Outcome::Rejected);
  }
  s = hand_state(bipyramid(0.1), {{0, 1, 2, 3}, {0, 2, 1, 4}});
  s.tet_coarse = {0, 1};
  g = gammas(s);
  QualityMesh m(s, g, 0.3);
  Scratch scratch;
  CHECK(quality::flip_2_3(m, 0, 3, scratch) == Outcome::NotApplicable);
}

TEST_CASE("a 3-2 flip of three needles around a long edge is taken") {
  // h = 1.2: three tetrahedra around d-e at gamma 0.27, two on the triangle at 0.84.
  auto s = hand_state(bipyramid(1.2), {{0, 1, 3, 4}, {1, 2, 3, 4}, {2, 0, 3, 4}});
  const auto g = gammas(s);
  for (const auto& t : s.tets)
    REQUIRE(kernel::orient3d(s.mesh.nodes[t[0]], s.mesh.nodes[t[1]], s.mesh.nodes[t[2]], s.mesh.nodes[t[3]]) ==
            kernel::Sign::Positive);
  QualityMesh m(s, g, 0.3);
  Scratch scratch;
  std::size_t ring = 0;
  REQUIRE(quality::remove_edge(m, 0, slot(s, 0, 3), slot(s, 0, 4), scratch, ring) == Outcome::Accepted);
  CHECK(ring == 3);
  CHECK(alive(m) == 2);
  CHECK(all_positive(m));
  CHECK(worst(m) > 0.8);
  // Written back: the two new tetrahedra take the first two slots, the third is removed.
  m.write_back(s);
  CHECK(s.tets.size() == 2);
  CHECK(s.tet_coarse.size() == 2);
}

namespace {

// A free node p inside the tetrahedron (0,0,0) (1,0,0) (0,1,0) (0,0,1), coned to its faces.
TwoScaleState cone_star(Point3 p) {
  return hand_state({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, p},
                    {{4, 1, 2, 3}, {0, 4, 2, 3}, {0, 1, 4, 3}, {0, 1, 2, 4}});
}

}  // namespace

TEST_CASE("smoothing moves a free node off a face, keeps every tetrahedron positive") {
  auto s = cone_star({0.2, 0.2, 0.01});
  const auto g = gammas(s);
  QualityMesh m(s, g, 0.3);
  REQUIRE(m.vertex(m.vertex_of(4)).mobility == quality::Mobility::Free);
  CHECK(m.vertex(m.vertex_of(0)).mobility == quality::Mobility::Free);  // no coarse mesh: not a coarse node
  Scratch scratch;
  const double before = worst(m);
  REQUIRE(quality::move_node(m, 4, scratch) == Outcome::Accepted);
  CHECK(all_positive(m));
  CHECK(worst(m) > before);
  CHECK(s.mesh.nodes[4] != Point3{0.2, 0.2, 0.01});
}

TEST_CASE("a move that would invert a tetrahedron is refused") {
  auto s = cone_star({0.2, 0.2, 0.2});
  const auto g = gammas(s);
  QualityMesh m(s, g, 1.0);
  Scratch scratch;
  // Outside the tetrahedron the cone to its bottom face is inverted: the star is invalid there.
  m.star(4, scratch.star);
  scratch.moving.clear();
  for (Local u : scratch.star) {
    const auto& t = m.tet(u);
    scratch.moving.add(t, int(std::find(t.begin(), t.end(), 4) - t.begin()));
  }
  const quality::SetQuality anything{-1, 1 << 20, 1 << 20};  // no bound
  CHECK(quality::star_quality(m.nodes, scratch.moving, {0.2, 0.2, -0.01}, anything, 1.0).worst == -1);
  CHECK(quality::star_quality(m.nodes, scratch.moving, {0.2, 0.2, 0}, anything, 1.0).worst == -1);  // flat
  CHECK(quality::star_quality(m.nodes, scratch.moving, {0.2, 0.2, 0.2}, anything, 1.0).worst > 0);
}

TEST_CASE("a node at the best place of its star is not moved") {
  // The centroid of the corners: every target step gives no better worst gamma.
  auto s = cone_star({0.25, 0.25, 0.25});
  const auto g = gammas(s);
  QualityMesh m(s, g, 1.0);
  Scratch scratch;
  const Outcome o = quality::move_node(m, 4, scratch);
  if (o == Outcome::Accepted) {
    CHECK(worst(m) > *std::min_element(g.begin(), g.end()));
  } else {
    CHECK(o == Outcome::Rejected);
    CHECK(s.mesh.nodes[4] == Point3{0.25, 0.25, 0.25});
  }
}

namespace {

// A hexagonal fan on a fracture plane through the origin with normal n (unit, tilted), its
// centre node 0 at `centre` (in the plane's coordinates u, v, w = offset along n), ring nodes
// 1..6 on the plane, apexes 7 (above) and 8 (below): twelve tetrahedra. The surface is the
// six fan triangles; the fracture is a square larger than the fan.
struct Fan {
  TwoScaleState state;
  Point3 n, u, v;
};

Point3 at(const Point3& u, const Point3& v, const Point3& n, double a, double b, double c) {
  return {a * u.x + b * v.x + c * n.x, a * u.y + b * v.y + c * n.y, a * u.z + b * v.z + c * n.z};
}

Fan hex_fan(double cu, double cv, double cw) {
  Fan f;
  f.n = {0.2, 0.1, 0.9};
  const double l = kernel::norm_inexact(f.n);
  f.n = {f.n.x / l, f.n.y / l, f.n.z / l};
  f.u = kernel::cross_inexact(f.n, {0, 1, 0});
  const double lu = kernel::norm_inexact(f.u);
  f.u = {f.u.x / lu, f.u.y / lu, f.u.z / lu};
  f.v = kernel::cross_inexact(f.n, f.u);
  std::vector<Point3> square;
  for (auto [a, b] : {std::pair{-5.0, -5.0}, {5.0, -5.0}, {5.0, 5.0}, {-5.0, 5.0}}) square.push_back(at(f.u, f.v, f.n, a, b, 0));
  const kernel::FracturePolygon poly(square);
  std::vector<Point3> nodes{at(f.u, f.v, f.n, cu, cv, cw)};
  for (int k = 0; k < 6; ++k) {
    const double t = k * M_PI / 3;
    // Ring nodes put exactly onto the fracture's plane (lifted), as inserted nodes are.
    nodes.push_back(*kernel::lift_onto_plane(poly.plane(), poly.projection_axis(),
                                             at(f.u, f.v, f.n, std::cos(t), std::sin(t), 0)));
  }
  nodes.push_back(at(f.u, f.v, f.n, 0, 0, 1));
  nodes.push_back(at(f.u, f.v, f.n, 0, 0, -1));
  std::vector<std::array<std::int64_t, 4>> tets;
  std::vector<Tri> tris;
  for (int k = 0; k < 6; ++k) {
    const std::int64_t a = 1 + k, b = 1 + (k + 1) % 6;
    tets.push_back({0, a, b, 7});
    tets.push_back({0, b, a, 8});
    tris.push_back({0, Index(a), Index(b)});
  }
  f.state = hand_state(nodes, tets);
  add_fracture(f.state, tris, square);
  return f;
}

}  // namespace

TEST_CASE("a fracture node slides within the fracture's plane, its fan unfolded") {
  // The centre off-centre in the plane and 1e-3 off it (as a TolDist snap leaves it).
  Fan f = hex_fan(0.6, 0.3, 1e-3);
  TwoScaleState& s = f.state;
  const auto g = gammas(s);
  QualityMesh m(s, g, 0.5);
  REQUIRE(m.vertex(m.vertex_of(0)).mobility == quality::Mobility::Sliding);
  CHECK(m.vertex(m.vertex_of(1)).mobility == quality::Mobility::Fixed);  // on the surface's border
  Scratch scratch;
  const double before = worst(m);
  REQUIRE(quality::move_node(m, 0, scratch) == Outcome::Accepted);
  CHECK(all_positive(m));
  CHECK(worst(m) > before);
  const Point3 p = s.mesh.nodes[0];
  // On the plane up to the rounding of one coordinate (kernel/plane_lift.h): its lift
  // coordinate is the plane's exact value there, rounded, so lifting it again changes nothing.
  const auto& poly = s.fractures[0].polygon;
  CHECK(kernel::lift_onto_plane(poly.plane(), poly.projection_axis(), p) == p);
  CHECK(std::abs(kernel::dot_inexact(kernel::sub_inexact(p, poly.plane().a()), f.n)) < 1e-15);
  // The fan keeps its orientation in the plane: every fan triangle's normal still agrees with n.
  for (const Tri& t : s.surfaces[0].triangles) {
    const Point3 nt = kernel::cross_inexact(kernel::sub_inexact(s.mesh.nodes[t[1]], s.mesh.nodes[t[0]]),
                                            kernel::sub_inexact(s.mesh.nodes[t[2]], s.mesh.nodes[t[0]]));
    CHECK(kernel::dot_inexact(nt, f.n) > 0);
  }
}

TEST_CASE("a node on two fractures, or on the border of one, does not move") {
  Fan f = hex_fan(0.6, 0.3, 0);
  // A second fracture through the centre: the centre is on two constraints.
  add_fracture(f.state, {{0, 7, 1}}, {{-9, -9, -9}, {9, -9, -9}, {0, 9, 9}});
  const auto g = gammas(f.state);
  QualityMesh m(f.state, g, 0.5);
  CHECK(m.vertex(m.vertex_of(0)).mobility == quality::Mobility::Fixed);
  Scratch scratch;
  CHECK(quality::move_node(m, 0, scratch) == Outcome::NotApplicable);
}

TEST_CASE("the long interior edge of three needles is split, its new node placed") {
  // h = 1.2: the three tetrahedra around d-e have gamma 0.27; cut at the midpoint of d-e
  // (the triangle's centroid) the six halves have 0.44.
  auto s = hand_state(bipyramid(1.2), {{0, 1, 3, 4}, {1, 2, 3, 4}, {2, 0, 3, 4}});
  const auto g = gammas(s);
  QualityMesh m(s, g, 0.3);  // all three below it, none of the six
  Scratch scratch;
  REQUIRE(quality::split_edge(m, 0, slot(s, 0, 3), slot(s, 0, 4), scratch) == Outcome::Accepted);
  CHECK(alive(m) == 6);
  CHECK(all_positive(m));
  CHECK(worst(m) > 0.43);
  REQUIRE(s.mesh.nodes.size() == 6);
  CHECK(m.vertex(m.vertex_of(5)).mobility == quality::Mobility::Free);
  // The new node is inside the bipyramid (strictly above every face, seen from inside).
  const Point3& p = s.mesh.nodes[5];
  CHECK(std::abs(p.z) < 1.2);
  m.write_back(s);
  CHECK(s.tets.size() == 6);
}

TEST_CASE("an edge of a constrained triangle is not split, nor one between coarse elements") {
  auto s = hand_state(bipyramid(1.2), {{0, 1, 3, 4}, {1, 2, 3, 4}, {2, 0, 3, 4}});
  add_fracture(s, {{0, 3, 4}}, {{0, 0, -5}, {0.5, std::sqrt(3.0) / 6, -5}, {0.5, std::sqrt(3.0) / 6, 5}, {0, 0, 5}});
  auto g = gammas(s);
  {
    QualityMesh m(s, g, 0.5);
    Scratch scratch;
    CHECK(quality::split_edge(m, 0, slot(s, 0, 3), slot(s, 0, 4), scratch) == Outcome::NotApplicable);
  }
  s = hand_state(bipyramid(1.2), {{0, 1, 3, 4}, {1, 2, 3, 4}, {2, 0, 3, 4}});
  s.tet_coarse = {0, 0, 1};
  g = gammas(s);
  QualityMesh m(s, g, 0.5);
  Scratch scratch;
  CHECK(quality::split_edge(m, 0, slot(s, 0, 3), slot(s, 0, 4), scratch) == Outcome::NotApplicable);
  std::size_t ring = 0;
  CHECK(quality::remove_edge(m, 0, slot(s, 0, 3), slot(s, 0, 4), scratch, ring) == Outcome::NotApplicable);
}

// The whole pipeline with the pass on and off: both valid by the two-scale check (with the
// coarse mesh: every fine vertex inside its coarse element, fine volumes per coarse id equal
// to the coarse volumes), the same constrained triangles, the same volume per coarse element,
// and gamma min no lower with the pass.
namespace {

io::Mesh box(io::CellType type, std::array<int, 3> cells, Point3 lo, Point3 hi) {
  io::BoxSpec spec;
  spec.min = lo;
  spec.max = hi;
  spec.cells = cells;
  spec.type = type;
  return io::generate_box(spec);
}

// Sorted node triples of the 2D cells, by physical tag.
std::map<int, std::vector<std::array<std::int64_t, 3>>> triangles_by_group(const Mesh& m) {
  std::map<int, std::vector<std::array<std::int64_t, 3>>> out;
  for (std::size_t c = 0; c < m.cell_count(); ++c) {
    if (m.cell_types[c] != CellType::Triangle) continue;
    const auto n = m.cell(c);
    std::array<std::int64_t, 3> t{n[0], n[1], n[2]};
    std::sort(t.begin(), t.end());
    out[m.cell_physical[c]].push_back(t);
  }
  for (auto& [tag, v] : out) std::sort(v.begin(), v.end());
  return out;
}

// The fine volume of each coarse element.
std::vector<double> volume_per_coarse(const Mesh& m, std::size_t coarse_count) {
  std::vector<double> v(coarse_count, 0);
  for (std::size_t c = 0; c < m.cell_count(); ++c) {
    if (m.cell_types[c] != CellType::Tetrahedron) continue;
    const auto n = m.cell(c);
    v[std::size_t(m.cell_coarse_id[c])] +=
        kernel::tetrahedron_volume_inexact(m.nodes[n[0]], m.nodes[n[1]], m.nodes[n[2]], m.nodes[n[3]]);
  }
  return v;
}

struct PassRun {
  TwoScaleResult off, on;
};

PassRun run_both(const io::Mesh& coarse, const io::FractureList& list, Parameters p) {
  PassRun r;
  p.optimize = false;
  r.off = build_two_scale_mesh(coarse, list, p);
  p.optimize = true;
  r.on = build_two_scale_mesh(coarse, list, p);
  return r;
}

void check_pass(const io::Mesh& coarse, const io::FractureList& list, const PassRun& r, double tol_dist,
                double tol_angle) {
  io::TwoScaleCheckOptions o;
  o.coarse = &coarse;
  o.fractures = &list;
  o.tol_dist = tol_dist;
  o.tol_angle = tol_angle;
  // The fidelity clauses (partial surfaces, hole rims, contacts without a group) judge the
  // insertion, which the pass does not change: they must agree with and without it, and
  // every other clause must pass. Near-degenerate tetrahedra must not be added by the pass.
  std::size_t fidelity[2] = {0, 0}, degenerate[2] = {0, 0};
  for (const TwoScaleResult* x : {&r.off, &r.on}) {
    const auto report = io::check_two_scale_mesh(x->mesh, o);
    INFO((x == &r.on ? "pass on: " : "pass off: ") << io::format_report(report));
    io::TwoScaleCheckReport rest = report;
    const int k = x == &r.on;
    for (auto& f : rest.fractures) {
      fidelity[k] += f.partial + f.hole_rim_edges;
      f.partial = false;
      f.hole_rim_edges = 0;
    }
    fidelity[k] += rest.missing_intersections;
    degenerate[k] = rest.degenerate_tetrahedra;
    rest.missing_intersections = rest.degenerate_tetrahedra = 0;
    CHECK(rest.ok());
  }
  CHECK(fidelity[1] == fidelity[0]);
  CHECK(degenerate[1] <= degenerate[0]);
  const TwoScaleStats& s = r.on.stats;
  CHECK(s.optimized);
  CHECK_FALSE(r.off.stats.optimized);
  // The pass' "before" is the mesh without it.
  CHECK(s.gamma_min_before == r.off.stats.gamma_min);
  CHECK(s.gamma_min_after >= s.gamma_min_before);
  CHECK(s.gamma_min_after == s.gamma_min);  // what measure_quality finds on the written mesh
  CHECK(s.below_0_1_after <= s.below_0_1_before);
  // Constrained triangles unchanged: every 2D group has the same triangles (node ids of the
  // skeleton, which the pass never renumbers).
  CHECK(triangles_by_group(r.on.mesh) == triangles_by_group(r.off.mesh));
  // Each coarse element keeps its volume (its tetrahedra still tile it).
  const auto v_off = volume_per_coarse(r.off.mesh, s.coarse_elements);
  const auto v_on = volume_per_coarse(r.on.mesh, s.coarse_elements);
  for (std::size_t c = 0; c < v_off.size(); ++c) CHECK(v_on[c] == Approx(v_off[c]).epsilon(1e-9));
}

io::FractureList berre_list(const std::string& csv) {
  return io::read_fractures(std::string(DFNKIT_TEST_DATA) + "/berre2021/csv/" + csv);
}

}  // namespace

TEST_CASE("Berre case 3 in a prism box at the thesis' tolerances, pass on and off") {
  const io::Mesh coarse = box(io::CellType::Prism, {5, 11, 5}, {0, 0, 0}, {1, 2.25, 1});
  const auto list = berre_list("case3.csv");
  Parameters p;
  p.tol_dist = 0.0022;
  p.tol_angle = 0.012;
  const auto r = run_both(coarse, list, p);
  check_pass(coarse, list, r, p.tol_dist, p.tol_angle);
  CHECK(r.on.stats.gamma_min_after > r.on.stats.gamma_min_before);  // this one it improves
}

TEST_CASE("Berre case 2 in a tetrahedral box, recovered, pass on and off") {
  const io::Mesh coarse = box(io::CellType::Tetrahedron, {3, 4, 5}, {0, 0, 0}, {1, 1, 1});
  const auto list = berre_list("case2.csv");
  Parameters p;
  p.tol_angle = 0;
  const auto r = run_both(coarse, list, p);
  check_pass(coarse, list, r, p.tol_dist, p.tol_angle);
}

TEST_CASE("Berre case 1 in a pyramid box, extended, pass on and off") {
  const io::Mesh coarse = box(io::CellType::Pyramid, {3, 2, 4}, {0, 0, 0}, {100, 100, 100});
  auto list = berre_list("case1.csv");
  for (auto& f : list.fractures) f.limit = io::FractureLimit::Extended;
  Parameters p;
  p.tol_angle = 0;
  const auto r = run_both(coarse, list, p);
  check_pass(coarse, list, r, p.tol_dist, p.tol_angle);
}

TEST_CASE("the pass off leaves the mesh as the volume stage made it") {
  const io::Mesh coarse = box(io::CellType::Hexahedron, {3, 3, 3}, {0, 0, 0}, {1, 1, 1});
  const auto list = berre_list("case2.csv");
  Parameters p;
  p.optimize = false;
  const auto a = build_two_scale_mesh(coarse, list, p);
  p.optimize_passes = 0;
  p.optimize = true;
  const auto b = build_two_scale_mesh(coarse, list, p);
  CHECK(a.mesh.nodes == b.mesh.nodes);
  CHECK(a.mesh.cell_nodes == b.mesh.cell_nodes);
  CHECK(b.stats.gamma_min_after == b.stats.gamma_min_before);
}


TEST_CASE("on random networks in random small boxes the pass keeps the mesh valid and never lowers gamma min") {
  rc::prop("valid, same constrained triangles, gamma min no lower", [] {
    const io::CellType types[4] = {io::CellType::Hexahedron, io::CellType::Tetrahedron, io::CellType::Prism,
                                   io::CellType::Pyramid};
    const io::CellType type = types[*rc::gen::inRange(0, 4)];
    const std::array<int, 3> cells{*rc::gen::inRange(1, 4), *rc::gen::inRange(1, 4), *rc::gen::inRange(1, 3)};
    const io::Mesh coarse = box(type, cells, {0, 0, 0}, {1, 1, 1});
    io::FractureList list;
    const int nf = *rc::gen::inRange(1, 5);
    for (int i = 0; i < nf; ++i) list.fractures.push_back(test::random_fracture(i));
    Parameters p;
    p.tol_angle = 0;  // as the pipeline's own property: TolDist snapping only
    PassRun r;
    try {
      r = run_both(coarse, list, p);
    } catch (const kernel::InputError&) {
      RC_DISCARD("refused by the insertion (the pipeline's own property covers it)");
    }
    io::TwoScaleCheckOptions o;
    o.coarse = &coarse;
    o.fractures = &list;
    o.tol_dist = p.tol_dist;
    o.tol_angle = 0;
    const auto report = io::check_two_scale_mesh(r.on.mesh, o);
    if (!report.ok()) RC_FAIL(io::format_report(report));
    RC_ASSERT(r.on.stats.gamma_min_after >= r.on.stats.gamma_min_before);
    RC_ASSERT(r.on.stats.gamma_min_before == r.off.stats.gamma_min);
    RC_ASSERT(triangles_by_group(r.on.mesh) == triangles_by_group(r.off.mesh));
  });
}
