#pragma once
// Feature tracks: for each feature and frame, the pixel, the 3-D point lifted from depth,
// and whether it was seen. Stored frame-major per feature so that the segmentation, which
// compares whole trajectories, reads each one contiguously.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace articulate {

struct TrackObservation {
    Eigen::Vector2f pixel{0.0f, 0.0f};  ///< [px]
    Eigen::Vector3f point{0.0f, 0.0f, 0.0f};  ///< [m] camera frame; meaningful if has_point
    bool seen = false;       ///< the 2-D feature was tracked in this frame
    bool has_point = false;  ///< seen and the depth at the pixel was a measurement
};

class FeatureTracks {
public:
    FeatureTracks() = default;
    FeatureTracks(int num_features, int num_frames);

    int num_features() const { return num_features_; }
    int num_frames() const { return num_frames_; }

    TrackObservation& at(int feature, int frame) { return obs_[index(feature, frame)]; }
    const TrackObservation& at(int feature, int frame) const { return obs_[index(feature, frame)]; }

    /// Mean colour of the feature's patch, RGB in [0, 1].
    Eigen::Vector3f& colour(int feature) { return colour_[static_cast<size_t>(feature)]; }
    const Eigen::Vector3f& colour(int feature) const { return colour_[static_cast<size_t>(feature)]; }

    /// Appends a feature with no observations; returns its index.
    int add_feature(const Eigen::Vector3f& colour_rgb = Eigen::Vector3f::Zero());
    /// Appends a frame with every feature unseen; returns its index.
    int add_frame();

    /// Number of frames in which the feature has a 3-D point.
    int num_points(int feature) const;

private:
    size_t index(int feature, int frame) const {
        return static_cast<size_t>(feature) * static_cast<size_t>(num_frames_) +
               static_cast<size_t>(frame);
    }
    int num_features_ = 0;
    int num_frames_ = 0;
    std::vector<TrackObservation> obs_;
    std::vector<Eigen::Vector3f> colour_;
};

/// [m] The reference depth of the noise models that depth_noise_scale scales: Kinect depth
/// noise at 2 m (1.2 cm disparity steps), which the stages' fixed thresholds were set for.
inline constexpr double kNoiseReferenceDepth = 2.0;

/// The factor by which the depth noise of the features' 3-D points exceeds that at
/// `reference_depth` [m]: (z / reference_depth)^2 for z, the median depth (camera z) of the
/// features where each is first seen with a point, beyond it, as Kinect depth noise grows with
/// the square of the depth (Khoshelham, Elberink 2012); 1 at or within it, when no feature has
/// a point, or for reference_depth <= 0 (fixed noise).
double depth_noise_scale(const FeatureTracks& tracks, const std::vector<int>& features,
                         double reference_depth);

}  // namespace articulate
