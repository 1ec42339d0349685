# dfnkit::mesh — the data model every layer shares: Mesh (flat arrays), cell types and their
# reference tables (faces, corner tetrahedra, NeoPZ side numbering), fracture specifications,
# group names, and the validity check of a volume mesh. It sees the kernel only: no file
# format, no mesher.
# Licence: LGPL-3.0-or-later (links only the kernel).
add_library(dfnkit_mesh STATIC
  src/cell_type.cpp
  src/fracture_spec.cpp
  src/group_names.cpp
  src/mesh.cpp
  src/mesh_check.cpp
  src/polygon_area_in_mesh.cpp
  src/sides.cpp
)
add_library(dfnkit::mesh ALIAS dfnkit_mesh)
set_target_properties(dfnkit_mesh PROPERTIES EXPORT_NAME mesh OUTPUT_NAME dfnkit_mesh
                                            POSITION_INDEPENDENT_CODE ON)
target_include_directories(dfnkit_mesh PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dfnkit_mesh PUBLIC dfnkit::kernel)
target_compile_options(dfnkit_mesh PRIVATE -Wall -Wextra)

install(TARGETS dfnkit_mesh EXPORT dfnkitTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
