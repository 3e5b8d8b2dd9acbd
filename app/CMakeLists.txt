add_executable(furrowsim furrowsim_main.cpp)
add_dependencies(furrowsim furrow_version)
target_link_libraries(furrowsim PRIVATE furrow_scenarios CLI11::CLI11 furrow_warnings)
