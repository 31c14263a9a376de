#include "articulate/eval/suite.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <system_error>

#include "articulate/core/error.hpp"
#include "articulate/io/frame_source.hpp"
#include "articulate/io/label_image.hpp"

namespace articulate::eval {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string slug(const std::string& name) {
    std::string s;
    for (const char ch : name) s += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
    return s;
}

std::string format_noise(double noise) {
    std::string s = std::to_string(noise);
    s.erase(s.find_last_not_of('0') + 1);
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
}

void add_simulated(std::vector<SuiteCase>& cases, const std::vector<uint64_t>& seeds,
                   const std::vector<double>& noises, int frames, const fs::path& data_dir) {
    for (const std::string& scene : sim::builtin_scene_names()) {
        for (const uint64_t seed : seeds) {
            for (const double noise : noises) {
                SuiteCase c;
                c.kind = SuiteCase::Kind::Simulated;
                c.scene = scene;
                c.name = scene + " s" + std::to_string(seed) + " n" + format_noise(noise);
                c.simulate.scene = scene;
                c.simulate.seed = seed;
                c.simulate.depth_noise_scale = noise;
                c.simulate.frames = frames;
                c.simulate.data_dir = data_dir.string();
                cases.push_back(c);
            }
        }
    }
}

void add_partnet(std::vector<SuiteCase>& cases, const fs::path& data_dir, int frames) {
    const fs::path root = data_dir / "partnet-mobility";
    std::vector<fs::path> urdfs;
    std::error_code ec;
    if (!data_dir.empty() && fs::is_directory(root, ec)) {
        for (const auto& e : fs::recursive_directory_iterator(root, ec))
            if (e.path().filename() == "mobility.urdf") urdfs.push_back(e.path());
    }
    std::sort(urdfs.begin(), urdfs.end());
    if (urdfs.empty()) {
        // Listed so that a missing data folder shows as a case that could not run.
        SuiteCase c;
        c.kind = SuiteCase::Kind::Urdf;
        c.name = c.scene = "partnet-mobility";
        c.simulate.urdf = (root / "missing").string();
        cases.push_back(c);
        return;
    }
    for (const fs::path& urdf : urdfs) {
        SuiteCase c;
        c.kind = SuiteCase::Kind::Urdf;
        c.scene = urdf.parent_path().parent_path().filename().string() + "/" +
                  urdf.parent_path().filename().string();
        c.name = "urdf " + c.scene;
        c.simulate.urdf = urdf.string();
        c.simulate.seed = 1;
        c.simulate.frames = frames;
        c.simulate.min_frames_per_joint = kPartNetFramesPerJoint;
        c.simulate.data_dir = data_dir.string();
        cases.push_back(c);
    }
}

void add_logs(std::vector<SuiteCase>& cases, const fs::path& data_dir) {
    SuiteCase c;
    c.kind = SuiteCase::Kind::Logs;
    c.name = c.scene = "articulation-logs";
    c.logs_dir = data_dir / "articulation-logs";
    cases.push_back(c);
}

std::string kind_name(SuiteCase::Kind k) {
    switch (k) {
        case SuiteCase::Kind::Simulated:
            return "sim";
        case SuiteCase::Kind::Urdf:
            return "urdf";
        case SuiteCase::Kind::Logs:
            return "logs";
    }
    return "?";
}

// Frames where label images are read: frame 0 (where most features are found) and evenly
// spread ones up to the last.
std::vector<int> evaluation_frames(int num_frames, int count) {
    std::vector<int> frames;
    if (num_frames <= 0) return frames;
    count = std::max(1, std::min(count, num_frames));
    for (int k = 0; k < count; ++k) {
        const int f = count == 1 ? 0
                                 : static_cast<int>(std::lround(static_cast<double>(k) *
                                                                (num_frames - 1) / (count - 1)));
        if (frames.empty() || frames.back() != f) frames.push_back(f);
    }
    return frames;
}

void run_sequence_case(const SuiteCase& c, const SuiteOptions& options,
                       const ProgressCallback& progress, CaseResult& r) {
    const fs::path dir = options.work_dir / slug(c.name);
    auto start = Clock::now();
    const sim::SimulateResult simulated = sim::simulate_to_folder(c.simulate, dir, progress);
    r.simulate_seconds = since(start);
    r.frames = simulated.frames_written;
    start = Clock::now();
    std::unique_ptr<io::FrameSource> source = io::open_sequence_folder(dir);
    const pipeline::PipelineResult result =
        pipeline::run_katz2013(*source, options.pipeline, progress);
    r.pipeline_seconds = since(start);
    r.timings = result.timings;
    r.features = result.tracks.num_features();
    r.evaluation = evaluate_run(result.model, simulated.ground_truth, &result.tracks,
                                &result.labels, dir, options.mask_frames, options.eval);
    r.true_bodies = static_cast<int>(simulated.ground_truth.bodies.size());
    r.estimated_bodies = static_cast<int>(result.model.bodies.size());
    r.matched_bodies = static_cast<int>(r.evaluation->match.true_to_estimated.size());
    r.message = result.message;
    if (!options.keep_sequences) {
        std::error_code ec;
        fs::remove_all(dir, ec);
    }
}

}  // namespace

