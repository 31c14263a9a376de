#include "articulate/sim/sensor_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace articulate::sim {

namespace {

bool fail(std::string* why, const std::string& message) {
    if (why) *why = message;
    return false;
}

// Disparity [px] of depth z under the structured-light model z = f b / d.
double disparity(double z, const SensorConfig& c) { return c.focal_length * c.baseline / z; }

double quantize_disparity(double d, const SensorConfig& c) {
    return c.disparity_step > 0.0 ? std::round(d / c.disparity_step) * c.disparity_step : d;
}

// Marks pixels whose projector ray is blocked. A pixel u at disparity d is lit by the projector
// column u - d; along a row, a visible surface has increasing projector columns, so a pixel is
// in shadow when some pixel to its right has a projector column at or left of its own (that
// nearer surface blocks the ray). One right-to-left pass per row.
void shadow_row(const float* ideal, std::vector<uint8_t>& shadowed, int width,
                const SensorConfig& c) {
    double min_column = std::numeric_limits<double>::infinity();
    for (int u = width - 1; u >= 0; --u) {
        if (!(ideal[u] > 0.0f)) continue;
        const double column = u - disparity(ideal[u], c);
        if (column >= min_column)
            shadowed[static_cast<size_t>(u)] = 1;
        else
            min_column = column;
    }
}

// Standard normal samples for the per-pixel noise, drawn once from a fixed seed. Each image reads
// them from a seeded random offset with a seeded odd stride: drawing 1.2 million fresh samples per
// frame would cost more than rendering it, and neighbouring pixels stay uncorrelated.
const std::vector<float>& normal_pool() {
    static const std::vector<float> pool = [] {
        std::vector<float> p(size_t{1} << 20);
        std::mt19937 rng(20130506u);
        std::normal_distribution<float> n(0.0f, 1.0f);
        for (auto& x : p) x = n(rng);
        return p;
    }();
    return pool;
}

struct NoiseStream {
    const float* pool;
    size_t index, stride, mask;
    explicit NoiseStream(std::mt19937& rng)
        : pool(normal_pool().data()),
          index(rng()),
          stride((rng() % 4096u) * 2u + 1u),
          mask(normal_pool().size() - 1) {}
    float next() {
        index = (index + stride) & mask;
        return pool[index];
    }
};

}  // namespace

bool SensorConfig::is_valid(std::string* why) const {
    if (!(focal_length > 0.0)) return fail(why, "focal_length must be positive");
    if (!(baseline > 0.0)) return fail(why, "baseline must be positive");
    if (!(disparity_step >= 0.0)) return fail(why, "disparity_step must be >= 0");
    if (!(min_range >= 0.0) || !(max_range > min_range))
        return fail(why, "need 0 <= min_range < max_range");
    if (!(disparity_noise >= 0.0) || !(image_noise >= 0.0))
        return fail(why, "noise levels must be >= 0");
    return true;
}

SensorConfig SensorConfig::with_noise_scale(double scale) const {
    SensorConfig c = *this;
    c.disparity_noise *= scale;
    c.image_noise *= scale;
    return c;
}

double quantize_depth(double z, const SensorConfig& c) {
    if (!(z >= c.min_range && z <= c.max_range)) return 0.0;
    const double d = quantize_disparity(disparity(z, c), c);
    if (d <= 0.0) return 0.0;
    const double zq = c.focal_length * c.baseline / d;
    return zq <= c.max_range ? zq : 0.0;
}

cv::Mat apply_depth_sensor(const cv::Mat& ideal_depth, const SensorConfig& c, std::mt19937& rng) {
    if (ideal_depth.type() != CV_32FC1)
        throw std::invalid_argument("apply_depth_sensor: depth must be CV_32FC1");
    std::string why;
    if (!c.is_valid(&why)) throw std::invalid_argument("sensor config: " + why);
    cv::Mat out(ideal_depth.size(), CV_32FC1, cv::Scalar(0));
    NoiseStream noise(rng);
    const double fb = c.focal_length * c.baseline;
    std::vector<uint8_t> shadowed(static_cast<size_t>(ideal_depth.cols));
    for (int v = 0; v < ideal_depth.rows; ++v) {
        const float* in = ideal_depth.ptr<float>(v);
        float* o = out.ptr<float>(v);
        std::fill(shadowed.begin(), shadowed.end(), uint8_t{0});
        if (c.edge_shadow) shadow_row(in, shadowed, ideal_depth.cols, c);
        for (int u = 0; u < ideal_depth.cols; ++u) {
            const double z = in[u];
            if (!(z > 0.0) || shadowed[static_cast<size_t>(u)]) continue;
            if (z < c.min_range || z > c.max_range) continue;
            double d = fb / z;
            if (c.disparity_noise > 0.0) d += c.disparity_noise * noise.next();
            d = quantize_disparity(d, c);
            if (d <= 0.0) continue;
            const double zq = fb / d;
            if (zq >= c.min_range && zq <= c.max_range) o[u] = static_cast<float>(zq);
        }
    }
    return out;
}

void apply_image_noise(cv::Mat& rgb, const SensorConfig& c, std::mt19937& rng) {
    if (c.image_noise <= 0.0) return;
    if (rgb.type() != CV_8UC3) throw std::invalid_argument("apply_image_noise: need CV_8UC3");
    NoiseStream noise(rng);
    const float sigma = static_cast<float>(c.image_noise);
    for (int v = 0; v < rgb.rows; ++v) {
        uchar* p = rgb.ptr<uchar>(v);
        for (int i = 0; i < rgb.cols * 3; ++i)
            p[i] = cv::saturate_cast<uchar>(static_cast<float>(p[i]) + sigma * noise.next());
    }
}

}  // namespace articulate::sim
