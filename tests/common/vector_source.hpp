#pragma once
// A FrameSource over frames held in memory, for tests that render their own scenes.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "articulate/io/frame_source.hpp"

namespace articulate::test {

class VectorSource : public io::FrameSource {
public:
    VectorSource(PinholeCamera camera, std::vector<RgbdFrame> frames, bool depth = true)
        : camera_(camera), frames_(std::move(frames)), depth_(depth) {}
    const PinholeCamera& camera() const override { return camera_; }
    int num_frames() const override { return static_cast<int>(frames_.size()); }
    bool has_depth() const override { return depth_; }
    std::optional<RgbdFrame> next() override {
        if (pos_ >= frames_.size()) return std::nullopt;
        return frames_[pos_++];
    }
    void rewind() override { pos_ = 0; }
    std::string kind() const override { return "test source"; }

private:
    PinholeCamera camera_;
    std::vector<RgbdFrame> frames_;
    bool depth_;
    size_t pos_ = 0;
};

}  // namespace articulate::test
