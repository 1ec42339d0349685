// Tests of the Exodus II side sets and node sets (converters/src/exodus_sets.cpp): read with
// the exodusII library itself (its ex_get_side_set_node_list maps element-side pairs back to
// nodes with its own tables), on generated boxes of every cell type and on a two-scale mesh
// of the mesher; sets of other writers read as groups; bad sets refused.

#include <catch2/catch.hpp>

#include <exodusII.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "dfnkit/io/box.h"
#include "dfnkit/io/exodus.h"
#include "dfnkit/io/fracture_list.h"
#include "dfnkit/io/parse_error.h"
#include "dfnkit/kernel/orient.h"
#include "dfnkit/mesh/group_names.h"
#include "dfnkit/mesher/two_scale_mesh.h"

namespace {

using namespace dfn::io;
namespace fs = std::filesystem;
using i64 = std::int64_t;

std::string scratch(const std::string& name) {
  const fs::path dir = fs::path(DFNKIT_TEST_SCRATCH) / "exodus_sets";
  fs::create_directories(dir);
  return (dir / name).string();
}

// A face as a node loop, rotated to start at its smallest node (direction kept).
std::vector<i64> loop(std::vector<i64> v) {
  std::rotate(v.begin(), std::min_element(v.begin(), v.end()), v.end());
  return v;
}

std::vector<i64> sorted(std::vector<i64> v) {
  std::sort(v.begin(), v.end());
  return v;
}

// What the file holds, through the library: sets by name, elements' nodes in file order.
struct RawSets {
  struct Side {
    i64 element;              // 1-based
    std::vector<i64> nodes;   // 0-based, in the library's side order
  };
  std::map<std::string, std::vector<Side>> side_sets;
  std::map<std::string, std::vector<i64>> node_sets;  // 0-based
  std::map<std::string, i64> side_set_id, node_set_id;
  std::vector<std::vector<i64>> elements;             // 0-based nodes
  std::vector<std::string> element_block;             // block name of each element
};

std::vector<std::string> names_of(int exo, ex_entity_type type, i64 count) {
  std::vector<std::vector<char>> buf(std::size_t(count), std::vector<char>(256, '\0'));
  std::vector<char*> ptr;
  for (auto& b : buf) ptr.push_back(b.data());
  if (count > 0) REQUIRE(ex_get_names(exo, type, ptr.data()) == 0);
  std::vector<std::string> out;
  for (auto& b : buf) out.emplace_back(b.data());
  return out;
}

RawSets read_raw(const std::string& path) {
  int cpu = 8, io = 0;
  float version = 0;
  const int exo = ex_open(path.c_str(), EX_READ | EX_ALL_INT64_API, &cpu, &io, &version);
  REQUIRE(exo >= 0);
  ex_set_max_name_length(exo, 255);
  ex_init_params p{};
  REQUIRE(ex_get_init_ext(exo, &p) == 0);
  RawSets raw;
  std::vector<i64> ids(std::size_t(p.num_elem_blk));
  if (p.num_elem_blk > 0) REQUIRE(ex_get_ids(exo, EX_ELEM_BLOCK, ids.data()) == 0);
  const std::vector<std::string> block_names = names_of(exo, EX_ELEM_BLOCK, p.num_elem_blk);
  for (std::size_t b = 0; b < ids.size(); ++b) {
    char type[MAX_STR_LENGTH + 1] = {};
    i64 count = 0, npe = 0, ne = 0, nf = 0, na = 0;
    REQUIRE(ex_get_block(exo, EX_ELEM_BLOCK, ids[b], type, &count, &npe, &ne, &nf, &na) == 0);
    std::vector<i64> conn(std::size_t(count * npe));
    if (count > 0) REQUIRE(ex_get_conn(exo, EX_ELEM_BLOCK, ids[b], conn.data(), nullptr, nullptr) == 0);
    for (i64 e = 0; e < count; ++e) {
      std::vector<i64> nodes;
      for (i64 k = 0; k < npe; ++k) nodes.push_back(conn[std::size_t(e * npe + k)] - 1);
      raw.elements.push_back(nodes);
      raw.element_block.push_back(block_names[b]);
    }
  }
  // Side sets: the library's node lists.
  std::vector<i64> ss(std::size_t(p.num_side_sets));
  if (!ss.empty()) REQUIRE(ex_get_ids(exo, EX_SIDE_SET, ss.data()) == 0);
  const std::vector<std::string> ss_names = names_of(exo, EX_SIDE_SET, p.num_side_sets);
  for (std::size_t s = 0; s < ss.size(); ++s) {
    i64 n = 0, ndf = 0, len = 0;
    REQUIRE(ex_get_set_param(exo, EX_SIDE_SET, ss[s], &n, &ndf) == 0);
    std::vector<i64> elems(static_cast<std::size_t>(n)), sides(static_cast<std::size_t>(n));
    REQUIRE(ex_get_set(exo, EX_SIDE_SET, ss[s], elems.data(), sides.data()) == 0);
    REQUIRE(ex_get_side_set_node_list_len(exo, ss[s], &len) == 0);
    std::vector<i64> counts(static_cast<std::size_t>(n)), nodes(static_cast<std::size_t>(len));
    REQUIRE(ex_get_side_set_node_list(exo, ss[s], counts.data(), nodes.data()) == 0);
    auto& list = raw.side_sets[ss_names[s]];
    raw.side_set_id[ss_names[s]] = ss[s];
    std::size_t at = 0;
    for (i64 k = 0; k < n; ++k) {
      std::vector<i64> face;
      for (i64 j = 0; j < counts[std::size_t(k)]; ++j) face.push_back(nodes[at++] - 1);
      list.push_back({elems[std::size_t(k)], face});
    }
  }
  std::vector<i64> ns(std::size_t(p.num_node_sets));
  if (!ns.empty()) REQUIRE(ex_get_ids(exo, EX_NODE_SET, ns.data()) == 0);
  const std::vector<std::string> ns_names = names_of(exo, EX_NODE_SET, p.num_node_sets);
  for (std::size_t s = 0; s < ns.size(); ++s) {
    i64 n = 0, ndf = 0;
    REQUIRE(ex_get_set_param(exo, EX_NODE_SET, ns[s], &n, &ndf) == 0);
    std::vector<i64> nodes(static_cast<std::size_t>(n));
    REQUIRE(ex_get_set(exo, EX_NODE_SET, ns[s], nodes.data(), nullptr) == 0);
    for (i64& v : nodes) --v;
    raw.node_sets[ns_names[s]] = nodes;
    raw.node_set_id[ns_names[s]] = ns[s];
  }
  ex_close(exo);
  return raw;
}

// The cells of the group named `name` (dimension dim), as node lists.
std::vector<std::vector<i64>> group_cells(const Mesh& m, const std::string& name, int dim) {
  int tag = 0;
  bool found = false;
  for (const PhysicalGroup& g : m.physical_groups)
    if (g.name == name && g.dim == dim) tag = g.tag, found = true;
  REQUIRE(found);
  std::vector<std::vector<i64>> out;
  for (std::size_t c = 0; c < m.cell_count(); ++c)
    if (cell_dimension(m.cell_types[c]) == dim && m.cell_physical[c] == tag)
      out.emplace_back(m.cell(c), m.cell(c) + m.cell_size(c));
  return out;
}

// The side's element lies behind the side's loop: its corners off the face are below it.
bool outward(const Mesh& m, const RawSets& raw, const RawSets::Side& s) {
  const auto& elem = raw.elements[std::size_t(s.element - 1)];
  const auto P = [&](i64 v) { return m.nodes[std::size_t(v)]; };
  for (i64 v : elem) {
    if (std::find(s.nodes.begin(), s.nodes.end(), v) != s.nodes.end()) continue;
    if (dfn::kernel::orient3d(P(s.nodes[0]), P(s.nodes[1]), P(s.nodes[2]), P(v)) != dfn::kernel::Sign::Negative)
      return false;
  }
  return true;
}

}  // namespace

