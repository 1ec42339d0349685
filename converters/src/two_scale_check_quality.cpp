// The quality clause of check_two_scale_mesh (two_scale_check_detail.h): near-degenerate
// tetrahedra are errors, and gamma and SICN are reported, for all tetrahedra and split
// into those with a vertex on a fracture surface and the rest.

#include "dfnkit/kernel/orient.h"
#include "dfnkit/kernel/quality.h"
#include "two_scale_check_detail.h"

namespace dfn::io::detail {

void check_quality(const CheckData& d, Report& out) {
  TwoScaleCheckReport& r = out.r;
  r.min_gamma = d.options.min_gamma;
  std::vector<char> on_fracture(d.fine.node_count(), 0);
  for (std::size_t g = 0; g < d.groups.kinds.size(); ++g) {
    if (d.groups.kinds[g].kind != GroupKind::Surface) continue;
    for (const i64 c : d.groups.cells[g]) {
      const i64* n = d.fine.cell(std::size_t(c));
      for (int k = 0; k < d.fine.cell_size(std::size_t(c)); ++k) on_fracture[std::size_t(n[k])] = 1;
    }
  }
  for (std::size_t t = 0; t < d.tets.size(); ++t) {
    const i64* n = d.tet(t);
    const Point3 &a = d.P(n[0]), &b = d.P(n[1]), &c = d.P(n[2]), &e = d.P(n[3]);
    const double gamma = dfn::kernel::tetrahedron_gamma_gmsh(a, b, c, e);
    const double sicn = dfn::kernel::tetrahedron_sicn_gmsh(a, b, c, e);
    const bool touches = on_fracture[std::size_t(n[0])] || on_fracture[std::size_t(n[1])] ||
                         on_fracture[std::size_t(n[2])] || on_fracture[std::size_t(n[3])];
    r.gamma.add(gamma);
    r.sicn.add_signed(sicn);
    (touches ? r.gamma_at_fractures : r.gamma_elsewhere).add(gamma);
    (touches ? r.sicn_at_fractures : r.sicn_elsewhere).add_signed(sicn);
    // Inverted and flat ones are counted by check_tetrahedra already.
    if (gamma >= d.options.min_gamma || dfn::kernel::orient3d(a, b, c, e) != dfn::kernel::Sign::Positive) continue;
    ++r.degenerate_tetrahedra;
    out.problem("degenerate", d.cell_name(d.tets[t]) + " is near-degenerate: gamma " + num(gamma) + " < " +
                                  num(d.options.min_gamma) + " (volume " +
                                  num(dfn::kernel::tetrahedron_volume_inexact(a, b, c, e)) + "), nodes " + pt(a) +
                                  " " + pt(b) + " " + pt(c) + " " + pt(e));
  }
}

}  // namespace dfn::io::detail
