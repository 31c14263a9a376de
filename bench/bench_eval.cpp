// Cost of the evaluation metrics: they run once per case, but the suite scores hundreds.
#include <benchmark/benchmark.h>

#include <random>

#include "articulate/eval/adjusted_rand.hpp"
#include "articulate/eval/assignment.hpp"
#include "articulate/eval/model_evaluation.hpp"

namespace {

using namespace articulate;

void BM_AdjustedRandIndex(benchmark::State& state) {
    const int n = static_cast<int>(state.range(0));
    std::mt19937 rng(1);
    std::vector<int> truth(static_cast<size_t>(n)), est(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
        truth[static_cast<size_t>(i)] = static_cast<int>(rng() % 4);
        est[static_cast<size_t>(i)] = (rng() % 4) ? truth[static_cast<size_t>(i)] : -1;
    }
    for (auto _ : state) benchmark::DoNotOptimize(eval::adjusted_rand_index(truth, est));
}
BENCHMARK(BM_AdjustedRandIndex)->Arg(400)->Arg(4000);

void BM_MinCostAssignment(benchmark::State& state) {
    const int n = static_cast<int>(state.range(0));
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Eigen::MatrixXd cost(n, n + 2);
    for (int i = 0; i < cost.rows(); ++i)
        for (int j = 0; j < cost.cols(); ++j) cost(i, j) = u(rng);
    for (auto _ : state) benchmark::DoNotOptimize(eval::min_cost_assignment(cost));
}
BENCHMARK(BM_MinCostAssignment)->Arg(8)->Arg(64);

// A static body and `bodies` drawers over 100 frames, scored against itself by trajectory.
void BM_EvaluateModel(benchmark::State& state) {
    const int bodies = static_cast<int>(state.range(0));
    KinematicModel m;
    m.bodies.resize(static_cast<size_t>(bodies + 1));
    for (int b = 0; b <= bodies; ++b) {
        m.bodies[static_cast<size_t>(b)].id = b;
        for (int t = 0; t < 100; ++t)
            m.bodies[static_cast<size_t>(b)].trajectory.push_back(
                Pose(Eigen::Translation3d(0.001 * t * b, 0.1 * b, 1.0)));
        if (b == 0) continue;
        Joint j;
        j.child = b;
        j.type = JointType::Prismatic;
        j.axis = Eigen::Vector3d::UnitX();
        for (int t = 0; t < 100; ++t) j.values.push_back(0.001 * t * b);
        m.joints.push_back(j);
    }
    for (auto _ : state) benchmark::DoNotOptimize(eval::evaluate_model(m, m, eval::EvalConfig{}));
}
BENCHMARK(BM_EvaluateModel)->Arg(2)->Arg(6);

}  // namespace

BENCHMARK_MAIN();
