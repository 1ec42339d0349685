// The clauses of check_two_scale_mesh on the tetrahedra and their faces (two_scale_check_detail.h).

#include <algorithm>
#include <limits>
#include <tuple>

#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/orient.h"
#include "dfnkit/kernel/quality.h"
#include "dfnkit/kernel/rolodex.h"
#include "two_scale_check_detail.h"

namespace dfn::io::detail {

using dfn::kernel::Sign;
using dfn::kernel::orient3d;

void collect_tetrahedra(CheckData& d, Report& out) {
  const Mesh& fine = d.fine;
  if (fine.node_count() >= std::size_t(std::numeric_limits<u32>::max()))
    throw dfn::kernel::InputError("two-scale check: the mesh has " + std::to_string(fine.node_count()) +
                                  " nodes; at most 4294967294 are supported");
  for (std::size_t c = 0; c < fine.cell_count(); ++c) {
    const CellType t = fine.cell_types[c];
    if (cell_dimension(t) != 3) continue;
    if (t != CellType::Tetrahedron) {
      ++out.r.non_tetrahedra;
      out.problem("non_tet", d.cell_name(i64(c)) + " is not a tetrahedron (a two-scale fine mesh has only tetrahedra)");
      continue;
    }
    d.tets.push_back(i64(c));
  }
  out.r.tetrahedra = d.tets.size();
  if (d.tets.size() >= (std::size_t(1) << 30))
    throw dfn::kernel::InputError("two-scale check: the mesh has " + std::to_string(d.tets.size()) +
                                  " tetrahedra; at most 2^30 - 1 are supported");
  // The coarse id: cell_coarse_id when present and >= 0, else the entity tag - 1 (.msh).
  d.coarse_id.assign(d.tets.size(), -1);
  for (std::size_t t = 0; t < d.tets.size(); ++t) {
    const std::size_t c = std::size_t(d.tets[t]);
    if (!fine.cell_coarse_id.empty() && fine.cell_coarse_id[c] >= 0) d.coarse_id[t] = fine.cell_coarse_id[c];
    else if (fine.cell_entity[c] > 0) d.coarse_id[t] = i64(fine.cell_entity[c]) - 1;
  }
}

void check_tetrahedra(const CheckData& d, Report& out) {
  for (std::size_t t = 0; t < d.tets.size(); ++t) {
    const i64 c = d.tets[t];
    const i64* n = d.tet(t);
    const Point3 &a = d.P(n[0]), &b = d.P(n[1]), &p = d.P(n[2]), &q = d.P(n[3]);
    if (orient3d(a, b, p, q) != Sign::Positive) {
      ++out.r.inverted_tetrahedra;
      out.problem("inverted", d.cell_name(c) + " is inverted or degenerate (exact orientation <= 0), nodes " + pt(a) +
                                  " " + pt(b) + " " + pt(p) + " " + pt(q));
    }
    if (d.coarse_id[t] < 0) {
      ++out.r.unknown_coarse_id;
      out.problem("no_coarse_id", d.cell_name(c) + " has no coarse id (no coarse_id data, entity tag " +
                                      std::to_string(d.fine.cell_entity[std::size_t(c)]) + ")");
    }
    out.r.fine_volume += dfn::kernel::tetrahedron_volume_inexact(a, b, p, q);
  }
}

std::pair<std::size_t, std::size_t> FaceIndex::find(i64 a, i64 b, i64 c) const {
  const auto lo = recs.begin() + std::ptrdiff_t(offsets[std::size_t(a)]);
  const auto hi = recs.begin() + std::ptrdiff_t(offsets[std::size_t(a) + 1]);
  auto it = std::lower_bound(lo, hi, std::pair<i64, i64>{b, c}, [](const Rec& r, const std::pair<i64, i64>& k) {
    return std::pair<i64, i64>{r.b, r.c} < k;
  });
  auto jt = it;
  while (jt != hi && jt->b == b && jt->c == c) ++jt;
  return {std::size_t(it - recs.begin()), std::size_t(jt - recs.begin())};
}

u32 FaceIndex::face_of(i64 a, i64 b, i64 c) const {
  const auto s = sorted3(a, b, c);
  if (s[0] == s[1] || s[1] == s[2]) return kNoNeighbour;
  const auto [f, l] = find(s[0], s[1], s[2]);
  return f == l ? kNoNeighbour : recs[f].face;
}

// Calls f(first, last) for each run of records of one face, bucket by bucket.
template <class F>
void for_each_face(const FaceIndex& fx, F&& f) {
  for (std::size_t a = 0; a + 1 < fx.offsets.size(); ++a) {
    const auto hi = fx.recs.begin() + std::ptrdiff_t(fx.offsets[a + 1]);
    for (auto i = fx.recs.begin() + std::ptrdiff_t(fx.offsets[a]); i != hi;) {
      auto j = i;
      while (j != hi && j->b == i->b && j->c == i->c) ++j;
      f(i64(a), i, j);
      i = j;
    }
  }
}

// Bucket by smallest node, sort buckets, pair up.
void build_face_index(CheckData& d) {
  FaceIndex& fx = d.faces;
  const std::size_t N = d.fine.node_count(), T = d.tets.size();
  const auto face = [&](std::size_t t, int l) {
    const i64* n = d.tet(t);
    const int* f = d.tet_faces.nodes[l];
    return sorted3(n[f[0]], n[f[1]], n[f[2]]);
  };
  fx.offsets.assign(N + 1, 0);
  for (std::size_t t = 0; t < T; ++t)
    for (int l = 0; l < 4; ++l) ++fx.offsets[std::size_t(face(t, l)[0]) + 1];
  for (std::size_t i = 0; i < N; ++i) fx.offsets[i + 1] += fx.offsets[i];
  fx.recs.resize(4 * T);
  std::vector<std::uint64_t> pos(fx.offsets.begin(), fx.offsets.end() - 1);
  for (std::size_t t = 0; t < T; ++t)
    for (int l = 0; l < 4; ++l) {
      const auto s = face(t, l);
      fx.recs[pos[std::size_t(s[0])]++] = {u32(s[1]), u32(s[2]), u32(4 * t + std::size_t(l))};
    }
  std::vector<std::uint64_t>().swap(pos);
  for (std::size_t a = 0; a < N; ++a)
    std::sort(fx.recs.begin() + std::ptrdiff_t(fx.offsets[a]), fx.recs.begin() + std::ptrdiff_t(fx.offsets[a + 1]),
              [](const FaceIndex::Rec& x, const FaceIndex::Rec& y) {
                return std::tie(x.b, x.c, x.face) < std::tie(y.b, y.c, y.face);
              });
  fx.neighbour.assign(4 * T, kNoNeighbour);
  for_each_face(fx, [&](i64, auto i, auto j) {
    if (j - i == 2) {
      fx.neighbour[i->face] = (i + 1)->face;
      fx.neighbour[(i + 1)->face] = i->face;
    } else if (j - i > 2) {
      for (auto k = i; k != j; ++k) fx.neighbour[k->face] = kManyNeighbours;
    }
  });
}

void check_face_sharing(const CheckData& d, Report& out) {
  for_each_face(d.faces, [&](i64 a, auto i, auto j) {
    const auto uses = j - i;
    if (uses == 2) {
      ++out.r.interior_faces;
    } else if (uses == 1) {
      ++out.r.boundary_faces;
    } else {
      ++out.r.overshared_faces;
      out.problem("overshared", d.face_name(a, i->b, i->c) + " is shared by " + std::to_string(uses) +
                                    " tetrahedra (first " + d.cell_name(d.tets[i->face / 4]) + ")");
    }
  });
}

void check_boundary_surface(const CheckData& d, Report& out) {
  struct BEdge {
    i64 lo, hi, a, b, p;
    u32 face;
  };
  std::vector<BEdge> be;
  for (std::size_t f = 0; f < d.faces.neighbour.size(); ++f) {
    if (d.faces.neighbour[f] != kNoNeighbour) continue;
    const auto n = d.face_nodes(f);
    for (int k = 0; k < 3; ++k) {
      const i64 a = n[std::size_t(k)], b = n[std::size_t(k + 1) % 3], p = n[std::size_t(k + 2) % 3];
      be.push_back({std::min(a, b), std::max(a, b), a, b, p, u32(f)});
    }
  }
  std::sort(be.begin(), be.end(),
            [](const BEdge& x, const BEdge& y) { return std::tie(x.lo, x.hi, x.face) < std::tie(y.lo, y.hi, y.face); });
  for (std::size_t i = 0; i < be.size();) {
    std::size_t j = i;
    while (j < be.size() && be[j].lo == be[i].lo && be[j].hi == be[i].hi) ++j;
    const std::string en = d.edge_name({be[i].lo, be[i].hi});
    const auto two_faces = [&] {
      return d.cell_name(d.tets[be[i].face / 4]) + " and " + d.cell_name(d.tets[be[i + 1].face / 4]);
    };
    if (j - i != 2) {
      ++out.r.open_boundary_edges;
      out.problem("open_boundary", "boundary " + en + " lies on " + std::to_string(j - i) +
                                       " boundary faces, not 2: the boundary is not a closed surface there");
    } else if (be[i].a == be[i + 1].a) {
      ++out.r.misoriented_boundary_edges;
      out.problem("misoriented_boundary", "boundary " + en + ": its two boundary faces (of " + two_faces() +
                                              ") run it the same way");
    } else {
      const Point3 &a = d.P(be[i].a), &b = d.P(be[i].b), &p = d.P(be[i].p), &q = d.P(be[i + 1].p);
      if (a != b && !dfn::kernel::are_collinear(a, b, p) && !dfn::kernel::are_collinear(a, b, q) &&
          dfn::kernel::dihedral_turn(a, b, p, q) == dfn::kernel::DihedralTurn::Zero) {
        ++out.r.folded_boundary_edges;
        out.problem("folded_boundary", "boundary " + en + ": two boundary faces (of " + two_faces() + ") overlap");
      }
    }
    i = j;
  }
}

}  // namespace dfn::io::detail
