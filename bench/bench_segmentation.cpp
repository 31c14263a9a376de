// Greedy rigid-body clustering (Katz 2013, Sec. IV-B) at the paper's n = 300 features and
// k = 150 frames, and at n = 1000 and 3000; and clustering + body poses + joint detection
// together (the paper: under 30 ms; our target: under 3 ms on one core at n = 300, k = 150).
// Scene: a static background (50 %), a drawer sliding 15 cm (25 %) and a door opening 40
// degrees (25 %), 2 mm noise per coordinate, 10 % of observations missing.
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <Eigen/Geometry>

#include "articulate/kinematics/joint_support.hpp"
#include "articulate/kinematics/kinematic_structure.hpp"
#include "articulate/motion/body_poses.hpp"
#include "articulate/segmentation/greedy_pairwise_ranges.hpp"
#include "articulate/segmentation/greedy_rigid.hpp"

using namespace articulate;

namespace {

FeatureTracks make_scene(int n, int k) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-0.5, 0.5), u01(0.0, 1.0);
    std::normal_distribution<double> g(0.0, 0.002);
    FeatureTracks tracks(n, k);
    for (int f = 0; f < n; ++f) {
        const int body = f < n / 2 ? 0 : (f < 3 * n / 4 ? 1 : 2);
        Eigen::Vector3d p0;
        if (body == 0) p0 = Eigen::Vector3d(u(rng), u(rng), 1.8 + 0.3 * u(rng));
        if (body == 1) p0 = Eigen::Vector3d(-0.3, 0.2, 1.2) + 0.25 * Eigen::Vector3d(u(rng), u(rng), u(rng));
        if (body == 2) p0 = Eigen::Vector3d(0.45, -0.1, 1.3) + 0.3 * Eigen::Vector3d(u(rng), u(rng), u(rng));
        for (int t = 0; t < k; ++t) {
            if (t > 0 && u01(rng) < 0.1) continue;
            const double s = static_cast<double>(t) / (k - 1);
            Eigen::Vector3d p = p0;
            if (body == 1) p.z() -= 0.15 * s;
            if (body == 2) {
                const Eigen::Vector3d hinge(0.2, 0.0, 1.3);
                p = hinge + Eigen::AngleAxisd(0.7 * s, Eigen::Vector3d::UnitY()) * (p0 - hinge);
            }
            TrackObservation& o = tracks.at(f, t);
            o.seen = o.has_point = true;
            o.point = (p + Eigen::Vector3d(g(rng), g(rng), g(rng))).cast<float>();
        }
    }
    return tracks;
}

