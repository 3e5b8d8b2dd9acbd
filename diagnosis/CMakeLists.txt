# furrow_diagnosis: from recordings to a located mismatch, ranked candidate mechanisms, a
# fitted one and its improvement (docs/diagnosis.md). Drives `furrowsim run` children through
# the scenarios' sweep runner; knows the furrow scenario's keys, not the DEM or DART code.
file(GLOB FURROW_DIAGNOSIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(furrow_diagnosis STATIC ${FURROW_DIAGNOSIS_SOURCES})
add_dependencies(furrow_diagnosis furrow_version)
target_include_directories(furrow_diagnosis PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
# Boost.Math (header-only): the χ² distribution of the mismatch's significance (and of a
# held-out channel's, in the harness' checker).
target_link_libraries(furrow_diagnosis PUBLIC furrow_scenarios furrow_io furrow_doe nlohmann_json::nlohmann_json
                      PRIVATE Boost::headers Eigen3::Eigen furrow_warnings)
