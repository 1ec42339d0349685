#include "dfnkit/mesher/skeleton_mesh.h"

#include <algorithm>
#include <sstream>
#include <unordered_map>

#include "dfnkit/kernel/check.h"
#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/rolodex.h"
#include "dfnkit/mesher/tetrahedral_split.h"

namespace dfn::mesher {
namespace {

// Open-addressing map from a 128-bit key (sorted node ids) to an index, growing at half load.
// The skeleton of a million hexahedra has about three million ribs and faces each; a node-based
// std::unordered_map would allocate once per entry.
//
// Slots are placed by the key's smallest node (the high half of k0) times a spread, plus a
// hashed offset within the spread: cells that are close in node numbering then probe close
// slots, which keeps a table of millions of faces in cache order for usual meshes.
class KeyMap {
 public:
  KeyMap(std::size_t expected, std::size_t node_count) {
    std::size_t cap = 64;
    while (cap * 7 < 10 * expected) cap <<= 1;
    slots_.assign(cap, Slot{});
    spread_ = std::max<std::size_t>(1, cap / std::max<std::size_t>(1, node_count));
  }
  // Returns the value stored under the key, or stores `value` and returns it.
  Index find_or_insert(std::uint64_t k0, std::uint64_t k1, Index value, bool& inserted) {
    if (10 * (size_ + 1) > 7 * slots_.size()) grow();
    std::size_t mask = slots_.size() - 1, i = hash(k0, k1) & mask;
    while (true) {
      Slot& s = slots_[i];
      if (s.value == kNone) {
        s = {k0, k1, value};
        ++size_;
        inserted = true;
        return value;
      }
      if (s.k0 == k0 && s.k1 == k1) {
        inserted = false;
        return s.value;
      }
      i = (i + 1) & mask;
    }
  }
  Index find(std::uint64_t k0, std::uint64_t k1) const {
    std::size_t mask = slots_.size() - 1, i = hash(k0, k1) & mask;
    while (true) {
      const Slot& s = slots_[i];
      if (s.value == kNone) return kNone;
      if (s.k0 == k0 && s.k1 == k1) return s.value;
      i = (i + 1) & mask;
    }
  }

 private:
  struct Slot {
    std::uint64_t k0 = 0, k1 = 0;
    Index value = kNone;
  };
  std::size_t hash(std::uint64_t k0, std::uint64_t k1) const {
    std::uint64_t x = k0 * 0x9E3779B97F4A7C15ull ^ (k1 + 0x632BE59BD9B4E019ull + (k0 << 6));
    x ^= x >> 31;
    x *= 0xBF58476D1CE4E5B9ull;
    x ^= x >> 29;
    return std::size_t((k0 >> 32) * spread_ + x % spread_);
  }
  void grow() {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(old.size() * 2, Slot{});
    spread_ *= 2;
    std::size_t mask = slots_.size() - 1;
    for (const Slot& s : old) {
      if (s.value == kNone) continue;
      std::size_t i = hash(s.k0, s.k1) & mask;
      while (slots_[i].value != kNone) i = (i + 1) & mask;
      slots_[i] = s;
    }
  }
  std::vector<Slot> slots_;
  std::size_t size_ = 0;
  std::size_t spread_ = 1;
};

std::uint64_t pack(Index a, Index b) { return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b); }

// Key of a face: its corners sorted, a triangle padded with INT32_MAX (which sorts last, so
// the smallest node leads the key).
std::pair<std::uint64_t, std::uint64_t> face_key(const Index* g, int n) {
  std::array<Index, 4> s{INT32_MAX, INT32_MAX, INT32_MAX, INT32_MAX};
  std::copy(g, g + n, s.begin());
  std::sort(s.begin(), s.end());
  return {pack(s[0], s[1]), pack(s[2], s[3])};
}

[[noreturn]] void input_error(const std::string& what) { throw kernel::InputError(what); }

}  // namespace

