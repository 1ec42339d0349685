// MeshHandle: the arrays of a dfn::Mesh as NumPy views (no copies), its cells by type, its
// physical groups, and reading and writing through dfnkit's readers and writers.
#include <algorithm>
#include <map>

#include <pybind11/stl.h>

#include "bindings.h"
#include "dfnkit/io/mesh_io.h"

namespace dfnkit_python {
namespace {

static_assert(sizeof(dfn::Point3) == 3 * sizeof(double), "Point3 must be three packed doubles");
static_assert(sizeof(dfn::CellType) == 1, "CellType must be one byte");

using Handle = std::shared_ptr<MeshHandle>;

MeshHandle& handle(py::handle self) { return *self.cast<Handle>(); }

template <class T>
py::array_t<T> vector_view(const std::vector<T>& v, py::handle owner) {
  return view(v.data(), {py::ssize_t(v.size())}, {1}, owner);
}

// The cells of one type: a (K, n) view into cell_nodes when they are consecutive cells (the
// mesher writes tetrahedra, then triangles, then lines), else a gathered copy; and the cell
// indices (first, count) of a consecutive run, or every index.
py::tuple cell_block(py::object self, int type) {
  const dfn::Mesh& m = handle(self).mesh;
  const auto t = dfn::CellType(type);
  const py::ssize_t n = dfn::cell_node_count(t);
  std::vector<std::int64_t> cells;
  for (std::size_t c = 0; c < m.cell_count(); ++c)  // bounded: the cells
    if (m.cell_types[c] == t) cells.push_back(std::int64_t(c));
  const py::ssize_t k = py::ssize_t(cells.size());
  const bool run = k > 0 && cells.back() - cells.front() + 1 == k;
  if (run || k == 0) {
    const std::int64_t* first = k ? m.cell_nodes.data() + m.cell_offsets[std::size_t(cells.front())] : nullptr;
    return py::make_tuple(view(first, {k, n}, {n, 1}, self), k ? cells.front() : 0, k);
  }
  std::vector<std::int64_t> nodes;
  nodes.reserve(std::size_t(k * n));
  for (std::int64_t c : cells) nodes.insert(nodes.end(), m.cell(std::size_t(c)), m.cell(std::size_t(c)) + n);
  py::array_t<std::int64_t> conn = owned(std::move(nodes)).reshape({k, n});
  return py::make_tuple(conn, -1, owned(std::move(cells)));
}

// Every physical group as (dim, tag, name, cell indices), the cells of that dimension with
// that physical tag, in cell order; one pass over the cells.
py::list groups(const MeshHandle& h) {
  const dfn::Mesh& m = h.mesh;
  std::map<std::pair<int, int>, std::vector<std::int64_t>> members;
  for (const auto& g : m.physical_groups) members[{g.dim, g.tag}];
  for (std::size_t c = 0; c < m.cell_count(); ++c) {  // bounded: the cells
    auto it = members.find({dfn::cell_dimension(m.cell_types[c]), m.cell_physical[c]});
    if (it != members.end()) it->second.push_back(std::int64_t(c));
  }
  py::list out;
  for (const auto& g : m.physical_groups)
    out.append(py::make_tuple(g.dim, g.tag, g.name, owned(std::move(members[{g.dim, g.tag}]))));
  return out;
}

void write(const MeshHandle& h, const std::string& path, const std::string& format, bool binary, bool ascii) {
  dfn::io::MeshWriteOptions o;
  if (format.empty()) {
    o.format = dfn::io::format_from_extension(path);
  } else {
    const auto f = dfn::io::parse_mesh_format(format);
    if (!f) throw py::value_error("format must be msh22, msh41, vtu or exo (got '" + format + "')");
    o.format = *f;
  }
  o.binary = binary;
  o.ascii = ascii;
  std::string why;
  if (!h.mesh.is_valid(&why)) throw py::value_error("the mesh is not valid: " + why);
  py::gil_scoped_release release;
  dfn::io::write_mesh(h.mesh, path, o);
}

std::uintptr_t address(const MeshHandle& h, const std::string& what) {
  const dfn::Mesh& m = h.mesh;
  if (what == "nodes") return std::uintptr_t(m.nodes.data());
  if (what == "cell_nodes") return std::uintptr_t(m.cell_nodes.data());
  if (what == "cell_coarse_id") return std::uintptr_t(m.cell_coarse_id.data());
  if (what == "cell_physical") return std::uintptr_t(m.cell_physical.data());
  throw py::value_error("no array " + what);
}

}  // namespace

void bind_mesh(py::module_& m) {
  py::class_<MeshHandle, Handle>(m, "MeshHandle", "A mesh held by C++ (dfn::Mesh); use dfnkit.Mesh")
      .def("nodes", [](py::object self) {
        const auto& v = handle(self).mesh.nodes;
        return view(v.empty() ? nullptr : &v[0].x, {py::ssize_t(v.size()), 3}, {3, 1}, self);
      })
      .def("cell_types", [](py::object self) {
        const auto& v = handle(self).mesh.cell_types;
        return view(reinterpret_cast<const std::uint8_t*>(v.data()), {py::ssize_t(v.size())}, {1}, self);
      })
      .def("cell_offsets", [](py::object self) { return vector_view(handle(self).mesh.cell_offsets, self); })
      .def("cell_nodes", [](py::object self) { return vector_view(handle(self).mesh.cell_nodes, self); })
      .def("cell_physical", [](py::object self) { return vector_view(handle(self).mesh.cell_physical, self); })
      .def("cell_entity", [](py::object self) { return vector_view(handle(self).mesh.cell_entity, self); })
      .def("cell_coarse_id", [](py::object self) { return vector_view(handle(self).mesh.cell_coarse_id, self); })
      .def("node_tags", [](py::object self) { return vector_view(handle(self).mesh.node_tags, self); })
      .def("cell_tags", [](py::object self) { return vector_view(handle(self).mesh.cell_tags, self); })
      .def("cell_block", &cell_block, py::arg("type"))
      .def("groups", &groups)
      .def("stats_json", [](const MeshHandle& h) { return h.stats_json; })
      .def("warnings", [](const MeshHandle& h) { return h.warnings; })
      .def("write", &write, py::arg("path"), py::arg("format") = "", py::arg("binary") = false,
           py::arg("ascii") = false)
      .def("address", &address, py::arg("what"));

  m.def("cell_type_names", [] {
    py::list names;
    for (int t = 0; t < dfn::kCellTypeCount; ++t)
      names.append(py::make_tuple(dfn::to_string(dfn::CellType(t)), dfn::cell_dimension(dfn::CellType(t)),
                                  dfn::cell_node_count(dfn::CellType(t))));
    return names;
  });
  m.def(
      "read_mesh",
      [](const std::string& path) {
        auto h = std::make_shared<MeshHandle>();
        py::gil_scoped_release release;
        h->mesh = dfn::io::read_mesh(path);
        return h;
      },
      py::arg("path"));
}

}  // namespace dfnkit_python
