find_package(Catch2 2.13 REQUIRED)
include(Catch)
if(FURROW_TESTS_DEM_ONLY)
  # The ThreadSanitizer preset: the DEM tests alone (the OpenMP code), which need dem/ and
  # the mesh generators only, so the instrumented build skips DART, HDF5 and the scenarios.
  file(GLOB_RECURSE FURROW_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dem/*.cpp)
  add_executable(furrowsim_tests test_main.cpp ${FURROW_TEST_SOURCES}
                                 ${CMAKE_SOURCE_DIR}/scenarios/mesh_generators.cpp)
  target_link_libraries(furrowsim_tests PRIVATE furrow_dem Catch2::Catch2 furrow_warnings)
  target_include_directories(furrowsim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR})
else()
  file(GLOB_RECURSE FURROW_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  add_executable(furrowsim_tests ${FURROW_TEST_SOURCES})
  # cairo: the PNG plot tests read the images back (cairo_image_surface_create_from_png).
  target_link_libraries(furrowsim_tests PRIVATE furrow_scenarios furrow_diagnosis furrow_doe Catch2::Catch2
                                                furrow_warnings PkgConfig::CAIRO)
  target_include_directories(furrowsim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(furrowsim_tests PRIVATE FURROW_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  # The sweep tests run the command line itself (children, --case/--merge, mpirun).
  target_compile_definitions(furrowsim_tests PRIVATE FURROW_CLI_PATH="$<TARGET_FILE:furrowsim>")
  add_dependencies(furrowsim_tests furrowsim)
endif()
# Default suite: everything not tagged [validation]. Slow validation runs: ctest -L validation.
# ctest -j runs several OpenMP tests at once on few cores; libgomp's default spin-wait at its
# barriers then burns the cores the other process needs (measured: two runs of 35 s and 65 s
# took 276 s and 299 s side by side, 62 s for both with the passive policy; CI timed out).
set(FURROW_TEST_ENV "OMP_WAIT_POLICY=PASSIVE")
# --warn NoTests: a name ctest cannot pass back whole (a ';' splits it as a CMake list) would
# match no test case and pass silently; with it, that is a failure. Seven tests were found
# never running that way.
catch_discover_tests(furrowsim_tests TEST_SPEC "~[validation]" EXTRA_ARGS --warn NoTests
                     PROPERTIES LABELS unit ENVIRONMENT "${FURROW_TEST_ENV}")
catch_discover_tests(furrowsim_tests TEST_SPEC "[validation]" TEST_PREFIX "validation:"
                     EXTRA_ARGS --warn NoTests
                     PROPERTIES LABELS validation ENVIRONMENT "${FURROW_TEST_ENV}")
