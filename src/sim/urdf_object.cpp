#include "articulate/sim/urdf_object.hpp"

#include <urdf_parser/urdf_parser.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "articulate/core/error.hpp"

namespace articulate::sim {

namespace fs = std::filesystem;

namespace {

Pose to_pose(const urdf::Pose& p, double scale) {
    double x, y, z, w;
    p.rotation.getQuaternion(x, y, z, w);
    Pose T = Pose::Identity();
    T.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
    T.translation() = scale * Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
    return T;
}

// urdfdom rejects an unknown joint type with a message on the console and a null model; check
// the types first so that the error names the joint and the type.
void check_joint_types(const std::string& xml, const std::string& source) {
    static const std::regex joint_tag(R"(<joint\b([^>]*)>)");
    static const std::regex name_attr(R"(\bname\s*=\s*["']([^"']*)["'])");
    static const std::regex type_attr(R"(\btype\s*=\s*["']([^"']*)["'])");
    for (auto it = std::sregex_iterator(xml.begin(), xml.end(), joint_tag);
         it != std::sregex_iterator(); ++it) {
        const std::string attrs = (*it)[1].str();
        std::smatch name, type;
        std::regex_search(attrs, name, name_attr);
        const std::string joint = name.empty() ? "?" : name[1].str();
        if (!std::regex_search(attrs, type, type_attr))
            throw InputError(source, "joint '" + joint + "' has no type");
        const std::string t = type[1].str();
        if (t == "revolute" || t == "continuous" || t == "prismatic" || t == "fixed") continue;
        if (t == "floating" || t == "planar")
            throw InputError(source, "joint '" + joint + "' has type '" + t +
                                         "', which the simulator does not support");
        throw InputError(source, "joint '" + joint + "' has unknown type '" + t +
                                     "' (expected revolute, continuous, prismatic or fixed)");
    }
}

// urdfdom requires effort and velocity on every <limit>; PartNet-Mobility leaves them out and
// the simulator does not use them, so missing ones are filled in with 0.
std::string complete_limits(const std::string& xml) {
    static const std::regex limit_tag(R"(<limit\b([^>]*?)(/?)>)");
    std::string out;
    auto last = xml.cbegin();
    for (auto it = std::sregex_iterator(xml.begin(), xml.end(), limit_tag);
         it != std::sregex_iterator(); ++it) {
        const auto& m = *it;
        out.append(last, m[0].first);
        std::string attrs = m[1].str();
        if (attrs.find("effort") == std::string::npos) attrs += " effort=\"0\"";
        if (attrs.find("velocity") == std::string::npos) attrs += " velocity=\"0\"";
        out += "<limit" + attrs + m[2].str() + ">";
        last = m[0].second;
    }
    out.append(last, xml.cend());
    return out;
}

fs::path resolve_mesh(const std::string& filename, const fs::path& urdf_dir) {
    std::string name = filename;
    for (const std::string scheme : {"package://", "file://"})
        if (name.rfind(scheme, 0) == 0) name = name.substr(scheme.size());
    const fs::path p(name);
    return p.is_absolute() ? p : urdf_dir / p;
}

std::vector<Mesh> visual_meshes(const urdf::Visual& visual, const fs::path& urdf_dir,
                                const std::string& source, const std::string& link, double scale) {
    std::vector<Mesh> meshes;
    const auto& g = visual.geometry;
    if (!g) return meshes;
    switch (g->type) {
        case urdf::Geometry::MESH: {
            const auto& m = static_cast<const urdf::Mesh&>(*g);
            const fs::path file = resolve_mesh(m.filename, urdf_dir);
            if (!fs::is_regular_file(file))
                throw InputError(source, "link '" + link + "': mesh file '" + m.filename +
                                             "' not found (looked for " + file.string() + ")");
            meshes = load_obj(file);
            for (auto& mesh : meshes)
                for (auto& p : mesh.positions)
                    p = p.cwiseProduct(
                        Eigen::Vector3d(m.scale.x, m.scale.y, m.scale.z).cast<float>());
            break;
        }
        case urdf::Geometry::BOX: {
            const auto& b = static_cast<const urdf::Box&>(*g);
            meshes.push_back(make_cuboid(Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z)));
            break;
        }
        case urdf::Geometry::CYLINDER: {
            const auto& c = static_cast<const urdf::Cylinder&>(*g);
            meshes.push_back(make_cylinder(c.radius, c.length));
            break;
        }
        case urdf::Geometry::SPHERE: {
            // Drawn as a cylinder of the same diameter and height: spheres are rare in the
            // visual geometry of articulated objects.
            const auto& s = static_cast<const urdf::Sphere&>(*g);
            meshes.push_back(make_cylinder(s.radius, 2.0 * s.radius));
            break;
        }
    }
    const Pose T_link_visual = to_pose(visual.origin, scale);
    for (auto& mesh : meshes) mesh = transformed(mesh, T_link_visual, scale);
    return meshes;
}

}  // namespace

