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
    /// Corners are detected per cell of a grid x grid partition, each cell topped up to its
    /// share of max_features with its own quality threshold: a strongly textured table must not
    /// leave a weakly textured lid without features, and features lost where a surface comes
    /// into view are replaced there.
    int detection_grid = 6;
    /// With a grid: no corner weaker than this share of the image's best corner, whatever its
    /// cell (a cell of blank wall would otherwise yield noise corners).
    double min_quality_level = 0.002;
    /// With a grid: cells where more than motion_cell_fraction of the pixels changed by more
    /// than motion_threshold grey levels since the last frame get motion_boost times their
    /// share of max_features (1 = off), so moving bodies carry more features than the
    /// background (Katz 2013 perceives what the robot's push moves; small parts need the
    /// features most); the total may then exceed max_features. Over the simulated suite 4
    /// against 1 typed 67 of its 116 true revolute joints revolute (was 51), 63 of them within
    /// 2 deg / 1 cm (was 50): the microwave's turntable, wheels of the truck, PartNet lids
    /// and doors (BENCHMARK.md, "More corners where the image changed").
    double motion_boost = 4.0;
    double motion_threshold = 25.0;      ///< [grey levels]
    double motion_cell_fraction = 0.02;
    /// More than this share of the cells changed: the camera moved or the light changed, and
    /// no cell is boosted (every cell would be, multiplying the features for nothing).
    double motion_max_changed_share = 0.5;
    /// [px] Lucas-Kanade window. Small: a window that straddles a depth edge is dragged along
    /// by the nearer surface, and one on a turning surface is foreshortened across its width,
    /// so its centre drifts over the surface; both grow with the window. Over the simulated
    /// suite 9 px against OpenCV's 21 put every hinge of the door, laptop, microwave and
    /// occluded box within 2 deg / 1 cm (36 of 36, against 32; the cabinet's door 8 of 9,
    /// against 2) and cut tracking by a tenth (BENCHMARK.md, "Lucas-Kanade window").
    int window_size = 9;
    int pyramid_levels = 3;        ///< covers motions of up to ~ window * 2^levels / 2 pixels
    /// [px] a feature whose backward track misses its start by more than this is dropped: the
    /// window slid onto another surface (occlusion, depth edge) or the track diverged.
    double max_forward_backward_error = 1.0;
    /// [frames] A feature that fails the forward-backward check also loses this many of its
    /// last observations: the window slides off its surface gradually, each step within the
    /// check, until the check fails (a door turning edge-on: a third of its features ended
    /// more than 3 cm off the door in the frames before they were lost, and the greedy
    /// clustering then dropped them as a whole). Features leaving the image keep theirs.
    /// 0 = off.
    int trim_before_loss = 4;
    /// [m/s] A feature whose 3-D point moves faster than this from its last point (plus the
    /// lift's depth-edge tolerance, lift.max_depth_step, for the depth noise) slid onto another
    /// surface at a depth edge without failing the forward-backward check: a window on an arm
    /// reaching past a box stops on the table behind it once the arm's edge has passed, and the
    /// point jumps 45 cm within three frames. The track ends there as at a forward-backward
    /// failure (and loses trim_before_loss observations). Hands and robots move bodies at
    /// under 2 m/s; 0 = off.
    double max_point_speed = 3.0;
    /// Re-detect new corners when fewer than this share of the features alive after the last
    /// detection are still tracked.
    double redetect_fraction = 0.9;
    /// ... and in any case every this many frames [frames] (0 = never), so that surfaces that come into
    /// view (a lid opening, a drawer pulled out) get features while the rest are still tracked.
    int redetect_interval = 3;
    /// No corners where the depth image has no measurement (when depth is given): such a
    /// feature has no 3-D point for the RGB-D pipeline.
    bool require_depth = true;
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
