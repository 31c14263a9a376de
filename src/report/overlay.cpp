#include "articulate/report/overlay.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "articulate/core/error.hpp"

namespace articulate::report {

namespace {

cv::Point to_cv(const Eigen::Vector2d& p) {
    return {static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y()))};
}

/// Where the joint's frame-0 geometry is at `frame`: it moves with the parent body.
Pose parent_motion(const KinematicModel& model, int parent, int frame) {
    const Body* body = model.body(parent);
    if (!body || frame >= body->trajectory.num_frames() || !body->trajectory.valid[0] ||
        !body->trajectory.valid[static_cast<size_t>(frame)])
        return Pose::Identity();
    return body->trajectory.T_camera_body[static_cast<size_t>(frame)] *
           inverse(body->trajectory.T_camera_body[0]);
}

void draw_joint(cv::Mat& img, const PinholeCamera& camera, const KinematicModel& model,
                const Joint& joint, int frame, double length) {
    if (joint.type != JointType::Revolute && joint.type != JointType::Prismatic) return;
    const Pose T = parent_motion(model, joint.parent, frame);
    const Eigen::Vector3d a = T.linear() * joint.axis.normalized();
    const Eigen::Vector3d o = T * joint.origin;
    const bool revolute = joint.type == JointType::Revolute;
    const Eigen::Vector3d p0 = revolute ? Eigen::Vector3d(o - 0.5 * length * a) : o;
    const Eigen::Vector3d p1 = o + (revolute ? 0.5 : 1.0) * length * a;
    const auto q0 = camera.project(p0), q1 = camera.project(p1);
    if (!q0 || !q1) return;
    const cv::Scalar colour = body_colour(joint.child);
    const cv::Point c0 = to_cv(*q0), c1 = to_cv(*q1);
    // A black outline first so the axis stays visible on any background.
    if (revolute) {
        cv::line(img, c0, c1, cv::Scalar(0, 0, 0), 5, cv::LINE_AA);
        cv::line(img, c0, c1, colour, 2, cv::LINE_AA);
    } else {
        cv::arrowedLine(img, c0, c1, cv::Scalar(0, 0, 0), 5, cv::LINE_AA, 0, 0.15);
        cv::arrowedLine(img, c0, c1, colour, 2, cv::LINE_AA, 0, 0.15);
    }
    if (const auto qo = camera.project(o)) cv::circle(img, to_cv(*qo), 5, colour, -1, cv::LINE_AA);
    const std::string text = std::string(to_string(joint.type)) + " " +
                             std::to_string(joint.parent) + "-" + std::to_string(joint.child);
    cv::putText(img, text, c1 + cv::Point(6, 0), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
    cv::putText(img, text, c1 + cv::Point(6, 0), cv::FONT_HERSHEY_SIMPLEX, 0.5, colour, 1,
                cv::LINE_AA);
}

/// Text with a black outline, legible on any background.
void outlined_text(cv::Mat& img, const std::string& text, cv::Point at, const cv::Scalar& colour) {
    cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
    cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.5, colour, 1, cv::LINE_AA);
}

bool has_value(const Joint& j) {
    return j.type == JointType::Revolute || j.type == JointType::Prismatic;
}

constexpr size_t kLegendJoints = 8;

void draw_legend(cv::Mat& img, const KinematicModel& model, int frame) {
    const std::vector<std::string> lines = legend_lines(model, frame);
    // The colour of each line: white for the frame and the remainder, else the joint's child.
    std::vector<cv::Scalar> colours{cv::Scalar(255, 255, 255)};
    for (const Joint& j : model.joints)
        if (has_value(j) && colours.size() <= kLegendJoints)
            colours.push_back(body_colour(j.child));
    while (colours.size() < lines.size()) colours.push_back(cv::Scalar(255, 255, 255));
    constexpr int kLine = 18;  // [px] for the 0.5 scale of FONT_HERSHEY_SIMPLEX (13 px high)
    int y = img.rows - 10 - kLine * (static_cast<int>(lines.size()) - 1);
    for (size_t i = 0; i < lines.size(); ++i, y += kLine)
        outlined_text(img, lines[i], cv::Point(10, y), colours[i]);
}

}  // namespace

std::vector<std::string> legend_lines(const KinematicModel& model, int frame) {
    std::vector<std::string> lines{"frame " + std::to_string(frame)};
    size_t shown = 0, more = 0;
    for (const Joint& j : model.joints) {
        if (!has_value(j)) continue;
        if (shown == kLegendJoints) {
            ++more;
            continue;
        }
        ++shown;
        std::string line = std::to_string(j.parent) + "-" + std::to_string(j.child) + " " +
                           std::string(to_string(j.type));
        const double v = frame >= 0 && static_cast<size_t>(frame) < j.values.size()
                             ? j.values[static_cast<size_t>(frame)]
                             : std::nan("");
        if (std::isfinite(v)) {
            const bool revolute = j.type == JointType::Revolute;
            char buf[32];
            std::snprintf(buf, sizeof buf, " %.1f %s", revolute ? v * 180.0 / M_PI : v * 100.0,
                          revolute ? "deg" : "cm");
            line += buf;
        } else {
            line += ": no value";
        }
        lines.push_back(line);
    }
    if (more > 0) lines.push_back("+" + std::to_string(more) + " more joints");
    return lines;
}

bool OverlayConfig::is_valid(std::string* why) const {
    if (feature_radius < 1 || !(axis_length > 0.0) || every < 1) {
        if (why) *why = "feature_radius, axis_length and every must be positive";
        return false;
    }
    return true;
}

