#include "articulate/tracking/lift.hpp"

#include <algorithm>
#include <cmath>

namespace articulate::tracking {

bool LiftConfig::is_valid(std::string* why) const {
    auto fail = [why](const char* m) {
        if (why) *why = m;
        return false;
    };
    if (!(max_depth_step > 0.0)) return fail("max_depth_step must be > 0");
    if (!(max_depth > 0.0)) return fail("max_depth must be > 0");
    return true;
}

std::optional<Eigen::Vector3f> lift_pixel(const cv::Mat& depth, const PinholeCamera& camera,
                                          const Eigen::Vector2f& uv, const LiftConfig& config) {
    if (depth.empty() || depth.type() != CV_32FC1) return std::nullopt;
    if (!std::isfinite(uv.x()) || !std::isfinite(uv.y())) return std::nullopt;
    const auto usable = [&](float z) { return valid_depth(z) && z <= config.max_depth; };
    float z = 0.0f;
    if (!config.bilinear) {
        const int u = static_cast<int>(std::lround(uv.x()));
        const int v = static_cast<int>(std::lround(uv.y()));
        if (u < 0 || v < 0 || u >= depth.cols || v >= depth.rows) return std::nullopt;
        z = depth.at<float>(v, u);
        if (!usable(z)) return std::nullopt;
    } else {
        const int u0 = static_cast<int>(std::floor(uv.x()));
        const int v0 = static_cast<int>(std::floor(uv.y()));
        if (u0 < 0 || v0 < 0 || u0 + 1 >= depth.cols || v0 + 1 >= depth.rows) return std::nullopt;
        const float z00 = depth.at<float>(v0, u0), z10 = depth.at<float>(v0, u0 + 1);
        const float z01 = depth.at<float>(v0 + 1, u0), z11 = depth.at<float>(v0 + 1, u0 + 1);
        if (!usable(z00) || !usable(z10) || !usable(z01) || !usable(z11)) return std::nullopt;
        const float lo = std::min({z00, z10, z01, z11}), hi = std::max({z00, z10, z01, z11});
        if (hi - lo > config.max_depth_step) return std::nullopt;
        const float a = uv.x() - static_cast<float>(u0), b = uv.y() - static_cast<float>(v0);
        z = (1 - a) * (1 - b) * z00 + a * (1 - b) * z10 + (1 - a) * b * z01 + a * b * z11;
    }
    return camera.back_project(uv.cast<double>(), z).cast<float>();
}

}  // namespace articulate::tracking
