#pragma once
// SIFT features matched between keyframes (Katz 2013, Sec. IV-A, the "SIFT" tracker): every
// keyframe_interval-th frame, SIFT keypoints are matched against the descriptors of all
// features seen so far, so that a feature hidden for a while (behind the arm) is found again
// under its old id. Between keyframes the features are followed by Lucas-Kanade.
#include <memory>
#include <string>

#include "articulate/tracking/klt_tracker.hpp"

namespace articulate::tracking {

struct SiftKeyframeConfig {
    /// Between keyframes; its Shi-Tomasi re-detection is not used (SIFT supplies the features).
    KltConfig klt;
    int keyframe_interval = 10;  ///< frames; the paper's default
    int max_keypoints = 600;     ///< SIFT keypoints per keyframe (strongest first)
    double ratio = 0.75;         ///< Lowe's ratio test: best / second-best descriptor distance
    /// [px] a keypoint this close to a tracked feature belongs to that feature: not a new one.
    double min_distance = 8.0;

    bool is_valid(std::string* why = nullptr) const;
};

class SiftKeyframeTracker : public FeatureTracker {
public:
    SiftKeyframeTracker(const PinholeCamera& camera, const SiftKeyframeConfig& config);
    ~SiftKeyframeTracker() override;
    SiftKeyframeTracker(const SiftKeyframeTracker&) = delete;
    SiftKeyframeTracker& operator=(const SiftKeyframeTracker&) = delete;

    void add_frame(const RgbdFrame& frame) override;
    FeatureTracks tracks() const override;
    const TrackingStats& stats() const override;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace articulate::tracking
