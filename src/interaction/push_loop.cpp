#include "articulate/interaction/push_loop.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>
#include <random>

namespace articulate::interaction {

namespace {

/// A feature followed through one push: its image trajectory and its 3-D point before the push
/// and in the last push frame.
struct Feature {
    std::vector<Eigen::Vector2f> track;
    Eigen::Vector3f p0, p1;  ///< [m] camera frame
};

/// Mask of the points above the table (the objects).
cv::Mat object_mask(const OrganizedCloud& cloud, const TablePlane& plane, const TopViewConfig& c) {
    cv::Mat mask = cv::Mat::zeros(cloud.height, cloud.width, CV_8UC1);
    for (int v = 0; v < cloud.height; ++v)
        for (int u = 0; u < cloud.width; ++u) {
            const int i = v * cloud.width + u;
            if (!cloud.is_valid_point(i)) continue;
            const double h = plane.height(cloud.points[static_cast<size_t>(i)].cast<double>());
            if (h >= c.min_height && h <= c.max_height) mask.at<uint8_t>(v, u) = 255;
        }
    return mask;
}

/// Shi-Tomasi features on the objects (points above the table) in the frame before the push,
/// followed through the push frames by pyramidal Lucas-Kanade; features lost in any frame are
/// dropped, so every trajectory spans the whole push (Sec. IV-B).
std::vector<std::vector<Eigen::Vector2f>> track_push(const RgbdFrame& before,
                                                     const std::vector<RgbdFrame>& frames,
                                                     const cv::Mat& objects,
                                                     const PushLoopConfig& c, int* detected) {
    std::vector<std::vector<Eigen::Vector2f>> out;
    cv::Mat gray, mask = objects.clone();
    cv::cvtColor(before.rgb, gray, cv::COLOR_BGR2GRAY);
    // Away from the objects' silhouettes: corners there belong to no single surface, and the
    // tracker slides along them.
    const int margin = static_cast<int>(std::lround(c.silhouette_margin));
    if (margin > 0)
        cv::erode(
            mask, mask,
            cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * margin + 1, 2 * margin + 1)));
    std::vector<cv::Point2f> pts;
    cv::goodFeaturesToTrack(gray, pts, c.max_features, c.feature_quality, c.feature_min_distance,
                            mask);
    *detected = static_cast<int>(pts.size());
    if (pts.empty()) return out;
    std::vector<std::vector<cv::Point2f>> path(pts.size());
    std::vector<bool> alive(pts.size(), true);
    for (size_t k = 0; k < pts.size(); ++k) path[k].push_back(pts[k]);
    cv::Mat prev = gray;
    for (const RgbdFrame& f : frames) {
        cv::Mat cur;
        cv::cvtColor(f.rgb, cur, cv::COLOR_BGR2GRAY);
        std::vector<cv::Point2f> next, back;
        std::vector<uint8_t> status, back_status;
        std::vector<float> err;
        cv::calcOpticalFlowPyrLK(prev, cur, pts, next, status, err, cv::Size(21, 21), 3);
        // Forward-backward check (Kalal et al. 2010): a feature that the pusher covers, or that
        // slides along an edge, does not track back to where it started.
        cv::calcOpticalFlowPyrLK(cur, prev, next, back, back_status, err, cv::Size(21, 21), 3);
        for (size_t k = 0; k < pts.size(); ++k) {
            const bool inside =
                next[k].x >= 0 && next[k].y >= 0 && next[k].x < cur.cols && next[k].y < cur.rows;
            const bool consistent =
                back_status[k] && cv::norm(back[k] - pts[k]) < c.forward_backward_error;
            alive[k] = alive[k] && status[k] && inside && consistent;
            path[k].push_back(next[k]);
        }
        pts = next;
        prev = cur;
    }
    for (size_t k = 0; k < path.size(); ++k) {
        if (!alive[k]) continue;
        auto& tr = out.emplace_back();
        for (const auto& p : path[k]) tr.emplace_back(p.x, p.y);
    }
    return out;
}

