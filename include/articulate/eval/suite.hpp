#pragma once
// The evaluation suite: simulated scenes (built-in scenes at several seeds and noise levels,
// and `simulate --urdf` scenes of PartNet-Mobility models) scored through the Katz 2013
// pipeline, plus the real articulation logs through the joint estimator. A case that cannot
// run is a failure; a poor score is not.
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "articulate/core/progress.hpp"
#include "articulate/eval/articulation_logs.hpp"
#include "articulate/eval/model_evaluation.hpp"
#include "articulate/pipeline/katz2013.hpp"
#include "articulate/sim/simulate.hpp"

namespace articulate::eval {

struct SuiteCase {
    enum class Kind { Simulated, Urdf, Logs };
    std::string name;  ///< unique, e.g. "drawers s1 n1"
    Kind kind = Kind::Simulated;
    std::string scene;               ///< scene name or URDF model name, for grouping
    sim::SimulateOptions simulate;   ///< Simulated and Urdf cases
    std::filesystem::path logs_dir;  ///< Logs case: the articulation-logs folder
};

/// With `frames` > 0, a PartNet-Mobility case still gets at least this many frames for each
/// joint's out-and-back and for all joints together (sim::SimulateOptions::min_frames_per_joint):
/// at 15, what 45 frames give a model with two joints, a fridge door swings 14 deg per frame,
/// 430 deg/s at 30 Hz, faster than any person opens it and than optical flow can follow.
inline constexpr int kPartNetFramesPerJoint = 45;

/// Suites: "quick" (every built-in scene, seed 1, default noise), "full" (every built-in scene
/// x seeds {1,2,3} x noise scales {0,1,2}, every PartNet-Mobility model under
/// data_dir/partnet-mobility, the articulation logs), "sim", "partnet", "logs". `frames` > 0
/// overrides the scenes' frame counts. Throws InputError for an unknown name.
std::vector<SuiteCase> make_suite(const std::string& name, const std::filesystem::path& data_dir,
                                  int frames = 0);
std::vector<std::string> suite_names();

struct SuiteOptions {
    std::filesystem::path work_dir;  ///< sequences are rendered here, one folder per case
    bool keep_sequences = false;     ///< else each case's sequence is removed after scoring
    int mask_frames = 3;             ///< frames (evenly spread) where pixel masks are scored
    pipeline::Katz2013Config pipeline;
    EvalConfig eval;
    kinematics::JointFitConfig log_fit;
};

struct CaseResult {
    std::string name, scene, kind;  ///< kind: "sim", "urdf" or "logs"
    uint64_t seed = 0;
    double noise = 0.0;
    bool ok = false;  ///< false: the case could not run (message says why)
    std::string message;
    int frames = 0, features = 0;
    int true_bodies = 0, estimated_bodies = 0, matched_bodies = 0;
    std::optional<ModelEvaluation> evaluation;
    std::optional<LogsEvaluation> logs;
    std::vector<pipeline::StageTiming> timings;  ///< per pipeline stage
    double simulate_seconds = 0.0, pipeline_seconds = 0.0;
};

using CaseRunner = std::function<CaseResult(const SuiteCase&)>;

struct SuiteResult {
    std::string name;
    std::vector<CaseResult> cases;
    int failures = 0;
    double seconds = 0.0;
};

/// Renders, runs the pipeline and scores one case (the runner `articulate eval --suite` uses).
/// Never throws: errors become ok = false with the message.
CaseResult run_case(const SuiteCase& c, const SuiteOptions& options,
                    const ProgressCallback& progress = {});

/// Scores an existing run (model + optional tracks) against a sequence folder's ground truth.
/// `mask_frames` label images are read when the sequence has labels/ and tracks are given.
ModelEvaluation evaluate_run(const KinematicModel& estimate, const KinematicModel& truth,
                             const FeatureTracks* tracks, const std::vector<int>* labels,
                             const std::filesystem::path& sequence_dir, int mask_frames,
                             const EvalConfig& config);

SuiteResult run_suite(const std::string& name, const std::vector<SuiteCase>& cases,
                      const CaseRunner& runner, const ProgressCallback& progress = {});

/// One markdown document: the per-case table, summaries per noise level, the joint type
/// confusion, runtime per stage (medians) and the articulation-log table.
std::string to_markdown(const SuiteResult& result);
nlohmann::json to_json(const SuiteResult& result);

}  // namespace articulate::eval
