#include "articulate/sim/renderer.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdlib>
#include <mutex>
#include <random>
#include <stdexcept>
#include <string>
#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>

#include <opencv2/imgproc.hpp>

namespace articulate::sim {

namespace {

// One EGL display for the process: eglTerminate would destroy every renderer's context, so the
// display is initialised once and left to the driver's exit handler.
EGLDisplay egl_display() {
    static EGLDisplay display = EGL_NO_DISPLAY;
    static std::once_flag once;
    std::call_once(once, [] {
        // Software rasterisation (Mesa llvmpipe) gives the same images on every machine.
        setenv("LIBGL_ALWAYS_SOFTWARE", "1", 0);
        auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
            eglGetProcAddress("eglGetPlatformDisplayEXT"));
        if (!get_platform_display) return;
        EGLDisplay d =
            get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        EGLint major = 0, minor = 0;
        if (d != EGL_NO_DISPLAY && eglInitialize(d, &major, &minor)) display = d;
    });
    return display;
}

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec2 uv;
uniform mat4 projection;
uniform mat4 camera_from_mesh;
out vec3 p_camera;
out vec3 n_camera;
out vec3 p_mesh;
out vec3 n_mesh;
out vec2 tex_uv;
void main() {
    vec4 p = camera_from_mesh * vec4(position, 1.0);
    p_camera = p.xyz;
    n_camera = mat3(camera_from_mesh) * normal;
    p_mesh = position;
    n_mesh = normal;
    tex_uv = uv;
    gl_Position = projection * p;
}
)";

// Texture modes: 0 flat colour, 1 image through uv, 2 procedural pattern projected on the
// mesh's dominant-normal plane (tri-planar), so it stays fixed to the part as it moves.
const char* kFragmentShader = R"(#version 330 core
in vec3 p_camera;
in vec3 n_camera;
in vec3 p_mesh;
in vec3 n_mesh;
in vec2 tex_uv;
uniform int texture_mode;
uniform sampler2D image;
uniform vec3 colour;
uniform vec2 pattern_offset;
uniform float pattern_tile;
uniform uint label;
uniform float ambient;
uniform int num_lights;
uniform vec3 light_dir[4];
uniform float light_intensity[4];
layout(location = 0) out vec4 out_colour;
layout(location = 1) out float out_depth;
layout(location = 2) out uint out_label;
void main() {
    vec3 albedo = colour;
    if (texture_mode == 1) {
        albedo = texture(image, vec2(tex_uv.x, 1.0 - tex_uv.y)).rgb * colour;
    } else if (texture_mode == 2) {
        vec3 a = abs(n_mesh);
        vec2 st = a.x > a.y && a.x > a.z ? p_mesh.yz : (a.y > a.z ? p_mesh.xz : p_mesh.xy);
        albedo = texture(image, st / pattern_tile + pattern_offset).rgb * (0.45 + 0.55 * colour);
    }
    vec3 n = normalize(n_camera);
    if (dot(n, -p_camera) < 0.0) n = -n;  // two-sided: meshes need not be closed or consistent
    float shade = ambient;
    for (int i = 0; i < num_lights; ++i)
        shade += light_intensity[i] * max(dot(n, normalize(light_dir[i])), 0.0);
    out_colour = vec4(clamp(albedo * shade, 0.0, 1.0), 1.0);
    out_depth = p_camera.z;
    out_label = label;
}
)";

GLuint compile(GLenum type, const char* source) {
    GLuint s = glCreateShader(type);
    glShaderSource(s, 1, &source, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[2048];
        glGetShaderInfoLog(s, sizeof(log), nullptr, log);
        throw std::runtime_error(std::string("renderer: shader compilation failed: ") + log);
    }
    return s;
}

GLuint upload_texture(const cv::Mat& bgr) {
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    GLuint tex = 0;
    glGenTextures(1, &tex);
    glBindTexture(GL_TEXTURE_2D, tex);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, rgb.cols, rgb.rows, 0, GL_RGB, GL_UNSIGNED_BYTE,
                 rgb.ptr());
    glGenerateMipmap(GL_TEXTURE_2D);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
    return tex;
}

}  // namespace

