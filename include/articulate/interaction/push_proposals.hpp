#pragma once
// Push-point proposals for a cluttered table (Bersch et al. 2012, Sec. IV-A): corners of the
// object groups' outlines in the virtual top view by the Shi-Tomasi response (both
// eigenvalues of the structure tensor large and about equal), kept where the corner is concave
// (more of a small disc around it lies inside the group than outside): there two objects
// probably meet. The push goes along the dominant eigenvector, into the group, parallel to
// the table, at a height below the pushed object's centre of gravity. The paper's baseline
// pushes a random contour point toward the centre of the group's minimum enclosing circle.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "articulate/core/camera.hpp"
#include "articulate/interaction/organized_cloud.hpp"
#include "articulate/interaction/table_plane.hpp"
#include "articulate/interaction/top_view.hpp"

namespace articulate::interaction {

struct PushProposalConfig {
    TablePlaneConfig plane;
    TopViewConfig top_view;
    /// Window of the structure tensor [m]: a few times the cell size, small against objects.
    double corner_window = 0.015;
    /// Shi-Tomasi: the smaller eigenvalue at least this share of the image's largest one.
    double corner_quality = 0.05;
    double min_eigen_ratio = 0.3;  ///< lambda_min / lambda_max: "about equal" eigenvalues
    double concavity_radius = 0.02;  ///< [m] disc for the inside/outside test
    /// Share of the disc inside the group above which a corner is concave. A straight edge
    /// gives about 0.5 (plus the contour cells themselves), a right-angle concave corner 0.75.
    double concavity_threshold = 0.6;
    double suppression_radius = 0.03;  ///< [m] at most one proposal within this distance
    /// Contact height as a share of the pushed object's height: the centre of gravity of an
    /// object standing on the table is at about half its height, so pushing lower does not
    /// topple it (Sec. IV-A).
    double contact_height_fraction = 0.4;
    double min_contact_height = 0.01;  ///< [m] above the table, clear of the table surface
    int max_proposals = 10;
    /// When no concave corner exists (isolated objects), propose the strongest corner of each
    /// group pushed into it, so that an interactive loop can still move every object. Off for
    /// the paper's method as evaluated on mOSD.
    bool fallback_to_convex = false;
    /// With the fallback: a group's upper level at least this much higher than the level around
    /// it is a stacked object [m] (a few times the depth noise, below any object's height).
    double stack_step = 0.02;

    bool is_valid(std::string* why = nullptr) const;
};

struct PushProposal {
    Eigen::Vector2d pixel;      ///< [px] in the input image (projection of `point`)
    Eigen::Vector3d point;      ///< [m] contact point, camera frame
    Eigen::Vector3d direction;  ///< unit push direction, camera frame, parallel to the table
    double score = 0.0;         ///< higher is better; proposals are sorted by it
    Eigen::Vector2d top_view_pixel;  ///< where it is in the top view
    int group = -1;                  ///< index into TopView::groups
    bool concave = false;            ///< a concave corner (false: fallback or random)
};

struct PushProposalResult {
    bool ok = false;
    std::string message;
    TopView top_view;
    std::vector<PushProposal> proposals;
    int num_corners = 0;  ///< Shi-Tomasi corners on the contours before the concavity test
};

/// Corner-based proposals (the method).
PushProposalResult propose_pushes(const OrganizedCloud& cloud, const PinholeCamera& camera,
                                  const PushProposalConfig& config);
PushProposalResult propose_pushes(const TopView& view, const PinholeCamera& camera,
                                  const PushProposalConfig& config);

/// The baseline: `count` random contour points (groups drawn by contour length), each pushed
/// toward the centre of its group's minimum enclosing circle.
PushProposalResult propose_random_pushes(const TopView& view, const PinholeCamera& camera,
                                         const PushProposalConfig& config, int count,
                                         uint64_t seed);

/// Share of a disc of `radius` [top-view px] around `centre` that lies inside `mask`.
double inside_fraction(const cv::Mat& mask, const Eigen::Vector2d& centre, double radius);

}  // namespace articulate::interaction
