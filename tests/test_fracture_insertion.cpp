// Fracture insertion into the skeleton mesh (thesis 3.2-3.3): cut ribs, snapping, split
// patterns, sub-polygons, incorporation, polyhedra split.
#include <catch2/catch.hpp>

#include <map>
#include <set>

#include "dfnkit/io/box.h"
#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/orient.h"
#include "dfnkit/mesher/fracture_insertion.h"
#include "support/skeleton_volume.h"
#include "dfnkit/mesher/small_fracture.h"

using namespace dfn;
using namespace dfn::mesher;
using kernel::Point3;

namespace {

SkeletonMesh box_skeleton(io::CellType type, int nx, int ny, int nz) {
  io::BoxSpec spec;
  spec.min = {0, 0, 0};
  spec.max = {1, 1, 1};
  spec.cells = {nx, ny, nz};
  spec.type = type;
  return SkeletonMesh::from_coarse_mesh(io::generate_box(spec));
}

void require_valid(const SkeletonMesh& sk) {
  std::string why;
  const bool ok = sk.is_valid(&why);
  INFO(why);
  REQUIRE(ok);
}

using test::shell_volume;

double surface_area(const SkeletonMesh& sk, const Fracture& f) {
  double a = 0;
  std::vector<Index> leaves;
  for (Index g : f.surface) sk.youngest_faces(g, leaves);
  for (Index g : leaves) {
    const Face& fc = sk.face(g);
    for (int k = 1; k + 1 < fc.corner_count(); ++k) {
      const Point3 u = kernel::sub_inexact(sk.node(fc.nodes[k]), sk.node(fc.nodes[0]));
      const Point3 w = kernel::sub_inexact(sk.node(fc.nodes[k + 1]), sk.node(fc.nodes[0]));
      a += 0.5 * kernel::norm_inexact(kernel::cross_inexact(u, w));
    }
  }
  return a;
}

Fracture square_at_z(int index, double z, double lo, double hi, FractureLimit limit) {
  Fracture f(kernel::FracturePolygon({{lo, lo, z}, {hi, lo, z}, {hi, hi, z}, {lo, hi, z}}));
  f.index = index;
  f.limit = limit;
  return f;
}

std::size_t alive(const SkeletonMesh& sk) {
  std::size_t n = 0;
  for (Index p = 0; p < Index(sk.polyhedron_count()); ++p) n += sk.polyhedron(p).alive;
  return n;
}

}  // namespace

TEST_CASE("split_face: every split pattern of a quadrilateral and a triangle tiles the face") {
  SkeletonMesh sk = box_skeleton(io::CellType::Hexahedron, 1, 1, 1);
  // Nodes on the unit square z = 0: corners 0..3 and a midpoint on each edge.
  std::vector<Index> c, mid;
  const Point3 corner[4] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  for (auto p : corner) c.push_back(sk.add_node(p));
  for (int k = 0; k < 4; ++k)
    mid.push_back(sk.add_node({(corner[k].x + corner[(k + 1) % 4].x) / 2, (corner[k].y + corner[(k + 1) % 4].y) / 2, 0}));
  auto area = [&](const std::vector<FaceChild>& ch) {
    double a = 0;
    for (const auto& f : ch)
      for (int k = 1; k + 1 < f.count; ++k) {
        const Point3 p = sk.node(f.nodes[0]), q = sk.node(f.nodes[k]), r = sk.node(f.nodes[k + 1]);
        a += 0.5 * ((q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x));  // signed: orientation kept
      }
    return a;
  };
  auto no_flat = [&](const std::vector<FaceChild>& ch) {
    for (const auto& f : ch)
      for (int k = 0; k < f.count; ++k)
        if (kernel::are_collinear(sk.node(f.nodes[k]), sk.node(f.nodes[(k + 1) % f.count]),
                                  sk.node(f.nodes[(k + 2) % f.count])))
          return false;
    return true;
  };
  for (int rot = 0; rot < 4; ++rot) {
    auto C = [&](int k) { return c[(k + rot) % 4]; };
    auto M = [&](int k) { return mid[(k + rot) % 4]; };
    INFO("rotation " << rot);
    // Pattern 1: opposite edges cut -> two quadrilaterals.
    auto p1 = split_face(sk, {C(0), M(0), C(1), C(2), M(2), C(3)}, {0, 1, 0, 0, 1, 0}, 1, 4);
    CHECK(p1.size() == 2);
    CHECK(p1[0].count == 4);
    CHECK(area(p1) == Approx(1));
    CHECK(no_flat(p1));
    // Pattern 2: adjacent edges cut -> a corner triangle and a pentagon (triangle + quad).
    auto p2 = split_face(sk, {C(0), M(0), C(1), M(1), C(2), C(3)}, {0, 1, 0, 1, 0, 0}, 1, 3);
    CHECK(p2.size() == 3);
    CHECK(area(p2) == Approx(1));
    CHECK(no_flat(p2));
    // Pattern 3: a corner and the opposite edge's point (snapped on one side).
    auto p3 = split_face(sk, {C(0), C(1), C(2), M(2), C(3)}, {0, 0, 0, 1, 0}, 0, 3);
    CHECK(area(p3) == Approx(1));
    CHECK(no_flat(p3));
    // Diagonal of a quadrilateral (both points snapped to opposite corners).
    auto p5 = split_face(sk, {C(0), C(1), C(2), C(3)}, {0, 0, 0, 0}, 0, 2);
    CHECK(p5.size() == 2);
    CHECK(p5[0].count == 3);
    CHECK(area(p5) == Approx(1));
    // Pattern 8: one edge split, no chord -> a fan of 3 triangles from the new node.
    auto p8 = split_face(sk, {C(0), M(0), C(1), C(2), C(3)}, {0, 1, 0, 0, 0}, -1, -1);
    CHECK(p8.size() == 3);
    CHECK(area(p8) == Approx(1));
    CHECK(no_flat(p8));
    for (const auto& f : p8) CHECK(std::find(f.nodes.begin(), f.nodes.begin() + 3, M(0)) != f.nodes.begin() + 3);
    // Two edges split and no chord (a face outside the cut shells).
    auto p9 = split_face(sk, {C(0), M(0), C(1), C(2), M(2), C(3)}, {0, 1, 0, 0, 1, 0}, -1, -1);
    CHECK(area(p9) == Approx(1));
    CHECK(no_flat(p9));
  }
  // Triangle (c0, c1, c3): pattern 4 (one point) and pattern 6 (two points).
  auto t4 = split_face(sk, {c[0], mid[0], c[1], c[3]}, {0, 1, 0, 0}, -1, -1);
  CHECK(t4.size() == 2);
  CHECK(area(t4) == Approx(0.5));
  const Index d = sk.add_node({0.5, 0.5, 0});  // midpoint of c1-c3
  auto t6 = split_face(sk, {c[0], mid[0], c[1], d, c[3]}, {0, 1, 0, 1, 0}, 1, 3);
  CHECK(area(t6) == Approx(0.5));
  CHECK(no_flat(t6));
  CHECK(t6.size() == 2);  // a triangle and a quadrilateral
}