const Eigen::Vector3f* point_at(const OrganizedCloud& cloud, const Eigen::Vector2f& px) {
    const int u = static_cast<int>(std::lround(px.x())), v = static_cast<int>(std::lround(px.y()));
    if (u < 0 || v < 0 || u >= cloud.width || v >= cloud.height) return nullptr;
    const int i = v * cloud.width + u;
    return cloud.is_valid_point(i) ? &cloud.points[static_cast<size_t>(i)] : nullptr;
}

/// Lifts the trajectories to 3-D at their first and last frame. Dropped: features without
/// depth, features that end below the objects' minimum height (dragged off their surface onto
/// the table), and features that end on the pusher (the loop knows where it moved it: a
/// vertical finger; `pusher_axis` is a point on its axis at the end of the push).
std::vector<Feature> lift(std::vector<std::vector<Eigen::Vector2f>> tracks,
                          const OrganizedCloud& before, const OrganizedCloud& last,
                          const TablePlane& plane, const Eigen::Vector3d& pusher_axis,
                          const PushLoopConfig& c, ClusterReport* at_pusher) {
    std::vector<Feature> out;
    at_pusher->verdict = "dropped: at the pusher";
    for (auto& tr : tracks) {
        const Eigen::Vector3f* p0 = point_at(before, tr.front());
        const Eigen::Vector3f* p1 = point_at(last, tr.back());
        if (!p0 || !p1) continue;
        if (plane.height(p1->cast<double>()) < c.proposals.top_view.min_height) continue;
        Eigen::Vector3d off = p1->cast<double>() - pusher_axis;
        off -= off.dot(plane.normal) * plane.normal;
        if (off.norm() < c.pusher_radius + c.pusher_clearance) {
            at_pusher->pixels.push_back(tr.back());
            continue;
        }
        out.push_back({std::move(tr), *p0, *p1});
    }
    return out;
}

/// The trajectories at `keyframes` evenly spaced frames (first and last included): Algorithm 1
/// scores a hypothesis by its mean residual per step, so over many short steps two objects that
/// move a little differently stay within the inlier residual; over a few long steps they do not.
std::vector<std::vector<Eigen::Vector2f>> at_keyframes(const std::vector<Feature>& f,
                                                       int keyframes) {
    std::vector<std::vector<Eigen::Vector2f>> out;
    for (const Feature& x : f) {
        const int n = static_cast<int>(x.track.size());
        const int k = std::min(keyframes, n);
        auto& tr = out.emplace_back();
        for (int j = 0; j < k; ++j)
            tr.push_back(x.track[static_cast<size_t>(j * (n - 1) / (k - 1))]);
    }
    return out;
}

/// Rigid 3-D motion of a feature set from before to after the push (Umeyama, no scale).
Eigen::Isometry3d rigid_fit(const std::vector<const Feature*>& f, const std::vector<int>& idx) {
    Eigen::Matrix3Xd a(3, idx.size()), b(3, idx.size());
    for (size_t k = 0; k < idx.size(); ++k) {
        a.col(static_cast<Eigen::Index>(k)) = f[static_cast<size_t>(idx[k])]->p0.cast<double>();
        b.col(static_cast<Eigen::Index>(k)) = f[static_cast<size_t>(idx[k])]->p1.cast<double>();
    }
    Eigen::Isometry3d T;
    T.matrix() = Eigen::umeyama(a, b, false);
    return T;
}

using Part = std::vector<const Feature*>;

/// Inliers of a rigid motion: features whose 3-D residual is below the tolerance.
std::vector<int> rigid_inliers(const Part& f, const Eigen::Isometry3d& T, double tolerance) {
    std::vector<int> in;
    for (size_t i = 0; i < f.size(); ++i)
        if ((T * f[i]->p0.cast<double>() - f[i]->p1.cast<double>()).norm() < tolerance)
            in.push_back(static_cast<int>(i));
    return in;
}

