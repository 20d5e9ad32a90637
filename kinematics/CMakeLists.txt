# graspq::kinematics — Eigen + urdfdom (+ yaml-cpp for the actuation sidecar): hand models, FK,
# Jacobians, actuation and synergies.
# TinyXML (urdfdom's own XML parser) gives the URDF document order and line numbers for messages.
find_library(GRASPQ_TINYXML_LIBRARY NAMES tinyxml REQUIRED)
graspq_add_library(kinematics
  SOURCES
    src/backend.cc
    src/hand_model.cc
    src/urdf_loader.cc
    src/resource_uri.cc
    src/sidecar_draft.cc
    src/sidecar.cc
    src/forward_kinematics.cc
    src/jacobian.cc
    src/actuation.cc
    src/synergy.cc
    src/validation.cc
  PUBLIC_DEPS graspq::common Eigen3::Eigen
  PRIVATE_DEPS ${urdfdom_LIBRARIES} yaml-cpp ${GRASPQ_TINYXML_LIBRARY})
target_include_directories(graspq_kinematics SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_compile_definitions(graspq_kinematics PRIVATE
  GRASPQ_URDFDOM_VERSION="${GRASPQ_URDFDOM_PC_VERSION}" GRASPQ_YAMLCPP_VERSION="${yaml-cpp_VERSION}")
