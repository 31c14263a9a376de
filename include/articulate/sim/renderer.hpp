#pragma once
// Offscreen OpenGL 3.3 renderer through EGL (Mesa, surfaceless: no display, no GPU needed).
// Draws meshes at given camera-frame poses and reads back colour, metric depth (the camera-frame
// z of the visible surface, exact up to float rounding) and a per-pixel integer label.
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "articulate/core/camera.hpp"
#include "articulate/core/se3.hpp"
#include "articulate/sim/mesh.hpp"

namespace articulate::sim {

struct Light {
    Eigen::Vector3d direction_camera{0.3, -0.6, -0.75};  ///< towards the light, camera frame
    double intensity = 0.65;                             ///< relative to a white surface
};

struct Lighting {
    double ambient = 0.35;  ///< light reaching every surface
    std::vector<Light> lights{Light{}};
};

struct RenderSettings {
    /// Meshes without a texture image get a seeded procedural pattern (random blobs on noise),
    /// fixed to the mesh, so that feature trackers find corners; false: flat colour.
    bool procedural_texture = true;
    /// A texture image whose detail (texture_detail) is under this many grey levels is drawn
    /// like an untextured mesh: the procedural pattern, tinted by the image's mean colour. The
    /// wood and metal images of PartNet-Mobility models are that plain (1.2-3.6 levels; the
    /// pattern 18.6) and give a tracker no corners; labels and logos (24) keep their image.
    /// 0: every image as it is. Ignored when procedural_texture is false.
    double min_texture_detail = 6.0;
    uint64_t texture_seed = 0;
    double texture_tile = 0.25;  ///< [m] side of one repetition of the procedural pattern
    double near_plane = 0.02;    ///< [m]
    double far_plane = 30.0;     ///< [m]
    Eigen::Vector3f background{0.12f, 0.12f, 0.14f};  ///< RGB in [0, 1] where nothing is drawn
};

struct DrawItem {
    int mesh = 0;  ///< handle from Renderer::add_mesh
    Pose T_camera_mesh = Pose::Identity();
    uint16_t label = 0;  ///< written to the label image
};

struct RenderImages {
    cv::Mat rgb;     ///< CV_8UC3 BGR
    cv::Mat depth;   ///< CV_32FC1 [m], 0 where nothing is drawn
    cv::Mat labels;  ///< CV_16UC1
};

class Renderer {
public:
    /// Throws std::runtime_error naming the EGL or GL step that failed.
    explicit Renderer(const PinholeCamera& camera, const RenderSettings& settings = {});
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    /// Uploads a mesh; returns its handle (0, 1, 2, ... in the order of the calls).
    int add_mesh(const Mesh& mesh);
    int num_meshes() const;
    const PinholeCamera& camera() const;

    RenderImages render(const std::vector<DrawItem>& items, const Lighting& lighting = {});

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// The seeded procedural pattern (CV_8UC3, size x size) the renderer tiles over untextured meshes.
cv::Mat procedural_texture(uint64_t seed, int size = 512);

/// How much a texture image offers a corner detector, independent of its resolution: the
/// standard deviation in grey levels of the image shrunk to 64 x 64 pixels (about its size on
/// screen for a furniture part a few metres away) minus its Gaussian blur of 2 pixels, i.e. of
/// the detail that survives the renderer's mipmapping. The image's mean colour goes to
/// `mean_rgb` (RGB in [0, 1]) when given.
double texture_detail(const cv::Mat& bgr, Eigen::Vector3f* mean_rgb = nullptr);

}  // namespace articulate::sim
