#pragma once
// tracks.csv in a run folder: the tracked features with the body the run gave each, so that
// `articulate eval RUN_DIR SEQUENCE_DIR` can score the segmentation against the true label
// images. One row per observation in which the feature was seen:
//   feature,frame,u,v,x,y,z,label
// u, v [px]; x, y, z [m] in the camera frame (empty when the pixel had no depth); label = the
// feature's body (0 static, 1.. moving, -1 dropped), the same on every row of a feature.
#include <filesystem>
#include <vector>

#include "articulate/core/feature_tracks.hpp"

namespace articulate::eval {

struct LabelledTracks {
    FeatureTracks tracks;
    std::vector<int> labels;  ///< per feature
};

void write_tracks_csv(const std::filesystem::path& path, const FeatureTracks& tracks,
                      const std::vector<int>& labels);
/// Throws InputError naming the file and line on a malformed row, a feature whose label
/// changes between rows, or negative indices. `num_frames` (if > 0) fixes the track length.
LabelledTracks read_tracks_csv(const std::filesystem::path& path, int num_frames = 0);

}  // namespace articulate::eval
