// `articulate run`: the Katz 2013 pipeline on a sequence, writing model.json, model.urdf,
// joint_states.csv and overlay images into the output folder.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <numbers>
#include <sstream>

#include "articulate/core/error.hpp"
#include "articulate/eval/tracks_csv.hpp"
#include "articulate/io/frame_source.hpp"
#include "articulate/io/model_io.hpp"
#include "articulate/pipeline/katz2013.hpp"
#include "articulate/report/overlay.hpp"
#include "commands/commands.hpp"
#include "commands/tuning.hpp"

namespace articulate::cli {

namespace fs = std::filesystem;

namespace {

pipeline::Katz2013Config make_config(const RunOptions& o) {
    pipeline::Katz2013Config c;
    if (o.tracker == "klt") {
        c.tracker = pipeline::Katz2013Config::Tracker::Klt;
    } else if (o.tracker == "sift") {
        c.tracker = pipeline::Katz2013Config::Tracker::Sift;
    } else {
        throw InputError("--tracker", "must be klt or sift, not '" + o.tracker + "'");
    }
    if (o.epsilon_motion) c.segmentation.epsilon_motion = *o.epsilon_motion;
    if (o.epsilon_reference_depth)
        c.segmentation.epsilon_reference_depth = *o.epsilon_reference_depth;
    if (o.max_features) c.klt.max_features = c.sift.klt.max_features = *o.max_features;
    if (o.detection_grid) c.klt.detection_grid = c.sift.klt.detection_grid = *o.detection_grid;
    if (o.redetect_interval) c.klt.redetect_interval = *o.redetect_interval;
    // The tracking options hold for the KLT tracker of the SIFT mode too (between keyframes).
    if (o.trim_before_loss)
        c.klt.trim_before_loss = c.sift.klt.trim_before_loss = *o.trim_before_loss;
    if (o.max_point_speed) c.klt.max_point_speed = c.sift.klt.max_point_speed = *o.max_point_speed;
    if (o.min_feature_inlier_share)
        c.motion.min_feature_inlier_share = *o.min_feature_inlier_share;
    if (o.min_joint_inlier_share) c.joint_check.min_share = *o.min_joint_inlier_share;
    if (o.max_joint_check_passes) c.max_joint_check_passes = *o.max_joint_check_passes;
    if (o.min_piece_explained_share) c.min_piece_explained_share = *o.min_piece_explained_share;
    if (o.no_free_motion_test) c.kinematics.joint.test_free_motion = false;
    if (o.keyframe_interval) c.sift.keyframe_interval = *o.keyframe_interval;
    if (o.min_cluster_size) c.segmentation.min_cluster_size = *o.min_cluster_size;
    apply_tuning(o.tuning, c);
    if (o.smoothing_half_window) c.segmentation.smoothing_half_window = *o.smoothing_half_window;
    if (o.max_violation_fraction)
        c.segmentation.max_violation_fraction = *o.max_violation_fraction;
    c.max_frames = o.max_frames;
    std::string why;
    if (!c.is_valid(&why)) throw InputError("", "invalid option: " + why);
    return c;
}

std::string vec3(const Eigen::Vector3d& v) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(4) << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
    return s.str();
}

void print_summary(const pipeline::PipelineResult& r, const kinematics::KinematicsConfig& kin,
                   std::ostream& out) {
    out << "frames: " << r.tracks.num_frames() << "\n";
    out << "features: " << r.tracks.num_features() << " tracked, " << r.segmentation.num_dropped
        << " dropped\n";
    const tracking::TrackingStats& t = r.tracking;
    out << "tracking: " << t.features_created << " features started in " << t.redetections
        << " detections, " << t.lost_forward_backward << " lost (forward-backward), "
        << t.lost_depth_jump << " lost at a depth jump (" << t.observations_trimmed
        << " observations before the losses dropped), " << t.lost_out_of_image
        << " left the image, " << t.revived << " revived, " << t.observations_without_depth
        << " observations without depth\n";
    out << "segmentation: " << r.segmentation.message;
    if (r.num_rigid_merges > 0) out << "; " << r.num_rigid_merges << " rigidly joined bodies merged";
    if (r.num_pose_outliers > 0)
        out << "; " << r.num_pose_outliers
            << " features left out as their body's motion did not explain them";
    if (r.num_moved_to_static > 0)
        out << "; " << r.num_moved_to_static
            << " features given back to the static body, which explains them as well";
    if (r.num_small_bodies_dropped > 0)
        out << "; " << r.num_small_bodies_dropped
            << (r.num_small_bodies_dropped == 1 ? " body" : " bodies")
            << " dropped with too few features left";
    if (r.num_joint_outliers > 0)
        out << "; " << r.num_joint_outliers
            << " features left out as their body's joint did not explain them";
    if (r.num_joint_checks_undone > 0)
        out << "; " << r.num_joint_checks_undone
            << (r.num_joint_checks_undone == 1 ? " joint check pass" : " joint check passes")
            << " undone (the tree changed or the joints explained the rest no better)";
    if (r.num_free_motion > 0)
        out << "; " << r.num_free_motion << (r.num_free_motion == 1 ? " body" : " bodies")
            << " moved freely rather than on a hinge (typed disconnected)";
    if (r.num_rehung > 0)
        out << "; " << r.num_rehung << " of them hung from another moving body instead";
    if (r.num_undetermined_hinges > 0)
        out << "; " << r.num_undetermined_hinges
            << (r.num_undetermined_hinges == 1 ? " hinge" : " hinges")
            << " typed disconnected, its axis undetermined by the trajectories (spread over "
            << kin.max_hinge_axis_std * 180.0 / std::numbers::pi << " deg or "
            << kin.max_hinge_origin_std * 100.0 << " cm)";
    out << "\n";
    out << "bodies: " << r.model.bodies.size() << "\n";
    for (const Body& b : r.model.bodies)
        out << "  body " << b.id << " (" << b.name << "): " << b.num_features << " features\n";
    out << "joints: " << r.model.joints.size() << "\n";
    for (const Joint& j : r.model.joints) {
        out << "  " << j.parent << " -> " << j.child << ": " << to_string(j.type);
        if (j.type == JointType::Revolute || j.type == JointType::Prismatic)
            out << " axis " << vec3(j.axis) << " origin " << vec3(j.origin);
        out << " confidence " << std::fixed << std::setprecision(3) << j.confidence;
        // The hinge's spread under the bootstrap by feature and frame: what the type's
        // confidence, which saturates, does not say.
        if (std::isfinite(j.axis_std) && std::isfinite(j.origin_std))
            out << " (axis +/- " << std::setprecision(1) << j.axis_std * 180.0 / M_PI
                << " deg, +/- " << std::setprecision(0) << j.origin_std * 1000.0 << " mm)";
        out << "\n";
    }
    if (!r.articulation_observed) out << "no articulation observed: " << r.message << "\n";
}

/// Moves every entry of `staging` into `out` (replacing what is there) and removes `staging`:
/// readers see either the old or the new version of each file, never half of one.
void publish(const fs::path& staging, const fs::path& out) {
    fs::create_directories(out);
    for (const auto& entry : fs::directory_iterator(staging)) {
        const fs::path target = out / entry.path().filename();
        if (fs::exists(target) && fs::is_directory(target)) fs::remove_all(target);
        fs::rename(entry.path(), target);
    }
    fs::remove_all(staging);
}

}  // namespace

