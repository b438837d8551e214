# Slurm (issue 16), ctest label `cluster`: a one-node cluster started and
# stopped by the test itself (needs slurm-wlm and munge, tools/setup.sh).
add_test(NAME cluster.prism_farm
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/farm_test.sh $<TARGET_FILE:prism> ${PROJECT_SOURCE_DIR})
# Mostly waiting (daemon start-up, squeue polls) on little CPU: it starts
# first (COST) and overlaps the other tests instead of running alone at
# the end (it was RUN_SERIAL: ~17 s of both cores idle in CI).
set_tests_properties(cluster.prism_farm PROPERTIES LABELS cluster TIMEOUT 90 COST 1000)
