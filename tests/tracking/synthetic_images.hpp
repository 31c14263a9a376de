#pragma once
// Textured test images with exactly known motion, for the trackers' tests.
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "articulate/core/frame.hpp"

namespace articulate::test {

/// Smooth random texture with blobs and corners at several scales (BGR, CV_8UC3).
inline cv::Mat random_texture(int width, int height, unsigned seed) {
    cv::RNG rng(seed);
    cv::Mat acc(height, width, CV_32FC3, cv::Scalar::all(0));
    for (int cell : {40, 16, 6}) {
        cv::Mat small(height / cell + 2, width / cell + 2, CV_32FC3);
        rng.fill(small, cv::RNG::UNIFORM, 0.0, 1.0);
        cv::Mat big;
        cv::resize(small, big, cv::Size(width + 2 * cell, height + 2 * cell), 0, 0, cv::INTER_CUBIC);
        acc += big(cv::Rect(cell, cell, width, height));
    }
    cv::Mat out;
    acc.convertTo(out, CV_8UC3, 255.0 / 3.0);
    return out;
}

/// The texture shifted by (dx, dy) pixels (content moves right/down for positive values).
inline cv::Mat shifted(const cv::Mat& image, double dx, double dy) {
    cv::Mat M = (cv::Mat_<double>(2, 3) << 1, 0, dx, 0, 1, dy);
    cv::Mat out;
    cv::warpAffine(image, out, M, image.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
    return out;
}

inline RgbdFrame make_frame(int index, const cv::Mat& rgb, const cv::Mat& depth = cv::Mat()) {
    RgbdFrame f;
    f.index = index;
    f.timestamp = index / 30.0;
    f.rgb = rgb;
    f.depth = depth;
    return f;
}

}  // namespace articulate::test
