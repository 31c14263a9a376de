#include "articulate/io/sequence_writer.hpp"

#include <unistd.h>

#include <cstdio>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "articulate/core/error.hpp"
#include "articulate/io/camera_io.hpp"
#include "articulate/io/model_io.hpp"
#include "image_files.hpp"

namespace articulate::io {

namespace fs = std::filesystem;

namespace {
std::string frame_name(size_t i) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%06zu.png", i);
    return buf;
}

void write_png(const fs::path& file, const cv::Mat& img) {
    // Fastest zlib level with run-length matching only: writing dominates the simulator's cost
    // per frame, and RLE is about a quarter faster than the default strategy on noisy colour
    // images, at a modest size increase. The files stay ordinary PNGs.
    if (!cv::imwrite(file.string(), img,
                     {cv::IMWRITE_PNG_COMPRESSION, 1, cv::IMWRITE_PNG_STRATEGY,
                      cv::IMWRITE_PNG_STRATEGY_RLE}))
        throw std::runtime_error(file.string() + ": cannot be written");
}
}  // namespace

SequenceWriter::SequenceWriter(fs::path dir, const PinholeCamera& camera, bool overwrite)
    : dir_(std::move(dir)), camera_(camera) {
    std::string why;
    if (!camera_.is_valid(&why)) throw InputError("camera", why);
    if (fs::exists(dir_) && !overwrite && !(fs::is_directory(dir_) && fs::is_empty(dir_)))
        throw InputError(dir_.string(), "exists and is not empty");
    const fs::path parent = dir_.has_parent_path() ? dir_.parent_path() : fs::path(".");
    staging_ = parent / ("." + dir_.filename().string() + ".partial-" + std::to_string(::getpid()));
    fs::remove_all(staging_);
    fs::create_directories(staging_ / "rgb");
}

SequenceWriter::~SequenceWriter() {
    if (!finished_) {
        std::error_code ec;
        fs::remove_all(staging_, ec);
    }
}

void SequenceWriter::write_frame(const RgbdFrame& frame, const cv::Mat& labels) {
    const cv::Size size(camera_.width, camera_.height);
    if (frame.rgb.type() != CV_8UC3 || frame.rgb.size() != size)
        throw std::invalid_argument("SequenceWriter: rgb must be CV_8UC3 of the camera's size");
    const size_t i = timestamps_.size();
    write_png(staging_ / "rgb" / frame_name(i), frame.rgb);
    if (!frame.depth.empty()) {
        if (frame.depth.type() != CV_32FC1 || frame.depth.size() != size)
            throw std::invalid_argument("SequenceWriter: depth must be CV_32FC1 of the camera's size");
        fs::create_directories(staging_ / "depth");
        write_png(staging_ / "depth" / frame_name(i), detail::depth_to_u16(frame.depth, camera_.depth_scale));
    }
    if (!labels.empty()) {
        if (labels.type() != CV_16UC1 || labels.size() != size)
            throw std::invalid_argument("SequenceWriter: labels must be CV_16UC1 of the camera's size");
        fs::create_directories(staging_ / "labels");
        write_png(staging_ / "labels" / frame_name(i), labels);
    }
    timestamps_.push_back(frame.timestamp);
}

void SequenceWriter::write_ground_truth(const KinematicModel& truth) {
    write_model_json(staging_ / "ground_truth.json", truth);
}

void SequenceWriter::finish() {
    std::ostringstream csv;
    csv.precision(10);
    csv << "index,timestamp_s\n";
    for (size_t i = 0; i < timestamps_.size(); ++i) csv << i << "," << timestamps_[i] << "\n";
    write_text_file_atomic(staging_ / "frames.csv", csv.str());
    write_text_file_atomic(staging_ / "camera.json", camera_to_json(camera_).dump(1) + "\n");
    if (fs::exists(dir_)) fs::remove_all(dir_);
    fs::rename(staging_, dir_);
    finished_ = true;
}

}  // namespace articulate::io
