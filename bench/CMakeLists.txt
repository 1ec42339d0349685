# Google Benchmark programs. Measure with a Release build and DFNKIT_CHECKS off; see
# docs/benchmarks.md for the command and the numbers.
find_package(benchmark REQUIRED)

add_executable(bench_kernel bench_kernel.cpp)
target_link_libraries(bench_kernel PRIVATE dfnkit::kernel benchmark::benchmark)
# PlaneClassifier::classify is inline: its error bound assumes no FMA contraction here too.
target_compile_options(bench_kernel PRIVATE -ffp-contract=off -Wall -Wextra)

# Writes generated boxes for the conversion benchmark (bench/convert_bench.sh, not a
# Google Benchmark program: it times dfnconvert against gmsh and meshio as processes).
add_executable(make_box_msh make_box_msh.cpp)
target_link_libraries(make_box_msh PRIVATE dfnkit::converters)
target_compile_options(make_box_msh PRIVATE -Wall -Wextra)

# A survey of the mesher on random networks with large tolerances (refusals, holes, retries,
# check failures); not a timing benchmark. See docs/mesher.md.
add_executable(random_networks random_networks.cpp)
target_link_libraries(random_networks PRIVATE dfnkit::mesher dfnkit::converters)
target_compile_options(random_networks PRIVATE -Wall -Wextra)

# The random survey of issue 10's goals (refused, invalid, holes, time-outs, crashes, memory),
# each network in a forked child; its generator (survey_network.h) and classification
# (survey_outcome.h) are shared with tests/test_survey_property.cpp. See docs/benchmarks.md,
# "Fidelity". It supersedes random_networks, whose figures docs/mesher.md still quotes.
add_executable(random_survey random_survey.cpp)
target_link_libraries(random_survey PRIVATE dfnkit::mesher dfnkit::converters)
target_compile_options(random_survey PRIVATE -Wall -Wextra)

# Timing of the stochastic network generator (docs/benchmarks.md, "Network generator").
add_executable(generate_bench generate_bench.cpp)
target_link_libraries(generate_bench PRIVATE dfnkit::generator benchmark::benchmark)
target_compile_options(generate_bench PRIVATE -Wall -Wextra)

# Time and size of .vtu without and with zlib compression, and of legacy .vtk
# (docs/benchmarks.md, "VTU compression").
add_executable(vtu_compression vtu_compression.cpp)
target_link_libraries(vtu_compression PRIVATE dfnkit::converters)
target_compile_options(vtu_compression PRIVATE -Wall -Wextra)
