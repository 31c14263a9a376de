// Cost of the SE(3) helpers that every per-frame stage calls.
#include <benchmark/benchmark.h>

#include "articulate/core/se3.hpp"

namespace {

void BM_Se3ExpLog(benchmark::State& state) {
    articulate::Vector6d xi;
    xi << 0.1, -0.2, 0.3, 0.4, -0.5, 0.6;
    for (auto _ : state) {
        const articulate::Pose T = articulate::se3_exp(xi);
        benchmark::DoNotOptimize(xi = articulate::se3_log(T));
    }
}
BENCHMARK(BM_Se3ExpLog);

}  // namespace

BENCHMARK_MAIN();
