#pragma once
// Per-pixel body ids (uint16, 0 = static body / no object), as labels/NNNNNN.png of a sequence.
#include <filesystem>
#include <optional>

#include <opencv2/core.hpp>

namespace articulate::io {

/// CV_16UC1; InputError when missing, unreadable or not a 16-bit single-channel image.
cv::Mat read_label_image(const std::filesystem::path& path);
/// The label image of frame `frame_index` of a sequence folder (the i-th file of labels/, which
/// is numbered as rgb/), or nullopt when the sequence has no labels/.
std::optional<cv::Mat> read_sequence_labels(const std::filesystem::path& sequence_dir, int frame_index);

}  // namespace articulate::io