ArticulatedObject load_urdf(const fs::path& file, double scale) {
    const std::string source = file.string();
    std::ifstream in(file);
    if (!in) throw InputError(source, "cannot be read");
    std::stringstream buffer;
    buffer << in.rdbuf();
    const std::string xml = buffer.str();
    if (!(scale > 0.0)) throw InputError(source, "scale must be positive");
    check_joint_types(xml, source);
    const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(complete_limits(xml));
    if (!model || !model->getRoot())
        throw InputError(source,
                         "not a valid URDF (the parser rejected it; see the message above)");

    ArticulatedObject object;
    object.name = model->getName();
    const fs::path dir = file.parent_path();
    // Breadth-first from the root, so that each joint's parent link is placed before its child.
    std::vector<urdf::LinkConstSharedPtr> queue{model->getRoot()};
    object.links.push_back(model->getRoot()->name);
    for (size_t i = 0; i < queue.size(); ++i) {
        const auto& link = queue[i];
        for (const auto& visual : link->visual_array) {
            if (!visual) continue;
            for (auto& mesh : visual_meshes(*visual, dir, source, link->name, scale))
                object.meshes.push_back({static_cast<int>(i), std::move(mesh)});
        }
        for (const auto& uj : link->child_joints) {
            const auto child = model->getLink(uj->child_link_name);
            if (!child) throw InputError(source, "joint '" + uj->name + "': child link missing");
            ObjectJoint j;
            j.name = uj->name;
            j.parent = static_cast<int>(i);
            j.child = static_cast<int>(queue.size());
            j.T_parent_joint = to_pose(uj->parent_to_joint_origin_transform, scale);
            const Eigen::Vector3d axis(uj->axis.x, uj->axis.y, uj->axis.z);
            switch (uj->type) {
                case urdf::Joint::REVOLUTE:
                    j.type = JointType::Revolute;
                    break;
                case urdf::Joint::CONTINUOUS:
                    j.type = JointType::Revolute;
                    break;
                case urdf::Joint::PRISMATIC:
                    j.type = JointType::Prismatic;
                    break;
                case urdf::Joint::FIXED:
                    j.type = JointType::Rigid;
                    break;
                default:
                    throw InputError(source, "joint '" + uj->name + "' has an unsupported type");
            }
            if (j.movable()) {
                if (!(axis.norm() > 1e-9))
                    throw InputError(source, "joint '" + uj->name + "' has a zero axis");
                j.axis = axis.normalized();
                if (uj->type != urdf::Joint::CONTINUOUS && uj->limits &&
                    uj->limits->upper > uj->limits->lower) {
                    // The axis is normalised and the position read as a distance along it
                    // (as SAPIEN reads PartNet-Mobility); lengths scale with the model.
                    const double s = j.type == JointType::Prismatic ? scale : 1.0;
                    j.limits = std::array<double, 2>{s * uj->limits->lower, s * uj->limits->upper};
                }
            }
            object.joints.push_back(j);
            object.links.push_back(child->name);
            queue.push_back(child);
        }
    }
    std::string why;
    if (!object.is_valid(&why)) throw InputError(source, why);
    return object;
}

}  // namespace articulate::sim
