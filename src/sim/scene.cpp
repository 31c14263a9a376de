#include "articulate/sim/scene.hpp"

#include <algorithm>
#include <cmath>

#include "articulate/core/error.hpp"
#include "articulate/io/camera_io.hpp"
#include "articulate/sim/look_at.hpp"
#include "articulate/sim/procedural_objects.hpp"
#include "articulate/sim/urdf_object.hpp"
#include "builtin_scenes.hpp"

namespace articulate::sim {

namespace fs = std::filesystem;
using nlohmann::json;

double Keyframes::at(double frame) const {
    if (keys.empty()) return 0.0;
    if (frame <= keys.front().first) return keys.front().second;
    if (frame >= keys.back().first) return keys.back().second;
    const auto hi = std::upper_bound(keys.begin(), keys.end(), frame,
                                     [](double f, const auto& k) { return f < k.first; });
    const auto lo = hi - 1;
    const double s = (frame - lo->first) / (hi->first - lo->first);
    return lo->second + s * (hi->second - lo->second);
}

bool Keyframes::moves() const {
    for (const auto& k : keys)
        if (std::abs(k.second - keys.front().second) > 1e-12) return true;
    return false;
}

Pose ObjectMotion::at(double frame, const Pose& T_world_object0) const {
    Pose T = Pose::Identity();
    T.linear() = Eigen::AngleAxisd(yaw.at(frame), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    // Turn about the object's own origin, then shift it.
    Pose out = T_world_object0;
    out.linear() = T.linear() * T_world_object0.linear();
    out.translation() =
        T_world_object0.translation() + Eigen::Vector3d(dx.at(frame), dy.at(frame), dz.at(frame));
    return out;
}

Pose CameraPath::T_world_camera(double frame) const {
    return look_at(Eigen::Vector3d(x.at(frame), y.at(frame), z.at(frame)),
                   Eigen::Vector3d(look_x.at(frame), look_y.at(frame), look_z.at(frame)), up);
}

namespace {

Eigen::Vector3d vec3(const json& j) {
    if (!j.is_array() || j.size() != 3) throw std::invalid_argument("expected [x, y, z]");
    return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

Keyframes keys_from_pairs(const json& j) {
    Keyframes k;
    for (const auto& e : j) {
        if (!e.is_array() || e.size() != 2)
            throw std::invalid_argument("expected [frame, value] pairs");
        k.keys.emplace_back(e[0].get<double>(), e[1].get<double>());
    }
    std::stable_sort(k.keys.begin(), k.keys.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    return k;
}

// A path of {"frame": f, "<field>": [x, y, z]} entries into three keyframe tracks.
void vector_track(const json& path, const std::string& field, Keyframes& x, Keyframes& y,
                  Keyframes& z) {
    for (const auto& e : path) {
        const Eigen::Vector3d v = vec3(e.at(field));
        const double f = e.value("frame", 0.0);
        x.keys.emplace_back(f, v.x());
        y.keys.emplace_back(f, v.y());
        z.keys.emplace_back(f, v.z());
    }
    for (auto* k : {&x, &y, &z})
        std::stable_sort(k->keys.begin(), k->keys.end(),
                         [](const auto& a, const auto& b) { return a.first < b.first; });
}

Keyframes constant(double v) { return Keyframes{{{0.0, v}}}; }

fs::path resolve(const std::string& path, const fs::path& base_dir, const fs::path& data_dir,
                 const std::string& source) {
    if (path.rfind("data:", 0) == 0) {
        if (data_dir.empty())
            throw InputError(source, "'" + path +
                                         "' needs the shared data folder: set "
                                         "ARTICULATE_DATA or pass its location");
        return data_dir / path.substr(5);
    }
    const fs::path p(path);
    return p.is_absolute() ? p : base_dir / p;
}

// Places the object so that its rest-pose bounding box is centred on `position` in x and y and
// stands on `position`'s height.
Pose place_on(const ArticulatedObject& model, const Eigen::Vector3d& position, double yaw) {
    Pose R = Pose::Identity();
    R.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const auto T_root_link = model.link_poses(model.rest_positions());
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
    for (const auto& m : model.meshes)
        for (const auto& p : m.mesh.positions) {
            const Eigen::Vector3d q =
                R * (T_root_link[static_cast<size_t>(m.link)] * p.cast<double>());
            lo = lo.cwiseMin(q);
            hi = hi.cwiseMax(q);
        }
    if (lo.x() > hi.x()) lo = hi = Eigen::Vector3d::Zero();
    Pose T = R;
    T.translation() =
        position - Eigen::Vector3d(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), lo.z());
    return T;
}

SceneObject parse_object(const json& j, const fs::path& base_dir, const fs::path& data_dir,
                         const std::string& source) {
    SceneObject o;
    const double scale = j.value("scale", 1.0);
    if (j.contains("builtin")) {
        o.model = make_procedural_object(j.at("builtin").get<std::string>());
        if (scale != 1.0) throw InputError(source, "'scale' applies to URDF objects only");
    } else if (j.contains("urdf")) {
        o.model =
            load_urdf(resolve(j.at("urdf").get<std::string>(), base_dir, data_dir, source), scale);
    } else {
        throw InputError(source, "each object needs \"builtin\" or \"urdf\"");
    }
    o.name = j.value("name", o.model.name);
    const Eigen::Vector3d position =
        j.contains("position") ? vec3(j["position"]) : Eigen::Vector3d::Zero();
    o.T_world_object = place_on(o.model, position, j.value("yaw", 0.0));
    if (j.contains("motion")) {
        for (const auto& e : j["motion"]) {
            const double f = e.value("frame", 0.0);
            const Eigen::Vector3d d =
                e.contains("position") ? vec3(e["position"]) : Eigen::Vector3d::Zero();
            o.motion.dx.keys.emplace_back(f, d.x());
            o.motion.dy.keys.emplace_back(f, d.y());
            o.motion.dz.keys.emplace_back(f, d.z());
            o.motion.yaw.keys.emplace_back(f, e.value("yaw", 0.0));
        }
        for (auto* k : {&o.motion.dx, &o.motion.dy, &o.motion.dz, &o.motion.yaw})
            std::stable_sort(k->keys.begin(), k->keys.end(),
                             [](const auto& a, const auto& b) { return a.first < b.first; });
    }
    if (j.contains("joints")) {
        for (const auto& [name, keys] : j["joints"].items()) {
            const int index = o.model.find_joint(name);
            if (index < 0 || !o.model.joints[static_cast<size_t>(index)].movable()) {
                std::string known;
                for (int m : o.model.movable_joints())
                    known += " " + o.model.joints[static_cast<size_t>(m)].name;
                throw InputError(source, "object '" + o.name + "' has no movable joint '" + name +
                                             "' (movable:" + known + ")");
            }
            o.joints.push_back({index, keys_from_pairs(keys)});
        }
    }
    return o;
}

void parse_camera(const json& j, Scene& s) {
    json intrinsics = j;
    for (const char* k : {"position", "look_at", "up", "path", "auto"}) intrinsics.erase(k);
    if (!intrinsics.empty()) s.camera = io::camera_from_json(intrinsics, s.name);
    s.auto_camera = j.value("auto", false);
    if (j.contains("up")) s.camera_path.up = vec3(j["up"]);
    if (j.contains("path")) {
        vector_track(j["path"], "position", s.camera_path.x, s.camera_path.y, s.camera_path.z);
        vector_track(j["path"], "look_at", s.camera_path.look_x, s.camera_path.look_y,
                     s.camera_path.look_z);
    } else {
        const Eigen::Vector3d p =
            j.contains("position") ? vec3(j["position"]) : Eigen::Vector3d(0, -1.2, 0.8);
        const Eigen::Vector3d t =
            j.contains("look_at") ? vec3(j["look_at"]) : Eigen::Vector3d(0, 0, 0.2);
        s.camera_path.x = constant(p.x());
        s.camera_path.y = constant(p.y());
        s.camera_path.z = constant(p.z());
        s.camera_path.look_x = constant(t.x());
        s.camera_path.look_y = constant(t.y());
        s.camera_path.look_z = constant(t.z());
    }
}

void parse_sensor(const json& j, SensorConfig& c) {
    c.focal_length = j.value("focal_length", c.focal_length);
    c.baseline = j.value("baseline", c.baseline);
    c.disparity_step = j.value("disparity_step", c.disparity_step);
    c.min_range = j.value("min_range", c.min_range);
    c.max_range = j.value("max_range", c.max_range);
    c.edge_shadow = j.value("edge_shadow", c.edge_shadow);
    c.disparity_noise = j.value("disparity_noise", c.disparity_noise);
    c.image_noise = j.value("image_noise", c.image_noise);
}

void parse_tabletop(const json& j, Scene& s) {
    TabletopSpec t;
    t.layout = j.value("layout", t.layout);
    t.still_frames = j.value("still_frames", t.still_frames);
    if (j.contains("pushes"))
        for (const auto& p : j["pushes"]) {
            TabletopSpec::Push push;
            push.object = p.value("object", push.object);
            if (p.contains("direction")) push.direction = vec3(p["direction"]);
            push.distance = p.value("distance", push.distance);
            push.frames = p.value("frames", push.frames);
            t.pushes.push_back(push);
        }
    int frames = t.still_frames;
    for (const auto& p : t.pushes) frames += p.frames;
    s.frames = frames;
    s.tabletop = t;
}

}  // namespace

Scene scene_from_json(const json& j, const fs::path& base_dir, const fs::path& data_dir,
                      const std::string& source) {
    Scene s;
    try {
        if (!j.is_object()) throw InputError(source, "a scene is a JSON object");
        s.name = j.value("name", fs::path(source).stem().string());
        s.frames = j.value("frames", s.frames);
        s.fps = j.value("fps", s.fps);
        parse_camera(j.value("camera", json::object()), s);
        if (j.contains("lights")) {
            s.lighting.lights.clear();
            for (const auto& l : j["lights"])
                s.lighting.lights.push_back({vec3(l.at("direction")), l.value("intensity", 0.65)});
        }
        s.lighting.ambient = j.value("ambient", s.lighting.ambient);
        s.lighting_change = j.value("lighting_change", 0.0);
        if (j.contains("table")) {
            if (j["table"].is_boolean())
                s.table = j["table"].get<bool>();
            else if (j["table"].contains("size"))
                s.table_size = vec3(j["table"]["size"]);
        }
        if (j.contains("sensor")) parse_sensor(j["sensor"], s.sensor);
        if (j.contains("objects"))
            for (const auto& o : j["objects"])
                s.objects.push_back(parse_object(o, base_dir, data_dir, source));
        if (j.contains("occluder")) {
            const auto& o = j["occluder"];
            Occluder occ;
            if (o.contains("size")) occ.size = vec3(o["size"]);
            if (o.contains("direction")) occ.direction = vec3(o["direction"]);
            vector_track(o.at("path"), "position", occ.x, occ.y, occ.z);
            s.occluder = occ;
        }
        if (j.contains("tabletop")) parse_tabletop(j["tabletop"], s);
    } catch (const json::exception& e) {
        throw InputError(source, std::string("malformed scene: ") + e.what());
    } catch (const std::invalid_argument& e) {
        throw InputError(source, std::string("malformed scene: ") + e.what());
    }
    if (s.frames < 1) throw InputError(source, "'frames' must be at least 1");
    if (!(s.fps > 0.0)) throw InputError(source, "'fps' must be positive");
    std::string why;
    if (!s.sensor.is_valid(&why)) throw InputError(source, "sensor: " + why);
    return s;
}

std::vector<std::string> builtin_scene_names() {
    std::vector<std::string> names;
    for (const auto& [name, text] : detail::builtin_scenes()) names.push_back(name);
    return names;
}

std::optional<std::string> builtin_scene_json(const std::string& name) {
    for (const auto& [n, text] : detail::builtin_scenes())
        if (n == name) return std::string(text);
    return std::nullopt;
}

Scene urdf_showcase_scene(const fs::path& urdf, double scale, int frames,
                          int min_frames_per_joint) {
    Scene s;
    s.name = urdf.parent_path().filename().string();
    SceneObject o;
    o.model = load_urdf(urdf, scale);
    o.name = o.model.name;
    o.T_world_object = place_on(o.model, Eigen::Vector3d::Zero(), 0.0);
    const std::vector<int> movable = o.model.movable_joints();
    if (movable.empty())
        throw InputError(urdf.string(), "the model has no movable joint to animate");
    const int segments = static_cast<int>(movable.size()) + 1;
    if (frames > 0) frames = std::max(frames, min_frames_per_joint * segments);
    const double seg = frames > 0 ? static_cast<double>(frames) / segments : 30.0;
    s.frames = frames > 0 ? frames : static_cast<int>(seg * segments);
    const auto rest = o.model.rest_positions();
    // Each joint alone, out and back, then all together out and back. Targets: 60 % of the way
    // from the rest position to the farther limit (unlimited: a quarter turn or 20 cm).
    for (size_t k = 0; k < movable.size(); ++k) {
        const auto& joint = o.model.joints[static_cast<size_t>(movable[k])];
        const double r = rest[static_cast<size_t>(movable[k])];
        double target = r + (joint.type == JointType::Revolute ? M_PI / 2 : 0.2 * scale);
        if (joint.limits) {
            const auto [lo, hi] = *joint.limits;
            target = r + 0.6 * ((hi - r) >= (r - lo) ? hi - r : lo - r);
        }
        const double a = seg * static_cast<double>(k), b = seg * static_cast<double>(segments - 1);
        Keyframes keys{{{a, r},
                        {a + seg / 2, target},
                        {a + seg, r},
                        {b, r},
                        {b + seg / 2, target},
                        {b + seg - 1, r}}};
        o.joints.push_back({movable[k], keys});
    }
    // A floor rather than a table: PartNet-Mobility models are furniture-sized.
    s.table_size = Eigen::Vector3d(4.0, 4.0, 0.04);
    s.objects.push_back(std::move(o));
    s.auto_camera = true;
    return s;
}

}  // namespace articulate::sim
