articulate_add_test(test_segmentation_greedy SOURCES test_greedy_pairwise_ranges.cpp test_greedy_rigid.cpp
                    DEPS articulate::segmentation)
articulate_add_test(test_randomized_rigid SOURCES test_randomized_rigid.cpp DEPS articulate::segmentation)
