#include "articulate/sim/scripted_simulation.hpp"

#include <cmath>

#include "articulate/core/error.hpp"

namespace articulate::sim {

namespace {

constexpr int kTable = 0;     // link index of the table item (object -1)
constexpr int kOccluder = 1;  // link index of the occluder item (object -1)

std::vector<double> joint_positions(const SceneObject& o, double frame) {
    std::vector<double> q = o.model.rest_positions();
    for (const auto& m : o.joints) q[static_cast<size_t>(m.joint)] = m.value.at(frame);
    return q;
}

Keyframes constant(double v) { return Keyframes{{{0.0, v}}}; }

}  // namespace

ScriptedSimulation::ScriptedSimulation(Scene scene, const RenderSettings& settings)
    : scene_(std::move(scene)), settings_(settings) {
    if (scene_.table) {
        Item t;
        t.link = kTable;
        Pose T = Pose::Identity();
        T.translation() = Eigen::Vector3d(0, 0, -0.5 * scene_.table_size.z());
        t.mesh = transformed(make_cuboid(scene_.table_size, {0.75f, 0.62f, 0.45f}), T);
        items_.push_back(std::move(t));
    }
    if (scene_.occluder) {
        Item o;
        o.link = kOccluder;
        Pose T = Pose::Identity();
        T.translation() = Eigen::Vector3d(0, 0, 0.5 * scene_.occluder->size.z());
        o.mesh = transformed(make_cuboid(scene_.occluder->size, {0.85f, 0.65f, 0.5f}), T);
        items_.push_back(std::move(o));
    }
    for (size_t i = 0; i < scene_.objects.size(); ++i) {
        if (scene_.objects[i].model.meshes.empty())
            throw InputError(scene_.name, "object '" + scene_.objects[i].name + "' has no meshes");
        for (const auto& m : scene_.objects[i].model.meshes)
            items_.push_back({static_cast<int>(i), m.link, 0, m.mesh});
    }
    assign_bodies();

    if (scene_.auto_camera) {
        // Try views round the objects and keep the one that sees the moving bodies best over
        // the sequence (rendered at 1/8 resolution).
        Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
        for (const auto& item : items_) {
            if (item.object < 0) continue;
            const Pose T = T_world_item(item, 0);
            for (const auto& p : item.mesh.positions) {
                const Eigen::Vector3d w = T * p.cast<double>();
                lo = lo.cwiseMin(w);
                hi = hi.cwiseMax(w);
            }
        }
        const Eigen::Vector3d centre = 0.5 * (lo + hi);
        const double radius = 0.5 * (hi - lo).norm();
        const auto& c = scene_.camera;
        const double half_fov =
            std::min(std::atan(0.5 * c.width / c.fx), std::atan(0.5 * c.height / c.fy));
        const double distance = 1.15 * radius / std::sin(half_fov);
        PinholeCamera small = c;
        small.width = std::max(8, c.width / 8);
        small.height = std::max(6, c.height / 8);
        small.fx = c.fx * small.width / c.width;
        small.fy = c.fy * small.height / c.height;
        small.cx = (c.cx + 0.5) * small.width / c.width - 0.5;
        small.cy = (c.cy + 0.5) * small.height / c.height - 0.5;
        Scene probe = scene_;
        probe.camera = small;
        probe.auto_camera = false;
        RenderSettings flat = settings_;
        flat.procedural_texture = false;
        ScriptedSimulation sim(probe, flat);
        double best = -1.0;
        Eigen::Vector3d best_position = centre + Eigen::Vector3d(0, -distance, 0);
        for (double elevation : {20.0, 35.0, 50.0}) {
            for (int k = 0; k < 8; ++k) {
                const double az = k * M_PI / 4, el = elevation * M_PI / 180;
                const Eigen::Vector3d p =
                    centre + distance * Eigen::Vector3d(std::cos(el) * std::cos(az),
                                                        std::cos(el) * std::sin(az), std::sin(el));
                sim.scene_.camera_path.x = constant(p.x());
                sim.scene_.camera_path.y = constant(p.y());
                sim.scene_.camera_path.z = constant(p.z());
                sim.scene_.camera_path.look_x = constant(centre.x());
                sim.scene_.camera_path.look_y = constant(centre.y());
                sim.scene_.camera_path.look_z = constant(centre.z());
                // Square root of each moving body's pixel count: a view that shows every
                // body beats one that shows a single large one.
                double score = 0;
                std::vector<int> count(sim.body_source_.size());
                for (int f : {0, scene_.frames / 4, scene_.frames / 2, 3 * scene_.frames / 4,
                              scene_.frames - 1}) {
                    const cv::Mat labels = sim.render(f).labels;
                    std::fill(count.begin(), count.end(), 0);
                    for (auto it = labels.begin<uint16_t>(); it != labels.end<uint16_t>(); ++it)
                        if (*it > 0 && *it < count.size()) ++count[*it];
                    for (int n : count) score += std::sqrt(static_cast<double>(n));
                }
                if (score > best) {
                    best = score;
                    best_position = p;
                }
            }
        }
        scene_.camera_path.x = constant(best_position.x());
        scene_.camera_path.y = constant(best_position.y());
        scene_.camera_path.z = constant(best_position.z());
        scene_.camera_path.look_x = constant(centre.x());
        scene_.camera_path.look_y = constant(centre.y());
        scene_.camera_path.look_z = constant(centre.z());
        scene_.auto_camera = false;
    }
    build_ground_truth();
}

ScriptedSimulation::~ScriptedSimulation() = default;

Pose ScriptedSimulation::T_world_camera(int frame) const {
    return scene_.camera_path.T_world_camera(frame);
}

Pose ScriptedSimulation::T_world_item(const Item& item, int frame) const {
    if (item.object < 0) {
        if (item.link == kTable || !scene_.occluder) return Pose::Identity();
        const auto& occ = *scene_.occluder;
        Pose T = Pose::Identity();
        T.linear() =
            Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), occ.direction.normalized())
                .toRotationMatrix();
        T.translation() = Eigen::Vector3d(occ.x.at(frame), occ.y.at(frame), occ.z.at(frame));
        return T;
    }
    const auto& o = scene_.objects[static_cast<size_t>(item.object)];
    const auto T_root_link = o.model.link_poses(joint_positions(o, frame));
    return o.motion.at(frame, o.T_world_object) * T_root_link[static_cast<size_t>(item.link)];
}

