#pragma once
// Shared by the mesher's tests: the volume a polyhedron's youngest shell encloses, by the
// divergence theorem with outward loops, independent of the mesher's own bookkeeping except
// the side bit of each oriented face.
#include <algorithm>
#include <vector>

#include "dfnkit/mesher/skeleton_mesh.h"

namespace dfn::mesher::test {

inline double shell_volume(const SkeletonMesh& sk, Index p) {
  std::vector<OrientedFace> ys;
  sk.youngest_shell(p, ys);
  double v = 0;
  for (OrientedFace o : ys) {
    const Face& f = sk.face(face_of(o));
    std::vector<kernel::Point3> loop;
    for (int k = 0; k < f.corner_count(); ++k) loop.push_back(sk.node(f.nodes[k]));
    if (side_of(o) == 0) std::reverse(loop.begin(), loop.end());  // outward
    for (std::size_t k = 1; k + 1 < loop.size(); ++k) {
      const auto& a = loop[0];
      const auto& b = loop[k];
      const auto& c = loop[k + 1];
      v += (a.x * (b.y * c.z - b.z * c.y) - a.y * (b.x * c.z - b.z * c.x) + a.z * (b.x * c.y - b.y * c.x)) / 6;
    }
  }
  return v;
}

}  // namespace dfn::mesher::test
