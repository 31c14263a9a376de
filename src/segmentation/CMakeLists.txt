articulate_add_stage(segmentation DEPS articulate::core Eigen3::Eigen opencv_core)
