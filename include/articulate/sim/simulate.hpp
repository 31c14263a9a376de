#pragma once
// Renders a scene (built-in, JSON file or URDF showcase) to a sequence folder with exact
// ground truth: rgb/, depth/, labels/, frames.csv, camera.json, ground_truth.json.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "articulate/core/kinematic_model.hpp"
#include "articulate/core/progress.hpp"
#include "articulate/sim/scene.hpp"

namespace articulate::sim {

struct SimulateOptions {
    std::string scene;               ///< built-in name or path to a scene JSON
    std::string urdf;                ///< alternative: animate every movable joint of this URDF
    int frames = 0;                  ///< 0 = the scene's default
    uint64_t seed = 0;               ///< procedural textures and sensor noise
    double depth_noise_scale = 1.0;  ///< multiplies the sensor's default noise; 0 = noiseless
    bool textures = true;            ///< procedural textures on meshes without texture images
    int width = 0;  ///< 0 = the scene's; otherwise the image is resized, intrinsics scaled
    double urdf_scale = 1.0;  ///< with `urdf`: multiplies every length of the model
    /// With `urdf` and `frames`: at least this many frames for each joint's out-and-back (and
    /// for the one of all joints together), so that a short sequence does not swing the parts
    /// faster than a camera can follow; 0: `frames` as given.
    int min_frames_per_joint = 0;
    std::string data_dir;     ///< shared data folder for "data:" paths; empty: $ARTICULATE_DATA,
                              ///< then ../shared/data beside the source tree
};

struct SimulateResult {
    int frames_written = 0;
    std::filesystem::path out_dir;
    KinematicModel ground_truth;
    double seconds = 0.0;  ///< wall time of rendering and writing
};

/// Throws InputError for an unknown scene, a malformed scene file or URDF, or bad options.
SimulateResult simulate_to_folder(const SimulateOptions& options,
                                  const std::filesystem::path& out_dir,
                                  ProgressCallback progress = {});

/// The scene that simulate_to_folder would render (resolved, with the options applied).
Scene resolve_scene(const SimulateOptions& options);

/// The data folder used for "data:" paths (empty when none is found).
std::filesystem::path find_data_dir(const std::string& preferred = "");

}  // namespace articulate::sim
