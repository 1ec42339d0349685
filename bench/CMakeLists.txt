# Google Benchmark programs. Measure with a Release build and DFNKIT_CHECKS off; see
# docs/benchmarks.md for the command and the numbers.
find_package(benchmark REQUIRED)

add_executable(bench_kernel bench_kernel.cpp)
target_link_libraries(bench_kernel PRIVATE dfnkit::kernel benchmark::benchmark)
# PlaneClassifier::classify is inline: its error bound assumes no FMA contraction here too.
target_compile_options(bench_kernel PRIVATE -ffp-contract=off -Wall -Wextra)
