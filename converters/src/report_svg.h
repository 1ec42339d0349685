#pragma once
// Private to html_report (report_html.cpp, report_view.cpp): text helpers and the two kinds
// of inline SVG the report draws.

#include <cstddef>
#include <string>
#include <string_view>

#include "dfnkit/io/report_html.h"
#include "dfnkit/kernel/quality.h"

namespace dfn::io::report {

/// Text for element content and attribute values: & < > " ' escaped, control characters
/// (which XML forbids) as spaces.
std::string escape(std::string_view text);

/// A number for people: %.*g with `digits` significant digits.
std::string fmt(double value, int digits = 4);

/// The colour of fracture row `row` (its hue), at lightness `light` in [0, 1] (0.5: the
/// swatch of the table).
std::string fracture_colour(std::size_t row, double light = 0.5);

/// A bar chart of two histograms over [0, 1] (bins of kernel::QualityHistogram): per bin, the
/// tetrahedra at fractures and those of the bulk side by side.
std::string histogram_svg(const char* measure, const char* label, const kernel::QualityHistogram& at_fractures,
                          const kernel::QualityHistogram& bulk);

/// The axonometric view of the fracture surfaces in the mesh's bounding box.
std::string view_svg(const Mesh& mesh, const TwoScaleCheckReport& check, const HtmlReportOptions& options);

}  // namespace dfn::io::report