TEST_CASE("box: every boundary side's group is a side set whose sides the library maps back to its faces, outward") {
  for (const CellType type : {CellType::Hexahedron, CellType::Tetrahedron, CellType::Prism, CellType::Pyramid}) {
    INFO(to_string(type));
    BoxSpec spec;
    spec.min = {0, 0, 0};
    spec.max = {1, 2, 3};
    spec.cells = {2, 1, 3};
    spec.type = type;
    const Mesh m = generate_box(spec);
    const std::string path = scratch(std::string("box_") + to_string(type) + ".exo");
    write_exodus(m, path);
    const RawSets raw = read_raw(path);
    int seen = 0;
    for (const PhysicalGroup& g : m.physical_groups) {
      if (g.dim != 2) continue;
      INFO(g.name);
      ++seen;
      REQUIRE(raw.side_sets.count(g.name) == 1);
      CHECK(raw.side_set_id.at(g.name) == g.tag);
      std::multiset<std::vector<i64>> want, got;
      for (const auto& f : group_cells(m, g.name, 2)) want.insert(loop(f));
      for (const auto& s : raw.side_sets.at(g.name)) {
        got.insert(loop(s.nodes));
        CHECK(outward(m, raw, s));
      }
      CHECK(got == want);  // the same faces with the same (outward) orientation, each once
      CHECK(raw.node_sets.count(g.name) == 0);  // boundaries: side sets only
    }
    CHECK(seen == 6);
    CHECK(raw.side_sets.size() == 6);
  }
}

