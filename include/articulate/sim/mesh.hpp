#pragma once
// Triangle meshes for the renderer: built-in primitives (cuboids, cylinders) and OBJ files.
// Vertices are in the frame of the link or body that carries the mesh, in metres.
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <vector>

#include "articulate/core/se3.hpp"

namespace articulate::sim {

struct Mesh {
    std::vector<Eigen::Vector3f> positions;  ///< [m], three per triangle (flat shading)
    std::vector<Eigen::Vector3f> normals;    ///< unit, one per vertex
    std::vector<Eigen::Vector2f> uvs;        ///< one per vertex, or empty (no texture coordinates)
    Eigen::Vector3f colour{0.7f, 0.7f, 0.7f};  ///< diffuse RGB in [0, 1]
    cv::Mat texture;  ///< CV_8UC3 BGR image mapped through uvs; empty = none

    size_t num_triangles() const { return positions.size() / 3; }
    bool has_texture_image() const { return !texture.empty() && uvs.size() == positions.size(); }
};

/// Axis-aligned cuboid centred at the origin with edge lengths `size` [m].
Mesh make_cuboid(const Eigen::Vector3d& size, const Eigen::Vector3f& colour = {0.7f, 0.7f, 0.7f});
/// Cylinder along z centred at the origin.
Mesh make_cylinder(double radius, double length, int segments = 32,
                   const Eigen::Vector3f& colour = {0.7f, 0.7f, 0.7f});
/// The mesh with every vertex mapped by `T` after scaling by `scale` about the origin.
Mesh transformed(const Mesh& mesh, const Pose& T, double scale = 1.0);
/// Appends `b` to `a` when both share colour and texture state (used to merge primitives).
void append(Mesh& a, const Mesh& b);

/// Loads an OBJ file (with its MTL materials and diffuse texture images): one mesh per material.
/// Throws InputError naming the file when it is missing or malformed.
std::vector<Mesh> load_obj(const std::filesystem::path& file);

}  // namespace articulate::sim
