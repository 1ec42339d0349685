# Example programs. kernel_demo: a demo of the exact kernel on the thesis' Appendix A input.
find_package(nlohmann_json 3 REQUIRED)
add_executable(kernel_demo kernel_demo.cpp)
target_link_libraries(kernel_demo PRIVATE dfnkit::kernel nlohmann_json::nlohmann_json)
