articulate_add_stage(interaction DEPS articulate::core articulate::segmentation Eigen3::Eigen opencv_core
                     PRIVATE_DEPS opencv_imgproc opencv_video ${PCL_LIBRARIES})
