// RGB-D folders in the layouts of public benchmarks:
//  - TUM RGB-D (Sturm et al., IROS 2012): rgb.txt and depth.txt ("timestamp filename" lines),
//    depth in 1/5000 m; colour and depth associated by nearest timestamp (at most 20 ms apart,
//    the tolerance of TUM's associate.py);
//  - Open3D / ICL-NUIM style: color/ and depth/ with a rgbd.match file ("depth color" lines) or
//    equal numbers of files, depth in millimetres;
//  - a single pair: one *color* and one *depth* image (TUM_color.png, TUM_depth.png).
// A camera.json in the folder overrides the default intrinsics.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "articulate/core/error.hpp"
#include "articulate/io/camera_io.hpp"
#include "articulate/io/frame_source.hpp"
#include "image_files.hpp"

namespace articulate::io {

namespace fs = std::filesystem;

namespace {

struct Pair {
    fs::path rgb, depth;
    double timestamp = 0.0;
};

struct Stamped {
    double t;
    fs::path file;
};

std::vector<Stamped> read_list(const fs::path& file) {
    std::ifstream in(file);
    if (!in) throw InputError(file.string(), "cannot be opened");
    std::vector<Stamped> out;
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
        ++n;
        if (line.empty() || line[0] == '#') continue;
        std::istringstream s(line);
        double t = 0.0;
        std::string name;
        if (!(s >> t >> name))
            throw InputError(file.string() + ":" + std::to_string(n), "expected \"timestamp filename\"");
        out.push_back({t, file.parent_path() / name});
    }
    if (out.empty()) throw InputError(file.string(), "lists no frames");
    return out;
}

std::vector<Pair> associate(const std::vector<Stamped>& rgb, const std::vector<Stamped>& depth) {
    constexpr double kMaxDifference = 0.02;  // [s]
    std::vector<Pair> pairs;
    for (const Stamped& c : rgb) {
        const auto it = std::min_element(depth.begin(), depth.end(), [&](const Stamped& a, const Stamped& b) {
            return std::abs(a.t - c.t) < std::abs(b.t - c.t);
        });
        if (it != depth.end() && std::abs(it->t - c.t) <= kMaxDifference)
            pairs.push_back({c.file, it->file, c.t});
    }
    return pairs;
}

bool name_contains(const fs::path& p, const std::string& word) {
    std::string n = p.filename().string();
    std::transform(n.begin(), n.end(), n.begin(), [](unsigned char ch) { return std::tolower(ch); });
    return n.find(word) != std::string::npos;
}

class PairedSource final : public FrameSource {
public:
    PairedSource(std::vector<Pair> pairs, PinholeCamera camera, std::string kind)
        : pairs_(std::move(pairs)), camera_(camera), kind_(std::move(kind)) {}
    const PinholeCamera& camera() const override { return camera_; }
    int num_frames() const override { return static_cast<int>(pairs_.size()); }
    bool has_depth() const override { return true; }
    std::string kind() const override { return kind_; }
    void rewind() override { next_ = 0; }
    std::optional<RgbdFrame> next() override {
        if (next_ >= pairs_.size()) return std::nullopt;
        const size_t i = next_++;
        RgbdFrame f;
        f.index = static_cast<int>(i);
        f.timestamp = pairs_[i].timestamp;
        const cv::Size size(camera_.width, camera_.height);
        f.rgb = detail::read_colour(pairs_[i].rgb, size);
        f.depth = detail::read_depth(pairs_[i].depth, camera_.depth_scale, size);
        return f;
    }

private:
    std::vector<Pair> pairs_;
    PinholeCamera camera_;
    std::string kind_;
    size_t next_ = 0;
};

// Size of the first colour image: folders of this kind carry no camera file.
PinholeCamera default_camera(const fs::path& dir, const fs::path& first_rgb, double fx, double fy,
                             double depth_scale) {
    if (fs::exists(dir / "camera.json")) return read_camera_json(dir / "camera.json");
    const cv::Mat img = detail::read_colour(first_rgb);
    PinholeCamera c;
    c.width = img.cols;
    c.height = img.rows;
    c.fx = fx;
    c.fy = fy;
    c.cx = (img.cols - 1) / 2.0;
    c.cy = (img.rows - 1) / 2.0;
    c.depth_scale = depth_scale;
    return c;
}

}  // namespace

std::unique_ptr<FrameSource> open_tum_folder(const fs::path& dir) {
    if (!fs::is_directory(dir)) throw InputError(dir.string(), "folder not found");
    // TUM RGB-D: default intrinsics of the benchmark's ROS driver (fx = fy = 525 px), depth 1/5000 m.
    if (fs::exists(dir / "rgb.txt") || fs::exists(dir / "depth.txt")) {
        for (const char* f : {"rgb.txt", "depth.txt"})
            if (!fs::exists(dir / f)) throw InputError((dir / f).string(), "missing: a TUM folder needs rgb.txt and depth.txt");
        auto pairs = associate(read_list(dir / "rgb.txt"), read_list(dir / "depth.txt"));
        if (pairs.empty()) throw InputError(dir.string(), "no colour and depth images within 20 ms of each other");
        const PinholeCamera cam = default_camera(dir, pairs.front().rgb, 525.0, 525.0, 1.0 / 5000.0);
        return std::make_unique<PairedSource>(std::move(pairs), cam, "TUM RGB-D folder");
    }
    // Open3D / ICL-NUIM: intrinsics of ICL-NUIM (Handa et al., ICRA 2014): fx = 481.2, |fy| = 480 px.
    if (fs::is_directory(dir / "color") && fs::is_directory(dir / "depth")) {
        std::vector<Pair> pairs;
        if (fs::exists(dir / "rgbd.match")) {
            std::ifstream in(dir / "rgbd.match");
            std::string d, c;
            while (in >> d >> c) pairs.push_back({dir / c, dir / d, static_cast<double>(pairs.size()) / 30.0});
        } else {
            const auto colours = detail::list_images(dir / "color");
            const auto depths = detail::list_images(dir / "depth");
            if (colours.size() != depths.size())
                throw InputError(dir.string(), "color/ holds " + std::to_string(colours.size()) +
                                                   " images but depth/ " + std::to_string(depths.size()));
            for (size_t i = 0; i < colours.size(); ++i)
                pairs.push_back({colours[i], depths[i], static_cast<double>(i) / 30.0});
        }
        if (pairs.empty()) throw InputError(dir.string(), "color/ and depth/ hold no frames");
        const PinholeCamera cam = default_camera(dir, pairs.front().rgb, 481.2, 480.0, 0.001);
        return std::make_unique<PairedSource>(std::move(pairs), cam, "RGB-D folder (color/, depth/)");
    }
    // A single colour + depth pair, TUM scale.
    fs::path colour, depth;
    for (const fs::path& f : detail::list_images(dir)) {
        if (name_contains(f, "depth")) depth = f;
        else if (name_contains(f, "color") || name_contains(f, "rgb")) colour = f;
    }
    if (colour.empty() || depth.empty())
        throw InputError(dir.string(), "not a recognised RGB-D folder: expected camera.json with rgb/, "
                                       "rgb.txt and depth.txt, color/ and depth/, or a *color* and a *depth* image");
    const PinholeCamera cam = default_camera(dir, colour, 525.0, 525.0, 1.0 / 5000.0);
    return std::make_unique<PairedSource>(std::vector<Pair>{{colour, depth, 0.0}}, cam, "TUM RGB-D frame pair");
}

}  // namespace articulate::io
