#pragma once
// Judging push proposals against per-point object labels (the mOSD evaluation): a proposal is
// good when the labels near its contact point include two different objects (a push there
// separates them), or when it sits in a concavity of one object's own outline.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "articulate/interaction/organized_cloud.hpp"
#include "articulate/interaction/push_proposals.hpp"
#include "articulate/interaction/top_view.hpp"

namespace articulate::interaction {

/// mOSD labels: 0 no depth, 1-9 table, 20-29 first object, 30-39 second, ... -> object id
/// label / 10 (>= 2), or 0 for table and no depth.
inline int mosd_object_id(uint32_t label) { return label >= 20 ? static_cast<int>(label / 10) : 0; }

struct ProposalEvaluationConfig {
    /// "Near" the contact: distance in the table plane [m] (the pusher is a vertical finger,
    /// so what it touches is whatever lies within this radius around it, at any height).
    double label_radius = 0.03;
    double concavity_radius = 0.02;     ///< [m] disc of the outline concavity test
    double concavity_threshold = 0.6;   ///< share of the disc inside the object's own outline
    double closing_radius = 0.006;      ///< [m] the same closing as the top view's
    std::function<int(uint32_t)> object_id = mosd_object_id;
};

struct ProposalVerdict {
    bool good = false;
    bool two_objects = false;      ///< labels of >= 2 objects within label_radius
    bool concave_outline = false;  ///< in a concavity of the nearest object's own outline
    int num_objects_near = 0;
};

/// cloud must have labels. view: the top view the proposals were made in.
std::vector<ProposalVerdict> evaluate_proposals(const OrganizedCloud& cloud, const TopView& view,
                                                const std::vector<PushProposal>& proposals,
                                                const ProposalEvaluationConfig& config);

}  // namespace articulate::interaction
