#pragma once
// The built-in scenes, written in the scene JSON format of docs/sim.md. World: z up, table top
// at z = 0, objects face -y (towards the cameras). Joint values are absolute, in [rad] or [m].
#include <string>
#include <utility>
#include <vector>

namespace articulate::sim::detail {

inline const std::vector<std::pair<std::string, const char*>>& builtin_scenes() {
    static const std::vector<std::pair<std::string, const char*>> scenes = {
        // Two drawers of a cabinet closing, one after the other.
        {"drawers", R"({
  "name": "drawers", "frames": 70,
  "camera": {"position": [0.45, -1.15, 0.8], "look_at": [0.0, -0.1, 0.22]},
  "objects": [{"builtin": "drawer_cabinet", "position": [0, 0, 0],
               "joints": {"drawer_top": [[0, 0.25], [8, 0.25], [40, 0.0]],
                          "drawer_bottom": [[0, 0.22], [30, 0.22], [65, 0.0]]}}]
})"},
        // A door swinging open in its frame and part of the way back.
        {"door", R"({
  "name": "door", "frames": 60, "table": {"size": [2.0, 2.0, 0.04]},
  "camera": {"position": [0.7, -1.9, 1.0], "look_at": [0.0, -0.2, 0.55]},
  "objects": [{"builtin": "door", "position": [0, 0, 0],
               "joints": {"door": [[0, 0.0], [40, 1.1], [60, 0.8]]}}]
})"},
        // A laptop pushed and turned on the table while its lid opens.
        {"laptop", R"({
  "name": "laptop", "frames": 60,
  "camera": {"position": [0.0, -0.75, 0.6], "look_at": [0.05, 0.0, 0.06]},
  "objects": [{"builtin": "laptop", "position": [-0.05, 0, 0],
               "motion": [{"frame": 0, "position": [0, 0, 0], "yaw": 0},
                          {"frame": 60, "position": [0.15, 0.03, 0], "yaw": 0.4}],
               "joints": {"lid": [[0, 0.4], [60, 1.8]]}}]
})"},
        // A toy truck rolling 30 cm along x; its axles turn by distance / radius (r = 4 cm).
        {"truck", R"({
  "name": "truck", "frames": 60,
  "camera": {"position": [0.0, -0.8, 0.45], "look_at": [0.0, 0.0, 0.06]},
  "objects": [{"builtin": "truck", "position": [-0.15, 0, 0],
               "motion": [{"frame": 0, "position": [0, 0, 0]}, {"frame": 60, "position": [0.3, 0, 0]}],
               "joints": {"wheel_front": [[0, 0], [60, 7.5]], "wheel_rear": [[0, 0], [60, 7.5]]}}]
})"},
        // Two panels hinged like a book: slid across the table, folded, unfolded.
        {"book", R"({
  "name": "book", "frames": 70,
  "camera": {"position": [0.0, -0.7, 0.6], "look_at": [0.05, 0.0, 0.0]},
  "objects": [{"builtin": "book", "position": [0, 0, 0],
               "motion": [{"frame": 0, "position": [0, 0, 0]}, {"frame": 20, "position": [0.1, 0, 0]}],
               "joints": {"fold": [[20, 0.0], [45, 2.6], [70, 0.3]]}}]
})"},
        // PartNet-Mobility cabinet 45213: the door swings open, then the two drawers slide out.
        {"cabinet", R"({
  "name": "cabinet", "frames": 90, "table": {"size": [3.0, 3.0, 0.04]},
  "camera": {"auto": true},
  "objects": [{"urdf": "data:partnet-mobility/CabinetLower/45213/mobility.urdf", "scale": 0.6,
               "joints": {"joint_0": [[0, 0.0], [40, 1.3]],
                          "joint_1": [[35, 0.0], [65, 0.2]],
                          "joint_2": [[55, 0.0], [90, 0.2]]}}]
})"},
        // PartNet-Mobility microwave 7119: the door opens while the turntable turns.
        {"microwave", R"({
  "name": "microwave", "frames": 60,
  "camera": {"auto": true},
  "objects": [{"urdf": "data:partnet-mobility/Microwave/7119/mobility.urdf", "scale": 0.35,
               "joints": {"joint_0": [[0, 0.0], [45, 1.4], [60, 1.4]],
                          "joint_1": [[0, 0.0], [60, 2.0]]}}]
})"},
        // Five boxes and cylinders on a table (touching, stacked, occluding); a pusher moves the
        // first object into the others and MuJoCo computes what happens.
        {"clutter", R"({
  "name": "clutter",
  "tabletop": {"layout": 5, "still_frames": 5,
               "pushes": [{"object": 1, "direction": [1, 0, 0], "distance": 0.12, "frames": 40}]}
})"},
        // A box whose lid opens while an arm reaches across in front of it.
        {"box_occluded", R"({
  "name": "box_occluded", "frames": 60,
  "camera": {"position": [0.0, -0.8, 0.55], "look_at": [0.0, 0.0, 0.08]},
  "objects": [{"builtin": "box", "position": [0, 0, 0],
               "joints": {"lid": [[0, 0.0], [50, 1.5]]}}],
  "occluder": {"size": [0.07, 0.07, 0.6], "direction": [0.3, -0.4, 1.0],
               "path": [{"frame": 0, "position": [-0.35, -0.2, 0.12]},
                        {"frame": 60, "position": [0.3, -0.2, 0.12]}]}
})"},
        // A shelf on wheels rolled across the floor while the camera moves round it; the
        // light dims by 30 %.
        {"shelf", R"({
  "name": "shelf", "frames": 60, "table": {"size": [3.0, 3.0, 0.04]}, "lighting_change": -0.3,
  "camera": {"path": [{"frame": 0, "position": [0.2, -1.4, 0.9], "look_at": [0, 0, 0.3]},
                      {"frame": 60, "position": [0.6, -1.3, 0.8], "look_at": [0.1, 0, 0.3]}]},
  "objects": [{"builtin": "shelf", "position": [-0.1, 0, 0],
               "motion": [{"frame": 0, "position": [0, 0, 0]}, {"frame": 60, "position": [0.24, 0, 0]}],
               "joints": {"wheel_right": [[0, 0], [60, 8.0]], "wheel_left": [[0, 0], [60, 8.0]]}}]
})"},
    };
    return scenes;
}

}  // namespace articulate::sim::detail
