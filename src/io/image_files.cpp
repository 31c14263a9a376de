#include "image_files.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgcodecs.hpp>

#include "articulate/core/error.hpp"

namespace articulate::io::detail {

namespace fs = std::filesystem;

bool is_image_file(const fs::path& p) {
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext == ".png" || ext == ".jpg" || ext == ".jpeg";
}

std::vector<fs::path> list_images(const fs::path& dir) {
    std::vector<fs::path> files;
    if (!fs::is_directory(dir)) return files;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.is_regular_file() && is_image_file(e.path())) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    return files;
}

std::string describe_mat_type(const cv::Mat& m) {
    static const char* depths[] = {"8-bit", "8-bit signed", "16-bit", "16-bit signed",
                                   "32-bit int", "32-bit float", "64-bit float", "16-bit float"};
    return std::string(depths[m.depth()]) + " " + std::to_string(m.channels()) + "-channel";
}

namespace {
cv::Mat read_checked(const fs::path& file, int flags) {
    if (!fs::exists(file)) throw InputError(file.string(), "file not found");
    if (fs::file_size(file) == 0) throw InputError(file.string(), "empty file (0 bytes)");
    cv::Mat img;
    try {
        img = cv::imread(file.string(), flags);
    } catch (const cv::Exception& e) {
        throw InputError(file.string(), std::string("cannot be decoded: ") + e.what());
    }
    if (img.empty()) throw InputError(file.string(), "unreadable: not a valid PNG/JPEG image");
    return img;
}

void check_size(const fs::path& file, const cv::Mat& img, cv::Size expected) {
    if (expected.area() > 0 && img.size() != expected)
        throw InputError(file.string(), "image is " + std::to_string(img.cols) + "x" +
                                            std::to_string(img.rows) + ", expected " +
                                            std::to_string(expected.width) + "x" +
                                            std::to_string(expected.height) + " (camera.json)");
}
}  // namespace

cv::Mat read_colour(const fs::path& file, cv::Size expected_size) {
    cv::Mat img = read_checked(file, cv::IMREAD_COLOR);
    check_size(file, img, expected_size);
    return img;
}

cv::Mat read_depth(const fs::path& file, double depth_scale, cv::Size expected_size) {
    const cv::Mat raw = read_checked(file, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
    if (raw.type() != CV_16UC1)
        throw InputError(file.string(), "depth must be a 16-bit single-channel image, got " +
                                            describe_mat_type(raw));
    check_size(file, raw, expected_size);
    cv::Mat depth;
    raw.convertTo(depth, CV_32F, depth_scale);  // 0 stays 0: "no measurement"
    return depth;
}

cv::Mat depth_to_u16(const cv::Mat& depth_m, double depth_scale) {
    CV_Assert(depth_m.type() == CV_32FC1);
    cv::Mat out(depth_m.size(), CV_16UC1);
    for (int r = 0; r < depth_m.rows; ++r) {
        const float* in = depth_m.ptr<float>(r);
        uint16_t* o = out.ptr<uint16_t>(r);
        for (int c = 0; c < depth_m.cols; ++c) {
            const double units = std::isfinite(in[c]) && in[c] > 0.0f ? std::round(in[c] / depth_scale) : 0.0;
            o[c] = units > 65535.0 ? 0 : static_cast<uint16_t>(units);
        }
    }
    return out;
}

PinholeCamera kinect_class_camera(int width, int height) {
    PinholeCamera c;
    c.width = width;
    c.height = height;
    c.fx = c.fy = 525.0 * width / 640.0;
    c.cx = (width - 1) / 2.0;
    c.cy = (height - 1) / 2.0;
    return c;
}

}  // namespace articulate::io::detail
