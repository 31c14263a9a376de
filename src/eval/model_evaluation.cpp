#include "articulate/eval/model_evaluation.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "articulate/eval/adjusted_rand.hpp"

namespace articulate::eval {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool has_axis(JointType t) { return t == JointType::Revolute || t == JointType::Prismatic; }

std::vector<int> ids_of(const KinematicModel& m) {
    std::vector<int> ids;
    for (const Body& b : m.bodies) ids.push_back(b.id);
    return ids;
}

BodyMatch match(const KinematicModel& estimate, const KinematicModel& truth,
                const EvalConfig& config, const SegmentationEvidence* ev) {
    if (ev && !ev->true_features.empty()) {
        return match_bodies_by_overlap(ev->feature_overlap, ev->true_features,
                                       ev->estimated_features, ids_of(truth), ids_of(estimate),
                                       config.matching);
    }
    return match_bodies_by_trajectory(estimate, truth, config.matching,
                                      ev ? ev->true_centroids : std::map<int, Eigen::Vector3d>{});
}

Eigen::Vector3d centroid_of(const KinematicModel& truth, int id, const SegmentationEvidence* ev) {
    if (ev) {
        if (auto it = ev->true_centroids.find(id); it != ev->true_centroids.end())
            return it->second;
    }
    const Body* b = truth.body(id);
    if (b && b->trajectory.num_frames() > 0) return b->trajectory.T_camera_body[0].translation();
    return Eigen::Vector3d::Zero();
}

// Scores one true joint against the estimated joint between the matched bodies, if any.
JointScore score_joint(const Joint& tj, const KinematicModel& estimate, const KinematicModel& truth,
                       const BodyMatch& m, const SegmentationEvidence* ev,
                       std::vector<bool>& est_used) {
    JointScore s;
    s.true_parent = tj.parent;
    s.true_child = tj.child;
    s.true_type = tj.type;
    const auto p = m.true_to_estimated.find(tj.parent), c = m.true_to_estimated.find(tj.child);
    if (p == m.true_to_estimated.end() || c == m.true_to_estimated.end()) return s;
    for (size_t k = 0; k < estimate.joints.size(); ++k) {
        const Joint& ej = estimate.joints[k];
        const bool forward = ej.parent == p->second && ej.child == c->second;
        const bool backward = ej.parent == c->second && ej.child == p->second;
        if (est_used[k] || !(forward || backward)) continue;
        est_used[k] = true;
        s.estimated_index = static_cast<int>(k);
        s.estimated_type = ej.type;
        s.reversed = backward;
        s.type_correct = ej.type == tj.type;
        if (s.type_correct && has_axis(tj.type)) {
            s.axis_angle_deg = axis_angle_error_deg(ej.axis, tj.axis);
            // The parent moves by the inverse motion about the same axis: negate the values.
            std::vector<double> values = ej.values;
            if (backward)
                for (double& v : values) v = -v;
            s.value = joint_value_error(values, ej.axis, tj.values, tj.axis, tj.type);
        }
        if (s.type_correct && tj.type == JointType::Revolute) {
            s.axis_position_m = axis_position_error(ej.origin, ej.axis, tj.origin, tj.axis,
                                                    centroid_of(truth, tj.child, ev));
            s.axis_std_deg = ej.axis_std * 180.0 / std::numbers::pi;
            s.axis_position_std_m = ej.origin_std;
        }
        break;
    }
    return s;
}

double mean_of(const std::vector<double>& xs) {
    double sum = 0.0;
    int n = 0;
    for (const double x : xs)
        if (std::isfinite(x)) {
            sum += x;
            ++n;
        }
    return n > 0 ? sum / n : kNaN;
}

nlohmann::json number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

}  // namespace

JointScore::JointScore()
    : axis_angle_deg(kNaN), axis_position_m(kNaN), axis_std_deg(kNaN), axis_position_std_m(kNaN) {
    value.rmse = kNaN;
}
BodyScore::BodyScore() : match_score(kNaN) {}

