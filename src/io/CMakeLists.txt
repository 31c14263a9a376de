articulate_add_stage(io DEPS articulate::core nlohmann_json::nlohmann_json opencv_imgcodecs
                     opencv_videoio opencv_imgproc)
if(ARTICULATE_HAVE_ROSBAG)
  target_link_libraries(articulate_io PRIVATE articulate_rosbag)
endif()
