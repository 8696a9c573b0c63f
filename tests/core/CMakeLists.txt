# Test support shared by the core tests: the numeric grasp oracle and the seeded random
# polygon generators. It shares no code with the analytic planner (core/grasp*.cc).
add_library(binpick_test_support STATIC aperture_oracle.cc random_polygons.cc)
target_link_libraries(binpick_test_support PUBLIC binpick_core)
binpick_set_warnings(binpick_test_support)

binpick_add_tests_in_dir(LIBS binpick_core binpick_test_support binpick_test_shapes)
