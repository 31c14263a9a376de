#pragma once
// Joint type accuracy with a confusion table: rows are true types, columns estimated types
// plus "missing" (a true joint with no matched estimated joint, which counts as wrong).
#include <array>
#include <string>

#include "articulate/core/kinematic_model.hpp"

namespace articulate::eval {

class TypeConfusion {
public:
    static constexpr int kMissing = 4;  ///< column of true joints left unmatched

    void add(JointType truth, JointType estimate);
    void add_missing(JointType truth);
    TypeConfusion& operator+=(const TypeConfusion& other);

    int count(JointType truth, int estimate_column) const;
    int total() const;
    int correct() const;
    /// Share of true joints whose estimated type matches; NaN when there is no true joint.
    double accuracy() const;
    /// Markdown table, true types as rows.
    std::string to_markdown() const;

private:
    std::array<std::array<int, 5>, 4> counts_{};
};

}  // namespace articulate::eval
