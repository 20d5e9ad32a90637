# graspq::planner — OMPL + NLopt + FCL + quality/kinematics/objects: sampling, closing, scoring, refinement.
graspq_add_library(planner
  SOURCES
    src/approach.cc
    src/backend.cc
    src/clearance.cc
    src/closing.cc
    src/least_distance.cc
    src/quasi_static_step.cc
    src/link_motion_bound.cc
    src/conservative_advancement.cc
    src/collision.cc
    src/planner.cc
    src/preshape.cc
    src/scoring.cc
    src/hand_statics.cc
    src/parallel.cc
    src/refine.cc
    src/search_space.cc
    src/opposition.cc
    src/selection.cc
  PUBLIC_DEPS graspq::quality graspq::kinematics graspq::objects
  PRIVATE_DEPS graspq_ompl NLopt::nlopt fcl Threads::Threads)
