# graspq::kinematics — Eigen + urdfdom (+ yaml-cpp for the actuation sidecar): hand models, FK,
# Jacobians, actuation and synergies.
graspq_add_library(kinematics
  SOURCES
    src/backend.cc
  PUBLIC_DEPS graspq::common Eigen3::Eigen
  PRIVATE_DEPS ${urdfdom_LIBRARIES} yaml-cpp)
target_include_directories(graspq_kinematics SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_compile_definitions(graspq_kinematics PRIVATE
  GRASPQ_URDFDOM_VERSION="${GRASPQ_URDFDOM_PC_VERSION}" GRASPQ_YAMLCPP_VERSION="${yaml-cpp_VERSION}")
