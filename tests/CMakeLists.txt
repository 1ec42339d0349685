find_package(Catch2 2.13 REQUIRED)
find_package(rapidcheck REQUIRED)
include(Catch)

# Catch2's main, compiled once.
add_library(dfnkit_test_main OBJECT main.cpp)
target_link_libraries(dfnkit_test_main PUBLIC Catch2::Catch2)

# Every input a test reads is in tests/data (tests/data/README.md: where each file comes from).
set(DFNKIT_TEST_DATA "${CMAKE_CURRENT_SOURCE_DIR}/data")

# One test program per module (tests/test_<module>.cpp); every TEST_CASE becomes a ctest
# test, so they run in parallel and fail one by one. RapidCheck properties print their seed
# on failure; RC_PARAMS="seed=N" replays one.
function(dfnkit_add_test module)
  add_executable(test_${module} test_${module}.cpp $<TARGET_OBJECTS:dfnkit_test_main>)
  target_link_libraries(test_${module} PRIVATE dfnkit::kernel Catch2::Catch2 rapidcheck
                                               rapidcheck_catch ${ARGN})
  target_include_directories(test_${module} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_${module} PRIVATE
    DFNKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" DFNKIT_TEST_DATA="${DFNKIT_TEST_DATA}")
  target_compile_options(test_${module} PRIVATE -ffp-contract=off)
  catch_discover_tests(test_${module} TEST_PREFIX "${module}: "
                       PROPERTIES ENVIRONMENT "RC_PARAMS=max_success=500")
endfunction()

foreach(module orient plane_classifier fracture_polygon point_in_polygon segment_polygon
               rib_plane rolodex quality polygon_intersection segment_triangle point_in_triangle
               quad_diagonals point_in_cell)
  dfnkit_add_test(${module})
endforeach()

# The mesh model.
foreach(module cell_type sides group_names)
  dfnkit_add_test(${module} dfnkit::mesh)
endforeach()

# Converters. Tests that cross-check with independent readers run Debian's python3 (meshio,
# gmsh): DFNKIT_PYTHON, not whatever python3 comes first on PATH.
find_program(DFNKIT_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
foreach(module mesh msh vtu exodus fracture_list box)
  dfnkit_add_test(${module} dfnkit::converters)
  target_compile_definitions(test_${module} PRIVATE DFNKIT_PYTHON="${DFNKIT_PYTHON}"
                             DFNKIT_TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch")
endforeach()

# The installed package works for another project: find_package(dfnkit) + dfnkit::kernel.
add_test(NAME "package: find_package(dfnkit) from an installed tree"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/consumer_scratch)
set_tests_properties("package: find_package(dfnkit) from an installed tree" PROPERTIES TIMEOUT 600)

# The command-line tool, run as a subprocess.
add_executable(test_dfnconvert test_dfnconvert.cpp $<TARGET_OBJECTS:dfnkit_test_main>)
target_link_libraries(test_dfnconvert PRIVATE Catch2::Catch2)
target_compile_definitions(test_dfnconvert PRIVATE DFNCONVERT="$<TARGET_FILE:dfnconvert>"
                           DFNKIT_TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch"
                           DFNKIT_TEST_DATA="${DFNKIT_TEST_DATA}")
add_dependencies(test_dfnconvert dfnconvert)
catch_discover_tests(test_dfnconvert TEST_PREFIX "dfnconvert: ")

# Modules being written: each is registered once its test file exists.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_two_scale_check.cpp)
  dfnkit_add_test(two_scale_check dfnkit::converters)
  target_compile_definitions(test_two_scale_check PRIVATE DFNKIT_PYTHON="${DFNKIT_PYTHON}"
                             DFNKIT_TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch")
endif()
if(TARGET dfnkit_tetgen_adapter AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_tetgen_adapter.cpp)
  dfnkit_add_test(tetgen_adapter dfnkit::tetgen_adapter)
endif()
foreach(module skeleton_mesh polyhedra uniform_refinement tetrahedral_split
               fracture_insertion volume_mesh two_scale_mesh)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_${module}.cpp)
    dfnkit_add_test(${module} dfnkit::mesher dfnkit::converters)
  endif()
endforeach()

# The quality pass: white-box tests of its operations, through the mesher's private headers.
dfnkit_add_test(quality_pass dfnkit::mesher dfnkit::converters)
target_include_directories(test_quality_pass PRIVATE ${PROJECT_SOURCE_DIR}/mesher/src)

# The layout rules of docs/architecture.md (layers, file and function sizes, no path beside the
# repository), on the tracked files.
find_program(DFNKIT_GIT git)
if(DFNKIT_GIT AND EXISTS ${PROJECT_SOURCE_DIR}/.git)
  add_test(NAME "structure: layers, sizes and a repository that stands alone"
           COMMAND ${DFNKIT_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/check_structure.py ${PROJECT_SOURCE_DIR})
endif()
