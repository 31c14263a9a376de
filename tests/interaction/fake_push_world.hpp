#pragma once
// A tiny deterministic PushWorld for the push-to-segment loop: textured boxes on a table,
// ray-cast per pixel (colour, exact depth, labels), with scripted motion instead of physics. A
// push moves the first box the finger's path meets along the push by the rest of the push
// after the contact; every other box follows by `follow_ratio` times that displacement (1: the
// boxes move as one rigid body, 0: they stay). The finger itself is not drawn.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <opencv2/core.hpp>
#include <vector>

#include "articulate/interaction/push_loop.hpp"

namespace articulate::test {

struct FakeBox {
    Eigen::Vector2d centre;                 ///< [m] on the table
    Eigen::Vector3d half_size;              ///< [m]
    double yaw = 0.0;                       ///< [rad]
    uint16_t label = 1;                     ///< >= 1
    Eigen::Vector3d colour{1.0, 1.0, 1.0};  ///< multiplies the texture
    /// [m] half-width of a textureless band across the box's x axis (0: textured everywhere):
    /// its features then lie in two groups, one at each end.
    double blank_band = 0.0;
};

class FakePushWorld : public interaction::PushWorld {
public:
    FakePushWorld(std::vector<FakeBox> boxes, double follow_ratio)
        : boxes_(std::move(boxes)), follow_ratio_(follow_ratio) {
        camera_.width = 320;
        camera_.height = 240;
        camera_.fx = camera_.fy = 525.0;  // a narrow view: the boxes span about 50 px
        camera_.cx = 159.5;
        camera_.cy = 119.5;
        // Looking at the table origin from the front and above, as the simulator's camera.
        const Eigen::Vector3d z = (-eye_).normalized();
        const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
        R_table_camera_.col(0) = x;
        R_table_camera_.col(1) = z.cross(x);
        R_table_camera_.col(2) = z;
    }

    const PinholeCamera& camera() const override { return camera_; }
    RgbdFrame observe() override { return render(nullptr); }

    std::vector<RgbdFrame> push(const Eigen::Vector3d& start, const Eigen::Vector3d& direction,
                                double distance, int num_frames) override {
        const Eigen::Vector3d s = R_table_camera_ * start + eye_;
        Eigen::Vector3d d3 = R_table_camera_ * direction;
        const Eigen::Vector2d d = Eigen::Vector2d(d3.x(), d3.y()).normalized();
        const Eigen::Vector2d s2(s.x(), s.y());
        // The first box the finger (radius 1 cm) meets along its path, and where.
        int hit = -1;
        double contact = 0.0;
        for (double l = 0.0; l <= distance && hit < 0; l += 0.001)
            for (size_t k = 0; k < boxes_.size() && hit < 0; ++k)
                if (inside_footprint(boxes_[k], s2 + l * d, 0.01)) {
                    hit = static_cast<int>(k);
                    contact = l;
                }
        std::vector<Eigen::Vector2d> start_centres;
        for (const FakeBox& b : boxes_) start_centres.push_back(b.centre);
        std::vector<RgbdFrame> frames;
        labels_.clear();
        for (int f = 1; f <= num_frames; ++f) {
            const double advance =
                hit < 0 ? 0.0 : std::max(0.0, distance * f / num_frames - contact);
            for (size_t k = 0; k < boxes_.size(); ++k)
                boxes_[k].centre = start_centres[k] +
                                   (static_cast<int>(k) == hit ? 1.0 : follow_ratio_) * advance * d;
            if (frozen_)
                for (size_t k = 0; k < boxes_.size(); ++k) boxes_[k].centre = start_centres[k];
            cv::Mat labels;
            frames.push_back(render(&labels));
            labels_.push_back(labels);
        }
        ++pushes;
        return frames;
    }

    /// Ground truth judges a declaration as the benchmark does: at least 80 % of its features
    /// on one remaining box, which is then taken away.
    bool take_away(const interaction::SegmentedObject& object) override {
        std::map<int, int> votes;
        for (const auto& p : object.pixels) {
            const int u = static_cast<int>(std::lround(p.x())),
                      v = static_cast<int>(std::lround(p.y()));
            if (u >= 0 && v >= 0 && u < camera_.width && v < camera_.height)
                ++votes[labels_.back().at<uint16_t>(v, u)];
        }
        int best = 0, n = 0;
        for (auto [id, c] : votes)
            if (c > n) {
                best = id;
                n = c;
            }
        const auto it = std::find_if(boxes_.begin(), boxes_.end(),
                                     [&](const FakeBox& b) { return b.label == best; });
        if (best == 0 || n < 0.8 * static_cast<double>(object.pixels.size()) ||
            it == boxes_.end()) {
            ++wrong;
            return false;
        }
        boxes_.erase(it);
        ++segmented;
        return true;
    }

