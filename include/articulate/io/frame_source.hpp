#pragma once
// Streams frames from a recording without loading it whole. Readers validate as they go and
// throw InputError naming the file and the problem (wrong size, unreadable image, ...).
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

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
    /// "sequence folder", "TUM RGB-D folder" or "video".
    virtual std::string kind() const = 0;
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
/// Detects the kind: a folder with camera.json, a TUM-style folder, or a video file.
std::unique_ptr<FrameSource> open_frame_source(const std::filesystem::path& path);

}  // namespace articulate::io
