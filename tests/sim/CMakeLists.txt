binpick_add_tests_in_dir(LABEL sim LIBS binpick_sim)