TEST_CASE("a horizontal fracture through the lower layer of a 2x2x2 box") {
  for (auto limit : {FractureLimit::Extended, FractureLimit::Truncated}) {
    SkeletonMesh sk = box_skeleton(io::CellType::Hexahedron, 2, 2, 2);
    Fracture f = square_at_z(0, 0.3, -0.5, 1.5, limit);
    insert_fracture(sk, f, {});
    CHECK(f.straddling_ribs == 9);
    CHECK(f.in_bounds_ribs == 9);
    CHECK(f.cut_polyhedra == 4);
    CHECK(f.split_ribs == 9);
    CHECK(f.snapped_points == 0);
    CHECK(f.sub_polygons == 4);
    CHECK(f.new_triangles == 8);
    CHECK(f.incorporated_faces == 0);
    // 4 lateral faces of each lower cell, shared: 12 lateral faces in the lower layer.
    CHECK(f.refined_faces == 12);
    CHECK(alive(sk) == 12);
    CHECK(surface_area(sk, f) == Approx(1.0).epsilon(1e-14));
    // Volumes: 4 slabs 0.5 x 0.5 x 0.3 under the plane, 4 of height 0.2 above it, 4 upper cells.
    std::map<long, int> by_volume;
    double total = 0;
    for (Index p = 0; p < Index(sk.polyhedron_count()); ++p) {
      if (!sk.polyhedron(p).alive) continue;
      const double v = shell_volume(sk, p);
      total += v;
      CHECK(sk.polyhedron(p).convex);
      ++by_volume[std::lround(v * 1e6)];
    }
    CHECK(total == Approx(1.0).epsilon(1e-14));
    CHECK(by_volume == std::map<long, int>{{50000, 4}, {75000, 4}, {125000, 4}});
    require_valid(sk);
  }
}

TEST_CASE("a fracture on skeleton faces is incorporated, exactly or by snapping") {
  for (double z : {0.5, 0.5 + 1e-6, 0.5 - 1e-6}) {
    INFO("z = " << z);
    SkeletonMesh sk = box_skeleton(io::CellType::Hexahedron, 2, 2, 2);
    const std::size_t faces_before = sk.face_count();
    Fracture f = square_at_z(0, z, -0.5, 1.5, FractureLimit::Extended);
    insert_fracture(sk, f, InsertionOptions{1e-4});
    CHECK(f.split_ribs == 0);
    CHECK(f.new_triangles == 0);
    CHECK(f.incorporated_faces == 4);
    CHECK(sk.face_count() == faces_before);
    CHECK(alive(sk) == 8);
    for (Index g : f.surface) {
      const Face& fc = sk.face(g);
      for (int k = 0; k < 4; ++k) CHECK(sk.node(fc.nodes[k]).z == 0.5);
    }
    require_valid(sk);
  }
}

TEST_CASE("a small tolerance keeps a near-face fracture as its own surface") {
  SkeletonMesh sk = box_skeleton(io::CellType::Hexahedron, 2, 2, 2);
  Fracture f = square_at_z(0, 0.5 + 1e-6, -0.5, 1.5, FractureLimit::Extended);
  insert_fracture(sk, f, InsertionOptions{1e-9});
  CHECK(f.split_ribs == 9);
  CHECK(f.new_triangles == 8);
  CHECK(alive(sk) == 12);
  require_valid(sk);
}

TEST_CASE("truncated and extended limits of a fracture inside the box") {
  // The square [0.3, 0.7]^2 at z = 0.35 in a 4x4x4 box of cells 0.25 wide: it crosses the
  // vertical ribs at x, y in {0.5} only... and cuts cells (1..2, 1..2, 1).
  for (auto limit : {FractureLimit::Extended, FractureLimit::Truncated}) {
    SkeletonMesh sk = box_skeleton(io::CellType::Hexahedron, 4, 4, 4);
    Fracture f = square_at_z(0, 0.35, 0.3, 0.7, limit);
    insert_fracture(sk, f, {});
    CHECK(f.in_bounds_ribs == 1);  // only the rib at (0.5, 0.5)
    if (limit == FractureLimit::Extended) {
      CHECK(f.cut_polyhedra == 4);
      CHECK(surface_area(sk, f) == Approx(0.25).epsilon(1e-14));  // four whole cell sections
    } else {
      CHECK(f.cut_polyhedra == 0);  // no cell's section is covered by the square
      CHECK(f.surface.empty());
    }
    require_valid(sk);
  }
}

TEST_CASE("tilted triangle of the thesis' Table 4.1 in boxes of every cell type") {
  for (auto type : {io::CellType::Hexahedron, io::CellType::Tetrahedron, io::CellType::Prism, io::CellType::Pyramid}) {
    INFO(int(type));
    io::BoxSpec spec;
    spec.min = {-1, -1, -1};
    spec.max = {1, 1, 1};
    spec.cells = {4, 4, 4};
    spec.type = type;
    SkeletonMesh sk = SkeletonMesh::from_coarse_mesh(io::generate_box(spec));
    Fracture f(kernel::FracturePolygon({{1.05, 1.15, -1.2}, {-1.1, 1.05, 1.05}, {1.05, -1.2, 1.15}}));
    f.limit = FractureLimit::Extended;
    insert_fracture(sk, f, InsertionOptions{1e-4});
    CHECK(f.cut_polyhedra > 0);
    CHECK(f.new_triangles + f.incorporated_faces > 0);
    double total = 0;
    for (Index p = 0; p < Index(sk.polyhedron_count()); ++p)
      if (sk.polyhedron(p).alive) total += shell_volume(sk, p);
    CHECK(total == Approx(8.0).epsilon(1e-12));
    require_valid(sk);
  }
}

