articulate_add_test(test_motion SOURCES test_rigid_fit.cpp test_body_poses.cpp DEPS articulate::motion)
