# dfnconvert: mesh, convert, check. Licence: AGPL-3.0-or-later, because it links the mesher
# (which links TetGen, AGPL-3.0, and CGAL's 2D triangulations, GPL-3.0); see LICENSES.md.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_executable(dfnconvert dfnconvert.cpp common.cpp convert_command.cpp check_command.cpp mesh_command.cpp memory_estimate.cpp info_command.cpp report_command.cpp
               generate_command.cpp fracture_format.cpp vtk_output.cpp)
target_link_libraries(dfnconvert PRIVATE dfnkit::converters dfnkit::mesher dfnkit::generator dfnkit::generator_json CLI11::CLI11
                                         nlohmann_json::nlohmann_json)
target_compile_definitions(dfnconvert PRIVATE DFNKIT_VERSION="${PROJECT_VERSION}")
target_compile_options(dfnconvert PRIVATE -Wall -Wextra)
install(TARGETS dfnconvert RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