TEST_CASE("two crossing fractures and a third through existing nodes") {
  SkeletonMesh sk = box_skeleton(io::CellType::Hexahedron, 3, 3, 3);
  Fracture a = square_at_z(0, 0.4, -0.5, 1.5, FractureLimit::Extended);
  Fracture b(kernel::FracturePolygon({{0.45, -0.5, -0.5}, {0.45, 1.5, -0.5}, {0.45, 1.5, 1.5}, {0.45, -0.5, 1.5}}));
  b.index = 1;
  b.limit = FractureLimit::Extended;
  // Diagonal plane x = y passes through nodes and along ribs of the grid.
  Fracture c(kernel::FracturePolygon({{-0.5, -0.5, -0.5}, {1.5, 1.5, -0.5}, {1.5, 1.5, 1.5}, {-0.5, -0.5, 1.5}}));
  c.index = 2;
  c.limit = FractureLimit::Extended;
  insert_fracture(sk, a, {});
  require_valid(sk);
  insert_fracture(sk, b, {});
  require_valid(sk);
  insert_fracture(sk, c, {});
  require_valid(sk);
  CHECK(surface_area(sk, a) == Approx(1.0).epsilon(1e-12));
  CHECK(surface_area(sk, b) == Approx(1.0).epsilon(1e-12));
  CHECK(surface_area(sk, c) == Approx(std::sqrt(2.0)).epsilon(1e-12));
  double total = 0;
  for (Index p = 0; p < Index(sk.polyhedron_count()); ++p)
    if (sk.polyhedron(p).alive) total += shell_volume(sk, p);
  CHECK(total == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("a truncated fracture crossing no rib is left out with a warning") {
  // (Extended and recovered ones are meshed: see the small-fracture cases at the end.)
  SkeletonMesh sk = box_skeleton(io::CellType::Hexahedron, 2, 2, 2);
  const std::size_t nodes = sk.node_count(), faces = sk.face_count();
  Fracture f = square_at_z(3, 0.3, 0.1, 0.2, FractureLimit::Truncated);
  insert_fracture(sk, f, {});
  CHECK(f.surface.empty());
  CHECK(f.no_rib_crossing);
  CHECK(f.cut_polyhedra == 0);
  CHECK(sk.node_count() == nodes);
  CHECK(sk.face_count() == faces);
  CHECK(alive(sk) == 8);
  REQUIRE(f.warnings.size() == 1);
  CHECK_THAT(f.warnings[0], Catch::Contains("fracture 3") && Catch::Contains("crosses no rib") &&
                                Catch::Contains("truncated") && Catch::Contains("recovered or extended"));
  require_valid(sk);
}

TEST_CASE("recovered limits cut the extended surface back to the polygon") {
  // The square [0.3, 0.7]^2 at z = 0.35 in a 4x4x4 box: extended, it covers the four cell
  // sections [0.25, 0.75]^2 (area 0.25); recovered, exactly the square (area 0.16).
  SkeletonMesh sk = box_skeleton(io::CellType::Hexahedron, 4, 4, 4);
  Fracture f = square_at_z(0, 0.35, 0.3, 0.7, FractureLimit::Recovered);
  insert_fracture(sk, f, InsertionOptions{1e-9, 1e-9});
  CHECK(surface_area(sk, f) == Approx(0.16).epsilon(1e-12));
  std::vector<Index> leaves;
  for (Index g : f.surface) sk.youngest_faces(g, leaves);
  for (Index g : leaves)
    for (int k = 0; k < sk.face(g).corner_count(); ++k) {
      const Point3& p = sk.node(sk.face(g).nodes[k]);
      CHECK(p.x >= 0.3);
      CHECK(p.x <= 0.7);
      CHECK(p.y >= 0.3);
      CHECK(p.y <= 0.7);
    }
  require_valid(sk);
  // A tilted triangle: the recovered surface's area is the triangle's part inside the box.
  SkeletonMesh sk2 = box_skeleton(io::CellType::Hexahedron, 4, 4, 4);
  Fracture t(kernel::FracturePolygon({{0.2, 0.2, 0.3}, {0.8, 0.25, 0.4}, {0.3, 0.8, 0.7}}));
  t.limit = FractureLimit::Recovered;
  insert_fracture(sk2, t, InsertionOptions{1e-9, 1e-9});
  const Point3 u = kernel::sub_inexact({0.8, 0.25, 0.4}, {0.2, 0.2, 0.3});
  const Point3 w = kernel::sub_inexact({0.3, 0.8, 0.7}, {0.2, 0.2, 0.3});
  CHECK(surface_area(sk2, t) == Approx(0.5 * kernel::norm_inexact(kernel::cross_inexact(u, w))).epsilon(1e-12));
  require_valid(sk2);
}

TEST_CASE("TolAngle: no refined face keeps an angle below it at a new node, snapping propagates") {
  io::BoxSpec spec;
  spec.min = {-1, -1, -1};
  spec.max = {1, 1, 1};
  spec.cells = {4, 4, 4};
  // (The thesis' Table 4.1 triangle lies on x + y + z = 1, through grid nodes; tilted here.)
  const std::vector<Point3> tri{{1.05, 1.15, -1.2}, {-1.1, 1.05, 1.13}, {1.05, -1.2, 1.15}};
  bool snapped = false, kept = false;
  std::size_t splits_without = 0;
  for (double tol_angle : {0.0, 0.6, 0.8, 0.9, 0.95, 1.0, 1.04}) {
    INFO("TolAngle " << tol_angle);
    SkeletonMesh sk = SkeletonMesh::from_coarse_mesh(io::generate_box(spec));
    const std::size_t nodes_before = sk.node_count();
    const std::size_t faces_before = sk.face_count();
    Fracture f{kernel::FracturePolygon(tri)};
    f.limit = FractureLimit::Extended;
    insert_fracture(sk, f, InsertionOptions{1e-9, tol_angle});
    require_valid(sk);
    if (tol_angle == 0) {
      CHECK(f.angle_snaps == 0);
      splits_without = f.split_ribs;
    } else {
      CHECK(f.split_ribs + f.angle_snaps == splits_without);  // each snap removes one split
    }
    // Every youngest face made by the refinement (not the new surface) with a new node as a
    // corner has all its angles at least TolAngle (up to the rounding of the angle).
    std::size_t checked = 0;
    for (Index g = Index(faces_before); g < Index(sk.face_count()); ++g) {
      const Face& fc = sk.face(g);
      if (!fc.is_youngest() || fc.father == kNone) continue;
      bool has_new = false;
      for (int k = 0; k < fc.corner_count(); ++k) has_new |= std::size_t(fc.nodes[k]) >= nodes_before;
      if (!has_new) continue;
      ++checked;
      for (int k = 0; k < fc.corner_count(); ++k) {
        const Point3& p = sk.node(fc.nodes[k]);
        const Point3 u = kernel::sub_inexact(sk.node(fc.nodes[(k + fc.corner_count() - 1) % fc.corner_count()]), p);
        const Point3 w = kernel::sub_inexact(sk.node(fc.nodes[(k + 1) % fc.corner_count()]), p);
        const double angle = std::atan2(kernel::norm_inexact(kernel::cross_inexact(u, w)), kernel::dot_inexact(u, w));
        CHECK(angle >= tol_angle - 1e-12);
      }
    }
    snapped |= f.angle_snaps > 0;
    kept |= tol_angle > 0 && checked > 0;
  }
  CHECK(snapped);  // the large tolerances snap points
  CHECK(kept);     // and the smaller ones keep new nodes whose angles were checked
}

// --- thesis 3.3.2: revert, break down to tetrahedra, retry ------------------------------------

namespace {

double alive_volume(const SkeletonMesh& sk) {
  double v = 0;
  for (Index p = 0; p < Index(sk.polyhedron_count()); ++p)
    if (sk.polyhedron(p).alive) v += shell_volume(sk, p);
  return v;
}

// Largest distance of a surface node to the fracture's plane, and whether every surface
// face separates two different polyhedra.
double surface_distance(const SkeletonMesh& sk, const Fracture& f, bool& separates) {
  std::vector<Index> leaves;
  for (Index g : f.surface) sk.youngest_faces(g, leaves);
  const Point3 n = f.polygon.normal_inexact();
  const double len = kernel::norm_inexact(n);
  double worst = 0;
  separates = true;
  for (Index g : leaves) {
    const Face& fc = sk.face(g);
    separates &= fc.polyhedra[0] != fc.polyhedra[1];
    for (int k = 0; k < fc.corner_count(); ++k) {
      const Point3 d = kernel::sub_inexact(sk.node(fc.nodes[k]), f.polygon.corner(0));
      worst = std::max(worst, std::abs(kernel::dot_inexact(d, n)) / len);
    }
  }
  return worst;
}

bool any_left_out(const Fracture& f) {
  for (const auto& w : f.warnings)
    if (w.find("left out") != std::string::npos) return true;
  return false;
}

}  // namespace

TEST_CASE("a cut that snapping makes unmeshable: the snap is declined, no hole, with or without the retry") {
  // Found by a random search: with TolDist 0.1 the sub-polygon of one pyramid does not
  // project to a simple polygon. It used to be a hole without the retry of thesis 3.3.2 and
  // meshed in tetrahedra with it; now the attempt is rolled back and the snaps to blame are
  // declined, so neither leaves a hole and neither needs the retry.
  const std::vector<Point3> tri{{-0.06273821219957387, 0.8625963625187263, -0.41238315366649614},
                                {-0.5224697998465234, -0.4882184237180241, 0.818276966553163},
                                {1.1005538895406572, 0.5218268218183955, 1.1840827046332687}};
  double area[2] = {0, 0};
  for (int retry = 0; retry < 2; ++retry) {
    INFO("retry " << retry);
    SkeletonMesh sk = box_skeleton(io::CellType::Pyramid, 1, 1, 2);
    Fracture f{kernel::FracturePolygon(tri)};
    f.limit = FractureLimit::Extended;
    InsertionOptions o;
    o.tol_dist = 0.1;
    o.tol_angle = 0;
    o.min_dihedral = retry ? 0.0 : -1.0;
    insert_fracture(sk, f, o);
    require_valid(sk);
    CHECK(alive_volume(sk) == Approx(1.0).epsilon(1e-12));
    bool separates = false;
    CHECK(surface_distance(sk, f, separates) <= o.tol_dist);
    CHECK(separates);
    area[retry] = surface_area(sk, f);
    CHECK(f.snap_attempts >= 1);
    CHECK(f.declined_snaps >= 1);
    CHECK_FALSE(f.snapping_abandoned);
    CHECK_FALSE(any_left_out(f));
    CHECK(f.skipped_sub_polygons == 0);
  }
  CHECK(area[1] == Approx(area[0]));
}

TEST_CASE("thesis 3.3.2: MinDihedral breaks down the polyhedra whose cut is sharp, the surface stays") {
  // z = 0.45 + 0.2 x crosses the face z = 0.5 at 11.3 degrees.
  const std::vector<Point3> quad{{-1, -1, 0.25}, {2, -1, 0.85}, {2, 2, 0.85}, {-1, 2, 0.25}};
  double area[2] = {0, 0};
  std::size_t alive_count[2] = {0, 0};
  for (int sharp = 0; sharp < 2; ++sharp) {
    INFO("min_dihedral " << (sharp ? 0.3 : 0.0));
    SkeletonMesh sk = box_skeleton(io::CellType::Hexahedron, 2, 2, 2);
    Fracture f{kernel::FracturePolygon(quad)};
    f.limit = FractureLimit::Extended;
    InsertionOptions o;
    o.min_dihedral = sharp ? 0.3 : 0.0;
    insert_fracture(sk, f, o);
    require_valid(sk);
    CHECK(alive_volume(sk) == Approx(1.0).epsilon(1e-12));
    bool separates = false;
    CHECK(surface_distance(sk, f, separates) <= o.tol_dist);
    CHECK(separates);
    area[sharp] = surface_area(sk, f);
    alive_count[sharp] = alive(sk);
    if (sharp) {
      CHECK(f.retried_polyhedra > 0);
      CHECK(f.retried_for_angle == f.retried_polyhedra);
    } else {
      CHECK(f.retried_polyhedra == 0);
    }
  }
  CHECK(area[1] == Approx(area[0]).epsilon(1e-12));
  CHECK(alive_count[1] > alive_count[0]);  // tetrahedra replaced the sharp pieces
}

// --- fractures that cross no rib (thesis chapter 5, first limitation) -------------------------

namespace {

double total_volume(const SkeletonMesh& sk) {
  double total = 0;
  for (Index p = 0; p < Index(sk.polyhedron_count()); ++p)
    if (sk.polyhedron(p).alive) total += shell_volume(sk, p);
  return total;
}

double polygon_area(const std::vector<Point3>& c) {
  Point3 n{0, 0, 0};
  for (std::size_t k = 1; k + 1 < c.size(); ++k) {
    const Point3 w = kernel::cross_inexact(kernel::sub_inexact(c[k], c[0]), kernel::sub_inexact(c[k + 1], c[0]));
    n = {n.x + w.x, n.y + w.y, n.z + w.z};
  }
  return 0.5 * kernel::norm_inexact(n);
}

// Every node of the surface lies in the convex polygon `c` (projected along its normal's
// largest component, with slack `eps` for rounded cut points) and every surface face is
// youngest and has its two sides in different polyhedra.
void require_surface_in_polygon(const SkeletonMesh& sk, const Fracture& f, const std::vector<Point3>& c, double eps) {
  Point3 n{0, 0, 0};
  for (std::size_t k = 0; k < c.size(); ++k) {
    const Point3 &a = c[k], &b = c[(k + 1) % c.size()];
    n = {n.x + (a.y - b.y) * (a.z + b.z), n.y + (a.z - b.z) * (a.x + b.x), n.z + (a.x - b.x) * (a.y + b.y)};
  }
  const double ax = std::abs(n.x), ay = std::abs(n.y), az = std::abs(n.z);
  const int drop = ax >= ay && ax >= az ? 0 : (ay >= az ? 1 : 2);
  const double sign = n[drop] > 0 ? 1 : -1;
  const int u = (drop + 1) % 3, v = (drop + 2) % 3;
  std::vector<Index> leaves;
  for (Index g : f.surface) sk.youngest_faces(g, leaves);
  REQUIRE(!leaves.empty());
  for (Index g : leaves) {
    const Face& fc = sk.face(g);
    CHECK(fc.polyhedra[0] != fc.polyhedra[1]);
    for (int k = 0; k < fc.corner_count(); ++k) {
      const Point3& p = sk.node(fc.nodes[k]);
      for (std::size_t j = 0; j < c.size(); ++j) {
        const Point3 &a = c[j], &b = c[(j + 1) % c.size()];
        const double cr = (b[u] - a[u]) * (p[v] - a[v]) - (b[v] - a[v]) * (p[u] - a[u]);
        CHECK(sign * cr / std::hypot(b[u] - a[u], b[v] - a[v]) >= -eps);
      }
    }
  }
}

// The same, for a polygon counter-clockwise seen from +z (most of the cases here).
void require_surface_within(const SkeletonMesh& sk, const Fracture& f, const std::vector<Point3>& c, double eps) {
  require_surface_in_polygon(sk, f, c, eps);
}

Fracture polygon_fracture(int index, std::vector<Point3> c, FractureLimit limit) {
  Fracture f{kernel::FracturePolygon(std::move(c))};
  f.index = index;
  f.limit = limit;
  return f;
}

}  // namespace

TEST_CASE("locate_in_polyhedron: the convex test and ray parity agree, the cells tile the box") {
  for (auto type : {io::CellType::Hexahedron, io::CellType::Tetrahedron, io::CellType::Prism, io::CellType::Pyramid}) {
    INFO(int(type));
    SkeletonMesh sk = box_skeleton(type, 2, 2, 2);
    std::vector<Index> all;
    for (Index p = 0; p < Index(sk.polyhedron_count()); ++p) all.push_back(p);
    // Points on a grid of step 1/8 (on faces, ribs and nodes of the cells) and generic ones.
    std::vector<Point3> points;
    for (int i = 0; i <= 8; ++i)
      for (int j = 0; j <= 8; j += 2)
        for (int k = 0; k <= 8; k += 4) points.push_back({i / 8.0, j / 8.0, k / 8.0});
    std::uint64_t x = 12345;
    auto next = [&] {
      x = x * 6364136223846793005ull + 1442695040888963407ull;
      return double(x >> 11) / double(1ull << 53);
    };
    for (int n = 0; n < 300; ++n) points.push_back({next(), next(), next()});
    std::size_t inside = 0, boundary = 0;
    for (const Point3& q : points) {
      int in = 0, on = 0;
      for (Index p : all) {
        const auto a = locate_in_polyhedron(sk, p, q);
        const auto b = locate_in_polyhedron(sk, p, q, true);
        INFO("polyhedron " << p << " point " << q.x << ' ' << q.y << ' ' << q.z);
        REQUIRE(a == b);
        in += a == PointLocation::Inside;
        on += a == PointLocation::Boundary;
      }
      // Exactly one cell has q inside, or at least two have it on their boundary (at least
      // one on the domain's boundary).
      CHECK(((in == 1 && on == 0) || (in == 0 && on >= 1)));
      if (q.x > 0 && q.x < 1 && q.y > 0 && q.y < 1 && q.z > 0 && q.z < 1) CHECK((in == 1 || on >= 2));
      inside += in;
      boundary += on > 0;
      const auto found = polyhedra_containing(sk, all, q);
      CHECK(found.size() == std::size_t(in + on));
    }
    CHECK(inside > 200);   // most random points are inside a cell
    CHECK(boundary > 50);  // the grid points lie on faces, ribs or nodes
    for (Index p : all) CHECK(locate_in_polyhedron(sk, p, {1.5, 0.5, 0.5}, true) == PointLocation::Outside);
  }
}

TEST_CASE("a small triangle inside one hexahedron: extended takes the cell's section, recovered the triangle") {
  // Plane z = 0.15 + 0.1 x + 0.15 y; in cell [0, 0.5]^3 of a 2x2x2 box it crosses the four
  // vertical ribs at heights 0.15 to 0.275, and the triangle crosses no rib.
  const std::vector<Point3> tri{{0.1, 0.1, 0.175}, {0.4, 0.15, 0.2125}, {0.2, 0.4, 0.23}};
  const double section = 0.25 * std::sqrt(1 + 0.01 + 0.0225);
  for (auto limit : {FractureLimit::Extended, FractureLimit::Recovered}) {
    INFO(int(limit));
    SkeletonMesh sk = box_skeleton(io::CellType::Hexahedron, 2, 2, 2);
    Fracture f = polygon_fracture(7, tri, limit);
    insert_fracture(sk, f, InsertionOptions{1e-9, 1e-9});
    require_valid(sk);
    CHECK(f.no_rib_crossing);
    CHECK(f.in_bounds_ribs == 0);
    // The plane crosses 9 ribs, none of them near the triangle's box: the count is of the
    // straddling ribs the insertion tested (docs/mesher.md, "The spatial index").
    CHECK(f.straddling_ribs == 0);
    CHECK(f.cut_polyhedra == 1);
    CHECK(f.warnings.empty());
    CHECK(total_volume(sk) == Approx(1.0).epsilon(1e-13));
    if (limit == FractureLimit::Extended) {
      CHECK(f.split_ribs == 4);
      CHECK(alive(sk) == 9);
      CHECK(surface_area(sk, f) == Approx(section).epsilon(1e-12));
    } else {
      CHECK(surface_area(sk, f) == Approx(polygon_area(tri)).epsilon(1e-10));
      require_surface_within(sk, f, tri, 1e-12);
    }
  }
}

TEST_CASE("a small polygon across the face between two cells, crossing no rib") {
  // At z = 0.3, x in [0.4, 0.6], y in [0.1, 0.2]: its edges cross the face x = 0.5 between
  // cells (0, 0, 0) and (1, 0, 0), away from that face's ribs.
  const std::vector<Point3> quad{{0.4, 0.1, 0.3}, {0.6, 0.1, 0.3}, {0.6, 0.2, 0.3}, {0.4, 0.2, 0.3}};
  for (auto limit : {FractureLimit::Extended, FractureLimit::Recovered}) {
    INFO(int(limit));
    SkeletonMesh sk = box_skeleton(io::CellType::Hexahedron, 2, 2, 2);
    Fracture f = polygon_fracture(1, quad, limit);
    insert_fracture(sk, f, InsertionOptions{1e-9, 1e-9});
    require_valid(sk);
    CHECK(f.no_rib_crossing);
    CHECK(f.cut_polyhedra == 2);
    CHECK(f.warnings.empty());
    CHECK(total_volume(sk) == Approx(1.0).epsilon(1e-13));
    if (limit == FractureLimit::Extended) {
      CHECK(f.split_ribs == 6);
      CHECK(alive(sk) == 10);
      CHECK(surface_area(sk, f) == Approx(0.5).epsilon(1e-13));
    } else {
      CHECK(surface_area(sk, f) == Approx(0.02).epsilon(1e-10));
      require_surface_within(sk, f, quad, 1e-12);
    }
  }
}

TEST_CASE("a small polygon in the plane of a face, inside it: that face is incorporated") {
  // z = 0.5 is the face between the layers; nodes on the plane count as below, so the upper
  // cell's section is its bottom face. The polygon touches no face's interior elsewhere.
  const std::vector<Point3> quad{{0.1, 0.1, 0.5}, {0.2, 0.1, 0.5}, {0.2, 0.2, 0.5}, {0.1, 0.2, 0.5}};
  for (auto limit : {FractureLimit::Extended, FractureLimit::Recovered}) {
    INFO(int(limit));
    SkeletonMesh sk = box_skeleton(io::CellType::Hexahedron, 2, 2, 2);
    Fracture f = polygon_fracture(2, quad, limit);
    insert_fracture(sk, f, InsertionOptions{1e-9, 1e-9});
    require_valid(sk);
    CHECK(f.no_rib_crossing);
    CHECK(f.cut_polyhedra == 1);
    CHECK(f.snapped_points == 4);  // the upper cell's vertical ribs, at their lower ends
    CHECK(f.incorporated_faces == 1);
    CHECK(f.warnings.empty());
    CHECK(alive(sk) == 8);
    if (limit == FractureLimit::Extended) {
      CHECK(f.split_ribs == 0);
      CHECK(surface_area(sk, f) == Approx(0.25).epsilon(1e-13));
    } else {
      CHECK(surface_area(sk, f) == Approx(0.01).epsilon(1e-10));
      require_surface_within(sk, f, quad, 1e-12);
    }
  }
}

TEST_CASE("a small tilted triangle inside a tetrahedron, prism or pyramid cell") {
  for (auto type : {io::CellType::Tetrahedron, io::CellType::Prism, io::CellType::Pyramid}) {
    for (auto limit : {FractureLimit::Extended, FractureLimit::Recovered}) {
      INFO(int(type) << " limit " << int(limit));
      SkeletonMesh sk = box_skeleton(type, 2, 2, 2);
      const std::size_t alive_before = alive(sk);
      // Around the centroid of coarse element 3's corners, 1e-3 wide, tilted.
      const CoarseElement& ce = sk.coarse(3);
      const int corners = type == io::CellType::Tetrahedron ? 4 : type == io::CellType::Prism ? 6 : 5;
      Point3 c{0, 0, 0};
      for (int k = 0; k < corners; ++k) {
        const Point3& p = sk.node(ce.nodes[k]);
        c = {c.x + p.x / corners, c.y + p.y / corners, c.z + p.z / corners};
      }
      const std::vector<Point3> tri{{c.x - 1e-3, c.y - 5e-4, c.z - 2e-4},
                                    {c.x + 1e-3, c.y - 3e-4, c.z + 1e-4},
                                    {c.x + 1e-4, c.y + 1e-3, c.z + 3e-4}};
      Fracture f = polygon_fracture(5, tri, limit);
      insert_fracture(sk, f, InsertionOptions{1e-9, 1e-9});
      require_valid(sk);
      CHECK(f.no_rib_crossing);
      CHECK(f.cut_polyhedra == 1);
      CHECK(f.warnings.empty());
      CHECK(alive(sk) == alive_before + 1);
      CHECK(total_volume(sk) == Approx(1.0).epsilon(1e-13));
      const double area = surface_area(sk, f);
      if (limit == FractureLimit::Extended) CHECK(area > 10 * polygon_area(tri));
      else CHECK(area == Approx(polygon_area(tri)).epsilon(1e-8));
      // The surface lies in coarse element 3: both its sides are pieces of it.
      std::vector<Index> leaves;
      for (Index g : f.surface) sk.youngest_faces(g, leaves);
      for (Index g : leaves)
        for (Index p : sk.face(g).polyhedra) CHECK(sk.polyhedron(p).coarse == 3);
    }
  }
}

TEST_CASE("a fracture crossing no rib outside the mesh, or whose plane misses it, is left out") {
  for (double z : {0.3, 5.0}) {
    INFO("z = " << z);
    SkeletonMesh sk = box_skeleton(io::CellType::Hexahedron, 2, 2, 2);
    const std::size_t nodes = sk.node_count();
    Fracture f = polygon_fracture(4, {{2.0, 0.1, z}, {2.1, 0.1, z}, {2.05, 0.2, z}}, FractureLimit::Extended);
    insert_fracture(sk, f, {});
    CHECK(f.no_rib_crossing);
    CHECK(f.surface.empty());
    CHECK(sk.node_count() == nodes);
    CHECK(alive(sk) == 8);
    REQUIRE(f.warnings.size() == 1);
    CHECK_THAT(f.warnings[0], Catch::Contains("fracture 4") && Catch::Contains("outside"));
    require_valid(sk);
  }
}

TEST_CASE("two small fractures in one cell, the second in a piece the first made") {
  // a (z = 0.2) splits cell (0, 0, 0) in two; b (x = 0.2, above a) lies in the upper piece,
  // whose shell has a's refined faces, and crosses none of their ribs.
  SkeletonMesh sk = box_skeleton(io::CellType::Hexahedron, 2, 2, 2);
  Fracture a = polygon_fracture(0, {{0.1, 0.1, 0.2}, {0.4, 0.1, 0.2}, {0.25, 0.4, 0.2}}, FractureLimit::Recovered);
  Fracture b = polygon_fracture(1, {{0.2, 0.15, 0.25}, {0.2, 0.35, 0.25}, {0.2, 0.25, 0.45}}, FractureLimit::Recovered);
  insert_fracture(sk, a, InsertionOptions{1e-9, 1e-9});
  require_valid(sk);
  insert_fracture(sk, b, InsertionOptions{1e-9, 1e-9});
  require_valid(sk);
  CHECK(a.no_rib_crossing);
  CHECK(b.no_rib_crossing);
  CHECK(surface_area(sk, a) == Approx(0.3 * 0.3 / 2).epsilon(1e-10));
  CHECK(surface_area(sk, b) == Approx(0.2 * 0.2 / 2).epsilon(1e-10));
  CHECK(b.cut_polyhedra == 1);
  CHECK(total_volume(sk) == Approx(1.0).epsilon(1e-13));
}

namespace {

// Everything of the skeleton that insertion can change, in one comparable form.
struct SkeletonImage {
  std::vector<Point3> nodes;
  std::vector<std::array<Index, 6>> ribs;    // nodes, father, first child, split node, rolodex size
  std::vector<std::array<Index, 12>> faces;  // nodes, ribs, father, first child, polyhedra, children
  std::vector<std::array<Index, 4>> polyhedra;  // coarse, father, alive, shell size
  bool operator==(const SkeletonImage&) const = default;
};

SkeletonImage image(const SkeletonMesh& sk) {
  SkeletonImage im;
  im.nodes = sk.nodes();
  for (Index r = 0; r < Index(sk.rib_count()); ++r) {
    const Rib& rb = sk.rib(r);
    im.ribs.push_back({rb.nodes[0], rb.nodes[1], rb.father, rb.first_child, rb.split_node, sk.rolodex_size(r)});
  }
  for (Index f = 0; f < Index(sk.face_count()); ++f) {
    const Face& fc = sk.face(f);
    im.faces.push_back({fc.nodes[0], fc.nodes[1], fc.nodes[2], fc.nodes[3], fc.ribs[0], fc.ribs[1], fc.ribs[2], fc.ribs[3],
                        fc.father, fc.first_child, fc.polyhedra[0], fc.polyhedra[1]});
  }
  for (Index p = 0; p < Index(sk.polyhedron_count()); ++p) {
    const Polyhedron& ph = sk.polyhedron(p);
    im.polyhedra.push_back({ph.coarse, ph.father, ph.alive, Index(sk.shell(p).size())});
  }
  return im;
}

}  // namespace

// Splits youngest rib r at its midpoint and refines every face around it (the new node on
// its edge, no chord): the changes one intersection point makes.
void split_at_midpoint(SkeletonMesh& sk, Index r) {
  const Point3 a = sk.node(sk.rib(r).nodes[0]), b = sk.node(sk.rib(r).nodes[1]);
  std::vector<Index> faces;
  const Card first = sk.rib(r).first_card;
  Card c = first;
  do {
    faces.push_back(face_of_card(c));
    c = sk.next_card(c);
  } while (c != first);
  const Index n = sk.add_node({(a.x + b.x) / 2, (a.y + b.y) / 2, (a.z + b.z) / 2});
  sk.split_rib(r, n);
  for (Index g : faces) {
    const Face fc = sk.face(g);
    std::vector<Index> loop;
    std::vector<std::uint8_t> on_edge;
    for (int k = 0; k < fc.corner_count(); ++k) {
      loop.push_back(fc.nodes[k]);
      on_edge.push_back(0);
      if (fc.ribs[k] == r) {
        loop.push_back(n);
        on_edge.push_back(1);
      }
    }
    const auto children = split_face(sk, loop, on_edge, -1, -1);
    sk.refine_face(g, children);
  }
}

TEST_CASE("a rolled back transaction leaves the skeleton as it was, and the same changes then give the same") {
  for (auto type : {io::CellType::Hexahedron, io::CellType::Prism}) {
    INFO(int(type));
    SkeletonMesh sk = box_skeleton(type, 3, 2, 2);
    InsertionOptions o;
    o.tol_dist = 0.02;
    Fracture first = square_at_z(0, 0.37, -0.1, 1.1, FractureLimit::Extended);
    insert_fracture(sk, first, o);
    const SkeletonImage before = image(sk);
    SkeletonMesh twin = sk;
    // Ribs of the coarse mesh inside the box (several faces around each), then the surface's.
    const std::vector<Index> ribs{Index(sk.coarse_rib_count() / 2), Index(sk.coarse_rib_count() / 3),
                                  Index(sk.rib_count() - 1)};
    auto change = [&](SkeletonMesh& m) {
      for (Index r : ribs) {
        Index y = r;
        while (!m.rib(y).is_youngest()) y = m.rib(y).first_child;
        split_at_midpoint(m, y);
      }
      m.sort_all_rolodexes();
    };
    sk.begin_transaction();
    change(sk);
    REQUIRE(sk.node_count() == before.nodes.size() + ribs.size());
    sk.rollback();
    CHECK_FALSE(sk.in_transaction());
    require_valid(sk);
    CHECK(image(sk) == before);
    change(sk);
    change(twin);
    require_valid(sk);
    CHECK(image(sk) == image(twin));
  }
}

TEST_CASE("a fracture on the box's boundary face is meshed there, whichever way its plane faces") {
  // On x = 1 every node is on the plane or on one side of it. Counting On as below leaves
  // no rib to cut for one orientation of the plane; the insertion then counts On as above.
  const std::vector<Point3> tri{{1, 0.2, 0.2}, {1, 0.8, 0.2}, {1, 0.5, 0.8}};
  for (auto type : {io::CellType::Hexahedron, io::CellType::Tetrahedron, io::CellType::Prism, io::CellType::Pyramid})
    for (bool reversed : {false, true})
      for (auto limit : {FractureLimit::Extended, FractureLimit::Recovered}) {
        INFO("type " << int(type) << " reversed " << reversed << " limit " << int(limit));
        SkeletonMesh sk = box_skeleton(type, 2, 2, 2);
        std::vector<Point3> c = tri;
        if (reversed) std::reverse(c.begin(), c.end());
        Fracture f = polygon_fracture(3, c, limit);
        insert_fracture(sk, f, InsertionOptions{1e-9, 1e-9});
        require_valid(sk);
        CHECK(f.warnings.empty());
        CHECK(total_volume(sk) == Approx(1.0).epsilon(1e-13));
        if (limit == FractureLimit::Extended) {
          // The boundary faces it meets (four quadrilaterals, or the triangles of a subdivision).
          CHECK(surface_area(sk, f) > 0.5);
          CHECK(surface_area(sk, f) <= 1 + 1e-12);
        } else {
          CHECK(surface_area(sk, f) == Approx(0.18).epsilon(1e-10));
          require_surface_in_polygon(sk, f, c, 1e-12);
        }
      }
}

TEST_CASE("a fracture thin against the tolerances keeps its surface: the snaps that lose it are declined") {
  // Network 118 of `random_survey 1000 1`: a small pentagon in the plane of the faces
  // x = -1.1555 of a tetrahedral box, just under its top, crossing no rib. With these
  // tolerances every sub-polygon of its cut collapsed and the fracture had no surface.
  io::BoxSpec spec;
  spec.min = {-1.5404767364869856, -1.0550885615270569, 1.967058674798745};
  spec.max = {-0.7705392282277412, 0.013085571625240044, 3.209552655736565};
  spec.cells = {2, 4, 1};
  spec.type = io::CellType::Tetrahedron;
  SkeletonMesh sk = SkeletonMesh::from_coarse_mesh(io::generate_box(spec));
  const std::vector<Point3> pent{{-1.1555079823573635, -0.25732829007965313, 3.131326757928397},
                                 {-1.1555079823573635, -0.1998488621706174, 3.1422107973151108},
                                 {-1.1555079823573635, -0.20183478405240207, 3.1745950446246196},
                                 {-1.1555079823573635, -0.2624157337959605, 3.183681287261536},
                                 {-1.1555079823573635, -0.29851000963788704, 3.1461542255142767}};
  Fracture f = polygon_fracture(4, pent, FractureLimit::Recovered);
  insert_fracture(sk, f, InsertionOptions{0.019662981050758116, 0.11556824003543363});
  require_valid(sk);
  CHECK(f.snap_attempts >= 1);
  CHECK(f.skipped_sub_polygons == 0);
  CHECK(surface_area(sk, f) == Approx(polygon_area(pent)).epsilon(1e-9));
  require_surface_in_polygon(sk, f, pent, 1e-12);
}

TEST_CASE("a coplanar fracture takes the faces an earlier one left in its plane") {
  // a (recovered) splits cell (0, 0, 0) along a tilted plane; b, extended, lies in the same
  // plane: its section of the cell is made of a's faces and the faces recovery took off a.
  // Its points snap to a's nodes, and triangles over them would lie on those faces: the
  // region of the shell they bound is incorporated instead, at TolDist 0 too (where the
  // rounding floor snaps them). (In a tetrahedral box the same
  // pair still leaves a hole in a cell that a only touches on its shell: a loop through new
  // points and a's nodes, whose triangles leave the cell. Not solved yet.)
  auto on_plane = [](double x, double y) { return Point3{x, y, 0.2 + 0.1 * x + 0.05 * y}; };
  for (auto type : {io::CellType::Hexahedron, io::CellType::Prism})
    for (double tol : {1e-9, 0.0}) {
    INFO(int(type) << " tol " << tol);
    SkeletonMesh sk = box_skeleton(type, 2, 2, 2);
    Fracture a = polygon_fracture(0, {on_plane(0.1, 0.1), on_plane(0.4, 0.12), on_plane(0.3, 0.4)},
                                  FractureLimit::Recovered);
    Fracture b = polygon_fracture(1, {on_plane(0.15, 0.05), on_plane(0.45, 0.3), on_plane(0.05, 0.45)},
                                  FractureLimit::Extended);
    insert_fracture(sk, a, InsertionOptions{tol, tol});
    require_valid(sk);
    insert_fracture(sk, b, InsertionOptions{tol, tol});
    require_valid(sk);
    for (const auto& w : b.warnings) UNSCOPED_INFO(w);
    CHECK(b.warnings.empty());
    CHECK(b.skipped_sub_polygons == 0);
    CHECK(b.incorporated_faces > 0);
    // b's surface covers a's: every youngest face of a is one of b's.
    std::vector<Index> fa, fb;
    for (Index g : a.surface) sk.youngest_faces(g, fa);
    for (Index g : b.surface) sk.youngest_faces(g, fb);
    std::sort(fb.begin(), fb.end());
    for (Index g : fa) CHECK(std::binary_search(fb.begin(), fb.end(), g));
    CHECK(surface_area(sk, b) > surface_area(sk, a));
    CHECK(total_volume(sk) == Approx(1.0).epsilon(1e-13));
  }
}