int run_run(const RunOptions& options) {
    const pipeline::Katz2013Config config = make_config(options);
    if (options.overlay_every < 0) throw InputError("--overlay-every", "must be >= 0");
    const fs::path out = options.out;
    if (fs::exists(out) && !fs::is_directory(out))
        throw InputError(out.string(), "exists and is not a folder");

    std::unique_ptr<io::FrameSource> source =
        io::open_frame_source(options.sequence, options.topics);
    if (!source->has_depth())
        throw InputError(options.sequence, "has no depth images; `run` (Katz 2013) needs RGB-D");

    // Stages that go frame by frame print every tenth of the way; the others once at the start.
    int last_percent = -1;
    const auto progress = [&](const std::string& stage, int done, int total) {
        if (stage != "tracking" && stage != "overlays" && stage != "overlay video") {
            if (done == 0) std::cerr << stage << "...\n";
            return;
        }
        const int percent = total > 0 ? 100 * done / total : -1;
        if (total > 0 && percent / 10 == last_percent / 10 && done != total) return;
        last_percent = done == total ? -1 : percent;
        std::cerr << (stage == "tracking" ? "tracking (" + options.tracker + ")" : stage)
                  << ": frame " << done;
        if (total > 0) std::cerr << "/" << total;
        std::cerr << "\n";
    };
    pipeline::PipelineResult result = pipeline::run_katz2013(*source, config, progress);

    // Everything goes to a staging folder beside the output first.
    fs::path parent = fs::absolute(out).parent_path();
    fs::create_directories(parent);
    const fs::path staging =
        parent / ("." + fs::absolute(out).filename().string() + ".staging-" + std::to_string(getpid()));
    fs::remove_all(staging);
    fs::create_directories(staging);
    try {
        io::write_model_json(staging / "model.json", result.model);
        io::write_model_urdf(staging / "model.urdf", result.model);
        io::write_joint_states_csv(staging / "joint_states.csv", result.model, result.timestamps);
        // The features and their bodies, so that `articulate eval RUN_DIR SEQUENCE_DIR` can score
        // the segmentation against the sequence's label images.
        eval::write_tracks_csv(staging / "tracks.csv", result.tracks, result.labels);
        // The images and the video in one pass: each frame read and drawn once.
        const auto t0 = std::chrono::steady_clock::now();
        report::OverlayOutputs outputs;
        if (options.overlay_every > 0) {
            outputs.images_dir = staging / "overlay";
            outputs.every = options.overlay_every;
        }
        const double fps = report::frame_rate(result.timestamps);
        if (options.overlay_video) {
            outputs.video = staging / "overlay.mp4";
            outputs.fps = fps;
        }
        const report::OverlaysWritten written =
            report::write_overlay_outputs(*source, result.tracks, result.labels, result.model,
                                          outputs, report::OverlayConfig{}, progress);
        const int overlays = written.images, video_frames = written.video_frames;
        const double overlay_seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        publish(staging, out);
        result.timings.push_back({"overlays", overlay_seconds});
        std::cerr << "wrote " << (out / "model.json").string() << ", model.urdf, joint_states.csv";
        if (overlays > 0) std::cerr << ", " << overlays << " overlay images";
        if (video_frames > 0) {
            char rate[32];
            std::snprintf(rate, sizeof rate, "%.3g", fps);  // leaves std::cerr's precision alone
            std::cerr << ", overlay.mp4 (" << video_frames << " frames at " << rate << " fps)";
        }
        std::cerr << "\n";
    } catch (...) {
        std::error_code ec;
        fs::remove_all(staging, ec);
        throw;
    }

    print_summary(result, config.kinematics, std::cout);
    if (options.timing) {
        double total = 0.0;
        const int frames = std::max(1, result.tracks.num_frames());
        for (const auto& t : result.timings) {
            total += t.seconds;
            std::cerr << "timing: " << std::left << std::setw(13) << t.stage << std::right
                      << std::fixed << std::setprecision(4) << t.seconds << " s";
            if (t.stage == "tracking")
                std::cerr << " (" << std::setprecision(2) << 1000.0 * t.seconds / frames
                          << " ms/frame)";
            std::cerr << "\n";
        }
        std::cerr << "timing: total        " << std::setprecision(4) << total << " s\n";
    }
    return 0;
}

}  // namespace articulate::cli
