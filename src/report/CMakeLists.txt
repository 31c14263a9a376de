articulate_add_stage(report DEPS articulate::core articulate::io opencv_core
                     PRIVATE_DEPS opencv_imgproc opencv_imgcodecs opencv_videoio)
