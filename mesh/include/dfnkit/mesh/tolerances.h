#pragma once
/// \file tolerances.h
/// The user tolerances' defaults (thesis 3.2.6), written once for every layer: the mesher's
/// parameters, the two-scale check, the configuration reader's documentation and the
/// command line. They are the original tool's defaults, used when neither the thesis JSON
/// configuration nor the command line gives a value.

namespace dfn {

/// TolDist (length units): an intersection point closer than this to a rib end snaps to
/// that end; also how close two fractures must come to count as touching.
inline constexpr double kDefaultTolDist = 1e-4;

/// TolAngle (radians): an intersection point that would make an angle of a refined face's
/// child smaller than this snaps to the nearer end of its rib.
inline constexpr double kDefaultTolAngle = 1e-4;

}  // namespace dfn
