# libFuzzer targets: fuzz/<name>_fuzz.cc, each with its corpus in fuzz/corpus/<name>/.
# Built only with clang and -DBINPICK_FUZZ=ON (scripts/fuzz.sh does both). Each links
# the lowest layer it needs: the break-point fuzzer builds with binpick_core alone.
# The libraries get coverage instrumentation too, so that libFuzzer is guided by the code
# under test and not only by the fuzz target's own lines.
foreach(lib binpick_core binpick_sim binpick_eval)
  if(TARGET ${lib})
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
endforeach()
# Warnings are policed by the gcc builds. clang also flags a float initialising a double
# (-Wdouble-promotion, MuJoCo's float arrays in sim/) and unused private fields, which gcc
# accepts: here they only warn.
if(TARGET binpick_sim)
  target_compile_options(binpick_sim PRIVATE -Wno-error=double-promotion
                                             -Wno-error=unused-private-field)
endif()
set(binpick_fuzz_libs_breakpoint_fuzz binpick_core)
set(binpick_fuzz_libs_scenario_fuzz binpick_sim)
set(binpick_fuzz_libs_mesh_fuzz binpick_sim)
file(GLOB fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cc)
foreach(src ${fuzz_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  binpick_set_warnings(${name})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  if(DEFINED binpick_fuzz_libs_${name})
    target_link_libraries(${name} PRIVATE ${binpick_fuzz_libs_${name}})
  else()
    target_link_libraries(${name} PRIVATE binpick_eval)
  endif()
endforeach()

# A short run of every fuzzer as a ctest entry (fuzz.<name>), in a fuzz build with tests
# on: `cmake -DCMAKE_CXX_COMPILER=clang++ -DBINPICK_FUZZ=ON ...` then `ctest -R '^fuzz\.'`.
# New inputs go to the build folder; the committed corpus is only read.
set(BINPICK_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzzer runs as a ctest entry")
if(BINPICK_BUILD_TESTS)
  foreach(src ${fuzz_sources})
    get_filename_component(name ${src} NAME_WE)
    string(REGEX REPLACE "_fuzz$" "" short ${name})
    set(new_corpus ${CMAKE_CURRENT_BINARY_DIR}/new_corpus/${short})
    file(MAKE_DIRECTORY ${new_corpus} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${short})
    add_test(NAME fuzz.${name}
             COMMAND ${name} -max_total_time=${BINPICK_FUZZ_SECONDS} -timeout=10
                     -rss_limit_mb=4096 -print_final_stats=1 ${new_corpus}
                     ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${short})
    set_tests_properties(fuzz.${name} PROPERTIES TIMEOUT 600
                         ENVIRONMENT "BINPICK_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endforeach()
endif()
