// The clauses of check_two_scale_mesh that hold the fracture surfaces against the polygons
// (two_scale_check_detail.h): area and holes (i), and an intersection group for every
// contact (j). The bounds are derived in docs/mesher.md ("partial fractures").

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/fracture_polygon.h"
#include "dfnkit/kernel/orient.h"
#include "dfnkit/kernel/polygon_area.h"
#include "dfnkit/kernel/polygon_intersection.h"
#include "two_scale_check_detail.h"

namespace dfn::io::detail {

using dfn::kernel::FracturePolygon;
using dfn::kernel::Point3;

double snap_allowance(const TwoScaleCheckOptions& options, double edge) {
  return options.tol_dist + 2 * std::tan(std::min(options.tol_angle, 1.4)) * edge;
}

namespace {

// The listed fracture's polygon (its reader validated it: accepted as it is).
FracturePolygon listed_polygon(const FractureSpec& spec) {
  try {
    return FracturePolygon(spec.corners, dfn::kernel::PolygonOptions{1.0});
  } catch (const dfn::kernel::PolygonError& err) {
    throw dfn::kernel::InputError("two-scale check: fracture " + std::to_string(spec.index) + ": " + err.what());
  }
}

double point_segment_distance(const Point3& p, const Point3& a, const Point3& b) {
  using namespace dfn::kernel;
  const Point3 ab = sub_inexact(b, a), ap = sub_inexact(p, a);
  const double l2 = dot_inexact(ab, ab);
  const double t = l2 > 0 ? std::clamp(dot_inexact(ap, ab) / l2, 0.0, 1.0) : 0.0;
  return distance_inexact(p, {a.x + t * ab.x, a.y + t * ab.y, a.z + t * ab.z});
}

// Is v inside the polygon (its projection, exactly), farther than s from the polygon's
// edges, and farther than s from the domain boundary along each axis?
bool deep_inside(const CheckData& d, const FracturePolygon& poly, const Point3& v, double s) {
  const int u = (poly.projection_axis() + 1) % 3, w = (poly.projection_axis() + 2) % 3;
  const int o = to_int(poly.projected_orientation());
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Point3& a = poly.corner(k);
    const Point3& b = poly.corner(poly.next(k));
    if (o * to_int(dfn::kernel::orient2d(a[u], a[w], b[u], b[w], v[u], v[w])) <= 0) return false;
    if (point_segment_distance(v, a, b) <= s) return false;
  }
  for (int axis = 0; axis < 3; ++axis)
    for (const double sign : {-1.0, 1.0}) {
      Point3 q = v;
      (axis == 0 ? q.x : axis == 1 ? q.y : q.z) += sign * s;
      if (!d.domain->contains(q)) return false;
    }
  return true;
}

// Edges of the fine mesh's boundary faces, sorted.
std::vector<Edge> boundary_face_edges(const CheckData& d) {
  std::vector<Edge> e;
  for (std::size_t f = 0; f < d.faces.neighbour.size(); ++f) {
    if (d.faces.neighbour[f] != kNoNeighbour) continue;
    const auto n = d.face_nodes(f);
    e.insert(e.end(), {edge(n[0], n[1]), edge(n[1], n[2]), edge(n[0], n[2])});
  }
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end()), e.end());
  return e;
}

// Area and holes of one recovered or extended fracture.
void check_one(const CheckData& d, const FracturePolygon& poly, const std::vector<Edge>& boundary, const std::vector<Edge>& on_domain_boundary,
               FractureSurfaceReport& fr, Report& out) {
  fr.area_checked = true;
  const DomainArea inside = d.domain->polygon_area(poly);
  fr.allowed_area = inside.area;
  fr.area_ratio = fr.allowed_area > 0 ? fr.surface_area / fr.allowed_area : 1;
  const double s = snap_allowance(d.options, inside.largest_cell_diameter);
  fr.area_deficit_bound =
      dfn::kernel::polygon_perimeter_inexact(poly) * s + std::numbers::pi * s * s + 1e-9 * fr.allowed_area;
  if (fr.allowed_area - fr.surface_area > fr.area_deficit_bound) {
    fr.partial = true;
    out.problem("partial", fr.name + " (limit " + fr.limit + ") is partial: area " + num(fr.surface_area) + " of " +
                               num(fr.allowed_area) + " that its polygon has inside the domain (ratio " +
                               num(fr.area_ratio) + "; snapping explains a deficit of " + num(fr.area_deficit_bound) +
                               ")");
  }
  for (const Edge& e : boundary) {
    if (std::binary_search(on_domain_boundary.begin(), on_domain_boundary.end(), e)) continue;
    if (!deep_inside(d, poly, d.P(e.first), s) || !deep_inside(d, poly, d.P(e.second), s)) continue;
    ++fr.hole_rim_edges;
    out.problem("hole_rim", "boundary " + d.edge_name(e) + " of " + fr.name +
                                " lies inside its polygon, farther than " + num(s) +
                                " (the snapping bound) from the polygon's edges and the domain boundary: a hole");
  }
}

}  // namespace

