graspq_add_test(simulation_mjcf_export_test SOURCES mjcf_export_test.cc LIBS graspq::simulation graspq::objects mujoco::mujoco)
