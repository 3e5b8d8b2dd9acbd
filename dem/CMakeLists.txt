file(GLOB FURROW_DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(furrow_dem STATIC ${FURROW_DEM_SOURCES})
target_include_directories(furrow_dem PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(furrow_dem PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE furrow_warnings)
