#include "articulate/eval/body_matching.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "articulate/core/se3.hpp"
#include "articulate/eval/assignment.hpp"

namespace articulate::eval {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool valid_at(const RigidTrajectory& tr, int t) {
    return t < tr.num_frames() && (tr.valid.size() <= static_cast<size_t>(t) || tr.valid[t]);
}

// D(t) of the header: the body's displacement since frame 0, in the camera frame of frame 0,
// with the camera's own motion (seen as motion of the static body) removed.
std::optional<Pose> displacement(const KinematicModel& model, int body_id, int t) {
    const Body* body = model.body(body_id);
    const Body* fixed = model.body(0);
    if (!body || !valid_at(body->trajectory, t) || !valid_at(body->trajectory, 0)) return {};
    Pose W = Pose::Identity();
    if (fixed && fixed->trajectory.num_frames() > t && valid_at(fixed->trajectory, 0)) {
        if (!valid_at(fixed->trajectory, t)) return {};
        W = fixed->trajectory.T_camera_body[0] * inverse(fixed->trajectory.T_camera_body[t]);
    }
    return W * body->trajectory.T_camera_body[t] * inverse(body->trajectory.T_camera_body[0]);
}

std::vector<int> body_ids(const KinematicModel& model) {
    std::vector<int> ids;
    for (const Body& b : model.bodies) ids.push_back(b.id);
    return ids;
}

// Assignment on the moving bodies; the static bodies are matched to each other first.
BodyMatch assign(const std::vector<int>& true_ids, const std::vector<int>& est_ids,
                 const Eigen::MatrixXd& cost, const std::vector<std::vector<bool>>& allowed,
                 const std::string& method, bool score_is_negated) {
    BodyMatch m;
    m.method = method;
    const std::vector<int> col = min_cost_assignment(cost);
    std::vector<bool> est_used(est_ids.size(), false);
    for (size_t i = 0; i < true_ids.size(); ++i) {
        const int j = col[i];
        if (j >= 0 && allowed[i][static_cast<size_t>(j)]) {
            m.true_to_estimated[true_ids[i]] = est_ids[static_cast<size_t>(j)];
            m.score[true_ids[i]] = score_is_negated ? -cost(i, j) : cost(i, j);
            est_used[static_cast<size_t>(j)] = true;
        } else {
            m.unmatched_true.push_back(true_ids[i]);
        }
    }
    for (size_t j = 0; j < est_ids.size(); ++j)
        if (!est_used[j]) m.unmatched_estimated.push_back(est_ids[j]);
    return m;
}

// Splits ids into the static body 0 (matched by definition) and the moving ones.
std::vector<int> moving(const std::vector<int>& ids) {
    std::vector<int> out;
    for (const int id : ids)
        if (id != 0) out.push_back(id);
    return out;
}

bool has(const std::vector<int>& ids, int id) {
    return std::find(ids.begin(), ids.end(), id) != ids.end();
}

BodyMatch with_static(BodyMatch m, const std::vector<int>& true_ids,
                      const std::vector<int>& est_ids, double static_score) {
    if (has(true_ids, 0) && has(est_ids, 0)) {
        m.true_to_estimated[0] = 0;
        m.score[0] = static_score;
    } else if (has(true_ids, 0)) {
        m.unmatched_true.insert(m.unmatched_true.begin(), 0);
    } else if (has(est_ids, 0)) {
        m.unmatched_estimated.insert(m.unmatched_estimated.begin(), 0);
    }
    return m;
}

}  // namespace

bool BodyMatchConfig::is_valid(std::string* why) const {
    auto fail = [why](const char* msg) {
        if (why) *why = msg;
        return false;
    };
    if (!(max_trajectory_error > 0.0)) return fail("max_trajectory_error must be > 0");
    if (!(rotation_length >= 0.0)) return fail("rotation_length must be >= 0");
    if (!(min_overlap >= 0.0 && min_overlap <= 1.0)) return fail("min_overlap must be in [0, 1]");
    return true;
}

