// The _dfnkit extension module: the C++ library under the Python package dfnkit
// (python/dfnkit/__init__.py is the API users call; docs/python.md). dfnkit's exceptions
// become Python ones with the same messages: kernel::InputError (bad input) is
// dfnkit.InputError (Error and ValueError), io::FileError dfnkit.FileError (Error and
// OSError); any other dfnkit or standard
// exception is dfnkit.Error, a subclass of RuntimeError.
#include "bindings.h"
#include "dfnkit/io/parse_error.h"
#include "dfnkit/kernel/error.h"

namespace py = pybind11;
using namespace pybind11::literals;

PYBIND11_MODULE(_dfnkit, m) {
  m.doc() = "dfnkit's C++ library (two-scale DFN meshing); use the dfnkit package";
  static py::exception<dfn::kernel::Error> error(m, "Error", PyExc_RuntimeError);
  // Subclasses of Error and of a builtin: `except ValueError` and `except OSError` work too.
  auto subclass = [&](const char* name, const char* builtin, const char* doc) {
    py::object builtins = py::module_::import("builtins");
    py::object type = builtins.attr("type")(name, py::make_tuple(error, builtins.attr(builtin)),
                                            py::dict("__module__"_a = "dfnkit", "__doc__"_a = doc));
    m.attr(name) = type;
    return type;
  };
  static py::object input_error = subclass("InputError", "ValueError", "Input that cannot be used as given");
  static py::object file_error = subclass("FileError", "OSError", "A file that cannot be read or written");
  error.attr("__module__") = "dfnkit";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const dfn::kernel::InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const dfn::io::FileError& e) {
      PyErr_SetString(file_error.ptr(), e.what());
    } catch (const dfn::kernel::Error& e) {
      PyErr_SetString(error.ptr(), e.what());
    } catch (const py::builtin_exception&) {
      throw;  // pybind11's own (value_error, index_error): its translator maps them
    } catch (const py::error_already_set&) {
      throw;
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const std::exception& e) {
      PyErr_SetString(error.ptr(), e.what());
    }
  });
  dfnkit_python::bind_mesh(m);
  dfnkit_python::bind_fractures(m);
  dfnkit_python::bind_mesher(m);
  dfnkit_python::bind_check(m);
}
