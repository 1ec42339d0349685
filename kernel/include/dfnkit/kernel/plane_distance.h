#pragma once
/// \file plane_distance.h
/// The distance of a point to a fracture's plane against a tolerance, decided exactly: what
/// "within TolDist of the plane" means when a face is taken onto a fracture as it lies.

#include "dfnkit/kernel/plane_classifier.h"
#include "dfnkit/kernel/point.h"
#include "dfnkit/kernel/sign.h"

namespace dfn::kernel {

/// The Euclidean distance from p to the plane compared with tol >= 0 (throws InputError for
/// a negative or non-finite tol). A point on the plane compares Equal with tol 0.
Comparison compare_plane_distance(const PlaneClassifier& plane, const Point3& p, double tol);

}  // namespace dfn::kernel
