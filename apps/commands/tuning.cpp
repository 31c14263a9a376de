#include "commands/tuning.hpp"

#include <sstream>

namespace articulate::cli {

void apply_tuning(const PipelineTuning& t, pipeline::Katz2013Config& c) {
    if (t.min_cluster_fraction) c.segmentation.min_cluster_fraction = *t.min_cluster_fraction;
    // The SIFT mode follows its features between keyframes with the same Lucas-Kanade tracker.
    if (t.klt_window) c.klt.window_size = c.sift.klt.window_size = *t.klt_window;
    if (t.motion_boost) c.klt.motion_boost = c.sift.klt.motion_boost = *t.motion_boost;
    if (t.max_piece_rotation) c.max_piece_rotation = *t.max_piece_rotation;
    if (t.refit_residual_factor) c.motion.fit.refit_residual_factor = *t.refit_residual_factor;
    if (t.noise_reference_depth)
        c.kinematics.noise_reference_depth = c.motion.noise_reference_depth =
            *t.noise_reference_depth;
}

std::string describe_tuning(const PipelineTuning& t) {
    std::ostringstream s;
    const auto add = [&s](const char* flag, const auto& value) {
        s << (s.tellp() > 0 ? " " : "") << flag << " " << value;
    };
    if (t.min_cluster_fraction) add("--min-cluster-fraction", *t.min_cluster_fraction);
    if (t.klt_window) add("--klt-window", *t.klt_window);
    if (t.motion_boost) add("--motion-boost", *t.motion_boost);
    if (t.max_piece_rotation) add("--max-piece-rotation", *t.max_piece_rotation);
    if (t.refit_residual_factor) add("--refit-residual-factor", *t.refit_residual_factor);
    if (t.noise_reference_depth) add("--noise-reference-depth", *t.noise_reference_depth);
    return s.str();
}

}  // namespace articulate::cli
