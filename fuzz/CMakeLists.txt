# libFuzzer targets: fuzz/<name>_fuzz.cc, each with its corpus in fuzz/corpus/<name>/.
# Built only with clang and -DBINPICK_FUZZ=ON (scripts/fuzz.sh does both). Each links
# the lowest layer it needs: the break-point fuzzer builds with binpick_core alone.
# The libraries get coverage instrumentation too, so that libFuzzer is guided by the code
# under test and not only by the fuzz target's own lines.
foreach(lib binpick_core binpick_io binpick_sim binpick_eval)
  if(TARGET ${lib})
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
endforeach()
# BINPICK_FUZZ_ASAN=OFF: UndefinedBehaviorSanitizer only, for long runs where ASan's cost is
# not the code under test's (assimp's OBJ reader allocates and clears a 16 MB buffer per
# file, which ASan maps afresh each time: ~0.2 s per input). To still catch what ASan would
# in binpick's code, such builds check bounds in the standard library (_GLIBCXX_ASSERTIONS)
# and keep assert() and Eigen's index checks on (NDEBUG undefined).
option(BINPICK_FUZZ_ASAN "Fuzz builds use AddressSanitizer (else UBSan only)" ON)
function(binpick_fuzz_drop_asan target)
  foreach(prop COMPILE_OPTIONS LINK_OPTIONS)
    get_target_property(opts ${target} ${prop})
    if(opts)
      list(TRANSFORM opts REPLACE "^-fsanitize=address,undefined$" "-fsanitize=undefined")
      set_target_properties(${target} PROPERTIES ${prop} "${opts}")
    endif()
  endforeach()
  target_compile_options(${target} PRIVATE -UNDEBUG -D_GLIBCXX_ASSERTIONS)
endfunction()
if(NOT BINPICK_FUZZ_ASAN)
  foreach(lib binpick_core binpick_io binpick_sim binpick_eval)
    if(TARGET ${lib})
      binpick_fuzz_drop_asan(${lib})
    endif()
  endforeach()
endif()
set(binpick_fuzz_libs_breakpoint_fuzz binpick_core)
set(binpick_fuzz_args_breakpoint_fuzz -max_len=300)  # 2 + 2..17 x 2..17 nodes + 7 bytes
set(binpick_fuzz_libs_scenario_fuzz binpick_sim)
set(binpick_fuzz_libs_mesh_fuzz binpick_sim)
# The silhouette reader lives in binpick_io, which needs no simulator.
set(binpick_fuzz_libs_silhouette_fuzz binpick_io)
file(GLOB fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cc)
foreach(src ${fuzz_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  binpick_set_warnings(${name})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  if(NOT BINPICK_FUZZ_ASAN)
    binpick_fuzz_drop_asan(${name})
  endif()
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
                     -rss_limit_mb=4096 -print_final_stats=1 ${binpick_fuzz_args_${name}}
                     -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/ ${new_corpus}
                     ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${short})
    set_tests_properties(fuzz.${name} PROPERTIES TIMEOUT 600
                         ENVIRONMENT "BINPICK_SOURCE_DIR=${PROJECT_SOURCE_DIR};LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp;ASAN_OPTIONS=malloc_context_size=5:max_malloc_fill_size=0")
  endforeach()
endif()
