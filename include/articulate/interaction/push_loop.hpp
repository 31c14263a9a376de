#pragma once
// The push-to-segment loop (Bersch et al. 2012, Sec. III and Fig. 2): observe the table,
// propose a push, push, track features through the push, cluster their trajectories into
// rigid motions (Algorithm 1), declare every moving cluster a segmented object, take it away,
// and repeat. The world (a robot with a camera, or a simulator) is behind an interface: the loop
// itself never sees ground truth.
//
// Steps after each push, beyond the paper's 2-D clustering: the features are lifted to 3-D with
// the depth before the push and in its last frame; features that end on the pusher (whose path
// the loop knows) are dropped; Algorithm 1 runs on a few keyframes of the push rather than on
// every frame step; fragments too small to be objects are merged into an adjacent cluster that
// moves rigidly with them in 3-D; every cluster is split into parts that move rigidly in 3-D
// and are spatially connected. After each object taken away the table is observed again, so a
// second cluster of the same object is not grasped twice. The corner-based and the random
// strategy share all of this and differ only in the choice of the push.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "articulate/core/camera.hpp"
#include "articulate/core/frame.hpp"
#include "articulate/core/progress.hpp"
#include "articulate/interaction/grasp_pose.hpp"
#include "articulate/interaction/push_proposals.hpp"
#include "articulate/segmentation/randomized_rigid.hpp"

namespace articulate::interaction {

/// A segmented object as the perception declares it.
struct SegmentedObject {
    std::vector<Eigen::Vector2f> pixels;  ///< [px] its features in the last frame of the push
    std::vector<Eigen::Vector3f> points;  ///< [m] camera frame, the features lifted at that frame
    double motion = 0.0;                  ///< [px] median feature displacement during the push
    GraspPose grasp;                      ///< from its Euclidean cluster after the push
};

class PushWorld {
public:
    virtual ~PushWorld() = default;
    virtual const PinholeCamera& camera() const = 0;
    /// The current view (RGB-D).
    virtual RgbdFrame observe() = 0;
    /// Pushes from `start` along `direction` (camera frame) by `distance` [m]; the frames seen
    /// during the push.
    virtual std::vector<RgbdFrame> push(const Eigen::Vector3d& start,
                                        const Eigen::Vector3d& direction, double distance,
                                        int num_frames) = 0;
    /// Grasps the object and takes it off the table; false when nothing could be taken.
    virtual bool take_away(const SegmentedObject& object) = 0;
};

enum class PushStrategy { Corners, Random };

struct PushLoopConfig {
    PushStrategy strategy = PushStrategy::Corners;
    int max_pushes = 10;          ///< the paper's experiments stop after 10 pushes
    double push_distance = 0.05;  ///< [m] enough motion for the tracker, little for the clutter
    double approach = 0.02;       ///< [m] the pusher starts this far before the contact point
    int frames_per_push = 15;
    PushProposalConfig proposals;  ///< fallback_to_convex is switched on by the loop
    segmentation::RandomizedRigidConfig clustering;
    GraspConfig grasp;
    int max_features = 400;  ///< Shi-Tomasi features on the objects before each push
    double feature_quality = 0.005;
    double feature_min_distance = 4.0;    ///< [px]
    double silhouette_margin = 4.0;       ///< [px] features this far inside the objects' image
    double forward_backward_error = 1.0;  ///< [px] largest forward-backward tracking error
    /// A cluster moved when its median feature displacement exceeds this [px]: well above KLT
    /// drift over a push, well below the push (5 cm at 1 m is about 25 px).
    double min_motion = 4.0;
    int min_segment_features = 12;  ///< smaller moving clusters are not declared objects
    /// Frames of each push given to Algorithm 1, evenly spaced (first and last included): its
    /// inlier residual is per step, so a few long steps separate small motion differences.
    int cluster_keyframes = 4;
    /// [m] the pusher is a vertical finger of this radius whose front follows the push path:
    /// the world starts it at `start` (PushWorld::push).
    double pusher_radius = 0.01;
    /// [m] features ending within pusher_radius plus this of the finger's axis (the loop moved it
    /// itself) are dropped: where the finger occludes them, the tracker follows it instead.
    double pusher_clearance = 0.005;
    /// [m] 3-D residual of a feature under its cluster's rigid motion: a few times the depth
    /// noise at 1 m, below the motion differences of objects that separate.
    double rigid_tolerance = 0.01;
    int rigid_iterations = 100;  ///< RANSAC samples per rigid part
    /// [m] features of one object lie closer than this to their nearest neighbour (Shi-Tomasi
    /// spacing at 1 m is under 1 cm); a cluster whose parts lie farther apart is split.
    double spatial_gap = 0.03;
    /// A fragment (fewer than min_segment_features) is merged into an adjacent cluster when one
    /// rigid 3-D motion explains at least this share of their features within rigid_tolerance
    /// (greedy, best pair first).
    double merge_share = 0.9;
    /// [m] after an object is taken away, a further declaration of the same push is still
    /// grasped only when most of its features have an object point this close in a new view
    /// (the objects settle by a few millimetres after the push).
    double vanish_distance = 0.015;
    uint64_t seed = 1;  ///< random strategy

    bool is_valid(std::string* why = nullptr) const;
};

/// One cluster of features after a push, with the loop's verdict on it (diagnostics).
struct ClusterReport {
    std::vector<Eigen::Vector2f> pixels;  ///< [px] its features in the last frame of the push
    double motion = 0.0;                  ///< [px] median feature displacement
    bool declared = false;
    std::string verdict;  ///< why it was or was not declared
};

struct PushRecord {
    PushProposal proposal;
    int num_detected = 0;  ///< Shi-Tomasi features on the objects before the push
    int num_tracked = 0;   ///< of them, tracked through the whole push
    int num_features = 0;  ///< of them, with depth, on an object and clear of the pusher
    int num_clusters = 0;
    std::vector<ClusterReport> clusters;
    std::vector<SegmentedObject> declared;
    int num_taken = 0;  ///< declared objects the world could take away
    /// Declared objects not grasped: their features vanished with an object taken before them.
    int num_vanished = 0;
};

struct PushLoopResult {
    bool ok = false;
    std::string message;
    std::vector<PushRecord> pushes;
    int num_declared = 0;
    bool table_cleared = false;  ///< the perception saw no object group any more
};

PushLoopResult run_push_loop(PushWorld& world, const PushLoopConfig& config,
                             ProgressCallback progress = {});

}  // namespace articulate::interaction
