#pragma once
// One RGB-D (or RGB) frame as every stage sees it. Images are OpenCV matrices: OpenCV is the
// project's image container, as Eigen is its maths library; no file or screen code is involved.
#include <opencv2/core.hpp>

namespace articulate {

struct RgbdFrame {
    int index = 0;           ///< position in the sequence, from 0
    double timestamp = 0.0;  ///< [s]
    cv::Mat rgb;             ///< CV_8UC3, BGR (OpenCV order)
    cv::Mat depth;           ///< CV_32FC1 [m]; 0 or NaN = no measurement; empty for RGB-only

    bool has_depth() const { return !depth.empty(); }
};

}  // namespace articulate
