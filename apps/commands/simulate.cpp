#include "articulate/sim/simulate.hpp"

#include <iostream>

#include "articulate/core/error.hpp"
#include "commands/commands.hpp"

namespace articulate::cli {

int run_simulate(const SimulateOptions& options) {
    if (options.list) {
        for (const auto& name : sim::builtin_scene_names()) std::cout << name << "\n";
        return 0;
    }
    if (options.out.empty()) throw InputError("", "--out is required");
    sim::SimulateOptions o;
    o.scene = options.scene;
    o.urdf = options.urdf;
    o.frames = options.frames;
    o.seed = options.seed;
    o.depth_noise_scale = options.noise;
    o.textures = !options.no_texture;
    o.width = options.width;
    o.urdf_scale = options.scale;
    o.data_dir = options.data_dir;
    int last_percent = -1;
    const auto result =
        sim::simulate_to_folder(o, options.out, [&](const std::string& stage, int done, int total) {
            const int percent = total > 0 ? 100 * done / total : 100;
            if (percent / 10 != last_percent / 10 || done == total) {
                std::cerr << "\r" << stage << ": frame " << done << "/" << total << std::flush;
                last_percent = percent;
            }
        });
    std::cerr << "\n";
    std::cout << "wrote " << result.frames_written << " frames, "
              << result.ground_truth.bodies.size() << " bodies, "
              << result.ground_truth.joints.size() << " joints to " << result.out_dir.string()
              << " in " << result.seconds << " s\n";
    return 0;
}

}  // namespace articulate::cli
