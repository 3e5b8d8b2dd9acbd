# furrowsim_bench: throughput benchmark of the DEM core on the peers' "settle" workload
# (docs/benchmarks.md; peers' numbers in shared/peers/RESULTS.md).
add_executable(furrowsim_bench bench_settle.cpp)
add_dependencies(furrowsim_bench furrow_version)
target_include_directories(furrowsim_bench PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(furrowsim_bench PRIVATE furrow_scenarios furrow_warnings)

# furrowsim_bench_mesh: cost of mesh walls against analytic planes (docs/benchmarks.md).
add_executable(furrowsim_bench_mesh bench_mesh_walls.cpp)
target_link_libraries(furrowsim_bench_mesh PRIVATE furrow_scenarios furrow_warnings)
