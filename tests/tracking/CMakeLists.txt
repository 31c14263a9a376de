articulate_add_test(test_tracking SOURCES test_lift.cpp test_klt_tracker.cpp test_sift_keyframes.cpp
                    DEPS articulate::tracking opencv_imgproc)
