// Reader of the sequence folder format (docs/formats.md): camera.json, rgb/, depth/, frames.csv.
// Everything that can be checked without decoding images is checked when the folder is opened,
// so that a bad recording fails at once instead of after minutes of processing.
#include <fstream>
#include <sstream>

#include "articulate/core/error.hpp"
#include "articulate/io/camera_io.hpp"
#include "articulate/io/frame_source.hpp"
#include "image_files.hpp"

namespace articulate::io {

namespace fs = std::filesystem;

namespace {

bool parse_index(const std::string& stem, long& index) {
    if (stem.empty() || stem.find_first_not_of("0123456789") != std::string::npos) return false;
    index = std::stol(stem);
    return true;
}

// Frame files must be numbered consecutively; a gap usually means a dropped or deleted frame,
// which would silently break the constant-rate assumption of the trackers.
void check_numbering(const fs::path& dir, const std::vector<fs::path>& files) {
    long prev = -1;
    for (size_t i = 0; i < files.size(); ++i) {
        long index = 0;
        if (!parse_index(files[i].stem().string(), index))
            throw InputError(files[i].string(), "frame file names must be numbers (e.g. 000000.png)");
        if (i > 0 && index == prev)
            throw InputError(files[i].string(), "frame number repeats (another file has the same number)");
        if (i > 0 && index != prev + 1)
            throw InputError(dir.string(), "gap in frame numbering: " +
                                               files[i - 1].filename().string() + " is followed by " +
                                               files[i].filename().string());
        prev = index;
    }
}

std::vector<double> read_frames_csv(const fs::path& file, size_t num_frames) {
    std::vector<double> t(num_frames);
    for (size_t i = 0; i < num_frames; ++i) t[i] = static_cast<double>(i) / 30.0;
    if (!fs::exists(file)) return t;
    std::ifstream in(file);
    std::string line;
    int line_no = 0;
    while (std::getline(in, line)) {
        ++line_no;
        if (line.empty() || line[0] == '#' || line.rfind("index", 0) == 0) continue;
        std::istringstream s(line);
        std::string a, b;
        if (!std::getline(s, a, ',') || !std::getline(s, b))
            throw InputError(file.string() + ":" + std::to_string(line_no),
                             "expected \"index,timestamp_s\"");
        try {
            const long index = std::stol(a);
            const double stamp = std::stod(b);
            if (index < 0 || static_cast<size_t>(index) >= num_frames) continue;
            t[static_cast<size_t>(index)] = stamp;
        } catch (const std::exception&) {
            throw InputError(file.string() + ":" + std::to_string(line_no),
                             "not numbers: \"" + line + "\"");
        }
    }
    return t;
}

class SequenceFolderSource final : public FrameSource {
public:
    explicit SequenceFolderSource(const fs::path& dir) : dir_(dir) {
        if (!fs::exists(dir)) throw InputError(dir.string(), "folder not found");
        if (!fs::is_directory(dir)) throw InputError(dir.string(), "not a folder");
        if (fs::is_empty(dir)) throw InputError(dir.string(), "empty folder");
        const fs::path cam = dir / "camera.json";
        if (!fs::exists(cam)) throw InputError(cam.string(), "missing: a sequence folder needs camera.json");
        camera_ = read_camera_json(cam);
        rgb_ = detail::list_images(dir / "rgb");
        if (rgb_.empty()) throw InputError((dir / "rgb").string(), "missing or holds no PNG/JPEG images");
        check_numbering(dir / "rgb", rgb_);
        if (fs::is_directory(dir / "depth")) {
            for (const fs::path& f : rgb_) {
                fs::path d = dir / "depth" / (f.stem().string() + ".png");
                if (!fs::exists(d))
                    throw InputError(d.string(), "missing: depth/ must hold one PNG per rgb/ frame");
                depth_.push_back(d);
            }
        }
        timestamps_ = read_frames_csv(dir / "frames.csv", rgb_.size());
    }

    const PinholeCamera& camera() const override { return camera_; }
    int num_frames() const override { return static_cast<int>(rgb_.size()); }
    bool has_depth() const override { return !depth_.empty(); }
    std::string kind() const override { return "sequence folder"; }
    void rewind() override { next_ = 0; }

    std::optional<RgbdFrame> next() override {
        if (next_ >= rgb_.size()) return std::nullopt;
        const size_t i = next_++;  // advance first: a corrupt frame can be skipped by the caller
        RgbdFrame f;
        f.index = static_cast<int>(i);
        f.timestamp = timestamps_[i];
        const cv::Size size(camera_.width, camera_.height);
        f.rgb = detail::read_colour(rgb_[i], size);
        if (!depth_.empty()) f.depth = detail::read_depth(depth_[i], camera_.depth_scale, size);
        return f;
    }

private:
    fs::path dir_;
    PinholeCamera camera_;
    std::vector<fs::path> rgb_, depth_;
    std::vector<double> timestamps_;
    size_t next_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> open_sequence_folder(const fs::path& dir) {
    return std::make_unique<SequenceFolderSource>(dir);
}

}  // namespace articulate::io
