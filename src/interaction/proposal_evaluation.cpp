#include "articulate/interaction/proposal_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <opencv2/imgproc.hpp>

namespace articulate::interaction {

namespace {

/// Each labelled object's top-view footprint (its points projected onto the table), closed
/// like the top view itself so that an outline is judged the same way it was detected.
std::map<int, cv::Mat> object_masks(const OrganizedCloud& cloud, const TopView& view,
                                    const ProposalEvaluationConfig& c) {
    std::map<int, cv::Mat> masks;
    for (int i = 0; i < static_cast<int>(cloud.points.size()); ++i) {
        if (!cloud.is_valid_point(i)) continue;
        const int id = c.object_id(cloud.labels[static_cast<size_t>(i)]);
        if (id <= 0) continue;
        const Eigen::Vector2d uv = view.to_top_view(cloud.points[static_cast<size_t>(i)].cast<double>());
        const int u = static_cast<int>(std::lround(uv.x())), v = static_cast<int>(std::lround(uv.y()));
        if (u < 0 || v < 0 || u >= view.mask.cols || v >= view.mask.rows) continue;
        auto it = masks.find(id);
        if (it == masks.end()) it = masks.emplace(id, cv::Mat::zeros(view.mask.size(), CV_8UC1)).first;
        it->second.at<uint8_t>(v, u) = 255;
    }
    const int r = std::max(1, static_cast<int>(std::lround(c.closing_radius / view.cell_size)));
    const cv::Mat disc = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1));
    for (auto& [id, m] : masks) cv::morphologyEx(m, m, cv::MORPH_CLOSE, disc);
    return masks;
}

}  // namespace

std::vector<ProposalVerdict> evaluate_proposals(const OrganizedCloud& cloud, const TopView& view,
                                                const std::vector<PushProposal>& proposals,
                                                const ProposalEvaluationConfig& config) {
    std::vector<ProposalVerdict> verdicts(proposals.size());
    if (cloud.labels.size() != cloud.points.size() || !view.ok) return verdicts;
    const std::map<int, cv::Mat> masks = object_masks(cloud, view, config);
    const double r_cells = config.label_radius / view.cell_size;
    for (size_t k = 0; k < proposals.size(); ++k) {
        const Eigen::Vector2d c = view.to_top_view(proposals[k].point);
        // Objects whose points lie within label_radius of the contact, in the table plane.
        std::map<int, double> nearest;  // id -> distance [cells]
        for (int i = 0; i < static_cast<int>(cloud.points.size()); ++i) {
            if (!cloud.is_valid_point(i)) continue;
            const int id = config.object_id(cloud.labels[static_cast<size_t>(i)]);
            if (id <= 0) continue;
            const double dist = (view.to_top_view(cloud.points[static_cast<size_t>(i)].cast<double>()) - c).norm();
            if (dist > r_cells) continue;
            auto [it, inserted] = nearest.emplace(id, dist);
            if (!inserted) it->second = std::min(it->second, dist);
        }
        ProposalVerdict& v = verdicts[k];
        v.num_objects_near = static_cast<int>(nearest.size());
        v.two_objects = v.num_objects_near >= 2;
        if (!nearest.empty()) {
            const auto closest = std::min_element(nearest.begin(), nearest.end(),
                                                  [](const auto& a, const auto& b) { return a.second < b.second; });
            v.concave_outline = inside_fraction(masks.at(closest->first), c,
                                                config.concavity_radius / view.cell_size) >
                                config.concavity_threshold;
        }
        v.good = v.two_objects || v.concave_outline;
    }
    return verdicts;
}

}  // namespace articulate::interaction
