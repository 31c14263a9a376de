#include "articulate/sim/mesh.hpp"

#include <tiny_obj_loader.h>

#include <cmath>
#include <map>
#include <opencv2/imgcodecs.hpp>

#include "articulate/core/error.hpp"

namespace articulate::sim {

namespace {

// One flat-shaded triangle; the normal follows the winding (a, b, c).
void add_triangle(Mesh& m, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                  const Eigen::Vector3f& c) {
    Eigen::Vector3f n = (b - a).cross(c - a);
    const float len = n.norm();
    n = len > 0.0f ? Eigen::Vector3f(n / len) : Eigen::Vector3f::UnitZ();
    for (const auto* p : {&a, &b, &c}) {
        m.positions.push_back(*p);
        m.normals.push_back(n);
    }
}

}  // namespace

Mesh make_cuboid(const Eigen::Vector3d& size, const Eigen::Vector3f& colour) {
    Mesh m;
    m.colour = colour;
    const Eigen::Vector3f h = (0.5 * size).cast<float>();
    // Each face as two triangles, counter-clockwise seen from outside.
    for (int axis = 0; axis < 3; ++axis) {
        for (int sign : {-1, 1}) {
            const int u = (axis + 1) % 3, v = (axis + 2) % 3;
            auto corner = [&](float su, float sv) {
                Eigen::Vector3f p;
                p[axis] = static_cast<float>(sign) * h[axis];
                p[u] = su * h[u];
                p[v] = sv * h[v];
                return p;
            };
            const Eigen::Vector3f p00 = corner(-1, -1), p10 = corner(1, -1), p11 = corner(1, 1),
                                  p01 = corner(-1, 1);
            if (sign > 0) {
                add_triangle(m, p00, p10, p11);
                add_triangle(m, p00, p11, p01);
            } else {
                add_triangle(m, p00, p11, p10);
                add_triangle(m, p00, p01, p11);
            }
        }
    }
    return m;
}

Mesh make_cylinder(double radius, double length, int segments, const Eigen::Vector3f& colour) {
    Mesh m;
    m.colour = colour;
    const float r = static_cast<float>(radius), hz = static_cast<float>(0.5 * length);
    for (int i = 0; i < segments; ++i) {
        const double a0 = 2.0 * M_PI * i / segments, a1 = 2.0 * M_PI * (i + 1) / segments;
        const Eigen::Vector3f p0(r * std::cos(a0), r * std::sin(a0), 0.0f);
        const Eigen::Vector3f p1(r * std::cos(a1), r * std::sin(a1), 0.0f);
        const Eigen::Vector3f top(0, 0, hz), bottom(0, 0, -hz);
        add_triangle(m, p0 + bottom, p1 + bottom, p1 + top);
        add_triangle(m, p0 + bottom, p1 + top, p0 + top);
        add_triangle(m, top, p0 + top, p1 + top);
        add_triangle(m, bottom, p1 + bottom, p0 + bottom);
    }
    return m;
}

Mesh transformed(const Mesh& mesh, const Pose& T, double scale) {
    Mesh out = mesh;
    const Eigen::Matrix3f R = T.linear().cast<float>();
    const Eigen::Vector3f t = T.translation().cast<float>();
    for (auto& p : out.positions) p = R * (static_cast<float>(scale) * p) + t;
    for (auto& n : out.normals) n = R * n;
    return out;
}

void append(Mesh& a, const Mesh& b) {
    const bool a_uv = a.uvs.size() == a.positions.size() && !a.positions.empty();
    a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
    a.normals.insert(a.normals.end(), b.normals.begin(), b.normals.end());
    if (a_uv && b.uvs.size() == b.positions.size())
        a.uvs.insert(a.uvs.end(), b.uvs.begin(), b.uvs.end());
    else
        a.uvs.clear();
}

std::vector<Mesh> load_obj(const std::filesystem::path& file) {
    if (!std::filesystem::is_regular_file(file))
        throw InputError(file.string(), "mesh file not found");
    tinyobj::ObjReaderConfig config;
    config.triangulate = true;
    config.mtl_search_path = file.parent_path().string();
    tinyobj::ObjReader reader;
    if (!reader.ParseFromFile(file.string(), config))
        throw InputError(file.string(), "not a readable OBJ file: " + reader.Error());
    const auto& attrib = reader.GetAttrib();
    const auto& materials = reader.GetMaterials();

    // One mesh per material, so that each carries one colour and one texture image.
    std::map<int, Mesh> by_material;
    for (const auto& shape : reader.GetShapes()) {
        const auto& idx = shape.mesh.indices;
        for (size_t f = 0; f + 2 < idx.size() + 0 && f / 3 < shape.mesh.material_ids.size();
             f += 3) {
            const int mat = shape.mesh.material_ids[f / 3];
            Mesh& m = by_material[mat];
            Eigen::Vector3f p[3];
            Eigen::Vector2f uv[3];
            bool has_uv = true;
            for (int k = 0; k < 3; ++k) {
                const auto& vi = idx[f + static_cast<size_t>(k)];
                if (vi.vertex_index < 0 ||
                    3 * static_cast<size_t>(vi.vertex_index) + 2 >= attrib.vertices.size())
                    throw InputError(file.string(), "face refers to a missing vertex");
                const float* v = &attrib.vertices[3 * static_cast<size_t>(vi.vertex_index)];
                p[k] = Eigen::Vector3f(v[0], v[1], v[2]);
                if (vi.texcoord_index >= 0 &&
                    2 * static_cast<size_t>(vi.texcoord_index) + 1 < attrib.texcoords.size()) {
                    const float* t = &attrib.texcoords[2 * static_cast<size_t>(vi.texcoord_index)];
                    uv[k] = Eigen::Vector2f(t[0], t[1]);
                } else {
                    has_uv = false;
                }
            }
            const size_t before = m.positions.size();
            add_triangle(m, p[0], p[1], p[2]);
            if (has_uv && m.uvs.size() == before) {
                for (const auto& u : uv) m.uvs.push_back(u);
            } else {
                m.uvs.clear();
            }
        }
    }

    std::vector<Mesh> meshes;
    for (auto& [mat, m] : by_material) {
        if (m.positions.empty()) continue;
        if (mat >= 0 && static_cast<size_t>(mat) < materials.size()) {
            const auto& material = materials[static_cast<size_t>(mat)];
            m.colour =
                Eigen::Vector3f(material.diffuse[0], material.diffuse[1], material.diffuse[2]);
            if (!material.diffuse_texname.empty()) {
                const auto image_path = file.parent_path() / material.diffuse_texname;
                m.texture = cv::imread(image_path.string(), cv::IMREAD_COLOR);
                if (m.texture.empty())
                    throw InputError(image_path.string(), "texture image missing or unreadable");
            }
        }
        meshes.push_back(std::move(m));
    }
    return meshes;
}

}  // namespace articulate::sim
