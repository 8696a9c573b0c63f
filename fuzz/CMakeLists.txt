# libFuzzer targets: fuzz/<name>_fuzz.cc, each with its corpus in fuzz/corpus/<name>/.
# Built only with clang and -DBINPICK_FUZZ=ON (scripts/fuzz.sh does both).
file(GLOB fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cc)
foreach(src ${fuzz_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  binpick_set_warnings(${name})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE binpick_eval)
endforeach()
