#pragma once
// The virtual top-down depth view of the objects on the table (Bersch et al. 2012, Sec. IV-A):
// the points above the table plane, projected orthographically onto it; each cell holds the
// largest height above the table. Morphology closes the gaps left by the oblique projection,
// and each connected region is an "object group" with its outer contour.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "articulate/interaction/organized_cloud.hpp"
#include "articulate/interaction/table_plane.hpp"

namespace articulate::interaction {

struct TopViewConfig {
    double cell_size = 0.003;  ///< [m] per top-view pixel: about the Kinect's point spacing at 1 m
    /// Points lower than this above the table are table (depth noise and the plane's fit).
    double min_height = 0.012;  ///< [m]
    double max_height = 0.5;    ///< [m] higher points are not objects on the table
    double margin = 0.05;       ///< [m] free border around the objects
    /// Morphological closing radius [m]: fills the holes of the oblique projection (the
    /// cells between projected points grow with the viewing angle) and thin gaps.
    double closing_radius = 0.006;
    double opening_radius = 0.004;  ///< [m] removes isolated noise cells
    double min_group_area = 0.0008;  ///< [m^2] smaller regions are noise (under ~3 x 3 cm)

    bool is_valid(std::string* why = nullptr) const;
};

struct ObjectGroup {
    std::vector<cv::Point> contour;  ///< outer contour in top-view pixels
    cv::Mat mask;                    ///< CV_8UC1 top-view mask of this group (255 inside)
    double area = 0.0;               ///< [m^2]
};

struct TopView {
    bool ok = false;
    std::string message;
    TablePlane plane;
    Eigen::Vector3d origin;  ///< [m] camera frame: the point on the table at top-view pixel (0, 0)
    Eigen::Vector3d axis_u;  ///< unit, in the table plane: direction of increasing column
    Eigen::Vector3d axis_v;  ///< unit, in the table plane: direction of increasing row
    double cell_size = 0.0;  ///< [m]
    cv::Mat height;          ///< CV_32FC1 [m] largest height above the table, 0 = empty
    cv::Mat mask;            ///< CV_8UC1 after morphology, 255 = object
    std::vector<ObjectGroup> groups;
    int num_object_points = 0;

    /// Camera-frame point at top-view pixel (u, v) and height h above the table.
    Eigen::Vector3d to_camera(const Eigen::Vector2d& uv, double h = 0.0) const;
    /// Top-view pixel of a camera-frame point (its projection onto the table).
    Eigen::Vector2d to_top_view(const Eigen::Vector3d& p_camera) const;
};

TopView make_top_view(const OrganizedCloud& cloud, const TablePlane& plane,
                      const TopViewConfig& config);

}  // namespace articulate::interaction
