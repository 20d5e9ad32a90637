# Tests of the graspq CLI: file formats and end-to-end runs of the binary.
graspq_add_test(apps_tests
  SOURCES
    cli_test.cc
  LIBS graspq_app)
add_dependencies(apps_tests graspq_cli)
