# binpick_eval: file formats, scoring, trials and reports; the binpick command line.
file(GLOB eval_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(binpick_eval STATIC ${eval_sources})
add_library(binpick::eval ALIAS binpick_eval)
target_include_directories(binpick_eval PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(binpick_eval PUBLIC binpick_core nlohmann_json::nlohmann_json)
if(TARGET binpick_sim)
  target_link_libraries(binpick_eval PUBLIC binpick_sim)
endif()
target_compile_definitions(binpick_eval PUBLIC BINPICK_VERSION="${PROJECT_VERSION}")
binpick_set_warnings(binpick_eval)

# Each subcommand lives in eval/cli/<name>_command.cc and registers itself.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
add_executable(binpick ${cli_sources})
target_link_libraries(binpick PRIVATE binpick_eval CLI11::CLI11)
binpick_set_warnings(binpick)