cv::Scalar body_colour(int label) {
    static const std::array<cv::Scalar, 8> palette{
        cv::Scalar(180, 180, 180), cv::Scalar(0, 0, 255),   cv::Scalar(0, 200, 0),
        cv::Scalar(255, 80, 0),    cv::Scalar(0, 220, 255), cv::Scalar(255, 0, 255),
        cv::Scalar(255, 255, 0),   cv::Scalar(0, 128, 255)};
    if (label < 0) return cv::Scalar(90, 90, 90);
    if (label == 0) return cv::Scalar(255, 255, 255);  // static: white
    return palette[static_cast<size_t>(label) % palette.size()];
}

cv::Mat draw_overlay(const cv::Mat& bgr, const PinholeCamera& camera, const FeatureTracks& tracks,
                     const std::vector<int>& labels, const KinematicModel& model, int frame,
                     const OverlayConfig& config) {
    cv::Mat img = bgr.clone();
    if (frame >= 0 && frame < tracks.num_frames()) {
        for (int f = 0; f < tracks.num_features(); ++f) {
            const TrackObservation& o = tracks.at(f, frame);
            if (!o.seen) continue;
            const int label = static_cast<size_t>(f) < labels.size() ? labels[static_cast<size_t>(f)] : -1;
            const cv::Point p = to_cv(o.pixel.cast<double>());
            cv::circle(img, p, config.feature_radius + 1, cv::Scalar(0, 0, 0), -1);
            cv::circle(img, p, config.feature_radius, body_colour(label), o.has_point ? -1 : 1);
        }
    }
    for (const Joint& j : model.joints) draw_joint(img, camera, model, j, frame, config.axis_length);
    if (config.legend) draw_legend(img, model, frame);
    return img;
}

int write_overlays(io::FrameSource& source, const FeatureTracks& tracks,
                   const std::vector<int>& labels, const KinematicModel& model,
                   const std::filesystem::path& dir, const OverlayConfig& config,
                   const ProgressCallback& progress) {
    std::string why;
    if (!config.is_valid(&why)) throw std::invalid_argument("OverlayConfig: " + why);
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw InputError(dir.string(), "cannot create folder: " + ec.message());
    source.rewind();
    int written = 0;
    for (int t = 0; t < tracks.num_frames(); ++t) {
        std::optional<RgbdFrame> frame = source.next();
        if (!frame) break;
        if (progress) progress("overlays", t + 1, tracks.num_frames());
        if (t % config.every != 0) continue;
        char name[32];
        std::snprintf(name, sizeof(name), "%06d.png", t);
        const cv::Mat img = draw_overlay(frame->rgb, source.camera(), tracks, labels, model, t, config);
        if (!cv::imwrite((dir / name).string(), img))
            throw InputError((dir / name).string(), "cannot write image");
        ++written;
    }
    return written;
}

int write_overlay_video(io::FrameSource& source, const FeatureTracks& tracks,
                        const std::vector<int>& labels, const KinematicModel& model,
                        const std::filesystem::path& file, double fps, const OverlayConfig& config,
                        const ProgressCallback& progress) {
    std::string why;
    if (!config.is_valid(&why)) throw std::invalid_argument("OverlayConfig: " + why);
    if (!(fps > 0.0) || !std::isfinite(fps))
        throw std::invalid_argument("write_overlay_video: fps must be positive");
    source.rewind();
    cv::VideoWriter writer;
    cv::Size size;
    int written = 0;
    for (int t = 0; t < tracks.num_frames(); ++t) {
        std::optional<RgbdFrame> frame = source.next();
        if (!frame) break;
        const cv::Mat img =
            draw_overlay(frame->rgb, source.camera(), tracks, labels, model, t, config);
        if (!writer.isOpened()) {
            size = img.size();
            // H.264 plays everywhere (browsers included); MPEG-4 Part 2 is the encoder every
            // FFmpeg build has. OpenCV's videoio chooses the encoder; nothing here encodes.
            for (const int fourcc : {cv::VideoWriter::fourcc('a', 'v', 'c', '1'),
                                     cv::VideoWriter::fourcc('m', 'p', '4', 'v')})
                if (writer.open(file.string(), cv::CAP_FFMPEG, fourcc, fps, size) &&
                    writer.isOpened())
                    break;
            if (!writer.isOpened())
                throw InputError(file.string(),
                                 "cannot write a video there (no H.264 or MPEG-4 encoder, or the "
                                 "folder is not writable)");
        }
        if (img.size() != size)
            throw InputError(file.string(),
                             "frame " + std::to_string(t) + " is " + std::to_string(img.cols) +
                                 "x" + std::to_string(img.rows) + ", the video " +
                                 std::to_string(size.width) + "x" + std::to_string(size.height));
        writer.write(img);
        ++written;
        if (progress) progress("overlay video", written, tracks.num_frames());
    }
    writer.release();
    std::error_code ec;
    if (written == 0 || !std::filesystem::exists(file, ec) ||
        std::filesystem::file_size(file, ec) == 0)
        throw InputError(file.string(),
                         written == 0 ? "no frames to write" : "the video was not written");
    return written;
}

double frame_rate(const std::vector<double>& timestamps) {
    std::vector<double> steps;
    for (size_t t = 1; t < timestamps.size(); ++t) {
        const double d = timestamps[t] - timestamps[t - 1];
        if (d > 0.0 && std::isfinite(d)) steps.push_back(d);
    }
    if (steps.empty()) return 30.0;
    std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2),
                     steps.end());
    const double fps = 1.0 / steps[steps.size() / 2];
    return fps >= 1.0 && fps <= 240.0 ? fps : 30.0;
}

}  // namespace articulate::report
