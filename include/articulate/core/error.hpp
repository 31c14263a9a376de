#pragma once
// Errors that callers must be able to tell apart: bad input (exit code 2 at the command line)
// and failures while running (exit code 1). Core stages report expected failures (no motion,
// too few features) in their result structs instead of throwing.
#include <stdexcept>
#include <string>

namespace articulate {

/// Bad input: a missing, unreadable or malformed file, or a nonsense option. The message
/// names the file (when there is one) and the problem: "path: problem".
class InputError : public std::runtime_error {
public:
    InputError(const std::string& source, const std::string& problem)
        : std::runtime_error(source.empty() ? problem : source + ": " + problem),
          source_(source), problem_(problem) {}
    const std::string& source() const { return source_; }
    const std::string& problem() const { return problem_; }

private:
    std::string source_;
    std::string problem_;
};

}  // namespace articulate
