#pragma once
/// \file parameters.h
/// Everything the mesher can be told, in one struct: the user tolerances of thesis 3.2.6,
/// the bound of the dihedral check (3.3.2), the thresholds of the volume stage (3.7) and of
/// the break-down into tetrahedra, the group names, TetGen's quality flag and a progress
/// callback. build_two_scale_mesh (two_scale_mesh.h) and insert_fracture
/// (fracture_insertion.h) take it as it is; TwoScaleOptions and InsertionOptions are its
/// names there.

#include <functional>
#include <string>

#include "dfnkit/mesh/group_names.h"
#include "dfnkit/mesh/tolerances.h"

namespace dfn::mesher {

/// Group names written: dfnkit's (docs/mesher.md) or the original tool's, for its consumers.
using OutputNames = GroupNames;

/// Default of Parameters::min_dihedral, radians.
inline constexpr double kDefaultMinDihedral = 0.0;

/// The mesher's parameters. An aggregate: the first fields can be given in order
/// (`Parameters{tol_dist, tol_angle, min_dihedral}`), the others by name.
struct Parameters {
  /// TolDist (thesis 3.2.6), length units: an intersection point closer than this to a rib
  /// end snaps to that end. Also the distance under which two fractures count as touching
  /// (intersections, thesis 3.5).
  double tol_dist = kDefaultTolDist;
  /// TolAngle (thesis 3.2.6), radians: an intersection point that would make an angle of a
  /// refined face's child smaller than this snaps to the nearer end of its rib. 0 turns it off.
  double tol_angle = kDefaultTolAngle;
  /// Radians: the smallest internal dihedral angle a meshed sub-polygon may make with the
  /// shell of its polyhedron, around the sub-polygon's edges (thesis 3.3.2). A polyhedron
  /// whose cut would go below it (or whose cut cannot be meshed at all) is broken down into
  /// tetrahedra and its cut meshed again inside them. 0 only retries cuts that cannot be
  /// meshed; negative never retries (the cut is then meshed as it is, or left out).
  double min_dihedral = kDefaultMinDihedral;
  /// Dimensionless (Gmsh gamma, 0 to 1): the smallest gamma a cone may have when a
  /// polyhedron is broken down into the cones from one apex for the retry (thesis 3.3.2).
  double min_apex_gamma = 1e-3;
  /// Dimensionless (Gmsh gamma): a cone tiling of a polyhedron (from a shell vertex or an
  /// interior point, thesis 3.7) whose worst gamma reaches this is used without trying
  /// TetGen; below it, the interior apexes are tried after the vertices.
  double cone_gamma = 0.05;
  /// Dimensionless: a cone tiling is also used without trying TetGen when its worst gamma
  /// reaches this times the worst quality (Gmsh alpha) of the shell's triangles. A
  /// tetrahedron on a thin triangle is thin whatever its fourth corner, so no tiling that
  /// keeps the shell does much better than that (measured: TetGen's is about 1.0-1.2 times
  /// it). Below both thresholds, TetGen's mesh is compared and the better one kept.
  double cone_ratio = 0.3;
  /// Dimensionless, relative to a fracture's diameter (its bounding box's longest side): the
  /// margin, beyond 2 tol_dist, of the bounding boxes that skip fracture pairs obviously
  /// apart before the exact contact test (thesis 3.5). It covers the corners' lift onto the
  /// canonical plane (at most the planarity tolerance, 1e-6 of the diameter). It only skips
  /// work: the contact itself is decided exactly.
  double contact_box_margin = 1e-5;
  /// The names of the output groups.
  OutputNames names = OutputNames::Dfnkit;
  /// Quality refinement inside polyhedra (TetGen -q with interior points only); the cone
  /// tilings are then not tried.
  bool quality = false;
  /// The quality pass after the volume mesh (improve_quality, docs/mesher.md): flips,
  /// smoothing, sliding and sliver splits where gamma is below optimize_gamma. On by default.
  bool optimize = true;
  /// Count: the most sweeps the quality pass makes over its tetrahedra below optimize_gamma
  /// (each visits each of them once; a sweep after the first only visits those near a change).
  int optimize_passes = 3;
  /// Dimensionless (Gmsh gamma): tetrahedra below it, and their neighbourhoods, are worked on
  /// by the quality pass, and no operation may add tetrahedra below it. 0.1, the threshold of
  /// the goals (issue 10: at most 1 % below 0.1): 0.3 also raises the mean but costs about
  /// four times as much on thesis Table 4.2 (docs/benchmarks.md).
  double optimize_gamma = 0.1;
  /// Count: worker threads of the parallel stages (contacts, volume meshing, output groups,
  /// quality measure; docs/mesher.md), which run in an arena of this many; 0: all cores.
  /// The mesh and the stats (but their times and memory) are the same for every value.
  int threads = 0;
  /// Called with a short line at each stage and after each fracture (may be empty).
  std::function<void(const std::string&)> progress;
};

}  // namespace dfn::mesher
