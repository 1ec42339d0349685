// The skeleton mesh: unique ribs and faces between coarse volumes, rolodexes, refinement and
// polyhedron assembly (thesis 3.1, Algorithm 3.1.1).
#include <catch2/catch.hpp>

#include <map>
#include <set>

#include "dfnkit/io/box.h"
#include "dfnkit/kernel/error.h"
#include "dfnkit/mesher/skeleton_mesh.h"
#include "support/skeleton_volume.h"

using namespace dfn;
using namespace dfn::mesher;

namespace {

io::Mesh box(io::CellType type, int nx, int ny, int nz) {
  io::BoxSpec spec;
  spec.min = {0, 0, 0};
  spec.max = {1, 1, 1};
  spec.cells = {nx, ny, nz};
  spec.type = type;
  return io::generate_box(spec);
}

void require_valid(const SkeletonMesh& sk) {
  std::string why;
  const bool ok = sk.is_valid(&why);
  INFO(why);
  REQUIRE(ok);
}

using test::shell_volume;

}  // namespace

TEST_CASE("one hexahedron: 12 ribs, 6 boundary faces, one convex polyhedron") {
  const SkeletonMesh sk = SkeletonMesh::from_coarse_mesh(box(io::CellType::Hexahedron, 1, 1, 1));
  CHECK(sk.rib_count() == 12);
  CHECK(sk.face_count() == 6);
  CHECK(sk.coarse_count() == 1);
  REQUIRE(sk.polyhedron_count() == 1);
  CHECK(sk.shell(0).size() == 6);
  for (Index f = 0; f < 6; ++f) {
    CHECK(sk.is_domain_boundary(f));
    CHECK_FALSE(sk.is_coarse_skeleton(f));
    CHECK(sk.face(f).boundary_physical >= 2);
  }
  for (Index r = 0; r < 12; ++r) CHECK(sk.rolodex_size(r) == 2);
  CHECK(shell_volume(sk, 0) == Approx(1.0).epsilon(1e-14));
  require_valid(sk);
}

TEST_CASE("hexahedral boxes: rib and face counts by formula, boundary groups matched") {
  const int nx = 3, ny = 2, nz = 4;
  const SkeletonMesh sk = SkeletonMesh::from_coarse_mesh(box(io::CellType::Hexahedron, nx, ny, nz));
  const std::size_t ribs = std::size_t(nx) * (ny + 1) * (nz + 1) + std::size_t(nx + 1) * ny * (nz + 1) +
                           std::size_t(nx + 1) * (ny + 1) * nz;
  const std::size_t faces = std::size_t(nx + 1) * ny * nz + std::size_t(nx) * (ny + 1) * nz +
                            std::size_t(nx) * ny * (nz + 1);
  const std::size_t boundary = 2 * std::size_t(nx * ny + ny * nz + nx * nz);
  CHECK(sk.rib_count() == ribs);
  CHECK(sk.face_count() == faces);
  CHECK(sk.coarse_rib_count() == ribs);
  CHECK(sk.coarse_face_count() == faces);
  std::size_t on_boundary = 0, skeleton = 0;
  std::map<int, int> per_group;
  for (Index f = 0; f < Index(sk.face_count()); ++f) {
    on_boundary += sk.is_domain_boundary(f);
    skeleton += sk.is_coarse_skeleton(f);
    if (sk.is_domain_boundary(f)) ++per_group[sk.face(f).boundary_physical];
    else CHECK(sk.face(f).boundary_physical == 0);
  }
  CHECK(on_boundary == boundary);
  CHECK(skeleton == faces - boundary);
  CHECK(sk.unmatched_surface_cells() == 0);
  // Tags 2..7 are xmin, xmax, ymin, ymax, zmin, zmax (box.h).
  CHECK(per_group[2] == ny * nz);
  CHECK(per_group[3] == ny * nz);
  CHECK(per_group[4] == nx * nz);
  CHECK(per_group[5] == nx * nz);
  CHECK(per_group[6] == nx * ny);
  CHECK(per_group[7] == nx * ny);
  double total = 0;
  for (Index p = 0; p < Index(sk.polyhedron_count()); ++p) total += shell_volume(sk, p);
  CHECK(total == Approx(1.0).epsilon(1e-12));
  require_valid(sk);
}

