# Tests of graspq::dataset (one file per header under test) and of `graspq dataset ...`.
graspq_add_test(dataset_tests
  SOURCES
    manifest_test.cc
    jobs_test.cc
    job_file_test.cc
    run_test.cc
    status_merge_test.cc
  LIBS graspq::dataset)

graspq_add_test(dataset_cli_tests
  SOURCES
    dataset_cli_test.cc
  LIBS graspq::dataset nlohmann_json::nlohmann_json)
add_dependencies(dataset_cli_tests graspq_cli)

# Tests that run outside the sanitizer build only: the Python interpreter (h5py) is not built with ASan, and
# the single-node Slurm test starts daemons that run the (Release) graspq binary. Both exit 77 (skipped) with
# a message when what they need is missing (not root, no slurm-wlm / munge, no python3-h5py).
if(NOT GRASPQ_SANITIZE)
  add_test(NAME dataset.h5py_reads_job_and_merged_files
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/h5py_test.py $<TARGET_FILE:graspq_cli>
            ${GRASPQ_DATA_DIR}/datasets/bundled_small.json)
  set_tests_properties(dataset.h5py_reads_job_and_merged_files PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
  add_test(NAME dataset.slurm_single_node_array_resubmit_merge
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:graspq_cli>
            ${GRASPQ_DATA_DIR}/datasets/bundled_small.json ${CMAKE_CURRENT_SOURCE_DIR}/compare_grasps.py)
  set_tests_properties(dataset.slurm_single_node_array_resubmit_merge PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180
                       RUN_SERIAL TRUE)
endif()
