#pragma once
/// \file report_html.h
/// A mesh report to look at: one self-contained HTML file (inline SVG and CSS, no script, no
/// external resource) built from a mesh and the report of check_two_scale_mesh on it. It
/// shows a summary (counts, gamma and SICN, the check's verdict and first problems), the
/// histograms of gamma (kernel::tetrahedron_gamma_gmsh) and SICN split into tetrahedra with
/// a vertex on a fracture surface and the rest (the check's histograms), one table row per
/// fracture surface group (the check's FractureSurfaceReport and IntersectionReport), and an
/// axonometric view of the fracture triangles in the mesh's bounding box. `dfnconvert report`
/// writes it.
///
/// The document is well-formed XML (XHTML served as HTML), so that XML tools read it. The
/// elements tests look for carry data attributes: each histogram is an
/// `<svg class="histogram" data-measure="gamma|sicn">` whose bars are
/// `<rect data-series="fractures|bulk" data-bin="k" data-count="n">`, each fracture row is a
/// `<tr data-fracture="INDEX" data-triangles="n">`, the view is `<svg class="view"
/// data-triangles="drawn" data-patches="p">`.

#include <cstddef>
#include <string>

#include "dfnkit/io/two_scale_check.h"
#include "dfnkit/mesh/mesh.h"

namespace dfn::io {

struct HtmlReportOptions {
  std::string title = "dfnkit mesh report";
  std::string mesh_name;       ///< the mesh's file, shown under the title ("" : not shown)
  std::string fractures_name;  ///< the fracture list's file ("" : none was given)
  std::string check_settings;  ///< how the check ran (tolerances, names), shown with the verdict
  /// The view draws every fracture triangle up to this many (painter's order, each with its
  /// edges). Above it, the triangles are merged into patches (one per fracture and cell of a
  /// grid over the bounding box, as many as this at most), each drawn as its outline: the
  /// file stays small and the picture keeps every part of every surface.
  std::size_t max_view_triangles = 30000;
  /// Direction the view looks from, in radians: azimuth about z from the x axis, elevation
  /// above the xy plane.
  double azimuth = -1.05, elevation = 0.45;
};

/// The report as one HTML document. `check` must be check_two_scale_mesh's report on `mesh`
/// (the fracture groups are found by check.fractures[k].tag).
std::string html_report(const Mesh& mesh, const TwoScaleCheckReport& check, const HtmlReportOptions& options = {});

}  // namespace dfn::io
