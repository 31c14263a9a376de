// The push-to-segment loop against the MuJoCo tabletop simulator: the perception's declared
// objects are judged by the rendered ground-truth labels, and their grasp poses by the true
// object poses.
#include <map>

#include <gtest/gtest.h>

#include "articulate/interaction/push_loop.hpp"
#include "articulate/sim/tabletop.hpp"

namespace {

using namespace articulate;
using namespace articulate::interaction;

class JudgedWorld : public PushWorld {
public:
    explicit JudgedWorld(const sim::TabletopScene& scene) : world_(scene, 7) {}
    const PinholeCamera& camera() const override { return world_.camera(); }
    RgbdFrame observe() override { return world_.render(); }
    std::vector<RgbdFrame> push(const Eigen::Vector3d& start, const Eigen::Vector3d& dir,
                                double distance, int frames) override {
        return world_.push(start, dir, distance, frames, &labels_);
    }
    bool take_away(const SegmentedObject& object) override {
        std::map<int, int> votes;
        for (const auto& p : object.pixels)
            ++votes[labels_.back().at<uint16_t>(static_cast<int>(std::lround(p.y())), static_cast<int>(std::lround(p.x())))];
        int id = 0, n = 0;
        for (auto [k, c] : votes)
            if (c > n) std::tie(id, n) = std::tie(k, c);
        const auto ids = world_.object_ids();
        if (id <= 0 || n < 0.8 * object.pixels.size() || std::find(ids.begin(), ids.end(), id) == ids.end()) {
            ++wrong;
            return false;
        }
        if (object.grasp.ok)
            grasp_errors.push_back((object.grasp.centroid - world_.T_camera_object(id).translation()).norm());
        world_.remove_object(id);
        ++segmented;
        return true;
    }
    int segmented = 0, wrong = 0;
    std::vector<double> grasp_errors;

private:
    sim::TabletopWorld world_;
    std::vector<cv::Mat> labels_;
};

TEST(PushLoopSim, SegmentsATallBoxBehindALowOne) {
    const sim::TabletopScene scene = sim::make_clutter_scene(4, 100);
    JudgedWorld world(scene);
    PushLoopConfig config;
    config.max_pushes = 3;
    const PushLoopResult r = run_push_loop(world, config);
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_GE(world.segmented, 1) << r.message;
    EXPECT_LE(static_cast<int>(r.pushes.size()), 3);
    // The grasp frame sits at the visible part's centroid: within a few centimetres of the
    // object's true centre (the hidden back and bottom pull the true centre away).
    ASSERT_FALSE(world.grasp_errors.empty());
    for (double e : world.grasp_errors) EXPECT_LT(e, 0.04);
}

}  // namespace
