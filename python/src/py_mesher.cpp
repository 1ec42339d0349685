// dfnkit.mesh: the coarse mesh (a file, a box, or the fracture list's domain), the fracture
// list and build_two_scale_mesh, in the order and with the checks of `dfnconvert mesh`
// (apps/dfnconvert/mesh_command.cpp), without its files and messages.
#include <array>
#include <optional>

#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "dfnkit/io/box.h"
#include "dfnkit/io/mesh_io.h"
#include "dfnkit/kernel/error.h"
#include "dfnkit/mesher/coarse_mesh.h"
#include "dfnkit/mesher/two_scale_mesh.h"
#include "dfnkit/mesher/uniform_refinement.h"

namespace dfnkit_python {
namespace {

using Box6 = std::array<double, 6>;
using Cells3 = std::array<std::int64_t, 3>;

struct MeshArguments {
  std::shared_ptr<FracturesHandle> fractures;  // null: none
  std::optional<Box6> box;
  std::optional<Cells3> cells;
  std::string cell_type = "hex";
  std::string coarse;  // a file
  int pre_refine = 0;
  std::string limit;
  dfn::mesher::Parameters parameters;
  bool allow_partial = false, allow_no_fractures = false;
};

dfn::Box to_box(const Box6& b) { return {{b[0], b[1], b[2]}, {b[3], b[4], b[5]}}; }

std::string box_text(const dfn::Box& b) {
  return "(" + std::to_string(b.min.x) + ", " + std::to_string(b.min.y) + ", " + std::to_string(b.min.z) + ", " +
         std::to_string(b.max.x) + ", " + std::to_string(b.max.y) + ", " + std::to_string(b.max.z) + ")";
}

dfn::Mesh box_mesh(const MeshArguments& a, const dfn::Box& box) {
  dfn::io::BoxSpec spec;
  spec.min = box.min;
  spec.max = box.max;
  if (a.cells) {
    for (int k = 0; k < 3; ++k) {
      const std::int64_t n = (*a.cells)[std::size_t(k)];
      if (n < 1 || n > std::int64_t(1) << 30)
        throw dfn::kernel::InputError("cells: " + std::to_string(n) + " along " + "xyz"[k] + " is not a count from 1");
      spec.cells[std::size_t(k)] = int(n);
    }
  }
  spec.type = dfn::io::cell_type_from_box_name(a.cell_type);
  dfn::io::check_box_spec(spec);
  return dfn::io::generate_box(spec);
}

// The coarse mesh: `coarse` (a file, checked as mesher input), else `box`, else the list's
// domain; then pre_refine uniform refinements.
dfn::Mesh coarse_mesh(const MeshArguments& a, const dfn::FractureList& list, std::vector<std::string>& warnings) {
  dfn::Mesh mesh;
  bool generated = true;
  if (!a.coarse.empty()) {
    if (a.box) throw dfn::kernel::InputError("give coarse= or box=, not both");
    if (a.cells) throw dfn::kernel::InputError("cells= applies to box= or the fracture list's domain, not to coarse=");
    mesh = dfn::io::read_mesh(a.coarse);
    generated = false;
  } else if (a.box) {
    const dfn::Box box = to_box(*a.box);
    if (list.domain && !(box == *list.domain))
      warnings.push_back("box " + box_text(box) + " differs from the fracture list's domain " + box_text(*list.domain) +
                         "; meshing box");
    mesh = box_mesh(a, box);
  } else if (list.domain) {
    mesh = box_mesh(a, *list.domain);
  } else {
    throw dfn::kernel::InputError(
        "no coarse mesh: give box=(x0, y0, z0, x1, y1, z1), coarse=PATH, or fractures with a domain (a CSV's "
        "six-number first row)");
  }
  if (a.pre_refine > 0) mesh = dfn::mesher::refine_uniformly(mesh, a.pre_refine);
  if (!generated) {
    const auto c = dfn::mesher::prepare_coarse_mesh(mesh);
    warnings.insert(warnings.end(), c.warnings.begin(), c.warnings.end());
  }
  return mesh;
}

// What the run made: the two-scale mesh (with its stats and warnings), the coarse mesh, and
// the fracture list as meshed (limit applied).
py::tuple run(MeshArguments a) {
  auto used = std::make_shared<FracturesHandle>();
  if (a.fractures) used->list = a.fractures->list;  // a copy: limit= must not change the caller's list
  dfn::FractureList& list = used->list;
  if (list.fractures.empty() && !a.allow_no_fractures)
    throw dfn::kernel::InputError("no fractures in the list (allow_no_fractures=True meshes the coarse mesh alone)");
  if (!a.limit.empty()) {
    const auto l = dfn::parse_fracture_limit(a.limit);
    if (!l) throw dfn::kernel::InputError("limit must be recovered, extended or truncated (got '" + a.limit + "')");
    for (auto& f : list.fractures) f.limit = *l;
  }
  auto result = std::make_shared<MeshHandle>();
  auto coarse = std::make_shared<MeshHandle>();
  result->warnings = list.warnings;
  std::vector<dfn::mesher::EmptyFracture> incomplete;
  {
    py::gil_scoped_release release;
    coarse->mesh = coarse_mesh(a, list, result->warnings);
    dfn::mesher::TwoScaleResult r = dfn::mesher::build_two_scale_mesh(coarse->mesh, list, a.parameters);
    incomplete = dfn::mesher::incomplete_fractures(list, r.stats);
    result->mesh = std::move(r.mesh);
    result->stats_json = dfn::mesher::stats_to_json(r.stats);
    result->warnings.insert(result->warnings.end(), r.stats.warnings.begin(), r.stats.warnings.end());
  }
  if (!incomplete.empty() && !a.allow_partial) {
    std::string text;
    std::size_t partial = 0;
    for (const auto& e : incomplete) {
      text += e.message + "\n";
      partial += e.partial ? 1 : 0;
    }
    throw dfn::kernel::InputError(text + std::to_string(incomplete.size() - partial) + " of " +
                                  std::to_string(list.fractures.size()) + " fractures have no surface and " +
                                  std::to_string(partial) +
                                  " a partial one (allow_partial=True returns the mesh anyway)");
  }
  for (const auto& e : incomplete) result->warnings.push_back(e.message);
  return py::make_tuple(result, coarse, used);
}

}  // namespace

void bind_mesher(py::module_& m) {
  m.def(
      "mesh",
      [](std::shared_ptr<FracturesHandle> fractures, std::optional<Box6> box, std::optional<Cells3> cells,
         std::string cell_type, std::string coarse, int pre_refine, std::string limit, std::optional<double> tol_dist,
         std::optional<double> tol_angle, std::optional<double> min_dihedral, std::string names, bool quality,
         bool optimize, std::optional<int> optimize_passes, std::optional<double> optimize_gamma, bool allow_partial,
         bool allow_no_fractures, std::function<void(const std::string&)> progress, int threads) {
        MeshArguments a;
        a.fractures = std::move(fractures);
        a.box = box;
        a.cells = cells;
        a.cell_type = std::move(cell_type);
        a.coarse = std::move(coarse);
        if (pre_refine < 0 || pre_refine > 6) throw dfn::kernel::InputError("pre_refine must be 0 to 6");
        a.pre_refine = pre_refine;
        a.limit = std::move(limit);
        auto& p = a.parameters;
        if (tol_dist) p.tol_dist = *tol_dist;
        if (tol_angle) p.tol_angle = *tol_angle;
        if (p.tol_dist < 0) throw dfn::kernel::InputError("tol_dist must be >= 0");
        if (p.tol_angle < 0 || p.tol_angle > 1.5707963267948966)
          throw dfn::kernel::InputError("tol_angle must be from 0 to pi/2 radians");
        if (min_dihedral) p.min_dihedral = *min_dihedral;
        if (names != "dfnkit" && names != "dfnmesh") throw dfn::kernel::InputError("names must be dfnkit or dfnmesh");
        p.names = names == "dfnmesh" ? dfn::mesher::OutputNames::Dfnmesh : dfn::mesher::OutputNames::Dfnkit;
        p.quality = quality;
        p.optimize = optimize;
        if (optimize_passes) p.optimize_passes = *optimize_passes;
        if (optimize_gamma) p.optimize_gamma = *optimize_gamma;
        if (threads < 0) throw dfn::kernel::InputError("threads must be 0 (all cores) or more");
        p.threads = threads;
        if (progress)
          p.progress = [progress](const std::string& line) {
            py::gil_scoped_acquire gil;
            progress(line);
          };
        a.allow_partial = allow_partial;
        a.allow_no_fractures = allow_no_fractures;
        return run(std::move(a));
      },
      py::arg("fractures"), py::arg("box"), py::arg("cells"), py::arg("cell_type"), py::arg("coarse"),
      py::arg("pre_refine"), py::arg("limit"), py::arg("tol_dist"), py::arg("tol_angle"), py::arg("min_dihedral"),
      py::arg("names"), py::arg("quality"), py::arg("optimize"), py::arg("optimize_passes"),
      py::arg("optimize_gamma"), py::arg("allow_partial"), py::arg("allow_no_fractures"), py::arg("progress"),
      py::arg("threads") = 0);
}

}  // namespace dfnkit_python
