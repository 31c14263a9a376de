#pragma once
// Helpers shared by the readers in src/io: listing image files and reading images with checks.
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "articulate/core/camera.hpp"

namespace articulate::io::detail {

bool is_image_file(const std::filesystem::path& p);
/// Image files of a folder, sorted by name.
std::vector<std::filesystem::path> list_images(const std::filesystem::path& dir);
/// Colour image as CV_8UC3 BGR; InputError names the file when it is empty, unreadable or of
/// the wrong size (when expected_size is non-empty).
cv::Mat read_colour(const std::filesystem::path& file, cv::Size expected_size = {});
/// 16-bit depth image converted to metres (CV_32FC1, 0 = no measurement).
cv::Mat read_depth(const std::filesystem::path& file, double depth_scale, cv::Size expected_size = {});
/// Depth [m] to uint16 units of depth_scale; NaN, <= 0 and out of range become 0.
cv::Mat depth_to_u16(const cv::Mat& depth_m, double depth_scale);
std::string describe_mat_type(const cv::Mat& m);
/// The camera assumed when a recording brings no calibration (a video, a bag without
/// camera_info): Kinect/Xtion class, fx = fy = 525 px at 640 px width scaled with the width, the
/// principal point at the image centre.
PinholeCamera kinect_class_camera(int width, int height);

}  // namespace articulate::io::detail
