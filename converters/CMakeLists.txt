# dfnkit::converters — readers and writers of meshes and fracture lists, the box generator.
# They see the mesh model (dfnkit::mesh), never the mesher.
# Licence: LGPL-3.0-or-later (links the model and the kernel, exodusII (BSD-3), zlib (zlib licence),
# nlohmann-json (MIT), oneTBB (Apache-2.0)).
find_package(nlohmann_json 3 REQUIRED)
find_library(DFNKIT_EXODUS_LIBRARY exoIIv2c REQUIRED)
find_path(DFNKIT_EXODUS_INCLUDE exodusII.h REQUIRED)
# Compressed .vtu (vtkZLibDataCompressor). Debian: zlib1g-dev.
find_package(ZLIB REQUIRED)
# The .msh writer formats in parallel (src/parallel_format.h): oneTBB (Apache-2.0, which
# LGPL-3.0 code may link; Debian: libtbb-dev).
find_package(TBB REQUIRED)

add_library(dfnkit_converters STATIC
  src/atomic_file.cpp
  src/output_target.cpp
  src/temporary_files.cpp
  src/base64.cpp
  src/box.cpp
  src/exodus.cpp
  src/fracture_cleanup.cpp
  src/exodus_sets.cpp
  src/fracture_csv.cpp
  src/fracture_dfnworks.cpp
  src/fracture_geo.cpp
  src/fracture_json.cpp
  src/fracture_list.cpp
  src/fracture_write.cpp
  src/geo_expression.cpp
  src/mapped_file.cpp
  src/mesh_io.cpp
  src/mesh_writable.cpp
  src/msh_read.cpp
  src/msh_write.cpp
  src/output_buffer.cpp
  src/parse_error.cpp
  src/report_html.cpp
  src/report_view.cpp
  src/two_scale_check.cpp
  src/two_scale_check_coarse.cpp
  src/two_scale_check_fidelity.cpp
  src/two_scale_check_groups.cpp
  src/two_scale_check_quality.cpp
  src/two_scale_check_volume.cpp
  src/vtu_read.cpp
  src/vtu_write.cpp
  src/vtu_xml.cpp
  src/vtu_zlib.cpp
  src/vtk_legacy_write.cpp
)
add_library(dfnkit::converters ALIAS dfnkit_converters)
set_target_properties(dfnkit_converters PROPERTIES EXPORT_NAME converters POSITION_INDEPENDENT_CODE ON)
target_include_directories(dfnkit_converters PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(dfnkit_converters PRIVATE ${DFNKIT_EXODUS_INCLUDE})
target_link_libraries(dfnkit_converters PUBLIC dfnkit::mesh
                                        PRIVATE nlohmann_json::nlohmann_json ZLIB::ZLIB TBB::tbb ${DFNKIT_EXODUS_LIBRARY})
target_compile_options(dfnkit_converters PRIVATE -Wall -Wextra)

# Install: the static library with its headers, exported as dfnkit::converters. A static
# library's PRIVATE dependencies reach its users as link-only entries. nlohmann_json is an
# imported target that dfnkitConfig.cmake finds again. The exodus library is a path found on
# this machine: in the installed package it becomes dfnkit::exodusII, an imported target that
# dfnkitConfig.cmake makes with find_library on the user's machine (so the package does not
# carry this machine's path). The shared libexoIIv2c brings its netCDF itself.
get_target_property(_dfnkit_conv_iface dfnkit_converters INTERFACE_LINK_LIBRARIES)
set(_dfnkit_conv_new "")
set(_dfnkit_conv_found OFF)
foreach(_item IN LISTS _dfnkit_conv_iface)
  # (CMake keeps a library path as it is, a target wrapped in $<LINK_ONLY:...>.)
  if(_item STREQUAL DFNKIT_EXODUS_LIBRARY OR _item STREQUAL "$<LINK_ONLY:${DFNKIT_EXODUS_LIBRARY}>")
    list(APPEND _dfnkit_conv_new "$<BUILD_INTERFACE:${_item}>" "$<INSTALL_INTERFACE:$<LINK_ONLY:dfnkit::exodusII>>")
    set(_dfnkit_conv_found ON)
  else()
    list(APPEND _dfnkit_conv_new "${_item}")
  endif()
endforeach()
if(NOT _dfnkit_conv_found)
  message(FATAL_ERROR "converters/CMakeLists.txt: the exodus library ${DFNKIT_EXODUS_LIBRARY} is not among the "
                      "link entries of dfnkit_converters (${_dfnkit_conv_iface}); update the install section")
endif()
set_property(TARGET dfnkit_converters PROPERTY INTERFACE_LINK_LIBRARIES "${_dfnkit_conv_new}")
install(TARGETS dfnkit_converters EXPORT dfnkitTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
