file(GLOB FURROW_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(furrow_io STATIC ${FURROW_IO_SOURCES})
target_include_directories(furrow_io PUBLIC ${CMAKE_SOURCE_DIR} ${HDF5_C_INCLUDE_DIRS})
target_link_libraries(furrow_io PUBLIC furrow_dem ${HDF5_C_LIBRARIES} yaml-cpp PRIVATE furrow_warnings
                      PkgConfig::CAIRO)