SkeletonMesh SkeletonMesh::from_coarse_mesh(const Mesh& mesh) {
  SkeletonMesh sk;
  if (mesh.nodes.size() >= std::size_t(INT32_MAX / 2))
    input_error("coarse mesh: too many nodes for 32-bit indices");
  sk.nodes_.assign(mesh.nodes.begin(), mesh.nodes.end());

  std::size_t edge_sides = 0, face_sides = 0, volumes = 0;
  for (std::size_t c = 0; c < mesh.cell_count(); ++c) {
    if (cell_dimension(mesh.cell_types[c]) != 3) continue;
    CellType t = mesh.cell_types[c];
    edge_sides += side_count(t, 1);
    face_sides += side_count(t, 2);
    ++volumes;
  }
  if (volumes == 0) input_error("coarse mesh: no 3D cells");
  sk.coarse_.reserve(volumes);
  // Ribs grouped by their smaller node (CSR): for meshes numbered with any locality this is
  // a few sequential passes, where a hash table of millions of ribs misses the cache on
  // every probe.
  std::vector<Index> rib_offset(mesh.nodes.size() + 1, 0), rib_other;
  {
    for (std::size_t c = 0; c < mesh.cell_count(); ++c) {
      if (cell_dimension(mesh.cell_types[c]) != 3) continue;
      const CellType t = mesh.cell_types[c];
      const std::int64_t* cn = mesh.cell(c);
      for (int s = first_side(t, 1); s < first_side(t, 2); ++s) {
        auto cs = side_corners(t, s);
        ++rib_offset[std::min(cn[cs[0]], cn[cs[1]]) + 1];
      }
    }
    for (std::size_t i = 0; i + 1 < rib_offset.size(); ++i) rib_offset[i + 1] += rib_offset[i];
    rib_other.resize(rib_offset.back());
    std::vector<Index> fill(rib_offset.begin(), rib_offset.end() - 1);
    for (std::size_t c = 0; c < mesh.cell_count(); ++c) {
      if (cell_dimension(mesh.cell_types[c]) != 3) continue;
      const CellType t = mesh.cell_types[c];
      const std::int64_t* cn = mesh.cell(c);
      for (int s = first_side(t, 1); s < first_side(t, 2); ++s) {
        auto cs = side_corners(t, s);
        const Index a = Index(cn[cs[0]]), b = Index(cn[cs[1]]);
        rib_other[fill[std::min(a, b)]++] = std::max(a, b);
      }
    }
    // Sort and deduplicate each node's list in place; the rib of (a, b) is then
    // rib_base[a] + position of b in a's list.
    Index out = 0;
    for (std::size_t a = 0; a + 1 < rib_offset.size(); ++a) {
      const Index begin = rib_offset[a], end = rib_offset[a + 1];
      std::sort(rib_other.begin() + begin, rib_other.begin() + end);
      const Index start = out;
      for (Index i = begin; i < end; ++i)
        if (i == begin || rib_other[i] != rib_other[i - 1]) rib_other[out++] = rib_other[i];
      rib_offset[a] = start;
    }
    rib_offset.back() = out;
    rib_other.resize(out);
    sk.ribs_.reserve(out + 16);
    for (std::size_t a = 0; a + 1 < rib_offset.size(); ++a)
      for (Index i = rib_offset[a]; i < rib_offset[a + 1]; ++i) sk.new_rib(Index(a), rib_other[i], kNone);
  }
  auto rib_of = [&](Index a, Index b) {
    if (a > b) std::swap(a, b);
    const Index* first = rib_other.data() + rib_offset[a];
    const Index* last = rib_other.data() + rib_offset[a + 1];
    return Index(std::lower_bound(first, last, b) - rib_other.data());
  };
  KeyMap face_map(face_sides / 2 + 16, mesh.nodes.size());
  sk.faces_.reserve(face_sides / 2 + 16);
  std::vector<std::uint8_t> shell_side;  // side of coarse element c on its j-th face
  shell_side.reserve(face_sides);

  for (std::size_t c = 0; c < mesh.cell_count(); ++c) {
    if (cell_dimension(mesh.cell_types[c]) != 3) continue;
    const Index ci = Index(sk.coarse_.size());
    CoarseElement el;
    el.topology = mesh.cell_types[c];
    el.physical = mesh.cell_physical[c];
    const std::int64_t* cn = mesh.cell(c);
    const int nc = cell_node_count(el.topology);
    for (int k = 0; k < nc; ++k) el.nodes[k] = Index(cn[k]);
    // The cell's ribs by local edge side, so its faces find them without hashing again.
    Index cell_rib[27];
    for (int s = first_side(el.topology, 1); s < first_side(el.topology, 2); ++s) {
      auto cs = side_corners(el.topology, s);
      cell_rib[s] = rib_of(el.nodes[cs[0]], el.nodes[cs[1]]);
    }
    int j = 0;
    for (int s = first_side(el.topology, 2); s < first_side(el.topology, 3); ++s, ++j) {
      auto cs = side_corners(el.topology, s);
      const int n = int(cs.size());
      Index g[4];
      for (int k = 0; k < n; ++k) g[k] = el.nodes[cs[k]];
      auto key = face_key(g, n);
      bool inserted = false;
      Index f = face_map.find_or_insert(key.first, key.second, Index(sk.faces_.size()), inserted);
      bool same_direction = true;
      if (inserted) {
        Face fc;
        fc.topology = n == 3 ? CellType::Triangle : CellType::Quadrangle;
        fc.coarse_face = f;
        for (int k = 0; k < n; ++k) {
          fc.nodes[k] = g[k];
          Index a = g[k];
          const int e = edge_between(el.topology, cs[k], cs[(k + 1) % n]);
          DFN_ASSERT(e >= 0, "a face edge is an edge of its cell");
          Index r = cell_rib[e];
          fc.ribs[k] = r;
          if (sk.ribs_[r].nodes[0] != a) fc.reversed |= std::uint8_t(1u << k);
        }
        sk.faces_.push_back(fc);
      } else {
        const Face& fc = sk.faces_[f];
        int p = 0;
        while (p < n && fc.nodes[p] != g[0]) ++p;
        same_direction = fc.nodes[(p + 1) % n] == g[1];
      }
      // The cell lies opposite its outward normal; flip when the stored loop runs the other way.
      const bool on_plus = !face_points_outward(el.topology, s) == same_direction;
      const int side = on_plus ? 0 : 1;
      Face& fc = sk.faces_[f];
      if (fc.polyhedra[side] != kNone) {
        std::ostringstream m;
        m << "coarse mesh: cell " << mesh.cell_tag(c) << " (" << to_string(el.topology)
          << ") and cell index " << fc.polyhedra[side]
          << " lie on the same side of their common face, or the face is shared by more than "
             "two cells (inverted or overlapping cells)";
        input_error(m.str());
      }
      fc.polyhedra[side] = ci;
      el.faces[j] = f;
      shell_side.push_back(std::uint8_t(side));
    }
    sk.coarse_.push_back(el);
  }
  sk.coarse_ribs_ = sk.ribs_.size();
  sk.coarse_faces_ = sk.faces_.size();

  // Rolodex rings (unsorted until an algorithm needs the order).
  sk.card_next_.assign(4 * sk.faces_.size(), kNone);
  for (Index f = 0; f < Index(sk.faces_.size()); ++f)
    for (int k = 0; k < sk.faces_[f].corner_count(); ++k) sk.link_card(card_of(f, k));

  // Domain boundary: the free side of faces with one cell.
  for (Face& fc : sk.faces_) {
    for (int s = 0; s < 2; ++s)
      if (fc.polyhedra[s] == kNone) fc.polyhedra[s] = kExterior;
  }
  // Boundary groups from the 2D cells.
  for (std::size_t c = 0; c < mesh.cell_count(); ++c) {
    if (cell_dimension(mesh.cell_types[c]) != 2) continue;
    const std::int64_t* cn = mesh.cell(c);
    const int n = mesh.cell_size(c);
    Index g[4];
    for (int k = 0; k < n; ++k) g[k] = Index(cn[k]);
    auto key = face_key(g, n);
    Index f = face_map.find(key.first, key.second);
    if (f == kNone) {
      ++sk.unmatched_surface_cells_;
      continue;
    }
    sk.faces_[f].boundary_physical = mesh.cell_physical[c];
  }

  // One polyhedron per coarse element; the element is convex by the coarse mesh's contract.
  sk.polyhedra_.reserve(volumes);
  sk.shells_.reserve(face_sides);
  std::size_t pos = 0;
  for (Index c = 0; c < Index(sk.coarse_.size()); ++c) {
    Polyhedron ph;
    ph.coarse = c;
    ph.shell_begin = Index(sk.shells_.size());
    const int nf = side_count(sk.coarse_[c].topology, 2);
    for (int j = 0; j < nf; ++j) sk.shells_.push_back(oriented(sk.coarse_[c].faces[j], shell_side[pos++]));
    ph.shell_end = Index(sk.shells_.size());
    sk.polyhedra_.push_back(ph);
  }

  // Coarse elements around each node.
  sk.node_coarse_offsets_.assign(sk.nodes_.size() + 1, 0);
  for (const CoarseElement& el : sk.coarse_)
    for (int k = 0; k < cell_node_count(el.topology); ++k) ++sk.node_coarse_offsets_[el.nodes[k] + 1];
  for (std::size_t i = 0; i < sk.nodes_.size(); ++i) sk.node_coarse_offsets_[i + 1] += sk.node_coarse_offsets_[i];
  sk.node_coarse_.resize(sk.node_coarse_offsets_.back());
  std::vector<Index> fill(sk.node_coarse_offsets_.begin(), sk.node_coarse_offsets_.end() - 1);
  for (Index c = 0; c < Index(sk.coarse_.size()); ++c) {
    const CoarseElement& el = sk.coarse_[c];
    for (int k = 0; k < cell_node_count(el.topology); ++k) sk.node_coarse_[fill[el.nodes[k]]++] = c;
  }
  return sk;
}

