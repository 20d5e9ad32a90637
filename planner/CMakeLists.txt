# graspq::planner — OMPL + NLopt + FCL + quality/kinematics/objects: sampling, closing, scoring, refinement.
graspq_add_library(planner
  SOURCES
    src/backend.cc
  PUBLIC_DEPS graspq::quality graspq::kinematics graspq::objects
  PRIVATE_DEPS graspq_ompl NLopt::nlopt fcl Threads::Threads)
