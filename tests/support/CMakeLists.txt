# Shapes shared by the tests and the benchmarks (configured from the root whenever either
# is built): the planner's large jagged outlines.
add_library(binpick_test_shapes STATIC jagged_outlines.cc)
target_link_libraries(binpick_test_shapes PUBLIC binpick_core)
binpick_set_warnings(binpick_test_shapes)
