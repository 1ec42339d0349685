#include "dfnkit/io/two_scale_check.h"

#include <charconv>
#include <sstream>

#include "two_scale_check_detail.h"

namespace dfn::io {

bool FractureSurfaceReport::ok() const {
  return non_triangles == 0 && not_tet_faces == 0 && duplicate_triangles == 0 && nonmanifold_edges == 0 &&
         vertices_beyond_tol == 0 && !partial && hole_rim_edges == 0 && boundary_non_lines == 0 && boundary_duplicates == 0 &&
         boundary_missing == 0 && boundary_extra == 0 && boundary_not_tet_edges == 0;
}

bool IntersectionReport::ok() const {
  return non_lines == 0 && duplicates == 0 && not_on_i == 0 && not_on_j == 0 && not_tet_edges == 0 &&
         is_simple_path();
}

bool TwoScaleCheckReport::ok() const {
  for (const auto& f : fractures)
    if (!f.ok()) return false;
  for (const auto& x : intersections)
    if (!x.ok()) return false;
  return non_tetrahedra == 0 && inverted_tetrahedra == 0 && degenerate_tetrahedra == 0 && missing_intersections == 0 && unknown_coarse_id == 0 && overshared_faces == 0 &&
         open_boundary_edges == 0 && misoriented_boundary_edges == 0 && folded_boundary_edges == 0 &&
         coarse_nonconvex_elements == 0 && coarse_id_out_of_range == 0 && empty_coarse_elements == 0 &&
         vertices_outside_coarse == 0 && boundary_faces_off_coarse_boundary == 0 && volume_mismatches == 0 &&
         orphan_boundary_groups == 0 && intersections_with_missing_fracture == 0 &&
         (has_skeleton_group || skeleton_expected == 0) && skeleton_missing == 0 && skeleton_extra == 0 &&
         skeleton_duplicates == 0 && boundary_missing == 0 && boundary_extra == 0 && boundary_duplicates == 0 &&
         fractures_without_group.empty() && misnamed_groups == 0;
}

namespace detail {

std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  return std::string(buf, r.ptr);
}

std::string pt(const Point3& p) {
  std::string s(1, '(');  // appends, not "(" + ...: GCC 12 warns falsely on that (-Wrestrict)
  s += num(p.x);
  s += ", ";
  s += num(p.y);
  s += ", ";
  s += num(p.z);
  s += ')';
  return s;
}

std::string CheckData::node_name(i64 i) const {
  return "node " + std::to_string(fine.node_tag(std::size_t(i))) + " " + pt(P(i));
}
std::string CheckData::cell_name(i64 c) const {
  return std::string(to_string(fine.cell_types[std::size_t(c)])) + " " + std::to_string(fine.cell_tag(std::size_t(c)));
}
std::string CheckData::face_name(i64 a, i64 b, i64 c) const {
  return "face " + pt(P(a)) + " " + pt(P(b)) + " " + pt(P(c));
}
std::string CheckData::edge_name(const Edge& e) const {
  return "edge " + pt(P(e.first)) + " - " + pt(P(e.second));
}

}  // namespace detail

// The clauses run in this order, which is the order of the problem lines.
TwoScaleCheckReport check_two_scale_mesh(const Mesh& fine, const TwoScaleCheckOptions& options) {
  using namespace detail;
  TwoScaleCheckReport r;
  r.tol_dist = options.tol_dist;
  Report out(r, options.max_messages_per_kind);
  CheckData d(fine, options);

  // (a, b) the tetrahedra and their faces.
  collect_tetrahedra(d, out);
  check_tetrahedra(d, out);
  build_face_index(d);
  check_face_sharing(d, out);
  check_boundary_surface(d, out);

  // (b, c) against the coarse mesh.
  if (options.coarse) {
    build_coarse_mesh(d);
    check_coarse_cells(d, out);
    check_containment(d, out);
    check_volumes(d, out);
    check_boundary_on_coarse_boundary(d, out);
  }

  // (d) to (h) the groups.
  classify_groups(d, out);
  FractureEdges fe = check_fracture_surfaces(d, out);
  check_fracture_boundaries(d, fe, out);
  check_intersections(d, fe, out);
  note_unlisted_shared_edges(d, fe, out);
  check_group_edges_are_tet_edges(d, fe, out);
  check_skeleton_and_domain_boundary(d, out);
  check_against_fracture_list(d, fe, out);

  // (i) to (k) fidelity and quality.
  check_fracture_fidelity(d, fe, out);
  check_contacts(d, fe, out);
  check_quality(d, out);
  return r;
}

