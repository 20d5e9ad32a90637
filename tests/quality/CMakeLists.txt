# Tests of graspq::quality (one file per header under test).
graspq_add_test(quality_tests
  SOURCES
    contact_test.cc
    grasp_matrix_test.cc
  LIBS graspq::quality)
