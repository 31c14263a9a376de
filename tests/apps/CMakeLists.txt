# Command-line tests run the real `articulate` executable (run_cli in test_support.hpp).
# One line per test file; each links the stages it inspects the outputs with.
articulate_add_test(test_cli_info SOURCES test_cli_info.cpp DEPS articulate::io)
add_dependencies(test_cli_info articulate)
articulate_add_test(test_cli_fit SOURCES test_cli_fit.cpp DEPS nlohmann_json::nlohmann_json)
add_dependencies(test_cli_fit articulate)
articulate_add_test(test_cli_eval SOURCES test_cli_eval.cpp DEPS articulate::eval articulate::io)
add_dependencies(test_cli_eval articulate)
articulate_add_test(test_cli_push_points SOURCES test_cli_push_points.cpp
                    DEPS articulate::interaction articulate::io nlohmann_json::nlohmann_json)
add_dependencies(test_cli_push_points articulate)
articulate_add_test(test_cli_simulate SOURCES test_cli_simulate.cpp DEPS articulate::io)
add_dependencies(test_cli_simulate articulate)
articulate_add_test(test_cli_run SOURCES test_cli_run.cpp DEPS articulate::io opencv_imgcodecs)
add_dependencies(test_cli_run articulate)
