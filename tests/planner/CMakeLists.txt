# Tests of graspq::planner (one file per header under test, plus end-to-end planning runs).
# The real scanned mesh: CGAL's bunny from Debian's libcgal-demo (as the objects tests do).
set(GRASPQ_PLANNER_CGAL_TAR "/usr/share/doc/libcgal-dev/data.tar.gz")
set(GRASPQ_PLANNER_BUNNY "${CMAKE_CURRENT_BINARY_DIR}/cgal_data/data/meshes/bunny00.off")
if(EXISTS "${GRASPQ_PLANNER_CGAL_TAR}" AND NOT EXISTS "${GRASPQ_PLANNER_BUNNY}")
  file(MAKE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/cgal_data")
  execute_process(COMMAND tar xzf "${GRASPQ_PLANNER_CGAL_TAR}" data/meshes/bunny00.off
                  WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/cgal_data" RESULT_VARIABLE _bunny_result)
  if(NOT _bunny_result EQUAL 0)
    message(WARNING "extracting bunny00.off from ${GRASPQ_PLANNER_CGAL_TAR} failed: the bunny planning test will fail")
  endif()
endif()

graspq_add_test(planner_tests
  SOURCES
    parallel_test.cc
    selection_test.cc
    refine_test.cc
    search_space_test.cc
    opposition_test.cc
    clearance_test.cc
    closing_test.cc
    approach_test.cc
    mesh_links_test.cc
    closing_advancement_test.cc
    least_distance_test.cc
    closing_quasi_static_test.cc
    hand_statics_test.cc
  LIBS graspq::planner graspq::objects)
# closing_advancement_test.cc, least_distance_test.cc and closing_quasi_static_test.cc use internals of the
# closing (planner/src).
target_include_directories(planner_tests PRIVATE ${PROJECT_SOURCE_DIR}/planner/src)
if(GRASPQ_SANITIZE)
  target_compile_definitions(planner_tests PRIVATE GRASPQ_TEST_SANITIZED=1)
endif()

# End-to-end planning runs (a few seconds each in Release; test names PlannerRun.*, exclude with ctest -E PlannerRun).
graspq_add_test(planner_run_tests
  SOURCES
    planner_test.cc
  LIBS graspq::planner)
target_compile_definitions(planner_run_tests PRIVATE GRASPQ_BUNNY_MESH="${GRASPQ_PLANNER_BUNNY}")
