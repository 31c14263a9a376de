articulate_add_stage(core DEPS Eigen3::Eigen opencv_core)
