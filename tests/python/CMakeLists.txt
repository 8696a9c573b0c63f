# The Python module's tests (pytest, with the interpreter the module was built for).
add_test(NAME python_api
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python_api PROPERTIES
  LABELS "python;sim"
  TIMEOUT ${BINPICK_TEST_TIMEOUT}
  ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;BINPICK_SOURCE_DIR=${PROJECT_SOURCE_DIR};BINPICK_CLI=$<TARGET_FILE:binpick>")
