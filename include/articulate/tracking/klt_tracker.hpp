#pragma once
// Shi-Tomasi corners tracked by pyramidal Lucas-Kanade with a forward-backward check, lost
// features replaced by re-detection (Katz 2013, Sec. IV-A, the "KLT" tracker).
#include <memory>
#include <string>
#include <vector>

#include "articulate/core/camera.hpp"
#include "articulate/tracking/feature_tracker.hpp"
#include "articulate/tracking/lift.hpp"

namespace articulate::tracking {

struct KltConfig {
    int max_features = 400;        ///< features tracked at once (Katz 2013 uses a few hundred)
    double quality_level = 0.01;   ///< Shi-Tomasi: minimum eigenvalue relative to the best corner
    double min_distance = 8.0;     ///< [px] between features, so they spread over the bodies
    int block_size = 5;            ///< [px] corner response window
    /// Corners are detected per cell of a grid x grid partition, each with its own quality
    /// threshold and share of the features: a strongly textured table must not leave a weakly
    /// textured lid without features.
    int detection_grid = 1;
    int window_size = 21;          ///< [px] Lucas-Kanade window
    int pyramid_levels = 3;        ///< covers motions of up to ~ window * 2^levels / 2 pixels
    /// [px] a feature whose backward track misses its start by more than this is dropped: the
    /// window slid onto another surface (occlusion, depth edge) or the track diverged.
    double max_forward_backward_error = 1.0;
    /// Re-detect new corners when fewer than this share of max_features are alive.
    double redetect_fraction = 0.9;
    /// ... and in any case every this many frames [frames] (0 = never), so that surfaces that come into
    /// view (a lid opening, a drawer pulled out) get features while the rest are still tracked.
    int redetect_interval = 0;
    bool redetect = true;          ///< off when another detector supplies features (SIFT mode)
    int border = 8;                ///< [px] features within this margin of the edge are dropped
    LiftConfig lift;

    bool is_valid(std::string* why = nullptr) const;
};

class KltTracker : public FeatureTracker {
public:
    KltTracker(const PinholeCamera& camera, const KltConfig& config);
    ~KltTracker() override;
    KltTracker(const KltTracker&) = delete;
    KltTracker& operator=(const KltTracker&) = delete;

    void add_frame(const RgbdFrame& frame) override;
    FeatureTracks tracks() const override;
    const TrackingStats& stats() const override;

    // For detectors layered on top (SIFT keyframes): act on the frame added last.
    /// Ids of the features tracked into the last frame.
    std::vector<int> active_features() const;
    /// Pixel of a feature in the last frame in which it was seen.
    Eigen::Vector2f last_pixel(int feature) const;
    bool is_active(int feature) const;
    /// Starts a new feature at `pixel` of the last frame; returns its id.
    int start_feature(const Eigen::Vector2f& pixel);
    /// Resumes a lost feature at `pixel` of the last frame.
    void revive_feature(int feature, const Eigen::Vector2f& pixel);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace articulate::tracking
