// The spatial index over the skeleton (mesher/src/skeleton_index.h): its queries against
// brute force over the whole skeleton, on coarse boxes of every cell type, after fracture
// insertion (incremental updates) and after a rollback.
#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include <algorithm>
#include <random>

#include "dfnkit/io/box.h"
#include "dfnkit/mesher/fracture_insertion.h"
#include "insertion_steps.h"
#include "skeleton_index.h"

using namespace dfn;
using namespace dfn::mesher;

using detail::SkeletonIndex;
using kernel::Point3;

namespace {

SkeletonMesh box_skeleton(io::CellType type, int nx, int ny, int nz, Point3 hi = {1, 1, 1}) {
  io::BoxSpec spec;
  spec.min = {0, 0, 0};
  spec.max = hi;
  spec.cells = {nx, ny, nz};
  spec.type = type;
  return SkeletonMesh::from_coarse_mesh(io::generate_box(spec));
}

// Does the plane meet the closed box? Exactly: not all 8 corners strictly on one side.
bool plane_meets(const kernel::PlaneClassifier& plane, const detail::Box& b) {
  bool above = false, below = false;
  for (int c = 0; c < 8; ++c) {
    const Point3 p{(c & 1) ? b.hi.x : b.lo.x, (c & 2) ? b.hi.y : b.lo.y, (c & 4) ? b.hi.z : b.lo.z};
    const kernel::Side s = plane.classify(p);
    if (s == kernel::Side::On) return true;
    (s == kernel::Side::Above ? above : below) = true;
  }
  return above && below;
}

std::vector<Index> brute_ribs(const SkeletonMesh& m, const detail::Box& q) {
  std::vector<Index> out;
  for (Index r = 0; r < Index(m.rib_count()); ++r)
    if (detail::rib_box(m, r).meets(q)) out.push_back(r);
  return out;
}

std::vector<Index> brute_faces(const SkeletonMesh& m, const detail::Box& q) {
  std::vector<Index> out;
  for (Index g = 0; g < Index(m.face_count()); ++g)
    if (detail::face_box(m, g).meets(q)) out.push_back(g);
  return out;
}

bool includes(const std::vector<Index>& big, const std::vector<Index>& small) {
  return std::includes(big.begin(), big.end(), small.begin(), small.end());
}

bool sorted_unique(const std::vector<Index>& v) { return std::adjacent_find(v.begin(), v.end(), std::greater_equal<>()) == v.end(); }

// Every query of the index against brute force, for one box, one point and one plane.
void check_queries(const SkeletonMesh& m, SkeletonIndex& idx, const detail::Box& q, const Point3& p,
                   const kernel::PlaneClassifier& plane) {
  std::vector<Index> got;
  idx.ribs_meeting(m, q, got);
  CHECK(got == brute_ribs(m, q));
  idx.faces_meeting(m, q, got);
  CHECK(got == brute_faces(m, q));
  // Polyhedra: every alive one whose youngest shell's box holds p is listed.
  idx.polyhedra_at(p, got);
  REQUIRE(sorted_unique(got));
  for (Index k = 0; k < Index(m.polyhedron_count()); ++k)
    if (m.polyhedron(k).alive && detail::shell_box(m, k).contains(p))
      CHECK(std::binary_search(got.begin(), got.end(), k));
  for (Index k : got) CHECK(k < Index(m.polyhedron_count()));
  // Plane: every rib, and every quadrilateral that may alternate, whose box the plane meets.
  idx.ribs_near_plane(plane, got);
  REQUIRE(sorted_unique(got));
  std::vector<Index> want;
  for (Index r = 0; r < Index(m.rib_count()); ++r)
    if (plane_meets(plane, detail::rib_box(m, r))) want.push_back(r);
  CHECK(includes(got, want));
  for (Index r : got) CHECK(r < Index(m.rib_count()));
  // Near the plane within the box: every rib inside the box that meets the plane (its
  // crossing point is in the box), and every face that does.
  idx.ribs_meeting(m, q, plane, 0, got);
  for (Index r = 0; r < Index(m.rib_count()); ++r) {
    const detail::Box rb = detail::rib_box(m, r);
    if (q.contains(rb) && plane_meets(plane, rb)) {
      const kernel::Side s0 = plane.classify(m.node(m.rib(r).nodes[0])), s1 = plane.classify(m.node(m.rib(r).nodes[1]));
      if (s0 != s1 || s0 == kernel::Side::On) CHECK(std::binary_search(got.begin(), got.end(), r));
    }
  }
  idx.faces_meeting(m, q, plane, 0, got);
  for (Index g = 0; g < Index(m.face_count()); ++g) {
    const Face& fc = m.face(g);
    bool inside = true, above = false, below = false;
    for (int k = 0; k < fc.corner_count(); ++k) {
      inside = inside && q.contains(m.node(fc.nodes[k]));
      const kernel::Side sd = plane.classify(m.node(fc.nodes[k]));
      above = above || sd != kernel::Side::Below;
      below = below || sd != kernel::Side::Above;
    }
    if (inside && above && below) CHECK(std::binary_search(got.begin(), got.end(), g));
  }
  idx.quads_near_plane(plane, got);
  want.clear();
  for (Index g = 0; g < Index(m.face_count()); ++g)
    if (detail::quad_may_alternate(m, g) && plane_meets(plane, detail::face_box(m, g))) want.push_back(g);
  CHECK(includes(got, want));
}

detail::Box random_box(std::mt19937& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  detail::Box b = detail::Box::around({u(rng), u(rng), u(rng)});
  b.add(Point3{u(rng), u(rng), u(rng)});
  return b;
}

kernel::PlaneClassifier random_plane(std::mt19937& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  return kernel::PlaneClassifier({u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)});
}

