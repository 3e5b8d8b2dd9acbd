# furrow_coupling: the co-simulation of mbd/ (DART planter) and dem/ (the soil bin), and the
# furrow metrics computed from both. The only library that sees both sides; it talks to
# each through plain structs (pose, twist, wrench).
file(GLOB FURROW_COUPLING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(furrow_coupling STATIC ${FURROW_COUPLING_SOURCES})
target_include_directories(furrow_coupling PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(furrow_coupling PUBLIC furrow_dem furrow_mbd PRIVATE furrow_warnings)
