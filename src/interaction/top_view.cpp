#include "articulate/interaction/top_view.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

namespace articulate::interaction {

namespace {

/// Table axes: u along the camera's x axis projected onto the table, v = n x u, so that the
/// top view looks like the camera image seen from above (rows grow away from the camera).
void table_axes(const Eigen::Vector3d& n, Eigen::Vector3d& u, Eigen::Vector3d& v) {
    Eigen::Vector3d x = Eigen::Vector3d::UnitX() - n * n.x();
    if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitY() - n * n.y();
    u = x.normalized();
    v = n.cross(u);
    // Away from the camera: the camera's optical axis projected on the table has positive v.
    if (v.dot(Eigen::Vector3d::UnitZ()) < 0.0) v = -v;
}

cv::Mat disc(double radius_m, double cell) {
    const int r = std::max(1, static_cast<int>(std::lround(radius_m / cell)));
    return cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1));
}

}  // namespace

bool TopViewConfig::is_valid(std::string* why) const {
    auto fail = [&](const char* m) {
        if (why) *why = m;
        return false;
    };
    if (!(cell_size > 0.0)) return fail("cell_size must be positive");
    if (!(min_height >= 0.0 && max_height > min_height)) return fail("need 0 <= min_height < max_height");
    if (!(margin >= 0.0)) return fail("margin must be >= 0");
    if (!(closing_radius >= 0.0 && opening_radius >= 0.0)) return fail("radii must be >= 0");
    if (!(min_group_area >= 0.0)) return fail("min_group_area must be >= 0");
    return true;
}

Eigen::Vector3d TopView::to_camera(const Eigen::Vector2d& uv, double h) const {
    return origin + axis_u * (uv.x() * cell_size) + axis_v * (uv.y() * cell_size) + plane.normal * h;
}

Eigen::Vector2d TopView::to_top_view(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d q = p - origin;
    return {q.dot(axis_u) / cell_size, q.dot(axis_v) / cell_size};
}

TopView make_top_view(const OrganizedCloud& cloud, const TablePlane& plane,
                      const TopViewConfig& config) {
    TopView view;
    view.plane = plane;
    view.cell_size = config.cell_size;
    std::string why;
    if (!config.is_valid(&why)) {
        view.message = "invalid config: " + why;
        return view;
    }
    if (!plane.ok) {
        view.message = "no table plane";
        return view;
    }
    table_axes(plane.normal, view.axis_u, view.axis_v);

    // Object points: above the table, below max_height (Sec. IV-A).
    std::vector<Eigen::Vector3d> above;
    std::vector<double> heights;
    double umin = std::numeric_limits<double>::max(), vmin = umin;
    double umax = -umin, vmax = -umin;
    for (int i = 0; i < static_cast<int>(cloud.points.size()); ++i) {
        if (!cloud.is_valid_point(i)) continue;
        const Eigen::Vector3d p = cloud.points[static_cast<size_t>(i)].cast<double>();
        const double h = plane.height(p);
        if (h < config.min_height || h > config.max_height) continue;
        above.push_back(p);
        heights.push_back(h);
        umin = std::min(umin, p.dot(view.axis_u));
        umax = std::max(umax, p.dot(view.axis_u));
        vmin = std::min(vmin, p.dot(view.axis_v));
        vmax = std::max(vmax, p.dot(view.axis_v));
    }
    view.num_object_points = static_cast<int>(above.size());
    if (above.empty()) {
        view.message = "no points above the table";
        view.origin = -plane.normal * plane.d;
        view.height = cv::Mat::zeros(1, 1, CV_32FC1);
        view.mask = cv::Mat::zeros(1, 1, CV_8UC1);
        view.ok = true;
        return view;
    }
    umin -= config.margin;
    vmin -= config.margin;
    const int cols = static_cast<int>(std::ceil((umax + config.margin - umin) / config.cell_size)) + 1;
    const int rows = static_cast<int>(std::ceil((vmax + config.margin - vmin) / config.cell_size)) + 1;
    // The plane point with in-plane coordinates (umin, vmin).
    view.origin = -plane.normal * plane.d + view.axis_u * umin + view.axis_v * vmin;

    view.height = cv::Mat::zeros(rows, cols, CV_32FC1);
    for (size_t k = 0; k < above.size(); ++k) {
        const Eigen::Vector2d uv = view.to_top_view(above[k]);
        const int u = static_cast<int>(std::lround(uv.x())), v = static_cast<int>(std::lround(uv.y()));
        if (u < 0 || v < 0 || u >= cols || v >= rows) continue;
        float& cell = view.height.at<float>(v, u);
        cell = std::max(cell, static_cast<float>(heights[k]));
    }

    // Morphology (Sec. IV-A): closing fills the projection's holes, opening removes speckle.
    cv::Mat occupied = view.height > 0.0f;
    cv::morphologyEx(occupied, occupied, cv::MORPH_CLOSE, disc(config.closing_radius, config.cell_size));
    cv::morphologyEx(occupied, occupied, cv::MORPH_OPEN, disc(config.opening_radius, config.cell_size));
    // Heights fill the closed holes with the largest neighbouring height.
    cv::Mat dilated;
    cv::dilate(view.height, dilated, disc(config.closing_radius, config.cell_size));
    dilated.copyTo(view.height, occupied & (view.height <= 0.0f));
    view.height.setTo(0.0f, ~occupied);

    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(occupied.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    view.mask = cv::Mat::zeros(rows, cols, CV_8UC1);
    const double cell_area = config.cell_size * config.cell_size;
    for (size_t c = 0; c < contours.size(); ++c) {
        ObjectGroup g;
        g.mask = cv::Mat::zeros(rows, cols, CV_8UC1);
        cv::drawContours(g.mask, contours, static_cast<int>(c), cv::Scalar(255), cv::FILLED);
        g.mask &= occupied;
        g.area = cv::countNonZero(g.mask) * cell_area;
        if (g.area < config.min_group_area) continue;
        g.contour = contours[c];
        view.mask |= g.mask;
        view.groups.push_back(std::move(g));
    }
    view.ok = true;
    view.message = std::to_string(view.groups.size()) + " object groups from " +
                   std::to_string(view.num_object_points) + " points above the table";
    return view;
}

}  // namespace articulate::interaction
