#include "commands/commands.hpp"

#include <iostream>

namespace articulate::cli {

int run_info(const InfoOptions& options) {
    std::cout << options.input << "\n";
    return 1;
}

}  // namespace articulate::cli