namespace {

// A 3x3x3 hexahedral box (with its six boundary groups) and two crossing recovered
// fractures: 0 = z 0.45 across the box, 1 = x 0.55 inside it, crossing along x = 0.55,
// z = 0.45.
Mesh two_scale_mesh(dfn::GroupNames names) {
  BoxSpec s;
  s.min = {0, 0, 0};
  s.max = {1, 1, 1};
  s.cells = {3, 3, 3};
  const Mesh coarse = generate_box(s);
  const auto spec = [](int index, std::vector<Point3> corners) {
    FractureSpec f;
    f.index = index;
    f.material_id = 100 + index;
    f.limit = dfn::FractureLimit::Recovered;
    f.corners = std::move(corners);
    return f;
  };
  FractureList list;
  list.fractures = {spec(0, {{-0.2, -0.2, 0.45}, {1.2, -0.2, 0.45}, {1.2, 1.2, 0.45}, {-0.2, 1.2, 0.45}}),
                    spec(1, {{0.55, 0.1, 0.1}, {0.55, 0.9, 0.1}, {0.55, 0.9, 0.9}, {0.55, 0.1, 0.9}})};
  dfn::mesher::Parameters prm;
  prm.tol_dist = 1e-4;
  prm.tol_angle = 0;
  prm.names = names;
  return dfn::mesher::build_two_scale_mesh(coarse, list, prm).mesh;
}

}  // namespace

TEST_CASE("two-scale mesh: each fracture a side set from its +axis side, each triangle once, and node sets of fractures and lines") {
  for (const dfn::GroupNames names : {dfn::GroupNames::Dfnkit, dfn::GroupNames::Dfnmesh}) {
    INFO(dfn::to_string(names));
    const Mesh m = two_scale_mesh(names);
    const std::string path = scratch(std::string("two_scale_") + dfn::to_string(names) + ".exo");
    write_exodus(m, path);
    const RawSets raw = read_raw(path);
    int fractures = 0, lines = 0;
    for (const PhysicalGroup& g : m.physical_groups) {
      INFO(g.name);
      const dfn::GroupKind kind = dfn::classify_group(g.name, names);
      if (g.dim == 2) {
        REQUIRE(raw.side_sets.count(g.name) == 1);
        std::multiset<std::vector<i64>> want, got;
        for (const auto& f : group_cells(m, g.name, 2)) want.insert(sorted(f));
        for (const auto& s : raw.side_sets.at(g.name)) {
          got.insert(sorted(s.nodes));
          CHECK(raw.elements[std::size_t(s.element - 1)].size() == 4);  // a tetrahedron's side
        }
        CHECK(got == want);
        if (kind.kind == dfn::GroupKind::Surface) {
          ++fractures;
          // Fracture 0 lies on z = 0.45, 1 on x = 0.55: the listed tetrahedra are above.
          const int axis = kind.i == 0 ? 2 : 0;
          const double level = kind.i == 0 ? 0.45 : 0.55;
          for (const auto& s : raw.side_sets.at(g.name)) {
            double centre = 0;
            for (i64 v : raw.elements[std::size_t(s.element - 1)]) {
              const Point3& q = m.nodes[std::size_t(v)];
              centre += (axis == 0 ? q.x : q.z) / 4;
            }
            CHECK(centre > level);
          }
          std::set<i64> nodes;
          for (const auto& f : group_cells(m, g.name, 2)) nodes.insert(f.begin(), f.end());
          REQUIRE(raw.node_sets.count(g.name) == 1);
          CHECK(raw.node_sets.at(g.name) == std::vector<i64>(nodes.begin(), nodes.end()));
          CHECK(raw.node_set_id.at(g.name) == raw.side_set_id.at(g.name));
        } else {
          CHECK(raw.node_sets.count(g.name) == 0);
          for (const auto& s : raw.side_sets.at(g.name))
            if (g.name != dfn::kSkeletonGroup) CHECK(outward(m, raw, s));  // domain boundary
        }
      } else if (g.dim < 2) {
        ++lines;
        std::set<i64> nodes;
        for (const auto& f : group_cells(m, g.name, g.dim)) nodes.insert(f.begin(), f.end());
        REQUIRE(raw.node_sets.count(g.name) == 1);
        CHECK(raw.node_sets.at(g.name) == std::vector<i64>(nodes.begin(), nodes.end()));
      } else {
        CHECK(raw.side_sets.count(g.name) == 0);
      }
    }
    CHECK(fractures == 2);
    CHECK(lines == 3);  // two fracture boundaries, one intersection
    // Set ids are unique across groups, so a side set and a node set share an id only when
    // they are one group (libMesh has one boundary id space).
    std::map<i64, std::string> by_id;
    for (const auto* ids : {&raw.side_set_id, &raw.node_set_id})
      for (const auto& [name, id] : *ids) {
        const auto [it, fresh] = by_id.try_emplace(id, name);
        CHECK(it->second == name);
      }
    // Our reader takes the groups from the blocks and does not double them from the sets:
    // the mesh comes back exactly (groups in block order).
    Mesh back = read_exodus(path);
    Mesh want = m;
    const auto by_key = [](const PhysicalGroup& a, const PhysicalGroup& b) {
      return std::tie(a.dim, a.tag, a.name) < std::tie(b.dim, b.tag, b.name);
    };
    std::sort(back.physical_groups.begin(), back.physical_groups.end(), by_key);
    std::sort(want.physical_groups.begin(), want.physical_groups.end(), by_key);
    CHECK(back == want);
  }
}

