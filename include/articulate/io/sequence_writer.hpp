#pragma once
// Writes the sequence folder format (docs/formats.md): what the simulator and converters emit.
// Output goes to a hidden sibling folder first and is renamed into place by finish(), so an
// interrupted run never leaves a half-written sequence under the final name.
#include <filesystem>

#include <opencv2/core.hpp>

#include "articulate/core/camera.hpp"
#include "articulate/core/frame.hpp"
#include "articulate/core/kinematic_model.hpp"

namespace articulate::io {

class SequenceWriter {
public:
    /// Throws InputError when `dir` exists and is not empty and overwrite is false.
    SequenceWriter(std::filesystem::path dir, const PinholeCamera& camera, bool overwrite = true);
    ~SequenceWriter();  ///< removes the staging folder if finish() was not called
    SequenceWriter(const SequenceWriter&) = delete;
    SequenceWriter& operator=(const SequenceWriter&) = delete;

    /// rgb CV_8UC3 (BGR); depth CV_32FC1 [m] (0 or NaN = none) or empty; labels CV_16UC1 or empty.
    void write_frame(const RgbdFrame& frame, const cv::Mat& labels = cv::Mat());
    /// ground_truth.json: the true model in the camera frame of frame 0 (model.json schema).
    void write_ground_truth(const KinematicModel& truth);
    /// Writes frames.csv and camera.json and moves the folder into place.
    void finish();

    const std::filesystem::path& staging_dir() const { return staging_; }

private:
    std::filesystem::path dir_, staging_;
    PinholeCamera camera_;
    std::vector<double> timestamps_;
    bool finished_ = false;
};

}  // namespace articulate::io
