# Tests of graspq::kinematics (one file per header under test).
find_package(nlohmann_json REQUIRED)
graspq_add_test(kinematics_tests
  SOURCES
    urdf_loader_test.cc
    hand_model_test.cc
    forward_kinematics_test.cc
    jacobian_test.cc
    actuation_test.cc
    synergy_test.cc
    validation_test.cc
  LIBS graspq::kinematics nlohmann_json::nlohmann_json)
