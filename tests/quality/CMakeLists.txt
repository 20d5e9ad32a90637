# Tests of graspq::quality (one file per header under test).
graspq_add_test(quality_tests
  SOURCES
    contact_test.cc
    grasp_matrix_test.cc
    grasp_test.cc
    convex_hull_test.cc
    wrench_space_test.cc
    support_test.cc
    epsilon_test.cc
    explicit_epsilon_test.cc
    realizable_forces_test.cc
  LIBS graspq::quality nlohmann_json::nlohmann_json Threads::Threads)