void BM_PairwiseRanges(benchmark::State& state) {
    const FeatureTracks tracks = make_scene(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
    std::vector<int> all(static_cast<size_t>(tracks.num_features()));
    for (int f = 0; f < tracks.num_features(); ++f) all[static_cast<size_t>(f)] = f;
    for (auto _ : state) benchmark::DoNotOptimize(segmentation::compute_pairwise_ranges(tracks, all));
}
BENCHMARK(BM_PairwiseRanges)->Args({300, 150})->Args({1000, 150})->Args({3000, 150})
    ->Unit(benchmark::kMillisecond);

void BM_SegmentGreedy(benchmark::State& state) {
    const FeatureTracks tracks = make_scene(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
    int bodies = 0;
    for (auto _ : state) {
        const auto r = segmentation::segment_greedy(tracks, segmentation::GreedyConfig{});
        bodies = r.num_bodies;
        benchmark::DoNotOptimize(r);
    }
    state.counters["bodies"] = bodies;
}
BENCHMARK(BM_SegmentGreedy)->Args({300, 150})->Args({1000, 150})->Args({3000, 150})
    ->Unit(benchmark::kMillisecond);

// The two stages after the clustering on the same scene, each alone: the per-body RANSAC rigid
// fits (Katz 2013 Sec. IV-C) and the joint fits of every body pair plus the tree (Sec. IV-D/E).
void BM_BodyPoses(benchmark::State& state) {
    const FeatureTracks tracks = make_scene(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
    const auto seg = segmentation::segment_greedy(tracks, segmentation::GreedyConfig{});
    for (auto _ : state)
        benchmark::DoNotOptimize(motion::estimate_body_poses(tracks, seg.labels, seg.num_bodies,
                                                             motion::BodyPosesConfig{}));
}
BENCHMARK(BM_BodyPoses)->Args({300, 150})->Args({1000, 150})->Args({3000, 150})
    ->Unit(benchmark::kMillisecond);

void BM_Kinematics(benchmark::State& state) {
    const FeatureTracks tracks = make_scene(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
    const auto seg = segmentation::segment_greedy(tracks, segmentation::GreedyConfig{});
    const auto poses = motion::estimate_body_poses(tracks, seg.labels, seg.num_bodies,
                                                   motion::BodyPosesConfig{});
    for (auto _ : state)
        benchmark::DoNotOptimize(kinematics::estimate_kinematics(
            tracks, seg.labels, poses.T_camera_body, kinematics::KinematicsConfig{}));
}
BENCHMARK(BM_Kinematics)->Args({300, 150})->Args({1000, 150})->Args({3000, 150})
    ->Unit(benchmark::kMillisecond);

// The same with the bootstrap spread of each hinge's axis, as the pipeline runs it
// (JointFitConfig::hinge_resamples = 32); not part of the paper's joint detection.
void BM_KinematicsWithHingeSpread(benchmark::State& state) {
    const FeatureTracks tracks =
        make_scene(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
    const auto seg = segmentation::segment_greedy(tracks, segmentation::GreedyConfig{});
    const auto poses =
        motion::estimate_body_poses(tracks, seg.labels, seg.num_bodies, motion::BodyPosesConfig{});
    kinematics::KinematicsConfig config;
    config.joint.hinge_resamples = 32;
    for (auto _ : state)
        benchmark::DoNotOptimize(
            kinematics::estimate_kinematics(tracks, seg.labels, poses.T_camera_body, config));
}
BENCHMARK(BM_KinematicsWithHingeSpread)->Args({300, 150})->Unit(benchmark::kMillisecond);

// The pipeline's check of every feature against its body's poses (motion::assign_features),
// run between the poses and the joints; on this scene it changes no label, so no second pose
// pass follows.
void BM_AssignFeatures(benchmark::State& state) {
    const FeatureTracks tracks = make_scene(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
    const auto seg = segmentation::segment_greedy(tracks, segmentation::GreedyConfig{});
    const auto poses = motion::estimate_body_poses(tracks, seg.labels, seg.num_bodies,
                                                   motion::BodyPosesConfig{});
    int changed = 0;
    for (auto _ : state) {
        const auto a = motion::assign_features(tracks, seg.labels, poses.T_camera_body,
                                               motion::BodyPosesConfig{});
        changed = a.num_to_static + a.num_dropped;
        benchmark::DoNotOptimize(a);
    }
    state.counters["changed"] = changed;
}
BENCHMARK(BM_AssignFeatures)->Args({300, 150})->Args({1000, 150})->Args({3000, 150})
    ->Unit(benchmark::kMillisecond);

// The pipeline's check of every feature against its body's fitted revolute or prismatic joint
// (kinematics::joint_support), run after the joints; on this scene it flags no feature, so no
// second pose and joint pass follows.
void BM_JointSupport(benchmark::State& state) {
    const FeatureTracks tracks = make_scene(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
    const auto seg = segmentation::segment_greedy(tracks, segmentation::GreedyConfig{});
    const auto poses = motion::estimate_body_poses(tracks, seg.labels, seg.num_bodies,
                                                   motion::BodyPosesConfig{});
    const auto kin = kinematics::estimate_kinematics(tracks, seg.labels, poses.T_camera_body,
                                                     kinematics::KinematicsConfig{});
    int off = 0;
    for (auto _ : state) {
        const auto s = kinematics::joint_support(tracks, seg.labels, poses.T_camera_body, kin,
                                                 kinematics::JointSupportConfig{});
        off = static_cast<int>(s.off_joint.size());
        benchmark::DoNotOptimize(s);
    }
    state.counters["off_joint"] = off;
}
BENCHMARK(BM_JointSupport)->Args({300, 150})->Args({1000, 150})->Args({3000, 150})
    ->Unit(benchmark::kMillisecond);

// Clustering + per-body poses + joint detection and tree (what the paper timed together).
void BM_ClusteringAndJoints(benchmark::State& state) {
    const FeatureTracks tracks = make_scene(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
    int joints = 0;
    for (auto _ : state) {
        const auto seg = segmentation::segment_greedy(tracks, segmentation::GreedyConfig{});
        const auto poses = motion::estimate_body_poses(tracks, seg.labels, seg.num_bodies,
                                                       motion::BodyPosesConfig{});
        const auto kin = kinematics::estimate_kinematics(tracks, seg.labels, poses.T_camera_body,
                                                         kinematics::KinematicsConfig{});
        joints = static_cast<int>(kin.model.joints.size());
        benchmark::DoNotOptimize(kin);
    }
    state.counters["joints"] = joints;
}
BENCHMARK(BM_ClusteringAndJoints)->Args({300, 150})->Args({1000, 150})->Args({3000, 150})
    ->Unit(benchmark::kMillisecond);

}  // namespace

// --simd=baseline|avx2|avx512 caps the vector instruction set of the pairwise loop and the
// smoothing (default: the best the CPU has), so that every version can be timed on one machine.
int main(int argc, char** argv) {
    std::vector<char*> rest;
    for (int i = 0; i < argc; ++i) {
        const std::string a = argv[i];
        if (a.rfind("--simd=", 0) != 0) {
            rest.push_back(argv[i]);
            continue;
        }
        const std::string v = a.substr(7);
        if (v == "baseline") {
            segmentation::set_simd_limit(segmentation::Simd::Baseline);
        } else if (v == "avx2") {
            segmentation::set_simd_limit(segmentation::Simd::Avx2);
        } else if (v == "avx512") {
            segmentation::set_simd_limit(segmentation::Simd::Avx512);
        } else {
            std::fprintf(stderr, "bench_segmentation: --simd: expected baseline, avx2 or avx512, not '%s'\n", v.c_str());
            return 2;
        }
    }
    const char* names[] = {"baseline", "avx2", "avx512"};
    std::fprintf(stderr, "pairwise loop and smoothing: %s\n",
                 names[static_cast<int>(segmentation::simd_in_use())]);
    int n = static_cast<int>(rest.size());
    benchmark::Initialize(&n, rest.data());
    if (benchmark::ReportUnrecognizedArguments(n, rest.data())) return 2;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
