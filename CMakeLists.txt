cmake_minimum_required(VERSION 3.25)
project(furrowsim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g -DNDEBUG")

option(FURROW_NATIVE "Tune for this machine's CPU (-march=native); off for portable builds" OFF)
option(FURROW_BUILD_TESTS "Build the Catch2 test suite" ON)
option(FURROW_BUILD_BENCH "Build the benchmarks" ON)
# libFuzzer targets in fuzz/ (clang; the `fuzz` preset, scripts/fuzz.sh). The libraries
# are then built only as far as the fuzz targets need them.
option(FURROW_BUILD_FUZZ "Build the libFuzzer targets (clang only)" OFF)
option(FURROW_TESTS_DEM_ONLY "Build only the DEM tests (the ThreadSanitizer preset)" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
# Boost.Math, header-only: the F and t distributions of the DOE ANOVA (doe/ only).
find_package(Boost 1.74 REQUIRED)
# DART 6.12: the multibody side, linked by mbd/ only.
find_package(DART 6.12 REQUIRED COMPONENTS utils-urdf CONFIG)
# cairo: draws the PNG plots, linked by io/ only (and the tests, which read the PNGs back).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

# Project-wide warnings, applied to our own targets only.
add_library(furrow_warnings INTERFACE)
target_compile_options(furrow_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                 -Wno-sign-conversion)
if(FURROW_NATIVE)
  target_compile_options(furrow_warnings INTERFACE -march=native)
endif()

# Code version written into every output: git describe (plus a dirty flag) at every build,
# by cmake/write_version.cmake; targets that include furrow_version.h depend on it.
set(FURROW_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/furrow_version.h)
add_custom_target(furrow_version
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                          -DOUT=${FURROW_VERSION_HEADER} -DPROJECT_VERSION=${PROJECT_VERSION}
                          -P ${CMAKE_SOURCE_DIR}/cmake/write_version.cmake
                  BYPRODUCTS ${FURROW_VERSION_HEADER}
                  COMMENT "furrow_version.h from git describe")

if(FURROW_BUILD_FUZZ)
  set(FURROW_LIBRARY_SCOPE EXCLUDE_FROM_ALL)
endif()
add_subdirectory(dem ${FURROW_LIBRARY_SCOPE})
add_subdirectory(mbd ${FURROW_LIBRARY_SCOPE})
add_subdirectory(io ${FURROW_LIBRARY_SCOPE})
add_subdirectory(coupling ${FURROW_LIBRARY_SCOPE})
add_subdirectory(scenarios ${FURROW_LIBRARY_SCOPE})
add_subdirectory(doe ${FURROW_LIBRARY_SCOPE})
add_subdirectory(diagnosis ${FURROW_LIBRARY_SCOPE})
add_subdirectory(app ${FURROW_LIBRARY_SCOPE})
add_subdirectory(tools ${FURROW_LIBRARY_SCOPE})
if(FURROW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FURROW_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FURROW_BUILD_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()
