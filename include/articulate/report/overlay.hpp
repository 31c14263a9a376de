#pragma once
// Overlays for looking at a result: tracked features coloured by body, the joint axes
// projected into the image (revolute: the axis line; prismatic: an arrow along the direction)
// and a legend with each joint's value at the frame; as images or as one video.
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "articulate/core/camera.hpp"
#include "articulate/core/feature_tracks.hpp"
#include "articulate/core/kinematic_model.hpp"
#include "articulate/core/progress.hpp"
#include "articulate/io/frame_source.hpp"

namespace articulate::report {

struct OverlayConfig {
    int feature_radius = 3;    ///< [px]
    double axis_length = 0.4;  ///< [m] drawn length of a joint axis
    int every = 1;             ///< write every n-th frame (write_overlays)
    /// The frame number and each revolute or prismatic joint's value at the frame, in the
    /// child's colour, at the bottom left (legend_lines).
    bool legend = true;

    bool is_valid(std::string* why = nullptr) const;
};

/// A distinct colour per body label (BGR); dropped features (-1) are grey.
cv::Scalar body_colour(int label);

/// The legend's lines at `frame`: "frame 12", then per revolute or prismatic joint (at most 8)
/// "0-1 revolute 34.2 deg" or "0-2 prismatic 12.3 cm" (its value in model.json, in degrees or
/// centimetres), "0-1 revolute: no value" where the value is unknown (the child has no pose
/// there), and "+3 more joints" past the eighth.
std::vector<std::string> legend_lines(const KinematicModel& model, int frame);

/// The frame's image with the features seen in `frame` (label colour) and the model's joint
/// axes; an axis moves with its parent body's pose at `frame` when that pose is valid.
cv::Mat draw_overlay(const cv::Mat& bgr, const PinholeCamera& camera, const FeatureTracks& tracks,
                     const std::vector<int>& labels, const KinematicModel& model, int frame,
                     const OverlayConfig& config);

/// Rewinds `source` and writes dir/NNNNNN.png for every config.every-th frame; returns the
/// number written. Throws InputError when dir cannot be written. `progress` hears ("overlays",
/// frames read, frames in the tracks) after each frame.
int write_overlays(io::FrameSource& source, const FeatureTracks& tracks,
                   const std::vector<int>& labels, const KinematicModel& model,
                   const std::filesystem::path& dir, const OverlayConfig& config,
                   const ProgressCallback& progress = {});

/// Writes the overlay of every frame to `file` as one video at `fps` frames per second (MP4:
/// H.264 where FFmpeg has an encoder for it, else MPEG-4 Part 2); returns the number of frames
/// written. Throws InputError naming the file when no encoder opens it, when the frames change
/// size or when nothing was written. `progress` hears ("overlay video", frames written, frames
/// in the tracks) after each frame.
int write_overlay_video(io::FrameSource& source, const FeatureTracks& tracks,
                        const std::vector<int>& labels, const KinematicModel& model,
                        const std::filesystem::path& file, double fps, const OverlayConfig& config,
                        const ProgressCallback& progress = {});

/// What write_overlay_outputs writes: images of every `every`-th frame into `images_dir` (when
/// `every` > 0) and the overlay of every frame as the video `video` at `fps` (when `video` is
/// not empty).
struct OverlayOutputs {
    std::filesystem::path images_dir;
    int every = 0;
    std::filesystem::path video;
    double fps = 30.0;
};

struct OverlaysWritten {
    int images = 0;
    int video_frames = 0;
};

/// write_overlays and write_overlay_video in one pass over the recording: each frame is read
/// and drawn once for both. Throws and reports progress as they do (both stages' progress when
/// both are asked for).
OverlaysWritten write_overlay_outputs(io::FrameSource& source, const FeatureTracks& tracks,
                                      const std::vector<int>& labels, const KinematicModel& model,
                                      const OverlayOutputs& outputs, const OverlayConfig& config,
                                      const ProgressCallback& progress = {});

/// [Hz] The frame rate of a recording from its timestamps [s]: the inverse of the median step
/// between consecutive frames; 30 (the Kinect's rate) when no step is positive or the rate lies
/// outside 1-240 Hz (timestamps in other units than seconds).
double frame_rate(const std::vector<double>& timestamps);

}  // namespace articulate::report
