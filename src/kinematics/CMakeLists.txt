articulate_add_stage(kinematics DEPS articulate::motion PRIVATE_DEPS Ceres::ceres)