Fracture random_fracture(std::mt19937& rng, int index, FractureLimit limit) {
  std::uniform_real_distribution<double> u(0.05, 0.95), r(0.1, 0.45), a(0, 6.283185307179586);
  const Point3 c{u(rng), u(rng), u(rng)};
  // Two orthonormal directions from a random normal.
  Point3 n{a(rng) - 3, a(rng) - 3, a(rng) - 3};
  const double len = std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
  n = {n.x / len, n.y / len, n.z / len};
  Point3 e = std::abs(n.x) < 0.9 ? Point3{1, 0, 0} : Point3{0, 1, 0};
  Point3 v1 = kernel::cross_inexact(n, e);
  const double l1 = kernel::norm_inexact(v1);
  v1 = {v1.x / l1, v1.y / l1, v1.z / l1};
  const Point3 v2 = kernel::cross_inexact(n, v1);
  const double rad = r(rng), t0 = a(rng);
  std::vector<Point3> corners;
  for (int k = 0; k < 5; ++k) {
    const double t = t0 + k * 6.283185307179586 / 5;
    corners.push_back({c.x + rad * (std::cos(t) * v1.x + std::sin(t) * v2.x),
                       c.y + rad * (std::cos(t) * v1.y + std::sin(t) * v2.y),
                       c.z + rad * (std::cos(t) * v1.z + std::sin(t) * v2.z)});
  }
  Fracture f{kernel::FracturePolygon(corners)};
  f.index = index;
  f.limit = limit;
  return f;
}

}  // namespace

TEST_CASE("quad_may_alternate: only exactly planar, strictly convex quadrilaterals are safe") {
  SkeletonMesh sk = box_skeleton(io::CellType::Hexahedron, 1, 1, 1);
  // Every face of a unit cube is a planar square.
  for (Index g = 0; g < Index(sk.face_count()); ++g) CHECK_FALSE(detail::quad_may_alternate(sk, g));
  // A twisted quadrilateral, and a planar arrowhead (corner 3 inside triangle 0 1 2): both can
  // alternate. The arrowhead's corners 0, 2 and 1, 3 are separated by a line parallel to 0-2.
  const Index a = sk.add_node({0, 0, 0.5}), b = sk.add_node({1, 0, 0.5}), c = sk.add_node({1, 1, 0.5 + 1e-12}),
              d = sk.add_node({0, 1, 0.5});
  const Index e = sk.add_node({0.2, 0.2, 0.25}), f = sk.add_node({0.8, 0.2, 0.25}), g = sk.add_node({0.5, 0.9, 0.25}),
              h = sk.add_node({0.5, 0.4, 0.25});
  FaceChild twisted, arrow, square;
  twisted.count = arrow.count = square.count = 4;
  twisted.nodes = {a, b, c, d};
  arrow.nodes = {e, f, g, h};
  square.nodes = {a, b, sk.add_node({1, 1, 0.5}), d};
  const Index none[4] = {kNone, kNone, kNone, kNone};
  const Index gt = sk.add_face(twisted, none), ga = sk.add_face(arrow, none), gs = sk.add_face(square, none);
  CHECK(detail::quad_may_alternate(sk, gt));
  CHECK(detail::quad_may_alternate(sk, ga));
  CHECK_FALSE(detail::quad_may_alternate(sk, gs));
  // The arrowhead does alternate: a vertical plane parallel to its diagonal 0-2, moved a
  // little toward the notch, has corners 0 and 2 on one side and 1 and 3 on the other.
  const double y0 = 0.2 - 0.05 / 0.3;
  const kernel::PlaneClassifier plane({0.2, y0, 0}, {0.5, y0 + 0.7, 0}, {0.2, y0, 1});
  const auto side = [&](Index n) { return plane.classify(sk.node(n)); };
  CHECK(side(e) == side(g));
  CHECK(side(f) == side(h));
  CHECK(side(e) != side(f));
}

