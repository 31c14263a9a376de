#pragma once
// Pinhole camera in the optical convention: x right, y down, z forward; pixel centres at
// integer coordinates, so (cx, cy) = ((w - 1) / 2, (h - 1) / 2) for a centred principal point.
#include <optional>
#include <string>

#include <Eigen/Core>

namespace articulate {

struct PinholeCamera {
    int width = 640;
    int height = 480;
    double fx = 525.0;  ///< [px]
    double fy = 525.0;  ///< [px]
    double cx = 319.5;  ///< [px]
    double cy = 239.5;  ///< [px]
    double depth_scale = 0.001;  ///< [m] per unit of a stored depth image

    /// True when sizes and focal lengths are positive and finite; otherwise *why says which.
    bool is_valid(std::string* why = nullptr) const;

    /// Pixel of a 3-D point in the camera frame; nullopt behind the camera (z <= 0).
    std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_camera) const;
    /// 3-D point [m] at pixel (u, v) with depth z [m] along the optical axis.
    Eigen::Vector3d back_project(const Eigen::Vector2d& uv, double z) const;
    /// Whether (u, v) lies inside the image (pixel centres from 0 to size - 1, half a pixel margin).
    bool in_image(const Eigen::Vector2d& uv) const;

    Eigen::Matrix3d K() const;
};

/// Depth [m] is a measurement when finite and positive; 0 and NaN mean "no measurement".
inline bool valid_depth(float z) { return z > 0.0f && z < 1e6f; }

}  // namespace articulate
