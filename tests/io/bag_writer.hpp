#pragma once
// Writes ROS 1 bags for the tests of the bag reader, with ROS's own message classes and
// rosbag_storage (bag_writer.cpp, compiled as C++17: the generated sensor_msgs headers do not
// compile as C++20), so that the reader is checked against an independent writer.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace articulate::test {

struct BagMessage {
    enum class Kind { Image, CompressedImage, CameraInfo } kind = Kind::Image;
    std::string topic;
    double time = 0.0;  ///< [s] record time and header stamp
    // Image / CameraInfo
    int width = 0, height = 0;
    std::string encoding;  ///< Image: "bgr8", "16UC1", ...; CompressedImage: its format
    std::uint32_t step = 0;
    std::vector<std::uint8_t> data;         ///< Image, CompressedImage
    double fx = 0, fy = 0, cx = 0, cy = 0;  ///< CameraInfo
};

/// `bz2`: chunks compressed with bzip2 (else none); `chunk_bytes` > 0: rosbag's chunk threshold
/// (its default 768 KiB holds every test bag in one chunk).
void write_bag(const std::filesystem::path& file, const std::vector<BagMessage>& messages,
               bool bz2 = false, std::uint32_t chunk_bytes = 0);

}  // namespace articulate::test
