#pragma once
// A table with free boxes and cylinders and a pusher, simulated by MuJoCo and drawn by the
// renderer: the world of the push-point experiments (Bersch et al. 2012). The world frame is
// the table frame: origin at the centre of the table top, z up.
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <random>
#include <string>
#include <vector>

#include "articulate/core/camera.hpp"
#include "articulate/core/frame.hpp"
#include "articulate/core/se3.hpp"
#include "articulate/sim/sensor_model.hpp"

namespace articulate::sim {

struct TabletopObject {
    int id = 1;                 ///< label and body id, >= 1
    std::string shape = "box";  ///< box | cylinder (axis along the object's z)
    Eigen::Vector3d size{0.08, 0.08,
                         0.08};  ///< [m] box edges; cylinder: (diameter, diameter, height)
    Pose T_table_object = Pose::Identity();  ///< centre of the object
    double mass = 0.2;                       ///< [kg]
    Eigen::Vector3f colour{0.7f, 0.7f, 0.7f};
};

struct TabletopScene {
    std::vector<TabletopObject> objects;
    PinholeCamera camera;
    Pose T_world_camera = Pose::Identity();
    Eigen::Vector3d table_size{1.0, 0.8, 0.04};  ///< [m]
    SensorConfig sensor;
    bool textures = true;         ///< procedural textures (false: flat colours)
    double pusher_radius = 0.01;  ///< [m] a vertical finger (capsule)
    double push_speed = 0.1;      ///< [m/s]
    double friction = 0.6;        ///< sliding friction coefficient, objects and table
    double fps = 30.0;            ///< frame rate of the frames push() returns
};

/// Number of layouts make_clutter_scene knows.
int num_clutter_scenes();
/// Layout `index` in [0, num_clutter_scenes()): two touching boxes, a stack, a row of three,
/// box and cylinder, one box hiding another, five mixed objects, cylinders, an L, a stack of
/// three, a 2x2 block. The seed varies sizes, the orientation and the position slightly.
/// Throws std::out_of_range for other indices.
TabletopScene make_clutter_scene(int index, uint64_t seed);

/// The point where a pusher moving along `direction_table` (horizontal) first touches the
/// object, at half the object's height.
Eigen::Vector3d push_contact_point(const TabletopObject& object,
                                   const Eigen::Vector3d& direction_table);

class TabletopWorld {
public:
    /// Builds the MuJoCo model and lets stacked objects settle. Throws std::runtime_error when
    /// MuJoCo or the renderer fail, std::invalid_argument for a bad scene.
    explicit TabletopWorld(const TabletopScene& scene, uint64_t seed = 0);
    ~TabletopWorld();
    TabletopWorld(const TabletopWorld&) = delete;
    TabletopWorld& operator=(const TabletopWorld&) = delete;

    const PinholeCamera& camera() const;
    const Pose& T_world_camera() const;
    /// The current state through the sensor model; labels (CV_16UC1) hold object ids, 0 for the
    /// table, the pusher and the background.
    RgbdFrame render(cv::Mat* labels = nullptr);
    /// Moves the pusher from the contact point along the direction (camera frame; the direction
    /// is projected onto the table plane) by `distance` [m], simulating physics, and returns the
    /// frames rendered during the push. The pusher then withdraws and the objects settle.
    std::vector<RgbdFrame> push(const Eigen::Vector3d& contact_camera,
                                const Eigen::Vector3d& direction_camera, double distance,
                                int num_frames, std::vector<cv::Mat>* labels = nullptr);
    /// Object poses (id, T_table_object) after each frame of the last push.
    const std::vector<std::vector<std::pair<int, Pose>>>& last_push_poses() const;
    void remove_object(int id);
    std::vector<int> object_ids() const;
    /// Throws std::out_of_range for an unknown id.
    Pose T_camera_object(int id) const;
    Pose T_table_object(int id) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace articulate::sim