void ScriptedSimulation::assign_bodies() {
    body_source_ = {{-1, -1}};
    link_body_.clear();
    for (size_t i = 0; i < scene_.objects.size(); ++i) {
        const auto& o = scene_.objects[i];
        std::vector<int> body(o.model.links.size(), 0);
        if (o.motion.moves()) {
            body[0] = static_cast<int>(body_source_.size());
            body_source_.emplace_back(static_cast<int>(i), 0);
        }
        std::vector<bool> moving(o.model.joints.size(), false);
        for (const auto& m : o.joints) moving[static_cast<size_t>(m.joint)] = m.value.moves();
        for (size_t j = 0; j < o.model.joints.size(); ++j) {
            const auto& joint = o.model.joints[j];
            if (moving[j]) {
                body[static_cast<size_t>(joint.child)] = static_cast<int>(body_source_.size());
                body_source_.emplace_back(static_cast<int>(i), joint.child);
            } else {
                body[static_cast<size_t>(joint.child)] = body[static_cast<size_t>(joint.parent)];
            }
        }
        link_body_.push_back(body);
    }
    for (auto& item : items_)
        item.body =
            item.object < 0
                ? 0
                : link_body_[static_cast<size_t>(item.object)][static_cast<size_t>(item.link)];
    if (body_source_.size() > 65535) throw InputError(scene_.name, "too many bodies");
}