TEST_CASE("skeleton index: queries equal brute force on coarse boxes of every cell type") {
  std::mt19937 rng(7);
  for (io::CellType type : {io::CellType::Hexahedron, io::CellType::Tetrahedron, io::CellType::Prism,
                            io::CellType::Pyramid}) {
    INFO(int(type));
    const SkeletonMesh sk = box_skeleton(type, 3, 4, 2, {1, 2.5, 0.5});
    for (double cells : {0.1, 1.0, 8.0}) {
      SkeletonIndex idx(sk, cells);
      for (int i = 0; i < 30; ++i)
        check_queries(sk, idx, random_box(rng, -0.2, 2.7), {0.37 * (i % 3), 0.11 * i, 0.013 * i},
                      random_plane(rng, -1, 3));
      // Planes along the grid's own walls and cells (axis-aligned, through nodes).
      check_queries(sk, idx, detail::Box::around({0.5, 0.5, 0.25}), {1.0 / 3, 1.25, 0.25},
                    kernel::PlaneClassifier({0, 0, 0.25}, {1, 0, 0.25}, {0, 1, 0.25}));
      check_queries(sk, idx, detail::Box::around({1, 2.5, 0.5}), {1, 2.5, 0.5},
                    kernel::PlaneClassifier({1.0 / 3, 0, 0}, {1.0 / 3, 1, 0}, {1.0 / 3, 0, 1}));
    }
  }
}

TEST_CASE("skeleton index: random boxes, points and planes (RapidCheck)") {
  const SkeletonMesh sk = box_skeleton(io::CellType::Prism, 4, 3, 5);
  SkeletonIndex idx(sk, 2);
  rc::prop("every query agrees with brute force", [&] {
    auto coord = [] { return double(*rc::gen::inRange(-300, 1300)) / 1000.0; };
    detail::Box b = detail::Box::around({coord(), coord(), coord()});
    b.add(Point3{coord(), coord(), coord()});
    const Point3 p{coord(), coord(), coord()}, a{coord(), coord(), coord()}, c{coord(), coord(), coord()},
        d{coord(), coord(), coord()};
    const Point3 ac = kernel::sub_inexact(c, a), ad = kernel::sub_inexact(d, a);
    RC_PRE(kernel::norm_inexact(kernel::cross_inexact(ac, ad)) > 0);
    RC_PRE(!(a == c) && !(a == d) && !(c == d));
    std::vector<Index> got;
    idx.ribs_meeting(sk, b, got);
    RC_ASSERT(got == brute_ribs(sk, b));
    idx.faces_meeting(sk, b, got);
    RC_ASSERT(got == brute_faces(sk, b));
    const kernel::PlaneClassifier plane(a, c, d);
    idx.ribs_near_plane(plane, got);
    for (Index r = 0; r < Index(sk.rib_count()); ++r)
      if (plane_meets(plane, detail::rib_box(sk, r))) RC_ASSERT(std::binary_search(got.begin(), got.end(), r));
    idx.polyhedra_at(p, got);
    for (Index k = 0; k < Index(sk.polyhedron_count()); ++k)
      if (detail::shell_box(sk, k).contains(p)) RC_ASSERT(std::binary_search(got.begin(), got.end(), k));
  });
}

