// Joint detection cost (Katz et al., ICRA 2013 report clustering + joint detection under 30 ms
// for n = 300 features, k = 150 frames): body poses, all-pairs joint fits + tree, and the
// single-pair joint fit, on a synthetic static frame + door + drawer scene with Kinect-style
// depth quantisation. Run: build/bench/bench_kinematics
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "articulate/kinematics/joint_fit.hpp"
#include "articulate/kinematics/kinematic_structure.hpp"
#include "articulate/motion/body_poses.hpp"

namespace {

using namespace articulate;

/// Disparity quantised to 1/8 px (f = 575 px, b = 0.075 m), 0.3 px pixel jitter.
Eigen::Vector3d kinect(const Eigen::Vector3d& x, std::mt19937& rng) {
    std::normal_distribution<double> jitter(0.0, 0.0625), pix(0.0, 0.3);
    const double d = std::round((575.0 * 0.075 / x.z() + jitter(rng)) * 8.0) / 8.0;
    const double z = 575.0 * 0.075 / d;
    return {(575.0 * x.x() / x.z() + pix(rng)) * z / 575.0,
            (575.0 * x.y() / x.z() + pix(rng)) * z / 575.0, z};
}

struct Scene {
    FeatureTracks tracks;
    std::vector<int> labels;
};

/// n features: half on the static frame, 30 % on a door opening 50 deg, 20 % on a drawer
/// pulled 20 cm; k frames.
Scene make_scene(int n, int k) {
    Scene s;
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const Eigen::Vector3d hinge(-0.4, 0.0, 2.0),
        drawer_dir = Eigen::Vector3d(0.0, 0.1, -1.0).normalized();
    std::vector<Eigen::Vector3d> p0;
    for (int i = 0; i < n; ++i) {
        const int body = i < n / 2 ? 0 : (i < n / 2 + 3 * n / 10 ? 1 : 2);
        s.labels.push_back(body);
        s.tracks.add_feature();
        if (body == 0)
            p0.emplace_back(-0.8 + 1.6 * u(rng), -0.6 + 1.2 * u(rng), 2.4 + 0.1 * u(rng));
        else if (body == 1)
            p0.emplace_back(-0.35 + 0.45 * u(rng), -0.35 + 0.5 * u(rng), 2.0);
        else
            p0.emplace_back(0.2 + 0.35 * u(rng), 0.2 + 0.1 * u(rng), 1.95);
    }
    for (int t = 0; t < k; ++t) {
        s.tracks.add_frame();
        const double angle = 50.0 * M_PI / 180.0 * t / (k - 1), q = 0.2 * t / (k - 1);
        const Eigen::AngleAxisd R(angle, -Eigen::Vector3d::UnitY());
        for (int i = 0; i < n; ++i) {
            const int b = s.labels[static_cast<size_t>(i)];
            const Eigen::Vector3d& x = p0[static_cast<size_t>(i)];
            const Eigen::Vector3d y = b == 0 ? x
                                             : (b == 1 ? Eigen::Vector3d(hinge + R * (x - hinge))
                                                       : Eigen::Vector3d(x + q * drawer_dir));
            TrackObservation& o = s.tracks.at(i, t);
            o.seen = o.has_point = true;
            o.point = kinect(y, rng).cast<float>();
        }
    }
    return s;
}

void BM_BodyPoses(benchmark::State& state) {
    const Scene s = make_scene(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
    for (auto _ : state)
        benchmark::DoNotOptimize(
            motion::estimate_body_poses(s.tracks, s.labels, 3, motion::BodyPosesConfig{}));
}

void BM_EstimateKinematics(benchmark::State& state) {
    const Scene s = make_scene(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
    const auto poses =
        motion::estimate_body_poses(s.tracks, s.labels, 3, motion::BodyPosesConfig{});
    for (auto _ : state)
        benchmark::DoNotOptimize(kinematics::estimate_kinematics(
            s.tracks, s.labels, poses.T_camera_body, kinematics::KinematicsConfig{}));
}

/// Body poses + all pairs + tree: the part of the Katz pipeline after clustering.
void BM_PosesAndKinematics(benchmark::State& state) {
    const Scene s = make_scene(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
    for (auto _ : state) {
        const auto poses =
            motion::estimate_body_poses(s.tracks, s.labels, 3, motion::BodyPosesConfig{});
        benchmark::DoNotOptimize(kinematics::estimate_kinematics(
            s.tracks, s.labels, poses.T_camera_body, kinematics::KinematicsConfig{}));
    }
}

/// One revolute pair from positions only (the door's features in the static frame).
void BM_FitJointDoor(benchmark::State& state) {
    const Scene s = make_scene(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
    std::vector<std::vector<Eigen::Vector3d>> trajs;
    for (int f = 0; f < s.tracks.num_features(); ++f) {
        if (s.labels[static_cast<size_t>(f)] != 1) continue;
        std::vector<Eigen::Vector3d> t;
        for (int k = 0; k < s.tracks.num_frames(); ++k)
            t.push_back(s.tracks.at(f, k).point.cast<double>());
        trajs.push_back(std::move(t));
    }
    for (auto _ : state)
        benchmark::DoNotOptimize(kinematics::fit_joint(trajs, kinematics::JointFitConfig{}));
}

/// A single 3-column log of k points on a 60 deg arc (`articulate fit`).
void BM_FitJointSingleTrajectory(benchmark::State& state) {
    std::mt19937 rng(2);
    std::normal_distribution<double> n(0.0, 0.002);
    std::vector<Eigen::Vector3d> t;
    const int k = static_cast<int>(state.range(0));
    for (int i = 0; i < k; ++i) {
        const double q = 60.0 * M_PI / 180.0 * i / (k - 1);
        t.emplace_back(0.4 * std::cos(q) + n(rng), 0.4 * std::sin(q) + n(rng), 1.0 + n(rng));
    }
    for (auto _ : state)
        benchmark::DoNotOptimize(kinematics::fit_joint({t}, kinematics::JointFitConfig{}));
}

BENCHMARK(BM_BodyPoses)
    ->Args({300, 150})
    ->Args({1000, 150})
    ->Args({3000, 150})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EstimateKinematics)
    ->Args({300, 150})
    ->Args({1000, 150})
    ->Args({3000, 150})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PosesAndKinematics)
    ->Args({300, 150})
    ->Args({1000, 150})
    ->Args({3000, 150})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FitJointDoor)
    ->Args({300, 150})
    ->Args({1000, 150})
    ->Args({3000, 150})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FitJointSingleTrajectory)->Arg(150)->Arg(700)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
