# furrowsim_bench: throughput benchmark of the DEM core on the peers' "settle" workload
# (docs/benchmarks.md; peers' numbers in shared/peers/RESULTS.md).
file(GLOB FURROW_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(furrowsim_bench ${FURROW_BENCH_SOURCES})
target_include_directories(furrowsim_bench PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(furrowsim_bench PRIVATE furrow_scenarios furrow_warnings)
