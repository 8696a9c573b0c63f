# binpick_io: JSON input checks and the silhouette file format; core and nlohmann-json only,
# no MuJoCo (the fuzzers and the planner-only tools link it without the simulator).
file(GLOB_RECURSE io_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(binpick_io STATIC ${io_sources})
add_library(binpick::io ALIAS binpick_io)
target_include_directories(binpick_io PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/binpick>)
target_link_libraries(binpick_io PUBLIC binpick_core nlohmann_json::nlohmann_json)
binpick_set_warnings(binpick_io)
