#include "articulate/sim/procedural_objects.hpp"

#include <cmath>

#include "articulate/core/error.hpp"

namespace articulate::sim {

namespace {

using V3 = Eigen::Vector3d;
using C3 = Eigen::Vector3f;

int add_link(ArticulatedObject& o, const std::string& name) {
    o.links.push_back(name);
    return static_cast<int>(o.links.size()) - 1;
}

int add_joint(ArticulatedObject& o, const std::string& name, JointType type, int parent,
              const V3& origin, const V3& axis, double lo, double hi) {
    ObjectJoint j;
    j.name = name;
    j.type = type;
    j.parent = parent;
    j.child = add_link(o, name);
    j.T_parent_joint = Pose::Identity();
    j.T_parent_joint.translation() = origin;
    j.axis = axis.normalized();
    j.limits = std::array<double, 2>{lo, hi};
    o.joints.push_back(j);
    return j.child;
}

void add_wheel(ArticulatedObject& o, int link, double radius, double width, const C3& colour) {
    // Cylinder along the link's y axis (the axle).
    Pose T = Pose::Identity();
    T.linear() = Eigen::AngleAxisd(M_PI / 2, V3::UnitX()).toRotationMatrix();
    o.meshes.push_back({link, transformed(make_cylinder(radius, width, 24, colour), T)});
}

ArticulatedObject box_with_lid() {
    ArticulatedObject o;
    o.name = "box";
    add_link(o, "body");
    const C3 c(0.75f, 0.55f, 0.35f);
    const double w = 0.30, d = 0.20, h = 0.15, t = 0.01;
    add_cuboid(o, 0, {0, 0, t / 2}, {w, d, t}, c);
    add_cuboid(o, 0, {0, -d / 2 + t / 2, h / 2}, {w, t, h}, c);
    add_cuboid(o, 0, {0, d / 2 - t / 2, h / 2}, {w, t, h}, c);
    add_cuboid(o, 0, {-w / 2 + t / 2, 0, h / 2}, {t, d - 2 * t, h}, c);
    add_cuboid(o, 0, {w / 2 - t / 2, 0, h / 2}, {t, d - 2 * t, h}, c);
    // Lid hinged along the back top edge; positive angles open it upwards.
    const int lid =
        add_joint(o, "lid", JointType::Revolute, 0, {0, d / 2, h + 0.002}, -V3::UnitX(), 0.0, 2.0);
    add_cuboid(o, lid, {0, -d / 2, t / 2}, {w + 0.004, d + 0.004, t}, {0.55f, 0.35f, 0.25f});
    return o;
}

ArticulatedObject drawer_cabinet() {
    ArticulatedObject o;
    o.name = "drawer_cabinet";
    add_link(o, "carcass");
    const C3 c(0.8f, 0.8f, 0.75f);
    const double w = 0.50, d = 0.40, h = 0.52, t = 0.02;
    add_cuboid(o, 0, {0, 0, t / 2}, {w, d, t}, c);
    add_cuboid(o, 0, {0, 0, h - t / 2}, {w, d, t}, c);
    add_cuboid(o, 0, {-w / 2 + t / 2, 0, h / 2}, {t, d, h - 2 * t}, c);
    add_cuboid(o, 0, {w / 2 - t / 2, 0, h / 2}, {t, d, h - 2 * t}, c);
    add_cuboid(o, 0, {0, d / 2 - t / 2, h / 2}, {w - 2 * t, t, h - 2 * t}, c);
    add_cuboid(o, 0, {0, 0, h / 2}, {w - 2 * t, d - 2 * t, t}, c);  // divider
    // Two drawers sliding out along -y (towards the camera); value = opening [m].
    const double inner_w = w - 2 * t - 0.01, bay_h = (h - 3 * t) / 2, depth = d - 0.06;
    for (int k = 0; k < 2; ++k) {
        const double z0 = t + k * (bay_h + t);
        const std::string name = k == 0 ? "drawer_bottom" : "drawer_top";
        const int dr =
            add_joint(o, name, JointType::Prismatic, 0, {0, -d / 2, z0}, -V3::UnitY(), 0.0, 0.30);
        const C3 front = k == 0 ? C3(0.35f, 0.5f, 0.75f) : C3(0.75f, 0.4f, 0.35f);
        add_cuboid(o, dr, {0, -0.012, bay_h / 2}, {w - 0.004, 0.02, bay_h - 0.004}, front);
        add_cuboid(o, dr, {0, -0.05, bay_h * 0.55}, {0.12, 0.03, 0.02}, {0.2f, 0.2f, 0.2f});
        const C3 in(0.7f, 0.65f, 0.55f);
        add_cuboid(o, dr, {0, depth / 2, 0.008}, {inner_w, depth, 0.01}, in);
        add_cuboid(o, dr, {-inner_w / 2 + 0.005, depth / 2, bay_h * 0.4},
                   {0.01, depth, bay_h * 0.7}, in);
        add_cuboid(o, dr, {inner_w / 2 - 0.005, depth / 2, bay_h * 0.4}, {0.01, depth, bay_h * 0.7},
                   in);
        add_cuboid(o, dr, {0, depth - 0.005, bay_h * 0.4}, {inner_w - 0.02, 0.01, bay_h * 0.7}, in);
    }
    return o;
}

ArticulatedObject door() {
    ArticulatedObject o;
    o.name = "door";
    add_link(o, "frame");
    const C3 c(0.55f, 0.5f, 0.45f);
    const double w = 0.70, h = 1.10, t = 0.05;
    add_cuboid(o, 0, {-w / 2 - t / 2, 0, h / 2}, {t, 0.08, h}, c);
    add_cuboid(o, 0, {w / 2 + t / 2, 0, h / 2}, {t, 0.08, h}, c);
    add_cuboid(o, 0, {0, 0, h + t / 2}, {w + 2 * t, 0.08, t}, c);
    // Panel hinged at its left edge about the vertical; positive angles swing it towards -y.
    const int panel =
        add_joint(o, "door", JointType::Revolute, 0, {-w / 2, 0, 0}, -V3::UnitZ(), 0.0, 1.6);
    add_cuboid(o, panel, {w / 2 - 0.001, 0, h / 2}, {w - 0.006, 0.03, h - 0.006},
               {0.8f, 0.65f, 0.45f});
    add_cuboid(o, panel, {w - 0.08, -0.03, h * 0.48}, {0.10, 0.03, 0.03}, {0.25f, 0.25f, 0.3f});
    return o;
}

ArticulatedObject laptop() {
    ArticulatedObject o;
    o.name = "laptop";
    add_link(o, "base");
    const double w = 0.34, d = 0.24, t = 0.02;
    add_cuboid(o, 0, {0, 0, t / 2}, {w, d, t}, {0.6f, 0.6f, 0.65f});
    // Lid hinged at the back edge of the base; 0 = closed, positive angles open it.
    const int lid =
        add_joint(o, "lid", JointType::Revolute, 0, {0, d / 2, t + 0.001}, -V3::UnitX(), 0.0, 2.0);
    add_cuboid(o, lid, {0, -d / 2, 0.006}, {w, d, 0.012}, {0.3f, 0.35f, 0.45f});
    return o;
}

ArticulatedObject book() {
    ArticulatedObject o;
    o.name = "book";
    add_link(o, "left_panel");
    const double w = 0.20, d = 0.28, t = 0.01;
    add_cuboid(o, 0, {-w / 2, 0, t / 2}, {w, d, t}, {0.7f, 0.3f, 0.3f});
    // Right panel hinged at the spine (along y on the top face of the left panel);
    // 0 = flat open, pi = folded onto the left panel.
    const int right =
        add_joint(o, "fold", JointType::Revolute, 0, {0, 0, t}, -V3::UnitY(), 0.0, 3.0);
    add_cuboid(o, right, {w / 2 + 0.002, 0, -t / 2}, {w, d, t}, {0.3f, 0.4f, 0.7f});
    return o;
}

ArticulatedObject truck() {
    ArticulatedObject o;
    o.name = "truck";
    add_link(o, "body");
    const double r = 0.04;
    add_cuboid(o, 0, {0, 0, r + 0.03}, {0.32, 0.14, 0.05}, {0.8f, 0.2f, 0.2f});
    add_cuboid(o, 0, {0.10, 0, r + 0.09}, {0.10, 0.13, 0.08}, {0.9f, 0.8f, 0.2f});
    add_cuboid(o, 0, {-0.06, 0, r + 0.08}, {0.18, 0.13, 0.05}, {0.3f, 0.6f, 0.3f});
    // Two axles about y: rolling along +x by s turns them by s / r about +y.
    for (int k = 0; k < 2; ++k) {
        const double x = k == 0 ? 0.10 : -0.10;
        const int wheel = add_joint(o, k == 0 ? "wheel_front" : "wheel_rear", JointType::Revolute,
                                    0, {x, 0, r}, V3::UnitY(), -100.0, 100.0);
        add_wheel(o, wheel, r, 0.18, {0.15f, 0.15f, 0.15f});
    }
    return o;
}

ArticulatedObject shelf() {
    ArticulatedObject o;
    o.name = "shelf";
    add_link(o, "frame");
    const double w = 0.40, d = 0.30, h = 0.60, r = 0.03, t = 0.02, z0 = 2 * r + 0.005;
    const C3 c(0.6f, 0.45f, 0.3f);
    add_cuboid(o, 0, {-w / 2 + t / 2, 0, z0 + h / 2}, {t, d, h}, c);
    add_cuboid(o, 0, {w / 2 - t / 2, 0, z0 + h / 2}, {t, d, h}, c);
    add_cuboid(o, 0, {0, d / 2 - t / 2, z0 + h / 2}, {w - 2 * t, t, h}, c);
    for (int k = 0; k < 3; ++k)
        add_cuboid(o, 0, {0, 0, z0 + t / 2 + k * (h - t) / 2}, {w - 2 * t, d - t - 0.002, t}, c);
    for (int k = 0; k < 2; ++k) {
        const double x = k == 0 ? w / 2 - 0.05 : -w / 2 + 0.05;
        const int wheel = add_joint(o, k == 0 ? "wheel_right" : "wheel_left", JointType::Revolute,
                                    0, {x, 0, r}, V3::UnitY(), -100.0, 100.0);
        add_wheel(o, wheel, r, d - 0.02, {0.15f, 0.15f, 0.15f});
    }
    return o;
}

}  // namespace

std::vector<std::string> procedural_object_names() {
    return {"box", "drawer_cabinet", "door", "laptop", "book", "truck", "shelf"};
}

ArticulatedObject make_procedural_object(const std::string& kind) {
    if (kind == "box") return box_with_lid();
    if (kind == "drawer_cabinet") return drawer_cabinet();
    if (kind == "door") return door();
    if (kind == "laptop") return laptop();
    if (kind == "book") return book();
    if (kind == "truck") return truck();
    if (kind == "shelf") return shelf();
    std::string names;
    for (const auto& n : procedural_object_names()) names += " " + n;
    throw InputError("", "unknown built-in object '" + kind + "' (known:" + names + ")");
}

}  // namespace articulate::sim
