# dfnkit::converters — readers and writers of meshes and fracture lists, the box generator.
# Licence: LGPL-3.0-or-later (links the kernel, exodusII (BSD-3), nlohmann-json (MIT)).
find_package(nlohmann_json 3 REQUIRED)
find_library(DFNKIT_EXODUS_LIBRARY exoIIv2c REQUIRED)
find_path(DFNKIT_EXODUS_INCLUDE exodusII.h REQUIRED)

add_library(dfnkit_converters STATIC
  src/atomic_file.cpp
  src/box.cpp
  src/exodus.cpp
  src/fracture_list.cpp
  src/mesh.cpp
  src/mesh_check.cpp
  src/mesh_io.cpp
  src/msh.cpp
  src/parse_error.cpp
  src/vtu.cpp
)
add_library(dfnkit::converters ALIAS dfnkit_converters)
set_target_properties(dfnkit_converters PROPERTIES EXPORT_NAME converters POSITION_INDEPENDENT_CODE ON)
target_include_directories(dfnkit_converters PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(dfnkit_converters PRIVATE ${DFNKIT_EXODUS_INCLUDE})
target_link_libraries(dfnkit_converters PUBLIC dfnkit::kernel
                                        PRIVATE nlohmann_json::nlohmann_json ${DFNKIT_EXODUS_LIBRARY})
target_compile_options(dfnkit_converters PRIVATE -Wall -Wextra)

# The command-line tool.
find_package(CLI11 REQUIRED)
add_executable(dfnconvert tools/dfnconvert.cpp)
target_link_libraries(dfnconvert PRIVATE dfnkit::converters CLI11::CLI11)
target_compile_definitions(dfnconvert PRIVATE DFNKIT_VERSION="${PROJECT_VERSION}")
install(TARGETS dfnconvert RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