cv::Mat procedural_texture(uint64_t seed, int size) {
    // Random blobs and bars of random colours over coarse noise: many corners at several scales
    // (for KLT and SIFT), and no periodic structure within one tile.
    std::mt19937 rng(static_cast<uint32_t>(seed * 2654435761u + 12345u));
    std::uniform_int_distribution<int> pos(0, size - 1), grey(60, 200), rad(3, size / 14);
    cv::Mat noise(size / 16, size / 16, CV_8UC3);
    for (int y = 0; y < noise.rows; ++y)
        for (int x = 0; x < noise.cols; ++x)
            noise.at<cv::Vec3b>(y, x) =
                cv::Vec3b(static_cast<uchar>(grey(rng)), static_cast<uchar>(grey(rng)),
                          static_cast<uchar>(grey(rng)));
    cv::Mat tex;
    cv::resize(noise, tex, cv::Size(size, size), 0, 0, cv::INTER_LINEAR);
    std::uniform_int_distribution<int> channel(0, 255), shape(0, 2);
    for (int i = 0; i < size / 3; ++i) {
        const cv::Scalar c(channel(rng), channel(rng), channel(rng));
        const cv::Point p(pos(rng), pos(rng));
        const int r = rad(rng);
        switch (shape(rng)) {
            case 0:
                cv::circle(tex, p, r, c, cv::FILLED, cv::LINE_8);
                break;
            case 1:
                cv::rectangle(tex, p, p + cv::Point(r, r / 2 + 2), c, cv::FILLED);
                break;
            default:
                cv::line(tex, p, p + cv::Point(r, -r), c, 2);
                break;
        }
    }
    return tex;
}

double texture_detail(const cv::Mat& bgr, Eigen::Vector3f* mean_rgb) {
    if (bgr.empty() || bgr.type() != CV_8UC3)
        throw std::invalid_argument("texture_detail: expected a non-empty 8-bit BGR image");
    if (mean_rgb) {
        const cv::Scalar m = cv::mean(bgr);
        *mean_rgb =
            Eigen::Vector3f(static_cast<float>(m[2] / 255.0), static_cast<float>(m[1] / 255.0),
                            static_cast<float>(m[0] / 255.0));
    }
    cv::Mat grey, small, blurred;
    cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
    grey.convertTo(grey, CV_32F);
    cv::resize(grey, small, cv::Size(64, 64), 0, 0, cv::INTER_AREA);
    cv::GaussianBlur(small, blurred, cv::Size(0, 0), 2.0);
    cv::Scalar mean, sd;
    cv::meanStdDev(small - blurred, mean, sd);
    return sd[0];
}

struct Renderer::Impl {
    PinholeCamera camera;
    RenderSettings settings;
    EGLDisplay display = EGL_NO_DISPLAY;
    EGLContext context = EGL_NO_CONTEXT;
    GLuint program = 0, fbo = 0, colour_rb = 0, depth_rb = 0, label_rb = 0, zbuffer = 0;
    GLuint pattern = 0;
    struct GpuMesh {
        GLuint vao = 0, vbo = 0, texture = 0;
        GLsizei count = 0;
        int mode = 0;
        Eigen::Vector3f colour;
        Eigen::Vector2f offset;
    };
    std::vector<GpuMesh> meshes;

    void make_current() const {
        if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context))
            throw std::runtime_error("renderer: eglMakeCurrent failed");
    }
    GLint uniform(const char* name) const { return glGetUniformLocation(program, name); }
};

Renderer::Renderer(const PinholeCamera& camera, const RenderSettings& settings)
    : impl_(std::make_unique<Impl>()) {
    auto& s = *impl_;
    std::string why;
    if (!camera.is_valid(&why)) throw std::invalid_argument("renderer: camera: " + why);
    s.camera = camera;
    s.settings = settings;
    s.display = egl_display();
    if (s.display == EGL_NO_DISPLAY)
        throw std::runtime_error(
            "renderer: no EGL surfaceless display (EGL_MESA_platform_surfaceless; "
            "install libegl-mesa0 and libgl1-mesa-dri)");
    if (!eglBindAPI(EGL_OPENGL_API)) throw std::runtime_error("renderer: eglBindAPI failed");
    const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                      3,
                                      EGL_CONTEXT_MINOR_VERSION,
                                      3,
                                      EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                      EGL_NONE};
    s.context = eglCreateContext(s.display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, context_attribs);
    if (s.context == EGL_NO_CONTEXT)
        throw std::runtime_error("renderer: cannot create an OpenGL 3.3 core context (EGL error " +
                                 std::to_string(eglGetError()) + ")");
    s.make_current();

    GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader);
    GLuint fs = compile(GL_FRAGMENT_SHADER, kFragmentShader);
    s.program = glCreateProgram();
    glAttachShader(s.program, vs);
    glAttachShader(s.program, fs);
    glLinkProgram(s.program);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint linked = 0;
    glGetProgramiv(s.program, GL_LINK_STATUS, &linked);
    if (!linked) throw std::runtime_error("renderer: shader program does not link");

    // Framebuffer: colour, metric depth and label attachments plus a z-buffer for visibility.
    auto renderbuffer = [&](GLenum format, GLenum attachment) {
        GLuint rb = 0;
        glGenRenderbuffers(1, &rb);
        glBindRenderbuffer(GL_RENDERBUFFER, rb);
        glRenderbufferStorage(GL_RENDERBUFFER, format, camera.width, camera.height);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER, rb);
        return rb;
    };
    glGenFramebuffers(1, &s.fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, s.fbo);
    s.colour_rb = renderbuffer(GL_RGBA8, GL_COLOR_ATTACHMENT0);
    s.depth_rb = renderbuffer(GL_R32F, GL_COLOR_ATTACHMENT1);
    s.label_rb = renderbuffer(GL_R16UI, GL_COLOR_ATTACHMENT2);
    s.zbuffer = renderbuffer(GL_DEPTH_COMPONENT24, GL_DEPTH_ATTACHMENT);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw std::runtime_error("renderer: framebuffer incomplete");
    const GLenum buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2};
    glDrawBuffers(3, buffers);
    glViewport(0, 0, camera.width, camera.height);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE);
    glDisable(GL_DITHER);
    s.pattern = upload_texture(procedural_texture(settings.texture_seed));
}

