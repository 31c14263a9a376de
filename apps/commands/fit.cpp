// `articulate fit LOG... [--json FILE]`: the joint estimator (kinematics::fit_joint) on
// trajectory logs alone: 3 columns are one point's path against a static base, 7 columns the
// handle's full pose (its orientation then gives the revolute axis direction).
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "articulate/core/error.hpp"
#include "articulate/io/model_io.hpp"
#include "articulate/io/trajectory_log.hpp"
#include "articulate/kinematics/joint_fit.hpp"
#include "commands/commands.hpp"

namespace articulate::cli {

namespace {

using json = nlohmann::ordered_json;

kinematics::JointFitConfig config_of(const FitOptions& options) {
    kinematics::JointFitConfig c;
    if (options.noise) {
        // One noise level sets the related thresholds: inliers within 3 sigma, keyframes 1 sigma.
        c.noise_sigma = *options.noise;
        c.inlier_threshold = 3.0 * *options.noise;
        c.keyframe_motion = *options.noise;
    }
    if (std::string why; !c.is_valid(&why)) throw InputError("--noise", why);
    return c;
}

kinematics::JointFitResult fit_log(const std::string& file, const io::TrajectoryLog& log,
                                   const kinematics::JointFitConfig& config) {
    kinematics::JointFitResult r;
    if (log.columns == 7) {
        RigidTrajectory poses;
        for (const Pose& T : log.poses) poses.push_back(T);
        r = kinematics::fit_joint({log.positions}, poses, config);
    } else {
        r = kinematics::fit_joint({log.positions}, config);
    }
    if (!r.ok) throw InputError(file, r.message);
    return r;
}

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json to_json(const std::string& file, const io::TrajectoryLog& log,
             const kinematics::JointFitResult& r) {
    json p = json::object();
    for (JointType t : kJointTypes) p[std::string(to_string(t))] = r.probabilities[t];
    return {{"file", file},
            {"type", std::string(to_string(r.type))},
            {"axis", vec(r.axis)},
            {"origin", vec(r.origin)},
            {"radius", r.radius},
            {"travel", r.travel},
            {"confidence", r.confidence},
            {"probabilities", p},
            {"columns", log.columns},
            {"poses", log.positions.size()}};
}

void print_row(const std::string& file, const kinematics::JointFitResult& r) {
    char line[256];
    const bool rev = r.type == JointType::Revolute, pri = r.type == JointType::Prismatic;
    std::snprintf(line, sizeof line, "%-13s %5.3f  %7.3f %7.3f %7.3f  %7.3f %7.3f %7.3f  %9s %9s  ",
                  std::string(to_string(r.type)).c_str(), r.confidence, r.axis.x(), r.axis.y(),
                  r.axis.z(), r.origin.x(), r.origin.y(), r.origin.z(),
                  rev ? std::to_string(r.radius).substr(0, 6).c_str() : "-",
                  rev || pri ? std::to_string(r.travel).substr(0, 6).c_str() : "-");
    std::cout << line << file << "\n";
}

}  // namespace

int run_fit(const FitOptions& options) {
    if (options.logs.empty()) throw InputError("", "fit needs at least one trajectory log");
    const kinematics::JointFitConfig config = config_of(options);
    // Read and validate every file first: a bad file stops the command before any output.
    std::vector<io::TrajectoryLog> logs;
    for (const std::string& file : options.logs) logs.push_back(io::read_trajectory_log(file));
    std::vector<kinematics::JointFitResult> fits;
    for (size_t i = 0; i < logs.size(); ++i)
        fits.push_back(fit_log(options.logs[i], logs[i], config));

    std::cout << "type          conf      axis x  axis y  axis z   orig x  orig y  orig z  "
                 "radius[m] travel[m]  file\n";
    json all = json::array();
    for (size_t i = 0; i < logs.size(); ++i) {
        print_row(options.logs[i], fits[i]);
        all.push_back(to_json(options.logs[i], logs[i], fits[i]));
    }
    if (!options.json_out.empty()) io::write_text_file_atomic(options.json_out, all.dump(1) + "\n");
    return 0;
}

}  // namespace articulate::cli
