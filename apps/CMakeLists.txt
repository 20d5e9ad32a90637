# The graspq command-line tool. graspq_app holds the commands and file formats (JSON I/O) so that
# tests can call them directly; main.cc only dispatches.
#
# graspq_app_io: the grasp file formats (grasp JSON, robustness fields, atomic output) on top of
# graspq::quality alone, so that the Python package (python/) can read and write the CLI's formats
# without depending on the planner and the experiments.
add_library(graspq_app_io STATIC
  io/output.cc
  io/grasp_json.cc
  io/robustness_json.cc
  io/uncertainty_json.cc
  io/reproducer.cc
  io/pose_json.cc
)
target_include_directories(graspq_app_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(graspq_app_io PUBLIC cxx_std_17)
target_link_libraries(graspq_app_io PUBLIC graspq::quality nlohmann_json::nlohmann_json CLI11::CLI11)
graspq_warnings(graspq_app_io)

add_library(graspq_app STATIC
  io/plots.cc
  io/result_scene.cc
  commands/format.cc
  commands/score.cc
  commands/object.cc
  commands/object_options.cc
  commands/hand.cc
  commands/hand_options.cc
  commands/hand_init.cc
  commands/hand_mjcf.cc
  commands/tool_frame.cc
  commands/study.cc
  commands/study_validation.cc
  io/validation_json.cc
  commands/compare_actuation.cc
  commands/rank.cc
  commands/rank_output.cc
  commands/rank_records.cc
  io/candidates_json.cc
  io/planner_reproducer.cc
  commands/plan.cc
  commands/plan_request.cc
  io/plan_json.cc
  commands/view.cc
  commands/dataset.cc
  commands/dataset_plan.cc
  commands/dataset_status.cc
  commands/dataset_merge.cc
  commands/dataset_slurm.cc
  commands/dataset_request.cc
  commands/dataset_record.cc
  commands/simulate.cc
  commands/simulate_input.cc
  io/simulation_json.cc
)
target_include_directories(graspq_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(graspq_app PUBLIC cxx_std_17)
target_link_libraries(graspq_app PUBLIC graspq_app_io graspq::graspq graspq::experiments graspq::scene graspq::dataset graspq::simulation nlohmann_json::nlohmann_json CLI11::CLI11 Threads::Threads)
graspq_warnings(graspq_app)

add_executable(graspq_cli main.cc)
set_target_properties(graspq_cli PROPERTIES OUTPUT_NAME graspq RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(graspq_cli PRIVATE graspq_app)
graspq_warnings(graspq_cli)
install(TARGETS graspq_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
