// Fidelity of each fracture surface after insertion: its area against the area its polygon
// has inside the domain, and the largest distance of its vertices to the plane. The
// partial rule that reads these is incomplete_fractures (two_scale_mesh.cpp); the bound is
// derived in docs/mesher.md ("partial fractures").
#include <algorithm>
#include <cmath>
#include <numbers>

#include "dfnkit/kernel/polygon_area.h"
#include "dfnkit/mesh/polygon_area_in_mesh.h"
#include "parallel.h"
#include "two_scale_steps.h"

namespace dfn::mesher {

namespace {

double triangle_area(const kernel::Point3& a, const kernel::Point3& b, const kernel::Point3& c) {
  return kernel::norm_inexact(kernel::cross_inexact(kernel::sub_inexact(b, a), kernel::sub_inexact(c, a))) / 2;
}

}  // namespace

double largest_snap_distance(const Parameters& parameters, double rib_length) {
  // A TolDist snap moves a point to a rib end within tol_dist of it; a TolAngle snap moves
  // it along its rib by at most tan(tol_angle) x the rib's length (intersection_points.cpp).
  return std::max(parameters.tol_dist, std::tan(std::min(parameters.tol_angle, 1.4)) * rib_length);
}

void measure_fracture_areas(const Mesh& coarse, const TwoScaleState& state, const Parameters& parameters,
                            InsertionReport& report) {
  const DomainIndex domain(coarse);
  const SkeletonMesh& sk = state.skeleton;
  // One fracture per task, each writing its own stats.
  for_each_chunk(std::min(state.fractures.size(), report.fractures.size()), 1, [&](std::size_t i, std::size_t, std::size_t) {
    const Fracture& f = state.fractures[i];
    FractureStats& fs = report.fractures[i];
    fs.surface_area = 0;
    fs.max_plane_distance = 0;
    const kernel::Point3 n = f.polygon.normal_inexact();
    const kernel::Point3& origin = f.polygon.plane().a();
    for (const Tri& t : state.surfaces[i].triangles) {
      fs.surface_area += triangle_area(sk.node(t[0]), sk.node(t[1]), sk.node(t[2]));
      for (Index v : t)
        fs.max_plane_distance = std::max(fs.max_plane_distance,
                                         std::fabs(kernel::dot_inexact(n, kernel::sub_inexact(sk.node(v), origin))));
    }
    const DomainArea inside = domain.polygon_area(f.polygon);
    fs.allowed_area = f.limit == FractureLimit::Truncated ? 0 : inside.area;
    fs.area_ratio = fs.allowed_area > 0 ? fs.surface_area / fs.allowed_area : 1;
    // Every point of the surface's boundary lies within one snap of where exact insertion
    // puts it (rib ends never move, and a rib lies in a coarse cell the polygon crosses):
    // the boundary moves inwards by at most s, which removes at most perimeter x s + pi s^2.
    const double s = largest_snap_distance(parameters, inside.largest_cell_diameter);
    fs.area_deficit_bound = kernel::polygon_perimeter_inexact(f.polygon) * s + std::numbers::pi * s * s +
                            1e-9 * fs.allowed_area;
  });
}

}  // namespace dfn::mesher
