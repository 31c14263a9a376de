#pragma once
// Exact synthetic tabletop depth: a camera looking down at a table plane with axis-aligned
// boxes (in the table frame), ray-cast per pixel. Labels follow mOSD: 1 table, 10 * (k + 2) for
// box k, 0 no depth.
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Geometry>

#include "articulate/interaction/organized_cloud.hpp"

namespace articulate::test {

struct Box {
    Eigen::Vector3d min, max;  ///< [m] table frame, z up from the table
};

struct SyntheticTable {
    PinholeCamera camera;
    Eigen::Isometry3d T_table_camera = Eigen::Isometry3d::Identity();
    interaction::OrganizedCloud cloud;

    /// The table plane in the camera frame: n . p + d = 0 with n toward the camera.
    Eigen::Vector3d normal_camera() const { return T_table_camera.linear().transpose() * Eigen::Vector3d::UnitZ(); }
    double d_camera() const { return T_table_camera.translation().z(); }
    Eigen::Vector3d to_camera(const Eigen::Vector3d& p_table) const { return T_table_camera.inverse() * p_table; }
    Eigen::Vector3d to_table(const Eigen::Vector3d& p_camera) const { return T_table_camera * p_camera; }
};

/// Camera at `eye` (table frame) looking at the table origin.
inline SyntheticTable render_table(const std::vector<Box>& boxes,
                                   const Eigen::Vector3d& eye = Eigen::Vector3d(0.0, -0.6, 0.7)) {
    SyntheticTable s;
    const Eigen::Vector3d z = (-eye).normalized();
    const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
    const Eigen::Vector3d y = z.cross(x);
    s.T_table_camera.linear().col(0) = x;
    s.T_table_camera.linear().col(1) = y;
    s.T_table_camera.linear().col(2) = z;
    s.T_table_camera.translation() = eye;
    const PinholeCamera& cam = s.camera;
    s.cloud.width = cam.width;
    s.cloud.height = cam.height;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    s.cloud.points.assign(static_cast<size_t>(cam.width) * cam.height, Eigen::Vector3f(nan, nan, nan));
    s.cloud.labels.assign(s.cloud.points.size(), 0);
    const Eigen::Matrix3d R = s.T_table_camera.linear();
    for (int v = 0; v < cam.height; ++v)
        for (int u = 0; u < cam.width; ++u) {
            const Eigen::Vector3d ray_c = cam.back_project(Eigen::Vector2d(u, v), 1.0);
            const Eigen::Vector3d dir = R * ray_c;  // table frame, per unit camera depth
            double best = std::numeric_limits<double>::infinity();
            uint32_t label = 0;
            if (dir.z() < 0.0) {
                best = -eye.z() / dir.z();
                label = 1;
            }
            for (size_t k = 0; k < boxes.size(); ++k) {  // slab test
                double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
                for (int a = 0; a < 3; ++a) {
                    if (std::abs(dir[a]) < 1e-12) {
                        if (eye[a] < boxes[k].min[a] || eye[a] > boxes[k].max[a]) t0 = t1 + 1.0;
                        continue;
                    }
                    double ta = (boxes[k].min[a] - eye[a]) / dir[a], tb = (boxes[k].max[a] - eye[a]) / dir[a];
                    if (ta > tb) std::swap(ta, tb);
                    t0 = std::max(t0, ta);
                    t1 = std::min(t1, tb);
                }
                if (t0 <= t1 && t0 < best) {
                    best = t0;
                    label = static_cast<uint32_t>(10 * (k + 2));
                }
            }
            if (!std::isfinite(best)) continue;
            const size_t i = static_cast<size_t>(v) * cam.width + u;
            s.cloud.points[i] = (ray_c * best).cast<float>();
            s.cloud.labels[i] = label;
        }
    return s;
}

}  // namespace articulate::test
