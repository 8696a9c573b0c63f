binpick_add_tests_in_dir(LABEL eval LIBS binpick_eval)
# End-to-end tests drive the binpick executable.
file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_cli_test.sh)
foreach(script ${cli_tests})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME eval.${name} COMMAND bash ${script} $<TARGET_FILE:binpick> ${PROJECT_SOURCE_DIR})
  set_tests_properties(eval.${name} PROPERTIES LABELS cli TIMEOUT ${BINPICK_TEST_TIMEOUT})
endforeach()
# The capture's PCD files through PCL's own reader (pcl_pcd2ply from pcl-tools): label pcl;
# skipped (exit 77) where pcl-tools is missing outside CI.
add_test(NAME eval.pcl_pcd_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pcl_pcd_test.sh $<TARGET_FILE:binpick>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(eval.pcl_pcd_test PROPERTIES LABELS "pcl;cli" SKIP_RETURN_CODE 77
                     TIMEOUT ${BINPICK_TEST_TIMEOUT})
