#pragma once
// Streams frames from a recording without loading it whole. Readers validate as they go and
// throw InputError naming the file and the problem (wrong size, unreadable image, ...).
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "articulate/core/camera.hpp"
#include "articulate/core/frame.hpp"

namespace articulate::io {

class FrameSource {
public:
    virtual ~FrameSource() = default;
    virtual const PinholeCamera& camera() const = 0;
    /// Number of frames, when known up front (a video may only estimate it).
    virtual int num_frames() const = 0;
    virtual bool has_depth() const = 0;
    /// The next frame, or nullopt at the end. Throws InputError on a corrupt frame.
    virtual std::optional<RgbdFrame> next() = 0;
    /// Restart from the first frame.
    virtual void rewind() = 0;
    /// "sequence folder", "TUM RGB-D folder", "video" or "ROS bag".
    virtual std::string kind() const = 0;
    /// What the reader chose, as (name, value) pairs for `articulate info`: for a bag the
    /// colour, depth and camera_info topics. Empty for the other kinds.
    virtual std::vector<std::pair<std::string, std::string>> details() const { return {}; }
};

/// A folder in the sequence format (camera.json, rgb/, depth/, frames.csv; see docs/formats.md).
std::unique_ptr<FrameSource> open_sequence_folder(const std::filesystem::path& dir);
/// A TUM RGB-D folder (rgb.txt, depth.txt, depth in 1/5000 m), or a folder with one colour and
/// one depth image such as TUM_color.png / TUM_depth.png. The TUM Freiburg default intrinsics
/// are used unless a camera.json is present.
std::unique_ptr<FrameSource> open_tum_folder(const std::filesystem::path& dir);
/// An RGB video file (anything OpenCV's videoio opens). Intrinsics default to fx = fy = 525 px
/// at the image centre unless `camera` is given.
std::unique_ptr<FrameSource> open_video(const std::filesystem::path& file,
                                        const std::optional<PinholeCamera>& camera = std::nullopt);
/// A ROS 1 bag (format 2.0, as `rosbag record` writes): one frame per message of the colour
/// topic (sensor_msgs/Image in bgr8, rgb8, bgra8, rgba8 or mono8, or sensor_msgs/CompressedImage),
/// the one with the most messages; depth from the depth topic (sensor_msgs/Image in 16UC1
/// millimetres or 32FC1 metres, or 16-bit compressedDepth; a topic named "registered" or
/// "aligned" first, then the most messages), which must be registered to the colour camera,
/// the message received nearest each frame within 16 ms (else the frame has no depth: NaN);
/// intrinsics from the colour topic's sibling camera_info (or any CameraInfo of the image's
/// size, else fx = fy = 525 px at the centre); timestamps from the colour messages' headers.
/// Throws InputError naming the file for a file that is not a bag, a bag without an index
/// (a recording cut short), without a colour topic, or with a corrupt message (naming the topic
/// and message as well). In a build without rosbag_storage it throws InputError saying so.
/// Topics to take from a bag instead of the ones chosen as above (empty: choose). A named topic
/// that the bag lacks, or that holds no colour (depth) images, is an InputError listing the
/// bag's topics.
struct BagTopics {
    std::string colour;
    std::string depth;
    bool empty() const { return colour.empty() && depth.empty(); }
};
std::unique_ptr<FrameSource> open_rosbag(const std::filesystem::path& file,
                                         const BagTopics& topics = {});
/// Whether `file` starts as a ROS 1 bag of format 2.0 does ("#ROSBAG V2.0").
bool is_rosbag_file(const std::filesystem::path& file);
/// Detects the kind: a folder with camera.json, a TUM-style folder, a ROS bag (by its header or
/// the extension .bag), or a video file. `topics` apply to a bag; given for another kind of
/// input they are an InputError.
std::unique_ptr<FrameSource> open_frame_source(const std::filesystem::path& path,
                                               const BagTopics& topics = {});

}  // namespace articulate::io
