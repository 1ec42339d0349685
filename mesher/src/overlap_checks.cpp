// Exact checks of one attempt at a fracture as a whole. Each cut is checked where it is made
// (sub_polygons.cpp, fracture_surface.cpp), but snapping and the rounding floor move nodes
// that several cuts share, and two cuts that pass alone can still make polyhedra that
// overlap: a new face inside a neighbour, or a shell that passes through itself. A volume
// mesh of such polyhedra has overlapping tetrahedra (or TetGen refuses it), so the attempt is
// refused here and snapping backs off.
#include <algorithm>
#include <array>
#include <sstream>

#include "dfnkit/kernel/orient.h"
#include "dfnkit/kernel/triangle_pair.h"
#include "insertion_steps.h"

namespace dfn::mesher::detail {
namespace {

// Faces the attempt added (pieces of the surface, and the cones of a break-down), as
// opposed to the children of refined faces, which tile their fathers.
bool added_face(const SkeletonMesh& m, Index g, Index first_face) {
  return g >= first_face && m.face(g).father == kNone;
}

// The ribs of the faces made from `first_face` on and of the shells of the polyhedra made
// from `first_polyhedron` on: every rib whose rolodex or owners the attempt changed.
std::vector<Index> touched_ribs(const SkeletonMesh& m, Index first_face, Index first_polyhedron) {
  std::vector<Index> ribs;
  auto add = [&](const Face& fc) {
    for (int k = 0; k < fc.corner_count(); ++k) ribs.push_back(fc.ribs[k]);
  };
  for (Index g = first_face; g < Index(m.face_count()); ++g)
    if (m.face(g).is_youngest()) add(m.face(g));
  std::vector<OrientedFace> shell;
  for (Index p = first_polyhedron; p < Index(m.polyhedron_count()); ++p) {
    if (!m.polyhedron(p).alive) continue;
    shell.clear();
    m.youngest_shell(p, shell);
    for (OrientedFace o : shell) add(m.face(face_of(o)));
  }
  std::sort(ribs.begin(), ribs.end());
  ribs.erase(std::unique(ribs.begin(), ribs.end()), ribs.end());
  return ribs;
}

using Box = std::array<Point3, 2>;

Box box_of(const SkeletonMesh& m, const std::array<Index, 3>& t) {
  Box b{m.node(t[0]), m.node(t[0])};
  for (int k = 1; k < 3; ++k) {
    const Point3& p = m.node(t[k]);
    b[0] = {std::min(b[0].x, p.x), std::min(b[0].y, p.y), std::min(b[0].z, p.z)};
    b[1] = {std::max(b[1].x, p.x), std::max(b[1].y, p.y), std::max(b[1].z, p.z)};
  }
  return b;
}

// Two triangles of polyhedron p's shell that meet other than as neighbours on a surface
// (or one flat new triangle, twice), as its index pair; {-1, -1} when the shell is an embedded
// surface.
std::array<int, 2> shell_self_contact(const SkeletonMesh& m, Index p, Index first_face,
                                      std::vector<OrientedFace>& shell, std::vector<std::array<Index, 3>>& tris) {
  outward_shell_triangles(m, p, shell, tris);
  // Which triangles come from faces the attempt added: the others tile faces that were
  // checked when they were added (or are coarse), and nodes never move.
  std::vector<std::uint8_t> is_new;
  for (OrientedFace o : shell) {
    const std::uint8_t fresh = added_face(m, face_of(o), first_face);
    is_new.insert(is_new.end(), std::size_t(m.face(face_of(o)).corner_count() - 2), fresh);
  }
  const int n = int(tris.size());
  std::vector<Box> boxes(tris.size());
  std::vector<int> fresh;
  for (int i = 0; i < n; ++i) {
    const auto& t = tris[std::size_t(i)];
    boxes[std::size_t(i)] = box_of(m, t);
    if (!is_new[std::size_t(i)]) continue;
    if (kernel::are_collinear(m.node(t[0]), m.node(t[1]), m.node(t[2]))) return {i, i};
    fresh.push_back(i);
  }
  auto meet = [&](const Box& u, const Box& v) {
    return !(v[0].x > u[1].x || u[0].x > v[1].x || v[0].y > u[1].y || u[0].y > v[1].y || v[0].z > u[1].z ||
             u[0].z > v[1].z);
  };
  // Each new triangle against every other (a new pair once): the new ones are the few pieces
  // of this cut, the old ones can be many, on planes where a sweep along one axis would meet
  // them all.
  for (int i : fresh)
    for (int j = 0; j < n; ++j) {
      if (j == i || (is_new[std::size_t(j)] && j < i) || !meet(boxes[std::size_t(i)], boxes[std::size_t(j)])) continue;
      const auto &a = tris[std::size_t(i)], &b = tris[std::size_t(j)];
      if (kernel::triangle_pair_contact(m.node(a[0]), m.node(a[1]), m.node(a[2]), m.node(b[0]), m.node(b[1]),
                                        m.node(b[2])) == kernel::TrianglePairContact::Overlapping)
        return {i, j};
    }
  return {-1, -1};
}

std::string edge_text(const Point3& a, const Point3& b) {
  std::ostringstream where;
  where.precision(17);
  where << "(" << a.x << ", " << a.y << ", " << a.z << ") - (" << b.x << ", " << b.y << ", " << b.z << ")";
  return where.str();
}

// The polyhedron that existed before the attempt and that new polyhedron q (made from
// `first_polyhedron` on) replaced, or kNone. Bounded by the attempt's polyhedra.
Index old_ancestor(const SkeletonMesh& m, Index q, Index first_polyhedron) {
  while (q != kNone && q >= first_polyhedron) q = m.polyhedron(q).father;
  return q;
}

// Refuses the attempt. With snapping, the snaps to `near` are declined; without, the old
// polyhedra `split` whose cut overlapped are broken down to tetrahedra first next time (thesis
// 3.3.2); with nothing new to change, or on the final attempt, the fracture is refused.
void refuse(const Fracture& f, SnapBackoff& backoff, const std::vector<Point3>& near, const std::vector<Index>& split,
            const std::string& why) {
  if (!backoff.final()) {
    if (!backoff.exact()) backoff.blame(near);
    for (Index p : split)
      if (p != kNone && !backoff.breaks_down(p)) backoff.blame_polyhedron(p);
    if (!backoff.failed()) backoff.blame({});
    throw AttemptRefused{};
  }
  fracture_error(f, why + "; lower TolDist or TolAngle");
}

}  // namespace

void refuse_overlaps(SkeletonMesh& m, const Fracture& f, Index first_face, Index first_polyhedron,
                     SnapBackoff& backoff) {
  for (Index r : touched_ribs(m, first_face, first_polyhedron)) {
    const Index g = m.rolodex_disagreement(r);
    if (g == kNone) continue;
    const Face& fc = m.face(g);
    const Point3 &a = m.node(m.rib(r).nodes[0]), &b = m.node(m.rib(r).nodes[1]);
    std::vector<Point3> near{a, b};
    for (int k = 0; k < fc.corner_count(); ++k) near.push_back(m.node(fc.nodes[k]));
    std::vector<Index> split;
    const Card first = m.rib(r).first_card;
    Card c = first;
    do {  // bounded by the ring
      for (Index q : m.face(face_of_card(c)).polyhedra)
        if (q >= first_polyhedron) split.push_back(old_ancestor(m, q, first_polyhedron));
      c = m.next_card(c);
    } while (c != first);
    refuse(f, backoff, near, split, "its surface overlaps a neighbouring polyhedron along the edge " + edge_text(a, b));
  }
  std::vector<OrientedFace> shell;
  std::vector<std::array<Index, 3>> tris;
  for (Index p = first_polyhedron; p < Index(m.polyhedron_count()); ++p) {
    if (!m.polyhedron(p).alive) continue;
    const auto pair = shell_self_contact(m, p, first_face, shell, tris);
    if (pair[0] < 0) continue;
    std::vector<Point3> near;
    for (int i : pair)
      for (Index n : tris[std::size_t(i)]) near.push_back(m.node(n));
    const auto& t = tris[std::size_t(pair[0])];
    refuse(f, backoff, near, {old_ancestor(m, p, first_polyhedron)},
           "a polyhedron it makes in coarse element " + std::to_string(m.polyhedron(p).coarse) +
               " has a shell that meets itself near " + edge_text(m.node(t[0]), m.node(t[1])));
  }
}

}  // namespace dfn::mesher::detail
