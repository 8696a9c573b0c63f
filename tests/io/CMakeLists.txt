binpick_add_tests_in_dir(LABEL unit LIBS binpick_io)
