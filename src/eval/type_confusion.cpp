#include "articulate/eval/type_confusion.hpp"

#include <limits>
#include <sstream>

namespace articulate::eval {

namespace {
size_t row(JointType t) { return static_cast<size_t>(t); }
}  // namespace

void TypeConfusion::add(JointType truth, JointType estimate) {
    ++counts_[row(truth)][static_cast<size_t>(estimate)];
}

void TypeConfusion::add_missing(JointType truth) { ++counts_[row(truth)][kMissing]; }

TypeConfusion& TypeConfusion::operator+=(const TypeConfusion& other) {
    for (size_t i = 0; i < counts_.size(); ++i)
        for (size_t j = 0; j < counts_[i].size(); ++j) counts_[i][j] += other.counts_[i][j];
    return *this;
}

int TypeConfusion::count(JointType truth, int estimate_column) const {
    return counts_[row(truth)][static_cast<size_t>(estimate_column)];
}

int TypeConfusion::total() const {
    int n = 0;
    for (const auto& r : counts_)
        for (const int c : r) n += c;
    return n;
}

int TypeConfusion::correct() const {
    int n = 0;
    for (size_t i = 0; i < counts_.size(); ++i) n += counts_[i][i];
    return n;
}

double TypeConfusion::accuracy() const {
    const int n = total();
    return n > 0 ? static_cast<double>(correct()) / n : std::numeric_limits<double>::quiet_NaN();
}

std::string TypeConfusion::to_markdown() const {
    std::ostringstream os;
    os << "| true \\ estimated |";
    for (const JointType t : kJointTypes) os << " " << to_string(t) << " |";
    os << " missing |\n|---|";
    for (int j = 0; j < 5; ++j) os << "---|";
    os << "\n";
    for (const JointType t : kJointTypes) {
        os << "| " << to_string(t) << " |";
        for (int j = 0; j < 5; ++j) os << " " << counts_[row(t)][static_cast<size_t>(j)] << " |";
        os << "\n";
    }
    return os.str();
}

}  // namespace articulate::eval