bool SkeletonMesh::is_coarse_skeleton(Index f) const {
  const Index cf = faces_[f].coarse_face;
  if (cf == kNone) return false;
  const Face& fc = faces_[cf];
  return fc.polyhedra[0] >= 0 && fc.polyhedra[1] >= 0 && fc.polyhedra[0] != fc.polyhedra[1];
}

std::vector<Index> SkeletonMesh::coarse_neighbours(Index c, int side) const {
  const CoarseElement& el = coarse_[c];
  const int dim = side_dimension(el.topology, side);
  // Sorted corner set of the side, packed in a small fixed array (at most 8 corners).
  struct Corners {
    Index v[8];
    int n = 0;
    bool operator==(const Corners& o) const { return n == o.n && std::equal(v, v + n, o.v); }
  };
  auto corners_of = [&](const CoarseElement& e, int s) {
    Corners k;
    for (auto i : side_corners(e.topology, s)) {
      if (k.n == 8) break;
      // Insertion sort: at most 8 values (std::sort here trips GCC 12's -Warray-bounds).
      int j = k.n++;
      const Index x = e.nodes[i];
      while (j > 0 && k.v[j - 1] > x) {
        k.v[j] = k.v[j - 1];
        --j;
      }
      k.v[j] = x;
    }
    return k;
  };
  const Corners want = corners_of(el, side);
  std::vector<Index> out;
  const Index first = want.v[0];
  for (Index i = node_coarse_offsets_[first]; i < node_coarse_offsets_[first + 1]; ++i) {
    const Index d = node_coarse_[i];
    if (d == c) continue;
    const CoarseElement& other = coarse_[d];
    // Neighbour through the side: `other` has a side of the same dimension with these corners.
    for (int s = first_side(other.topology, dim); s < first_side(other.topology, dim + 1); ++s)
      if (corners_of(other, s) == want) {
        out.push_back(d);
        break;
      }
  }
  std::sort(out.begin(), out.end());
  return out;
}

