#include "articulate/eval/mask_metrics.hpp"

#include <opencv2/core.hpp>

#include "articulate/core/error.hpp"

namespace articulate::eval {

double MaskScore::precision() const {
    const int64_t predicted = true_positive + false_positive;
    return predicted > 0 ? static_cast<double>(true_positive) / static_cast<double>(predicted)
                         : 0.0;
}

double MaskScore::recall() const {
    const int64_t actual = true_positive + false_negative;
    return actual > 0 ? static_cast<double>(true_positive) / static_cast<double>(actual) : 0.0;
}

double MaskScore::f05() const { return f_beta(precision(), recall(), 0.5); }

MaskScore& MaskScore::operator+=(const MaskScore& other) {
    true_positive += other.true_positive;
    false_positive += other.false_positive;
    false_negative += other.false_negative;
    return *this;
}

double f_beta(double precision, double recall, double beta) {
    const double b2 = beta * beta;
    const double denominator = b2 * precision + recall;
    return denominator > 0.0 ? (1.0 + b2) * precision * recall / denominator : 0.0;
}

MaskScore score_mask(const cv::Mat& estimated, const cv::Mat& truth) {
    if (estimated.size() != truth.size() || estimated.type() != CV_8UC1 ||
        truth.type() != CV_8UC1) {
        throw std::invalid_argument("score_mask: masks must be CV_8UC1 of the same size");
    }
    MaskScore s;
    for (int r = 0; r < truth.rows; ++r) {
        const uchar* e = estimated.ptr<uchar>(r);
        const uchar* t = truth.ptr<uchar>(r);
        for (int c = 0; c < truth.cols; ++c) {
            const bool in_e = e[c] != 0, in_t = t[c] != 0;
            s.true_positive += in_e && in_t;
            s.false_positive += in_e && !in_t;
            s.false_negative += !in_e && in_t;
        }
    }
    return s;
}

}  // namespace articulate::eval
