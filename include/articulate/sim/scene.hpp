#pragma once
// A simulated scene: articulated objects on a table with scripted joint and object motion, a
// camera (fixed or moving), lights, an optional moving occluder and the sensor model; or a
// tabletop physics scene (free boxes and cylinders pushed by a pusher, simulated by MuJoCo).
// Read from the JSON format of docs/sim.md; the built-in scenes are written in the same format.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "articulate/core/camera.hpp"
#include "articulate/sim/articulated_object.hpp"
#include "articulate/sim/renderer.hpp"
#include "articulate/sim/sensor_model.hpp"

namespace articulate::sim {

/// A value over time: piecewise linear between (frame, value) keys, constant outside them.
struct Keyframes {
    std::vector<std::pair<double, double>> keys;  ///< sorted by frame
    double at(double frame) const;
    bool moves() const;  ///< the value is not constant over the keys
};

struct JointMotion {
    int joint = 0;    ///< index into the object's joints
    Keyframes value;  ///< [rad] or [m], absolute joint position
};

/// Motion of a whole object on the table: a translation (world frame) and a turn about the
/// world z axis through the object's origin, both relative to its initial pose.
struct ObjectMotion {
    Keyframes dx, dy, dz;  ///< [m]
    Keyframes yaw;         ///< [rad]
    bool moves() const { return dx.moves() || dy.moves() || dz.moves() || yaw.moves(); }
    Pose at(double frame, const Pose& T_world_object0) const;
};

struct SceneObject {
    std::string name;
    ArticulatedObject model;
    Pose T_world_object = Pose::Identity();  ///< at frame 0
    ObjectMotion motion;
    std::vector<JointMotion> joints;  ///< joints without motion stay at their rest position
};

/// A moving cuboid (a simple arm or hand) drawn with label 0, not part of the ground truth.
struct Occluder {
    Eigen::Vector3d size{0.07, 0.07, 0.6};  ///< [m]; the long side (z) points towards `direction`
    Eigen::Vector3d direction{0.0, -0.3, 1.0};  ///< from the tip towards the shoulder, world frame
    Keyframes x, y, z;                          ///< [m] tip position, world frame
};

struct CameraPath {
    Keyframes x, y, z;                 ///< [m] position, world frame
    Keyframes look_x, look_y, look_z;  ///< [m] point looked at
    Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
    Pose T_world_camera(double frame) const;  ///< optical frame: x right, y down, z forward
};

struct TabletopSpec {
    int layout = 5;  ///< make_clutter_scene index
    struct Push {
        int object = 1;                      ///< object id to push
        Eigen::Vector3d direction{1, 0, 0};  ///< table frame, horizontal
        double distance = 0.1;               ///< [m]
        int frames = 30;
    };
    std::vector<Push> pushes;
    int still_frames = 5;  ///< frames before the first push
};

struct Scene {
    std::string name;
    int frames = 60;
    double fps = 30.0;
    PinholeCamera camera;
    CameraPath camera_path;
    bool auto_camera = false;  ///< choose the view that sees the moving parts best
    /// Light directions (towards the light) in the world frame: default from above, in front.
    Lighting lighting{0.35, {Light{Eigen::Vector3d(0.3, -0.5, 1.0), 0.65}}};
    double lighting_change = 0.0;  ///< relative change of the light intensity over the sequence
    bool table = true;
    Eigen::Vector3d table_size{1.2, 0.8, 0.04};  ///< [m]; top face at z = 0
    std::vector<SceneObject> objects;
    std::optional<Occluder> occluder;
    SensorConfig sensor;
    std::optional<TabletopSpec> tabletop;  ///< a physics scene instead of scripted objects
};

/// Parses a scene. Relative URDF paths resolve against `base_dir`, paths starting with "data:"
/// against `data_dir`. Throws InputError(source, problem).
Scene scene_from_json(const nlohmann::json& j, const std::filesystem::path& base_dir,
                      const std::filesystem::path& data_dir, const std::string& source);

/// Names and JSON text of the built-in scenes.
std::vector<std::string> builtin_scene_names();
std::optional<std::string> builtin_scene_json(const std::string& name);

/// The scene `articulate simulate --urdf FILE` renders: every movable joint through a good part
/// of its range, one after another and then together, seen by an automatically placed camera.
/// `frames` = 0: 30 frames for each joint's out-and-back and 30 for all of them together; else
/// that many frames, but at least `min_frames_per_joint` for each of those segments.
Scene urdf_showcase_scene(const std::filesystem::path& urdf, double scale = 1.0, int frames = 0,
                          int min_frames_per_joint = 0);

}  // namespace articulate::sim
