articulate_add_test(test_pipeline SOURCES test_katz2013.cpp test_overlay.cpp
                    DEPS articulate::pipeline articulate::report opencv_imgproc)
