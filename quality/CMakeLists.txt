# graspq::quality — Eigen + qhull + GLPK (the LP of the statics supports, behind src/lp.h) only. Takes contacts, Jacobians and stiffness as plain values;
# never includes kinematics or objects headers.
graspq_add_library(quality
  SOURCES
    src/contact.cc
    src/backend.cc
    src/grasp_matrix.cc
    src/stiffness.cc
    src/internal_forces.cc
    src/socp.cc
    src/robustness_model.cc
    src/pcr.cc
    src/pcr_exact.cc
    src/pcr_bicchi.cc
    src/pgr_search.cc
    src/pgr_method.cc
    src/pgr_syngrasp.cc
    src/convex_hull.cc
    src/grasp.cc
    src/wrench_space.cc
    src/support.cc
    src/epsilon.cc
    src/explicit_epsilon.cc
    src/uncertainty.cc
    src/uncertainty_statics.cc
    src/realizable_forces.cc
    src/svd6.cc
    src/force_limits.cc
    src/lp_glpk.cc
    src/statics_force_set.cc
    src/statics_support.cc
  PUBLIC_DEPS graspq::common Eigen3::Eigen
  PRIVATE_DEPS Qhull::qhull_r GLPK::glpk Threads::Threads)
