// `articulate info INPUT`: what a recording or log holds, and what is wrong with it.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>

#include <nlohmann/json.hpp>

#include "articulate/core/error.hpp"
#include "articulate/io/frame_source.hpp"
#include "articulate/io/model_io.hpp"
#include "articulate/io/trajectory_log.hpp"
#include "commands/commands.hpp"

namespace articulate::cli {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

bool is_log_file(const fs::path& p) {
    const std::string ext = p.extension().string();
    return ext == ".log" || ext == ".txt";
}

json log_info(const fs::path& path) {
    const io::TrajectoryLog log = io::read_trajectory_log(path);
    double length = 0.0;
    Eigen::Vector3d lo = log.positions.front(), hi = lo;
    for (size_t i = 1; i < log.positions.size(); ++i) {
        length += (log.positions[i] - log.positions[i - 1]).norm();
        lo = lo.cwiseMin(log.positions[i]);
        hi = hi.cwiseMax(log.positions[i]);
    }
    const Eigen::Vector3d extent = hi - lo;
    return {{"kind", "trajectory log"},
            {"columns", log.columns},
            {"poses", log.positions.size()},
            {"path_length_m", length},
            {"extent_m", {extent.x(), extent.y(), extent.z()}},
            {"start_m", {log.positions.front().x(), log.positions.front().y(), log.positions.front().z()}}};
}

json frames_info(const fs::path& path, const io::BagTopics& topics,
                 std::vector<std::string>& problems) {
    auto source = io::open_frame_source(path, topics);
    const PinholeCamera& cam = source->camera();
    json j = {{"kind", source->kind()},
              {"frames_listed", source->num_frames()},
              {"width", cam.width},
              {"height", cam.height},
              {"fx", cam.fx},
              {"fy", cam.fy},
              {"cx", cam.cx},
              {"cy", cam.cy},
              {"has_depth", source->has_depth()}};
    for (const auto& [name, value] : source->details()) j[name] = value;
    if (source->has_depth()) j["depth_scale"] = cam.depth_scale;
    double zmin = std::numeric_limits<double>::infinity(), zmax = 0.0;
    size_t valid = 0, pixels = 0;
    int read = 0;
    double t_first = 0.0, t_last = 0.0;
    const int total = source->num_frames();
    for (int i = 0;; ++i) {
        std::optional<RgbdFrame> f;
        try {
            f = source->next();
        } catch (const InputError& e) {
            problems.push_back(e.what());
            if (i >= total) break;
            continue;
        }
        if (!f) break;
        if (read == 0) t_first = f->timestamp;
        t_last = f->timestamp;
        ++read;
        if (f->has_depth()) {
            for (int r = 0; r < f->depth.rows; ++r) {
                const float* z = f->depth.ptr<float>(r);
                for (int c = 0; c < f->depth.cols; ++c) {
                    if (!valid_depth(z[c])) continue;
                    ++valid;
                    zmin = std::min(zmin, static_cast<double>(z[c]));
                    zmax = std::max(zmax, static_cast<double>(z[c]));
                }
            }
            pixels += f->depth.total();
        }
        if (total > 50 && (read % 50 == 0)) std::cerr << "info: read " << read << "/" << total << " frames\r";
    }
    if (total > 50) std::cerr << "\n";
    j["frames_read"] = read;
    j["duration_s"] = t_last - t_first;
    if (pixels > 0) {
        j["valid_depth_share"] = static_cast<double>(valid) / static_cast<double>(pixels);
        j["depth_range_m"] = valid > 0 ? json::array({zmin, zmax}) : json(nullptr);
    }
    if (fs::is_directory(path)) {
        j["ground_truth"] = fs::exists(path / "ground_truth.json");
        j["labels"] = fs::is_directory(path / "labels");
        if (fs::exists(path / "ground_truth.json")) {
            try {
                const KinematicModel gt = io::read_model_json(path / "ground_truth.json");
                j["ground_truth_bodies"] = gt.bodies.size();
                j["ground_truth_joints"] = gt.joints.size();
            } catch (const InputError& e) {
                problems.push_back(e.what());
            }
        }
    }
    return j;
}

// Numbers with 6 significant digits (a float depth of 1.5 m is 1.50000012 in double).
void print_value(const json& v) {
    if (v.is_number_float()) {
        std::cout << v.get<double>();
    } else if (v.is_string()) {
        std::cout << v.get<std::string>();
    } else if (v.is_array()) {
        std::cout << "[";
        for (size_t i = 0; i < v.size(); ++i) {
            if (i) std::cout << ", ";
            print_value(v[i]);
        }
        std::cout << "]";
    } else {
        std::cout << v.dump();
    }
}

void print_text(const json& j) {
    std::cout << std::setprecision(6);
    for (const auto& [key, value] : j.items()) {
        std::cout << std::left << std::setw(20) << (key + ":") << " ";
        print_value(value);
        std::cout << "\n";
    }
}

}  // namespace

int run_info(const InfoOptions& options) {
    const fs::path path(options.input);
    if (!fs::exists(path)) throw InputError(path.string(), "not found");
    std::vector<std::string> problems;
    json j = (!fs::is_directory(path) && is_log_file(path))
                 ? log_info(path)
                 : frames_info(path, options.topics, problems);
    j["input"] = path.string();
    j["problems"] = problems;
    print_text(j);
    if (!options.json_out.empty()) io::write_text_file_atomic(options.json_out, j.dump(1) + "\n");
    for (const std::string& p : problems) std::cerr << "articulate: error: " << p << "\n";
    return problems.empty() ? 0 : 2;
}

}  // namespace articulate::cli