Renderer::~Renderer() {
    auto& s = *impl_;
    if (s.context == EGL_NO_CONTEXT) return;
    if (eglMakeCurrent(s.display, EGL_NO_SURFACE, EGL_NO_SURFACE, s.context)) {
        for (auto& m : s.meshes) {
            glDeleteVertexArrays(1, &m.vao);
            glDeleteBuffers(1, &m.vbo);
            if (m.texture != 0 && m.texture != s.pattern) glDeleteTextures(1, &m.texture);
        }
        glDeleteTextures(1, &s.pattern);
        GLuint rbs[] = {s.colour_rb, s.depth_rb, s.label_rb, s.zbuffer};
        glDeleteRenderbuffers(4, rbs);
        glDeleteFramebuffers(1, &s.fbo);
        glDeleteProgram(s.program);
        eglMakeCurrent(s.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    }
    eglDestroyContext(s.display, s.context);
}

int Renderer::add_mesh(const Mesh& mesh) {
    auto& s = *impl_;
    s.make_current();
    Impl::GpuMesh g;
    g.count = static_cast<GLsizei>(mesh.positions.size());
    g.colour = mesh.colour;
    // Each mesh gets its own place on the pattern, so neighbouring parts do not look alike.
    std::mt19937 rng(
        static_cast<uint32_t>(s.settings.texture_seed * 7919u + s.meshes.size() * 104729u + 1u));
    std::uniform_real_distribution<float> u01(0.0f, 1.0f);
    g.offset = Eigen::Vector2f(u01(rng), u01(rng));
    const bool uv = mesh.uvs.size() == mesh.positions.size();
    std::vector<float> data;
    data.reserve(mesh.positions.size() * 8);
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
        const auto& p = mesh.positions[i];
        const auto& n = mesh.normals[i];
        data.insert(data.end(), {p.x(), p.y(), p.z(), n.x(), n.y(), n.z()});
        data.push_back(uv ? mesh.uvs[i].x() : 0.0f);
        data.push_back(uv ? mesh.uvs[i].y() : 0.0f);
    }
    glGenVertexArrays(1, &g.vao);
    glBindVertexArray(g.vao);
    glGenBuffers(1, &g.vbo);
    glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(),
                 GL_STATIC_DRAW);
    const GLsizei stride = 8 * sizeof(float);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(0));
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<void*>(3 * sizeof(float)));
    glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<void*>(6 * sizeof(float)));
    for (GLuint a = 0; a < 3; ++a) glEnableVertexAttribArray(a);
    glBindVertexArray(0);
    Eigen::Vector3f mean_rgb = Eigen::Vector3f::Ones();
    const bool plain_image =
        mesh.has_texture_image() && s.settings.procedural_texture &&
        texture_detail(mesh.texture, &mean_rgb) < s.settings.min_texture_detail;
    if (mesh.has_texture_image() && !plain_image) {
        g.mode = 1;
        g.texture = upload_texture(mesh.texture);
    } else if (s.settings.procedural_texture) {
        // Untextured, or an image too plain to track (the data's README: "add texture where
        // tracking needs it"): the pattern, in the image's tint.
        g.mode = 2;
        g.texture = s.pattern;
        if (plain_image) g.colour = g.colour.cwiseProduct(mean_rgb);
    }
    s.meshes.push_back(g);
    return static_cast<int>(s.meshes.size()) - 1;
}

int Renderer::num_meshes() const { return static_cast<int>(impl_->meshes.size()); }
const PinholeCamera& Renderer::camera() const { return impl_->camera; }

