# dfnkit::kernel — exact geometry, no mesh knowledge. Licence: LGPL-3.0-or-later.
# It must stay free of GPL and AGPL code so other meshers can embed it: CGAL_LICENSE_ERROR
# turns any include of a GPL CGAL package into a compile error here.
add_library(dfnkit_kernel STATIC
  src/exact.cpp
  src/fracture_polygon.cpp
  src/orient.cpp
  src/plane_classifier.cpp
  src/plane_lift.cpp
  src/point_in_cell.cpp
  src/point_in_polygon.cpp
  src/point_in_triangle.cpp
  src/polygon_area.cpp
  src/polygon_intersection.cpp
  src/quad_diagonals.cpp
  src/quality.cpp
  src/plane_distance.cpp
  src/rib_plane.cpp
  src/rolodex.cpp
  src/segment_polygon.cpp
  src/segment_triangle.cpp
  src/triangle_pair.cpp
  src/strings.cpp
)
add_library(dfnkit::kernel ALIAS dfnkit_kernel)
set_target_properties(dfnkit_kernel PROPERTIES EXPORT_NAME kernel OUTPUT_NAME dfnkit_kernel
                                              POSITION_INDEPENDENT_CODE ON)
target_include_directories(dfnkit_kernel PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dfnkit_kernel PUBLIC CGAL::CGAL)
target_compile_features(dfnkit_kernel PUBLIC cxx_std_20)
target_compile_definitions(dfnkit_kernel PRIVATE CGAL_LICENSE_ERROR=1)
# The semi-static filter's error bound assumes one rounding per operation: no FMA contraction.
target_compile_options(dfnkit_kernel PRIVATE -Wall -Wextra)
# PUBLIC because PlaneClassifier::classify is inline in its header: code that includes it must
# not contract its filter into FMAs either (clang contracts by default on some targets).
target_compile_options(dfnkit_kernel PUBLIC -ffp-contract=off)
if(DFNKIT_CHECKS)
  target_compile_definitions(dfnkit_kernel PUBLIC DFNKIT_CHECKS=1)
endif()

install(TARGETS dfnkit_kernel EXPORT dfnkitTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