Index SkeletonMesh::find_youngest_rib(Index r, Index a, Index b) const {
  // Depth-first over r's refinement tree; children split r at their common node.
  Index stack[64];
  int top = 0;
  stack[top++] = r;
  while (top > 0) {
    const Rib& rb = ribs_[stack[--top]];
    if (rb.is_youngest()) {
      if ((rb.nodes[0] == a && rb.nodes[1] == b) || (rb.nodes[0] == b && rb.nodes[1] == a))
        return Index(&rb - ribs_.data());
      continue;
    }
    DFN_ASSERT(top + 2 <= 64, "rib refinement tree deeper than 32");
    stack[top++] = rb.first_child;
    stack[top++] = rb.first_child + 1;
  }
  return kNone;
}

void SkeletonMesh::youngest_faces(Index f, std::vector<Index>& out) const {
  const Face& fc = faces_[f];
  if (fc.is_youngest()) {
    out.push_back(f);
    return;
  }
  for (int k = 0; k < fc.child_count; ++k) youngest_faces(fc.first_child + k, out);
}

void SkeletonMesh::youngest_ribs(Index r, std::vector<Index>& out) const {
  const Rib& rb = ribs_[r];
  if (rb.is_youngest()) {
    out.push_back(r);
    return;
  }
  youngest_ribs(rb.first_child, out);
  youngest_ribs(rb.first_child + 1, out);
}

void SkeletonMesh::youngest_shell(Index p, std::vector<OrientedFace>& out) const {
  std::vector<Index> tmp;
  for (OrientedFace o : shell(p)) {
    tmp.clear();
    youngest_faces(face_of(o), tmp);
    for (Index f : tmp) out.push_back(oriented(f, side_of(o)));
  }
}

const kernel::Point3& SkeletonMesh::card_point(Card c) const {
  const Face& fc = faces_[face_of_card(c)];
  const int n = fc.corner_count();
  return nodes_[fc.nodes[(edge_of_card(c) + 2) % n]];
}

Card SkeletonMesh::previous_card(Card c) const {
  Card p = c;
  while (card_next_[p] != c) p = card_next_[p];
  return p;
}

int SkeletonMesh::rolodex_size(Index r) const {
  const Card first = ribs_[r].first_card;
  if (first == kNone) return 0;
  int n = 1;
  for (Card c = card_next_[first]; c != first; c = card_next_[c]) ++n;
  return n;
}

void SkeletonMesh::link_card(Card c) {
  Rib& rb = rib_to_change(rib_of_card(c));
  if (rb.first_card == kNone) {
    rb.first_card = c;
    card_to_change(c) = c;
  } else {
    card_to_change(c) = card_next_[rb.first_card];
    card_to_change(rb.first_card) = c;
  }
  rb.rolodex_sorted = false;
}

void SkeletonMesh::unlink_card(Card c) {
  Rib& rb = rib_to_change(rib_of_card(c));
  DFN_ASSERT(card_next_[c] != kNone, "unlinking a card that is not in a rolodex");
  if (card_next_[c] == c) {
    rb.first_card = kNone;
  } else {
    const Card p = previous_card(c);
    card_to_change(p) = card_next_[c];
    if (rb.first_card == c) rb.first_card = p;
  }
  card_to_change(c) = kNone;
  rb.rolodex_sorted = false;
}

