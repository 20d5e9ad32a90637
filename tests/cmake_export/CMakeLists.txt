# Installs graspq into a scratch prefix, then configures, builds and runs a tiny downstream project
# against the installed package (after OMPL's tests/cmake_export).
add_test(NAME cmake_export.downstream_find_package
  COMMAND ${CMAKE_COMMAND}
    -DGRASPQ_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DDOWNSTREAM_SRC=${CMAKE_CURRENT_SOURCE_DIR}/downstream
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/export_work
    -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DSANITIZE=${GRASPQ_SANITIZE}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_export_test.cmake)
set_tests_properties(cmake_export.downstream_find_package PROPERTIES TIMEOUT 600)
