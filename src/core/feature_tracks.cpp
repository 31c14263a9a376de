#include "articulate/core/feature_tracks.hpp"

#include <algorithm>

namespace articulate {

FeatureTracks::FeatureTracks(int num_features, int num_frames)
    : num_features_(num_features),
      num_frames_(num_frames),
      obs_(static_cast<size_t>(num_features) * static_cast<size_t>(num_frames)),
      colour_(static_cast<size_t>(num_features), Eigen::Vector3f::Zero()) {}

int FeatureTracks::add_feature(const Eigen::Vector3f& colour_rgb) {
    obs_.resize(obs_.size() + static_cast<size_t>(num_frames_));
    colour_.push_back(colour_rgb);
    return num_features_++;
}

int FeatureTracks::add_frame() {
    // Frame-major per feature: re-layout once per added frame. Trackers that know the length
    // of the sequence construct the tracks at full size instead.
    std::vector<TrackObservation> grown(static_cast<size_t>(num_features_) *
                                        static_cast<size_t>(num_frames_ + 1));
    for (int f = 0; f < num_features_; ++f)
        for (int t = 0; t < num_frames_; ++t)
            grown[static_cast<size_t>(f) * static_cast<size_t>(num_frames_ + 1) +
                  static_cast<size_t>(t)] = obs_[index(f, t)];
    obs_ = std::move(grown);
    return num_frames_++;
}

int FeatureTracks::num_points(int feature) const {
    int n = 0;
    for (int t = 0; t < num_frames_; ++t) n += at(feature, t).has_point ? 1 : 0;
    return n;
}

double depth_noise_scale(const FeatureTracks& tracks, const std::vector<int>& features,
                         double reference_depth) {
    if (!(reference_depth > 0.0)) return 1.0;
    std::vector<double> z;
    z.reserve(features.size());
    for (int f : features)
        for (int t = 0; t < tracks.num_frames(); ++t)
            if (const TrackObservation& o = tracks.at(f, t); o.has_point) {
                z.push_back(static_cast<double>(o.point.z()));
                break;
            }
    if (z.empty()) return 1.0;
    auto mid = z.begin() + static_cast<long>(z.size() / 2);
    std::nth_element(z.begin(), mid, z.end());
    const double r = *mid / reference_depth;
    return r > 1.0 ? r * r : 1.0;
}

}  // namespace articulate
