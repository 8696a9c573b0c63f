# Tests mirror the source tree; see cmake/BinpickTesting.cmake for the tier labels.
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(sim)
add_subdirectory(eval)
add_subdirectory(browser)
add_subdirectory(cluster)
# The installed tree and a find_package(binpick) consumer.
add_test(NAME install.install_cli_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_cli_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install.install_cli_test PROPERTIES LABELS "cli;slow;packaging" TIMEOUT ${BINPICK_TEST_TIMEOUT})
# Every shell example in README.md and docs/ runs.
add_test(NAME docs.doc_examples_cli_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs/doc_examples_cli_test.sh $<TARGET_FILE:binpick> ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.doc_examples_cli_test PROPERTIES LABELS "cli;slow;packaging" TIMEOUT ${BINPICK_TEST_TIMEOUT})
