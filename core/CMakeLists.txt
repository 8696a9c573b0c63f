# binpick_core: pure geometry and planning. Links Eigen and nothing else.
file(GLOB_RECURSE core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(binpick_core STATIC ${core_sources})
add_library(binpick::core ALIAS binpick_core)
target_include_directories(binpick_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/binpick>)
target_link_libraries(binpick_core PUBLIC Eigen3::Eigen)
binpick_set_warnings(binpick_core)