void SkeletonMesh::sort_rolodex(Index r) {
  Rib& rb = rib_to_change(r);
  if (rb.first_card == kNone) {
    rb.rolodex_sorted = true;
    return;
  }
  std::vector<Card> cards;
  std::vector<kernel::Point3> points;
  Card c = rb.first_card;
  do {
    cards.push_back(c);
    points.push_back(card_point(c));
    c = card_next_[c];
  } while (c != rb.first_card);
  const kernel::DihedralOrder order(nodes_[rb.nodes[0]], nodes_[rb.nodes[1]], points[0]);
  std::vector<std::uint32_t> idx(cards.size());
  for (std::uint32_t i = 0; i < idx.size(); ++i) idx[i] = i;
  kernel::sort_around_axis(order, points, idx);
  for (std::size_t i = 0; i + 1 < idx.size(); ++i) {
    if (order.compare(points[idx[i]], points[idx[i + 1]]) == kernel::Comparison::Equal) {
      std::ostringstream m;
      m << "faces " << face_of_card(cards[idx[i]]) << " and " << face_of_card(cards[idx[i + 1]])
        << " overlap along rib " << r;
      throw kernel::AssertionError(m.str());
    }
  }
  for (std::size_t i = 0; i < idx.size(); ++i) card_to_change(cards[idx[i]]) = cards[idx[(i + 1) % idx.size()]];
  rb.first_card = cards[idx[0]];
  rb.rolodex_sorted = true;
}

void SkeletonMesh::sort_all_rolodexes() {
  for (Index r = 0; r < Index(ribs_.size()); ++r)
    if (!ribs_[r].rolodex_sorted && ribs_[r].is_youngest()) sort_rolodex(r);
}

Index SkeletonMesh::add_node(const kernel::Point3& p) {
  DFN_PRECONDITION(kernel::is_finite(p), "node coordinates are finite");
  nodes_.push_back(p);
  return Index(nodes_.size() - 1);
}

Index SkeletonMesh::new_rib(Index a, Index b, Index father) {
  DFN_ASSERT(a != b, "a rib joins two distinct nodes");
  Rib rb;
  rb.nodes = {a, b};
  rb.father = father;
  ribs_.push_back(rb);
  return Index(ribs_.size() - 1);
}

Index SkeletonMesh::split_rib(Index r, Index n) {
  DFN_PRECONDITION(ribs_[r].is_youngest(), "only youngest ribs are split");
  DFN_PRECONDITION(n >= 0 && std::size_t(n) < nodes_.size(), "split node exists");
  const Index a = ribs_[r].nodes[0], b = ribs_[r].nodes[1];
  DFN_PRECONDITION(n != a && n != b, "the split node is not an end of the rib");
  const Index first = new_rib(a, n, r);
  new_rib(n, b, r);
  Rib& split = rib_to_change(r);
  split.first_child = first;
  split.split_node = n;
  return first;
}

Index SkeletonMesh::refine_face(Index f, std::span<const FaceChild> children) {
  DFN_PRECONDITION(faces_[f].is_youngest(), "only youngest faces are refined");
  DFN_PRECONDITION(!children.empty() && children.size() < 256, "1 to 255 children");
  // Youngest descendants of the father's ribs: the candidates for child edges on its border.
  std::vector<Index> border;
  for (int k = 0; k < faces_[f].corner_count(); ++k) youngest_ribs(faces_[f].ribs[k], border);
  struct Interior {
    Index a, b, rib;
    int uses;
  };
  std::vector<Interior> interior;
  const Index first = Index(faces_.size());
  for (const FaceChild& ch : children) {
    DFN_PRECONDITION(ch.count == 3 || ch.count == 4, "children are triangles or quadrilaterals");
    Face fc;
    const Face& father = faces_[f];
    fc.topology = ch.count == 3 ? CellType::Triangle : CellType::Quadrangle;
    fc.father = f;
    fc.polyhedra = father.polyhedra;
    fc.coarse_face = father.coarse_face;
    fc.boundary_physical = father.boundary_physical;
    for (int k = 0; k < ch.count; ++k) {
      const Index a = ch.nodes[k], b = ch.nodes[(k + 1) % ch.count];
      fc.nodes[k] = a;
      Index r = kNone;
      for (Index br : border) {
        const Rib& rb = ribs_[br];
        if ((rb.nodes[0] == a && rb.nodes[1] == b) || (rb.nodes[0] == b && rb.nodes[1] == a)) {
          r = br;
          break;
        }
      }
      if (r == kNone) {
        for (Interior& in : interior)
          if ((in.a == a && in.b == b) || (in.a == b && in.b == a)) {
            r = in.rib;
            ++in.uses;
            break;
          }
      }
      if (r == kNone) {
        r = new_rib(a, b, kNone);
        interior.push_back({a, b, r, 1});
      }
      fc.ribs[k] = r;
      if (ribs_[r].nodes[0] != a) fc.reversed |= std::uint8_t(1u << k);
    }
    faces_.push_back(fc);
  }
  for ([[maybe_unused]] const Interior& in : interior)
    DFN_ASSERT(in.uses == 2, "an interior edge of a refined face is shared by two children");
  for (int k = 0; k < faces_[f].corner_count(); ++k) unlink_card(card_of(f, k));
  Face& father = face_to_change(f);
  father.first_child = first;
  father.child_count = std::uint8_t(children.size());
  card_next_.resize(4 * faces_.size(), kNone);
  for (Index c = first; c < Index(faces_.size()); ++c)
    for (int k = 0; k < faces_[c].corner_count(); ++k) link_card(card_of(c, k));
  return first;
}

