// mesh_fuzz: libFuzzer target for the whole pipeline (dfn::mesher::build_two_scale_mesh).
//
// Input bytes describe a small box and up to 6 convex polygons:
//   byte 0: cell type (mod 4: hex, tet, prism, pyramid) and cells per axis (bits 2-3, 1..4);
//   then 11 bytes per polygon: corners (3 + b0 mod 4), centre (3 bytes, in the unit box),
//   normal (3 bytes), two radii, phase, limit (mod 3).
// A run may end with the mesh, or with a kernel::InputError naming a fracture (a polygon the
// kernel rejects, or one the mesher cannot insert). Anything else is a finding, and so is a
// mesh that fails the two-scale check (dfn::io::check_two_scale_mesh with the coarse box
// and the fractures): conformity, volumes per coarse element, fracture faces, boundaries.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "dfnkit/io/box.h"
#include "dfnkit/io/two_scale_check.h"
#include "dfnkit/kernel/error.h"
#include "dfnkit/kernel/fracture_polygon.h"
#include "dfnkit/mesher/two_scale_mesh.h"

namespace {

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "\n==== mesh_fuzz: %s\n", what.c_str());
  __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 12) return 0;
  using dfn::kernel::Point3;
  dfn::io::BoxSpec spec;
  spec.min = {0, 0, 0};
  spec.max = {1, 1, 1};
  const dfn::io::CellType types[4] = {dfn::io::CellType::Hexahedron, dfn::io::CellType::Tetrahedron,
                                      dfn::io::CellType::Prism, dfn::io::CellType::Pyramid};
  spec.type = types[data[0] % 4];
  const int n = 1 + ((data[0] >> 2) & 3);
  spec.cells = {n, n, n};
  const dfn::io::Mesh coarse = dfn::io::generate_box(spec);
  dfn::io::FractureList list;
  for (std::size_t at = 1, index = 0; at + 11 <= size && index < 6; at += 11, ++index) {
    const std::uint8_t* b = data + at;
    const int corners = 3 + b[0] % 4;
    const Point3 c{b[1] / 255.0, b[2] / 255.0, b[3] / 255.0};
    Point3 nrm{b[4] / 127.5 - 1, b[5] / 127.5 - 1, b[6] / 127.5 - 1};
    const double l = dfn::kernel::norm_inexact(nrm);
    if (l < 1e-3) nrm = {0, 0, 1};
    else nrm = {nrm.x / l, nrm.y / l, nrm.z / l};
    const Point3 seed = std::abs(nrm.x) < 0.9 ? Point3{1, 0, 0} : Point3{0, 1, 0};
    Point3 u = dfn::kernel::cross_inexact(nrm, seed);
    const double lu = dfn::kernel::norm_inexact(u);
    u = {u.x / lu, u.y / lu, u.z / lu};
    const Point3 v = dfn::kernel::cross_inexact(nrm, u);
    const double ru = 0.05 + b[7] / 200.0, rv = 0.05 + b[8] / 200.0, phase = b[9] / 40.0;
    dfn::io::FractureSpec f;
    f.index = int(index);
    f.material_id = 100 + int(index);
    f.limit = b[10] % 3 == 0 ? dfn::io::FractureLimit::Extended
              : b[10] % 3 == 1 ? dfn::io::FractureLimit::Truncated
                                : dfn::io::FractureLimit::Recovered;
    for (int k = 0; k < corners; ++k) {
      const double t = phase + 2 * M_PI * k / corners;
      const double x = ru * std::cos(t), y = rv * std::sin(t);
      f.corners.push_back({c.x + x * u.x + y * v.x, c.y + x * u.y + y * v.y, c.z + x * u.z + y * v.z});
    }
    try {
      dfn::kernel::FracturePolygon check(f.corners);  // as the readers validate
    } catch (const dfn::kernel::InputError&) {
      continue;
    }
    list.fractures.push_back(f);
  }
  if (list.fractures.empty()) return 0;
  dfn::mesher::TwoScaleResult r;
  try {
    r = dfn::mesher::build_two_scale_mesh(coarse, list);
  } catch (const dfn::kernel::InputError& e) {
    if (std::string(e.what()).find("fracture ") == std::string::npos)
      finding(std::string("an input error that names no fracture: ") + e.what());
    return 0;
  } catch (const std::exception& e) {
    finding(std::string("exception: ") + e.what());
  }
  dfn::io::TwoScaleCheckOptions o;
  o.coarse = &coarse;
  o.fractures = &list;
  o.tol_dist = 1e-4;
  const auto report = dfn::io::check_two_scale_mesh(r.mesh, o);
  // The fidelity clauses (a partial surface, a hole rim, a contact without an intersection
  // group, a near-degenerate tetrahedron) find known defects of the mesher (issue 10, docs/
  // mesher.md): findings only with DFNKIT_FUZZ_FIDELITY=1. Every other clause is a finding.
  dfn::io::TwoScaleCheckReport rest = report;
  if (!std::getenv("DFNKIT_FUZZ_FIDELITY")) {
    for (auto& f : rest.fractures) f.partial = false, f.hole_rim_edges = 0;
    rest.missing_intersections = rest.degenerate_tetrahedra = 0;
  }
  if (!rest.ok()) finding("the mesh fails the two-scale check:\n" + dfn::io::format_report(report));
  return 0;
}
