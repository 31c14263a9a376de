// ROS 1 bags (format 2.0) through rosbag_storage: colour and depth images as RGB-D frames.
//
// rosbag_storage indexes the bag and reads the raw bytes of each message. A bag without its
// index (a recording cut short: the index is written at close) is read record by record here
// instead (scan_unindexed), as rosbag_storage's C++ API has no reindexing (only the Python
// `rosbag reindex` does that). The three message
// types used here (sensor_msgs/Image, CompressedImage, CameraInfo) are decoded from those
// bytes below, after their MD5 sums confirm the layout. The generated message headers
// (libsensor-msgs-dev) do not compile as C++20 (they use std::allocator<void>::rebind, removed
// in C++20), and the ROS wire format of these three types is a fixed, documented layout
// (ROS serialization: little-endian integers, strings and arrays prefixed by a uint32 length).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "articulate/core/error.hpp"
#include "articulate/io/frame_source.hpp"
#include "image_files.hpp"

#ifdef ARTICULATE_HAVE_ROSBAG
#include <rosbag/bag.h>
#include <rosbag/view.h>
#endif

namespace articulate::io {

namespace fs = std::filesystem;

bool is_rosbag_file(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    char magic[13] = {};
    in.read(magic, sizeof magic);
    return in.gcount() == sizeof magic && std::memcmp(magic, "#ROSBAG V2.0\n", sizeof magic) == 0;
}

#ifndef ARTICULATE_HAVE_ROSBAG

std::unique_ptr<FrameSource> open_rosbag(const fs::path& file, const BagTopics&) {
    if (!fs::exists(file)) throw InputError(file.string(), "file not found");
    throw InputError(file.string(),
                     "is a ROS bag, and this build of articulate reads none (rebuild with "
                     "librosbag-storage-dev installed, as scripts/install-deps does)");
}

#else

namespace {

/// One message of a bag read record by record: its connection's topic and type, record time,
/// and where its bytes lie in the file.
struct RawMessage {
    std::string topic, datatype, md5;
    double time = 0.0;  ///< [s] record time
    std::uint64_t offset = 0;
    std::uint32_t size = 0;
};

/// The "name=value" fields of a record header (format 2.0).
std::map<std::string, std::string> header_fields(const std::string& h) {
    std::map<std::string, std::string> out;
    for (size_t at = 0; at + 4 <= h.size();) {
        std::uint32_t n = 0;
        std::memcpy(&n, h.data() + at, 4);
        at += 4;
        if (n > h.size() - at) throw std::out_of_range("a record header ends early");
        const std::string field = h.substr(at, n);
        at += n;
        const size_t eq = field.find('=');
        if (eq == std::string::npos) throw std::out_of_range("a record header field has no '='");
        out[field.substr(0, eq)] = field.substr(eq + 1);
    }
    return out;
}

template <class T>
T field_value(const std::map<std::string, std::string>& f, const std::string& name) {
    T v{};
    const auto it = f.find(name);
    if (it == f.end() || it->second.size() != sizeof v)
        throw std::out_of_range("a record without its " + name + " field");
    std::memcpy(&v, it->second.data(), sizeof v);
    return v;
}

/// The index position in the bag's file header record (format 2.0: after the magic line, a
/// record header of "name=value" fields, index_pos a uint64), or nullopt when the header cannot
/// be read. rosbag_storage reports a bag cut short after its header was rewritten (index_pos
/// past the end) only as a failed read; this tells the two apart.
std::optional<std::uint64_t> index_position(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    in.seekg(13);
    std::uint32_t header_len = 0;
    if (!in.read(reinterpret_cast<char*>(&header_len), 4) || header_len > 4096) return std::nullopt;
    std::string header(header_len, '\0');
    if (!in.read(header.data(), header_len)) return std::nullopt;
    try {
        return field_value<std::uint64_t>(header_fields(header), "index_pos");
    } catch (const std::out_of_range&) {
        return std::nullopt;
    }
}

/// The messages of a bag without an index, read record by record (the format 2.0 layout: the
/// bag header record, then chunks of connection and message-data records, each chunk followed
/// by its index records; a chunk still open when the recording stopped has size 0 and its
/// records follow it directly). Stops at the first record the file cuts off; `cut` says whether
/// one was. Throws std::out_of_range on a malformed record and std::runtime_error on a
/// compressed chunk (bz2, lz4: not read here).
std::vector<RawMessage> scan_unindexed(const fs::path& file, bool& cut) {
    std::ifstream in(file, std::ios::binary);
    const std::uint64_t size = fs::file_size(file);
    std::map<std::uint32_t, std::array<std::string, 3> > connections;  // topic, type, md5
    std::vector<RawMessage> out;
    cut = false;
    // Reads the records of [pos, end); false when one is cut off at `end`.
    const std::function<bool(std::uint64_t, std::uint64_t, bool)> records =
        [&](std::uint64_t pos, std::uint64_t end, bool top) -> bool {
        while (pos < end) {
            std::uint32_t header_len = 0, data_len = 0;
            if (end - pos < 4) return false;
            in.seekg(static_cast<std::streamoff>(pos));
            in.read(reinterpret_cast<char*>(&header_len), 4);
            if (end - pos - 4 < header_len + 4ull) return false;
            std::string h(header_len, '\0');
            in.read(h.data(), header_len);
            in.read(reinterpret_cast<char*>(&data_len), 4);
            const std::uint64_t data = pos + 8 + header_len;
            if (!in)
                throw std::out_of_range("cannot read the record at byte " + std::to_string(pos));
            const auto f = header_fields(h);
            const std::uint8_t op = field_value<std::uint8_t>(f, "op");
            const bool whole = end - data >= data_len;
            if (op == 0x05 && top) {  // chunk
                const auto c = f.find("compression");
                if (c == f.end() || c->second != "none")
                    throw std::runtime_error(
                        "its chunks are compressed (" + (c == f.end() ? "?" : c->second) +
                        "), which is read only through the index; `rosbag reindex` restores it");
                // A chunk the file cuts off still holds whole records before the cut.
                if (data_len > 0 && !records(data, whole ? data + data_len : end, false))
                    return false;
                if (!whole) return false;
            } else if (!whole) {
                return false;
            } else if (op == 0x07) {  // connection: its header holds the topic, its data the type
                std::string d(data_len, '\0');
                in.read(d.data(), data_len);
                const auto c = header_fields(d);
                const auto get = [&](const char* k) {
                    const auto it = c.find(k);
                    return it == c.end() ? std::string() : it->second;
                };
                const auto topic = f.find("topic");
                connections[field_value<std::uint32_t>(f, "conn")] = {
                    topic == f.end() ? get("topic") : topic->second, get("type"), get("md5sum")};
            } else if (op == 0x02) {  // message data
                const auto c = connections.find(field_value<std::uint32_t>(f, "conn"));
                if (c == connections.end())
                    throw std::out_of_range("a message at byte " + std::to_string(pos) +
                                            " of a connection not yet defined");
                const std::uint64_t t = field_value<std::uint64_t>(f, "time");
                RawMessage m;
                m.topic = c->second[0];
                m.datatype = c->second[1];
                m.md5 = c->second[2];
                m.time = static_cast<double>(t & 0xffffffffu) +
                         static_cast<double>(t >> 32) * 1e-9;  // sec, then nsec
                m.offset = data;
                m.size = data_len;
                out.push_back(std::move(m));
            } else if (op != 0x03 && op != 0x04 && op != 0x06) {  // bag header, index, chunk info
                throw std::out_of_range("a record of unknown kind (op " + std::to_string(op) +
                                        ") at byte " + std::to_string(pos));
            }
            pos = data + data_len;
        }
        return true;
    };
    cut = !records(13, size, true);
    return out;
}

constexpr const char* kImageType = "sensor_msgs/Image";
constexpr const char* kImageMd5 = "060021388200f6f0f447d0fcd9c64743";
constexpr const char* kCompressedType = "sensor_msgs/CompressedImage";
constexpr const char* kCompressedMd5 = "8f7a12909da2c9d3332d540a0977563f";
constexpr const char* kCameraInfoType = "sensor_msgs/CameraInfo";
constexpr const char* kCameraInfoMd5 = "c9a58c1b0b154e0e6da7578cb991d214";

/// [s] Depth is paired with the colour frame received nearest in time, if within this: under
/// half the 33 ms between frames of a 30 Hz camera, so that no depth image serves two frames.
constexpr double kMaxDepthOffset = 0.016;

/// Reads the ROS wire format (little-endian) of one message; throws `fail` past its end.
class Reader {
public:
    Reader(const std::vector<std::uint8_t>& bytes, std::string what)
        : bytes_(bytes), what_(std::move(what)) {}
    std::uint32_t u32() {
        std::uint32_t v;
        take(&v, 4);
        return v;
    }
    std::uint8_t u8() {
        std::uint8_t v;
        take(&v, 1);
        return v;
    }
    double f64() {
        double v;
        take(&v, 8);
        return v;
    }
    std::string str() {
        const std::uint32_t n = u32();
        need(n);
        std::string s(reinterpret_cast<const char*>(bytes_.data() + at_), n);
        at_ += n;
        return s;
    }
    /// A uint8[] field: its bytes stay in the message buffer.
    std::pair<const std::uint8_t*, size_t> bytes() {
        const std::uint32_t n = u32();
        need(n);
        const std::uint8_t* p = bytes_.data() + at_;
        at_ += n;
        return {p, n};
    }
    /// std_msgs/Header: seq, stamp, frame_id; returns the stamp [s].
    double header() {
        u32();
        const std::uint32_t sec = u32(), nsec = u32();
        str();
        return sec + nsec * 1e-9;
    }
    void skip(size_t n) {
        need(n);
        at_ += n;
    }

private:
    void need(size_t n) const {
        if (bytes_.size() - at_ < n) throw std::out_of_range(what_ + " ends early");
    }
    void take(void* out, size_t n) {
        need(n);
        std::memcpy(out, bytes_.data() + at_, n);  // x86 and ARM are little-endian, as ROS
        at_ += n;
    }
    const std::vector<std::uint8_t>& bytes_;
    std::string what_;
    size_t at_ = 0;
};

/// The decoded image of one message, CV_8UC3 BGR for colour or CV_32FC1 metres for depth.
struct Decoded {
    cv::Mat image;
    double stamp = 0.0;  ///< [s] header stamp
};

/// What a topic carries, from its first message.
enum class Role { None, Colour, Depth };

/// A message of the bag: through rosbag_storage's index, or where a bag read record by record
/// holds its bytes.
struct Message {
    std::optional<rosbag::MessageInstance> instance;
    std::uint64_t offset = 0;
    std::uint32_t size = 0;
    double time = 0.0;  ///< [s] record time
};

struct Topic {
    std::string name, datatype;
    Role role = Role::None;
    bool grey = false;              ///< a mono8 colour topic: one in colour is preferred
    std::vector<Message> messages;  // in time order
};

bool colour_encoding(const std::string& e) {
    return e == "bgr8" || e == "rgb8" || e == "bgra8" || e == "rgba8" || e == "mono8";
}
bool depth_encoding(const std::string& e) { return e == "16UC1" || e == "mono16" || e == "32FC1"; }

/// The role of an image message: colour for 8-bit colour or grey, depth for 16-bit millimetres
/// or float metres (REP 118); a compressed image is colour unless it is compressedDepth.
/// `grey`: an 8-bit grey image (mono8).
Role role_of(const std::string& datatype, const std::vector<std::uint8_t>& buf,
             const std::string& where, bool& grey) {
    Reader r(buf, where);
    r.header();
    grey = false;
    if (datatype == kImageType) {
        r.u32();
        r.u32();
        const std::string enc = r.str();
        grey = enc == "mono8";
        return colour_encoding(enc) ? Role::Colour : depth_encoding(enc) ? Role::Depth : Role::None;
    }
    const std::string format = r.str();
    if (format.find("compressedDepth") == std::string::npos) return Role::Colour;
    return format.rfind("16UC1", 0) == 0 || format.rfind("mono16", 0) == 0 ? Role::Depth
                                                                           : Role::None;
}

Decoded decode(const std::string& datatype, const std::vector<std::uint8_t>& buf, Role role,
               const std::string& where) {
    Reader r(buf, where);
    Decoded d;
    d.stamp = r.header();
    if (datatype == kCompressedType) {
        const std::string format = r.str();
        auto [p, n] = r.bytes();
        if (role == Role::Depth) {
            // compressed_depth_image_transport: a 12-byte configuration header, then a PNG.
            if (n < 12) throw InputError(where, "compressedDepth image without its header");
            p += 12;
            n -= 12;
        }
        const cv::Mat png(1, static_cast<int>(n), CV_8UC1, const_cast<std::uint8_t*>(p));
        const cv::Mat img =
            cv::imdecode(png, role == Role::Depth ? cv::IMREAD_UNCHANGED : cv::IMREAD_COLOR);
        if (img.empty()) throw InputError(where, "cannot decode the " + format + " image");
        if (role == Role::Colour) {
            d.image = img;
        } else {
            if (img.type() != CV_16UC1) throw InputError(where, "compressed depth is not 16-bit");
            img.convertTo(d.image, CV_32FC1, 0.001);
        }
        return d;
    }
    const std::uint32_t height = r.u32(), width = r.u32();
    const std::string enc = r.str();
    const bool big_endian = r.u8() != 0;
    const std::uint32_t step = r.u32();
    auto [p, n] = r.bytes();
    if (role == Role::Colour ? !colour_encoding(enc) : !depth_encoding(enc))
        throw InputError(where, "encoding '" + enc + "', where the topic began with " +
                                    (role == Role::Colour ? "colour" : "depth"));
    const int bytes_per_pixel = enc == "bgra8" || enc == "rgba8" || enc == "32FC1" ? 4
                                : enc == "bgr8" || enc == "rgb8"                   ? 3
                                : enc == "mono8"                                   ? 1
                                                                                   : 2;
    if (width == 0 || height == 0 || width > 16384 || height > 16384)
        throw InputError(where,
                         "image size " + std::to_string(width) + "x" + std::to_string(height));
    if (step < width * static_cast<std::uint32_t>(bytes_per_pixel) ||
        n < static_cast<size_t>(step) * height)
        throw InputError(where, std::to_string(width) + "x" + std::to_string(height) + " " + enc +
                                    " with row step " + std::to_string(step) + " needs " +
                                    std::to_string(static_cast<size_t>(step) * height) +
                                    " bytes, has " + std::to_string(n));
    if (big_endian && bytes_per_pixel > 1 && role == Role::Depth)
        throw InputError(where, "big-endian depth is not supported");
    const int type = enc == "32FC1"         ? CV_32FC1
                     : bytes_per_pixel == 2 ? CV_16UC1
                     : bytes_per_pixel == 1 ? CV_8UC1
                     : bytes_per_pixel == 3 ? CV_8UC3
                                            : CV_8UC4;
    const cv::Mat view(static_cast<int>(height), static_cast<int>(width), type,
                       const_cast<std::uint8_t*>(p), step);
    if (role == Role::Colour) {
        if (enc == "bgr8")
            d.image = view.clone();
        else if (enc == "rgb8")
            cv::cvtColor(view, d.image, cv::COLOR_RGB2BGR);
        else if (enc == "bgra8")
            cv::cvtColor(view, d.image, cv::COLOR_BGRA2BGR);
        else if (enc == "rgba8")
            cv::cvtColor(view, d.image, cv::COLOR_RGBA2BGR);
        else
            cv::cvtColor(view, d.image, cv::COLOR_GRAY2BGR);
    } else if (type == CV_32FC1) {
        d.image = view.clone();  // metres; NaN or 0 = no measurement, as in RgbdFrame
    } else {
        view.convertTo(d.image, CV_32FC1, 0.001);  // millimetres (REP 118); 0 = none
    }
    return d;
}

/// fx, fy, cx, cy from a CameraInfo's K, for an image of width x height.
std::optional<PinholeCamera> camera_of(const std::vector<std::uint8_t>& buf,
                                       const std::string& where) {
    Reader r(buf, where);
    r.header();
    PinholeCamera c;
    c.height = static_cast<int>(r.u32());
    c.width = static_cast<int>(r.u32());
    r.str();              // distortion model
    r.skip(8 * r.u32());  // D
    double K[9];
    for (double& k : K) k = r.f64();
    if (!(K[0] > 0.0 && K[4] > 0.0)) return std::nullopt;  // an uncalibrated camera: K = 0
    c.fx = K[0];
    c.fy = K[4];
    c.cx = K[2];
    c.cy = K[5];
    return c;
}

std::string topic_list(const std::map<std::string, Topic>& topics) {
    std::string s;
    for (const auto& [name, t] : topics)
        s += (s.empty() ? "" : ", ") + name + " (" + t.datatype + ")";
    return s.empty() ? "none" : s;
}

class RosbagSource final : public FrameSource {
public:
    RosbagSource(const fs::path& file, const BagTopics& wanted) : file_(file), wanted_(wanted) {
        if (!fs::exists(file)) throw InputError(file.string(), "file not found");
        if (fs::is_directory(file)) throw InputError(file.string(), "is a folder, expected a bag");
        if (fs::file_size(file) == 0) throw InputError(file.string(), "empty file (0 bytes)");
        if (!is_rosbag_file(file))
            throw InputError(file.string(), "not a ROS bag (no '#ROSBAG V2.0' header)");
        // Without its index (never written: the recording was cut short, or the header was
        // rewritten with an index past the end) the bag is read record by record.
        bool indexed = true;
        try {
            bag_.open(file.string(), rosbag::bagmode::Read);
        } catch (const rosbag::BagUnindexedException&) {
            indexed = false;
        } catch (const rosbag::BagException& e) {
            const std::optional<std::uint64_t> pos = index_position(file);
            if (!(pos && *pos >= fs::file_size(file)))
                throw InputError(file.string(), std::string("cannot read the bag: ") + e.what());
            indexed = false;
        }
        try {
            if (indexed) {
                scan_indexed();
            } else {
                bool cut = false;
                const std::vector<RawMessage> raw = scan_unindexed(file, cut);
                index_note_ = "none: read record by record (" + std::to_string(raw.size()) +
                              " messages" + (cut ? "; the last record is cut off" : "") + ")";
                for (const RawMessage& m : raw) {
                    Message msg;
                    msg.offset = m.offset;
                    msg.size = m.size;
                    msg.time = m.time;
                    add(m.topic, m.datatype, m.md5, std::move(msg));
                }
                if (topics_.empty())
                    throw InputError(file.string(),
                                     "the bag has no index and no complete message before it "
                                     "ends (a recording cut short)");
            }
            choose();
        } catch (const rosbag::BagException& e) {
            throw InputError(file.string(), std::string("cannot read the bag: ") + e.what());
        } catch (const std::out_of_range& e) {
            throw InputError(file.string(), e.what());
        } catch (const std::runtime_error& e) {
            if (dynamic_cast<const InputError*>(&e)) throw;
            throw InputError(file.string(), std::string("has no index, and ") + e.what());
        }
    }

