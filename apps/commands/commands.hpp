#pragma once
// Entry points of the `articulate` subcommands. Each takes a plain options struct filled by
// the command-line parser in articulate.cpp and returns the process exit code:
// 0 ok, 1 failure while running, 2 bad usage or bad input (thrown as InputError).
#include <optional>
#include <string>
#include <vector>

#include "articulate/io/frame_source.hpp"

namespace articulate::cli {

struct InfoOptions {
    std::string input;  ///< sequence folder, TUM folder, video file or trajectory log
    std::string json_out;  ///< optional: also write the summary as JSON here
    io::BagTopics topics;  ///< a bag's colour / depth topics instead of the chosen ones
};
int run_info(const InfoOptions& options);

/// Pipeline settings that `run` and `eval`'s suites both take; unset ones keep the defaults of
/// pipeline::Katz2013Config.
struct PipelineTuning {
    std::optional<double> min_cluster_fraction;  ///< smallest cluster as a share of the features
    std::optional<int> klt_window;               ///< [px] Lucas-Kanade window
    std::optional<double> motion_boost;          ///< detection share of cells that changed (1: off)
    std::optional<double> max_piece_rotation;    ///< [rad] a piece's joint turns at most this
    /// body poses' refit on the residuals within this many times their median (0: off)
    std::optional<double> refit_residual_factor;
    /// [m] the joint fit's noise and the poses' threshold scale with depth beyond it (0: fixed)
    std::optional<double> noise_reference_depth;
};

struct RunOptions {
    std::string sequence;          ///< sequence folder, TUM folder (RGB-D needed)
    std::string out;               ///< output folder
    io::BagTopics topics;          ///< a bag's colour / depth topics instead of the chosen ones
    std::string tracker = "klt";   ///< klt | sift
    bool timing = false;           ///< print the time of each stage on stderr
    int overlay_every = 5;         ///< overlay image every n-th frame; 0 = none
    bool overlay_video = false;    ///< also every frame's overlay as overlay.mp4
    int max_frames = 0;            ///< 0 = all
    std::optional<double> epsilon_motion;  ///< [m] override of the clustering threshold
    std::optional<double> epsilon_reference_depth;  ///< [m] depth-scaled threshold (0: fixed)
    std::optional<int> max_features;
    std::optional<int> detection_grid;
    std::optional<int> redetect_interval;
    std::optional<int> trim_before_loss;
    std::optional<double> max_point_speed;  ///< [m/s]
    std::optional<double> min_feature_inlier_share;
    std::optional<double> min_joint_inlier_share;
    std::optional<int> max_joint_check_passes;
    std::optional<double> min_piece_explained_share;
    bool no_free_motion_test = false;
    std::optional<int> keyframe_interval;
    std::optional<int> min_cluster_size;
    PipelineTuning tuning;
    std::optional<int> smoothing_half_window;
    std::optional<double> max_violation_fraction;
};
int run_run(const RunOptions& options);

struct SimulateOptions {
    std::string scene;             ///< built-in scene name or scene JSON file
    std::string urdf;              ///< alternative: animate every movable joint of a URDF
    std::string out;               ///< output sequence folder
    int frames = 0;                ///< 0 = the scene's default
    unsigned long long seed = 0;   ///< textures and sensor noise
    double noise = 1.0;            ///< multiplies the sensor's default noise; 0 = noiseless
    bool no_texture = false;       ///< flat colours instead of procedural textures
    int width = 0;                 ///< 0 = the scene's image size; else scaled to this width
    double scale = 1.0;            ///< with --urdf: multiplies every length of the model
    std::string data_dir;          ///< shared data folder ("data:" paths); default $ARTICULATE_DATA
    bool list = false;             ///< print the built-in scene names and exit
};
int run_simulate(const SimulateOptions& options);

struct PushPointsOptions {
    std::string input;          ///< PCD file, sequence folder, TUM folder or rgb+depth folder
    std::string json_out;       ///< proposals as JSON here (default: stdout)
    std::string image_out;      ///< the input image with the proposals drawn
    std::string top_view_out;   ///< the virtual top view with contours and proposals
    std::string camera;         ///< camera.json overriding the input's intrinsics
    std::string method = "corners";  ///< corners (Bersch 2012) | random (the paper's baseline)
    int max_proposals = 10;
    unsigned long long seed = 1;     ///< for --method random
};
int run_push_points(const PushPointsOptions& options);

struct EvalOptions {
    std::string model;         ///< model.json or a run folder (model.json, tracks.csv)
    std::string truth;         ///< ground_truth.json or a sequence folder (ground_truth.json, labels/)
    std::string suite;         ///< instead: quick | full | sim | partnet | logs | separation
    std::string json_out;      ///< metrics as JSON (pair default: eval.json beside the model)
    std::string markdown_out;  ///< suite: also write the markdown here
    std::string work_dir;      ///< suite: where sequences are rendered (default: a temp folder)
    std::string data_dir;      ///< shared data folder (PartNet-Mobility, articulation logs)
    int frames = 0;            ///< suite: frames per simulated sequence (0: the scene's)
    int mask_frames = 3;       ///< frames whose label images score the pixel masks
    int trials = 0;            ///< separation: seeds per noise level (0: default)
    std::optional<double> epsilon;  ///< separation: clustering threshold [m] (default 0.02)
    std::optional<double> epsilon_reference_depth;  ///< separation: depth-scaled threshold [m]
    bool keep = false;         ///< suite: keep the rendered sequences
    PipelineTuning tuning;     ///< suite: the pipeline's settings other than the defaults
};
int run_eval(const EvalOptions& options);

struct FitOptions {
    std::vector<std::string> logs;  ///< trajectory logs: "x y z" or "x y z qx qy qz qw" per line
    std::string json_out;           ///< optional: the results as a JSON array here
    std::optional<double> noise;    ///< [m] measurement noise sigma (default: the Kinect's 5 mm)
};
int run_fit(const FitOptions& options);

}  // namespace articulate::cli
