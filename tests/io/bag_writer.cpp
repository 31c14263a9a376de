#include "bag_writer.hpp"

#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

namespace articulate::test {

void write_bag(const std::filesystem::path& file, const std::vector<BagMessage>& messages, bool bz2,
               std::uint32_t chunk_bytes) {
    rosbag::Bag bag;
    bag.open(file.string(), rosbag::bagmode::Write);
    if (bz2) bag.setCompression(rosbag::compression::BZ2);
    if (chunk_bytes > 0) bag.setChunkThreshold(chunk_bytes);
    for (const BagMessage& m : messages) {
        const ros::Time t(m.time);
        // Every message gets the same header and is written at its record time.
        const auto write = [&](auto& msg) {
            msg.header.stamp = t;
            msg.header.frame_id = "camera";
            bag.write(m.topic, t, msg);
        };
        if (m.kind == BagMessage::Kind::Image) {
            sensor_msgs::Image img;
            img.width = static_cast<std::uint32_t>(m.width);
            img.height = static_cast<std::uint32_t>(m.height);
            img.encoding = m.encoding;
            img.step = m.step;
            img.data = m.data;
            write(img);
        } else if (m.kind == BagMessage::Kind::CompressedImage) {
            sensor_msgs::CompressedImage img;
            img.format = m.encoding;
            img.data = m.data;
            write(img);
        } else {
            sensor_msgs::CameraInfo info;
            info.width = static_cast<std::uint32_t>(m.width);
            info.height = static_cast<std::uint32_t>(m.height);
            info.distortion_model = "plumb_bob";
            info.D = {0.0, 0.0, 0.0, 0.0, 0.0};
            info.K = {m.fx, 0.0, m.cx, 0.0, m.fy, m.cy, 0.0, 0.0, 1.0};
            info.R = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
            info.P = {m.fx, 0.0, m.cx, 0.0, 0.0, m.fy, m.cy, 0.0, 0.0, 0.0, 1.0, 0.0};
            write(info);
        }
    }
    bag.close();
}

}  // namespace articulate::test