namespace {

// "min 0.0123 mean 0.61 (12 tets), < 0.1: 3" and the histogram's non-empty bins.
std::string quality_line(const char* name, const kernel::QualityHistogram& h) {
  using detail::num;
  std::string s = std::string("  ") + name + ": " + std::to_string(h.count()) + " tetrahedra";
  if (h.count() == 0) return s + "\n";
  s += ", min " + num(h.min()) + ", mean " + num(h.mean()) + ", below 0.1: " + std::to_string(h.bin(0) + h.bin(1));
  if (h.negative()) s += ", negative: " + std::to_string(h.negative());
  s += "; histogram (bins of 0.05):";
  for (int k = 0; k < kernel::QualityHistogram::bin_count; ++k) s += " " + std::to_string(h.bin(k));
  return s + "\n";
}

}  // namespace

std::string format_quality(const TwoScaleCheckReport& r) {
  std::string s = "quality: " + std::to_string(r.degenerate_tetrahedra) + " near-degenerate tetrahedra (gamma below " +
                  detail::num(r.min_gamma) + ")\n";
  s += quality_line("gamma", r.gamma);
  s += quality_line("gamma at fractures", r.gamma_at_fractures);
  s += quality_line("gamma elsewhere", r.gamma_elsewhere);
  s += quality_line("SICN", r.sicn);
  s += quality_line("SICN at fractures", r.sicn_at_fractures);
  s += quality_line("SICN elsewhere", r.sicn_elsewhere);
  return s;
}

