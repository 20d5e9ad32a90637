# Tests of graspq::simulation (MuJoCo runs fine under ASan/UBSan: registered in both builds).
graspq_add_test(simulation_mjcf_export_test SOURCES mjcf_export_test.cc LIBS graspq::simulation graspq::objects mujoco::mujoco)
graspq_add_test(simulation_hand_mjcf_cli_test SOURCES hand_mjcf_cli_test.cc LIBS graspq::kinematics mujoco::mujoco)
add_dependencies(simulation_hand_mjcf_cli_test graspq_cli)
graspq_add_test(simulation_grasp_simulation_test SOURCES grasp_simulation_test.cc LIBS graspq::simulation graspq::objects)
graspq_add_test(simulation_simulate_cli_test SOURCES simulate_cli_test.cc LIBS nlohmann_json::nlohmann_json graspq::dataset)
add_dependencies(simulation_simulate_cli_test graspq_cli)
