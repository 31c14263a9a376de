#include "articulate/interaction/push_loop.hpp"

#include <algorithm>
#include <random>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace articulate::interaction {

namespace {

struct Tracks {
    std::vector<std::vector<Eigen::Vector2f>> trajectories;  ///< features tracked in every frame
};

/// Shi-Tomasi features on the objects (points above the table) in the frame before the push,
/// followed through the push frames by pyramidal Lucas-Kanade; features lost in any frame are
/// dropped, so every trajectory spans the whole push (Sec. IV-B).
Tracks track_push(const RgbdFrame& before, const std::vector<RgbdFrame>& frames,
                  const OrganizedCloud& cloud, const TablePlane& plane, const PushLoopConfig& c) {
    Tracks t;
    cv::Mat gray, mask = cv::Mat::zeros(before.rgb.size(), CV_8UC1);
    cv::cvtColor(before.rgb, gray, cv::COLOR_BGR2GRAY);
    for (int v = 0; v < cloud.height; ++v)
        for (int u = 0; u < cloud.width; ++u) {
            const int i = v * cloud.width + u;
            if (!cloud.is_valid_point(i)) continue;
            const double h = plane.height(cloud.points[static_cast<size_t>(i)].cast<double>());
            if (h >= c.proposals.top_view.min_height && h <= c.proposals.top_view.max_height)
                mask.at<uint8_t>(v, u) = 255;
        }
    // Away from the objects' silhouettes: corners there belong to no single surface, and the
    // tracker slides along them.
    const int margin = static_cast<int>(std::lround(c.silhouette_margin));
    if (margin > 0)
        cv::erode(mask, mask, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * margin + 1, 2 * margin + 1)));
    std::vector<cv::Point2f> pts;
    cv::goodFeaturesToTrack(gray, pts, c.max_features, c.feature_quality, c.feature_min_distance, mask);
    if (pts.empty()) return t;
    std::vector<std::vector<cv::Point2f>> path(pts.size());
    std::vector<bool> alive(pts.size(), true);
    for (size_t k = 0; k < pts.size(); ++k) path[k].push_back(pts[k]);
    cv::Mat prev = gray;
    for (const RgbdFrame& f : frames) {
        cv::Mat cur;
        cv::cvtColor(f.rgb, cur, cv::COLOR_BGR2GRAY);
        std::vector<cv::Point2f> next;
        std::vector<uint8_t> status;
        std::vector<float> err;
        cv::calcOpticalFlowPyrLK(prev, cur, pts, next, status, err, cv::Size(21, 21), 3);
        // Forward-backward check (Kalal et al. 2010): a feature that the pusher covers, or that
        // slides along an edge, does not track back to where it started.
        std::vector<cv::Point2f> back;
        std::vector<uint8_t> back_status;
        cv::calcOpticalFlowPyrLK(cur, prev, next, back, back_status, err, cv::Size(21, 21), 3);
        for (size_t k = 0; k < pts.size(); ++k) {
            const bool inside = next[k].x >= 0 && next[k].y >= 0 && next[k].x < cur.cols && next[k].y < cur.rows;
            const bool consistent = back_status[k] && cv::norm(back[k] - pts[k]) < c.forward_backward_error;
            alive[k] = alive[k] && status[k] && inside && consistent;
            path[k].push_back(next[k]);
        }
        pts = next;
        prev = cur;
    }
    for (size_t k = 0; k < path.size(); ++k) {
        if (!alive[k]) continue;
        auto& tr = t.trajectories.emplace_back();
        for (const auto& p : path[k]) tr.emplace_back(p.x, p.y);
    }
    return t;
}

/// Object points (above the table) of a frame, subsampled for the Euclidean clustering.
std::vector<Eigen::Vector3f> object_points(const OrganizedCloud& cloud, const TablePlane& plane,
                                           const TopViewConfig& c) {
    std::vector<Eigen::Vector3f> out;
    for (int v = 0; v < cloud.height; v += 2)
        for (int u = 0; u < cloud.width; u += 2) {
            const int i = v * cloud.width + u;
            if (!cloud.is_valid_point(i)) continue;
            const double h = plane.height(cloud.points[static_cast<size_t>(i)].cast<double>());
            if (h >= c.min_height && h <= c.max_height) out.push_back(cloud.points[static_cast<size_t>(i)]);
        }
    return out;
}

