# Tests of graspq::objects (one file per header under test).
