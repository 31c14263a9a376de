// Timing of the interactive segmentation of clutter (Bersch et al. 2012): Algorithm 1 on
// 500 trajectories of 30 steps (the paper: about 1 s), and push proposals on a real mOSD scene.
#include <cstdlib>
#include <filesystem>
#include <random>

#include <Eigen/Geometry>
#include <benchmark/benchmark.h>

#include "articulate/interaction/pcd_reader.hpp"
#include "articulate/interaction/push_proposals.hpp"
#include "articulate/segmentation/randomized_rigid.hpp"

namespace {

using Trajs = std::vector<std::vector<Eigen::Vector2f>>;

/// num_objects clusters plus a static background, each under its own 2-D similarity motion,
/// with 0.1 px tracker noise.
Trajs make_trajectories(int n, int steps, int num_objects, uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::normal_distribution<double> noise(0.0, 0.1);
    Trajs out;
    for (int i = 0; i < n; ++i) {
        const int c = i % (num_objects + 1);
        Eigen::Vector2d centre(100.0 + 110.0 * c, 100.0 + 60.0 * (c % 3));
        Eigen::Vector2d p = centre + 40.0 * Eigen::Vector2d(u(rng), u(rng));
        const double rot = (c % 2 ? 0.02 : -0.02) * c, scale = 1.0 + 0.002 * (c % 2);
        const Eigen::Vector2d shift = c == 0 ? Eigen::Vector2d::Zero() : Eigen::Vector2d(c % 2 ? 2.0 : -2.0, 0.8 * c);
        std::vector<Eigen::Vector2f> t;
        for (int f = 0; f <= steps; ++f) {
            t.push_back((p + Eigen::Vector2d(noise(rng), noise(rng))).cast<float>());
            p = centre + shift + scale * (Eigen::Rotation2Dd(rot) * (p - centre));
            centre += shift;
        }
        out.push_back(std::move(t));
    }
    return out;
}

void BM_RandomizedRigid(benchmark::State& state) {
    const Trajs trajs = make_trajectories(static_cast<int>(state.range(0)), 30,
                                          static_cast<int>(state.range(1)), 7);
    articulate::segmentation::RandomizedRigidConfig config;
    int clusters = 0;
    for (auto _ : state) {
        const auto r = articulate::segmentation::segment_randomized_rigid(trajs, config);
        clusters = r.num_clusters;
        benchmark::DoNotOptimize(r.labels.data());
    }
    state.counters["clusters"] = clusters;
    state.counters["true_clusters"] = static_cast<double>(state.range(1) + 1);
}
BENCHMARK(BM_RandomizedRigid)->Args({500, 3})->Args({500, 5})->Unit(benchmark::kMillisecond);

/// Push proposals (plane, top view, corners) on a real mOSD clutter scene (15 objects).
void BM_PushProposals(benchmark::State& state) {
    const char* env = std::getenv("ARTICULATE_DATA");
    const std::filesystem::path file =
        std::filesystem::path(env ? env : "../shared/data") / "mosd" / "test60.pcd";
    if (!std::filesystem::exists(file)) {
        state.SkipWithError("mOSD scene test60.pcd not found (set ARTICULATE_DATA)");
        return;
    }
    const auto cloud = articulate::interaction::read_organized_pcd(file);
    const articulate::PinholeCamera cam;
    articulate::interaction::PushProposalConfig config;
    size_t n = 0;
    for (auto _ : state) {
        const auto r = articulate::interaction::propose_pushes(cloud, cam, config);
        n = r.proposals.size();
        benchmark::DoNotOptimize(r.proposals.data());
    }
    state.counters["proposals"] = static_cast<double>(n);
}
BENCHMARK(BM_PushProposals)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
