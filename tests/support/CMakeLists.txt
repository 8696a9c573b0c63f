# Shapes shared by the tests and the benchmarks (configured from the root whenever either
# is built): the planner's large jagged outlines.
add_library(binpick_test_shapes STATIC jagged_outlines.cc)
target_link_libraries(binpick_test_shapes PUBLIC binpick_core)
binpick_set_warnings(binpick_test_shapes)
# The numeric grasp oracle and the seeded random polygon generators. They share no code
# with the analytic planner (core/planner/).
add_library(binpick_test_support STATIC aperture_oracle.cc random_polygons.cc)
target_link_libraries(binpick_test_support PUBLIC binpick_core)
binpick_set_warnings(binpick_test_support)
if(BINPICK_BUILD_TESTS)
  binpick_add_tests_in_dir(LABEL unit LIBS binpick_test_support)
endif()
# The planner's grasps of the property tests' polygon set, for before/after comparisons
# (scripts/compare_oracle_grasps.py).
add_executable(oracle_set_grasps oracle_set_grasps.cc)
target_link_libraries(oracle_set_grasps PRIVATE binpick_test_support)
binpick_set_warnings(oracle_set_grasps)
