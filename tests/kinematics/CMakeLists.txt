# Tests of graspq::kinematics (one file per header under test).
find_package(nlohmann_json REQUIRED)
graspq_add_test(kinematics_tests
  SOURCES
    urdf_loader_test.cc
    resource_uri_test.cc
    sidecar_draft_test.cc
    hand_model_test.cc
    forward_kinematics_test.cc
    jacobian_test.cc
    actuation_test.cc
    synergy_test.cc
    validation_test.cc
  LIBS graspq::kinematics nlohmann_json::nlohmann_json)

# The bundled hand files are generated: they must match scripts/generate_hands.py (deterministic).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME kinematics_generated_hands_up_to_date
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/generate_hands.py --check)
endif()

# The bundled mesh hand (a ROS-like package) is generated too: scripts/generate_mesh_hand.py.
if(Python3_Interpreter_FOUND)
  add_test(NAME kinematics_generated_mesh_hand_up_to_date
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/generate_mesh_hand.py --check)
endif()