TEST_CASE("skeleton index: kept up to date through insertion, and rolled back with the mesh") {
  std::mt19937 rng(11);
  SkeletonMesh sk = box_skeleton(io::CellType::Hexahedron, 4, 4, 4);
  InsertionWorkspace workspace(sk);
  SkeletonIndex& idx = workspace.state().index;
  int index = 0;
  for (FractureLimit limit : {FractureLimit::Recovered, FractureLimit::Extended, FractureLimit::Truncated}) {
    for (int i = 0; i < 4; ++i) {
      Fracture f = random_fracture(rng, ++index, limit);
      insert_fracture(sk, f, InsertionOptions{1e-3, 0.05}, workspace);
    }
    idx.update(sk);
    for (int i = 0; i < 10; ++i)
      check_queries(sk, idx, random_box(rng, 0, 1), {0.1 * i, 0.05 * i, 0.9 - 0.08 * i}, random_plane(rng, 0, 1));
  }
  std::string why;
  REQUIRE(sk.is_valid(&why));
  // A transaction that adds ribs, faces and a node, rolled back: nothing of it stays listed,
  // and what is added afterwards (reusing the ids, elsewhere) is found.
  const std::size_t ribs = sk.rib_count(), faces = sk.face_count();
  sk.begin_transaction();
  idx.begin_transaction();
  FaceChild t;
  t.count = 3;
  t.nodes = {sk.add_node({0.01, 0.01, 0.01}), sk.add_node({0.02, 0.01, 0.01}), sk.add_node({0.01, 0.02, 0.01})};
  const Index none[3] = {kNone, kNone, kNone};
  sk.add_face(t, none);
  idx.update(sk);
  const detail::Box corner{{0, 0, 0}, {0.03, 0.03, 0.03}};
  std::vector<Index> got;
  idx.faces_meeting(sk, corner, got);
  CHECK(std::find(got.begin(), got.end(), Index(faces)) != got.end());
  sk.rollback();
  idx.rollback(sk);
  CHECK(sk.rib_count() == ribs);
  idx.faces_meeting(sk, corner, got);
  CHECK(got == brute_faces(sk, corner));
  t.nodes = {sk.add_node({0.97, 0.97, 0.97}), sk.add_node({0.98, 0.97, 0.97}), sk.add_node({0.97, 0.98, 0.97})};
  sk.add_face(t, none);
  idx.update(sk);
  check_queries(sk, idx, corner, {0.975, 0.975, 0.97}, kernel::PlaneClassifier({0, 0, 0.97}, {1, 0, 0.97}, {0, 1, 0.97}));
  check_queries(sk, idx, detail::Box{{0.9, 0.9, 0.9}, {1, 1, 1}}, {0.5, 0.5, 0.5}, random_plane(rng, 0, 1));
}

TEST_CASE("insertion: one workspace across fractures gives the mesh fresh workspaces give") {
  // The workspace keeps its index and scratch from one fracture to the next (with the
  // rollbacks of snapping's back-off in between); a workspace per fracture builds the index
  // from the mesh as it is. Both must make the same mesh.
  for (io::CellType type : {io::CellType::Hexahedron, io::CellType::Tetrahedron}) {
    std::mt19937 rng(23);
    std::vector<Fracture> fractures;
    for (int i = 0; i < 12; ++i)
      fractures.push_back(random_fracture(rng, i + 1, i % 3 == 0 ? FractureLimit::Extended : FractureLimit::Recovered));
    SkeletonMesh shared = box_skeleton(type, 3, 3, 3), fresh = box_skeleton(type, 3, 3, 3);
    InsertionWorkspace workspace(shared);
    for (const Fracture& spec : fractures) {
      Fracture a = spec, b = spec;
      insert_fracture(shared, a, InsertionOptions{2e-2, 0.1}, workspace);
      insert_fracture(fresh, b, InsertionOptions{2e-2, 0.1});
      CHECK(a.surface == b.surface);
      CHECK(a.snap_attempts == b.snap_attempts);
    }
    REQUIRE(shared.node_count() == fresh.node_count());
    CHECK(shared.nodes() == fresh.nodes());
    CHECK(shared.face_count() == fresh.face_count());
    CHECK(shared.polyhedron_count() == fresh.polyhedron_count());
  }
}
