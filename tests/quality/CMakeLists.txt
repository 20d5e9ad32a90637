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
    epsilon_adversarial_test.cc
    explicit_epsilon_test.cc
    realizable_forces_test.cc
  LIBS graspq::quality nlohmann_json::nlohmann_json Threads::Threads)

# Robustness measures (PCR, PGR, internal forces, SOCP solver). NLopt is linked here only, as an
# independent reference solver; nlohmann_json parses the SynGrasp golden files.
graspq_add_test(robustness_tests
  SOURCES
    stiffness_test.cc
    internal_forces_test.cc
    socp_test.cc
    robustness_test.cc
    golden_syngrasp_test.cc
  LIBS graspq::quality NLopt::nlopt nlohmann_json::nlohmann_json)

# force_limits = statics (issue 22): invariants and a vertex-enumeration reference.
# Worst-case Q_ε under contact uncertainty: 10^4 perturbed grasps per space (10^3 under the sanitizers).
graspq_add_test(uncertainty_tests
  SOURCES uncertainty_test.cc uncertainty_statics_test.cc
  LIBS graspq::quality)
if(GRASPQ_SANITIZE)
  target_compile_definitions(uncertainty_tests PRIVATE GRASPQ_TEST_SANITIZED=1)
endif()

graspq_add_test(statics_tests
  SOURCES statics_force_set_test.cc statics_synergy_test.cc
  LIBS graspq::quality)

# Exact-arithmetic oracle for Q_ε (CGAL's d-dimensional hull with a rational kernel). CGAL stays in
# this one translation unit and this one executable (~45 s / 1.6 GB to compile); the cases are small
# enough to run in seconds, also under the sanitizers.
graspq_add_test(quality_exact_oracle_tests
  SOURCES epsilon_exact_oracle_test.cc
  LIBS graspq::quality CGAL::CGAL)

# The SynGrasp reproduction of the PGR (pgr_syngrasp.h) against BruteForcePGR's numbers (golden data).
graspq_add_test(pgr_syngrasp_tests
  SOURCES pgr_syngrasp_test.cc
  LIBS graspq::quality nlohmann_json::nlohmann_json)
