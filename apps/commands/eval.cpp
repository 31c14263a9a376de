// `articulate eval`: scores a model against ground truth (files or a run folder against a
// sequence folder), or runs an evaluation suite and prints one markdown document.
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <iostream>

#include "articulate/core/error.hpp"
#include "articulate/eval/model_evaluation.hpp"
#include "articulate/eval/separation_study.hpp"
#include "articulate/eval/suite.hpp"
#include "articulate/eval/tracks_csv.hpp"
#include "articulate/io/model_io.hpp"
#include "articulate/sim/simulate.hpp"
#include "commands/commands.hpp"
#include "commands/tuning.hpp"

namespace articulate::cli {

namespace fs = std::filesystem;

namespace {

/// Model + truth from files or folders; tracks.csv of a run folder when it has one.
int evaluate_pair(const EvalOptions& o) {
    const fs::path model_path =
        fs::is_directory(o.model) ? fs::path(o.model) / "model.json" : fs::path(o.model);
    const bool sequence = fs::is_directory(o.truth);
    const fs::path truth_path =
        sequence ? fs::path(o.truth) / "ground_truth.json" : fs::path(o.truth);
    const KinematicModel estimate = io::read_model_json(model_path);
    const KinematicModel truth = io::read_model_json(truth_path);
    std::optional<eval::LabelledTracks> tracks;
    const fs::path tracks_path =
        fs::is_directory(o.model) ? fs::path(o.model) / "tracks.csv" : fs::path();
    if (sequence && !tracks_path.empty() && fs::exists(tracks_path))
        tracks = eval::read_tracks_csv(tracks_path, truth.num_frames());
    eval::EvalConfig config;
    const eval::ModelEvaluation e =
        tracks ? eval::evaluate_run(estimate, truth, &tracks->tracks, &tracks->labels, o.truth,
                                    o.mask_frames, config)
               : eval::evaluate_model(estimate, truth, config);
    std::cout << eval::to_text(e);
    const fs::path json_path =
        !o.json_out.empty() ? fs::path(o.json_out) : model_path.parent_path() / "eval.json";
    nlohmann::json j = eval::to_json(e);
    j["model"] = model_path.string();
    j["ground_truth"] = truth_path.string();
    io::write_text_file_atomic(json_path, j.dump(2) + "\n");
    std::cerr << "articulate eval: wrote " << json_path.string() << "\n";
    return 0;
}

void write_outputs(const EvalOptions& o, const std::string& markdown, const nlohmann::json& j) {
    std::cout << markdown;
    if (!o.markdown_out.empty()) io::write_text_file_atomic(o.markdown_out, markdown);
    if (!o.json_out.empty()) io::write_text_file_atomic(o.json_out, j.dump(2) + "\n");
}

int run_separation(const EvalOptions& o) {
    eval::SeparationConfig config;
    if (o.trials > 0) config.trials = o.trials;
    if (o.epsilon) config.greedy.epsilon_motion = *o.epsilon;
    if (o.epsilon_reference_depth)
        config.greedy.epsilon_reference_depth = *o.epsilon_reference_depth;
    if (o.tuning.min_cluster_fraction)
        config.greedy.min_cluster_fraction = *o.tuning.min_cluster_fraction;
    if (std::string why; !config.is_valid(&why)) throw InputError("", "invalid option: " + why);
    const auto start = std::chrono::steady_clock::now();
    const eval::SeparationResult r =
        eval::run_separation_study(config, [](const std::string& s, int d, int t) {
            std::cerr << "[eval] " << s << " " << d << "/" << t << "\n";
        });
    if (!r.ok) throw std::runtime_error(r.message);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::string md =
        "## Separation study (Katz 2013 Fig. 3): greedy segmentation, epsilon_motion " +
        std::to_string(config.greedy.epsilon_motion * 100).substr(0, 4) + " cm" +
        (config.greedy.epsilon_reference_depth > 0.0
             ? " at " + std::to_string(config.greedy.epsilon_reference_depth).substr(0, 4) +
                   " m, scaled with depth^2 (at least " +
                   std::to_string(config.greedy.epsilon_min * 100).substr(0, 4) + " cm)"
             : std::string()) +
        ", bodies at " +
        std::to_string(config.distance).substr(0, 3) + " m, " + std::to_string(config.trials) +
        " seeds per level (median)\n\n" + eval::to_markdown(r);
    nlohmann::json j{
        {"suite", "separation"}, {"seconds", seconds}, {"rows", nlohmann::json::array()}};
    for (const eval::SeparationRow& row : r.rows) {
        auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
        j["rows"].push_back({{"disparity_sigma_px", row.disparity_sigma},
                             {"depth_sigma_mm", row.depth_sigma_mm},
                             {"translation_cm", num(row.translation_cm)},
                             {"rotation_deg", num(row.rotation_deg)},
                             {"translation_trials_separated", row.translation_trials_separated},
                             {"rotation_trials_separated", row.rotation_trials_separated},
                             {"trials", row.trials}});
    }
    write_outputs(o, md, j);
    return 0;
}

int run_named_suite(const EvalOptions& o) {
    if (o.suite == "separation") return run_separation(o);
    // An explicit --data is used as given, so that a wrong folder shows as failing cases.
    const fs::path data_dir = o.data_dir.empty() ? sim::find_data_dir() : fs::path(o.data_dir);
    const std::vector<eval::SuiteCase> cases = eval::make_suite(o.suite, data_dir, o.frames);
    eval::SuiteOptions options;
    const bool own_work_dir = o.work_dir.empty();
    options.work_dir =
        own_work_dir ? fs::temp_directory_path() / ("articulate-eval-" + std::to_string(::getpid()))
                     : fs::path(o.work_dir);
    options.keep_sequences = o.keep;
    options.mask_frames = o.mask_frames;
    apply_tuning(o.tuning, options.pipeline);
    if (std::string why; !options.pipeline.is_valid(&why))
        throw InputError("", "invalid option: " + why);
    fs::create_directories(options.work_dir);
    int index = 0;
    const eval::CaseRunner runner = [&](const eval::SuiteCase& c) {
        ++index;
        std::cerr << "[eval] case " << index << "/" << cases.size() << ": " << c.name << " ..."
                  << std::endl;
        eval::CaseResult r = eval::run_case(c, options);
        std::cerr << "[eval]   " << (r.ok ? "ok" : "could not run: " + r.message) << " ("
                  << r.simulate_seconds + r.pipeline_seconds << " s)" << std::endl;
        return r;
    };
    const eval::SuiteResult result = eval::run_suite(o.suite, cases, runner);
    if (own_work_dir && !o.keep) {
        std::error_code ec;
        fs::remove_all(options.work_dir, ec);
    }
    // A non-default pipeline is said in both outputs, so that no table of it passes for the
    // default's.
    std::string markdown = eval::to_markdown(result);
    nlohmann::json json = eval::to_json(result);
    if (const std::string tuned = describe_tuning(o.tuning); !tuned.empty())
        markdown = "Pipeline with " + tuned + "\n\n" + markdown;
    if (o.tuning.min_cluster_fraction)
        json["min_cluster_fraction"] = *o.tuning.min_cluster_fraction;
    if (o.tuning.klt_window) json["klt_window"] = *o.tuning.klt_window;
    if (o.tuning.motion_boost) json["motion_boost"] = *o.tuning.motion_boost;
    if (o.tuning.max_piece_rotation) json["max_piece_rotation"] = *o.tuning.max_piece_rotation;
    if (o.tuning.refit_residual_factor)
        json["refit_residual_factor"] = *o.tuning.refit_residual_factor;
    if (o.tuning.noise_reference_depth)
        json["noise_reference_depth"] = *o.tuning.noise_reference_depth;
    write_outputs(o, markdown, json);
    std::cerr << "[eval] " << result.cases.size() << " cases, " << result.failures
              << " could not run, " << result.seconds << " s\n";
    return result.failures > 0 ? 1 : 0;
}

}  // namespace

int run_eval(const EvalOptions& o) {
    const bool pair = !o.model.empty() || !o.truth.empty();
    if (pair && !o.suite.empty())
        throw InputError("", "give either MODEL GROUND_TRUTH or --suite NAME, not both");
    if (!o.suite.empty()) return run_named_suite(o);
    if (o.model.empty() || o.truth.empty())
        throw InputError("",
                         "give MODEL.json GROUND_TRUTH.json, RUN_DIR SEQUENCE_DIR or --suite NAME");
    if (o.mask_frames < 1) throw InputError("--mask-frames", "must be >= 1");
    return evaluate_pair(o);
}

}  // namespace articulate::cli
