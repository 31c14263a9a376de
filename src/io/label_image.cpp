#include "articulate/io/label_image.hpp"

#include <opencv2/imgcodecs.hpp>

#include "articulate/core/error.hpp"
#include "image_files.hpp"

namespace articulate::io {

namespace fs = std::filesystem;

cv::Mat read_label_image(const fs::path& path) {
    if (!fs::exists(path)) throw InputError(path.string(), "file not found");
    if (fs::file_size(path) == 0) throw InputError(path.string(), "empty file (0 bytes)");
    cv::Mat img = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
    if (img.empty()) throw InputError(path.string(), "unreadable: not a valid PNG image");
    if (img.type() != CV_16UC1)
        throw InputError(path.string(), "labels must be 16-bit single-channel, got " + detail::describe_mat_type(img));
    return img;
}

std::optional<cv::Mat> read_sequence_labels(const fs::path& sequence_dir, int frame_index) {
    const fs::path dir = sequence_dir / "labels";
    if (!fs::is_directory(dir)) return std::nullopt;
    const auto files = detail::list_images(dir);
    if (frame_index < 0 || static_cast<size_t>(frame_index) >= files.size())
        throw InputError(dir.string(), "has no label image for frame " + std::to_string(frame_index));
    return read_label_image(files[static_cast<size_t>(frame_index)]);
}

}  // namespace articulate::io
