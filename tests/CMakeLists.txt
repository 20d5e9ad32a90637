find_package(GTest REQUIRED)
include(GoogleTest)

# Absolute paths handed to tests: the repo's data/, tests/data and the shared golden data beside the repo.
set(GRASPQ_DATA_DIR "${PROJECT_SOURCE_DIR}/data")
set(GRASPQ_TEST_DATA_DIR "${PROJECT_SOURCE_DIR}/tests/data")
get_filename_component(GRASPQ_GOLDEN_DIR "${PROJECT_SOURCE_DIR}/../shared/golden" ABSOLUTE)

# graspq_add_test(<name> SOURCES ... LIBS ...): one GoogleTest executable registered with CTest.
function(graspq_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    GRASPQ_DATA_DIR="${GRASPQ_DATA_DIR}"
    GRASPQ_TEST_DATA_DIR="${GRASPQ_TEST_DATA_DIR}"
    GRASPQ_GOLDEN_DIR="${GRASPQ_GOLDEN_DIR}"
    GRASPQ_CLI="$<TARGET_FILE:graspq_cli>")
  graspq_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endfunction()

add_subdirectory(quality)
add_subdirectory(kinematics)
add_subdirectory(objects)
add_subdirectory(planner)
add_subdirectory(experiments)
add_subdirectory(scene)
add_subdirectory(simulation)
add_subdirectory(apps)
add_subdirectory(dataset)
add_subdirectory(cmake_export)
# Python package tests: only when the module is built (not in the sanitizer build).
if(TARGET graspq_python)
  add_subdirectory(python)
endif()