TEST_CASE("every box cell type: Euler characteristic of a ball, valid, volumes add up") {
  for (auto type : {io::CellType::Tetrahedron, io::CellType::Prism, io::CellType::Pyramid, io::CellType::Hexahedron}) {
    INFO(int(type));
    const io::Mesh m = box(type, 2, 3, 2);
    const SkeletonMesh sk = SkeletonMesh::from_coarse_mesh(m);
    // V - E + F - C = 1 for a cell complex of a ball; counts from the skeleton, nodes from
    // the mesh (every node is a corner).
    const long chi = long(m.node_count()) - long(sk.rib_count()) + long(sk.face_count()) - long(sk.coarse_count());
    CHECK(chi == 1);
    double total = 0;
    for (Index p = 0; p < Index(sk.polyhedron_count()); ++p) {
      const double v = shell_volume(sk, p);
      CHECK(v > 0);
      total += v;
    }
    CHECK(total == Approx(1.0).epsilon(1e-12));
    require_valid(sk);
  }
}

TEST_CASE("neighbours through sides of the centre hexahedron of a 3x3x3 box") {
  const SkeletonMesh sk = SkeletonMesh::from_coarse_mesh(box(io::CellType::Hexahedron, 3, 3, 3));
  const Index centre = 13;  // i + 3 (j + 3 k) with i = j = k = 1
  for (int s = 0; s < 8; ++s) CHECK(sk.coarse_neighbours(centre, s).size() == 7);
  for (int s = 8; s < 20; ++s) CHECK(sk.coarse_neighbours(centre, s).size() == 3);
  std::set<Index> through_faces;
  for (int s = 20; s < 26; ++s) {
    auto n = sk.coarse_neighbours(centre, s);
    REQUIRE(n.size() == 1);
    through_faces.insert(n[0]);
  }
  CHECK(through_faces == std::set<Index>{4, 10, 12, 14, 16, 22});
  CHECK(sk.coarse_neighbours(centre, 26).empty());
  // A corner cell touches 1 cell through its inner corner's opposite... its corner 0 is a box corner.
  CHECK(sk.coarse_neighbours(0, 0).empty());
  CHECK(sk.coarse_neighbours(0, 6).size() == 7);
}

TEST_CASE("rolodex of an interior rib holds its four faces in angular order") {
  SkeletonMesh sk = SkeletonMesh::from_coarse_mesh(box(io::CellType::Hexahedron, 2, 2, 2));
  // The rib at the box centre along z: between nodes (1,1,0) and (1,1,1) in grid units.
  Index centre_rib = kNone;
  for (Index r = 0; r < Index(sk.rib_count()); ++r) {
    const auto& a = sk.node(sk.rib(r).nodes[0]);
    const auto& b = sk.node(sk.rib(r).nodes[1]);
    if (a.x == 0.5 && b.x == 0.5 && a.y == 0.5 && b.y == 0.5 && std::min(a.z, b.z) == 0) centre_rib = r;
  }
  REQUIRE(centre_rib != kNone);
  REQUIRE(sk.rolodex_size(centre_rib) == 4);
  sk.sort_rolodex(centre_rib);
  // Going around: the four card points' azimuths about the rib increase by quarter turns.
  const auto& rb = sk.rib(centre_rib);
  const double sign = sk.node(rb.nodes[1]).z > sk.node(rb.nodes[0]).z ? 1 : -1;
  Card c = rb.first_card;
  std::vector<double> az;
  for (int i = 0; i < 4; ++i, c = sk.next_card(c)) {
    const auto& p = sk.card_point(c);
    az.push_back(std::atan2(sign * (p.y - 0.5), p.x - 0.5));
  }
  CHECK(c == rb.first_card);
  for (int i = 0; i < 4; ++i) {
    double d = az[(i + 1) % 4] - az[i];
    while (d < 0) d += 2 * M_PI;
    CHECK(d == Approx(M_PI / 2));
  }
  require_valid(sk);
}