std::string format_report(const TwoScaleCheckReport& r) {
  using detail::num;
  std::ostringstream s;
  s << "two-scale mesh: " << r.tetrahedra << " tetrahedra (" << r.non_tetrahedra << " other 3D cells, "
    << r.inverted_tetrahedra << " inverted or degenerate, " << r.unknown_coarse_id << " without coarse id), volume "
    << num(r.fine_volume) << "\n";
  s << "faces: " << r.interior_faces << " interior, " << r.boundary_faces << " boundary, " << r.overshared_faces
    << " shared by more than two tetrahedra; boundary surface: " << r.open_boundary_edges << " open, "
    << r.misoriented_boundary_edges << " misoriented, " << r.folded_boundary_edges << " folded edges\n";
  if (r.coarse_checked) {
    s << "coarse: " << r.coarse_elements << " elements, volume " << num(r.coarse_volume) << "; "
      << r.empty_coarse_elements << " without fine tetrahedra, " << r.coarse_id_out_of_range
      << " fine coarse ids out of range, " << r.vertices_outside_coarse << " fine vertices outside their element (" << r.vertices_within_rounding
      << " more within rounding), "
      << r.boundary_faces_off_coarse_boundary << " fine boundary faces off the coarse boundary ("
      << r.boundary_faces_within_rounding << " on it within rounding), "
      << r.coarse_nonconvex_elements << " non-convex elements, " << r.coarse_nonplanar_faces << " non-planar faces\n";
    s << "volumes: " << r.volume_mismatches << " mismatches (relative tolerance " << num(kVolumeRelativeTolerance)
      << "), worst relative difference " << num(r.worst_volume_relative_difference) << " at coarse element "
      << r.worst_volume_element << "\n";
  }
  s << "coarse_skeleton: " << (r.has_skeleton_group ? "" : "no group, ") << r.skeleton_triangles << " triangles, "
    << r.skeleton_expected << " expected, " << r.skeleton_missing << " missing, " << r.skeleton_extra << " extra, "
    << r.skeleton_duplicates << " duplicated\n";
  s << "domain boundary:";
  if (r.boundary_groups.empty()) s << " (no named group)";
  for (const auto& g : r.boundary_groups) s << ' ' << g;
  s << "; " << r.boundary_triangles << " cells, " << r.boundary_missing << " faces missing, " << r.boundary_extra
    << " extra, " << r.boundary_duplicates << " duplicated\n";
  for (const auto& f : r.fractures) {
    s << f.name << " (tag " << f.tag << "): " << f.triangles << " triangles, " << f.vertices << " vertices";
    if (f.plane_known)
      s << ", " << f.vertices_on_plane << " exactly on the plane, max distance to the plane "
        << num(f.max_plane_distance) << " (" << f.vertices_beyond_tol << " beyond tol_dist " << num(r.tol_dist) << " and the TolAngle allowance, " << f.vertices_angle_snapped
      << " within that allowance)";
    s << "; " << f.not_tet_faces << " not tet faces, " << f.duplicate_triangles << " duplicated, "
      << f.nonmanifold_edges << " non-manifold edges\n";
    if (f.area_checked)
      s << "  area: " << num(f.surface_area) << " of " << num(f.allowed_area) << " inside the domain (ratio "
        << num(f.area_ratio) << ", limit " << f.limit << ", deficit bound " << num(f.area_deficit_bound) << ")"
        << (f.partial ? " PARTIAL" : "") << "; " << f.hole_rim_edges << " hole rim edges\n";
    else if (!f.limit.empty())
      s << "  area: " << num(f.surface_area) << " (limit " << f.limit << ": not compared)\n";
    s << "  boundary: " << f.surface_boundary_edges << " surface boundary edges, "
      << (f.has_boundary_group ? std::to_string(f.boundary_group_edges) + " in the group" : std::string("no group"))
      << ", " << f.boundary_missing << " missing, " << f.boundary_extra << " extra, " << f.boundary_not_tet_edges
      << " not tet edges\n";
  }
  for (const auto& x : r.intersections)
    s << x.name << " (tag " << x.tag << "): " << x.edges << " edges in " << x.pieces << " pieces, " << x.end_nodes
      << " end nodes, " << x.branch_nodes << " branch nodes" << (x.is_simple_path() ? " (a simple path)" : "")
      << "; " << x.not_on_i << " off fracture " << x.i << ", " << x.not_on_j << " off fracture " << x.j << ", "
      << x.not_tet_edges << " not tet edges\n";
  if (r.unlisted_shared_edges)
    s << "edges shared by two fracture surfaces in no intersection group (notes): " << r.unlisted_shared_edges << "\n";
  if (r.fractures_checked) {
    s << "fracture list: " << r.fractures_without_group.size() << " fractures without a surface group";
    for (int i : r.fractures_without_group) s << ' ' << i;
    s << "; " << r.groups_not_in_list.size() << " surface groups not in the list";
    for (int i : r.groups_not_in_list) s << ' ' << i;
    s << "\n";
  }
  if (r.fractures_checked)
    s << "contacts: " << r.contacts << " pairs in contact along a segment inside the domain, " << r.missing_intersections
      << " without an intersection group\n";
  s << format_quality(r);
  if (r.misnamed_groups) s << "misnamed groups: " << r.misnamed_groups << "\n";
  for (const auto& n : r.notes) s << "note: " << n << "\n";
  for (const auto& p : r.problems) s << "problem: " << p << "\n";
  s << (r.ok() ? "two-scale check: ok\n" : "two-scale check: FAILED\n");
  return s.str();
}

}  // namespace dfn::io
