#include "articulate/sim/tabletop.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "articulate/sim/look_at.hpp"
#include "articulate/sim/renderer.hpp"

namespace articulate::sim {

namespace {

constexpr double kTimestep = 0.002;     // [s] MuJoCo step: stable for 5 cm objects at 0.1 m/s
constexpr double kPusherLength = 0.15;  // [m]
constexpr double kPusherParked = 5.0;   // [m] height of the pusher when not in use

Pose pose_from(const Eigen::Vector3d& p, double yaw) {
    Pose T = Pose::Identity();
    T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T.translation() = p;
    return T;
}

std::string mjcf(const TabletopScene& scene, const std::vector<TabletopObject>& objects) {
    std::ostringstream x;
    x.precision(9);
    const Eigen::Vector3d t = 0.5 * scene.table_size;
    x << "<mujoco model=\"tabletop\">\n"
      << "<option timestep=\"" << kTimestep << "\" gravity=\"0 0 -9.81\"/>\n"
      << "<default><geom friction=\"" << scene.friction << " 0.005 0.0001\"/></default>\n"
      << "<worldbody>\n"
      // contype/conaffinity: the table touches objects, objects touch everything, the pusher
      // touches objects only (it may pass through the table edge).
      << "<geom name=\"table\" type=\"box\" size=\"" << t.x() << " " << t.y() << " " << t.z()
      << "\" pos=\"0 0 " << -t.z() << "\" contype=\"1\" conaffinity=\"1\"/>\n";
    for (const auto& o : objects) {
        const Eigen::Vector3d p = o.T_table_object.translation();
        const Eigen::Quaterniond q(o.T_table_object.linear());
        x << "<body name=\"object_" << o.id << "\" pos=\"" << p.x() << " " << p.y() << " " << p.z()
          << "\" quat=\"" << q.w() << " " << q.x() << " " << q.y() << " " << q.z() << "\">\n"
          << "<freejoint/>\n";
        if (o.shape == "cylinder")
            x << "<geom type=\"cylinder\" size=\"" << 0.5 * o.size.x() << " " << 0.5 * o.size.z()
              << "\"";
        else
            x << "<geom type=\"box\" size=\"" << 0.5 * o.size.x() << " " << 0.5 * o.size.y() << " "
              << 0.5 * o.size.z() << "\"";
        x << " mass=\"" << o.mass << "\" contype=\"1\" conaffinity=\"3\"/>\n</body>\n";
    }
    x << "<body name=\"pusher\" mocap=\"true\" pos=\"0 0 " << kPusherParked << "\">\n"
      << "<geom type=\"capsule\" fromto=\"0 0 0 0 0 " << kPusherLength << "\" size=\""
      << scene.pusher_radius << "\" contype=\"2\" conaffinity=\"0\"/>\n</body>\n"
      << "</worldbody>\n</mujoco>\n";
    return x.str();
}

mjModel* load_model(const std::string& xml) {
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    const char* name = "tabletop.xml";
    if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
        throw std::runtime_error("tabletop: MuJoCo VFS failure");
    const int index = mj_findFileVFS(vfs.get(), name);
    std::memcpy(vfs->filedata[index], xml.data(), xml.size());
    char error[1000] = "";
    mjModel* model = mj_loadXML(name, vfs.get(), error, sizeof(error));
    mj_deleteVFS(vfs.get());
    if (!model)
        throw std::runtime_error(std::string("tabletop: MuJoCo rejected the model: ") + error);
    return model;
}

}  // namespace

struct TabletopWorld::Impl {
    TabletopScene scene;
    std::vector<TabletopObject> objects;  // current objects; poses updated from MuJoCo
    mjModel* model = nullptr;
    mjData* data = nullptr;
    std::unique_ptr<Renderer> renderer;
    int table_mesh = 0, pusher_mesh = 0;
    std::vector<int> object_mesh;  // per original object index
    std::vector<int> original_ids;
    bool pusher_visible = false;
    std::vector<std::vector<std::pair<int, Pose>>> push_poses;
    std::mt19937 rng;

