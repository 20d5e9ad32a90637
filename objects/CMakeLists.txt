# graspq::objects — Eigen + CGAL + FCL: meshes, validation and repair, mass properties, surface queries,
# collision geometry. CGAL code stays in at most two translation units (each ~45 s / 1.6 GB to compile).
graspq_add_library(objects
  SOURCES
    src/backend.cc
  PUBLIC_DEPS graspq::common Eigen3::Eigen fcl
  PRIVATE_DEPS CGAL::CGAL)
