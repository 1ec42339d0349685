# dfnkit::generator — stochastic fracture networks (families with orientation, size, shape,
# intensity and domain; FRAM-like rejection) as the model's fracture list. It sees the mesh
# model and the kernel only: no file format, no mesher.
# Licence: LGPL-3.0-or-later (links only the model and the kernel).
add_library(dfnkit_generator STATIC
  src/box_grid.cpp
  src/distributions.cpp
  src/generate_network.cpp
  src/parameters.cpp
  src/random.cpp
  src/rejection.cpp
)
add_library(dfnkit::generator ALIAS dfnkit_generator)
set_target_properties(dfnkit_generator PROPERTIES EXPORT_NAME generator OUTPUT_NAME dfnkit_generator
                                                 POSITION_INDEPENDENT_CODE ON)
target_include_directories(dfnkit_generator PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dfnkit_generator PUBLIC dfnkit::mesh)
# The same seed must give the same bits on every compiler and machine: no fused multiply-adds.
target_compile_options(dfnkit_generator PRIVATE -Wall -Wextra -ffp-contract=off)

install(TARGETS dfnkit_generator EXPORT dfnkitTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# The generator's parameter file (JSON, dfnWorks-like keys), shared by `dfnconvert generate` and
# the Python package's dfnkit.generate. A file format, so apart from the generator itself, and
# internal (not installed). Licence: LGPL-3.0-or-later.
find_package(nlohmann_json 3 REQUIRED)
add_library(dfnkit_generator_json STATIC json/parameters_json.cpp)
add_library(dfnkit::generator_json ALIAS dfnkit_generator_json)
set_target_properties(dfnkit_generator_json PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(dfnkit_generator_json PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/json/include)
target_link_libraries(dfnkit_generator_json PUBLIC dfnkit::generator nlohmann_json::nlohmann_json)
target_compile_options(dfnkit_generator_json PRIVATE -Wall -Wextra)
