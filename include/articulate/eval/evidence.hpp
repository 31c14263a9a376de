#pragma once
// What a run knows beyond its model: which body each tracked feature was given, and where the
// features are in the images. Against the true label images this yields the feature-level
// segmentation (adjusted Rand index), overlap for body matching, per-body pixel masks, and
// true body centroids.
#include <Eigen/Core>
#include <map>
#include <opencv2/core.hpp>
#include <vector>

#include "articulate/core/feature_tracks.hpp"

namespace articulate::eval {

struct SegmentationEvidence {
    /// Per feature: the label image at its pixel (which frame: collect_evidence); -1 unknown.
    std::vector<int> true_labels;
    std::vector<int> estimated_labels;  ///< per feature, as the run assigned them (-1 dropped)
    /// Features shared between true body i and estimated body j, and per body totals
    /// (features with a known true label only).
    std::map<std::pair<int, int>, int64_t> feature_overlap;
    std::map<int, int64_t> true_features, estimated_features;
    /// Pixels over the evaluated frames: estimated masks (convex hull of a moving body's
    /// features in that frame) against the true label image. Moving bodies (id >= 1) only.
    std::map<std::pair<int, int>, int64_t> pixel_overlap;
    std::map<int, int64_t> true_pixels, estimated_pixels;
    int mask_frames = 0;
    /// Per true body: mean 3-D point [m] of its features at their first seen frame.
    std::map<int, Eigen::Vector3d> true_centroids;
};

/// label_images[k] is the true label image (CV_16UC1) of frame frames[k] (frames ascending);
/// frames may be a subset of the sequence. The masks are scored at `pixel_frames` (a subset of
/// frames; empty: all of them), and a feature's true label (and its point for the centroids)
/// is read at the first of them where it is seen. A feature the segmentation kept that none of
/// them sees is read at the first of the other frames that sees it: evaluate_run gives the
/// first seen frame of every kept feature, so a body seen only between the scored frames is
/// matched too.
SegmentationEvidence collect_evidence(const FeatureTracks& tracks, const std::vector<int>& labels,
                                      const std::vector<cv::Mat>& label_images,
                                      const std::vector<int>& frames,
                                      const std::vector<int>& pixel_frames = {});

/// Convex-hull mask (CV_8UC1) of the given pixels; empty mask for fewer than 3 pixels.
cv::Mat hull_mask(const std::vector<cv::Point2f>& pixels, cv::Size size);

}  // namespace articulate::eval
