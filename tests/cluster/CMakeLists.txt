# Cluster tests drive the binpick executable and the scripts in scripts/slurm/.
#   status_cli_test  `binpick status` on hand-made shard folders (label cli)
#   slurm_cli_test   the batch scripts on a one-node Slurm cluster started by
#                    scripts/slurm/local-cluster.sh (labels slurm, cli; skipped, exit 77,
#                    where the daemons cannot start)
add_test(NAME cluster.status_cli_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/status_cli_test.sh $<TARGET_FILE:binpick>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cluster.status_cli_test PROPERTIES LABELS cli TIMEOUT ${BINPICK_TEST_TIMEOUT})
add_test(NAME cluster.slurm_cli_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_cli_test.sh $<TARGET_FILE:binpick>
                 ${PROJECT_SOURCE_DIR})
# Each wait in it is bounded (600 s), generously for loaded machines.
set_tests_properties(cluster.slurm_cli_test PROPERTIES LABELS "slurm;cli;slow" SKIP_RETURN_CODE 77
                     TIMEOUT 1800)