ModelEvaluation evaluate_model(const KinematicModel& estimate, const KinematicModel& truth,
                               const EvalConfig& config, const SegmentationEvidence* evidence) {
    ModelEvaluation out;
    out.match = match(estimate, truth, config, evidence);
    for (const Body& tb : truth.bodies) {
        BodyScore b;
        b.true_id = tb.id;
        if (auto it = out.match.true_to_estimated.find(tb.id);
            it != out.match.true_to_estimated.end()) {
            b.estimated_id = it->second;
            b.match_score = out.match.score[tb.id];
        }
        if (evidence && evidence->mask_frames > 0 && tb.id >= 1) {
            MaskScore ms;
            const auto total = evidence->true_pixels.find(tb.id);
            const int64_t actual = total == evidence->true_pixels.end() ? 0 : total->second;
            int64_t tp = 0, predicted = 0;
            if (b.estimated_id >= 1) {
                const auto o = evidence->pixel_overlap.find({tb.id, b.estimated_id});
                tp = o == evidence->pixel_overlap.end() ? 0 : o->second;
                const auto e = evidence->estimated_pixels.find(b.estimated_id);
                predicted = e == evidence->estimated_pixels.end() ? 0 : e->second;
            }
            ms.true_positive = tp;
            ms.false_positive = predicted - tp;
            ms.false_negative = actual - tp;
            b.mask = ms;
        }
        out.bodies.push_back(b);
    }
    std::vector<bool> est_used(estimate.joints.size(), false);
    for (const Joint& tj : truth.joints) {
        JointScore s = score_joint(tj, estimate, truth, out.match, evidence, est_used);
        if (s.estimated_type) {
            out.confusion.add(s.true_type, *s.estimated_type);
        } else {
            out.confusion.add_missing(s.true_type);
        }
        out.joints.push_back(s);
    }
    for (size_t k = 0; k < est_used.size(); ++k)
        if (!est_used[k]) out.unmatched_estimated_joints.push_back(static_cast<int>(k));
    if (evidence && !evidence->true_labels.empty())
        out.adjusted_rand = adjusted_rand_index(evidence->true_labels, evidence->estimated_labels);
    return out;
}

double ModelEvaluation::mean_axis_angle_deg() const {
    std::vector<double> xs;
    for (const JointScore& j : joints) xs.push_back(j.axis_angle_deg);
    return mean_of(xs);
}

double ModelEvaluation::mean_axis_position_m() const {
    std::vector<double> xs;
    for (const JointScore& j : joints) xs.push_back(j.axis_position_m);
    return mean_of(xs);
}

double ModelEvaluation::mean_value_rmse_deg() const {
    std::vector<double> xs;
    for (const JointScore& j : joints)
        if (j.true_type == JointType::Revolute) xs.push_back(j.value.rmse);
    return mean_of(xs);
}

double ModelEvaluation::mean_value_rmse_mm() const {
    std::vector<double> xs;
    for (const JointScore& j : joints)
        if (j.true_type == JointType::Prismatic) xs.push_back(j.value.rmse);
    return mean_of(xs);
}

double ModelEvaluation::mean_f05() const {
    std::vector<double> xs;
    for (const BodyScore& b : bodies)
        if (b.mask) xs.push_back(b.mask->f05());
    return mean_of(xs);
}

