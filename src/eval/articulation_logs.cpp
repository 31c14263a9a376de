#include "articulate/eval/articulation_logs.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "articulate/core/error.hpp"
#include "articulate/eval/joint_metrics.hpp"
#include "articulate/io/trajectory_log.hpp"

namespace articulate::eval {

namespace fs = std::filesystem;

namespace {

LogResult fit_log(const LogCase& c, const kinematics::JointFitConfig& config) {
    LogResult r;
    r.log = c;
    try {
        const io::TrajectoryLog log = io::read_trajectory_log(c.file);
        r.frames = static_cast<int>(log.positions.size());
        const auto start = std::chrono::steady_clock::now();
        // The logged point is the child feature; the log's frame is the parent (static base).
        const std::vector<std::vector<Eigen::Vector3d>> trajectories{log.positions};
        kinematics::JointFitResult fit;
        if (log.columns == 7) {
            RigidTrajectory poses;
            for (const Pose& T : log.poses) poses.push_back(T);
            fit = kinematics::fit_joint(trajectories, poses, config);
        } else {
            fit = kinematics::fit_joint(trajectories, config);
        }
        r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        r.ok = fit.ok;
        r.message = fit.message;
        r.estimate = fit.type;
        r.axis = fit.axis;
        r.radius = fit.radius;
        r.confidence = fit.confidence;
    } catch (const InputError& e) {
        r.ok = false;
        r.message = e.what();
    }
    return r;
}

MechanismSummary summarise(const std::string& mechanism, const std::vector<const LogResult*>& rs) {
    MechanismSummary s;
    s.mechanism = mechanism;
    s.truth = rs.front()->log.truth;
    std::vector<Eigen::Vector3d> axes;
    std::vector<double> radii;
    for (const LogResult* r : rs) {
        ++s.trials;
        if (!r->ok || r->estimate != r->log.truth) continue;
        ++s.correct;
        axes.push_back(r->axis);
        if (r->estimate == JointType::Revolute) radii.push_back(r->radius);
    }
    s.axis_spread_deg = axes.size() >= 2 ? axis_spread_deg(axes) : std::nan("");
    if (!radii.empty()) {
        double sum = 0, sq = 0;
        for (const double x : radii) sum += x;
        s.radius_mean = sum / static_cast<double>(radii.size());
        for (const double x : radii) sq += (x - s.radius_mean) * (x - s.radius_mean);
        s.radius_std = radii.size() >= 2 ? std::sqrt(sq / static_cast<double>(radii.size() - 1))
                                         : std::nan("");
    } else {
        s.radius_mean = s.radius_std = std::nan("");
    }
    return s;
}

}  // namespace

std::vector<LogCase> read_log_labels(const fs::path& labels_csv) {
    std::ifstream is(labels_csv);
    if (!is) throw InputError(labels_csv.string(), "cannot open");
    std::string line;
    if (!std::getline(is, line) || line.rfind("file,joint_type,mechanism", 0) != 0)
        throw InputError(labels_csv.string(), "missing header 'file,joint_type,mechanism'");
    std::vector<LogCase> cases;
    for (int n = 2; std::getline(is, line); ++n) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty()) continue;
        std::vector<std::string> cells;
        std::string cell;
        std::istringstream ls(line);
        while (std::getline(ls, cell, ',')) cells.push_back(cell);
        const std::string where = labels_csv.string() + ":" + std::to_string(n);
        if (cells.size() != 3) throw InputError(where, "expected 3 columns");
        const auto type = joint_type_from_string(cells[1]);
        if (!type) throw InputError(where, "unknown joint type '" + cells[1] + "'");
        cases.push_back({labels_csv.parent_path() / cells[0], cells[0], *type, cells[2]});
    }
    return cases;
}

double axis_spread_deg(const std::vector<Eigen::Vector3d>& axes) {
    if (axes.empty()) return std::nan("");
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    const Eigen::Vector3d first = axes.front().normalized();
    for (const Eigen::Vector3d& a : axes) {
        const Eigen::Vector3d u = a.normalized();
        mean += u.dot(first) < 0 ? -u : u;
    }
    double sq = 0;
    for (const Eigen::Vector3d& a : axes) {
        const double e = axis_angle_error_deg(a, mean);
        sq += e * e;
    }
    return std::sqrt(sq / static_cast<double>(axes.size()));
}

LogsEvaluation evaluate_articulation_logs(const fs::path& folder,
                                          const kinematics::JointFitConfig& config,
                                          const ProgressCallback& progress) {
    const std::vector<LogCase> cases = read_log_labels(folder / "labels.csv");
    LogsEvaluation out;
    std::map<std::string, std::vector<size_t>> by_mechanism;
    std::vector<std::string> order;
    for (size_t k = 0; k < cases.size(); ++k) {
        out.results.push_back(fit_log(cases[k], config));
        const LogResult& r = out.results.back();
        if (r.ok) {
            out.confusion.add(r.log.truth, r.estimate);
        } else {
            out.confusion.add_missing(r.log.truth);
            ++out.failures;
        }
        if (by_mechanism[r.log.mechanism].empty()) order.push_back(r.log.mechanism);
        by_mechanism[r.log.mechanism].push_back(k);
        if (progress)
            progress("articulation logs", static_cast<int>(k + 1), static_cast<int>(cases.size()));
    }
    for (const std::string& m : order) {
        std::vector<const LogResult*> rs;
        for (const size_t k : by_mechanism[m]) rs.push_back(&out.results[k]);
        out.mechanisms.push_back(summarise(m, rs));
    }
    return out;
}

}  // namespace articulate::eval