Index SkeletonMesh::add_face(const FaceChild& corners, std::span<const Index> existing) {
  DFN_PRECONDITION(corners.count == 3 || corners.count == 4, "faces are triangles or quadrilaterals");
  DFN_PRECONDITION(int(existing.size()) == corners.count, "one rib entry per edge");
  Face fc;
  fc.topology = corners.count == 3 ? CellType::Triangle : CellType::Quadrangle;
  for (int k = 0; k < corners.count; ++k) {
    const Index a = corners.nodes[k], b = corners.nodes[(k + 1) % corners.count];
    Index r = existing[k];
    if (r == kNone) {
      r = new_rib(a, b, kNone);
    } else {
      DFN_PRECONDITION(ribs_[r].is_youngest(), "new faces use youngest ribs");
      DFN_PRECONDITION((ribs_[r].nodes[0] == a && ribs_[r].nodes[1] == b) ||
                           (ribs_[r].nodes[0] == b && ribs_[r].nodes[1] == a),
                       "the given rib joins the edge's corners");
    }
    fc.nodes[k] = a;
    fc.ribs[k] = r;
    if (ribs_[r].nodes[0] != a) fc.reversed |= std::uint8_t(1u << k);
  }
  faces_.push_back(fc);
  const Index f = Index(faces_.size() - 1);
  card_next_.resize(4 * faces_.size(), kNone);
  for (int k = 0; k < corners.count; ++k) link_card(card_of(f, k));
  return f;
}

Index SkeletonMesh::assemble_polyhedron(OrientedFace start, Index coarse, int fracture) {
  DFN_PRECONDITION(faces_[face_of(start)].is_youngest(), "polyhedra are assembled from youngest faces");
  const Index id = Index(polyhedra_.size());
  polyhedra_.push_back(Polyhedron{});
  Polyhedron ph;
  ph.coarse = coarse;
  ph.fracture = fracture;
  ph.shell_begin = Index(shells_.size());
  auto claim = [&](OrientedFace o) {
    Index& owner = face_to_change(face_of(o)).polyhedra[side_of(o)];
    if (owner == kExterior) throw kernel::AssertionError("polyhedron assembly reached the domain's exterior");
    if (owner >= 0 && owner != id) {
      polyhedron_to_change(owner).alive = false;
      if (ph.father == kNone) ph.father = owner;
    }
    owner = id;
  };
  std::vector<OrientedFace> stack{start};
  claim(start);
  while (!stack.empty()) {
    const OrientedFace o = stack.back();
    stack.pop_back();
    shells_.push_back(o);
    const Index f = face_of(o);
    const int s = side_of(o);
    for (int k = 0; k < faces_[f].corner_count(); ++k) {
      const Card card = card_of(f, k);
      const Index r = rib_of_card(card);
      if (!ribs_[r].rolodex_sorted) sort_rolodex(r);
      // Side 0 of a face aligned with its rib opens towards increasing angles (the normal is
      // the edge direction crossed with the in-face direction).
      const bool increasing = (s == 0) == card_aligned(card);
      const Card next = increasing ? card_next_[card] : previous_card(card);
      if (next == card) throw kernel::AssertionError("polyhedron assembly found a rib with one face");
      const Index g = face_of_card(next);
      const int sg = card_aligned(next) == !increasing ? 0 : 1;
      const Rib& rb = ribs_[r];
      const auto turn = increasing
          ? kernel::dihedral_turn(nodes_[rb.nodes[0]], nodes_[rb.nodes[1]], card_point(card), card_point(next))
          : kernel::dihedral_turn(nodes_[rb.nodes[1]], nodes_[rb.nodes[0]], card_point(card), card_point(next));
      if (turn == kernel::DihedralTurn::Zero) throw kernel::AssertionError("two faces overlap along a rib");
      if (turn == kernel::DihedralTurn::MoreThanPi) ph.convex = false;
      const OrientedFace og = oriented(g, sg);
      if (faces_[g].polyhedra[sg] == id) continue;
      claim(og);
      stack.push_back(og);
    }
  }
  ph.shell_end = Index(shells_.size());
  polyhedra_[id] = ph;
  return id;
}

Rib& SkeletonMesh::rib_to_change(Index r) {
  if (journal_.active && std::size_t(r) < journal_.ribs) journal_.ribs_before.emplace_back(r, ribs_[r]);
  return ribs_[r];
}

