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

/// The best position of the moving node of s.moving, from p0 (tetrahedron `worst` of
/// s.moving the worst there), better() than `old`: each smoothing target at each of
/// kMoveSteps, a sliding node's displacement projected into its plane and its fan kept
/// unfolded, the winner lifted exactly onto the plane and checked again. Returns whether one
/// was found (the position in best_p, its gammas in s.gammas, in s.moving's order). At most
/// 3 x |kMoveSteps| + 2 evaluations of the star.
bool best_position(const QualityMesh& m, Scratch& s, const Point3& p0, const SetQuality& old, std::size_t worst,
                   const SlideConstraint* slide, Point3& best_p);

/// The cheaper search after a split: only the mean ideal apex, at the first two steps.
bool split_position(const QualityMesh& m, Scratch& s, const Point3& p0, const SetQuality& old, Point3& best_p);

}  // namespace dfn::mesher::quality