TEST_CASE("reassembling a coarse cell's polyhedron reproduces its shell") {
  for (auto type : {io::CellType::Tetrahedron, io::CellType::Prism, io::CellType::Pyramid, io::CellType::Hexahedron}) {
    INFO(int(type));
    SkeletonMesh sk = SkeletonMesh::from_coarse_mesh(box(type, 2, 2, 1));
    const Index old = Index(sk.coarse_count()) / 2;
    const auto shell = sk.shell(old);
    std::set<OrientedFace> before(shell.begin(), shell.end());
    const Index p = sk.assemble_polyhedron(*before.begin(), old);
    const auto s2 = sk.shell(p);
    CHECK(std::set<OrientedFace>(s2.begin(), s2.end()) == before);
    CHECK(sk.polyhedron(p).convex);
    CHECK(sk.polyhedron(p).father == old);
    CHECK_FALSE(sk.polyhedron(old).alive);
    require_valid(sk);
  }
}

TEST_CASE("a hexahedron cut by a bent surface: two polyhedra, the upper one not convex") {
  SkeletonMesh sk = SkeletonMesh::from_coarse_mesh(box(io::CellType::Hexahedron, 1, 1, 1));
  // Vertical ribs (0,4) (1,5) (2,6) (3,7) of the unit cube; cut them at heights .5 .5 .3 .5.
  const double height[4] = {0.5, 0.5, 0.3, 0.5};
  Index cut[4];
  const CoarseElement& el = sk.coarse(0);
  const std::array<Index, 8> corner = el.nodes;
  for (int k = 0; k < 4; ++k) {
    const kernel::Point3& a = sk.node(corner[k]);
    cut[k] = sk.add_node({a.x, a.y, height[k]});
  }
  auto rib_between = [&](Index a, Index b) {
    for (Index r = 0; r < Index(sk.rib_count()); ++r)
      if (sk.rib(r).is_youngest() && ((sk.rib(r).nodes[0] == a && sk.rib(r).nodes[1] == b) ||
                                      (sk.rib(r).nodes[0] == b && sk.rib(r).nodes[1] == a)))
        return r;
    return kNone;
  };
  for (int k = 0; k < 4; ++k) sk.split_rib(rib_between(corner[k], corner[k + 4]), cut[k]);
  // Lateral faces: each splits into a lower and an upper quadrilateral (split pattern 1).
  const int lateral[4][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}};
  for (auto [i, j] : lateral) {
    Index f = kNone;
    for (Index g = 0; g < Index(sk.face_count()); ++g) {
      std::set<Index> ns(sk.face(g).nodes.begin(), sk.face(g).nodes.end());
      if (ns == std::set<Index>{corner[i], corner[j], corner[i + 4], corner[j + 4]}) f = g;
    }
    REQUIRE(f != kNone);
    // Keep the father's orientation: walk its corners and insert the cut nodes in order.
    const Face& fc = sk.face(f);
    std::vector<Index> loop;
    for (int k = 0; k < 4; ++k) {
      const Index a = fc.nodes[k], b = fc.nodes[(k + 1) % 4];
      loop.push_back(a);
      for (int v = 0; v < 4; ++v)
        if ((a == corner[v] && b == corner[v + 4]) || (b == corner[v] && a == corner[v + 4])) loop.push_back(cut[v]);
    }
    REQUIRE(loop.size() == 6);
    // loop = a, (cut), b, (cut), ... ; find the two cut positions and split there.
    std::vector<int> at;
    for (int k = 0; k < 6; ++k)
      if (loop[k] == cut[0] || loop[k] == cut[1] || loop[k] == cut[2] || loop[k] == cut[3]) at.push_back(k);
    REQUIRE(at.size() == 2);
    FaceChild c1, c2;
    c1.count = c2.count = 4;
    for (int k = 0; k < 4; ++k) c1.nodes[k] = loop[(at[0] + k) % 6];
    for (int k = 0; k < 4; ++k) c2.nodes[k] = loop[(at[1] + k) % 6];
    const FaceChild kids[2] = {c1, c2};
    sk.refine_face(f, kids);
  }
  // The surface: triangles (A, B, D) and (B, C, D), sharing the new rib B-D.
  FaceChild t1, t2;
  t1.nodes = {cut[0], cut[1], cut[3], kNone};
  t2.nodes = {cut[1], cut[2], cut[3], kNone};
  const Index e01 = rib_between(cut[0], cut[1]), e30 = rib_between(cut[3], cut[0]);
  const Index e12 = rib_between(cut[1], cut[2]), e23 = rib_between(cut[2], cut[3]);
  REQUIRE(e01 != kNone);
  REQUIRE(e23 != kNone);
  const Index r1[3] = {e01, kNone, e30};
  const Index f1 = sk.add_face(t1, r1);
  const Index bd = sk.face(f1).ribs[1];
  const Index r2[3] = {e12, e23, bd};
  const Index f2 = sk.add_face(t2, r2);
  CHECK(sk.rolodex_size(bd) == 2);
  CHECK(sk.rolodex_size(e01) == 3);
  // Before assembly the new faces have no owners, between faces owned by the old cell: the
  // order around the rib they share with it contradicts the owners.
  CHECK(sk.rolodex_disagreement(e01) != kNone);

  const Index p0 = sk.assemble_polyhedron(oriented(f1, 0), 0);
  const Index p1 = sk.assemble_polyhedron(oriented(f1, 1), 0);
  CHECK(sk.polyhedron_of(oriented(f2, 0)) == p0);
  CHECK(sk.polyhedron_of(oriented(f2, 1)) == p1);
  CHECK_FALSE(sk.polyhedron(0).alive);
  CHECK(sk.polyhedron(p0).father == 0);
  CHECK(sk.polyhedron(p1).father == 0);
  CHECK(sk.shell(p0).size() == 7);  // 2 surface triangles, 4 half laterals, top or bottom
  CHECK(sk.shell(p1).size() == 7);
  // Side 0 of (A, B, D) is where its normal points: up, since A B D runs counter-clockwise
  // seen from above (corners 0, 1, 3 of the cube's bottom).
  const double v0 = shell_volume(sk, p0), v1 = shell_volume(sk, p1);
  const double lower = 0.25 + 0.5 * (0.5 + 0.3 + 0.5) / 3;
  CHECK(v0 + v1 == Approx(1.0).epsilon(1e-14));
  CHECK(v1 == Approx(lower).epsilon(1e-14));
  CHECK(v0 == Approx(1 - lower).epsilon(1e-14));
  // The surface folds down along B-D: the region above is reflex there, the one below convex.
  CHECK_FALSE(sk.polyhedron(p0).convex);
  CHECK(sk.polyhedron(p1).convex);
  require_valid(sk);
  for (Index r = 0; r < Index(sk.rib_count()); ++r) CHECK(sk.rolodex_disagreement(r) == kNone);
}

TEST_CASE("bad coarse meshes are refused with the cell named") {
  io::Mesh m = box(io::CellType::Hexahedron, 2, 1, 1);
  // Three cells on one face: duplicate the first hexahedron.
  io::Mesh dup = m;
  for (std::size_t c = 0; c < m.cell_count(); ++c)
    if (io::cell_dimension(m.cell_types[c]) == 3) {
      dup.add_cell(m.cell_types[c], m.cell(c));
      break;
    }
  CHECK_THROWS_AS(SkeletonMesh::from_coarse_mesh(dup), kernel::InputError);
  io::Mesh flat;
  flat.nodes = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const std::int64_t tri[3] = {0, 1, 2};
  flat.add_cell(io::CellType::Triangle, tri);
  CHECK_THROWS_WITH(SkeletonMesh::from_coarse_mesh(flat), Catch::Contains("no 3D cells"));
}
