#pragma once
// The interface both trackers share (Katz 2013, Sec. IV-A): frames go in one at a time, and
// the result is the same FeatureTracks whichever tracker made them.
#include <string>

#include "articulate/core/feature_tracks.hpp"
#include "articulate/core/frame.hpp"

namespace articulate::tracking {

/// What happened to the features while tracking; for diagnostics and the --timing summary.
struct TrackingStats {
    int frames = 0;
    int features_created = 0;
    int lost_forward_backward = 0;  ///< failed the forward-backward check
    int lost_depth_jump = 0;        ///< 3-D point moved too fast (KltConfig::max_point_speed)
    int observations_trimmed = 0;   ///< dropped before such a loss (KltConfig::trim_before_loss)
    int lost_out_of_image = 0;      ///< tracked out of the image (or into its border)
    int redetections = 0;           ///< frames on which new features were detected
    int keyframes = 0;              ///< SIFT keyframes
    int revived = 0;                ///< lost features found again by SIFT matching
    int observations_without_depth = 0;  ///< seen, but no valid depth at the pixel
};

class FeatureTracker {
public:
    virtual ~FeatureTracker() = default;
    /// Tracks the features into the next frame (rgb CV_8UC3; depth CV_32FC1 or empty).
    virtual void add_frame(const RgbdFrame& frame) = 0;
    /// The tracks of all frames added so far.
    virtual FeatureTracks tracks() const = 0;
    virtual const TrackingStats& stats() const = 0;
};

}  // namespace articulate::tracking
