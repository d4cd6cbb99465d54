# The Slurm test: a study through a real one-node Slurm cluster and
# deploy/slurm/vivfarm.sbatch (slurm_demo_test.sh says what it checks). It needs
# root, slurm-wlm and munge (scripts/install-deps.sh) and fails, never skips,
# without them. `ctest -L slurm` runs it alone; `ctest -LE slurm` leaves it out.
add_test(NAME slurm_demo_study
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_demo_test.sh $<TARGET_FILE:vivfarm>
          ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/examples/studies/demo.toml)
# RUN_SERIAL: the cluster's node offers every core to the job; other tests
# running beside it would only slow both down. The script's own bounds end
# it well before TIMEOUT, so that it always stops the daemons it started.
set_tests_properties(slurm_demo_study PROPERTIES TIMEOUT 330 LABELS slurm RUN_SERIAL TRUE)
