// dfnkit.check: check_mesh (a volume mesh's validity) and, with fractures or a coarse mesh,
// the two-scale check, as `dfnconvert check` runs them; the report as a dict.
#include <optional>

#include <pybind11/stl.h>

#include "bindings.h"
#include "dfnkit/io/two_scale_check.h"
#include "dfnkit/mesh/mesh_check.h"

namespace dfnkit_python {
namespace {

py::dict histogram(const dfn::kernel::QualityHistogram& h) {
  py::dict d;
  d["count"] = h.count();
  d["min"] = h.min();
  d["max"] = h.max();
  d["mean"] = h.mean();
  d["bins"] = std::vector<std::size_t>(h.bins().begin(), h.bins().end());
  return d;
}

py::list fracture_reports(const dfn::io::TwoScaleCheckReport& r) {
  py::list out;
  for (const auto& f : r.fractures) {
    py::dict d;
    d["index"] = f.index;
    d["name"] = f.name;
    d["tag"] = f.tag;
    d["triangles"] = f.triangles;
    d["vertices"] = f.vertices;
    d["max_plane_distance"] = f.max_plane_distance;
    d["vertices_beyond_tol"] = f.vertices_beyond_tol;
    d["has_boundary_group"] = f.has_boundary_group;
    d["boundary_edges"] = f.boundary_group_edges;
    d["limit"] = f.limit;
    d["surface_area"] = f.surface_area;
    d["allowed_area"] = f.allowed_area;
    d["area_ratio"] = f.area_ratio;
    d["partial"] = f.partial;
    d["ok"] = f.ok();
    out.append(d);
  }
  return out;
}

py::list intersection_reports(const dfn::io::TwoScaleCheckReport& r) {
  py::list out;
  for (const auto& x : r.intersections) {
    py::dict d;
    d["i"] = x.i;
    d["j"] = x.j;
    d["name"] = x.name;
    d["tag"] = x.tag;
    d["edges"] = x.edges;
    d["simple_path"] = x.is_simple_path();
    d["ok"] = x.ok();
    out.append(d);
  }
  return out;
}

py::dict two_scale_dict(const dfn::io::TwoScaleCheckReport& r) {
  py::dict d;
  d["ok"] = r.ok();
  d["tetrahedra"] = r.tetrahedra;
  d["inverted_tetrahedra"] = r.inverted_tetrahedra;
  d["degenerate_tetrahedra"] = r.degenerate_tetrahedra;
  d["non_tetrahedra"] = r.non_tetrahedra;
  d["unknown_coarse_id"] = r.unknown_coarse_id;
  d["overshared_faces"] = r.overshared_faces;
  d["coarse_checked"] = r.coarse_checked;
  d["coarse_elements"] = r.coarse_elements;
  d["volume_mismatches"] = r.volume_mismatches;
  d["fine_volume"] = r.fine_volume;
  d["coarse_volume"] = r.coarse_volume;
  d["fractures"] = fracture_reports(r);
  d["intersections"] = intersection_reports(r);
  d["contacts"] = r.contacts;
  d["missing_intersections"] = r.missing_intersections;
  d["fractures_checked"] = r.fractures_checked;
  d["fractures_without_group"] = r.fractures_without_group;
  d["skeleton_triangles"] = r.skeleton_triangles;
  d["boundary_groups"] = r.boundary_groups;
  d["tol_dist"] = r.tol_dist;
  d["gamma"] = histogram(r.gamma);
  d["sicn"] = histogram(r.sicn);
  d["problems"] = r.problems;
  d["notes"] = r.notes;
  return d;
}

py::dict check(std::shared_ptr<MeshHandle> mesh, std::shared_ptr<FracturesHandle> fractures,
               std::shared_ptr<MeshHandle> coarse, bool two_scale, std::optional<double> tol_dist,
               std::optional<double> tol_angle, std::string limit, std::string names, std::optional<double> min_gamma) {
  if (!mesh) throw py::value_error("check: no mesh");
  std::string why;
  if (!mesh->mesh.is_valid(&why)) throw py::value_error("the mesh is not valid: " + why);
  dfn::io::TwoScaleCheckOptions o;
  if (names != "dfnkit" && names != "dfnmesh") throw py::value_error("names must be dfnkit or dfnmesh");
  o.names = names == "dfnmesh" ? dfn::io::GroupNames::Dfnmesh : dfn::io::GroupNames::Dfnkit;
  if (fractures) o.fractures = &fractures->list;
  if (coarse) o.coarse = &coarse->mesh;
  if (tol_dist) o.tol_dist = *tol_dist;
  if (tol_angle) o.tol_angle = *tol_angle;
  if (min_gamma) o.min_gamma = *min_gamma;
  if (!limit.empty()) {
    o.limit = dfn::parse_fracture_limit(limit);
    if (!o.limit) throw py::value_error("limit must be recovered, extended or truncated (got '" + limit + "')");
  }
  const bool run_two = two_scale || fractures || coarse;
  dfn::MeshCheckReport basic;
  std::optional<dfn::io::TwoScaleCheckReport> two;
  {
    py::gil_scoped_release release;
    basic = dfn::check_mesh(mesh->mesh);
    if (run_two) two = dfn::io::check_two_scale_mesh(mesh->mesh, o);
  }
  py::dict d;
  d["ok"] = basic.ok() && (!two || two->ok());
  d["mesh_ok"] = basic.ok();
  d["text"] = dfn::format_report(basic) + (two ? dfn::io::format_report(*two) : std::string());
  d["two_scale"] = two ? py::object(two_scale_dict(*two)) : py::object(py::none());
  return d;
}

}  // namespace

void bind_check(py::module_& m) {
  m.def("check", &check, py::arg("mesh"), py::arg("fractures"), py::arg("coarse"), py::arg("two_scale"),
        py::arg("tol_dist"), py::arg("tol_angle"), py::arg("limit"), py::arg("names"), py::arg("min_gamma"));
}

}  // namespace dfnkit_python
