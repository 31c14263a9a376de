articulate_add_stage(io DEPS articulate::core nlohmann_json::nlohmann_json opencv_imgcodecs
                     opencv_videoio opencv_imgproc)
