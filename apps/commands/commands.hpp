#pragma once
// Entry points of the `articulate` subcommands. Each takes a plain options struct filled by
// the command-line parser in articulate.cpp and returns the process exit code:
// 0 ok, 1 failure while running, 2 bad usage or bad input (thrown as InputError).
#include <string>
#include <vector>

namespace articulate::cli {

struct InfoOptions {
    std::string input;  ///< sequence folder, TUM folder, video file or trajectory log
    std::string json_out;  ///< optional: also write the summary as JSON here
};
int run_info(const InfoOptions& options);

}  // namespace articulate::cli