/// Moving clusters become segmented objects (Sec. IV-B): the static cluster, and clusters too
/// small to be an object, are not declared.
std::vector<SegmentedObject> declare_objects(const Tracks& t,
                                             const segmentation::RandomizedRigidResult& seg,
                                             const OrganizedCloud& after, const OrganizedCloud& settled,
                                             const TablePlane& plane, const PushLoopConfig& c) {
    std::vector<SegmentedObject> out;
    if (!seg.ok) return out;
    const std::vector<Eigen::Vector3f> points = object_points(settled, plane, c.proposals.top_view);
    for (int k = 0; k < seg.num_clusters; ++k) {
        SegmentedObject obj;
        std::vector<double> motion;
        for (size_t i = 0; i < t.trajectories.size(); ++i) {
            if (seg.labels[i] != k) continue;
            const auto& tr = t.trajectories[i];
            // Only features that end on an object (a point above the table) count: the others
            // were dragged off their surface.
            const int u = static_cast<int>(std::lround(tr.back().x()));
            const int v = static_cast<int>(std::lround(tr.back().y()));
            if (u < 0 || v < 0 || u >= after.width || v >= after.height || !after.is_valid_point(v * after.width + u))
                continue;
            const Eigen::Vector3f& p = after.points[static_cast<size_t>(v) * after.width + u];
            if (plane.height(p.cast<double>()) < c.proposals.top_view.min_height) continue;
            motion.push_back((tr.back() - tr.front()).norm());
            obj.pixels.push_back(tr.back());
            obj.points.push_back(p);
        }
        if (static_cast<int>(motion.size()) < c.min_segment_features) continue;
        std::nth_element(motion.begin(), motion.begin() + motion.size() / 2, motion.end());
        obj.motion = motion[motion.size() / 2];
        if (obj.motion < c.min_motion) continue;
        obj.grasp = grasp_pose_for_segment(points, obj.points, c.grasp);
        out.push_back(std::move(obj));
    }
    return out;
}

}  // namespace

bool PushLoopConfig::is_valid(std::string* why) const {
    if (!proposals.is_valid(why) || !clustering.is_valid(why) || !grasp.is_valid(why)) return false;
    auto fail = [&](const char* m) {
        if (why) *why = m;
        return false;
    };
    if (max_pushes < 0) return fail("max_pushes must be >= 0");
    if (!(push_distance > 0.0) || !(approach >= 0.0)) return fail("push_distance > 0, approach >= 0");
    if (frames_per_push < 2) return fail("frames_per_push must be at least 2");
    if (max_features < 1) return fail("max_features must be at least 1");
    if (!(min_motion > 0.0)) return fail("min_motion must be positive");
    return true;
}

PushLoopResult run_push_loop(PushWorld& world, const PushLoopConfig& config,
                             ProgressCallback progress) {
    PushLoopResult result;
    std::string why;
    if (!config.is_valid(&why)) {
        result.message = "invalid config: " + why;
        return result;
    }
    PushProposalConfig pc = config.proposals;
    pc.fallback_to_convex = true;  // isolated objects must be pushed too
    std::mt19937_64 rng(config.seed);
    int unsuccessful = 0;  // pushes since an object was last taken away
    const PinholeCamera& camera = world.camera();
    for (int k = 0; k < config.max_pushes; ++k) {
        if (progress) progress("push", k, config.max_pushes);
        // Observe and propose (Sec. IV-A).
        const RgbdFrame before = world.observe();
        const OrganizedCloud cloud = cloud_from_depth(before.depth, camera, before.rgb);
        const TablePlane plane = fit_table_plane(cloud, pc.plane);
        if (!plane.ok) {
            result.message = "no table plane: " + plane.message;
            return result;
        }
        const TopView view = make_top_view(cloud, plane, pc.top_view);
        if (view.groups.empty()) {
            result.table_cleared = true;
            break;
        }
        const PushProposalResult props =
            config.strategy == PushStrategy::Corners
                ? propose_pushes(view, camera, pc)
                : propose_random_pushes(view, camera, pc, 1, rng());
        if (props.proposals.empty()) {
            result.message = "no push proposal: " + props.message;
            break;
        }
        // Corners: the best proposal, or the next ones after pushes that took nothing away.
        PushRecord record;
        record.proposal = props.proposals[static_cast<size_t>(unsuccessful) % props.proposals.size()];

        // Push, track, cluster (Sec. IV-B, Alg. 1).
        const Eigen::Vector3d start = record.proposal.point - config.approach * record.proposal.direction;
        const std::vector<RgbdFrame> frames = world.push(
            start, record.proposal.direction, config.push_distance + config.approach, config.frames_per_push);
        if (frames.empty()) break;
        const Tracks tracks = track_push(before, frames, cloud, plane, config);
        record.num_features = static_cast<int>(tracks.trajectories.size());
        segmentation::RandomizedRigidConfig cc = config.clustering;
        cc.seed = config.clustering.seed + static_cast<uint64_t>(k);
        const auto seg = segmentation::segment_randomized_rigid(tracks.trajectories, cc);
        record.num_clusters = seg.num_clusters;

        // Declare the moving clusters segmented objects, grasp them and take them away.
        // Features are lifted in the last push frame; the grasp uses the settled scene after the
        // pusher has withdrawn (it would otherwise join the pushed object's cluster).
        const OrganizedCloud last = cloud_from_depth(frames.back().depth, camera);
        const OrganizedCloud settled = cloud_from_depth(world.observe().depth, camera);
        record.declared = declare_objects(tracks, seg, last, settled, plane, config);
        for (const SegmentedObject& obj : record.declared) record.num_taken += world.take_away(obj);
        result.num_declared += static_cast<int>(record.declared.size());
        unsuccessful = record.num_taken > 0 ? 0 : unsuccessful + 1;
        result.pushes.push_back(std::move(record));
    }
    if (progress) progress("push", config.max_pushes, config.max_pushes);
    result.ok = true;
    if (result.message.empty())
        result.message = std::to_string(result.pushes.size()) + " pushes, " +
                         std::to_string(result.num_declared) + " objects declared";
    return result;
}

}  // namespace articulate::interaction
