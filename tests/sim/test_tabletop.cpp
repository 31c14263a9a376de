// The MuJoCo tabletop: pushes move what they touch along the push, leave the rest, stacks
// settle, and the labels show the objects where their poses put them.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "articulate/sim/tabletop.hpp"

namespace articulate::sim {
namespace {

TabletopScene two_boxes() {
    TabletopScene s = make_clutter_scene(0, 1);
    s.camera.width = 160;
    s.camera.height = 120;
    s.camera.fx = s.camera.fy = 131.25;
    s.camera.cx = 79.5;
    s.camera.cy = 59.5;
    // Square to the push direction, and 15 cm apart along y.
    s.objects[0].T_table_object.linear().setIdentity();
    s.objects[1].T_table_object.translation() =
        s.objects[0].T_table_object.translation() + Eigen::Vector3d(0, 0.15, 0);
    s.objects[1].T_table_object.linear() = s.objects[0].T_table_object.linear();
    return s;
}

TEST(Tabletop, PushMovesTheTouchedObjectAlongThePushAndNothingElse) {
    TabletopWorld world(two_boxes(), 2);
    const Pose a0 = world.T_table_object(1), b0 = world.T_table_object(2);
    TabletopObject box = two_boxes().objects[0];
    box.T_table_object = a0;
    const Eigen::Vector3d d(1, 0, 0);
    const Eigen::Vector3d contact = push_contact_point(box, d);
    const Pose T_cw = inverse(world.T_world_camera());
    std::vector<cv::Mat> labels;
    const auto frames = world.push(T_cw * contact, T_cw.linear() * d, 0.06, 6, &labels);
    ASSERT_EQ(frames.size(), 6u);
    ASSERT_EQ(labels.size(), 6u);
    const Pose a1 = world.T_table_object(1), b1 = world.T_table_object(2);
    const Eigen::Vector3d moved = a1.translation() - a0.translation();
    EXPECT_NEAR(moved.x(), 0.06, 0.012);
    EXPECT_LT(std::abs(moved.y()), 0.01);
    EXPECT_LT(std::abs(moved.z()), 0.002);
    EXPECT_LT(translation_distance(b0, b1), 1e-3);
    EXPECT_EQ(world.last_push_poses().size(), 6u);
    // Labels: the pushed box's pixels move right in the image (camera looks along +y, x right).
    auto centroid_u = [](const cv::Mat& l, int id) {
        const cv::Moments m = cv::moments(l == id, true);
        return m.m10 / std::max(1.0, m.m00);
    };
    EXPECT_GT(centroid_u(labels.back(), 1), centroid_u(labels.front(), 1) + 3.0);
    EXPECT_GT(cv::countNonZero(labels.back() == 2), 20);
}

TEST(Tabletop, EveryLayoutSettlesOnTheTable) {
    for (int i = 0; i < num_clutter_scenes(); ++i) {
        TabletopScene s = make_clutter_scene(i, 3);
        s.camera.width = 80;
        s.camera.height = 60;
        s.camera.fx = s.camera.fy = 65.625;
        s.camera.cx = 39.5;
        s.camera.cy = 29.5;
        TabletopWorld world(s, 3);
        ASSERT_GE(world.object_ids().size(), 2u) << "layout " << i;
        for (const auto& o : s.objects) {
            // Settling moves nothing by more than a few millimetres: no object starts inside
            // another or in the air.
            EXPECT_LT(translation_distance(o.T_table_object, world.T_table_object(o.id)), 0.005)
                << "layout " << i << " object " << o.id;
        }
        cv::Mat labels;
        world.render(&labels);
        int seen = 0;
        for (int id : world.object_ids()) seen += cv::countNonZero(labels == id) > 0;
        EXPECT_GE(seen, 2) << "layout " << i;
    }
    EXPECT_THROW(make_clutter_scene(num_clutter_scenes(), 0), std::out_of_range);
}

TEST(Tabletop, RemoveObjectTakesItOutOfTheWorldAndTheImage) {
    TabletopWorld world(two_boxes(), 2);
    world.remove_object(2);
    EXPECT_EQ(world.object_ids(), std::vector<int>{1});
    cv::Mat labels;
    const RgbdFrame f = world.render(&labels);
    EXPECT_EQ(cv::countNonZero(labels == 2), 0);
    EXPECT_GT(cv::countNonZero(labels == 1), 20);
    EXPECT_THROW(world.T_camera_object(2), std::out_of_range);
    EXPECT_EQ(f.depth.type(), CV_32FC1);
}

TEST(Tabletop, SameSeedSameFrames) {
    TabletopWorld a(two_boxes(), 5), b(two_boxes(), 5);
    const RgbdFrame fa = a.render(), fb = b.render();
    EXPECT_EQ(cv::norm(fa.rgb, fb.rgb, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(fa.depth, fb.depth, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace articulate::sim
