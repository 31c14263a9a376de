articulate_add_stage(eval DEPS articulate::core articulate::io articulate::segmentation
                     articulate::kinematics articulate::pipeline articulate::sim opencv_core
                     opencv_imgproc nlohmann_json::nlohmann_json)
