# Tests of graspq::kinematics (one file per header under test).
