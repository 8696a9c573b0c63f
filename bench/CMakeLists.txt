# One Google Benchmark executable per bench/*_bench.cc. Not part of ctest.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  binpick_set_warnings(${name})
  target_link_libraries(${name} PRIVATE binpick_eval benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE BINPICK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
# trials_bench times binpick's calls to mj_step / mj_forward through linker wraps.
if(TARGET trials_bench)
  target_link_options(trials_bench PRIVATE -Wl,--wrap=mj_step -Wl,--wrap=mj_forward)
endif()
# The planner benchmark's outlines come from the shapes shared with the tests.
if(TARGET planner_bench)
  target_link_libraries(planner_bench PRIVATE binpick_test_shapes)
endif()
