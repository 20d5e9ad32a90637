# Tests of graspq::planner (one file per header under test).
