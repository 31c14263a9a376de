#pragma once
// The pipeline settings that `run` and `eval` share (PipelineTuning): applied to a config in
// one place, so that a suite measures the pipeline `run` would use with the same options.
#include <string>

#include "articulate/pipeline/katz2013.hpp"
#include "commands/commands.hpp"

namespace articulate::cli {

/// Sets the tuned fields of c (both trackers' KLT settings); the others are left as they are.
void apply_tuning(const PipelineTuning& tuning, pipeline::Katz2013Config& c);

/// The options as given on the command line ("--klt-window 11 --motion-boost 2"), empty when
/// none is set: a suite run with them says so, so that no table of it passes for the default's.
std::string describe_tuning(const PipelineTuning& tuning);

}  // namespace articulate::cli
