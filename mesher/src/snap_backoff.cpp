// Snapping backed off where exact checks refuse it (thesis 3.2.6, made safe): the snap
// targets a fracture may not use, and those a failed cut blames.
#include <algorithm>
#include <tuple>

#include "insertion_steps.h"

namespace dfn::mesher::detail {
namespace {

bool lexicographic(const Point3& a, const Point3& b) { return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z); }

}  // namespace

bool SnapBackoff::allows(const Point3& p) const {
  if (exact_) return false;
  return !std::binary_search(declined_.begin(), declined_.end(), p, lexicographic);
}

void SnapBackoff::blame(const std::vector<Point3>& targets) {
  failed_ = true;
  if (targets.empty()) blame_all_ = true;
  blamed_.insert(blamed_.end(), targets.begin(), targets.end());
}

void SnapBackoff::blame_polyhedron(Index p) {
  failed_ = true;
  blamed_polyhedra_.push_back(p);
}

bool SnapBackoff::breaks_down(Index p) const {
  return std::binary_search(broken_down_.begin(), broken_down_.end(), p);
}

void SnapBackoff::next_attempt(bool last) {
  std::size_t added = 0;
  if (!exact_) {
    for (const Point3& p : blamed_)
      if (allows(p)) {
        declined_.insert(std::upper_bound(declined_.begin(), declined_.end(), p, lexicographic), p);
        ++added;
      }
  }
  for (Index p : blamed_polyhedra_)
    if (!breaks_down(p)) {
      broken_down_.insert(std::upper_bound(broken_down_.begin(), broken_down_.end(), p), p);
      ++added;
    }
  if (last || (exact_ && (blame_all_ || added == 0))) final_ = true;
  else if (blame_all_ || added == 0) exact_ = true;
  blamed_.clear();
  blamed_polyhedra_.clear();
  failed_ = blame_all_ = false;
}

std::vector<Point3> snap_targets(const SkeletonMesh& m, const Scratch& s, const std::vector<CutFace>& cfs) {
  std::vector<Point3> out;
  for (const CutFace& cf : cfs)
    for (Index r : {cf.rib_in, cf.rib_out})
      if (s.rib_snapped[r]) out.push_back(m.node(s.rib_point[r]));
  return out;
}

bool blame_snaps(const SkeletonMesh& m, Scratch& s, const std::vector<CutFace>& cfs) {
  if (!s.backoff || s.backoff->exact() || s.backoff->final()) return false;
  const std::vector<Point3> targets = snap_targets(m, s, cfs);
  if (targets.empty()) return false;
  s.backoff->blame(targets);
  return true;
}

}  // namespace dfn::mesher::detail
