// The `articulate` command line. Subcommands are registered here, in one place; their work is
// done in apps/commands/, which never sees CLI11.
#include <exception>
#include <functional>
#include <iostream>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "articulate/core/error.hpp"
#include "commands/commands.hpp"

namespace {

using Action = std::function<int()>;
using namespace articulate::cli;

/// The greedy clustering's threshold, as `run` and `eval --suite separation` take it.
void add_clustering_threshold(CLI::App* cmd, std::optional<double>& epsilon,
                              std::optional<double>& reference_depth, const std::string& prefix) {
    cmd->add_option("--epsilon", epsilon,
                    prefix +
                        "clustering threshold [m] on pairwise distance change "
                        "(default 0.02)");
    cmd->add_option("--epsilon-reference-depth", reference_depth,
                    prefix +
                        "scale the threshold with depth^2: epsilon at this depth [m] "
                        "(default 2.4; 0: fixed)");
}

/// The pipeline settings `run` and `eval`'s suites share (PipelineTuning).
void add_pipeline_tuning(CLI::App* cmd, PipelineTuning& tuning, const std::string& prefix) {
    cmd->add_option("--klt-window", tuning.klt_window,
                    prefix +
                        "Lucas-Kanade window [px] (default 9; OpenCV's default 21 drags windows "
                        "along depth edges)");
    cmd->add_option("--min-cluster-fraction", tuning.min_cluster_fraction,
                    prefix +
                        "smallest cluster kept as a body, as a share of the features seen in "
                        "enough frames (default 0.01; lower finds small parts in a richly "
                        "textured scene, and more spurious bodies)");
    cmd->add_option("--motion-boost", tuning.motion_boost,
                    prefix +
                        "grid cells where the image changed since the last frame get this many "
                        "times their share of new corners, so that moving parts carry more "
                        "features (default 4; 1: off; at most 100)");
    cmd->add_option("--max-piece-rotation", tuning.max_piece_rotation,
                    prefix +
                        "a moving body is not merged into a larger one as a piece of it "
                        "(--min-piece-explained-share) when its revolute joint to it turns by "
                        "more than this [rad] and the larger one's poses explain less than 90 % "
                        "of its features: a wheel turns on the truck, a piece moves with it "
                        "(default 0.5)");
    cmd->add_option("--refit-residual-factor", tuning.refit_residual_factor,
                    prefix +
                        "each body pose is refitted on the features within this many times the "
                        "median residual (and two depth steps) rather than on all within 2 cm: a "
                        "feature whose depth comes from the surface behind an edge does not tilt "
                        "it (default 3, measured best, BENCHMARK.md; 0: Katz 2013's fit on all)");
    cmd->add_option("--noise-reference-depth", tuning.noise_reference_depth,
                    prefix +
                        "the joint fit's noise (5 mm, 1.5 cm inlier threshold) and the body "
                        "poses' inlier threshold (2 cm) hold up to this depth [m]; a body "
                        "farther away has them scaled with depth^2, as Kinect depth noise "
                        "(default 2; 0: fixed)");
}

/// --colour-topic / --depth-topic: a ROS bag's topics instead of the ones the reader chooses.
void add_bag_topics(CLI::App* cmd, articulate::io::BagTopics& topics) {
    cmd->add_option("--colour-topic", topics.colour,
                    "ROS bag: the colour image topic (default: the colour topic with the most "
                    "messages)");
    cmd->add_option("--depth-topic", topics.depth,
                    "ROS bag: the depth image topic, registered to the colour camera (default: "
                    "a registered or aligned depth topic, else the one with the most messages)");
}

void add_info(CLI::App& app, Action& action) {
    auto opts = std::make_shared<InfoOptions>();
    auto* cmd = app.add_subcommand(
        "info",
        "Print what a sequence folder, TUM RGB-D folder, video, ROS bag or trajectory log holds");
    cmd->add_option("input", opts->input,
                    "sequence folder, TUM folder, video file, ROS bag or .log file")
        ->required();
    cmd->add_option("--json", opts->json_out, "also write the summary as JSON to this file");
    add_bag_topics(cmd, opts->topics);
    cmd->callback([&action, opts] { action = [opts] { return run_info(*opts); }; });
}

void add_run(CLI::App& app, Action& action) {
    auto opts = std::make_shared<RunOptions>();
    auto* cmd = app.add_subcommand(
        "run", "Katz 2013 pipeline: find the rigid bodies and joints in an RGB-D sequence");
    cmd->add_option("sequence", opts->sequence, "sequence folder, TUM RGB-D folder or ROS bag")
        ->required();
    add_bag_topics(cmd, opts->topics);
    cmd->add_option("--out", opts->out,
                    "output folder: model.json, model.urdf, "
                    "joint_states.csv, overlay/, overlay.mp4")
        ->required();
    cmd->add_option("--tracker", opts->tracker, "klt (Lucas-Kanade) or sift (SIFT keyframes)")
        ->check(CLI::IsMember({"klt", "sift"}))
        ->capture_default_str();
    cmd->add_flag("--timing", opts->timing, "print the time of each stage on stderr");
    cmd->add_option("--overlay-every", opts->overlay_every,
                    "write an overlay image every n-th frame (0: none)")
        ->capture_default_str();
    cmd->add_flag("--overlay-video", opts->overlay_video,
                  "also write every frame's overlay as one video, overlay.mp4, at the recording's "
                  "frame rate");
    cmd->add_option("--max-frames", opts->max_frames, "use at most this many frames (0: all)");
    add_clustering_threshold(cmd, opts->epsilon_motion, opts->epsilon_reference_depth, "");
    cmd->add_option("--max-features", opts->max_features, "features tracked at once (default 400)");
    cmd->add_option("--detection-grid", opts->detection_grid,
                    "detect corners per cell of an n x n grid, each with its own threshold "
                    "(default 6)");
    cmd->add_option("--redetect-interval", opts->redetect_interval,
                    "also detect new corners every n frames (default 3; 0: only when features "
                    "are lost)");
    cmd->add_option("--trim-before-loss", opts->trim_before_loss,
                    "observations dropped before a feature fails the forward-backward check "
                    "(default 4; 0: none)");
    cmd->add_option("--max-point-speed", opts->max_point_speed,
                    "end a feature whose 3-D point moves faster than this [m/s], plus 5 cm of "
                    "depth noise, between two frames: its window slid onto another surface "
                    "(default 3; 0: off)");
    cmd->add_option("--min-feature-inlier-share", opts->min_feature_inlier_share,
                    "leave out features their body's poses explain in fewer than this share "
                    "of frames (default 0.8; 0: keep all)");
    cmd->add_option("--min-joint-inlier-share", opts->min_joint_inlier_share,
                    "after the joints, leave out features their body's revolute or prismatic "
                    "joint explains (within 1 cm) in fewer than this share of frames, and "
                    "estimate again (default 0.9; 0: off)");
    cmd->add_option("--max-joint-check-passes", opts->max_joint_check_passes,
                    "most passes of that check, each kept only if the new joints explain the "
                    "remaining features better and the tree is unchanged (default 3; 0: off)");
    cmd->add_option("--min-piece-explained-share", opts->min_piece_explained_share,
                    "merge a moving body into a larger one whose poses explain at least this "
                    "share of its features: a piece the clustering split off a door turning "
                    "edge-on (default 0.6; 0: off)");
    cmd->add_flag("--no-free-motion-test", opts->no_free_motion_test,
                  "keep a revolute joint to the static body even when free motion (the "
                  "hinge's poses with a slow drift) explains the child better: a body pushed "
                  "and turned on the table");
    cmd->add_option("--keyframe-interval", opts->keyframe_interval,
                    "SIFT keyframe every n frames (default 10)");
    cmd->add_option("--min-cluster-size", opts->min_cluster_size,
                    "smallest cluster kept as a body, in features (default 8)");
    add_pipeline_tuning(cmd, opts->tuning, "");
    cmd->add_option("--smoothing", opts->smoothing_half_window,
                    "smooth 3-D points over +-n frames (local line) before clustering "
                    "(default 4)");
    cmd->add_option("--max-violation-fraction", opts->max_violation_fraction,
                    "share of cluster members a feature may disagree with (default 0.1; "
                    "0 = Katz 2013's every-member rule)");
    cmd->callback([&action, opts] { action = [opts] { return run_run(*opts); }; });
}

void add_simulate(CLI::App& app, Action& action) {
    auto opts = std::make_shared<SimulateOptions>();
    auto* cmd = app.add_subcommand(
        "simulate", "Render a simulated RGB-D sequence with exact ground truth (built-in scene, "
                    "scene JSON or URDF)");
    cmd->add_option("scene", opts->scene, "built-in scene name (see --list) or scene JSON file");
    cmd->add_option("--urdf", opts->urdf, "animate every movable joint of this URDF instead");
    cmd->add_option("--out", opts->out, "output sequence folder");
    cmd->add_option("--frames", opts->frames, "number of frames (default: the scene's)");
    cmd->add_option("--seed", opts->seed, "seed of the procedural textures and the sensor noise");
    cmd->add_option("--noise", opts->noise, "multiplies the sensor's default noise (0: noiseless)");
    cmd->add_flag("--no-texture", opts->no_texture, "flat colours: no procedural textures");
    cmd->add_option("--width", opts->width, "image width (intrinsics scale with it)");
    cmd->add_option("--scale", opts->scale, "with --urdf: multiplies every length of the model");
    cmd->add_option("--data", opts->data_dir, "shared data folder for built-in PartNet-Mobility scenes");
    cmd->add_flag("--list", opts->list, "print the built-in scene names");
    cmd->callback([&action, opts] { action = [opts] { return run_simulate(*opts); }; });
}

void add_push_points(CLI::App& app, Action& action) {
    auto opts = std::make_shared<PushPointsOptions>();
    auto* cmd = app.add_subcommand(
        "push-points", "Propose where to push a cluttered table so that objects separate "
                       "(concave corners of the objects' outline seen from above)");
    cmd->add_option("input", opts->input,
                    "PCD point cloud, sequence folder, TUM folder or rgb+depth pair (first frame)")
        ->required();
    cmd->add_option("--json", opts->json_out, "write the proposals as JSON here (default: stdout)");
    cmd->add_option("--image", opts->image_out, "write the image with the proposals drawn");
    cmd->add_option("--top-view", opts->top_view_out, "write the virtual top view with the proposals");
    cmd->add_option("--camera", opts->camera, "camera.json (default: the input's, or fx = fy = 525 for PCD)");
    cmd->add_option("--method", opts->method, "corners (default) or random (the baseline)");
    cmd->add_option("--max", opts->max_proposals, "most proposals (default 10)");
    cmd->add_option("--seed", opts->seed, "seed of --method random");
    cmd->callback([&action, opts] { action = [opts] { return run_push_points(*opts); }; });
}

void add_eval(CLI::App& app, Action& action) {
    auto opts = std::make_shared<EvalOptions>();
    auto* cmd = app.add_subcommand(
        "eval", "Score a model against ground truth, or run an evaluation suite (markdown + JSON)");
    cmd->add_option("model", opts->model, "model.json, or a run folder (model.json, tracks.csv)");
    cmd->add_option("truth", opts->truth,
                    "ground_truth.json, or a sequence folder (ground_truth.json, labels/)");
    cmd->add_option("--suite", opts->suite,
                    "run a suite instead: quick, full, sim, partnet, logs or separation");
    cmd->add_option("--json", opts->json_out,
                    "write the metrics as JSON here (default for MODEL TRUTH: eval.json beside "
                    "the model)");
    cmd->add_option("--markdown", opts->markdown_out, "suite: also write the markdown here");
    cmd->add_option("--work", opts->work_dir,
                    "suite: folder for the rendered sequences (default: a temporary folder)");
    cmd->add_option("--data", opts->data_dir,
                    "shared data folder (PartNet-Mobility models, articulation logs)");
    cmd->add_option("--frames", opts->frames, "suite: frames per simulated sequence (0: scene's)");
    cmd->add_option("--mask-frames", opts->mask_frames,
                    "frames whose label images score the pixel masks (default 3)");
    cmd->add_option("--trials", opts->trials, "separation: seeds per noise level (default 5)");
    add_clustering_threshold(cmd, opts->epsilon, opts->epsilon_reference_depth, "separation: ");
    cmd->add_flag("--keep", opts->keep, "suite: keep the rendered sequences in --work");
    add_pipeline_tuning(cmd, opts->tuning, "suite, as run's: ");
    cmd->callback([&action, opts] { action = [opts] { return run_eval(*opts); }; });
}

void add_fit(CLI::App& app, Action& action) {
    auto opts = std::make_shared<FitOptions>();
    auto* cmd = app.add_subcommand(
        "fit", "Fit a joint (type, axis, origin, radius or travel, confidence) to trajectory logs");
    cmd->add_option("logs", opts->logs,
                    "trajectory logs: 'x y z' (a point against a static base) or "
                    "'x y z qx qy qz qw' (full poses) per line")
        ->required();
    cmd->add_option("--json", opts->json_out,
                    "also write a JSON array of {file, type, axis, origin, radius, travel, "
                    "confidence, probabilities} here");
    cmd->add_option("--noise", opts->noise,
                    "measurement noise sigma [m] (default 0.005, Kinect depth quantisation)");
    cmd->callback([&action, opts] { action = [opts] { return run_fit(*opts); }; });
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"articulate: interactive perception of articulated objects.\n"
                 "Finds rigid bodies in RGB-D or RGB video, tracks them and infers the joints "
                 "between them.",
                 "articulate"};
    app.set_version_flag("--version", std::string("articulate ") + ARTICULATE_VERSION);
    app.require_subcommand(1);
    app.fallthrough();

    Action action;
    add_info(app, action);
    add_run(app, action);
    add_simulate(app, action);
    add_push_points(app, action);
    add_eval(app, action);
    add_fit(app, action);

    try {
        app.parse(argc, argv);
    } catch (const CLI::Success& e) {
        return app.exit(e);  // --help, --version
    } catch (const CLI::ParseError& e) {
        app.exit(e);
        return 2;
    }
    try {
        return action ? action() : 2;
    } catch (const articulate::InputError& e) {
        std::cerr << "articulate: error: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "articulate: failed: " << e.what() << "\n";
        return 1;
    }
}
