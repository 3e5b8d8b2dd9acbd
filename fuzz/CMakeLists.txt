# libFuzzer targets (clang only): configure with the `fuzz` preset, run with scripts/fuzz.sh.
# Only what the targets need is compiled, with -fsanitize=fuzzer-no-link,address,undefined
# from the preset; the targets add -fsanitize=fuzzer at link time. The source lists below
# are the readers under test and what they call: a link error after a change in
# scenarios/ or io/ means a file is missing here.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FURROW_BUILD_FUZZ needs clang (libFuzzer); use the `fuzz` preset")
endif()

# io/: the mesh reader and its unit parsing only (no HDF5, no cairo).
add_library(furrow_fuzz_mesh_io STATIC ${CMAKE_SOURCE_DIR}/io/mesh_reader.cpp
                                       ${CMAKE_SOURCE_DIR}/io/length_unit.cpp)
target_include_directories(furrow_fuzz_mesh_io PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(furrow_fuzz_mesh_io PUBLIC furrow_dem PRIVATE furrow_warnings)

# mbd/: the planter model's plain data and checks (no DART).
add_library(furrow_fuzz_mbd_model STATIC
            ${CMAKE_SOURCE_DIR}/mbd/planter_model.cpp ${CMAKE_SOURCE_DIR}/mbd/towing_profile.cpp
            ${CMAKE_SOURCE_DIR}/mbd/prescribed_soil_force.cpp
            ${CMAKE_SOURCE_DIR}/mbd/compression_spring.cpp ${CMAKE_SOURCE_DIR}/mbd/rigid_mass.cpp)
target_include_directories(furrow_fuzz_mbd_model PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(furrow_fuzz_mbd_model PUBLIC Eigen3::Eigen PRIVATE furrow_warnings)

# scenarios/: the configuration loaders of every kind, not the runners.
set(FURROW_FUZZ_CONFIG_SOURCES
    config_reader.cpp settle_config.cpp contact_section.cpp material_set.cpp mesh_spec.cpp
    mesh_generators.cpp furrow_config.cpp planter_config.cpp planter_model_file.cpp
    lab_soil.cpp lab_measurement.cpp repose_config.cpp rolling_config.cpp
    penetrometer_config.cpp direct_shear_config.cpp servo_lid.cpp sweep_config.cpp
    calibration_config.cpp)
list(TRANSFORM FURROW_FUZZ_CONFIG_SOURCES PREPEND ${CMAKE_SOURCE_DIR}/scenarios/)
add_library(furrow_fuzz_config STATIC ${FURROW_FUZZ_CONFIG_SOURCES})
add_dependencies(furrow_fuzz_config furrow_version)
target_compile_definitions(furrow_fuzz_config PRIVATE FURROW_MODELS_DIR="${CMAKE_SOURCE_DIR}/models")
target_include_directories(furrow_fuzz_config PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(furrow_fuzz_config PUBLIC furrow_fuzz_mesh_io furrow_fuzz_mbd_model furrow_dem
                      furrow_doe yaml-cpp nlohmann_json::nlohmann_json PRIVATE furrow_warnings)

add_executable(fuzz_mesh_reader fuzz_mesh_reader.cpp)
target_link_libraries(fuzz_mesh_reader PRIVATE furrow_fuzz_mesh_io furrow_warnings)
add_executable(fuzz_scenario_config fuzz_scenario_config.cpp)
target_compile_definitions(fuzz_scenario_config PRIVATE
                           FURROW_FUZZ_MODELS_DIR="${CMAKE_SOURCE_DIR}/models"
                           FURROW_FUZZ_SCENARIOS_DIR="${CMAKE_SOURCE_DIR}/scenarios")
target_link_libraries(fuzz_scenario_config PRIVATE furrow_fuzz_config furrow_warnings)
foreach(t fuzz_mesh_reader fuzz_scenario_config)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
endforeach()

# The fixed-length runs as ctest tests (label `fuzz`): what scripts/fuzz.sh runs, seeded
# from the repository's own scenario files, models and meshes and the bad-input corpus.
set(FURROW_FUZZ_RUNS 20000 CACHE STRING "libFuzzer -runs for each fuzz target")
set(FURROW_FUZZ_MAX_TIME 300 CACHE STRING "libFuzzer -max_total_time guard for each target, s")
file(GLOB FURROW_FUZZ_CONFIG_SEEDS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/scenarios/*.yaml
     ${CMAKE_SOURCE_DIR}/models/*/*.yaml ${CMAKE_SOURCE_DIR}/tests/data/bad_inputs/*.yaml)
file(GLOB FURROW_FUZZ_MESH_SEEDS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/models/meshes/*.stl
     ${CMAKE_SOURCE_DIR}/fuzz/seeds/* ${CMAKE_SOURCE_DIR}/tests/data/bad_inputs/*.stl
     ${CMAKE_SOURCE_DIR}/tests/data/bad_inputs/*.obj)
foreach(t mesh_reader scenario_config)
  if(t STREQUAL "mesh_reader")
    set(seeds ${FURROW_FUZZ_MESH_SEEDS})
  else()
    set(seeds ${FURROW_FUZZ_CONFIG_SEEDS})
  endif()
  add_test(NAME fuzz:${t}
           COMMAND ${CMAKE_SOURCE_DIR}/fuzz/run_fuzzer.sh $<TARGET_FILE:fuzz_${t}>
                   ${CMAKE_BINARY_DIR}/fuzz_runs/${t} ${FURROW_FUZZ_RUNS} ${FURROW_FUZZ_MAX_TIME}
                   ${seeds})
  set_tests_properties(fuzz:${t} PROPERTIES LABELS fuzz TIMEOUT 900)
endforeach()
