#include "articulate/sim/simulate.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>

#include "articulate/core/error.hpp"
#include "articulate/io/model_io.hpp"
#include "articulate/io/sequence_writer.hpp"
#include "articulate/sim/scripted_simulation.hpp"
#include "articulate/sim/tabletop.hpp"

namespace articulate::sim {

namespace fs = std::filesystem;

namespace {

void rescale(Keyframes& k, double factor) {
    for (auto& key : k.keys) key.first *= factor;
}

// Keeps the motion of a scripted scene but spreads it over `frames` frames.
void retime(Scene& s, int frames) {
    const double f = s.frames > 1 && frames > 1 ? (frames - 1.0) / (s.frames - 1.0) : 1.0;
    for (auto& o : s.objects) {
        for (auto* k : {&o.motion.dx, &o.motion.dy, &o.motion.dz, &o.motion.yaw}) rescale(*k, f);
        for (auto& j : o.joints) rescale(j.value, f);
    }
    if (s.occluder)
        for (auto* k : {&s.occluder->x, &s.occluder->y, &s.occluder->z}) rescale(*k, f);
    auto& c = s.camera_path;
    for (auto* k : {&c.x, &c.y, &c.z, &c.look_x, &c.look_y, &c.look_z}) rescale(*k, f);
    s.frames = frames;
}

PinholeCamera resized(const PinholeCamera& c, int width) {
    PinholeCamera out = c;
    const double f = static_cast<double>(width) / c.width;
    out.width = width;
    out.height = std::max(1, static_cast<int>(std::lround(c.height * f)));
    out.fx = c.fx * f;
    out.fy = c.fy * f;
    out.cx = (c.cx + 0.5) * f - 0.5;
    out.cy = (c.cy + 0.5) * f - 0.5;
    return out;
}

Joint disconnected(int child, const Eigen::Vector3d& origin) {
    Joint j;
    j.parent = 0;
    j.child = child;
    j.type = JointType::Disconnected;
    j.origin = origin;
    j.confidence = 1.0;
    j.probabilities[JointType::Disconnected] = 1.0;
    return j;
}

SimulateResult simulate_tabletop(const Scene& scene, const SimulateOptions& options,
                                 const fs::path& out_dir, const ProgressCallback& progress) {
    const TabletopSpec& spec = *scene.tabletop;
    TabletopScene ts = make_clutter_scene(spec.layout, options.seed);
    if (options.width > 0) ts.camera = resized(ts.camera, options.width);
    ts.sensor = scene.sensor;
    ts.textures = options.textures;
    ts.fps = scene.fps;
    TabletopWorld world(ts, options.seed);
    const Pose T_camera_world = inverse(ts.T_world_camera);

    KinematicModel truth;
    truth.bodies.push_back(Body{0, "static", 0, {}});
    for (const auto& o : ts.objects)
        truth.bodies.push_back(
            Body{o.id, ts.objects.size() > 0 ? o.shape + "_" + std::to_string(o.id) : "", 0, {}});
    auto record = [&](const std::vector<std::pair<int, Pose>>& poses) {
        truth.bodies[0].trajectory.push_back(T_camera_world);
        for (const auto& [id, T] : poses)
            truth.bodies[static_cast<size_t>(id)].trajectory.push_back(T_camera_world * T);
    };
    auto current = [&] {
        std::vector<std::pair<int, Pose>> poses;
        for (int id : world.object_ids()) poses.emplace_back(id, world.T_table_object(id));
        return poses;
    };

    io::SequenceWriter writer(out_dir, ts.camera);
    int written = 0;
    const int total = scene.frames;
    auto write = [&](RgbdFrame frame, const cv::Mat& labels) {
        frame.index = written;
        frame.timestamp = written / scene.fps;
        writer.write_frame(frame, labels);
        ++written;
        if (progress) progress("simulate", written, total);
    };
    for (int f = 0; f < spec.still_frames; ++f) {
        cv::Mat labels;
        RgbdFrame frame = world.render(&labels);
        record(current());
        write(frame, labels);
    }
    for (const auto& push : spec.pushes) {
        const auto ids = world.object_ids();
        if (std::find(ids.begin(), ids.end(), push.object) == ids.end())
            throw InputError(scene.name, "push of object " + std::to_string(push.object) +
                                             ", which the layout does not have");
        TabletopObject object;
        for (const auto& o : ts.objects)
            if (o.id == push.object) object = o;
        object.T_table_object = world.T_table_object(push.object);
        const Eigen::Vector3d contact = push_contact_point(object, push.direction);
        std::vector<cv::Mat> labels;
        auto frames = world.push(T_camera_world * contact, T_camera_world.linear() * push.direction,
                                 push.distance, push.frames, &labels);
        for (size_t k = 0; k < frames.size(); ++k) {
            record(world.last_push_poses()[k]);
            write(frames[k], labels[k]);
        }
    }
    for (const auto& o : ts.objects) {
        const auto& T = truth.bodies[static_cast<size_t>(o.id)].trajectory.T_camera_body;
        truth.joints.push_back(disconnected(
            o.id, T.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(T[0].translation())));
    }
    writer.write_ground_truth(truth);
    writer.finish();
    SimulateResult result;
    result.frames_written = written;
    result.ground_truth = std::move(truth);
    return result;
}

SimulateResult simulate_scripted(const Scene& scene, const SimulateOptions& options,
                                 const fs::path& out_dir, const ProgressCallback& progress) {
    RenderSettings settings;
    settings.procedural_texture = options.textures;
    settings.texture_seed = options.seed;
    ScriptedSimulation sim(scene, settings);
    io::SequenceWriter writer(out_dir, sim.camera());
    std::mt19937 rng(static_cast<uint32_t>(options.seed));
    for (int t = 0; t < sim.num_frames(); ++t) {
        RenderImages images = sim.render(t);
        RgbdFrame frame;
        frame.index = t;
        frame.timestamp = t / scene.fps;
        frame.rgb = images.rgb;
        apply_image_noise(frame.rgb, scene.sensor, rng);
        frame.depth = apply_depth_sensor(images.depth, scene.sensor, rng);
        writer.write_frame(frame, images.labels);
        if (progress) progress("simulate", t + 1, sim.num_frames());
    }
    writer.write_ground_truth(sim.ground_truth());
    writer.finish();
    SimulateResult result;
    result.frames_written = sim.num_frames();
    result.ground_truth = sim.ground_truth();
    return result;
}

}  // namespace

fs::path find_data_dir(const std::string& preferred) {
    if (!preferred.empty()) return preferred;
    if (const char* env = std::getenv("ARTICULATE_DATA"); env && fs::is_directory(env)) return env;
    const fs::path beside = fs::path(ARTICULATE_SOURCE_DIR) / ".." / "shared" / "data";
    if (fs::is_directory(beside)) return fs::weakly_canonical(beside);
    return {};
}

Scene resolve_scene(const SimulateOptions& options) {
    if (!options.urdf.empty() && !options.scene.empty())
        throw InputError("", "give either a scene or --urdf, not both");
    if (options.frames < 0) throw InputError("", "--frames must be positive");
    if (options.min_frames_per_joint < 0)
        throw InputError("", "the frames per joint must not be negative");
    if (options.width < 0 || (options.width > 0 && options.width < 16))
        throw InputError("", "--width must be at least 16");
    if (!(options.depth_noise_scale >= 0.0)) throw InputError("", "--noise must be >= 0");
    Scene scene;
    if (!options.urdf.empty()) {
        scene = urdf_showcase_scene(options.urdf, options.urdf_scale, options.frames,
                                    options.min_frames_per_joint);
    } else {
        if (options.scene.empty())
            throw InputError("", "no scene given (a built-in name, a scene file or --urdf)");
        const fs::path data_dir = find_data_dir(options.data_dir);
        if (const auto text = builtin_scene_json(options.scene)) {
            scene = scene_from_json(nlohmann::json::parse(*text), fs::current_path(), data_dir,
                                    "built-in scene '" + options.scene + "'");
        } else if (fs::is_regular_file(options.scene)) {
            const fs::path file(options.scene);
            scene = scene_from_json(io::read_json_file(file), file.parent_path(), data_dir,
                                    file.string());
        } else {
            std::string names;
            for (const auto& n : builtin_scene_names()) names += " " + n;
            throw InputError(options.scene,
                             "neither a built-in scene (" + names.substr(1) + ") nor a scene file");
        }
        if (options.frames > 0) {
            if (scene.tabletop) {
                auto& t = *scene.tabletop;
                t.still_frames = std::max(1, options.frames / 10);
                const int pushes = static_cast<int>(t.pushes.size());
                for (int k = 0; k < pushes; ++k)
                    t.pushes[static_cast<size_t>(k)].frames =
                        std::max(1, (options.frames - t.still_frames) / std::max(1, pushes));
                scene.frames = t.still_frames;
                for (const auto& p : t.pushes) scene.frames += p.frames;
            } else {
                retime(scene, options.frames);
            }
        }
    }
    if (options.width > 0) scene.camera = resized(scene.camera, options.width);
    scene.sensor = scene.sensor.with_noise_scale(options.depth_noise_scale);
    return scene;
}

SimulateResult simulate_to_folder(const SimulateOptions& options, const fs::path& out_dir,
                                  ProgressCallback progress) {
    const auto start = std::chrono::steady_clock::now();
    if (out_dir.empty()) throw InputError("", "no output folder given");
    const Scene scene = resolve_scene(options);
    SimulateResult result = scene.tabletop ? simulate_tabletop(scene, options, out_dir, progress)
                                           : simulate_scripted(scene, options, out_dir, progress);
    result.out_dir = out_dir;
    result.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
}

}  // namespace articulate::sim
