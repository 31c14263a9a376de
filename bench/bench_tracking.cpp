// Tracking cost per 640x480 frame: KLT (Shi-Tomasi + pyramidal Lucas-Kanade with the
// forward-backward check and lifting) and a SIFT keyframe (detection + matching against the
// feature bank), on a textured image moving by a known sub-pixel shift with constant depth.
#include <benchmark/benchmark.h>

#include "tracking/synthetic_images.hpp"  // the trackers' test images
#include <opencv2/imgproc.hpp>

#include "articulate/tracking/klt_tracker.hpp"
#include "articulate/tracking/sift_keyframes.hpp"

using namespace articulate;

namespace {

std::vector<RgbdFrame> frames(int count) {
    const cv::Mat tex = test::random_texture(800, 600, 3);
    const cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(1.5f));
    std::vector<RgbdFrame> out;
    for (int t = 0; t < count; ++t) {
        cv::Mat M = (cv::Mat_<double>(2, 3) << 1, 0, -50 - 1.3 * t, 0, 1, -50 - 0.7 * t);
        RgbdFrame f;
        f.index = t;
        cv::warpAffine(tex, f.rgb, M, cv::Size(640, 480), cv::INTER_LINEAR);
        f.depth = depth;
        out.push_back(f);
    }
    return out;
}

// Arguments: features, Lucas-Kanade window [px] (the default 9, and OpenCV's 21 to compare).
void BM_KltPerFrame(benchmark::State& state) {
    const auto seq = frames(32);
    tracking::KltConfig cfg;
    cfg.max_features = static_cast<int>(state.range(0));
    cfg.window_size = static_cast<int>(state.range(1));
    for (auto _ : state) {
        state.PauseTiming();
        tracking::KltTracker tracker(PinholeCamera{}, cfg);
        tracker.add_frame(seq[0]);
        state.ResumeTiming();
        for (size_t t = 1; t < seq.size(); ++t) tracker.add_frame(seq[t]);
    }
    state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(seq.size() - 1));
}
BENCHMARK(BM_KltPerFrame)
    ->Args({300, 9})
    ->Args({400, 9})
    ->Args({300, 21})
    ->Args({400, 21})
    ->Unit(benchmark::kMillisecond);

// Every frame a keyframe: the cost of one SIFT keyframe (plus the Lucas-Kanade step).
void BM_SiftKeyframe(benchmark::State& state) {
    const auto seq = frames(12);
    tracking::SiftKeyframeConfig cfg;
    cfg.keyframe_interval = 1;
    for (auto _ : state) {
        state.PauseTiming();
        tracking::SiftKeyframeTracker tracker(PinholeCamera{}, cfg);
        tracker.add_frame(seq[0]);
        state.ResumeTiming();
        for (size_t t = 1; t < seq.size(); ++t) tracker.add_frame(seq[t]);
    }
    state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(seq.size() - 1));
}
BENCHMARK(BM_SiftKeyframe)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
