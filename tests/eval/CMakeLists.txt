articulate_add_test(test_eval SOURCES test_joint_metrics.cpp test_adjusted_rand.cpp
                    test_mask_and_confusion.cpp test_assignment.cpp test_model_evaluation.cpp
                    test_articulation_logs.cpp test_separation_study.cpp
                    test_suite.cpp test_evidence.cpp
                    DEPS articulate::eval)