    void freeze() { frozen_ = true; }  ///< pushes move nothing
    int segmented = 0, wrong = 0, pushes = 0;

private:
    static bool inside_footprint(const FakeBox& b, const Eigen::Vector2d& p, double margin) {
        const Eigen::Vector2d q = Eigen::Rotation2Dd(-b.yaw) * (p - b.centre);
        return std::abs(q.x()) <= b.half_size.x() + margin &&
               std::abs(q.y()) <= b.half_size.y() + margin;
    }

    /// Smooth value noise on a 6 mm lattice of the box's own coordinates: blobs with corners
    /// for Shi-Tomasi, moving with the box.
    static double texture(const Eigen::Vector3d& p) {
        const Eigen::Vector3d g = p / 0.006;
        const Eigen::Vector3d f = g.array().floor();
        const Eigen::Vector3d t = g - f;
        auto hash = [](int64_t x, int64_t y, int64_t z) {
            uint64_t h = static_cast<uint64_t>(x) * 73856093u ^
                         static_cast<uint64_t>(y) * 19349663u ^
                         static_cast<uint64_t>(z) * 83492791u;
            h ^= h >> 13;
            h *= 0x5bd1e995u;
            h ^= h >> 15;
            return static_cast<double>(h % 1000) / 999.0;
        };
        double v = 0.0;
        for (int c = 0; c < 8; ++c) {
            const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
            const double w =
                (dx ? t.x() : 1 - t.x()) * (dy ? t.y() : 1 - t.y()) * (dz ? t.z() : 1 - t.z());
            v += w * hash(static_cast<int64_t>(f.x()) + dx, static_cast<int64_t>(f.y()) + dy,
                          static_cast<int64_t>(f.z()) + dz);
        }
        return v;
    }

    RgbdFrame render(cv::Mat* labels) const {
        RgbdFrame frame;
        frame.rgb = cv::Mat(camera_.height, camera_.width, CV_8UC3);
        frame.depth = cv::Mat(camera_.height, camera_.width, CV_32FC1, cv::Scalar(0.0f));
        if (labels) *labels = cv::Mat::zeros(camera_.height, camera_.width, CV_16UC1);
        for (int v = 0; v < camera_.height; ++v)
            for (int u = 0; u < camera_.width; ++u) {
                const Eigen::Vector3d ray_c((u - camera_.cx) / camera_.fx,
                                            (v - camera_.cy) / camera_.fy, 1.0);
                const Eigen::Vector3d dir = R_table_camera_ * ray_c;  // per unit camera depth
                double best =
                    dir.z() < 0.0 ? -eye_.z() / dir.z() : std::numeric_limits<double>::infinity();
                double shade = 0.55;  // the table: plain
                Eigen::Vector3d colour(1.0, 1.0, 1.0);
                uint16_t label = 0;
                for (const FakeBox& b : boxes_) {
                    const Eigen::Matrix3d R_box_table =
                        Eigen::AngleAxisd(-b.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
                    const Eigen::Vector3d o =
                        R_box_table *
                        (eye_ - Eigen::Vector3d(b.centre.x(), b.centre.y(), b.half_size.z()));
                    const Eigen::Vector3d db = R_box_table * dir;
                    double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
                    for (int a = 0; a < 3; ++a) {
                        if (std::abs(db[a]) < 1e-12) {
                            if (std::abs(o[a]) > b.half_size[a]) t0 = t1 + 1.0;
                            continue;
                        }
                        double ta = (-b.half_size[a] - o[a]) / db[a],
                               tb = (b.half_size[a] - o[a]) / db[a];
                        if (ta > tb) std::swap(ta, tb);
                        t0 = std::max(t0, ta);
                        t1 = std::min(t1, tb);
                    }
                    if (t0 <= t1 && t0 < best) {
                        best = t0;
                        const Eigen::Vector3d p = o + t0 * db;
                        shade = std::abs(p.x()) < b.blank_band ? 0.6 : 0.15 + 0.85 * texture(p);
                        colour = b.colour;
                        label = b.label;
                    }
                }
                if (!std::isfinite(best)) continue;
                frame.depth.at<float>(v, u) = static_cast<float>(best);
                frame.rgb.at<cv::Vec3b>(v, u) =
                    cv::Vec3b(static_cast<uint8_t>(255 * shade * colour.z()),
                              static_cast<uint8_t>(255 * shade * colour.y()),
                              static_cast<uint8_t>(255 * shade * colour.x()));
                if (labels) labels->at<uint16_t>(v, u) = label;
            }
        return frame;
    }

    std::vector<FakeBox> boxes_;
    double follow_ratio_ = 0.0;
    bool frozen_ = false;
    PinholeCamera camera_;
    Eigen::Vector3d eye_{0.0, -0.6, 0.7};  ///< [m] camera position, table frame
    Eigen::Matrix3d R_table_camera_;
    std::vector<cv::Mat> labels_;
};

}  // namespace articulate::test
