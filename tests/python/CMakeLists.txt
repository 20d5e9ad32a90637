# pytest suites of the Python package, one CTest test per file (ctest -j runs them in parallel).
# Registered only when the module is built (never in the sanitizer build: see python/CMakeLists.txt).
set(GRASPQ_PYTEST_FILES
  test_quality.py
  test_errors.py
  test_grasp_json.py
  test_hand_object.py
  test_threads.py
  test_memory.py
  test_install.py
  test_stubs.py
  test_plan_rank.py
)
foreach(f ${GRASPQ_PYTEST_FILES})
  get_filename_component(stem ${f} NAME_WE)
  add_test(NAME python.${stem}
           COMMAND ${GRASPQ_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/${f}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python.${stem} PROPERTIES TIMEOUT 600 ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;GRASPQ_CLI=$<TARGET_FILE:graspq_cli>;GRASPQ_DATA_DIR=${GRASPQ_DATA_DIR};GRASPQ_SOURCE_DIR=${PROJECT_SOURCE_DIR};GRASPQ_BUILD_DIR=${PROJECT_BINARY_DIR};GRASPQ_CMAKE=${CMAKE_COMMAND}")
endforeach()