void check_fracture_fidelity(CheckData& d, const FractureEdges& fe, Report& out) {
  if (!d.options.fractures) return;
  if (d.options.coarse) d.domain.emplace(*d.options.coarse);
  else d.domain.emplace(d.fine);
  const std::vector<Edge> on_domain_boundary = boundary_face_edges(d);
  for (const FractureSpec& spec : d.options.fractures->fractures) {
    const auto it = fe.surface_of.find(spec.index);
    if (it == fe.surface_of.end()) continue;  // reported by check_against_fracture_list
    FractureSurfaceReport& fr = out.r.fractures[it->second];
    const FractureLimit limit = d.options.limit.value_or(spec.limit);
    fr.limit = to_string(limit);
    // A truncated surface stops up to a cell short of the polygon's edges by design: only
    // its emptiness would count, and the list clause reports a missing group.
    if (limit == FractureLimit::Truncated) continue;
    check_one(d, listed_polygon(spec), fe.surface_boundary[it->second], on_domain_boundary, fr, out);
  }
}

namespace {

using Box = std::array<double, 6>;

Box polygon_box(const FracturePolygon& p, double margin) {
  Box b{1e300, 1e300, 1e300, -1e300, -1e300, -1e300};
  for (const Point3& c : p.corners())
    for (int k = 0; k < 3; ++k) b[k] = std::min(b[k], c[k]), b[k + 3] = std::max(b[k + 3], c[k]);
  margin += 2 * p.max_corner_offset_inexact();
  for (int k = 0; k < 3; ++k) b[k] -= margin, b[k + 3] += margin;
  return b;
}

// The segment the mesher approximates by an intersection group (intersections.cpp), if any.
std::optional<std::pair<Point3, Point3>> contact_segment(const dfn::kernel::PolygonContact& c) {
  using namespace dfn::kernel;
  if (c.kind == ContactKind::Intersecting) {
    if (c.intersection.shape == OverlapShape::Segment)
      return std::pair{c.intersection.ends[0].rounded, c.intersection.ends[1].rounded};
    if (c.contact.source == ContactSource::EdgeOnFace && c.contact.a != c.contact.b) return std::pair{c.contact.a, c.contact.b};
    return std::nullopt;
  }
  if (c.kind == ContactKind::WithinTolerance && c.contact.a != c.contact.b) return std::pair{c.contact.a, c.contact.b};
  return std::nullopt;
}

}  // namespace

void check_contacts(const CheckData& d, const FractureEdges& fe, Report& out) {
  if (!d.options.fractures || !d.domain) return;
  // Listed fractures with a non-empty surface group, with their boxes (grown by 2 tol_dist).
  struct Listed {
    int index;
    FracturePolygon polygon;
    Box box;
  };
  std::vector<Listed> listed;
  for (const FractureSpec& spec : d.options.fractures->fractures) {
    const auto it = fe.surface_of.find(spec.index);
    if (it == fe.surface_of.end() || out.r.fractures[it->second].triangles == 0) continue;
    // A truncated surface need not reach the contact (it keeps only covered polyhedra).
    if (d.options.limit.value_or(spec.limit) == FractureLimit::Truncated) continue;
    FracturePolygon p = listed_polygon(spec);
    const Box b = polygon_box(p, 2 * d.options.tol_dist);
    listed.push_back({spec.index, std::move(p), b});
  }
  for (std::size_t a = 0; a < listed.size(); ++a)
    for (std::size_t b = a + 1; b < listed.size(); ++b) {
      bool apart = false;
      for (int k = 0; k < 3; ++k) apart = apart || listed[a].box[k + 3] < listed[b].box[k] || listed[b].box[k + 3] < listed[a].box[k];
      if (apart) continue;
      const auto contact = dfn::kernel::find_polygon_contact(listed[a].polygon, listed[b].polygon, d.options.tol_dist);
      const auto segment = contact_segment(contact);
      if (!segment) continue;
      const double length = d.domain->segment_length(segment->first, segment->second);
      if (!(length > d.options.tol_dist)) continue;  // shorter than TolDist: snapping may collapse it
      ++out.r.contacts;
      const int i = std::min(listed[a].index, listed[b].index), j = std::max(listed[a].index, listed[b].index);
      if (fe.intersection_edges.count({i, j}) || fe.intersection_edges.count({j, i})) continue;
      ++out.r.missing_intersections;
      out.problem("missing_intersection",
                  "fractures " + std::to_string(i) + " and " + std::to_string(j) + " meet (" +
                      (contact.kind == dfn::kernel::ContactKind::Intersecting ? "intersecting" : "within tol_dist") +
                      ") along " + pt(segment->first) + " - " + pt(segment->second) + ", " + num(length) +
                      " of it inside the domain, but there is no group " +
                      intersection_name(i, j, d.options.names));
    }
}

}  // namespace dfn::io::detail
