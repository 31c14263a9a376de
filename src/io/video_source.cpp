// RGB video through OpenCV's videoio (FFmpeg backend on Debian). No depth.
#include <opencv2/videoio.hpp>

#include "articulate/core/error.hpp"
#include "articulate/io/frame_source.hpp"
#include "image_files.hpp"

namespace articulate::io {

namespace fs = std::filesystem;

namespace {

class VideoSource final : public FrameSource {
public:
    VideoSource(const fs::path& file, const std::optional<PinholeCamera>& camera) : file_(file) {
        if (!fs::exists(file)) throw InputError(file.string(), "file not found");
        if (fs::is_directory(file)) throw InputError(file.string(), "is a folder, expected a video file");
        if (fs::file_size(file) == 0) throw InputError(file.string(), "empty file (0 bytes)");
        open();
        fps_ = cap_.get(cv::CAP_PROP_FPS);
        if (!(fps_ > 0.0 && fps_ < 1000.0)) fps_ = 30.0;
        frames_ = static_cast<int>(cap_.get(cv::CAP_PROP_FRAME_COUNT));
        const int w = static_cast<int>(cap_.get(cv::CAP_PROP_FRAME_WIDTH));
        const int h = static_cast<int>(cap_.get(cv::CAP_PROP_FRAME_HEIGHT));
        if (camera) {
            camera_ = *camera;
            if (camera_.width != w || camera_.height != h)
                throw InputError(file.string(), "video is " + std::to_string(w) + "x" + std::to_string(h) +
                                                    " but the camera is " + std::to_string(camera_.width) +
                                                    "x" + std::to_string(camera_.height));
        } else {
            camera_ = detail::kinect_class_camera(w, h);  // no calibration comes with a video
        }
        if (w <= 0 || h <= 0) throw InputError(file.string(), "video reports no frame size");
    }

    const PinholeCamera& camera() const override { return camera_; }
    int num_frames() const override { return frames_; }
    bool has_depth() const override { return false; }
    std::string kind() const override { return "video"; }
    void rewind() override {
        cap_.release();
        open();
        next_ = 0;
    }
    std::optional<RgbdFrame> next() override {
        RgbdFrame f;
        if (!cap_.read(f.rgb) || f.rgb.empty()) return std::nullopt;
        if (f.rgb.cols != camera_.width || f.rgb.rows != camera_.height)
            throw InputError(file_.string(), "frame " + std::to_string(next_) + " changes size");
        f.index = next_++;
        f.timestamp = f.index / fps_;
        return f;
    }
    double fps() const { return fps_; }

private:
    void open() {
        // FFmpeg only: CAP_ANY would also try the image-sequence backend, which reports noise on stderr.
        if (!cap_.open(file_.string(), cv::CAP_FFMPEG) || !cap_.isOpened())
            throw InputError(file_.string(), "cannot be opened as a video (unknown format or corrupt)");
    }
    fs::path file_;
    cv::VideoCapture cap_;
    PinholeCamera camera_;
    double fps_ = 30.0;
    int frames_ = 0;
    int next_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> open_video(const fs::path& file, const std::optional<PinholeCamera>& camera) {
    return std::make_unique<VideoSource>(file, camera);
}

std::unique_ptr<FrameSource> open_frame_source(const fs::path& path, const BagTopics& topics) {
    if (!fs::exists(path)) throw InputError(path.string(), "not found");
    const bool bag =
        !fs::is_directory(path) && (path.extension() == ".bag" || is_rosbag_file(path));
    if (bag) return open_rosbag(path, topics);
    if (!topics.empty())
        throw InputError(path.string(), "is not a ROS bag: topics apply to bags only");
    if (fs::is_directory(path)) {
        if (fs::is_empty(path)) throw InputError(path.string(), "empty folder");
        if (fs::exists(path / "camera.json") || fs::exists(path / "rgb")) return open_sequence_folder(path);
        return open_tum_folder(path);
    }
    return open_video(path);
}

}  // namespace articulate::io
