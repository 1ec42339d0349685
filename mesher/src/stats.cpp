// The quality of the fine mesh (Gmsh's gamma, as the thesis' tables) and the stats as JSON.
#include <sstream>

#include "dfnkit/kernel/quality.h"
#include "two_scale_steps.h"

namespace dfn::mesher {

QualityReport measure_quality(const TwoScaleState& state) {
  const auto& nodes = state.mesh.nodes;
  kernel::QualityHistogram hist;
  for (const auto& t : state.tets)
    hist.add(kernel::tetrahedron_gamma_gmsh(nodes[t[0]], nodes[t[1]], nodes[t[2]], nodes[t[3]]));
  QualityReport report;
  report.gamma_min = hist.min();
  report.gamma_mean = hist.mean();
  for (int k = 0; k < 20; ++k) report.gamma_histogram[k] = hist.bin(k);
  return report;
}

std::string stats_to_json(const TwoScaleStats& s) {
  std::ostringstream o;
  o.precision(17);
  auto esc = [](const std::string& x) {
    std::string r;
    for (char c : x) {
      if (c == '"' || c == '\\') r += '\\';
      if (static_cast<unsigned char>(c) < 0x20) { r += ' '; continue; }
      r += c;
    }
    return r;
  };
  o << "{\n  \"seconds\": {\"skeleton\": " << s.seconds_skeleton << ", \"fractures\": " << s.seconds_fractures
    << ", \"intersections\": " << s.seconds_intersections << ", \"volumes\": " << s.seconds_volumes
    << ", \"output\": " << s.seconds_output << "},\n";
  o << "  \"coarse\": {\"elements\": " << s.coarse_elements << ", \"nodes\": " << s.coarse_nodes << "},\n";
  o << "  \"polyhedra\": {\"final\": " << s.polyhedra << ", \"untouched_elements\": " << s.untouched_elements
    << ", \"vertex_stars\": " << s.star_polyhedra << ", \"centre_stars\": " << s.centre_star_polyhedra << ", \"meshed_by_tetgen\": " << s.tetgen_polyhedra << ", \"steiner_points\": " << s.steiner_points
    << ", \"non_convex\": " << s.non_convex_polyhedra << "},\n";
  o << "  \"counts\": {\"nodes\": " << s.nodes << ", \"tetrahedra\": " << s.tetrahedra
    << ", \"fracture_triangles\": " << s.fracture_triangles << ", \"fracture_boundary_edges\": " << s.boundary_edges
    << ", \"intersection_edges\": " << s.intersection_edges << ", \"coarse_skeleton_triangles\": "
    << s.skeleton_triangles << ", \"domain_boundary_triangles\": " << s.domain_boundary_triangles << "},\n";
  o << "  \"quality\": {\"measure\": \"gamma (Gmsh)\", \"min\": " << s.gamma_min << ", \"mean\": " << s.gamma_mean
    << ", \"bin_width\": 0.05, \"histogram\": [";
  for (int k = 0; k < 20; ++k) o << (k ? ", " : "") << s.gamma_histogram[k];
  o << "]},\n  \"fractures\": [";
  for (std::size_t i = 0; i < s.fractures.size(); ++i) {
    const auto& f = s.fractures[i];
    o << (i ? ",\n    " : "\n    ") << "{\"index\": " << f.index << ", \"limit\": \"" << f.limit << "\", \"seconds\": "
      << f.seconds << ", \"straddling_ribs\": " << f.straddling_ribs << ", \"in_bounds_ribs\": " << f.in_bounds_ribs
      << ", \"no_rib_crossing\": " << (f.no_rib_crossing ? "true" : "false")
      << ", \"cut_polyhedra\": " << f.cut_polyhedra << ", \"split_ribs\": " << f.split_ribs
      << ", \"snapped_points\": " << f.snapped_points << ", \"angle_snaps\": " << f.angle_snaps << ", \"refined_faces\": " << f.refined_faces
      << ", \"sub_polygons\": " << f.sub_polygons << ", \"collapsed_sub_polygons\": " << f.collapsed_sub_polygons
      << ", \"incorporated_faces\": " << f.incorporated_faces << ", \"new_triangles\": " << f.new_triangles
      << ", \"retried_polyhedra\": " << f.retried_polyhedra << ", \"retried_for_angle\": " << f.retried_for_angle
      << ", \"surface_triangles\": " << f.surface_triangles << ", \"boundary_edges\": " << f.boundary_edges << "}";
  }
  o << (s.fractures.empty() ? "" : "\n  ") << "],\n  \"intersections\": [";
  for (std::size_t i = 0; i < s.intersections.size(); ++i) {
    const auto& x = s.intersections[i];
    o << (i ? ",\n    " : "\n    ") << "{\"fractures\": [" << x.i << ", " << x.j << "], \"contact\": \"" << x.contact
      << "\", \"distance\": " << x.distance << ", \"edges\": " << x.edges << ", \"problem\": \"" << esc(x.problem)
      << "\"}";
  }
  o << (s.intersections.empty() ? "" : "\n  ") << "],\n  \"warnings\": [";
  for (std::size_t i = 0; i < s.warnings.size(); ++i) o << (i ? ", " : "") << "\"" << esc(s.warnings[i]) << "\"";
  o << "]\n}\n";
  return o.str();
}

}  // namespace dfn::mesher