    ~Impl() { release(); }
    void release() {
        if (data) mj_deleteData(data);
        if (model) mj_deleteModel(model);
        data = nullptr;
        model = nullptr;
    }
    void build() {
        release();
        model = load_model(mjcf(scene, objects));
        data = mj_makeData(model);
        mj_forward(model, data);
    }
    void step(double seconds) {
        const int n = static_cast<int>(std::lround(seconds / kTimestep));
        for (int i = 0; i < n; ++i) mj_step(model, data);
        sync_poses();
    }
    void sync_poses() {
        for (auto& o : objects) {
            const int body =
                mj_name2id(model, mjOBJ_BODY, ("object_" + std::to_string(o.id)).c_str());
            const int adr = model->jnt_qposadr[model->body_jntadr[body]];
            const mjtNum* q = data->qpos + adr;
            Pose T = Pose::Identity();
            T.translation() = Eigen::Vector3d(q[0], q[1], q[2]);
            T.linear() = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix();
            o.T_table_object = T;
        }
    }
    Eigen::Vector3d pusher_position() const {
        return Eigen::Vector3d(data->mocap_pos[0], data->mocap_pos[1], data->mocap_pos[2]);
    }
    void set_pusher(const Eigen::Vector3d& p) {
        for (int k = 0; k < 3; ++k) data->mocap_pos[k] = p[k];
    }
    const TabletopObject& find(int id) const {
        for (const auto& o : objects)
            if (o.id == id) return o;
        throw std::out_of_range("tabletop: no object with id " + std::to_string(id));
    }
};

TabletopWorld::TabletopWorld(const TabletopScene& scene, uint64_t seed)
    : impl_(std::make_unique<Impl>()) {
    auto& s = *impl_;
    s.scene = scene;
    s.objects = scene.objects;
    s.rng.seed(static_cast<uint32_t>(seed));
    for (const auto& o : s.objects) {
        if (o.id < 1 || o.id > 65535)
            throw std::invalid_argument("tabletop: object ids must be in 1..65535");
        if (o.shape != "box" && o.shape != "cylinder")
            throw std::invalid_argument("tabletop: unknown shape '" + o.shape +
                                        "' (box or cylinder)");
        if (!(o.size.minCoeff() > 0.0) || !(o.mass > 0.0))
            throw std::invalid_argument("tabletop: object sizes and masses must be positive");
        for (const auto& other : s.objects)
            if (&other != &o && other.id == o.id)
                throw std::invalid_argument("tabletop: duplicate object id");
    }
    std::string why;
    if (!scene.sensor.is_valid(&why)) throw std::invalid_argument("tabletop: sensor: " + why);
    s.build();
    s.step(0.3);  // let stacks settle into contact

    RenderSettings settings;
    settings.procedural_texture = scene.textures;
    settings.texture_seed = seed;
    s.renderer = std::make_unique<Renderer>(scene.camera, settings);
    Pose T_table = Pose::Identity();
    T_table.translation() = Eigen::Vector3d(0, 0, -0.5 * scene.table_size.z());
    s.table_mesh = s.renderer->add_mesh(
        transformed(make_cuboid(scene.table_size, {0.75f, 0.62f, 0.45f}), T_table));
    for (const auto& o : s.objects) {
        s.original_ids.push_back(o.id);
        s.object_mesh.push_back(s.renderer->add_mesh(
            o.shape == "cylinder" ? make_cylinder(0.5 * o.size.x(), o.size.z(), 32, o.colour)
                                  : make_cuboid(o.size, o.colour)));
    }
    Pose T_pusher = Pose::Identity();
    T_pusher.translation() = Eigen::Vector3d(0, 0, 0.5 * kPusherLength);
    s.pusher_mesh = s.renderer->add_mesh(transformed(
        make_cylinder(scene.pusher_radius, kPusherLength, 16, {0.3f, 0.3f, 0.35f}), T_pusher));
}

TabletopWorld::~TabletopWorld() = default;

const PinholeCamera& TabletopWorld::camera() const { return impl_->scene.camera; }
const Pose& TabletopWorld::T_world_camera() const { return impl_->scene.T_world_camera; }

RgbdFrame TabletopWorld::render(cv::Mat* labels) {
    auto& s = *impl_;
    const Pose T_camera_world = inverse(s.scene.T_world_camera);
    std::vector<DrawItem> items{{s.table_mesh, T_camera_world, 0}};
    for (const auto& o : s.objects) {
        const auto it = std::find(s.original_ids.begin(), s.original_ids.end(), o.id);
        items.push_back({s.object_mesh[static_cast<size_t>(it - s.original_ids.begin())],
                         T_camera_world * o.T_table_object, static_cast<uint16_t>(o.id)});
    }
    if (s.pusher_visible) {
        Pose T = Pose::Identity();
        T.translation() = s.pusher_position();
        items.push_back({s.pusher_mesh, T_camera_world * T, 0});
    }
    Lighting lighting;
    for (auto& l : lighting.lights)
        l.direction_camera = T_camera_world.linear() * Eigen::Vector3d(0.3, -0.5, 1.0);
    RenderImages images = s.renderer->render(items, lighting);
    RgbdFrame frame;
    frame.rgb = images.rgb;
    apply_image_noise(frame.rgb, s.scene.sensor, s.rng);
    frame.depth = apply_depth_sensor(images.depth, s.scene.sensor, s.rng);
    if (labels) *labels = images.labels;
    return frame;
}

std::vector<RgbdFrame> TabletopWorld::push(const Eigen::Vector3d& contact_camera,
                                           const Eigen::Vector3d& direction_camera, double distance,
                                           int num_frames, std::vector<cv::Mat>* labels) {
    auto& s = *impl_;
    if (num_frames < 1 || !(distance >= 0.0))
        throw std::invalid_argument("tabletop: push needs frames >= 1, distance >= 0");
    const Pose& T_wc = s.scene.T_world_camera;
    Eigen::Vector3d d = T_wc.linear() * direction_camera;
    d.z() = 0.0;
    if (d.norm() < 1e-9)
        throw std::invalid_argument("tabletop: push direction is vertical or zero");
    d.normalize();
    // The pusher is a vertical finger: its axis starts one radius behind the contact point, and
    // its lowest point stays above the table.
    Eigen::Vector3d start = T_wc * contact_camera - s.scene.pusher_radius * d;
    start.z() = std::max(start.z(), s.scene.pusher_radius + 0.002);
    s.set_pusher(start);
    s.pusher_visible = true;
    mj_forward(s.model, s.data);
    const double frame_time = distance / s.scene.push_speed / num_frames;
    const int steps = std::max(1, static_cast<int>(std::lround(frame_time / kTimestep)));
    std::vector<RgbdFrame> frames;
    if (labels) labels->clear();
    s.push_poses.clear();
    for (int f = 0; f < num_frames; ++f) {
        for (int k = 1; k <= steps; ++k) {
            const double u = (f + static_cast<double>(k) / steps) / num_frames;
            s.set_pusher(start + u * distance * d);
            mj_step(s.model, s.data);
        }
        s.sync_poses();
        s.push_poses.emplace_back();
        for (const auto& o : s.objects) s.push_poses.back().emplace_back(o.id, o.T_table_object);
        cv::Mat l;
        RgbdFrame frame = render(labels ? &l : nullptr);
        frame.index = f;
        frame.timestamp = f / s.scene.fps;
        frames.push_back(std::move(frame));
        if (labels) labels->push_back(l);
    }
    // Withdraw the pusher and let the objects come to rest.
    s.set_pusher(Eigen::Vector3d(0, 0, kPusherParked));
    s.pusher_visible = false;
    s.step(0.5);
    return frames;
}

const std::vector<std::vector<std::pair<int, Pose>>>& TabletopWorld::last_push_poses() const {
    return impl_->push_poses;
}

void TabletopWorld::remove_object(int id) {
    auto& s = *impl_;
    s.find(id);
    s.objects.erase(std::remove_if(s.objects.begin(), s.objects.end(),
                                   [id](const TabletopObject& o) { return o.id == id; }),
                    s.objects.end());
    // MuJoCo models are fixed once compiled: rebuild from the current poses.
    s.build();
    s.step(0.2);
}

std::vector<int> TabletopWorld::object_ids() const {
    std::vector<int> ids;
    for (const auto& o : impl_->objects) ids.push_back(o.id);
    return ids;
}

Pose TabletopWorld::T_table_object(int id) const { return impl_->find(id).T_table_object; }

Pose TabletopWorld::T_camera_object(int id) const {
    return inverse(impl_->scene.T_world_camera) * impl_->find(id).T_table_object;
}

Eigen::Vector3d push_contact_point(const TabletopObject& o, const Eigen::Vector3d& direction) {
    Eigen::Vector3d d = direction;
    d.z() = 0.0;
    d.normalize();
    const Eigen::Matrix3d& R = o.T_table_object.linear();
    double extent = 0.5 * o.size.x();
    if (o.shape != "cylinder")
        extent =
            0.5 * (std::abs(d.dot(R.col(0))) * o.size.x() + std::abs(d.dot(R.col(1))) * o.size.y());
    // For a box this is the support distance along d; the face reached first lies there.
    Eigen::Vector3d c = o.T_table_object.translation() - extent * d;
    return c;
}

int num_clutter_scenes() { return 10; }

TabletopScene make_clutter_scene(int index, uint64_t seed) {
    if (index < 0 || index >= num_clutter_scenes())
        throw std::out_of_range("make_clutter_scene: index must be in 0.." +
                                std::to_string(num_clutter_scenes() - 1));
    std::mt19937 rng(static_cast<uint32_t>(seed * 1000003u + static_cast<uint64_t>(index)));
    std::uniform_real_distribution<double> jitter(0.9, 1.1), turn(-0.2, 0.2), shift(-0.015, 0.015);
    const std::vector<Eigen::Vector3f> colours = {{0.8f, 0.3f, 0.3f},   {0.3f, 0.6f, 0.8f},
                                                  {0.4f, 0.75f, 0.35f}, {0.85f, 0.75f, 0.3f},
                                                  {0.6f, 0.4f, 0.75f},  {0.9f, 0.55f, 0.2f}};
    TabletopScene scene;
    constexpr double gap = 0.001;  // [m] between touching objects, so none starts interpenetrating
    auto box = [&](double sx, double sy, double sz) {
        TabletopObject o;
        o.shape = "box";
        o.size = Eigen::Vector3d(sx * jitter(rng), sy * jitter(rng), sz * jitter(rng));
        return o;
    };
    auto cylinder = [&](double diameter, double height) {
        TabletopObject o;
        o.shape = "cylinder";
        const double dm = diameter * jitter(rng);
        o.size = Eigen::Vector3d(dm, dm, height * jitter(rng));
        return o;
    };
    std::vector<TabletopObject> objs;
    std::vector<Eigen::Vector3d> at;  // centres on the table, before the layout's turn
    auto on_table = [&](const TabletopObject& o, double x, double y) {
        objs.push_back(o);
        at.emplace_back(x, y, 0.5 * o.size.z());
    };
    auto right_of = [&](size_t k, const TabletopObject& o) {  // touching object k along +x
        return at[k].x() + 0.5 * objs[k].size.x() + 0.5 * o.size.x() + gap;
    };
    auto stack_on = [&](size_t k, const TabletopObject& o) {
        objs.push_back(o);
        at.emplace_back(at[k].x(), at[k].y(),
                        at[k].z() + 0.5 * objs[k].size.z() + 0.5 * o.size.z() + gap);
    };
    switch (index) {
        case 0: {  // two boxes side by side, touching
            auto a = box(0.08, 0.08, 0.08), b = box(0.1, 0.07, 0.06);
            on_table(a, -0.05, 0);
            on_table(b, right_of(0, b), 0);
            break;
        }
        case 1: {  // a box stacked on a larger one
            on_table(box(0.12, 0.1, 0.06), 0, 0);
            stack_on(0, box(0.07, 0.07, 0.06));
            break;
        }
        case 2: {  // a row of three, touching
            on_table(box(0.07, 0.08, 0.07), -0.08, 0);
            auto b = box(0.06, 0.08, 0.09);
            on_table(b, right_of(0, b), 0);
            auto c = box(0.08, 0.06, 0.06);
            on_table(c, right_of(1, c), 0);
            break;
        }
        case 3: {  // a box and a cylinder touching
            on_table(box(0.09, 0.08, 0.07), -0.04, 0);
            auto c = cylinder(0.07, 0.1);
            on_table(c, right_of(0, c), 0);
            break;
        }
        case 4: {  // a tall box partly hidden behind a low one
            auto a = box(0.1, 0.06, 0.06), b = box(0.07, 0.07, 0.14);
            on_table(a, 0, -0.04);
            on_table(b, 0.03, -0.04 + 0.5 * a.size.y() + 0.5 * b.size.y() + gap);
            break;
        }
        case 5: {  // five objects: touching, stacked, occluding
            on_table(box(0.08, 0.08, 0.08), -0.15, 0);
            auto b = box(0.1, 0.08, 0.06);
            on_table(b, right_of(0, b), 0);
            stack_on(1, box(0.06, 0.06, 0.05));
            auto c = cylinder(0.07, 0.1);
            on_table(c, right_of(1, c), 0);
            auto d = box(0.07, 0.07, 0.15);
            on_table(d, at[1].x() + 0.01, 0.5 * b.size.y() + 0.5 * d.size.y() + gap);
            break;
        }
        case 6: {  // two cylinders and a box
            on_table(cylinder(0.07, 0.11), -0.06, 0);
            auto c = cylinder(0.06, 0.08);
            on_table(c, right_of(0, c), 0);
            auto b = box(0.08, 0.06, 0.06);
            on_table(b, right_of(1, b), 0);
            break;
        }
        case 7: {  // an L of three boxes
            auto a = box(0.08, 0.08, 0.07), b = box(0.08, 0.08, 0.06), c = box(0.08, 0.07, 0.08);
            on_table(a, -0.05, 0);
            on_table(b, right_of(0, b), 0);
            on_table(c, -0.05, 0.5 * a.size.y() + 0.5 * c.size.y() + gap);
            break;
        }
        case 8: {  // a stack of three
            on_table(box(0.12, 0.12, 0.05), 0, 0);
            stack_on(0, box(0.09, 0.09, 0.05));
            stack_on(1, box(0.06, 0.06, 0.05));
            break;
        }
        default: {  // a 2x2 block
            auto a = box(0.07, 0.07, 0.07), b = box(0.07, 0.07, 0.08);
            on_table(a, -0.04, -0.04);
            on_table(b, right_of(0, b), -0.04);
            auto c = box(0.07, 0.07, 0.06), d = cylinder(0.07, 0.09);
            const double y = -0.04 + 0.5 * std::max(a.size.y(), b.size.y()) + 0.035 + gap;
            on_table(c, -0.04, y);
            on_table(d, right_of(2, d), y);
            break;
        }
    }
    // Turn and shift the whole layout: contacts between the objects are kept.
    const double yaw = turn(rng);
    const Eigen::Vector3d offset(shift(rng), shift(rng), 0.0);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    for (size_t k = 0; k < objs.size(); ++k) {
        objs[k].id = static_cast<int>(k) + 1;
        objs[k].colour = colours[k % colours.size()];
        objs[k].mass = 600.0 * objs[k].size.prod();  // [kg] light wood or cardboard
        objs[k].T_table_object = pose_from(R * at[k] + offset, yaw);
        scene.objects.push_back(objs[k]);
    }
    scene.camera = PinholeCamera{};
    scene.T_world_camera =
        look_at(Eigen::Vector3d(0.0, -0.6, 0.65), Eigen::Vector3d(0.0, 0.02, 0.04));
    return scene;
}

}  // namespace articulate::sim