/// Splits a cluster of features into subsets that each move rigidly in 3-D (RANSAC on minimal
/// samples of three features, largest consensus first, then again on the rest): a 2-D
/// similarity cannot tell apart motions that differ along the viewing ray, depth can. Features
/// in no consensus of min_segment_features go to `rest`.
std::vector<Part> split_rigid(Part f, const PushLoopConfig& c, std::mt19937_64& rng, Part* rest) {
    std::vector<Part> parts;
    while (static_cast<int>(f.size()) >= c.min_segment_features) {
        const int n = static_cast<int>(f.size());
        std::uniform_int_distribution<int> pick(0, n - 1);
        std::vector<int> best;
        for (int it = 0; it < c.rigid_iterations; ++it) {
            const std::vector<int> s{pick(rng), pick(rng), pick(rng)};
            if (s[0] == s[1] || s[1] == s[2] || s[0] == s[2]) continue;
            std::vector<int> in = rigid_inliers(f, rigid_fit(f, s), c.rigid_tolerance);
            if (in.size() > best.size()) best = std::move(in);
        }
        if (best.size() >= 3) best = rigid_inliers(f, rigid_fit(f, best), c.rigid_tolerance);
        if (static_cast<int>(best.size()) < c.min_segment_features) break;
        Part part, others;
        std::vector<bool> in(static_cast<size_t>(n), false);
        for (int i : best) in[static_cast<size_t>(i)] = true;
        for (int i = 0; i < n; ++i)
            (in[static_cast<size_t>(i)] ? part : others).push_back(f[static_cast<size_t>(i)]);
        parts.push_back(std::move(part));
        f = std::move(others);
    }
    rest->insert(rest->end(), f.begin(), f.end());
    return parts;
}

/// Share of a feature set that one rigid motion explains (least squares, refit on its inliers).
double rigid_share(const Part& f, double tolerance) {
    if (f.size() < 3) return 1.0;
    std::vector<int> all(f.size());
    std::iota(all.begin(), all.end(), 0);
    std::vector<int> in = rigid_inliers(f, rigid_fit(f, all), tolerance);
    if (in.size() >= 3) in = rigid_inliers(f, rigid_fit(f, in), tolerance);
    return static_cast<double>(in.size()) / static_cast<double>(f.size());
}

/// Closest distance [m] between the two parts' 3-D points after the push (brute force: a few
/// hundred features).
double part_distance(const Part& a, const Part& b) {
    double d2 = std::numeric_limits<double>::infinity();
    for (const Feature* x : a)
        for (const Feature* y : b)
            d2 = std::min(d2, static_cast<double>((x->p1 - y->p1).squaredNorm()));
    return std::sqrt(d2);
}

/// Merges fragments (clusters too small to be declared) into an adjacent cluster when their
/// union moves as one rigid body in 3-D. Algorithm 1's 2-D similarity is only an approximation
/// of a rigid motion seen in perspective: over long steps a rotating or approaching object
/// leaves it by more than the inlier residual, and the object falls apart into small clusters,
/// too small to be declared. Depth tells that they are one body.
std::vector<Part> merge_rigid(std::vector<Part> parts, const PushLoopConfig& c) {
    for (bool merged = true; merged && parts.size() > 1;) {
        merged = false;
        double best_share = c.merge_share;
        size_t bi = 0, bj = 0;
        for (size_t i = 0; i < parts.size(); ++i)
            for (size_t j = i + 1; j < parts.size(); ++j) {
                // Only fragments: two clusters that could each be an object stay apart as
                // Algorithm 1 decided (its 2-D residual told them apart).
                if (static_cast<int>(std::min(parts[i].size(), parts[j].size())) >=
                    c.min_segment_features)
                    continue;
                if (part_distance(parts[i], parts[j]) > c.spatial_gap) continue;
                Part u = parts[i];
                u.insert(u.end(), parts[j].begin(), parts[j].end());
                const double share = rigid_share(u, c.rigid_tolerance);
                if (share >= best_share) {
                    best_share = share;
                    bi = i;
                    bj = j;
                    merged = true;
                }
            }
        if (!merged) break;
        parts[bi].insert(parts[bi].end(), parts[bj].begin(), parts[bj].end());
        parts.erase(parts.begin() + static_cast<std::ptrdiff_t>(bj));
    }
    return parts;
}

