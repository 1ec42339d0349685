# The Python package dfnkit: the _dfnkit extension (pybind11) and the pure-Python API in
# dfnkit/. Licence: AGPL-3.0-or-later, because the extension links the mesher (LICENSES.md).
# In the build tree the package is build/<preset>/python/dfnkit (PYTHONPATH=build/<preset>/python);
# `pip install --no-build-isolation .` from the repository builds it through setup.py.
find_package(nlohmann_json 3 REQUIRED)
pybind11_add_module(_dfnkit MODULE
  src/module.cpp src/py_mesh.cpp src/py_fractures.cpp src/py_mesher.cpp src/py_check.cpp)
target_link_libraries(_dfnkit PRIVATE dfnkit::converters dfnkit::mesher dfnkit::generator dfnkit::generator_json
                                      nlohmann_json::nlohmann_json)
target_compile_options(_dfnkit PRIVATE -Wall -Wextra)
set(DFNKIT_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/dfnkit)
set_target_properties(_dfnkit PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${DFNKIT_PYTHON_PACKAGE_DIR})
# The pure-Python files next to the extension, so that the build tree is an importable package.
file(GLOB _dfnkit_py CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dfnkit/*.py)
foreach(_f IN LISTS _dfnkit_py)
  get_filename_component(_name ${_f} NAME)
  configure_file(${_f} ${DFNKIT_PYTHON_PACKAGE_DIR}/${_name} COPYONLY)
endforeach()
if(DEFINED DFNKIT_PYTHON_INSTALL_DIR)
  install(TARGETS _dfnkit LIBRARY DESTINATION ${DFNKIT_PYTHON_INSTALL_DIR}/dfnkit)
  install(FILES ${_dfnkit_py} DESTINATION ${DFNKIT_PYTHON_INSTALL_DIR}/dfnkit)
endif()
