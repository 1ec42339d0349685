#include "exodus_sets.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <map>

#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/orient.h"
#include "dfnkit/mesh/group_names.h"

namespace dfn::io::detail {
namespace {

using dfn::kernel::Sign;

// Exodus II's side numbering of first-order volume elements (the library's own
// ex_get_side_set_node_list agrees: tests/test_exodus.cpp checks every side against it).
// Each side's corners are listed so that their loop's normal points out of the element.
struct SideTable {
  int count;
  std::uint8_t size[6];
  std::uint8_t corners[6][4];
};

const SideTable* side_table(CellType t) {
  static const SideTable kTetra{4, {3, 3, 3, 3}, {{0, 1, 3}, {1, 2, 3}, {0, 3, 2}, {0, 2, 1}}};
  static const SideTable kHex{
      6, {4, 4, 4, 4, 4, 4}, {{0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {0, 4, 7, 3}, {0, 3, 2, 1}, {4, 5, 6, 7}}};
  static const SideTable kWedge{5, {4, 4, 4, 3, 3}, {{0, 1, 4, 3}, {1, 2, 5, 4}, {0, 3, 5, 2}, {0, 2, 1}, {3, 4, 5}}};
  static const SideTable kPyramid{5, {3, 3, 3, 3, 4}, {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {0, 4, 3}, {0, 3, 2, 1}}};
  switch (t) {
    case CellType::Tetrahedron: return &kTetra;
    case CellType::Hexahedron: return &kHex;
    case CellType::Prism: return &kWedge;
    case CellType::Pyramid: return &kPyramid;
    default: return nullptr;
  }
}

// A face by its sorted nodes; a triangle's fourth entry is -1.
using FaceKey = std::array<std::int64_t, 4>;

FaceKey face_key(const std::int64_t* nodes, int count) {
  FaceKey k{nodes[0], nodes[1], nodes[2], count == 4 ? nodes[3] : -1};
  const std::size_t n = count == 4 ? 4 : 3;
  for (std::size_t i = 1; i < n; ++i)  // insertion sort of 3 or 4 entries
    for (std::size_t j = i; j > 0 && k[j - 1] > k[j]; --j) std::swap(k[j - 1], k[j]);
  return k;
}

// Open addressing: key -> face index. Sized once for all the faces the side sets ask for.
class FaceTable {
 public:
  explicit FaceTable(std::size_t expected) {
    const std::size_t cap = std::bit_ceil(std::max<std::size_t>(16, 2 * expected));
    shift_ = 64 - std::countr_zero(cap);
    slots_.assign(cap, -1);
    keys_.reserve(expected);
  }
  std::size_t size() const { return keys_.size(); }

  // The face's index, inserted when new.
  std::int64_t insert(const FaceKey& k) {
    std::size_t h = slot_of(k);
    while (slots_[h] >= 0) {  // bounded: the table is at most half full
      if (same(keys_[std::size_t(slots_[h])], k)) return slots_[h];
      h = (h + 1) & (slots_.size() - 1);
    }
    slots_[h] = std::int64_t(keys_.size());
    keys_.push_back(k);
    return slots_[h];
  }
  // The face's index, or -1.
  std::int64_t find(const FaceKey& k) const {
    std::size_t h = slot_of(k);
    while (slots_[h] >= 0) {
      if (same(keys_[std::size_t(slots_[h])], k)) return slots_[h];
      h = (h + 1) & (slots_.size() - 1);
    }
    return -1;
  }

 private:
  // (std::array's == calls memcmp here, a tenth of the writer's time on large meshes.)
  static bool same(const FaceKey& a, const FaceKey& b) {
    return a[0] == b[0] && a[1] == b[1] && a[2] == b[2] && a[3] == b[3];
  }
  std::size_t slot_of(const FaceKey& k) const {
    std::uint64_t h = 0x243F6A8885A308D3ull;
    for (std::int64_t v : k) h = (h ^ std::uint64_t(v)) * 0x9E3779B97F4A7C15ull;
    return std::size_t(h >> shift_);
  }
  std::vector<std::int64_t> slots_;
  std::vector<FaceKey> keys_;
  int shift_ = 60;
};

// A named group that gets a set, and its cells (bucketed once, in mesh order).
struct SetGroup {
  const PhysicalGroup* group = nullptr;
  bool side_set = false, node_set = false;
  std::int64_t id = 0;
  std::size_t first = 0, count = 0;  // into the bucketed cell list
};

// A group the reader takes back from its block, so that its sets name a group it knows.
bool takes_sets(const PhysicalGroup& g) {
  const std::size_t end = g.name.find_last_not_of(' ');
  return g.dim <= 2 && g.tag != 0 && end != std::string::npos &&
         g.name.substr(0, end + 1) != default_block_name(g.dim, g.tag);
}

bool is_fracture_surface(const std::string& name) {
  return classify_group(name, GroupNames::Dfnkit).kind == GroupKind::Surface ||
         classify_group(name, GroupNames::Dfnmesh).kind == GroupKind::Surface;
}

// The groups with cells and a name; which sets each gets; their cells bucketed by group.
std::vector<SetGroup> set_groups(const Mesh& m, bool has_volumes, std::vector<std::size_t>& cells) {
  std::map<std::pair<int, int>, std::size_t> index;  // (dim, tag) -> group
  std::vector<SetGroup> groups;
  for (const PhysicalGroup& g : m.physical_groups)
    if (takes_sets(g) && index.try_emplace({g.dim, g.tag}, groups.size()).second) {
      SetGroup s;
      s.group = &g;
      s.side_set = g.dim == 2 && has_volumes;
      s.node_set = g.dim < 2 || is_fracture_surface(g.name);
      groups.push_back(s);
    }
  std::vector<std::int64_t> group_of(m.cell_count(), -1);
  for (std::size_t c = 0; c < m.cell_count(); ++c) {
    const int dim = cell_dimension(m.cell_types[c]);
    if (dim > 2) continue;
    const auto it = index.find({dim, m.cell_physical[c]});
    if (it == index.end()) continue;
    group_of[c] = std::int64_t(it->second);
    ++groups[it->second].count;
  }
  std::size_t at = 0;
  for (SetGroup& s : groups) s.first = at, at += s.count, s.count = 0;
  cells.assign(at, 0);
  for (std::size_t c = 0; c < m.cell_count(); ++c)
    if (group_of[c] >= 0) {
      SetGroup& s = groups[std::size_t(group_of[c])];
      cells[s.first + s.count++] = c;
    }
  // Ids: the tag when positive and unique among the set groups, else fresh above every tag,
  // so that a side set and a node set with one id are one group (libMesh shares boundary ids
  // between side sets and node sets).
  std::map<int, int> uses;
  int max_tag = 0;
  for (const SetGroup& s : groups) ++uses[s.group->tag], max_tag = std::max(max_tag, s.group->tag);
  std::int64_t next = std::int64_t(max_tag) + 1;
  for (SetGroup& s : groups) s.id = (s.group->tag > 0 && uses[s.group->tag] == 1) ? s.group->tag : next++;
  return groups;
}

// Where each face the side sets need meets the volume cells: at most two (cell, side) pairs.
struct FaceHits {
  std::vector<std::int64_t> cell, side;  // 2 per face; -1 = none
  std::vector<std::uint8_t> extra;       // a third cell has the face (not a manifold)
};

FaceHits find_faces(const Mesh& m, const FaceTable& faces) {
  FaceHits hits;
  hits.cell.assign(2 * faces.size(), -1);
  hits.side.assign(2 * faces.size(), -1);
  hits.extra.assign(faces.size(), 0);
  std::int64_t nodes[4];
  for (std::size_t c = 0; c < m.cell_count(); ++c) {
    const SideTable* t = side_table(m.cell_types[c]);
    if (!t) continue;
    const std::int64_t* cn = m.cell(c);
    for (int s = 0; s < t->count; ++s) {
      for (int k = 0; k < t->size[s]; ++k) nodes[k] = cn[t->corners[s][k]];
      const std::int64_t f = faces.find(face_key(nodes, t->size[s]));
      if (f < 0) continue;
      const std::size_t slot = hits.cell[2 * std::size_t(f)] < 0 ? 0 : hits.cell[2 * std::size_t(f) + 1] < 0 ? 1 : 2;
      if (slot == 2) {
        hits.extra[std::size_t(f)] = 1;
        continue;
      }
      hits.cell[2 * std::size_t(f) + slot] = std::int64_t(c);
      hits.side[2 * std::size_t(f) + slot] = s + 1;
    }
  }
  return hits;
}

// Sign of the `axis` component of the normal (b - a) x (c - a), exactly.
Sign normal_component_sign(const Point3& a, const Point3& b, const Point3& c, int axis) {
  auto p = [](const Point3& q, int i) { return i == 0 ? q.x : i == 1 ? q.y : q.z; };
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  return kernel::orient2d(p(a, u), p(a, v), p(b, u), p(b, v), p(c, u), p(c, v));
}

// The axis of the largest component of the group's summed absolute normal: for a planar
// fracture, the axis its normal leans on most.
int dominant_axis(const Mesh& m, const std::size_t* cells, std::size_t count) {
  double sum[3] = {0, 0, 0};
  for (std::size_t i = 0; i < count; ++i) {
    const std::int64_t* n = m.cell(cells[i]);
    const Point3 &a = m.nodes[std::size_t(n[0])], &b = m.nodes[std::size_t(n[1])], &c = m.nodes[std::size_t(n[2])];
    const double u[3] = {b.x - a.x, b.y - a.y, b.z - a.z}, w[3] = {c.x - a.x, c.y - a.y, c.z - a.z};
    sum[0] += std::abs(u[1] * w[2] - u[2] * w[1]);
    sum[1] += std::abs(u[2] * w[0] - u[0] * w[2]);
    sum[2] += std::abs(u[0] * w[1] - u[1] * w[0]);
  }
  return sum[0] >= sum[1] && sum[0] >= sum[2] ? 0 : sum[1] >= sum[2] ? 1 : 2;
}

// Which of a face's two cells the side set lists: the one on the side that the face's normal
// points to once oriented along +axis (exact signs); the lower element number when that does
// not decide (one cell, or a normal without an axis component).
int chosen_hit(const Mesh& m, std::size_t face_cell, const FaceHits& hits, std::size_t f, int axis,
               const std::vector<std::int64_t>& element_number) {
  const std::int64_t* face = m.cell(face_cell);
  const std::int64_t* face_end = face + m.cell_size(face_cell);
  const std::int64_t c0 = hits.cell[2 * f], c1 = hits.cell[2 * f + 1];
  if (c1 < 0) return 0;
  const Point3 &a = m.nodes[std::size_t(face[0])], &b = m.nodes[std::size_t(face[1])], &c = m.nodes[std::size_t(face[2])];
  const Sign along = normal_component_sign(a, b, c, axis);
  if (along != Sign::Zero)
    for (int k = 0; k < 2; ++k) {
      const std::size_t cell = std::size_t(hits.cell[2 * f + std::size_t(k)]);
      const std::int64_t* cn = m.cell(cell);
      const int size = m.cell_size(cell);
      for (int i = 0; i < size; ++i) {  // a corner off the face decides the cell's side
        const std::int64_t v = cn[i];
        if (std::find(face, face_end, v) != face_end) continue;
        const Sign s = kernel::orient3d(a, b, c, m.nodes[std::size_t(v)]);
        if (s == Sign::Zero) continue;  // a degenerate cell: try its next corner
        if (s * along == Sign::Positive) return k;
        break;
      }
    }
  return element_number[std::size_t(c0)] <= element_number[std::size_t(c1)] ? 0 : 1;
}

}  // namespace

std::string default_block_name(int dim, int tag) {
  return "block_" + std::to_string(dim) + "_" + std::to_string(tag);
}

std::span<const std::uint8_t> exodus_side_corners(CellType t, int side) {
  const SideTable* s = side_table(t);
  if (!s || side < 1 || side > s->count) return {};
  return {s->corners[side - 1], s->size[side - 1]};
}

ExodusSets make_exodus_sets(const Mesh& m, const std::vector<std::int64_t>& element_number) {
  DFN_PRECONDITION(element_number.size() == m.cell_count(), "one Exodus element number per cell");
  const bool has_volumes =
      std::any_of(m.cell_types.begin(), m.cell_types.end(), [](CellType t) { return side_table(t) != nullptr; });
  std::vector<std::size_t> cells;
  std::vector<SetGroup> groups = set_groups(m, has_volumes, cells);

  // The faces of the side set groups, hashed once; then each volume cell's faces looked up.
  std::size_t wanted = 0;
  for (const SetGroup& s : groups) wanted += s.side_set ? s.count : 0;
  FaceTable table(wanted);
  std::vector<std::int64_t> face_of(cells.size(), -1);
  for (const SetGroup& s : groups) {
    if (!s.side_set) continue;
    for (std::size_t i = s.first; i < s.first + s.count; ++i) {
      const std::size_t c = cells[i];
      face_of[i] = table.insert(face_key(m.cell(c), m.cell_size(c)));
    }
  }
  const FaceHits hits = wanted > 0 ? find_faces(m, table) : FaceHits{};

  ExodusSets out;
  std::vector<std::int64_t> stamp(m.node_count(), -1);
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const SetGroup& s = groups[g];
    if (s.count == 0) continue;
    if (s.side_set) {
      // Every face must be a side of a volume cell, with at most two cells: else no side set.
      ExodusSet set{s.id, s.group->name, {}, {}};
      const int axis = dominant_axis(m, cells.data() + s.first, s.count);
      bool whole = true;
      for (std::size_t i = s.first; i < s.first + s.count && whole; ++i) {
        const std::size_t f = std::size_t(face_of[i]);
        whole = hits.cell[2 * f] >= 0 && !hits.extra[f];
        if (!whole) break;
        const int k = chosen_hit(m, cells[i], hits, f, axis, element_number);
        set.entries.push_back(element_number[std::size_t(hits.cell[2 * f + std::size_t(k)])]);
        set.sides.push_back(hits.side[2 * f + std::size_t(k)]);
      }
      if (whole) out.side_sets.push_back(std::move(set));
    }
    if (s.node_set) {
      ExodusSet set{s.id, s.group->name, {}, {}};
      for (std::size_t i = s.first; i < s.first + s.count; ++i) {
        const std::size_t c = cells[i];
        const std::int64_t* cn = m.cell(c);
        for (int k = 0; k < m.cell_size(c); ++k)
          if (stamp[std::size_t(cn[k])] != std::int64_t(g)) {
            stamp[std::size_t(cn[k])] = std::int64_t(g);
            set.entries.push_back(cn[k] + 1);
          }
      }
      std::sort(set.entries.begin(), set.entries.end());
      out.node_sets.push_back(std::move(set));
    }
  }
  return out;
}

}  // namespace dfn::io::detail
