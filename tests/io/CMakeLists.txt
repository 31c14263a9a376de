articulate_add_test(test_io SOURCES test_model_io.cpp test_sequence_io.cpp test_trajectory_log.cpp
                    DEPS articulate::io ${urdfdom_LIBRARIES})
target_include_directories(test_io PRIVATE ${urdfdom_INCLUDE_DIRS})