/// Splits a set of features into spatially connected parts (Euclidean clusters of their 3-D
/// points after the push): one object's features are never farther apart than `spatial_gap`
/// from their nearest neighbour.
std::vector<Part> split_spatial(const Part& f, const PushLoopConfig& c) {
    std::vector<Eigen::Vector3f> pts;
    for (const Feature* x : f) pts.push_back(x->p1);
    GraspConfig g;
    g.cluster_tolerance = c.spatial_gap;
    g.min_cluster_size = 1;
    int num = 0;
    const std::vector<int> labels = euclidean_clusters(pts, g, &num);
    std::vector<Part> parts(static_cast<size_t>(num));
    for (size_t i = 0; i < f.size(); ++i)
        if (labels[i] >= 0) parts[static_cast<size_t>(labels[i])].push_back(f[i]);
    return parts;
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
            if (h >= c.min_height && h <= c.max_height)
                out.push_back(cloud.points[static_cast<size_t>(i)]);
        }
    return out;
}

/// Whether most of a declared object's features still have an object point within
/// vanish_distance in the current view.
bool still_there(const SegmentedObject& obj, const std::vector<Eigen::Vector3f>& points,
                 const PushLoopConfig& c) {
    const float r2 = static_cast<float>(c.vanish_distance * c.vanish_distance);
    int near = 0;
    for (const Eigen::Vector3f& f : obj.points)
        near += std::any_of(points.begin(), points.end(),
                            [&](const Eigen::Vector3f& p) { return (p - f).squaredNorm() < r2; });
    return near >= 0.5 * static_cast<double>(obj.points.size());
}

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
}

ClusterReport report(const Part& part) {
    ClusterReport rep;
    std::vector<double> motion;
    for (const Feature* x : part) {
        rep.pixels.push_back(x->track.back());
        motion.push_back((x->track.back() - x->track.front()).norm());
    }
    rep.motion = median(motion);
    return rep;
}

/// The clusters after a push (Sec. IV-B): Algorithm 1 on the trajectories; adjacent clusters
/// that move as one rigid body in 3-D merged; each cluster split into rigidly moving and
/// spatially connected parts. The moving parts with enough features are declared segmented
/// objects.
void cluster_and_declare(const std::vector<Feature>& features, const PushLoopConfig& c, int push,
                         const std::vector<Eigen::Vector3f>& settled_points, PushRecord& record) {
    segmentation::RandomizedRigidConfig cc = c.clustering;
    cc.seed = c.clustering.seed + static_cast<uint64_t>(push);
    const auto seg =
        segmentation::segment_randomized_rigid(at_keyframes(features, c.cluster_keyframes), cc);
    record.num_clusters = seg.num_clusters;
    if (!seg.ok) return;
    std::vector<Part> clusters(static_cast<size_t>(seg.num_clusters));
    for (size_t i = 0; i < features.size(); ++i)
        if (seg.labels[i] >= 0)
            clusters[static_cast<size_t>(seg.labels[i])].push_back(&features[i]);
    std::mt19937_64 rng(c.seed * 7919u + static_cast<uint64_t>(push));
    Part not_rigid;
    for (const Part& cluster : merge_rigid(std::move(clusters), c))
        for (const Part& rigid : split_rigid(cluster, c, rng, &not_rigid))
            for (const Part& part : split_spatial(rigid, c)) {
                ClusterReport rep = report(part);
                if (static_cast<int>(part.size()) < c.min_segment_features)
                    rep.verdict = "too few features";
                else if (rep.motion < c.min_motion)
                    rep.verdict = "did not move";
                else {
                    SegmentedObject obj;
                    obj.pixels = rep.pixels;
                    for (const Feature* x : part) obj.points.push_back(x->p1);
                    obj.motion = rep.motion;
                    obj.grasp = grasp_pose_for_segment(settled_points, obj.points, c.grasp);
                    record.declared.push_back(std::move(obj));
                    rep.declared = true;
                    rep.verdict = "moved rigidly";
                }
                record.clusters.push_back(std::move(rep));
            }
    if (!not_rigid.empty()) {
        ClusterReport rep = report(not_rigid);
        rep.verdict = "dropped: in no rigid part of min_segment_features";
        record.clusters.push_back(std::move(rep));
    }
}

}  // namespace

