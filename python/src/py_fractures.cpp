// FracturesHandle: a fracture list read from a file, made from NumPy arrays (through the
// CSV reader, so that arrays are validated and cleaned exactly as a file would be), or
// generated; its corners as NumPy views.
#include <cstdio>
#include <set>

#include <nlohmann/json.hpp>
#include <pybind11/stl.h>

#include "bindings.h"
#include "dfnkit/generator/generate_network.h"
#include "dfnkit/io/fracture_list.h"
#include "dfnkit/io/fracture_write.h"
#include "dfnkit/kernel/error.h"
#include "dfnkit/generator/parameters_json.h"

namespace dfnkit_python {
namespace {

using Handle = std::shared_ptr<FracturesHandle>;

dfn::io::FractureReadOptions read_options(double planarity_tol, double project_to_plane, bool renumber) {
  dfn::io::FractureReadOptions o;
  if (planarity_tol >= 0) o.planarity_tolerance = planarity_tol;
  o.project_to_plane = project_to_plane;
  o.renumber_duplicate_indices = renumber;
  return o;
}

// Corners of polygon k as CSV fields; its shape must be (n, 3).
void append_row(std::string& csv, const py::array_t<double, py::array::c_style | py::array::forcecast>& a,
                std::size_t k) {
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw dfn::kernel::InputError("fractures[" + std::to_string(k) + "]: expected an (n, 3) array of corners, got shape (" +
                                  [&] {
                                    std::string s;
                                    for (py::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
                                    return s;
                                  }() + ")");
  char buf[32];
  const double* p = a.data();
  for (py::ssize_t i = 0; i < a.shape(0) * 3; ++i) {  // bounded: the corners' coordinates
    std::snprintf(buf, sizeof buf, "%.17g", p[i]);
    if (i) csv += ',';
    csv += buf;
  }
  csv += '\n';
}

// A list from arrays: CSV text (17 significant digits: the doubles exactly), one row per
// polygon, so line k + 1 of "fractures" in a message is fractures[k].
Handle from_arrays(const py::list& polygons, const std::optional<std::vector<int>>& indices, double planarity_tol,
                   double project_to_plane) {
  std::string csv;
  for (std::size_t k = 0; k < polygons.size(); ++k)
    append_row(csv, polygons[k].cast<py::array_t<double, py::array::c_style | py::array::forcecast>>(), k);
  auto h = std::make_shared<FracturesHandle>();
  h->list = dfn::io::parse_fractures(csv, dfn::io::FractureFormat::Csv, "fractures",
                                     read_options(planarity_tol, project_to_plane, false));
  if (!indices) return h;
  if (indices->size() != h->list.fractures.size())
    throw dfn::kernel::InputError("indices: " + std::to_string(indices->size()) + " indices for " +
                                  std::to_string(h->list.fractures.size()) + " fractures");
  std::set<int> seen;
  for (std::size_t k = 0; k < indices->size(); ++k) {
    const int i = (*indices)[k];
    if (i < 0 || i > dfn::kMaxFractureIndex)
      throw dfn::kernel::InputError("indices[" + std::to_string(k) + "]: " + std::to_string(i) + " is not in 0.." +
                                    std::to_string(dfn::kMaxFractureIndex));
    if (!seen.insert(i).second)
      throw dfn::kernel::InputError("indices[" + std::to_string(k) + "]: index " + std::to_string(i) + " repeated");
    h->list.fractures[k].index = i;
    h->list.fractures[k].material_id = dfn::default_material_id(i);
  }
  return h;
}

Handle from_file(const std::string& path, const std::string& format, double planarity_tol, double project_to_plane,
                 bool renumber) {
  const auto o = read_options(planarity_tol, project_to_plane, renumber);
  auto h = std::make_shared<FracturesHandle>();
  if (format.empty()) {
    h->list = dfn::io::read_fractures(path, o);
  } else {
    const auto f = dfn::io::parse_fracture_format(format);
    if (!f) throw dfn::kernel::InputError("format: unknown fracture format '" + format + "'");
    h->list = dfn::io::read_fractures(path, *f, o);
  }
  return h;
}


// The generator on a parameter file (may be empty) completed by `overrides` (the same keys,
// as JSON text; its families are added after the file's, as `dfnconvert generate --family`).
Handle generate(const std::string& params, const std::string& overrides) {
  nlohmann::json root = params.empty() ? nlohmann::json::object() : dfn::generator::read_generator_json(params);
  const nlohmann::json extra = nlohmann::json::parse(overrides);
  if (!root.is_object()) throw dfn::kernel::InputError(params + ": the top level must be an object {...}");
  for (const auto& [key, value] : extra.items()) {
    if (key == "families" && root.contains("families") && root["families"].is_array())
      for (const auto& f : value) root["families"].push_back(f);
    else
      root[key] = value;
  }
  const auto p = dfn::generator::generator_parameters_from_json(root, params.empty() ? "generate" : params);
  auto h = std::make_shared<FracturesHandle>();
  dfn::generator::GeneratedNetwork net;
  {
    py::gil_scoped_release release;
    net = dfn::generator::generate_network(p);
  }
  h->list = std::move(net.fractures);
  h->generator_report_json = dfn::generator::report_json(net.report).dump();
  return h;
}

void write(const FracturesHandle& h, const std::string& path) { dfn::io::write_fractures(h.list, path); }

const dfn::FractureSpec& at(const FracturesHandle& h, std::size_t k) {
  if (k >= h.list.fractures.size()) throw py::index_error("fracture " + std::to_string(k));
  return h.list.fractures[k];
}

}  // namespace

void bind_fractures(py::module_& m) {
  py::class_<FracturesHandle, Handle>(m, "FracturesHandle", "A fracture list held by C++; use dfnkit.Fractures")
      .def("__len__", [](const FracturesHandle& h) { return h.list.fractures.size(); })
      .def("corners",
           [](py::object self, std::size_t k) {
             const auto& c = at(*self.cast<Handle>(), k).corners;
             return view(&c[0].x, {py::ssize_t(c.size()), 3}, {3, 1}, self);
           })
      .def("index", [](const FracturesHandle& h, std::size_t k) { return at(h, k).index; })
      .def("limit", [](const FracturesHandle& h, std::size_t k) { return std::string(dfn::to_string(at(h, k).limit)); })
      .def("material_id", [](const FracturesHandle& h, std::size_t k) { return at(h, k).material_id; })
      .def("source", [](const FracturesHandle& h, std::size_t k) { return at(h, k).file + ":" + std::to_string(at(h, k).line); })
      .def("set_limit",
           [](FracturesHandle& h, const std::string& limit) {
             const auto l = dfn::parse_fracture_limit(limit);
             if (!l) throw dfn::kernel::InputError("limit must be recovered, extended or truncated (got '" + limit + "')");
             for (auto& f : h.list.fractures) f.limit = *l;
           })
      .def("domain",
           [](const FracturesHandle& h) -> py::object {
             if (!h.list.domain) return py::none();
             const auto& d = *h.list.domain;
             return py::make_tuple(d.min.x, d.min.y, d.min.z, d.max.x, d.max.y, d.max.z);
           })
      .def("warnings", [](const FracturesHandle& h) { return h.list.warnings; })
      .def("generator_report_json", [](const FracturesHandle& h) { return h.generator_report_json; })
      .def("write", &write, py::arg("path"));
  m.def("fractures_from_arrays", &from_arrays, py::arg("polygons"), py::arg("indices") = std::nullopt,
        py::arg("planarity_tol") = -1.0, py::arg("project_to_plane") = 0.0);
  m.def("read_fractures", &from_file, py::arg("path"), py::arg("format") = "", py::arg("planarity_tol") = -1.0,
        py::arg("project_to_plane") = 0.0, py::arg("renumber_duplicates") = false);
  m.def("generate", &generate, py::arg("params"), py::arg("overrides"));
}

}  // namespace dfnkit_python
