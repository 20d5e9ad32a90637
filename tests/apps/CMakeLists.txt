# Tests of the graspq CLI: file formats and end-to-end runs of the binary.
graspq_add_test(apps_tests
  SOURCES
    cli_test.cc
    pose_json_test.cc
  LIBS graspq_app)
add_dependencies(apps_tests graspq_cli)

# `graspq hand ...` (kinematics issue): its own target so it builds without the other commands' tests.
graspq_add_test(hand_cli_tests
  SOURCES
    hand_cli_test.cc
  LIBS graspq_app)
add_dependencies(hand_cli_tests graspq_cli)

# `graspq object ...` (objects issue): its own target, like the hand commands.
graspq_add_test(object_cli_tests
  SOURCES
    object_cli_test.cc
  LIBS graspq_app)
add_dependencies(object_cli_tests graspq_cli)

# `graspq score` and the grasp JSON format (quality-core issue): its own target, like the others.
graspq_add_test(score_cli_tests
  SOURCES
    score_test.cc
  LIBS graspq_app)
add_dependencies(score_cli_tests graspq_cli)

# `graspq score` with contact uncertainty (worst-case Q_ε, ICR radius).
graspq_add_test(uncertainty_cli_tests
  SOURCES
    uncertainty_cli_test.cc
  LIBS graspq_app)
add_dependencies(uncertainty_cli_tests graspq_cli)

# `graspq plan` (planner issue): its own target, like the hand and object commands.
graspq_add_test(plan_cli_tests
  SOURCES
    plan_cli_test.cc
  LIBS graspq_app)
add_dependencies(plan_cli_tests graspq_cli)

# `graspq rank`, `graspq compare-actuation`, `graspq study paper` (experiments issue), `study validation` (issue 19): their own target.
graspq_add_test(experiments_cli_tests
  SOURCES
    rank_cli_test.cc
    rank_records_test.cc
    compare_actuation_cli_test.cc
    study_cli_test.cc
    study_validation_cli_test.cc
  LIBS graspq_app)
add_dependencies(experiments_cli_tests graspq_cli)
if(GRASPQ_SANITIZE)
  # `study validation` on one object instead of two (study_validation_cli_test.cc).
  target_compile_definitions(experiments_cli_tests PRIVATE GRASPQ_TEST_SANITIZED=1)
endif()

# `graspq score`'s robustness fields and PCR / PGR / internal_forces output (robustness issue).
graspq_add_test(score_robustness_tests
  SOURCES
    score_robustness_test.cc
  LIBS graspq_app)
add_dependencies(score_robustness_tests graspq_cli)

# `graspq plan --hand H --object O` with the defaults for every bundled hand and object (issue 16).
graspq_add_test(bundled_defaults_cli_tests
  SOURCES
    bundled_defaults_cli_test.cc
  LIBS graspq_app)
add_dependencies(bundled_defaults_cli_tests graspq_cli)
if(GRASPQ_SANITIZE)
  # ~10x slower: a cover of the matrix (every hand and object once) and no full-budget runs.
  target_compile_definitions(bundled_defaults_cli_tests PRIVATE GRASPQ_REDUCED_MATRIX=1)
endif()

# The bundled mesh hand end to end: hand init -> hand info -> plan; URIs; broken meshes (issue 16).
graspq_add_test(mesh_hand_cli_tests
  SOURCES
    mesh_hand_cli_test.cc
  LIBS graspq_app)
add_dependencies(mesh_hand_cli_tests graspq_cli)

# `graspq rank` at 10^5 candidates: peak RSS of the child process. Not in the sanitizer build (RSS there is
# ASan's shadow memory, and the run is 10x slower).
if(NOT GRASPQ_SANITIZE)
  graspq_add_test(rank_scale_cli_tests
    SOURCES
      rank_scale_cli_test.cc
    LIBS graspq_app)
  add_dependencies(rank_scale_cli_tests graspq_cli)
endif()

# `graspq view` and `plan --scene` (scene issue): glTF scenes checked by tests/scene/glb_check.h.
graspq_add_test(view_cli_tests
  SOURCES
    view_cli_test.cc
  LIBS graspq_app)
add_dependencies(view_cli_tests graspq_cli)

# `graspq plan` with the 3-finger gripper on CGAL demo meshes main refused (issue 12: repair, alpha-wrap
# proxies, scale sanity). Not in the sanitizer build: three planner runs on ~10k-triangle proxies.
if(NOT GRASPQ_SANITIZE)
  graspq_add_test(real_mesh_plan_cli_tests
    SOURCES
      real_mesh_plan_cli_test.cc
    LIBS graspq_app)
  add_dependencies(real_mesh_plan_cli_tests graspq_cli)
  target_compile_definitions(real_mesh_plan_cli_tests PRIVATE
    GRASPQ_CGAL_MESHES_DIR="${PROJECT_BINARY_DIR}/tests/objects/cgal_data/data/meshes")
endif()