nlohmann::json to_json(const ModelEvaluation& e) {
    nlohmann::json j;
    j["matching"] = e.match.method;
    j["bodies"] = nlohmann::json::array();
    for (const BodyScore& b : e.bodies) {
        nlohmann::json jb{{"true_id", b.true_id},
                          {"estimated_id",
                           b.estimated_id >= 0 ? nlohmann::json(b.estimated_id) : nlohmann::json()},
                          {"match_score", number(b.match_score)}};
        if (b.mask) {
            jb["pixels"] = {{"true_positive", b.mask->true_positive},
                            {"false_positive", b.mask->false_positive},
                            {"false_negative", b.mask->false_negative},
                            {"precision", b.mask->precision()},
                            {"recall", b.mask->recall()},
                            {"f05", b.mask->f05()}};
        }
        j["bodies"].push_back(jb);
    }
    j["joints"] = nlohmann::json::array();
    for (const JointScore& s : e.joints) {
        nlohmann::json js{
            {"parent", s.true_parent},
            {"child", s.true_child},
            {"true_type", std::string(to_string(s.true_type))},
            {"estimated_index",
             s.estimated_index >= 0 ? nlohmann::json(s.estimated_index) : nlohmann::json()},
            {"estimated_type", s.estimated_type
                                   ? nlohmann::json(std::string(to_string(*s.estimated_type)))
                                   : nlohmann::json()},
            {"reversed", s.reversed},
            {"type_correct", s.type_correct},
            {"axis_angle_error_deg", number(s.axis_angle_deg)},
            {"axis_position_error_m", number(s.axis_position_m)},
            {"axis_std_deg", number(s.axis_std_deg)},
            {"axis_position_std_m", number(s.axis_position_std_m)},
            {"value_rmse", number(s.value.rmse)},
            {"value_unit", s.true_type == JointType::Revolute ? "deg" : "mm"},
            {"value_frames", s.value.frames},
            {"value_first_frame", s.value.first_frame}};
        j["joints"].push_back(js);
    }
    j["unmatched_true_bodies"] = e.match.unmatched_true;
    j["unmatched_estimated_bodies"] = e.match.unmatched_estimated;
    j["unmatched_estimated_joints"] = e.unmatched_estimated_joints;
    nlohmann::json confusion = nlohmann::json::object();
    for (const JointType t : kJointTypes) {
        nlohmann::json row = nlohmann::json::object();
        for (const JointType u : kJointTypes)
            row[std::string(to_string(u))] = e.confusion.count(t, static_cast<int>(u));
        row["missing"] = e.confusion.count(t, TypeConfusion::kMissing);
        confusion[std::string(to_string(t))] = row;
    }
    j["type_confusion"] = confusion;
    j["summary"] = {
        {"joint_type_accuracy", number(e.confusion.accuracy())},
        {"true_joints", e.confusion.total()},
        {"correct_types", e.confusion.correct()},
        {"mean_axis_angle_error_deg", number(e.mean_axis_angle_deg())},
        {"mean_axis_position_error_m", number(e.mean_axis_position_m())},
        {"mean_value_rmse_deg", number(e.mean_value_rmse_deg())},
        {"mean_value_rmse_mm", number(e.mean_value_rmse_mm())},
        {"adjusted_rand_index", e.adjusted_rand ? number(*e.adjusted_rand) : nlohmann::json()},
        {"mean_f05", number(e.mean_f05())}};
    return j;
}

std::string to_text(const ModelEvaluation& e) {
    std::ostringstream os;
    os.setf(std::ios::fixed);
    os.precision(3);
    os << "body matching: " << e.match.method << "\n";
    for (const BodyScore& b : e.bodies) {
        os << "  true body " << b.true_id << " -> ";
        if (b.estimated_id >= 0) {
            os << "estimated body " << b.estimated_id;
        } else {
            os << "unmatched";
        }
        if (b.mask) {
            os << "  pixels P " << b.mask->precision() << " R " << b.mask->recall() << " F0.5 "
               << b.mask->f05();
        }
        os << "\n";
    }
    for (const int id : e.match.unmatched_estimated) os << "  extra estimated body " << id << "\n";
    for (const JointScore& s : e.joints) {
        os << "  joint " << s.true_parent << "-" << s.true_child << " " << to_string(s.true_type)
           << ": ";
        if (!s.estimated_type) {
            os << "missing\n";
            continue;
        }
        os << "estimated " << to_string(*s.estimated_type) << (s.reversed ? " (reversed)" : "");
        if (std::isfinite(s.axis_angle_deg)) os << ", axis angle " << s.axis_angle_deg << " deg";
        if (std::isfinite(s.axis_position_m))
            os << ", axis position " << s.axis_position_m * 1000.0 << " mm";
        if (std::isfinite(s.axis_std_deg) && std::isfinite(s.axis_position_std_m))
            os << " (the estimate's spread: " << s.axis_std_deg << " deg, "
               << s.axis_position_std_m * 1000.0 << " mm)";
        if (std::isfinite(s.value.rmse))
            os << ", value RMSE " << s.value.rmse
               << (s.true_type == JointType::Revolute ? " deg" : " mm");
        os << "\n";
    }
    for (const int k : e.unmatched_estimated_joints) os << "  extra estimated joint " << k << "\n";
    os << "joint type accuracy: " << e.confusion.correct() << "/" << e.confusion.total() << "\n";
    if (e.adjusted_rand) os << "adjusted Rand index: " << *e.adjusted_rand << "\n";
    os << e.confusion.to_markdown();
    return os.str();
}

}  // namespace articulate::eval
