# Tests of graspq::experiments (one file per header under test).
find_package(nlohmann_json REQUIRED)
graspq_add_test(experiments_tests
  SOURCES
    actuation_benchmark_test.cc
    csv_test.cc
    external_sort_test.cc
    hand_candidates_test.cc
    line_reader_test.cc
    link_contacts_test.cc
    ordered_stream_test.cc
    paper_study_test.cc
    progress_test.cc
    rank_correlation_test.cc
    shard_test.cc
    top_k_test.cc
  LIBS graspq::experiments nlohmann_json::nlohmann_json)
if(GRASPQ_SANITIZE)
  # The study under the SynGrasp set-up: nz = 1..3 instead of 1..6 (paper_study_test.cc).
  target_compile_definitions(experiments_tests PRIVATE GRASPQ_TEST_SANITIZED=1)
endif()
