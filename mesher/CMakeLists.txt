# dfnkit::mesher — the thesis' Algorithm 3.7.1 over a topological mesh.
# Licence: AGPL-3.0-or-later, because it links the TetGen adapter (AGPL-3.0) and CGAL's
# 2D constrained triangulation (GPL-3.0). The kernel stays LGPL; see LICENSES.md.
add_subdirectory(tetgen)
find_package(nlohmann_json 3 REQUIRED)
# The parallel stages (parallel.h). oneTBB is Apache-2.0 (Debian: libtbb-dev).
find_package(TBB REQUIRED)

set(_dfnkit_mesher_sources
  src/skeleton_mesh.cpp
  src/skeleton_index.cpp
  src/fracture_insertion.cpp
  src/overlap_checks.cpp
  src/cut_ribs.cpp
  src/intersection_points.cpp
  src/snap_backoff.cpp
  src/face_refinement.cpp
  src/region_incorporation.cpp
  src/sub_polygons.cpp
  src/fracture_surface.cpp
  src/retry_in_tetrahedra.cpp
  src/boundary_recovery.cpp
  src/small_fracture.cpp
  src/two_scale_mesh.cpp
  src/fracture_areas.cpp
  src/intersections.cpp
  src/volume_mesh.cpp
  src/quality_pass.cpp
  src/quality_mesh.cpp
  src/quality_geometry.cpp
  src/quality_flips.cpp
  src/quality_smoothing.cpp
  src/quality_split.cpp
  src/output_groups.cpp
  src/stats.cpp
  src/uniform_refinement.cpp
  src/tetrahedral_split.cpp
)
add_library(dfnkit_mesher STATIC ${_dfnkit_mesher_sources})
add_library(dfnkit::mesher ALIAS dfnkit_mesher)
set_target_properties(dfnkit_mesher PROPERTIES EXPORT_NAME mesher POSITION_INDEPENDENT_CODE ON)
target_include_directories(dfnkit_mesher PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# nlohmann_json is public: stats_json.h returns its ordered_json.
target_link_libraries(dfnkit_mesher PUBLIC dfnkit::kernel dfnkit::mesh nlohmann_json::nlohmann_json
                                    PRIVATE dfnkit::tetgen_adapter TBB::tbb)
target_compile_options(dfnkit_mesher PRIVATE -Wall -Wextra)
