# binpick_eval: file formats, scoring, trials and reports; the binpick command line.
file(GLOB_RECURSE eval_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER eval_sources EXCLUDE REGEX "/eval/cli/")
add_library(binpick_eval STATIC ${eval_sources})
add_library(binpick::eval ALIAS binpick_eval)
target_include_directories(binpick_eval PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/binpick>)
target_link_libraries(binpick_eval PUBLIC binpick_sim)
target_compile_definitions(binpick_eval PUBLIC BINPICK_VERSION="${PROJECT_VERSION}")
binpick_set_warnings(binpick_eval)

# Each subcommand lives in eval/cli/<name>_command.cc and registers itself.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
add_executable(binpick ${cli_sources})
target_link_libraries(binpick PRIVATE binpick_eval CLI11::CLI11)
binpick_set_warnings(binpick)
