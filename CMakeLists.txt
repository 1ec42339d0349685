cmake_minimum_required(VERSION 3.22)
project(dfnkit VERSION 0.1.0 DESCRIPTION "Discrete fracture network meshing" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(CMAKE_BUILD_TYPE STREQUAL "Debug")
  set(_dfnkit_checks_default ON)
else()
  set(_dfnkit_checks_default OFF)
endif()
option(DFNKIT_CHECKS "Compile in internal checks (on in Debug, tests and fuzzing)" ${_dfnkit_checks_default})
option(DFNKIT_BUILD_TESTS "Build the Catch2/RapidCheck tests" ON)
option(DFNKIT_BUILD_BENCH "Build the Google Benchmark programs in bench/" ON)
option(DFNKIT_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(DFNKIT_BUILD_EXAMPLES "Build the example programs" ON)

# The Python package (python/): on when pybind11 (Debian python3-pybind11) is found. Python is
# Debian's /usr/bin/python3 unless Python_EXECUTABLE says otherwise (python3 on PATH may be
# an interpreter without NumPy).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.8 COMPONENTS Interpreter Development.Module QUIET)
if(Python_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(pybind11_FOUND)
  set(_dfnkit_python_default ON)
else()
  set(_dfnkit_python_default OFF)
endif()
option(DFNKIT_BUILD_PYTHON "Build the Python package dfnkit (pybind11)" ${_dfnkit_python_default})

# A compiler cache when the machine has one (developers' machines; a fresh one has none).
find_program(DFNKIT_CCACHE ccache)
if(DFNKIT_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${DFNKIT_CCACHE})
endif()

set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL 5.5 REQUIRED)

include(GNUInstallDirs)
add_subdirectory(kernel)
add_subdirectory(mesh)
add_subdirectory(converters)
add_subdirectory(generator)
add_subdirectory(mesher)
add_subdirectory(apps)
if(DFNKIT_BUILD_PYTHON)
  find_package(pybind11 2.6 CONFIG REQUIRED)
  add_subdirectory(python)
endif()
if(DFNKIT_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(DFNKIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DFNKIT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(DFNKIT_BUILD_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()

# The exported package: find_package(dfnkit) gives dfnkit::kernel, dfnkit::mesh and
# dfnkit::converters.
include(CMakePackageConfigHelpers)
install(EXPORT dfnkitTargets NAMESPACE dfnkit:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dfnkit)
configure_package_config_file(cmake/dfnkitConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/dfnkitConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dfnkit)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/dfnkitConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dfnkitConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/dfnkitConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dfnkit)
install(FILES LICENSES.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/dfnkit)
