# Command-line tests run the real `articulate` executable (run_cli in test_support.hpp).
# One line per test file; each links the stages it inspects the outputs with.
articulate_add_test(test_cli_info SOURCES test_cli_info.cpp DEPS articulate::io)
add_dependencies(test_cli_info articulate)
