#pragma once
// Overlays for looking at a result: tracked features coloured by body, and the joint axes
// projected into the image (revolute: the axis line; prismatic: an arrow along the direction).
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "articulate/core/camera.hpp"
#include "articulate/core/feature_tracks.hpp"
#include "articulate/core/kinematic_model.hpp"
#include "articulate/io/frame_source.hpp"

namespace articulate::report {

struct OverlayConfig {
    int feature_radius = 3;    ///< [px]
    double axis_length = 0.4;  ///< [m] drawn length of a joint axis
    int every = 1;             ///< write every n-th frame (write_overlays)

    bool is_valid(std::string* why = nullptr) const;
};

/// A distinct colour per body label (BGR); dropped features (-1) are grey.
cv::Scalar body_colour(int label);

/// The frame's image with the features seen in `frame` (label colour) and the model's joint
/// axes; an axis moves with its parent body's pose at `frame` when that pose is valid.
cv::Mat draw_overlay(const cv::Mat& bgr, const PinholeCamera& camera, const FeatureTracks& tracks,
                     const std::vector<int>& labels, const KinematicModel& model, int frame,
                     const OverlayConfig& config);

/// Rewinds `source` and writes dir/NNNNNN.png for every config.every-th frame; returns the
/// number written. Throws InputError when dir cannot be written.
int write_overlays(io::FrameSource& source, const FeatureTracks& tracks,
                   const std::vector<int>& labels, const KinematicModel& model,
                   const std::filesystem::path& dir, const OverlayConfig& config);

}  // namespace articulate::report
