# One helper registers every test: one executable per *_test.cc under the calling folder
# (recursively), named after its path (tests/core/planner/grasp_test.cc ->
# core_planner_grasp_test), its cases discovered by ctest.
#
# Every test carries a tier label and a timeout:
#   unit  pure geometry, planning and file formats: the quick tier (`ctest -L unit`)
#   sim   MuJoCo scenes, sensors, picks and rendering
#   eval  trial runner, statistics, reports (in process)
#   cli   end-to-end runs of the binpick executable
#   slow  anything taking more than a few seconds, on top of its tier label
# BINPICK_SLOW_TESTS lists the executables (by target name) that are slow.
set(BINPICK_TEST_TIMEOUT 600 CACHE STRING "Seconds any one test may take")
function(binpick_add_tests_in_dir)
  cmake_parse_arguments(ARG "" "LABEL" "LIBS;SLOW" ${ARGN})
  file(GLOB_RECURSE test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
  foreach(src ${test_sources})
    file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR}/tests ${src})
    string(REGEX REPLACE "\\.cc$" "" target ${rel})
    string(REPLACE "/" "_" target ${target})
    add_executable(${target} ${src})
    binpick_set_warnings(${target})
    target_link_libraries(${target} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
    target_compile_definitions(${target} PRIVATE BINPICK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    set(labels ${ARG_LABEL})
    if(target IN_LIST ARG_SLOW)
      list(APPEND labels slow)
    endif()
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60
      PROPERTIES ENVIRONMENT "BINPICK_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
                 LABELS "${labels}" TIMEOUT ${BINPICK_TEST_TIMEOUT})
  endforeach()
endfunction()
