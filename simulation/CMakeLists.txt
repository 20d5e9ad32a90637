# graspq::simulation — MuJoCo models of graspq hands (MJCF export, compilation). MuJoCo (Debian
# libmujoco-dev 2.2.2, CMake config mujoco::mujoco) is used only in src/mujoco_model.cc; the MJCF text
# generation (mjcf_export.cc, mjcf_mesh.cc) does not include it. Above kinematics and objects (mesh files).
graspq_add_library(simulation
  SOURCES
    src/grasp_scene.cc
    src/grasp_simulation.cc
    src/mjcf_export.cc
    src/mjcf_mesh.cc
    src/mujoco_model.cc
  PUBLIC_DEPS graspq::kinematics
  PRIVATE_DEPS graspq::objects mujoco::mujoco)