RenderImages Renderer::render(const std::vector<DrawItem>& items, const Lighting& lighting) {
    auto& s = *impl_;
    const auto& c = s.camera;
    s.make_current();
    glBindFramebuffer(GL_FRAMEBUFFER, s.fbo);
    const auto& bg = s.settings.background;
    const GLfloat clear_colour[] = {bg.x(), bg.y(), bg.z(), 1.0f};
    const GLfloat clear_depth[] = {0.0f, 0.0f, 0.0f, 0.0f};
    const GLuint clear_label[] = {0, 0, 0, 0};
    glClearBufferfv(GL_COLOR, 0, clear_colour);
    glClearBufferfv(GL_COLOR, 1, clear_depth);
    glClearBufferuiv(GL_COLOR, 2, clear_label);
    glClear(GL_DEPTH_BUFFER_BIT);

    // Projection from the intrinsics. Image row v is drawn at window row v (OpenGL counts rows
    // from the bottom), so glReadPixels returns the image top row first without a flip.
    const double n = s.settings.near_plane, f = s.settings.far_plane;
    Eigen::Matrix4f P = Eigen::Matrix4f::Zero();
    P(0, 0) = static_cast<float>(2.0 * c.fx / c.width);
    P(0, 2) = static_cast<float>(2.0 * (c.cx + 0.5) / c.width - 1.0);
    P(1, 1) = static_cast<float>(2.0 * c.fy / c.height);
    P(1, 2) = static_cast<float>(2.0 * (c.cy + 0.5) / c.height - 1.0);
    P(2, 2) = static_cast<float>((f + n) / (f - n));
    P(2, 3) = static_cast<float>(-2.0 * f * n / (f - n));
    P(3, 2) = 1.0f;

    glUseProgram(s.program);
    glUniformMatrix4fv(s.uniform("projection"), 1, GL_FALSE, P.data());
    glUniform1f(s.uniform("ambient"), static_cast<float>(lighting.ambient));
    const int num_lights = std::min<int>(4, static_cast<int>(lighting.lights.size()));
    glUniform1i(s.uniform("num_lights"), num_lights);
    for (int i = 0; i < num_lights; ++i) {
        const Eigen::Vector3f d =
            lighting.lights[static_cast<size_t>(i)].direction_camera.cast<float>();
        const std::string idx = "[" + std::to_string(i) + "]";
        glUniform3f(s.uniform(("light_dir" + idx).c_str()), d.x(), d.y(), d.z());
        glUniform1f(s.uniform(("light_intensity" + idx).c_str()),
                    static_cast<float>(lighting.lights[static_cast<size_t>(i)].intensity));
    }
    glUniform1i(s.uniform("image"), 0);
    glUniform1f(s.uniform("pattern_tile"), static_cast<float>(s.settings.texture_tile));
    const GLint u_model = s.uniform("camera_from_mesh"), u_mode = s.uniform("texture_mode"),
                u_colour = s.uniform("colour"), u_offset = s.uniform("pattern_offset"),
                u_label = s.uniform("label");
    glActiveTexture(GL_TEXTURE0);
    for (const auto& item : items) {
        if (item.mesh < 0 || item.mesh >= static_cast<int>(s.meshes.size()))
            throw std::out_of_range("renderer: unknown mesh handle " + std::to_string(item.mesh));
        const auto& m = s.meshes[static_cast<size_t>(item.mesh)];
        const Eigen::Matrix4f M = item.T_camera_mesh.matrix().cast<float>();
        glUniformMatrix4fv(u_model, 1, GL_FALSE, M.data());
        glUniform1i(u_mode, m.mode);
        glUniform3f(u_colour, m.colour.x(), m.colour.y(), m.colour.z());
        glUniform2f(u_offset, m.offset.x(), m.offset.y());
        glUniform1ui(u_label, item.label);
        glBindTexture(GL_TEXTURE_2D, m.texture);
        glBindVertexArray(m.vao);
        glDrawArrays(GL_TRIANGLES, 0, m.count);
    }
    glBindVertexArray(0);

    RenderImages out;
    out.rgb.create(c.height, c.width, CV_8UC3);
    out.depth.create(c.height, c.width, CV_32FC1);
    out.labels.create(c.height, c.width, CV_16UC1);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    // RGBA is the framebuffer's own layout (a plain copy in Mesa); the swizzle to BGR is one
    // vectorised OpenCV pass.
    cv::Mat rgba(c.height, c.width, CV_8UC4);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glReadPixels(0, 0, c.width, c.height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.ptr());
    cv::cvtColor(rgba, out.rgb, cv::COLOR_RGBA2BGR);
    glReadBuffer(GL_COLOR_ATTACHMENT1);
    glReadPixels(0, 0, c.width, c.height, GL_RED, GL_FLOAT, out.depth.ptr());
    glReadBuffer(GL_COLOR_ATTACHMENT2);
    glReadPixels(0, 0, c.width, c.height, GL_RED_INTEGER, GL_UNSIGNED_SHORT, out.labels.ptr());
    if (const GLenum err = glGetError(); err != GL_NO_ERROR)
        throw std::runtime_error("renderer: OpenGL error " + std::to_string(err));
    return out;
}

}  // namespace articulate::sim
