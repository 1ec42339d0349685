#pragma once
// The pieces of the _dfnkit extension module (module.cpp), one file per concern:
//   py_mesh.cpp       MeshHandle: a mesh whose arrays NumPy sees without copies; read, write
//   py_fractures.cpp  FracturesHandle: a fracture list from arrays or a file; generate
//   py_mesher.cpp     the two-scale mesher, as `dfnconvert mesh` runs it
//   py_check.cpp      check_mesh and the two-scale check, as `dfnconvert check` runs them
// Licence: AGPL-3.0-or-later (the module links the mesher; LICENSES.md).

#include <memory>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "dfnkit/mesh/fracture_spec.h"
#include "dfnkit/mesh/mesh.h"

namespace dfnkit_python {

namespace py = pybind11;

/// A mesh owned by C++; NumPy arrays over its vectors keep the Python object that holds it
/// alive (their base), so they are views, not copies.
struct MeshHandle {
  dfn::Mesh mesh;
  std::string stats_json;             ///< build_two_scale_mesh's stats (empty for a mesh read)
  std::vector<std::string> warnings;  ///< the readers', the coarse mesh's and the mesher's
};

/// A fracture list owned by C++ (its corners are viewed the same way).
struct FracturesHandle {
  dfn::FractureList list;
  std::string generator_report_json;  ///< dfnkit.generate's report (empty otherwise)
};

/// A read-only array over `data` (shape and strides in elements of T) whose base is `owner`.
template <class T>
py::array_t<T> view(const T* data, std::vector<py::ssize_t> shape, std::vector<py::ssize_t> strides, py::handle owner) {
  for (auto& s : strides) s *= py::ssize_t(sizeof(T));
  static const T empty{};  // NumPy wants a valid pointer even for zero elements
  py::array_t<T> a(shape, strides, data ? data : &empty, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

/// A fresh (owned) array holding `v`, moved, not copied.
template <class T>
py::array_t<T> owned(std::vector<T>&& v) {
  if (v.empty()) return py::array_t<T>(py::ssize_t(0));
  auto* heap = new std::vector<T>(std::move(v));
  py::capsule free_it(heap, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>({py::ssize_t(heap->size())}, {py::ssize_t(sizeof(T))}, heap->data(), free_it);
}

void bind_mesh(py::module_& m);
void bind_fractures(py::module_& m);
void bind_mesher(py::module_& m);
void bind_check(py::module_& m);

}  // namespace dfnkit_python
