articulate_add_stage(motion DEPS articulate::core Eigen3::Eigen)
