#include "articulate/report/overlay.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <utility>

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

namespace {

/// The video of write_overlay_outputs: opened at the first frame, whose size every later frame
/// must have.
class OverlayVideo {
public:
    OverlayVideo(std::filesystem::path file, double fps) : file_(std::move(file)), fps_(fps) {}

    void write(const cv::Mat& img, int t) {
        if (!writer_.isOpened()) {
            size_ = img.size();
            // H.264 plays everywhere (browsers included); MPEG-4 Part 2 is the encoder every
            // FFmpeg build has. OpenCV's videoio chooses the encoder; nothing here encodes.
            for (const int fourcc : {cv::VideoWriter::fourcc('a', 'v', 'c', '1'),
                                     cv::VideoWriter::fourcc('m', 'p', '4', 'v')})
                if (writer_.open(file_.string(), cv::CAP_FFMPEG, fourcc, fps_, size_) &&
                    writer_.isOpened())
                    break;
            if (!writer_.isOpened())
                throw InputError(file_.string(),
                                 "cannot write a video there (no H.264 or MPEG-4 encoder, or the "
                                 "folder is not writable)");
        }
        if (img.size() != size_)
            throw InputError(file_.string(),
                             "frame " + std::to_string(t) + " is " + std::to_string(img.cols) +
                                 "x" + std::to_string(img.rows) + ", the video " +
                                 std::to_string(size_.width) + "x" + std::to_string(size_.height));
        writer_.write(img);
        ++written_;
    }

    int finish() {
        writer_.release();
        std::error_code ec;
        if (written_ == 0 || !std::filesystem::exists(file_, ec) ||
            std::filesystem::file_size(file_, ec) == 0)
            throw InputError(file_.string(),
                             written_ == 0 ? "no frames to write" : "the video was not written");
        return written_;
    }

    int written() const { return written_; }

private:
    std::filesystem::path file_;
    double fps_;
    cv::VideoWriter writer_;
    cv::Size size_;
    int written_ = 0;
};

}  // namespace

OverlaysWritten write_overlay_outputs(io::FrameSource& source, const FeatureTracks& tracks,
                                      const std::vector<int>& labels, const KinematicModel& model,
                                      const OverlayOutputs& outputs, const OverlayConfig& config,
                                      const ProgressCallback& progress) {
    std::string why;
    if (!config.is_valid(&why)) throw std::invalid_argument("OverlayConfig: " + why);
    if (outputs.every < 0) throw std::invalid_argument("write_overlay_outputs: every must be >= 0");
    const bool images = outputs.every > 0, video = !outputs.video.empty();
    if (video && (!(outputs.fps > 0.0) || !std::isfinite(outputs.fps)))
        throw std::invalid_argument("write_overlay_video: fps must be positive");
    if (images) {
        std::error_code ec;
        std::filesystem::create_directories(outputs.images_dir, ec);
        if (ec)
            throw InputError(outputs.images_dir.string(), "cannot create folder: " + ec.message());
    }
    OverlaysWritten written;
    if (!images && !video) return written;
    std::optional<OverlayVideo> writer;
    if (video) writer.emplace(outputs.video, outputs.fps);
    source.rewind();
    for (int t = 0; t < tracks.num_frames(); ++t) {
        std::optional<RgbdFrame> frame = source.next();
        if (!frame) break;
        if (images && progress) progress("overlays", t + 1, tracks.num_frames());
        const bool image_here = images && t % outputs.every == 0;
        if (!image_here && !video) continue;
        const cv::Mat img =
            draw_overlay(frame->rgb, source.camera(), tracks, labels, model, t, config);
        if (image_here) {
            char name[32];
            std::snprintf(name, sizeof(name), "%06d.png", t);
            const std::filesystem::path file = outputs.images_dir / name;
            if (!cv::imwrite(file.string(), img))
                throw InputError(file.string(), "cannot write image");
            ++written.images;
        }
        if (video) {
            writer->write(img, t);
            if (progress) progress("overlay video", writer->written(), tracks.num_frames());
        }
    }
    if (video) written.video_frames = writer->finish();
    return written;
}

int write_overlays(io::FrameSource& source, const FeatureTracks& tracks,
                   const std::vector<int>& labels, const KinematicModel& model,
                   const std::filesystem::path& dir, const OverlayConfig& config,
                   const ProgressCallback& progress) {
    OverlayOutputs outputs;  // write_overlay_outputs checks config
    outputs.images_dir = dir;
    outputs.every = config.every;
    return write_overlay_outputs(source, tracks, labels, model, outputs, config, progress).images;
}

int write_overlay_video(io::FrameSource& source, const FeatureTracks& tracks,
                        const std::vector<int>& labels, const KinematicModel& model,
                        const std::filesystem::path& file, double fps, const OverlayConfig& config,
                        const ProgressCallback& progress) {
    OverlayOutputs outputs;
    outputs.video = file;
    outputs.fps = fps;
    if (file.empty()) throw InputError("", "no file given for the overlay video");
    return write_overlay_outputs(source, tracks, labels, model, outputs, config, progress)
        .video_frames;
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
