articulate_add_test(test_core SOURCES test_se3.cpp test_camera.cpp test_kinematic_model.cpp
                    test_feature_tracks.cpp DEPS articulate::core)
