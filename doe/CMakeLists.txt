# Design of experiments: designs, data tables, response-surface fits with ANOVA, optimisation.
# Depends on nothing else in furrowsim, so `furrowsim doe` and the calibrate command share it.
file(GLOB FURROW_DOE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(furrow_doe STATIC ${FURROW_DOE_SOURCES})
target_include_directories(furrow_doe PUBLIC ${CMAKE_SOURCE_DIR})
# Boost.Math (header-only): the F and Student's t distributions of the ANOVA.
target_link_libraries(furrow_doe PUBLIC Eigen3::Eigen PRIVATE Boost::headers furrow_warnings)
