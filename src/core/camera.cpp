#include "articulate/core/camera.hpp"

#include <cmath>

namespace articulate {

bool PinholeCamera::is_valid(std::string* why) const {
    auto fail = [why](const char* msg) {
        if (why) *why = msg;
        return false;
    };
    if (width <= 0 || height <= 0) return fail("image width and height must be positive");
    if (!(std::isfinite(fx) && std::isfinite(fy) && fx > 0.0 && fy > 0.0))
        return fail("focal lengths fx, fy must be positive and finite");
    if (!(std::isfinite(cx) && std::isfinite(cy))) return fail("principal point must be finite");
    if (!(std::isfinite(depth_scale) && depth_scale > 0.0))
        return fail("depth_scale must be positive and finite");
    return true;
}

std::optional<Eigen::Vector2d> PinholeCamera::project(const Eigen::Vector3d& p) const {
    if (!(p.z() > 0.0) || !p.allFinite()) return std::nullopt;
    return Eigen::Vector2d(fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy);
}

Eigen::Vector3d PinholeCamera::back_project(const Eigen::Vector2d& uv, double z) const {
    return {(uv.x() - cx) * z / fx, (uv.y() - cy) * z / fy, z};
}

bool PinholeCamera::in_image(const Eigen::Vector2d& uv) const {
    return uv.x() >= -0.5 && uv.y() >= -0.5 && uv.x() < width - 0.5 && uv.y() < height - 0.5;
}

Eigen::Matrix3d PinholeCamera::K() const {
    Eigen::Matrix3d K;
    K << fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0;
    return K;
}

}  // namespace articulate
