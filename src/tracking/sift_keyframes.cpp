#include "articulate/tracking/sift_keyframes.hpp"

#include <limits>
#include <stdexcept>
#include <unordered_map>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

namespace articulate::tracking {

bool SiftKeyframeConfig::is_valid(std::string* why) const {
    auto fail = [why](const char* m) {
        if (why) *why = m;
        return false;
    };
    if (keyframe_interval < 1) return fail("keyframe_interval must be >= 1");
    if (max_keypoints < 1) return fail("max_keypoints must be >= 1");
    if (!(ratio > 0.0 && ratio <= 1.0)) return fail("ratio must be in (0, 1]");
    if (!(min_distance >= 0.0)) return fail("min_distance must be >= 0");
    return klt.is_valid(why);
}

struct SiftKeyframeTracker::Impl {
    SiftKeyframeConfig config;
    std::unique_ptr<KltTracker> klt;
    cv::Ptr<cv::SIFT> sift;
    cv::BFMatcher matcher{cv::NORM_L2};
    cv::Mat bank;                  ///< one descriptor row per feature with a descriptor
    std::vector<int> bank_feature; ///< feature id of each row
    TrackingStats stats;
    int frame = -1;

    // One keyframe: detect, match against every known feature's descriptor (Lowe's ratio
    // test), then confirm tracked features, revive lost ones, and start new ones.
    void keyframe(const cv::Mat& bgr) {
        cv::Mat grey;
        cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
        std::vector<cv::KeyPoint> keypoints;
        cv::Mat descriptors;
        sift->detectAndCompute(grey, cv::noArray(), keypoints, descriptors);
        if (keypoints.empty()) return;

        std::vector<int> match_of(keypoints.size(), -1);  // bank row per keypoint
        if (!bank.empty()) {
            std::vector<std::vector<cv::DMatch>> knn;
            matcher.knnMatch(descriptors, bank, knn, 2);
            // A feature is claimed by its best keypoint only.
            std::unordered_map<int, std::pair<float, int>> best;  // row -> (distance, keypoint)
            for (size_t q = 0; q < knn.size(); ++q) {
                if (knn[q].empty()) continue;
                const cv::DMatch& m = knn[q][0];
                if (knn[q].size() > 1 && m.distance > config.ratio * knn[q][1].distance) continue;
                auto it = best.find(m.trainIdx);
                if (it == best.end() || m.distance < it->second.first)
                    best[m.trainIdx] = {m.distance, static_cast<int>(q)};
            }
            for (const auto& [row, dk] : best) match_of[static_cast<size_t>(dk.second)] = row;
        }

        auto active = klt->active_features();
        std::vector<Eigen::Vector2f> active_px;
        for (int id : active) active_px.push_back(klt->last_pixel(id));
        const auto near_active = [&](const Eigen::Vector2f& p, int except) {
            for (size_t i = 0; i < active.size(); ++i)
                if (active[i] != except && (active_px[i] - p).norm() < config.min_distance)
                    return true;
            return false;
        };

        int num_active = static_cast<int>(active.size());
        for (size_t q = 0; q < keypoints.size(); ++q) {
            const Eigen::Vector2f p(keypoints[q].pt.x, keypoints[q].pt.y);
            const int row = match_of[q];
            if (row >= 0) {
                const int id = bank_feature[static_cast<size_t>(row)];
                if (!klt->is_active(id)) {
                    if (near_active(p, id)) continue;
                    klt->revive_feature(id, p);
                    ++num_active;
                }
                // Keep the newest appearance: bodies turn, and the descriptor with them.
                descriptors.row(static_cast<int>(q)).copyTo(bank.row(row));
                continue;
            }
            if (num_active >= config.klt.max_features || near_active(p, -1)) continue;
            const int id = klt->start_feature(p);
            active_px.push_back(p);
            active.push_back(id);
            ++num_active;
            bank.push_back(descriptors.row(static_cast<int>(q)));
            bank_feature.push_back(id);
        }
    }
};

SiftKeyframeTracker::SiftKeyframeTracker(const PinholeCamera& camera,
                                         const SiftKeyframeConfig& config)
    : impl_(std::make_unique<Impl>()) {
    std::string why;
    if (!config.is_valid(&why)) throw std::invalid_argument("SiftKeyframeConfig: " + why);
    impl_->config = config;
    KltConfig klt = config.klt;
    klt.redetect = false;
    impl_->klt = std::make_unique<KltTracker>(camera, klt);
    impl_->sift = cv::SIFT::create(config.max_keypoints);
}

SiftKeyframeTracker::~SiftKeyframeTracker() = default;

void SiftKeyframeTracker::add_frame(const RgbdFrame& frame) {
    Impl& s = *impl_;
    ++s.frame;
    s.klt->add_frame(frame);
    const bool is_keyframe = s.frame % s.config.keyframe_interval == 0;
    if (is_keyframe) s.keyframe(frame.rgb);
    const int keyframes = s.stats.keyframes + (is_keyframe ? 1 : 0);
    s.stats = s.klt->stats();
    s.stats.keyframes = keyframes;
}

FeatureTracks SiftKeyframeTracker::tracks() const { return impl_->klt->tracks(); }

const TrackingStats& SiftKeyframeTracker::stats() const { return impl_->stats; }

}  // namespace articulate::tracking
