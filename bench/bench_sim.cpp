// Cost of simulating one 640x480 RGB-D frame: rendering (EGL, Mesa llvmpipe), the Kinect sensor
// model, and writing rgb/depth/labels PNGs; and one MuJoCo push frame of the clutter scene.
// Single core: run with LP_NUM_THREADS=0 (llvmpipe renders in the calling thread) under
// `taskset -c 0`.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <random>

#include "articulate/io/sequence_writer.hpp"
#include "articulate/sim/scripted_simulation.hpp"
#include "articulate/sim/simulate.hpp"
#include "articulate/sim/tabletop.hpp"

namespace {

using namespace articulate;
using namespace articulate::sim;

Scene drawers() {
    SimulateOptions o;
    o.scene = "drawers";
    return resolve_scene(o);
}

void BM_RenderFrame(benchmark::State& state) {
    RenderSettings settings;
    settings.procedural_texture = state.range(0) != 0;
    ScriptedSimulation sim(drawers(), settings);
    int t = 0;
    for (auto _ : state) {
        RenderImages img = sim.render(t);
        benchmark::DoNotOptimize(img.depth.data);
        t = (t + 1) % sim.num_frames();
    }
}
BENCHMARK(BM_RenderFrame)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);  // textured, flat

// Clearing and reading back the three attachments of an empty 640x480 frame.
void BM_RenderReadBackOnly(benchmark::State& state) {
    Renderer r(PinholeCamera{});
    for (auto _ : state) {
        RenderImages img = r.render({});
        benchmark::DoNotOptimize(img.depth.data);
    }
}
BENCHMARK(BM_RenderReadBackOnly)->Unit(benchmark::kMillisecond);

void BM_SensorModel(benchmark::State& state) {
    ScriptedSimulation sim(drawers(), RenderSettings{});
    const RenderImages img = sim.render(10);
    std::mt19937 rng(1);
    for (auto _ : state) {
        cv::Mat rgb = img.rgb.clone();
        apply_image_noise(rgb, sim.scene().sensor, rng);
        cv::Mat depth = apply_depth_sensor(img.depth, sim.scene().sensor, rng);
        benchmark::DoNotOptimize(depth.data);
    }
}
BENCHMARK(BM_SensorModel)->Unit(benchmark::kMillisecond);

// Everything simulate_to_folder does per frame: render, sensor model, write three PNGs.
void BM_RenderSensorWriteFrame(benchmark::State& state) {
    ScriptedSimulation sim(drawers(), RenderSettings{});
    const auto dir = std::filesystem::temp_directory_path() /
                     ("articulate-bench-sim-" + std::to_string(::getpid()));
    io::SequenceWriter writer(dir, sim.camera());
    std::mt19937 rng(1);
    int t = 0;
    for (auto _ : state) {
        RenderImages img = sim.render(t);
        RgbdFrame frame;
        frame.index = t;
        frame.rgb = img.rgb;
        apply_image_noise(frame.rgb, sim.scene().sensor, rng);
        frame.depth = apply_depth_sensor(img.depth, sim.scene().sensor, rng);
        writer.write_frame(frame, img.labels);
        t = (t + 1) % sim.num_frames();
    }
}
BENCHMARK(BM_RenderSensorWriteFrame)->Unit(benchmark::kMillisecond);

// Writing alone: the three PNGs of one frame through io::SequenceWriter, with the sensor's
// default noise (which PNG compresses poorly) and without.
void BM_WriteFrame(benchmark::State& state) {
    ScriptedSimulation sim(drawers(), RenderSettings{});
    const RenderImages img = sim.render(10);
    std::mt19937 rng(1);
    RgbdFrame frame;
    const SensorConfig sensor =
        sim.scene().sensor.with_noise_scale(static_cast<double>(state.range(0)));
    frame.rgb = img.rgb.clone();
    apply_image_noise(frame.rgb, sensor, rng);
    frame.depth = apply_depth_sensor(img.depth, sensor, rng);
    const auto dir = std::filesystem::temp_directory_path() /
                     ("articulate-bench-sim-write-" + std::to_string(::getpid()));
    io::SequenceWriter writer(dir, sim.camera());
    for (auto _ : state) writer.write_frame(frame, img.labels);
}
BENCHMARK(BM_WriteFrame)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);  // default noise, none

void BM_TabletopPushFrame(benchmark::State& state) {
    TabletopWorld world(make_clutter_scene(5, 1), 1);
    const Pose T_cw = inverse(world.T_world_camera());
    for (auto _ : state) {
        // A one-frame push of object 1 by 3 mm along +x: 15 physics steps, one render with the
        // sensor model, then the 0.5 s (250 steps) the pusher takes to withdraw and the
        // objects to settle.
        TabletopObject o = make_clutter_scene(5, 1).objects[0];
        o.T_table_object = world.T_table_object(1);
        const Eigen::Vector3d c = push_contact_point(o, Eigen::Vector3d::UnitX());
        auto frames = world.push(T_cw * c, T_cw.linear() * Eigen::Vector3d::UnitX(), 0.003, 1);
        benchmark::DoNotOptimize(frames.data());
    }
}
BENCHMARK(BM_TabletopPushFrame)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
