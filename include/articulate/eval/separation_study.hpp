#pragma once
// Separation study after Katz et al., ICRA 2013, Fig. 3: how much two rigid bodies must move
// relative to each other before the greedy segmentation (Sec. IV-B) reports them as separate,
// at several depth noise levels. Synthetic feature tracks, no rendering: two side-by-side
// bodies at a working distance, one still, one translated sideways or turned in the image
// plane about its centre, depth through the Kinect disparity model (quantised to 1/8 px) with
// Gaussian disparity noise.
#include <cstdint>
#include <string>
#include <vector>

#include "articulate/core/feature_tracks.hpp"
#include "articulate/core/progress.hpp"
#include "articulate/segmentation/greedy_rigid.hpp"

namespace articulate::eval {

struct SeparationConfig {
    /// Gaussian disparity noise levels [px]; 0.05 px is the simulator's default sensor. The
    /// depth noise at distance z is about z^2 / (f b) * sigma (f = 575 px, b = 0.075 m).
    std::vector<double> disparity_sigmas{0.0, 0.05, 0.1, 0.2, 0.4};
    double focal_length = 575.0;    ///< [px] Kinect depth camera
    double baseline = 0.075;        ///< [m]
    double disparity_step = 0.125;  ///< [px] Kinect disparity quantisation
    double distance = 1.5;          ///< [m] from the camera to the bodies
    double body_width = 0.2;        ///< [m] side of each body's square face
    double gap = 0.02;              ///< [m] between the two bodies
    int features_per_body = 40;
    int frames = 30;                   ///< the motion grows linearly over the frames
    double translation_step = 0.0025;  ///< [m] sweep step
    double max_translation = 0.15;     ///< [m]
    double rotation_step_deg = 0.5;
    double max_rotation_deg = 90.0;
    int trials = 5;  ///< seeds per noise level; the median is reported
    uint64_t seed = 1;
    segmentation::GreedyConfig greedy;

    bool is_valid(std::string* why = nullptr) const;
};

enum class RelativeMotion { Translation, Rotation };

struct TwoBodyTracks {
    FeatureTracks tracks;
    std::vector<int> truth;  ///< 0 still body, 1 moving body
};

/// Tracks of the two bodies when the moving one ends `amount` away ([m] sideways or [rad]
/// about its centre) after config.frames frames; noise drawn from `seed`.
TwoBodyTracks make_two_body_tracks(RelativeMotion motion, double amount, double disparity_sigma,
                                   const SeparationConfig& config, uint64_t seed);

/// Separate: the majority labels of the two bodies' features differ and neither is "dropped".
bool bodies_separated(const std::vector<int>& labels, const std::vector<int>& truth);

struct SeparationRow {
    double disparity_sigma = 0.0;  ///< [px]
    double depth_sigma_mm = 0.0;   ///< [mm] the same noise as depth at config.distance
    double translation_cm = 0.0;   ///< median smallest separating translation; NaN if none
    double rotation_deg = 0.0;     ///< median smallest separating rotation; NaN if none
    int translation_trials_separated = 0, rotation_trials_separated = 0;
    int trials = 0;
};

struct SeparationResult {
    bool ok = false;
    std::vector<SeparationRow> rows;
    std::string message;
};

SeparationResult run_separation_study(const SeparationConfig& config,
                                      const ProgressCallback& progress = {});
std::string to_markdown(const SeparationResult& result);

}  // namespace articulate::eval
