#include "articulate/interaction/pcd_reader.hpp"

#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include "articulate/core/error.hpp"

namespace articulate::interaction {

namespace {

namespace fs = std::filesystem;

const pcl::PCLPointField* find_field(const pcl::PCLPointCloud2& c, const std::string& name) {
    for (const auto& f : c.fields)
        if (f.name == name) return &f;
    return nullptr;
}

std::string field_list(const pcl::PCLPointCloud2& c) {
    std::string s;
    for (const auto& f : c.fields) s += (s.empty() ? "" : " ") + f.name;
    return s.empty() ? "none" : s;
}

/// PCL would fail (or read garbage) on a cut-off body; the sizes are checked from the header
/// so that the error says what is wrong. binary: points * point_step bytes follow the header;
/// binary_compressed: two uint32 sizes, then the compressed block.
void check_body_size(const fs::path& path, const pcl::PCLPointCloud2& header, int data_type,
                     unsigned data_idx) {
    const auto file_size = fs::file_size(path);
    const uint64_t points = static_cast<uint64_t>(header.width) * header.height;
    if (data_type == 1) {
        const uint64_t need = data_idx + points * header.point_step;
        if (file_size < need)
            throw InputError(path.string(), "truncated: binary data needs " + std::to_string(need) +
                                                " bytes, file has " + std::to_string(file_size));
    } else if (data_type == 2) {
        std::ifstream f(path, std::ios::binary);
        f.seekg(data_idx);
        uint32_t sizes[2] = {0, 0};
        if (!f.read(reinterpret_cast<char*>(sizes), sizeof(sizes)))
            throw InputError(path.string(), "truncated: no compressed data after the header");
        const uint64_t need = data_idx + 8ull + sizes[0];
        if (file_size < need)
            throw InputError(path.string(), "truncated: compressed data needs " +
                                                std::to_string(need) + " bytes, file has " +
                                                std::to_string(file_size));
        if (sizes[1] != points * header.point_step)
            throw InputError(path.string(), "corrupt: uncompressed size " + std::to_string(sizes[1]) +
                                                " does not match " + std::to_string(points) +
                                                " points");
    }
}

template <typename T>
T read_as(const uint8_t* p) {
    T v;
    std::memcpy(&v, p, sizeof(T));
    return v;
}

}  // namespace

OrganizedCloud read_organized_pcd(const fs::path& path) {
    const std::string name = path.string();
    if (!fs::is_regular_file(path)) throw InputError(name, "no such file");

    pcl::PCDReader reader;
    pcl::PCLPointCloud2 header;
    Eigen::Vector4f origin;
    Eigen::Quaternionf orientation;
    int version = 0, data_type = 0;
    unsigned data_idx = 0;
    if (reader.readHeader(name, header, origin, orientation, version, data_type, data_idx) < 0)
        throw InputError(name, "not a readable PCD file (bad header)");
    for (const char* axis : {"x", "y", "z"}) {
        const auto* f = find_field(header, axis);
        if (!f || f->datatype != pcl::PCLPointField::FLOAT32 || f->count != 1)
            throw InputError(name, std::string("needs float fields x y z; has fields: ") +
                                       field_list(header));
    }
    check_body_size(path, header, data_type, data_idx);

    pcl::PCLPointCloud2 cloud2;
    if (reader.read(name, cloud2) < 0 ||
        cloud2.data.size() < static_cast<size_t>(cloud2.width) * cloud2.height * cloud2.point_step)
        throw InputError(name, "unreadable point data");

    OrganizedCloud cloud;
    cloud.width = static_cast<int>(cloud2.width);
    cloud.height = static_cast<int>(cloud2.height);
    const size_t n = static_cast<size_t>(cloud.width) * cloud.height;
    const auto* fx = find_field(cloud2, "x");
    const auto* fy = find_field(cloud2, "y");
    const auto* fz = find_field(cloud2, "z");
    const auto* fl = find_field(cloud2, "label");
    const auto* fc = find_field(cloud2, "rgba");
    if (!fc) fc = find_field(cloud2, "rgb");
    if (fl && fl->datatype != pcl::PCLPointField::UINT32 && fl->datatype != pcl::PCLPointField::INT32)
        throw InputError(name, "field 'label' must be a 32-bit integer");
    if (fc && fc->datatype != pcl::PCLPointField::UINT32 && fc->datatype != pcl::PCLPointField::FLOAT32)
        throw InputError(name, "colour field must be 32 bits");

    cloud.points.resize(n);
    if (fl) cloud.labels.resize(n);
    if (fc) cloud.rgb.create(cloud.height, cloud.width, CV_8UC3);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (size_t i = 0; i < n; ++i) {
        const uint8_t* p = cloud2.data.data() + i * cloud2.point_step;
        Eigen::Vector3f q(read_as<float>(p + fx->offset), read_as<float>(p + fy->offset),
                          read_as<float>(p + fz->offset));
        if (!q.allFinite()) q.setConstant(nan);
        cloud.points[i] = q;
        if (fl) cloud.labels[i] = read_as<uint32_t>(p + fl->offset);
        if (fc) {
            const uint32_t c = read_as<uint32_t>(p + fc->offset);  // packed 0xAARRGGBB
            cloud.rgb.at<cv::Vec3b>(static_cast<int>(i) / cloud.width, static_cast<int>(i) % cloud.width) =
                cv::Vec3b(c & 0xff, (c >> 8) & 0xff, (c >> 16) & 0xff);
        }
    }
    if (cloud.num_valid_points() == 0) throw InputError(name, "no valid point (every z is NaN or <= 0)");
    return cloud;
}

}  // namespace articulate::interaction
