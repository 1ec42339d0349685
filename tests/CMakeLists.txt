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
               quad_diagonals point_in_cell triangle_pair plane_distance)
  dfnkit_add_test(${module})
endforeach()

# The mesh model.
foreach(module cell_type sides group_names)
  dfnkit_add_test(${module} dfnkit::mesh)
endforeach()

# Converters. Tests that cross-check with independent readers run Debian's python3 (meshio,
# gmsh): DFNKIT_PYTHON, not whatever python3 comes first on PATH.
find_program(DFNKIT_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
# Gmsh's SICN against python3-gmsh.
target_compile_definitions(test_quality PRIVATE DFNKIT_PYTHON="${DFNKIT_PYTHON}"
                           DFNKIT_TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch")
foreach(module mesh msh vtu vtu_zlib vtk_legacy exodus fracture_list fracture_cleanup output_files fracture_dfnworks box polygon_area)
  dfnkit_add_test(${module} dfnkit::converters)
  target_compile_definitions(test_${module} PRIVATE DFNKIT_PYTHON="${DFNKIT_PYTHON}"
                             DFNKIT_TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch")
endforeach()

# The stochastic network generator (its own layer over the model), and the fracture-list writers.
foreach(module generator generator_rejection)
  dfnkit_add_test(${module} dfnkit::generator)
endforeach()
dfnkit_add_test(fracture_write dfnkit::converters dfnkit::generator)
target_compile_definitions(test_fracture_write PRIVATE DFNKIT_TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch")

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
# More command-line tests, one file per concern (support/run_dfnconvert.h runs the tool).
foreach(_cli outputs inputs discovery report vtk)
  add_executable(test_dfnconvert_${_cli} test_dfnconvert_${_cli}.cpp $<TARGET_OBJECTS:dfnkit_test_main>)
  target_link_libraries(test_dfnconvert_${_cli} PRIVATE Catch2::Catch2)
  target_include_directories(test_dfnconvert_${_cli} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_dfnconvert_${_cli} PRIVATE DFNCONVERT="$<TARGET_FILE:dfnconvert>"
                             DFNKIT_TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch"
                             DFNKIT_TEST_DATA="${DFNKIT_TEST_DATA}" DFNKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_dfnconvert_${_cli} dfnconvert)
  catch_discover_tests(test_dfnconvert_${_cli} TEST_PREFIX "dfnconvert: ")
endforeach()

# Every dfnconvert example of README.md, docs/*.md and the --help texts runs as written.
add_test(NAME "docs: every dfnconvert example runs as written"
         COMMAND ${DFNKIT_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/doc_examples.py ${PROJECT_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/doc_examples_scratch)
set_tests_properties("docs: every dfnconvert example runs as written" PROPERTIES TIMEOUT 900)

# Modules being written: each is registered once its test file exists.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_two_scale_check.cpp)
  # The mesher makes good meshes for the clauses' tests to break.
  dfnkit_add_test(two_scale_check dfnkit::converters dfnkit::mesher)
  target_compile_definitions(test_two_scale_check PRIVATE DFNKIT_PYTHON="${DFNKIT_PYTHON}"
                             DFNKIT_TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch")
endif()
# Exodus side sets and node sets, read back with the exodusII library itself, on boxes and on
# a two-scale mesh of the mesher.
if(TARGET dfnkit::mesher)
  dfnkit_add_test(exodus_sets dfnkit::converters dfnkit::mesher ${DFNKIT_EXODUS_LIBRARY})
  target_include_directories(test_exodus_sets PRIVATE ${DFNKIT_EXODUS_INCLUDE})
  target_compile_definitions(test_exodus_sets PRIVATE DFNKIT_TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch")
  # Independent readers of a file dfnconvert writes: netCDF4, meshio, ncdump (exit 77: skipped).
  set(_exo_py "exodus_sets: netCDF4, meshio and ncdump read dfnconvert's blocks, side sets, node sets and variables")
  add_test(NAME "${_exo_py}"
           COMMAND ${DFNKIT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/exodus_sets.py $<TARGET_FILE:dfnconvert>
                   ${DFNKIT_TEST_DATA} ${CMAKE_CURRENT_BINARY_DIR}/scratch/exodus_py)
  set_tests_properties("${_exo_py}" PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  # VTK's own readers (ParaView's) on the .vtu (uncompressed, zlib) and .vtk (ASCII, BINARY)
  # that dfnconvert writes, against meshio's reading of the .msh (exit 77: skipped).
  set(_vtk_py "vtk_readers: VTK's XML and legacy readers read dfnconvert's .vtu and .vtk as meshio reads its .msh")
  add_test(NAME "${_vtk_py}"
           COMMAND ${DFNKIT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/vtk_readers.py $<TARGET_FILE:dfnconvert>
                   ${DFNKIT_TEST_DATA} ${CMAKE_CURRENT_BINARY_DIR}/scratch/vtk_py)
  set_tests_properties("${_vtk_py}" PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
# The HTML report: its builder on meshes of the mesher, and the page rendered by headless
# Chromium (exit 77, skipped, only when chromium is not installed; CI installs it).
if(TARGET dfnkit::mesher)
  dfnkit_add_test(report_html dfnkit::converters dfnkit::mesher)
  set(_report_py "report_html: headless Chromium renders dfnconvert's report, and the picture is not blank")
  add_test(NAME "${_report_py}"
           COMMAND ${DFNKIT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/report_render.py $<TARGET_FILE:dfnconvert>
                   ${DFNKIT_TEST_DATA} ${CMAKE_CURRENT_BINARY_DIR}/scratch/report_py)
  set_tests_properties("${_report_py}" PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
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
# The spatial index over the skeleton, against brute force (private header too).
dfnkit_add_test(skeleton_index dfnkit::mesher dfnkit::converters)
target_include_directories(test_skeleton_index PRIVATE ${PROJECT_SOURCE_DIR}/mesher/src)

# The layout rules of docs/architecture.md (layers, file and function sizes, no path beside the
# repository), on the tracked files.
find_program(DFNKIT_GIT git)
if(DFNKIT_GIT AND EXISTS ${PROJECT_SOURCE_DIR}/.git)
  add_test(NAME "structure: layers, sizes and a repository that stands alone"
           COMMAND ${DFNKIT_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/check_structure.py ${PROJECT_SOURCE_DIR})
endif()

# The random survey of issue 10 at a small count (bench/random_survey.cpp runs it at 1,000+):
# the generator and the classification are the bench's headers (bench/survey_*.h). A fixed
# RapidCheck seed keeps CI deterministic: other seeds find today's known failures (internal
# assertions in about 3 of 1,000 networks with checks on; docs/benchmarks.md, "Fidelity"), and
# a random seed would make CI fail at random. 100 networks take about 2 s. The goal property
# (0 refused, 0 holes) is hidden from discovery and registered DISABLED with label `goal`: it
# fails on today's mesher. Remove DISABLED once issue 10's fixes land.
if(TARGET dfnkit::mesher)
  add_executable(test_survey_property test_survey_property.cpp $<TARGET_OBJECTS:dfnkit_test_main>)
  target_link_libraries(test_survey_property PRIVATE dfnkit::mesher dfnkit::converters Catch2::Catch2 rapidcheck)
  target_include_directories(test_survey_property PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/bench)
  target_compile_options(test_survey_property PRIVATE -ffp-contract=off)
  catch_discover_tests(test_survey_property TEST_PREFIX "survey: "
                       PROPERTIES ENVIRONMENT "RC_PARAMS=max_success=100 seed=1")
  set(_goal "survey: goal: random networks never refused, no holes (off until issue 10's fixes land)")
  add_test(NAME "${_goal}" COMMAND test_survey_property "[goal]")
  set_tests_properties("${_goal}" PROPERTIES DISABLED TRUE LABELS goal ENVIRONMENT "RC_PARAMS=max_success=200 seed=1")
endif()

# dfnconvert generate, run as a subprocess (its own program, beside test_dfnconvert).
add_executable(test_dfnconvert_generate test_dfnconvert_generate.cpp $<TARGET_OBJECTS:dfnkit_test_main>)
target_link_libraries(test_dfnconvert_generate PRIVATE Catch2::Catch2)
target_compile_definitions(test_dfnconvert_generate PRIVATE DFNCONVERT="$<TARGET_FILE:dfnconvert>"
                           DFNKIT_TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch"
                           DFNKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_dfnconvert_generate dfnconvert)
catch_discover_tests(test_dfnconvert_generate TEST_PREFIX "dfnconvert: ")

# The parallel stages: the same bytes for --threads 1, 2 and 4 (issue 11), on Berre cases.
add_test(NAME "threads: dfnconvert mesh writes the same bytes for 1, 2 and 4 threads"
         COMMAND ${DFNKIT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/threads_identical.py $<TARGET_FILE:dfnconvert>
                 ${DFNKIT_TEST_DATA} ${CMAKE_CURRENT_BINARY_DIR}/scratch/threads_identical)
set_tests_properties("threads: dfnconvert mesh writes the same bytes for 1, 2 and 4 threads" PROPERTIES TIMEOUT 600)

# The Python package (python/, docs/python.md): pytest over the build tree's package, with
# Debian's python3-pytest, meshio and NumPy.
if(TARGET _dfnkit)
  foreach(_py zero_copy meshio_roundtrip porepy_workflow errors generate)
    add_test(NAME "python: ${_py}"
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${_py}.py)
    set_tests_properties("python: ${_py}" PROPERTIES
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;DFNKIT_TEST_DATA=${DFNKIT_TEST_DATA};DFNCONVERT=$<TARGET_FILE:dfnconvert>"
      TIMEOUT 300)
  endforeach()
endif()
