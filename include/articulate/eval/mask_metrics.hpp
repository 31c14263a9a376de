#pragma once
// Per-body pixel precision, recall and F0.5 of a segmentation mask against the true mask.
// F0.5 weighs precision twice as much as recall: a mask that spills onto a neighbour is worse
// for grasping or pushing than one that misses part of its own body.
#include <cstdint>
#include <opencv2/core.hpp>

namespace articulate::eval {

struct MaskScore {
    int64_t true_positive = 0;   ///< [px]
    int64_t false_positive = 0;  ///< [px]
    int64_t false_negative = 0;  ///< [px]
    double precision() const;    ///< TP / (TP + FP); 0 when nothing was predicted
    double recall() const;       ///< TP / (TP + FN); 0 when the true mask is empty
    double f05() const;          ///< f_beta(precision, recall, 0.5)
    MaskScore& operator+=(const MaskScore& other);
};

/// (1 + b^2) P R / (b^2 P + R); 0 when P = R = 0.
double f_beta(double precision, double recall, double beta);

/// Counts over two masks of the same size (CV_8UC1, nonzero = inside).
MaskScore score_mask(const cv::Mat& estimated, const cv::Mat& truth);

}  // namespace articulate::eval
