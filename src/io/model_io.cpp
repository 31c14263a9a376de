#include "articulate/io/model_io.hpp"

#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

#include "articulate/core/error.hpp"

namespace articulate::io {

namespace {

using nlohmann::json;

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json vec3(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

Eigen::Vector3d read_vec3(const json& j, const std::string& what, const std::string& source) {
    if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() ||
        !j[2].is_number())
        throw InputError(source, what + " must be an array of 3 numbers");
    return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

const json& require(const json& j, const char* key, const std::string& where,
                    const std::string& source) {
    if (!j.is_object() || !j.contains(key))
        throw InputError(source, where + ": missing key \"" + key + "\"");
    return j[key];
}

std::string joint_name(const Joint& j) {
    return "joint_" + std::to_string(j.parent) + "_" + std::to_string(j.child);
}

std::string link_name(int id) { return "body_" + std::to_string(id); }

// Frame of a body's URDF link: the body's orientation at frame 0, placed on its parent joint's
// axis (URDF joint axes pass through the child link's origin). The root link is camera frame 0.
Pose link_frame(const KinematicModel& m, int body_id, const std::map<int, const Joint*>& parent) {
    const auto it = parent.find(body_id);
    if (it == parent.end()) return Pose::Identity();
    Pose T = Pose::Identity();
    const Body* b = m.body(body_id);
    if (b && !b->trajectory.T_camera_body.empty() && b->trajectory.valid.front())
        T.linear() = b->trajectory.T_camera_body.front().linear();
    T.translation() = it->second->origin;
    return T;
}

std::string xyz(const Eigen::Vector3d& v) {
    std::ostringstream s;
    s << std::setprecision(9) << v.x() << " " << v.y() << " " << v.z();
    return s.str();
}

Eigen::Vector3d rpy(const Eigen::Matrix3d& R) {
    // URDF: R = Rz(yaw) Ry(pitch) Rx(roll).
    const Eigen::Vector3d ypr = R.eulerAngles(2, 1, 0);
    return {ypr[2], ypr[1], ypr[0]};
}

const char* urdf_type(JointType t) {
    switch (t) {
        case JointType::Rigid: return "fixed";
        case JointType::Prismatic: return "prismatic";
        case JointType::Revolute: return "revolute";
        case JointType::Disconnected: return "floating";
    }
    return "floating";
}

}  // namespace

json model_to_json(const KinematicModel& model) {
    json bodies = json::array();
    for (const Body& b : model.bodies) {
        json poses = json::array();
        for (int t = 0; t < b.trajectory.num_frames(); ++t) {
            if (!b.trajectory.valid[static_cast<size_t>(t)]) {
                poses.push_back(nullptr);
                continue;
            }
            const auto m = to_row_major(b.trajectory.T_camera_body[static_cast<size_t>(t)]);
            poses.push_back(json(std::vector<double>(m.begin(), m.end())));
        }
        bodies.push_back({{"id", b.id}, {"name", b.name}, {"features", b.num_features},
                          {"T_camera_body", poses}});
    }
    json joints = json::array();
    for (const Joint& j : model.joints) {
        json probs = json::object();
        for (JointType t : kJointTypes) probs[std::string(to_string(t))] = j.probabilities[t];
        json values = json::array();
        for (double v : j.values) values.push_back(number_or_null(v));
        json jj = {{"parent", j.parent},         {"child", j.child},
                   {"type", to_string(j.type)},  {"axis", vec3(j.axis)},
                   {"origin", vec3(j.origin)},   {"confidence", j.confidence},
                   {"probabilities", probs},     {"values", values}};
        if (j.limits) jj["limits"] = {(*j.limits)[0], (*j.limits)[1]};
        // The bootstrap spread of a hinge's axis, where estimated (docs/formats.md).
        if (std::isfinite(j.axis_std)) jj["axis_std"] = j.axis_std;
        if (std::isfinite(j.origin_std)) jj["origin_std"] = j.origin_std;
        joints.push_back(jj);
    }
    return {{"bodies", bodies}, {"joints", joints}};
}

KinematicModel model_from_json(const json& j, const std::string& source) {
    KinematicModel m;
    const json& bodies = require(j, "bodies", "model", source);
    if (!bodies.is_array()) throw InputError(source, "\"bodies\" must be an array");
    for (size_t i = 0; i < bodies.size(); ++i) {
        const std::string where = "bodies[" + std::to_string(i) + "]";
        const json& jb = bodies[i];
        Body b;
        const json& id = require(jb, "id", where, source);
        if (!id.is_number_integer()) throw InputError(source, where + ": \"id\" must be an integer");
        b.id = id.get<int>();
        b.name = jb.value("name", link_name(b.id));
        b.num_features = jb.value("features", 0);
        if (jb.contains("T_camera_body")) {
            const json& poses = jb["T_camera_body"];
            if (!poses.is_array()) throw InputError(source, where + ": \"T_camera_body\" must be an array");
            for (size_t t = 0; t < poses.size(); ++t) {
                if (poses[t].is_null()) {
                    b.trajectory.push_back(Pose::Identity(), false);
                    continue;
                }
                std::array<double, 16> a{};
                if (!poses[t].is_array() || poses[t].size() != 16)
                    throw InputError(source, where + ": pose " + std::to_string(t) +
                                                 " must be 16 numbers (4x4 row-major) or null");
                for (size_t k = 0; k < 16; ++k) {
                    if (!poses[t][k].is_number())
                        throw InputError(source, where + ": pose " + std::to_string(t) + " has a non-number");
                    a[k] = poses[t][k].get<double>();
                }
                try {
                    b.trajectory.push_back(from_row_major(a));
                } catch (const std::invalid_argument& e) {
                    throw InputError(source, where + ": pose " + std::to_string(t) + ": " + e.what());
                }
            }
        }
        m.bodies.push_back(std::move(b));
    }
    const json& joints = j.contains("joints") ? j["joints"] : json::array();
    if (!joints.is_array()) throw InputError(source, "\"joints\" must be an array");
    for (size_t i = 0; i < joints.size(); ++i) {
        const std::string where = "joints[" + std::to_string(i) + "]";
        const json& jj = joints[i];
        Joint joint;
        joint.parent = require(jj, "parent", where, source).get<int>();
        joint.child = require(jj, "child", where, source).get<int>();
        const json& type = require(jj, "type", where, source);
        const auto t = type.is_string() ? joint_type_from_string(type.get<std::string>()) : std::nullopt;
        if (!t) throw InputError(source, where + ": unknown joint type " + type.dump());
        joint.type = *t;
        joint.axis = read_vec3(require(jj, "axis", where, source), where + ".axis", source);
        if (joint.axis.norm() < 1e-12) throw InputError(source, where + ": axis is zero");
        joint.axis.normalize();
        joint.origin = read_vec3(require(jj, "origin", where, source), where + ".origin", source);
        joint.confidence = jj.value("confidence", 0.0);
        if (jj.contains("probabilities") && jj["probabilities"].is_object())
            for (JointType jt : kJointTypes)
                joint.probabilities[jt] = jj["probabilities"].value(std::string(to_string(jt)), 0.0);
        if (jj.contains("values")) {
            if (!jj["values"].is_array()) throw InputError(source, where + ": \"values\" must be an array");
            for (const json& v : jj["values"])
                joint.values.push_back(v.is_number() ? v.get<double>() : std::nan(""));
        }
        if (jj.contains("limits") && jj["limits"].is_array() && jj["limits"].size() == 2)
            joint.limits = std::array<double, 2>{jj["limits"][0].get<double>(), jj["limits"][1].get<double>()};
        for (const auto& [key, out] :
             {std::pair{"axis_std", &joint.axis_std}, std::pair{"origin_std", &joint.origin_std}}) {
            if (!jj.contains(key)) continue;
            if (!jj[key].is_number() || !(jj[key].get<double>() >= 0.0))
                throw InputError(source, where + ": \"" + key + "\" must be a number >= 0");
            *out = jj[key].get<double>();
        }
        m.joints.push_back(std::move(joint));
    }
    std::string why;
    if (!m.is_tree(&why)) throw InputError(source, "not a kinematic tree: " + why);
    return m;
}

void write_model_json(const std::filesystem::path& path, const KinematicModel& model) {
    write_text_file_atomic(path, model_to_json(model).dump(1) + "\n");
}

KinematicModel read_model_json(const std::filesystem::path& path) {
    return model_from_json(read_json_file(path), path.string());
}

std::string model_to_urdf(const KinematicModel& model, const std::string& robot_name) {
    std::string why;
    if (!model.is_tree(&why)) throw std::invalid_argument("model is not a tree: " + why);
    std::map<int, const Joint*> parent;
    for (const Joint& j : model.joints) parent[j.child] = &j;

    std::ostringstream u;
    u << "<?xml version=\"1.0\"?>\n";
    u << "<!-- Written by articulate. Frame: the camera at frame 0 (x right, y down, z forward).\n"
         "     Zero joint positions are the configuration at frame 0. -->\n";
    u << "<robot name=\"" << robot_name << "\">\n";
    for (const Body& b : model.bodies) u << "  <link name=\"" << link_name(b.id) << "\"/>\n";
    for (const Joint& j : model.joints) {
        const Pose T_camera_parent = link_frame(model, j.parent, parent);
        const Pose T_camera_child = link_frame(model, j.child, parent);
        const Pose T_parent_child = inverse(T_camera_parent) * T_camera_child;
        const Eigen::Vector3d axis_child = T_camera_child.linear().transpose() * j.axis;
        u << "  <joint name=\"" << joint_name(j) << "\" type=\"" << urdf_type(j.type) << "\">\n";
        u << "    <parent link=\"" << link_name(j.parent) << "\"/>\n";
        u << "    <child link=\"" << link_name(j.child) << "\"/>\n";
        u << "    <origin xyz=\"" << xyz(T_parent_child.translation()) << "\" rpy=\""
          << xyz(rpy(T_parent_child.linear())) << "\"/>\n";
        if (j.type == JointType::Revolute || j.type == JointType::Prismatic) {
            u << "    <axis xyz=\"" << xyz(axis_child.normalized()) << "\"/>\n";
            double lo = 0.0, hi = 0.0;
            const double v0 = j.values.empty() || !std::isfinite(j.values.front()) ? 0.0 : j.values.front();
            if (j.limits) {
                lo = (*j.limits)[0] - v0;
                hi = (*j.limits)[1] - v0;
            } else {
                for (double v : j.values)
                    if (std::isfinite(v)) {
                        lo = std::min(lo, v - v0);
                        hi = std::max(hi, v - v0);
                    }
            }
            u << "    <limit lower=\"" << lo << "\" upper=\"" << hi
              << "\" effort=\"0\" velocity=\"0\"/>\n";
        }
        u << "  </joint>\n";
    }
    u << "</robot>\n";
    return u.str();
}

void write_model_urdf(const std::filesystem::path& path, const KinematicModel& model,
                      const std::string& robot_name) {
    write_text_file_atomic(path, model_to_urdf(model, robot_name));
}

void write_joint_states_csv(const std::filesystem::path& path, const KinematicModel& model,
                            const std::vector<double>& timestamps) {
    std::ostringstream s;
    s << std::setprecision(10) << "frame,timestamp_s";
    size_t frames = timestamps.size();
    for (const Joint& j : model.joints) {
        s << "," << joint_name(j);
        frames = std::max(frames, j.values.size());
    }
    s << "\n";
    for (size_t t = 0; t < frames; ++t) {
        s << t << ",";
        if (t < timestamps.size()) s << timestamps[t];
        for (const Joint& j : model.joints) {
            s << ",";
            if (t < j.values.size() && std::isfinite(j.values[t])) s << j.values[t];
        }
        s << "\n";
    }
    write_text_file_atomic(path, s.str());
}

}  // namespace articulate::io