    const PinholeCamera& camera() const override { return camera_; }
    int num_frames() const override { return static_cast<int>(colour_->messages.size()); }
    bool has_depth() const override { return depth_ != nullptr; }
    std::string kind() const override { return "ROS bag"; }
    std::vector<std::pair<std::string, std::string> > details() const override {
        return {{"colour_topic", colour_->name + " (" + colour_->datatype + ")"},
                {"depth_topic", depth_ ? depth_->name + " (" + depth_->datatype + ")" : "none"},
                {"camera_info_topic",
                 camera_info_.empty() ? "none (default intrinsics)" : camera_info_},
                {"index", index_note_.empty() ? "yes" : index_note_}};
    }
    void rewind() override { next_ = 0; }

    std::optional<RgbdFrame> next() override {
        if (next_ >= colour_->messages.size()) return std::nullopt;
        const size_t i = next_++;
        RgbdFrame f;
        f.index = static_cast<int>(i);
        const Message& m = colour_->messages[i];
        const Decoded c = read(m, Role::Colour, *colour_, i);
        if (c.image.cols != camera_.width || c.image.rows != camera_.height)
            throw InputError(where(*colour_, i), "is " + std::to_string(c.image.cols) + "x" +
                                                     std::to_string(c.image.rows) +
                                                     ", the first frame " +
                                                     std::to_string(camera_.width) + "x" +
                                                     std::to_string(camera_.height));
        f.rgb = c.image;
        f.timestamp = c.stamp;
        if (depth_) {
            const std::optional<size_t> j = nearest_depth(m.time);
            if (j) {
                const Decoded d = read(depth_->messages[*j], Role::Depth, *depth_, *j);
                if (d.image.size() != f.rgb.size())
                    throw InputError(where(*depth_, *j),
                                     "depth is " + std::to_string(d.image.cols) + "x" +
                                         std::to_string(d.image.rows) + ", colour " +
                                         std::to_string(f.rgb.cols) + "x" +
                                         std::to_string(f.rgb.rows) +
                                         " (depth must be registered to the colour camera)");
                f.depth = d.image;
            } else {
                // No depth near this frame: a frame without measurements, not a missing one.
                f.depth = cv::Mat(f.rgb.size(), CV_32FC1,
                                  cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
            }
        }
        return f;
    }

private:
    std::string where(const Topic& t, size_t i) const {
        return file_.string() + ": topic " + t.name + ", message " + std::to_string(i);
    }

    /// The message's bytes (ROS serialization), through rosbag_storage or from the file.
    std::vector<std::uint8_t> bytes(const Message& m, const std::string& where) const {
        if (m.instance) {
            std::vector<std::uint8_t> buf(m.instance->size());
            ros::serialization::OStream s(buf.data(), static_cast<std::uint32_t>(buf.size()));
            m.instance->write(s);
            return buf;
        }
        std::vector<std::uint8_t> buf(m.size);
        if (!raw_.is_open()) raw_.open(file_, std::ios::binary);
        raw_.clear();
        raw_.seekg(static_cast<std::streamoff>(m.offset));
        raw_.read(reinterpret_cast<char*>(buf.data()), static_cast<std::streamsize>(buf.size()));
        if (!raw_) throw InputError(where, "cannot read its bytes");
        return buf;
    }

    Decoded read(const Message& m, Role role, const Topic& t, size_t i) const {
        const std::string at = where(t, i);
        try {
            return decode(t.datatype, bytes(m, at), role, at);
        } catch (const rosbag::BagException& e) {
            throw InputError(at, std::string("cannot read: ") + e.what());
        } catch (const std::out_of_range& e) {
            throw InputError(at, e.what());
        }
    }

    /// Files a message under its topic: image and camera-info messages of the known layouts
    /// (their MD5 sums), the role of an image topic from its first message.
    void add(const std::string& topic, const std::string& type, const std::string& md5, Message m) {
        const bool image = type == kImageType && md5 == kImageMd5;
        const bool compressed = type == kCompressedType && md5 == kCompressedMd5;
        const bool info = type == kCameraInfoType && md5 == kCameraInfoMd5;
        Topic& t = topics_[topic];
        t.name = topic;
        t.datatype = type;
        if (!image && !compressed && !info) return;
        if (t.messages.empty() && !info)
            t.role = role_of(type, bytes(m, where(t, 0)), where(t, 0), t.grey);
        t.messages.push_back(std::move(m));
    }

    void scan_indexed() {
        rosbag::View view(bag_);
        for (const rosbag::MessageInstance& m : view) {
            Message msg;
            msg.instance.emplace(m);
            msg.time = m.getTime().toSec();
            add(m.getTopic(), m.getDataType(), m.getMD5Sum(), std::move(msg));
        }
    }

    /// Picks the colour and depth topics (the ones with the most messages; among depth topics a
    /// registered or aligned one first) and the colour camera's intrinsics.
    void choose() {
        const auto pick = [&](Role role) -> Topic* {
            Topic* best = nullptr;
            const auto registered = [](const Topic& t) {
                return t.name.find("registered") != std::string::npos ||
                       t.name.find("aligned") != std::string::npos;
            };
            // Depth: a registered topic first; colour: one in colour before a grey one (a depth
            // or IR visualisation in mono8); then the one with the most messages.
            const auto preferred = [&](const Topic& t) {
                return role == Role::Depth ? registered(t) : !t.grey;
            };
            for (auto& [name, t] : topics_) {
                if (t.role != role || t.messages.empty()) continue;
                if (!best ||
                    (preferred(t) != preferred(*best) ? preferred(t)
                                                      : t.messages.size() > best->messages.size()))
                    best = &t;
            }
            return best;
        };
        // A topic named by the caller instead of the choice.
        const auto named = [&](const std::string& name, Role role, const char* what) -> Topic* {
            const auto it = topics_.find(name);
            if (it == topics_.end())
                throw InputError(file_.string(),
                                 "has no topic " + name + "; topics: " + topic_list(topics_));
            if (it->second.role != role || it->second.messages.empty())
                throw InputError(file_.string(), "topic " + name + " (" + it->second.datatype +
                                                     ") holds no " + what + " images");
            return &it->second;
        };
        colour_ = wanted_.colour.empty() ? pick(Role::Colour)
                                         : named(wanted_.colour, Role::Colour, "colour");
        if (!colour_)
            throw InputError(file_.string(),
                             "no colour image topic (sensor_msgs/Image in bgr8, rgb8, bgra8, rgba8 "
                             "or mono8, or sensor_msgs/CompressedImage); topics: " +
                                 topic_list(topics_));
        depth_ =
            wanted_.depth.empty() ? pick(Role::Depth) : named(wanted_.depth, Role::Depth, "depth");
        if (depth_)
            for (const Message& m : depth_->messages) depth_times_.push_back(m.time);

        // The first frame sets the image size; the intrinsics come from the colour topic's
        // camera_info (its sibling topic, as image_transport publishes them), else from any
        // CameraInfo of that size, else the Kinect-class default of the other readers.
        const Decoded first = read(colour_->messages.front(), Role::Colour, *colour_, 0);
        const std::string info_name =
            colour_->name.substr(0, colour_->name.rfind('/') + 1) + "camera_info";
        std::optional<PinholeCamera> cam;
        const auto try_info = [&](const Topic& t) {
            if (cam || t.datatype != kCameraInfoType || t.messages.empty()) return;
            cam = camera_of(bytes(t.messages.front(), where(t, 0)), where(t, 0));
            if (cam && (cam->width != first.image.cols || cam->height != first.image.rows))
                cam.reset();
            if (cam) camera_info_ = t.name;
        };
        if (topics_.count(info_name)) try_info(topics_.at(info_name));
        for (const auto& [name, t] : topics_) try_info(t);
        camera_ = cam ? *cam : detail::kinect_class_camera(first.image.cols, first.image.rows);
        camera_.depth_scale = 0.001;  // millimetres, as 16UC1 depth (REP 118)
    }

    std::optional<size_t> nearest_depth(double t) const {
        const auto it = std::lower_bound(depth_times_.begin(), depth_times_.end(), t);
        std::optional<size_t> best;
        double best_dt = kMaxDepthOffset;
        for (auto c : {it, it == depth_times_.begin() ? it : std::prev(it)}) {
            if (c == depth_times_.end()) continue;
            const double dt = std::abs(*c - t);
            if (dt <= best_dt) {
                best_dt = dt;
                best = static_cast<size_t>(c - depth_times_.begin());
            }
        }
        return best;
    }

    fs::path file_;
    BagTopics wanted_;
    rosbag::Bag bag_;
    std::map<std::string, Topic> topics_;
    Topic* colour_ = nullptr;
    Topic* depth_ = nullptr;
    std::vector<double> depth_times_;
    std::string camera_info_;  ///< the topic the intrinsics come from; empty: the default
    std::string index_note_;   ///< empty: the bag's index was read; else how it was read
    mutable std::ifstream raw_;  ///< a bag read record by record
    PinholeCamera camera_;
    size_t next_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> open_rosbag(const fs::path& file, const BagTopics& topics) {
    return std::make_unique<RosbagSource>(file, topics);
}

#endif

}  // namespace articulate::io
