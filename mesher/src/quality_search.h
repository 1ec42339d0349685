#pragma once
// The position search shared by smoothing, sliding (quality_smoothing.cpp) and the edge
// split (quality_split.cpp). Private to the mesher.
#include "quality_ops.h"

namespace dfn::mesher::quality {

/// A sliding node's plane and the sign its constrained fan (Scratch::fan) must keep.
struct SlideConstraint {
  const SlidePlane* plane = nullptr;
  kernel::Sign sign = kernel::Sign::Zero;
};

/// The best position of the moving node of s.moving, from p0 where the star's worst gamma
/// is `old` (tetrahedron `worst` of s.moving the worst): each smoothing target at each of
/// kMoveSteps, a sliding node's displacement projected into its plane and its fan kept
/// unfolded, the winner lifted exactly onto the plane and checked again. Returns the best
/// worst gamma above `old` (the position in best_p), or -1 when none is valid and better.
/// At most 3 x |kMoveSteps| + 1 evaluations of the star.
double best_position(const QualityMesh& m, Scratch& s, const Point3& p0, double old, std::size_t worst,
                     const SlideConstraint* slide, Point3& best_p);

}  // namespace dfn::mesher::quality
