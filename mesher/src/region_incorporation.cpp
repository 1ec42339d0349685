// Thesis Algorithm 3.3.3 (TryFaceIncorporation) taken to several faces: a sub-polygon whose
// loop bounds a region of its polyhedron's shell that lies on the fracture already (faces of
// an earlier coplanar fracture, or a coarse face that earlier fractures refined) is that
// region, not new triangles on top of it.
#include <algorithm>

#include "dfnkit/kernel/plane_distance.h"
#include "insertion_steps.h"

namespace dfn::mesher::detail {
namespace {

using RibUse = std::pair<Index, std::uint32_t>;  // a rib and the shell position of a face using it

// The shell positions reached from `start` without crossing a loop rib, if every face met is
// flat (each corner, loop nodes included, within flat_tol of the plane); else empty.
std::vector<std::uint32_t> flat_region(const SkeletonMesh& m, const kernel::PlaneClassifier& plane, double flat_tol,
                                       const std::vector<OrientedFace>& shell, const std::vector<RibUse>& uses,
                                       const std::vector<Index>& loop_ribs, std::uint32_t start) {
  auto is_loop_rib = [&](Index r) { return std::binary_search(loop_ribs.begin(), loop_ribs.end(), r); };
  std::vector<std::uint8_t> seen(shell.size(), 0);
  std::vector<std::uint32_t> region, stack{start};
  seen[start] = 1;
  // Each shell position is pushed once: the walk is bounded by the shell's size.
  while (!stack.empty()) {
    const std::uint32_t i = stack.back();
    stack.pop_back();
    region.push_back(i);
    const Face& fc = m.face(face_of(shell[i]));
    for (int k = 0; k < fc.corner_count(); ++k) {
      const Index n = fc.nodes[k];
      if (kernel::compare_plane_distance(plane, m.node(n), flat_tol) == kernel::Comparison::Larger) return {};
    }
    for (int k = 0; k < fc.corner_count(); ++k) {
      if (is_loop_rib(fc.ribs[k])) continue;
      const auto range = std::equal_range(uses.begin(), uses.end(), RibUse{fc.ribs[k], 0},
                                          [](const RibUse& a, const RibUse& b) { return a.first < b.first; });
      for (auto it = range.first; it != range.second; ++it)
        if (!seen[it->second]) {
          seen[it->second] = 1;
          stack.push_back(it->second);
        }
    }
  }
  // The loop must be the region's whole boundary: each loop rib borders it exactly once.
  for (Index r : loop_ribs) {
    const auto range = std::equal_range(uses.begin(), uses.end(), RibUse{r, 0},
                                        [](const RibUse& a, const RibUse& b) { return a.first < b.first; });
    int inside = 0;
    for (auto it = range.first; it != range.second; ++it) inside += seen[it->second];
    if (inside != 1) return {};
  }
  return region;
}

}  // namespace

bool try_region_incorporation(const SkeletonMesh& m, const Fracture& f, Index P, const std::vector<Index>& nodes,
                              const std::vector<Index>& ribs, std::vector<Index>& faces) {
  if (ribs.empty()) return false;
  // On the fracture means within rounding (the rounding floor of the loop's extent, which
  // moves intersection points at any tolerance, TolDist 0 included), not within TolDist,
  // for the loop's nodes too: faces that snapping merely brought near the plane, or whose
  // corners it snapped to, are not flat, and taking them would lay the surface along the
  // shell.
  double extent = 0;
  for (Index n : nodes) extent = std::max(extent, kernel::distance_inexact(m.node(n), m.node(nodes[0])));
  const double flat_tol = kRoundingFloor * extent;
  std::vector<OrientedFace> shell;
  m.youngest_shell(P, shell);
  std::vector<RibUse> uses;
  for (std::uint32_t i = 0; i < shell.size(); ++i) {
    const Face& fc = m.face(face_of(shell[i]));
    for (int k = 0; k < fc.corner_count(); ++k) uses.push_back({fc.ribs[k], i});
  }
  std::sort(uses.begin(), uses.end());
  std::vector<Index> loop_ribs = ribs;
  std::sort(loop_ribs.begin(), loop_ribs.end());
  loop_ribs.erase(std::unique(loop_ribs.begin(), loop_ribs.end()), loop_ribs.end());
  const auto starts = std::equal_range(uses.begin(), uses.end(), RibUse{ribs[0], 0},
                                       [](const RibUse& a, const RibUse& b) { return a.first < b.first; });
  for (auto it = starts.first; it != starts.second; ++it) {
    const auto region = flat_region(m, f.polygon.plane(), flat_tol, shell, uses, loop_ribs, it->second);
    if (region.empty()) continue;
    faces.clear();
    for (std::uint32_t i : region) faces.push_back(face_of(shell[i]));
    std::sort(faces.begin(), faces.end());
    return true;
  }
  return false;
}

}  // namespace dfn::mesher::detail
