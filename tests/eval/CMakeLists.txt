binpick_add_tests_in_dir(LABEL eval LIBS binpick_eval)
# End-to-end tests drive the binpick executable.
file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_cli_test.sh)
foreach(script ${cli_tests})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME eval.${name} COMMAND bash ${script} $<TARGET_FILE:binpick> ${PROJECT_SOURCE_DIR})
  set_tests_properties(eval.${name} PROPERTIES LABELS cli TIMEOUT ${BINPICK_TEST_TIMEOUT})
endforeach()