TEST_CASE("reader: side sets and node sets that no block holds become groups (files of other writers)") {
  const std::string path = scratch("foreign.exo");
  {
    int cpu = 8, io = 8;
    const int exo = ex_create(path.c_str(), EX_CLOBBER | EX_ALL_INT64_API, &cpu, &io);
    REQUIRE(exo >= 0);
    REQUIRE(ex_put_init(exo, "foreign", 3, 8, 1, 1, 2, 2) == 0);
    const double x[8] = {0, 1, 1, 0, 0, 1, 1, 0}, y[8] = {0, 0, 1, 1, 0, 0, 1, 1}, z[8] = {0, 0, 0, 0, 1, 1, 1, 1};
    REQUIRE(ex_put_coord(exo, x, y, z) == 0);
    REQUIRE(ex_put_block(exo, EX_ELEM_BLOCK, 1, "HEX8", 1, 8, 0, 0, 0) == 0);
    const i64 conn[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    REQUIRE(ex_put_conn(exo, EX_ELEM_BLOCK, 1, conn, nullptr, nullptr) == 0);
    const char* block_names[1] = {"rock"};
    REQUIRE(ex_put_names(exo, EX_ELEM_BLOCK, const_cast<char**>(block_names)) == 0);
    const i64 elem[1] = {1}, top[1] = {6}, bottom[1] = {5};
    REQUIRE(ex_put_set_param(exo, EX_SIDE_SET, 3, 1, 0) == 0);
    REQUIRE(ex_put_set(exo, EX_SIDE_SET, 3, elem, top) == 0);
    REQUIRE(ex_put_set_param(exo, EX_SIDE_SET, 7, 1, 0) == 0);
    REQUIRE(ex_put_set(exo, EX_SIDE_SET, 7, elem, bottom) == 0);
    const char* ss_names[2] = {"top", ""};
    REQUIRE(ex_put_names(exo, EX_SIDE_SET, const_cast<char**>(ss_names)) == 0);
    const i64 corner[1] = {1}, top_nodes[4] = {5, 6, 7, 8};
    REQUIRE(ex_put_set_param(exo, EX_NODE_SET, 3, 4, 0) == 0);
    REQUIRE(ex_put_set(exo, EX_NODE_SET, 3, top_nodes, nullptr) == 0);
    REQUIRE(ex_put_set_param(exo, EX_NODE_SET, 9, 1, 0) == 0);
    REQUIRE(ex_put_set(exo, EX_NODE_SET, 9, corner, nullptr) == 0);
    const char* ns_names[2] = {"top", "corner"};
    REQUIRE(ex_put_names(exo, EX_NODE_SET, const_cast<char**>(ns_names)) == 0);
    REQUIRE(ex_close(exo) == 0);
  }
  const Mesh m = read_exodus(path);
  REQUIRE(m.cell_count() == 4);  // the hexahedron, two faces, one point (node set "top" is the side set's)
  CHECK(m.cell_types == std::vector<CellType>{CellType::Hexahedron, CellType::Quadrangle, CellType::Quadrangle, CellType::Point});
  CHECK(std::vector<i64>(m.cell(1), m.cell(1) + 4) == std::vector<i64>{4, 5, 6, 7});
  CHECK(std::vector<i64>(m.cell(2), m.cell(2) + 4) == std::vector<i64>{0, 3, 2, 1});
  CHECK(m.cell(3)[0] == 0);
  std::map<std::string, int> dim_of;
  for (const PhysicalGroup& g : m.physical_groups) dim_of[g.name] = g.dim;
  CHECK(dim_of == std::map<std::string, int>{{"rock", 3}, {"top", 2}, {"side_set_7", 2}, {"corner", 0}});
  CHECK(m.cell_physical[1] != m.cell_physical[2]);
  std::string why;
  CHECK(m.is_valid(&why));
}

TEST_CASE("reader: a side set naming a side or an element the file lacks is a ParseError naming the set") {
  for (const auto& [element, side, what] : std::vector<std::tuple<i64, i64, std::string>>{
           {1, 7, "element 1 (hexahedron) has no side 7"}, {2, 1, "refers to element 2; the file has 1"}}) {
    const std::string path = scratch("bad_side_" + std::to_string(side) + ".exo");
    int cpu = 8, io = 8;
    const int exo = ex_create(path.c_str(), EX_CLOBBER | EX_ALL_INT64_API, &cpu, &io);
    REQUIRE(exo >= 0);
    REQUIRE(ex_put_init(exo, "bad", 3, 8, 1, 1, 0, 1) == 0);
    const double x[8] = {0, 1, 1, 0, 0, 1, 1, 0}, y[8] = {0, 0, 1, 1, 0, 0, 1, 1}, z[8] = {0, 0, 0, 0, 1, 1, 1, 1};
    REQUIRE(ex_put_coord(exo, x, y, z) == 0);
    REQUIRE(ex_put_block(exo, EX_ELEM_BLOCK, 1, "HEX8", 1, 8, 0, 0, 0) == 0);
    const i64 conn[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    REQUIRE(ex_put_conn(exo, EX_ELEM_BLOCK, 1, conn, nullptr, nullptr) == 0);
    const i64 e[1] = {element}, s[1] = {side};
    REQUIRE(ex_put_set_param(exo, EX_SIDE_SET, 4, 1, 0) == 0);
    REQUIRE(ex_put_set(exo, EX_SIDE_SET, 4, e, s) == 0);
    const char* names[1] = {"wall"};
    REQUIRE(ex_put_names(exo, EX_SIDE_SET, const_cast<char**>(names)) == 0);
    REQUIRE(ex_close(exo) == 0);
    try {
      read_exodus(path);
      FAIL("no error");
    } catch (const ParseError& err) {
      CHECK_THAT(err.what(), Catch::Contains(path) && Catch::Contains("side set 4 (\"wall\")") && Catch::Contains(what));
    }
  }
}

TEST_CASE("reader: a foreign set named like a default block name keeps its group through a round trip") {
  const std::string path = scratch("foreign_default_name.exo");
  {
    int cpu = 8, io = 8;
    const int exo = ex_create(path.c_str(), EX_CLOBBER | EX_ALL_INT64_API, &cpu, &io);
    REQUIRE(exo >= 0);
    REQUIRE(ex_put_init(exo, "foreign", 3, 8, 1, 1, 0, 1) == 0);
    const double x[8] = {0, 1, 1, 0, 0, 1, 1, 0}, y[8] = {0, 0, 1, 1, 0, 0, 1, 1}, z[8] = {0, 0, 0, 0, 1, 1, 1, 1};
    REQUIRE(ex_put_coord(exo, x, y, z) == 0);
    REQUIRE(ex_put_block(exo, EX_ELEM_BLOCK, 1, "HEX8", 1, 8, 0, 0, 0) == 0);
    const i64 conn[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    REQUIRE(ex_put_conn(exo, EX_ELEM_BLOCK, 1, conn, nullptr, nullptr) == 0);
    const i64 elem[1] = {1}, side[1] = {6};
    REQUIRE(ex_put_set_param(exo, EX_SIDE_SET, 3, 1, 0) == 0);
    REQUIRE(ex_put_set(exo, EX_SIDE_SET, 3, elem, side) == 0);
    const char* ss_names[1] = {"block_2_1"};  // the first fresh 2D tag is 1
    REQUIRE(ex_put_names(exo, EX_SIDE_SET, const_cast<char**>(ss_names)) == 0);
    REQUIRE(ex_close(exo) == 0);
  }
  const Mesh m = read_exodus(path);
  REQUIRE(m.cell_count() == 2);
  const std::string again = scratch("foreign_default_name_again.exo");
  write_exodus(m, again);
  const Mesh back = read_exodus(again);
  CHECK(back == m);
  bool found = false;
  for (const PhysicalGroup& g : back.physical_groups) found = found || (g.dim == 2 && g.name == "block_2_1" && g.tag != 1);
  CHECK(found);
}