void ScriptedSimulation::build_ground_truth() {
    truth_ = KinematicModel{};
    const int n = scene_.frames;
    auto T_world_body = [&](int body, int frame) -> Pose {
        const auto [object, link] = body_source_[static_cast<size_t>(body)];
        if (object < 0) return Pose::Identity();
        return T_world_item(Item{object, link, body, {}}, frame);
    };
    for (size_t b = 0; b < body_source_.size(); ++b) {
        Body body;
        body.id = static_cast<int>(b);
        const auto [object, link] = body_source_[b];
        body.name = object < 0 ? "static"
                               : scene_.objects[static_cast<size_t>(object)].name + "/" +
                                     scene_.objects[static_cast<size_t>(object)]
                                         .model.links[static_cast<size_t>(link)];
        for (int t = 0; t < n; ++t)
            body.trajectory.push_back(inverse(T_world_camera(t)) * T_world_body(body.id, t));
        truth_.bodies.push_back(std::move(body));
    }
    const Pose T_camera0_world = inverse(T_world_camera(0));
    for (size_t i = 0; i < scene_.objects.size(); ++i) {
        const auto& o = scene_.objects[i];
        const auto& body = link_body_[i];
        if (body[0] != 0) {
            Joint j;
            j.parent = 0;
            j.child = body[0];
            j.type = JointType::Disconnected;
            j.origin = (T_camera0_world * T_world_body(body[0], 0)).translation();
            j.confidence = 1.0;
            j.probabilities[JointType::Disconnected] = 1.0;
            truth_.joints.push_back(j);
        }
        for (const auto& motion : o.joints) {
            const auto& oj = o.model.joints[static_cast<size_t>(motion.joint)];
            const int child = body[static_cast<size_t>(oj.child)];
            if (!motion.value.moves() || child == body[static_cast<size_t>(oj.parent)]) continue;
            const Pose T_camera0_joint =
                T_camera0_world * T_world_item(Item{static_cast<int>(i), oj.parent, 0, {}}, 0) *
                oj.T_parent_joint;
            Joint j;
            j.parent = body[static_cast<size_t>(oj.parent)];
            j.child = child;
            j.type = oj.type;
            j.axis = (T_camera0_joint.linear() * oj.axis).normalized();
            j.origin = oj.type == JointType::Revolute
                           ? T_camera0_joint.translation()
                           : (T_camera0_world * T_world_body(child, 0)).translation();
            j.confidence = 1.0;
            j.probabilities[oj.type] = 1.0;
            for (int t = 0; t < n; ++t) j.values.push_back(motion.value.at(t));
            j.limits = oj.limits;
            truth_.joints.push_back(j);
        }
    }
}

RenderImages ScriptedSimulation::render(int frame) {
    if (!renderer_) {
        renderer_ = std::make_unique<Renderer>(scene_.camera, settings_);
        for (const auto& item : items_) renderer_->add_mesh(item.mesh);
    }
    const Pose T_camera_world = inverse(T_world_camera(frame));
    std::vector<DrawItem> draw;
    draw.reserve(items_.size());
    for (size_t k = 0; k < items_.size(); ++k) {
        const auto& item = items_[k];
        draw.push_back({static_cast<int>(k), T_camera_world * T_world_item(item, frame),
                        static_cast<uint16_t>(item.body)});
    }
    Lighting lighting = scene_.lighting;
    const double s =
        1.0 + scene_.lighting_change * (scene_.frames > 1 ? frame / (scene_.frames - 1.0) : 0.0);
    lighting.ambient *= s;
    for (auto& l : lighting.lights) {
        l.direction_camera = T_camera_world.linear() * l.direction_camera;  // given in the world
        l.intensity *= s;
    }
    return renderer_->render(draw, lighting);
}

std::vector<Eigen::Vector3d> ScriptedSimulation::body_points(int body) const {
    std::vector<Eigen::Vector3d> points;
    const auto [object, link] = body_source_.at(static_cast<size_t>(body));
    const Pose T_body_world =
        object < 0 ? Pose::Identity() : inverse(T_world_item(Item{object, link, body, {}}, 0));
    for (const auto& item : items_) {
        if (item.body != body || (item.object < 0 && item.link == kOccluder)) continue;
        const Pose T = T_body_world * T_world_item(item, 0);
        for (const auto& p : item.mesh.positions) points.push_back(T * p.cast<double>());
    }
    return points;
}

}  // namespace articulate::sim
