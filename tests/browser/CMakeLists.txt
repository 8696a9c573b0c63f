# Real-browser checks of the HTML pages (headless chromium): labels browser and cli;
# skipped (77) where chromium or the node modules are missing.
add_test(NAME browser.browser_cli_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser_cli_test.sh $<TARGET_FILE:binpick>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/output)
set_tests_properties(browser.browser_cli_test PROPERTIES LABELS "browser;cli" SKIP_RETURN_CODE 77
                     TIMEOUT ${BINPICK_TEST_TIMEOUT})
