#include "articulate/eval/evidence.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace articulate::eval {

namespace {

int label_at(const cv::Mat& labels, const Eigen::Vector2f& px) {
    const int u = static_cast<int>(std::lround(px.x())), v = static_cast<int>(std::lround(px.y()));
    if (labels.empty() || u < 0 || v < 0 || u >= labels.cols || v >= labels.rows) return -1;
    return static_cast<int>(labels.at<uint16_t>(v, u));
}

bool listed(const std::vector<int>& frames, int frame) {
    return frames.empty() || std::find(frames.begin(), frames.end(), frame) != frames.end();
}

// Feature-level truth and overlap (Katz 2013 Sec. V scores the segmentation per feature).
// A feature's true body is read at the first scored frame where it is seen; a feature the
// segmentation kept but no scored frame sees is read at the first other given frame that
// sees it, so that every feature put on a body counts (features the segmentation dropped stay
// sampled at the scored frames, as the adjusted Rand index always was).
void add_feature_evidence(const FeatureTracks& tracks, const std::vector<int>& labels,
                          const std::vector<cv::Mat>& label_images, const std::vector<int>& frames,
                          const std::vector<int>& pixel_frames, SegmentationEvidence& ev) {
    std::map<int, Eigen::Vector3d> sums;
    std::map<int, int> counts;
    for (int f = 0; f < tracks.num_features(); ++f) {
        const int est = static_cast<size_t>(f) < labels.size() ? labels[f] : -1;
        int truth = -1;
        for (int pass = 0; pass < 2 && truth < 0; ++pass) {
            if (pass == 1 && (est < 0 || pixel_frames.empty())) break;
            for (size_t k = 0; k < frames.size() && truth < 0; ++k) {
                if (frames[k] >= tracks.num_frames()) continue;
                if (pass == 0 && !listed(pixel_frames, frames[k])) continue;
                const TrackObservation& o = tracks.at(f, frames[k]);
                if (!o.seen) continue;
                truth = label_at(label_images[k], o.pixel);
                if (truth >= 0 && o.has_point) {
                    auto [it, fresh] = sums.try_emplace(truth, Eigen::Vector3d::Zero());
                    it->second += o.point.cast<double>();
                    ++counts[truth];
                }
            }
        }
        ev.true_labels.push_back(truth);
        ev.estimated_labels.push_back(est);
        if (truth < 0) continue;
        ++ev.true_features[truth];
        if (est < 0) continue;
        ++ev.estimated_features[est];
        ++ev.feature_overlap[{truth, est}];
    }
    for (const auto& [id, sum] : sums) ev.true_centroids[id] = sum / counts[id];
}

// Pixel masks of the moving bodies: the convex hull of each estimated body's features.
void add_pixel_evidence(const FeatureTracks& tracks, const std::vector<int>& labels,
                        const std::vector<cv::Mat>& label_images, const std::vector<int>& frames,
                        const std::vector<int>& pixel_frames, SegmentationEvidence& ev) {
    for (size_t k = 0; k < frames.size(); ++k) {
        const cv::Mat& truth = label_images[k];
        if (truth.empty() || frames[k] >= tracks.num_frames()) continue;
        if (!listed(pixel_frames, frames[k])) continue;
        std::map<int, std::vector<cv::Point2f>> pixels;
        for (int f = 0; f < tracks.num_features() && static_cast<size_t>(f) < labels.size(); ++f) {
            const TrackObservation& o = tracks.at(f, frames[k]);
            if (o.seen && labels[f] >= 1) pixels[labels[f]].emplace_back(o.pixel.x(), o.pixel.y());
        }
        ++ev.mask_frames;
        for (int r = 0; r < truth.rows; ++r) {
            const uint16_t* t = truth.ptr<uint16_t>(r);
            for (int c = 0; c < truth.cols; ++c)
                if (t[c] >= 1) ++ev.true_pixels[t[c]];
        }
        for (const auto& [body, px] : pixels) {
            const cv::Mat mask = hull_mask(px, truth.size());
            for (int r = 0; r < truth.rows; ++r) {
                const uchar* m = mask.ptr<uchar>(r);
                const uint16_t* t = truth.ptr<uint16_t>(r);
                for (int c = 0; c < truth.cols; ++c) {
                    if (!m[c]) continue;
                    ++ev.estimated_pixels[body];
                    if (t[c] >= 1) ++ev.pixel_overlap[{t[c], body}];
                }
            }
        }
    }
}

}  // namespace

cv::Mat hull_mask(const std::vector<cv::Point2f>& pixels, cv::Size size) {
    cv::Mat mask = cv::Mat::zeros(size, CV_8UC1);
    if (pixels.size() < 3) return mask;
    std::vector<cv::Point2f> hull;
    cv::convexHull(pixels, hull);
    std::vector<cv::Point> poly;
    for (const cv::Point2f& p : hull) poly.emplace_back(cvRound(p.x), cvRound(p.y));
    cv::fillConvexPoly(mask, poly, cv::Scalar(255));
    return mask;
}

SegmentationEvidence collect_evidence(const FeatureTracks& tracks, const std::vector<int>& labels,
                                      const std::vector<cv::Mat>& label_images,
                                      const std::vector<int>& frames,
                                      const std::vector<int>& pixel_frames) {
    if (label_images.size() != frames.size())
        throw std::invalid_argument("collect_evidence: one label image per frame index");
    SegmentationEvidence ev;
    add_feature_evidence(tracks, labels, label_images, frames, pixel_frames, ev);
    add_pixel_evidence(tracks, labels, label_images, frames, pixel_frames, ev);
    return ev;
}

}  // namespace articulate::eval
