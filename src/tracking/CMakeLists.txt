articulate_add_stage(tracking DEPS articulate::core Eigen3::Eigen opencv_core
                     PRIVATE_DEPS opencv_imgproc opencv_video opencv_features2d)