bool PushLoopConfig::is_valid(std::string* why) const {
    if (!proposals.is_valid(why) || !clustering.is_valid(why) || !grasp.is_valid(why)) return false;
    auto fail = [&](const char* m) {
        if (why) *why = m;
        return false;
    };
    if (max_pushes < 0) return fail("max_pushes must be >= 0");
    if (!(push_distance > 0.0) || !(approach >= 0.0))
        return fail("push_distance > 0, approach >= 0");
    if (frames_per_push < 2) return fail("frames_per_push must be at least 2");
    if (max_features < 1) return fail("max_features must be at least 1");
    if (!(min_motion > 0.0)) return fail("min_motion must be positive");
    if (cluster_keyframes < 2) return fail("cluster_keyframes must be at least 2");
    if (!(pusher_radius >= 0.0) || !(pusher_clearance >= 0.0))
        return fail("pusher_radius and pusher_clearance must be >= 0");
    if (!(rigid_tolerance > 0.0) || rigid_iterations < 1)
        return fail("rigid_tolerance must be positive, rigid_iterations at least 1");
    if (!(spatial_gap > 0.0)) return fail("spatial_gap must be positive");
    if (!(merge_share > 0.0 && merge_share <= 1.0)) return fail("merge_share must be in (0, 1]");
    if (!(vanish_distance > 0.0)) return fail("vanish_distance must be positive");
    if (min_segment_features < 3) return fail("min_segment_features must be at least 3");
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
        const PushProposalResult props = config.strategy == PushStrategy::Corners
                                             ? propose_pushes(view, camera, pc)
                                             : propose_random_pushes(view, camera, pc, 1, rng());
        if (props.proposals.empty()) {
            result.message = "no push proposal: " + props.message;
            break;
        }
        // Corners: the best proposal, or the next ones after pushes that took nothing away.
        PushRecord record;
        record.proposal =
            props.proposals[static_cast<size_t>(unsuccessful) % props.proposals.size()];

        // Push, track, cluster (Sec. IV-B, Alg. 1).
        const Eigen::Vector3d start =
            record.proposal.point - config.approach * record.proposal.direction;
        const double length = config.push_distance + config.approach;
        const std::vector<RgbdFrame> frames =
            world.push(start, record.proposal.direction, length, config.frames_per_push);
        if (frames.empty()) break;
        const auto tracks = track_push(before, frames, object_mask(cloud, plane, pc.top_view),
                                       config, &record.num_detected);
        record.num_tracked = static_cast<int>(tracks.size());
        // Features are lifted in the last push frame; the grasp uses the settled scene after the
        // pusher has withdrawn (it would otherwise join the pushed object's cluster).
        const OrganizedCloud last = cloud_from_depth(frames.back().depth, camera);
        ClusterReport at_pusher;
        const std::vector<Feature> features =
            lift(tracks, cloud, last, plane,
                 start + (length - config.pusher_radius) * record.proposal.direction, config,
                 &at_pusher);
        if (!at_pusher.pixels.empty()) record.clusters.push_back(at_pusher);
        record.num_features = static_cast<int>(features.size());
        const OrganizedCloud settled = cloud_from_depth(world.observe().depth, camera);
        cluster_and_declare(features, config, k, object_points(settled, plane, pc.top_view),
                            record);

        // Grasp the declared objects and take them away, re-observing the table after each
        // object taken: a declaration whose features no longer lie on any object was a part of
        // an object already taken (one object in two clusters), and is not grasped again.
        bool taken_before = false;
        for (const SegmentedObject& obj : record.declared) {
            if (taken_before) {
                const OrganizedCloud now = cloud_from_depth(world.observe().depth, camera);
                if (!still_there(obj, object_points(now, plane, pc.top_view), config)) {
                    ++record.num_vanished;
                    continue;
                }
            }
            const bool taken = world.take_away(obj);
            record.num_taken += taken;
            taken_before = taken_before || taken;
        }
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