std::vector<std::string> suite_names() { return {"quick", "full", "sim", "partnet", "logs"}; }

std::vector<SuiteCase> make_suite(const std::string& name, const fs::path& data_dir, int frames) {
    std::vector<SuiteCase> cases;
    if (name == "quick") {
        add_simulated(cases, {1}, {1.0}, frames, data_dir);
    } else if (name == "sim") {
        add_simulated(cases, {1, 2, 3}, {0.0, 1.0, 2.0}, frames, data_dir);
    } else if (name == "partnet") {
        add_partnet(cases, data_dir, frames);
    } else if (name == "logs") {
        add_logs(cases, data_dir);
    } else if (name == "full") {
        add_simulated(cases, {1, 2, 3}, {0.0, 1.0, 2.0}, frames, data_dir);
        add_partnet(cases, data_dir, frames);
        add_logs(cases, data_dir);
    } else {
        std::string names;
        for (const std::string& n : suite_names()) names += " " + n;
        throw InputError("--suite",
                         "unknown suite '" + name + "' (one of:" + names + ", separation)");
    }
    return cases;
}

ModelEvaluation evaluate_run(const KinematicModel& estimate, const KinematicModel& truth,
                             const FeatureTracks* tracks, const std::vector<int>* labels,
                             const fs::path& sequence_dir, int mask_frames,
                             const EvalConfig& config) {
    if (!tracks || !labels || tracks->num_features() == 0)
        return evaluate_model(estimate, truth, config);
    // Label images at the mask frames and at the first seen frame of every feature the
    // segmentation kept: one that no mask frame sees is labelled where it was found. At the mask
    // frames alone a body seen only between them (a microwave's turntable, behind the closed
    // door in the middle third and seen only in the last) had no features and went unmatched.
    const std::vector<int> pixel_frames = evaluation_frames(tracks->num_frames(), mask_frames);
    std::vector<char> wanted(static_cast<size_t>(tracks->num_frames()), 0);
    for (const int f : pixel_frames) wanted[static_cast<size_t>(f)] = 1;
    for (int f = 0; f < tracks->num_features(); ++f) {
        if (static_cast<size_t>(f) >= labels->size() || (*labels)[static_cast<size_t>(f)] < 0)
            continue;  // dropped: labelled at the mask frames only
        for (int t = 0; t < tracks->num_frames(); ++t)
            if (tracks->at(f, t).seen) {
                wanted[static_cast<size_t>(t)] = 1;
                break;
            }
    }
    std::vector<cv::Mat> images;
    std::vector<int> frames;
    for (int f = 0; f < tracks->num_frames(); ++f) {
        if (!wanted[static_cast<size_t>(f)]) continue;
        std::optional<cv::Mat> image = io::read_sequence_labels(sequence_dir, f);
        if (!image) break;  // no labels/ folder: nothing to compare the features with
        images.push_back(std::move(*image));
        frames.push_back(f);
    }
    if (images.empty()) return evaluate_model(estimate, truth, config);
    const SegmentationEvidence evidence =
        collect_evidence(*tracks, *labels, images, frames, pixel_frames);
    return evaluate_model(estimate, truth, config, &evidence);
}

CaseResult run_case(const SuiteCase& c, const SuiteOptions& options,
                    const ProgressCallback& progress) {
    CaseResult r;
    r.name = c.name;
    r.scene = c.scene;
    r.kind = kind_name(c.kind);
    r.seed = c.simulate.seed;
    r.noise = c.simulate.depth_noise_scale;
    try {
        if (c.kind == SuiteCase::Kind::Logs) {
            const auto start = Clock::now();
            r.logs = evaluate_articulation_logs(c.logs_dir, options.log_fit, progress);
            r.pipeline_seconds = since(start);
            r.ok = r.logs->failures == 0;
            if (!r.ok) r.message = std::to_string(r.logs->failures) + " logs could not be fitted";
        } else {
            run_sequence_case(c, options, progress, r);
            r.ok = true;
        }
    } catch (const std::exception& e) {
        r.ok = false;
        r.message = e.what();
    }
    return r;
}

SuiteResult run_suite(const std::string& name, const std::vector<SuiteCase>& cases,
                      const CaseRunner& runner, const ProgressCallback& progress) {
    SuiteResult out;
    out.name = name;
    const auto start = Clock::now();
    for (size_t k = 0; k < cases.size(); ++k) {
        if (progress)
            progress("suite: " + cases[k].name, static_cast<int>(k),
                     static_cast<int>(cases.size()));
        CaseResult r;
        try {
            r = runner(cases[k]);
        } catch (const std::exception& e) {
            r.name = cases[k].name;
            r.scene = cases[k].scene;
            r.kind = kind_name(cases[k].kind);
            r.ok = false;
            r.message = e.what();
        }
        if (!r.ok) ++out.failures;
        out.cases.push_back(std::move(r));
    }
    if (progress) progress("suite", static_cast<int>(cases.size()), static_cast<int>(cases.size()));
    out.seconds = since(start);
    return out;
}

}  // namespace articulate::eval
