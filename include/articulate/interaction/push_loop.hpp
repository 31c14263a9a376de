#pragma once
// The push-to-segment loop (Bersch et al. 2012, Sec. III and Fig. 2): observe the table,
// propose a push, push, track features through the push, cluster their trajectories into
// rigid motions (Algorithm 1), declare every moving cluster a segmented object, take it away,
// and repeat. The world (a robot with a camera, or a simulator) is behind an interface: the loop
// itself never sees ground truth.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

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
    int max_pushes = 10;        ///< the paper's experiments stop after 10 pushes
    double push_distance = 0.05;  ///< [m] enough motion for the tracker, little for the clutter
    double approach = 0.02;     ///< [m] the pusher starts this far before the contact point
    int frames_per_push = 15;
    PushProposalConfig proposals;  ///< fallback_to_convex is switched on by the loop
    segmentation::RandomizedRigidConfig clustering;
    GraspConfig grasp;
    int max_features = 400;            ///< Shi-Tomasi features on the objects before each push
    double feature_quality = 0.005;
    double feature_min_distance = 4.0;  ///< [px]
    double silhouette_margin = 4.0;     ///< [px] features this far inside the objects' image
    double forward_backward_error = 1.0;  ///< [px] largest forward-backward tracking error
    /// A cluster moved when its median feature displacement exceeds this [px]: well above KLT
    /// drift over a push, well below the push (5 cm at 1 m is about 25 px).
    double min_motion = 4.0;
    int min_segment_features = 12;  ///< smaller moving clusters are not declared objects
    uint64_t seed = 1;             ///< random strategy

    bool is_valid(std::string* why = nullptr) const;
};

struct PushRecord {
    PushProposal proposal;
    int num_features = 0;  ///< tracked through the whole push
    int num_clusters = 0;
    std::vector<SegmentedObject> declared;
    int num_taken = 0;  ///< declared objects the world could take away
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
