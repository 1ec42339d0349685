#pragma once
/// \file plane_lift.h
/// A point put onto a plane along one coordinate axis, rounded once: how a node that slides
/// within a fracture's or a face's plane (the mesher's quality pass) gets its coordinates.
///
/// The two coordinates other than `axis` are kept as they are; the `axis` coordinate is the
/// plane's exact value there, rounded to the nearest double. The result is therefore off the
/// plane by at most half an ulp of that coordinate along the axis, and its distance to the
/// plane is at most that times |n_axis| / |n| <= 1: at most 2^-53 |coordinate|.

#include <optional>

#include "dfnkit/kernel/plane_classifier.h"
#include "dfnkit/kernel/point.h"

namespace dfn::kernel {

/// The axis (0, 1, 2) along which a point is lifted onto the plane through a, b, c: the
/// largest component of the rounded normal, provided the exact normal's component there is
/// nonzero (exactly: the triangle's projection on the other two axes is not flat). Returns
/// -1 when even that axis' exact component is 0 (only for nearly collinear a, b, c).
int lift_axis(const Point3& a, const Point3& b, const Point3& c);

/// The point of the plane through plane.a(), b(), c() whose coordinates other than `axis`
/// are p's, its `axis` coordinate computed exactly and rounded once to nearest. nullopt when
/// the plane's normal has an exactly zero component along `axis` (no such point), or when the
/// rounded coordinate is not finite.
std::optional<Point3> lift_onto_plane(const PlaneClassifier& plane, int axis, const Point3& p);

}  // namespace dfn::kernel
