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