double trajectory_error(const KinematicModel& estimate, int estimated_id,
                        const KinematicModel& truth, int true_id, const Eigen::Vector3d& centroid,
                        double rotation_length) {
    const int n = std::min(estimate.num_frames(), truth.num_frames());
    double sum = 0.0;
    int count = 0;
    for (int t = 0; t < n; ++t) {
        const auto De = displacement(estimate, estimated_id, t);
        const auto Dt = displacement(truth, true_id, t);
        if (!De || !Dt) continue;
        const double dp = ((*De) * centroid - (*Dt) * centroid).norm();
        const double dr = rotation_angle(De->linear() * Dt->linear().transpose());
        sum += dp * dp + rotation_length * rotation_length * dr * dr;
        ++count;
    }
    return count > 0 ? std::sqrt(sum / count) : kNaN;
}

BodyMatch match_bodies_by_trajectory(const KinematicModel& estimate, const KinematicModel& truth,
                                     const BodyMatchConfig& config,
                                     const std::map<int, Eigen::Vector3d>& centroids) {
    const std::vector<int> all_true = body_ids(truth), all_est = body_ids(estimate);
    const std::vector<int> true_ids = moving(all_true), est_ids = moving(all_est);
    const double big = 1e6;
    Eigen::MatrixXd cost = Eigen::MatrixXd::Constant(static_cast<int>(true_ids.size()),
                                                     static_cast<int>(est_ids.size()), big);
    std::vector<std::vector<bool>> allowed(true_ids.size(),
                                           std::vector<bool>(est_ids.size(), false));
    for (size_t i = 0; i < true_ids.size(); ++i) {
        Eigen::Vector3d c = Eigen::Vector3d::Zero();
        if (auto it = centroids.find(true_ids[i]); it != centroids.end()) {
            c = it->second;
        } else if (const Body* b = truth.body(true_ids[i]); b && b->trajectory.num_frames() > 0) {
            c = b->trajectory.T_camera_body[0].translation();
        }
        for (size_t j = 0; j < est_ids.size(); ++j) {
            const double e = trajectory_error(estimate, est_ids[j], truth, true_ids[i], c,
                                              config.rotation_length);
            if (std::isfinite(e)) {
                cost(static_cast<int>(i), static_cast<int>(j)) = e;
                allowed[i][j] = e <= config.max_trajectory_error;
            }
        }
    }
    BodyMatch m = assign(true_ids, est_ids, cost, allowed, "trajectory", false);
    return with_static(std::move(m), all_true, all_est, 0.0);
}

BodyMatch match_bodies_by_overlap(const std::map<std::pair<int, int>, int64_t>& overlap,
                                  const std::map<int, int64_t>& true_sizes,
                                  const std::map<int, int64_t>& estimated_sizes,
                                  const std::vector<int>& all_true, const std::vector<int>& all_est,
                                  const BodyMatchConfig& config) {
    const std::vector<int> true_ids = moving(all_true), est_ids = moving(all_est);
    Eigen::MatrixXd cost =
        Eigen::MatrixXd::Zero(static_cast<int>(true_ids.size()), static_cast<int>(est_ids.size()));
    std::vector<std::vector<bool>> allowed(true_ids.size(),
                                           std::vector<bool>(est_ids.size(), false));
    auto size_of = [](const std::map<int, int64_t>& sizes, int id) {
        const auto it = sizes.find(id);
        return it == sizes.end() ? int64_t{0} : it->second;
    };
    for (size_t i = 0; i < true_ids.size(); ++i) {
        for (size_t j = 0; j < est_ids.size(); ++j) {
            const auto it = overlap.find({true_ids[i], est_ids[j]});
            const int64_t shared = it == overlap.end() ? 0 : it->second;
            const int64_t uni =
                size_of(true_sizes, true_ids[i]) + size_of(estimated_sizes, est_ids[j]) - shared;
            const double jaccard = uni > 0 ? static_cast<double>(shared) / uni : 0.0;
            cost(static_cast<int>(i), static_cast<int>(j)) = -jaccard;
            allowed[i][j] = shared > 0 && jaccard >= config.min_overlap;
        }
    }
    BodyMatch m = assign(true_ids, est_ids, cost, allowed, "overlap", true);
    return with_static(std::move(m), all_true, all_est, kNaN);
}

}  // namespace articulate::eval
