#pragma once
// Long stages report progress through this callback; the application decides where it goes
// (the CLI prints it on stderr). Core stages never print.
#include <functional>
#include <string>

namespace articulate {

using ProgressCallback = std::function<void(const std::string& stage, int done, int total)>;

}  // namespace articulate