Face& SkeletonMesh::face_to_change(Index f) {
  if (journal_.active && std::size_t(f) < journal_.faces) journal_.faces_before.emplace_back(f, faces_[f]);
  return faces_[f];
}

Card& SkeletonMesh::card_to_change(Card c) {
  if (journal_.active && std::size_t(c) < journal_.cards) journal_.cards_before.emplace_back(c, card_next_[c]);
  return card_next_[c];
}

Polyhedron& SkeletonMesh::polyhedron_to_change(Index p) {
  if (journal_.active && std::size_t(p) < journal_.polyhedra)
    journal_.polyhedra_before.emplace_back(p, polyhedra_[p]);
  return polyhedra_[p];
}

void SkeletonMesh::begin_transaction() {
  DFN_PRECONDITION(!journal_.active, "one transaction at a time");
  journal_.active = true;
  journal_.nodes = nodes_.size();
  journal_.ribs = ribs_.size();
  journal_.faces = faces_.size();
  journal_.cards = card_next_.size();
  journal_.polyhedra = polyhedra_.size();
  journal_.shells = shells_.size();
}

void SkeletonMesh::rollback() {
  DFN_PRECONDITION(journal_.active, "rollback inside a transaction");
  // Newest first: an entry changed twice gets its value from before the first change.
  Journal& j = journal_;
  for (auto it = j.ribs_before.rbegin(); it != j.ribs_before.rend(); ++it) ribs_[it->first] = it->second;
  for (auto it = j.faces_before.rbegin(); it != j.faces_before.rend(); ++it) faces_[it->first] = it->second;
  for (auto it = j.cards_before.rbegin(); it != j.cards_before.rend(); ++it) card_next_[it->first] = it->second;
  for (auto it = j.polyhedra_before.rbegin(); it != j.polyhedra_before.rend(); ++it)
    polyhedra_[it->first] = it->second;
  nodes_.resize(j.nodes);
  ribs_.resize(j.ribs);
  faces_.resize(j.faces);
  card_next_.resize(j.cards);
  polyhedra_.resize(j.polyhedra);
  shells_.resize(j.shells);
  commit();
}

void SkeletonMesh::commit() {
  journal_.active = false;
  journal_.ribs_before.clear();
  journal_.faces_before.clear();
  journal_.cards_before.clear();
  journal_.polyhedra_before.clear();
}

Index SkeletonMesh::rolodex_disagreement(Index r) {
  const Rib& rb = ribs_[r];
  if (rb.first_card == kNone) return kNone;
  if (!rb.rolodex_sorted) sort_rolodex(r);
  const Card first = ribs_[r].first_card;
  Card c = first;
  // Bounded by the ring's size (is_valid checks it is a ring).
  do {
    const Card next = card_next_[c];
    // Between c and next (increasing angle): c's side facing increasing angles and next's
    // side facing decreasing ones (the convention of assemble_polyhedron).
    const int side_c = card_aligned(c) ? 0 : 1;
    const int side_next = card_aligned(next) ? 1 : 0;
    if (faces_[face_of_card(c)].polyhedra[side_c] != faces_[face_of_card(next)].polyhedra[side_next])
      return face_of_card(c);
    c = next;
  } while (c != first);
  return kNone;
}

