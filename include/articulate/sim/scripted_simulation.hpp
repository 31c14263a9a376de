#pragma once
// A scripted scene (objects whose joint and whole-body motions are given) turned into rigid
// bodies, exact ground truth and rendered frames. Body 0 is everything static (table, fixed
// object bases); each object that moves as a whole starts a body joined to body 0 by a
// disconnected joint; each joint that moves during the sequence starts a body; links fixed to
// a body (or joined by joints that do not move) belong to it.
#include <memory>
#include <vector>

#include "articulate/core/kinematic_model.hpp"
#include "articulate/sim/renderer.hpp"
#include "articulate/sim/scene.hpp"

namespace articulate::sim {

class ScriptedSimulation {
public:
    /// Throws InputError when the scene has no camera view or an object without meshes.
    ScriptedSimulation(Scene scene, const RenderSettings& settings);
    ~ScriptedSimulation();

    int num_frames() const { return scene_.frames; }
    const Scene& scene() const { return scene_; }
    const PinholeCamera& camera() const { return scene_.camera; }
    /// Bodies, T_camera_body per frame and joints (axis, origin in the camera frame of frame 0).
    const KinematicModel& ground_truth() const { return truth_; }
    Pose T_world_camera(int frame) const;

    /// Ideal colour, depth [m] and body-id labels of a frame (no sensor model).
    RenderImages render(int frame);
    /// Mesh vertices of a body in the body's frame (the frame of T_camera_body).
    std::vector<Eigen::Vector3d> body_points(int body) const;

private:
    struct Item {
        int object = -1;  ///< -1: table or occluder
        int link = 0;
        int body = 0;
        Mesh mesh;
    };
    Pose T_world_item(const Item& item, int frame) const;
    void assign_bodies();
    void build_ground_truth();

    Scene scene_;
    RenderSettings settings_;
    std::vector<Item> items_;
    std::vector<std::vector<int>> link_body_;       ///< per object, per link
    std::vector<std::pair<int, int>> body_source_;  ///< per body: (object, link); (-1, -1) static
    KinematicModel truth_;
    std::unique_ptr<Renderer> renderer_;
};

}  // namespace articulate::sim
