articulate_add_test(test_io SOURCES test_model_io.cpp test_sequence_io.cpp test_trajectory_log.cpp
                    DEPS articulate::io ${urdfdom_LIBRARIES})
target_include_directories(test_io PRIVATE ${urdfdom_INCLUDE_DIRS})

# The bag reader against bags written by ROS's own message classes (bag_writer.cpp: C++17).
if(ARTICULATE_HAVE_ROSBAG)
  add_library(articulate_test_bag_writer STATIC bag_writer.cpp)
  set_target_properties(articulate_test_bag_writer PROPERTIES CXX_STANDARD 17)
  target_link_libraries(articulate_test_bag_writer PRIVATE articulate_rosbag)
  articulate_add_test(test_rosbag SOURCES test_rosbag.cpp
                      DEPS articulate::io articulate_test_bag_writer opencv_imgcodecs)
endif()