bool SkeletonMesh::is_valid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  const Index nn = Index(nodes_.size());
  for (Index r = 0; r < Index(ribs_.size()); ++r) {
    const Rib& rb = ribs_[r];
    if (rb.nodes[0] < 0 || rb.nodes[0] >= nn || rb.nodes[1] < 0 || rb.nodes[1] >= nn || rb.nodes[0] == rb.nodes[1])
      return fail("rib " + std::to_string(r) + " has invalid nodes");
    if (!rb.is_youngest()) {
      const Rib& c0 = ribs_[rb.first_child];
      const Rib& c1 = ribs_[rb.first_child + 1];
      if (c0.father != r || c1.father != r || c0.nodes[0] != rb.nodes[0] || c0.nodes[1] != rb.split_node ||
          c1.nodes[0] != rb.split_node || c1.nodes[1] != rb.nodes[1])
        return fail("rib " + std::to_string(r) + " and its children disagree");
      if (rb.first_card != kNone) return fail("refined rib " + std::to_string(r) + " still has a rolodex");
    }
  }
  std::size_t youngest_cards = 0;
  for (Index f = 0; f < Index(faces_.size()); ++f) {
    const Face& fc = faces_[f];
    const int n = fc.corner_count();
    for (int k = 0; k < n; ++k) {
      const Index a = fc.nodes[k], b = fc.nodes[(k + 1) % n];
      if (a < 0 || a >= nn) return fail("face " + std::to_string(f) + " has an invalid node");
      const Rib& rb = ribs_[fc.ribs[k]];
      const bool rev = (fc.reversed >> k) & 1;
      if (rb.nodes[rev ? 1 : 0] != a || rb.nodes[rev ? 0 : 1] != b)
        return fail("face " + std::to_string(f) + " edge " + std::to_string(k) + " disagrees with its rib");
      if (fc.is_youngest()) {
        if (!rb.is_youngest())
          return fail("youngest face " + std::to_string(f) + " uses refined rib " + std::to_string(fc.ribs[k]));
        if (card_next_[card_of(f, k)] == kNone)
          return fail("youngest face " + std::to_string(f) + " is missing from a rolodex");
        ++youngest_cards;
      } else if (card_next_[card_of(f, k)] != kNone) {
        return fail("refined face " + std::to_string(f) + " is still in a rolodex");
      }
    }
    if (!fc.is_youngest())
      for (int c = 0; c < fc.child_count; ++c)
        if (faces_[fc.first_child + c].father != f)
          return fail("face " + std::to_string(f) + " and its children disagree");
    if (fc.is_youngest()) {
      for (int s = 0; s < 2; ++s) {
        const Index p = fc.polyhedra[s];
        if (p == kExterior) continue;
        if (p < 0 || p >= Index(polyhedra_.size()) || !polyhedra_[p].alive)
          return fail("youngest face " + std::to_string(f) + " side " + std::to_string(s) +
                      " has no live polyhedron");
      }
      if (fc.polyhedra[0] == fc.polyhedra[1])
        return fail("face " + std::to_string(f) + " has the same polyhedron on both sides");
    }
  }
  // Rolodex rings: each youngest rib's ring holds cards of that rib only.
  std::size_t ring_cards = 0;
  for (Index r = 0; r < Index(ribs_.size()); ++r) {
    const Rib& rb = ribs_[r];
    if (rb.first_card == kNone) continue;
    Card c = rb.first_card;
    std::size_t guard = 0;
    do {
      if (rib_of_card(c) != r) return fail("rolodex of rib " + std::to_string(r) + " holds a foreign card");
      ++ring_cards;
      c = card_next_[c];
      if (++guard > card_next_.size()) return fail("rolodex of rib " + std::to_string(r) + " is not a ring");
    } while (c != rb.first_card);
  }
  if (ring_cards != youngest_cards) return fail("rolodex rings and youngest faces disagree");
  // Live polyhedra: closed shells, each edge used once in each direction, faces point back.
  std::size_t shell_sides = 0, owned_sides = 0;
  std::unordered_map<Index, int> balance;
  std::vector<OrientedFace> ys;
  for (Index p = 0; p < Index(polyhedra_.size()); ++p) {
    if (!polyhedra_[p].alive) continue;
    ys.clear();
    youngest_shell(p, ys);
    balance.clear();
    for (OrientedFace o : ys) {
      const Face& fc = faces_[face_of(o)];
      if (fc.polyhedra[side_of(o)] != p)
        return fail("polyhedron " + std::to_string(p) + " lists face " + std::to_string(face_of(o)) +
                    " whose side belongs to another");
      // Outward loop: the face's own loop when the polyhedron is on side 1.
      const bool forward = side_of(o) == 1;
      for (int k = 0; k < fc.corner_count(); ++k) {
        const bool along = !((fc.reversed >> k) & 1);
        balance[fc.ribs[k]] += along == forward ? 1 : -1;
      }
    }
    for (const auto& [r, b] : balance)
      if (b != 0)
        return fail("shell of polyhedron " + std::to_string(p) + " is not closed at rib " + std::to_string(r));
    shell_sides += ys.size();
  }
  for (const Face& fc : faces_)
    if (fc.is_youngest())
      for (int s = 0; s < 2; ++s) owned_sides += fc.polyhedra[s] >= 0;
  if (shell_sides != owned_sides) return fail("polyhedron shells and face sides disagree");
  return true;
}

void face_triangles(const Face& f, std::vector<std::array<Index, 3>>& out) {
  if (f.corner_count() == 3) {
    out.push_back({f.nodes[0], f.nodes[1], f.nodes[2]});
    return;
  }
  const std::array<std::int64_t, 4> ids{f.nodes[0], f.nodes[1], f.nodes[2], f.nodes[3]};
  for (const auto& t : quad_triangles(quad_diagonal(ids))) out.push_back({f.nodes[t[0]], f.nodes[t[1]], f.nodes[t[2]]});
}

void outward_shell_triangles(const SkeletonMesh& mesh, Index p, std::vector<OrientedFace>& shell,
                             std::vector<std::array<Index, 3>>& out) {
  shell.clear();
  out.clear();
  mesh.youngest_shell(p, shell);
  for (OrientedFace o : shell) {
    const std::size_t before = out.size();
    face_triangles(mesh.face(face_of(o)), out);
    // Side 0 is where the normal points: there the face's own order is inward.
    if (side_of(o) == 0)
      for (std::size_t k = before; k < out.size(); ++k) std::swap(out[k][1], out[k][2]);
  }
}

}  // namespace dfn::mesher
