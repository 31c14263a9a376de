// Ground truth of the scripted scenes against what is rendered and against itself: model
// points moved by the true T_camera_body land on their body's pixels in the label image, and
// each joint's axis, origin and values reproduce the relative motion of its two bodies.
#include <gtest/gtest.h>

#include <cmath>

#include "articulate/core/error.hpp"
#include "articulate/sim/scripted_simulation.hpp"
#include "articulate/sim/simulate.hpp"

namespace articulate::sim {
namespace {

Scene builtin(const std::string& name, int frames, int width) {
    SimulateOptions o;
    o.scene = name;
    o.frames = frames;
    o.width = width;
    return resolve_scene(o);
}

struct Agreement {
    long checked = 0;
    long agree = 0;
};

// Points spread over every triangle of every body, moved by the true pose, projected; where the
// point is the visible surface (ideal depth within 1.5 mm) the label must be the body's id.
Agreement reproject(ScriptedSimulation& sim, int frame) {
    Agreement a;
    const RenderImages img = sim.render(frame);
    const auto& cam = sim.camera();
    for (const auto& body : sim.ground_truth().bodies) {
        const auto pts = sim.body_points(body.id);
        const Pose& T = body.trajectory.T_camera_body[static_cast<size_t>(frame)];
        for (size_t k = 0; k + 2 < pts.size(); k += 3)
            for (int s = 1; s <= 5; ++s)
                for (int r = 1; r <= 5 - s; ++r) {
                    // Barycentric grid inside the triangle, away from its edges.
                    const double wa = s / 6.0, wb = r / 6.0;
                    const Eigen::Vector3d p =
                        T * (pts[k] + wa * (pts[k + 1] - pts[k]) + wb * (pts[k + 2] - pts[k]));
                    const auto uv = cam.project(p);
                    if (!uv || !cam.in_image(*uv)) continue;
                    const int u = static_cast<int>(std::lround(uv->x())),
                              v = static_cast<int>(std::lround(uv->y()));
                    if (u < 0 || v < 0 || u >= cam.width || v >= cam.height) continue;
                    if (std::abs(img.depth.at<float>(v, u) - p.z()) > 1.5e-3) continue;
                    ++a.checked;
                    a.agree += img.labels.at<uint16_t>(v, u) == body.id;
                }
    }
    return a;
}

class GroundTruthScenes : public ::testing::TestWithParam<std::string> {};

TEST_P(GroundTruthScenes, PosesReprojectOntoTheirBodysLabels) {
    ScriptedSimulation sim(builtin(GetParam(), 5, 320), RenderSettings{});
    ASSERT_GE(sim.ground_truth().bodies.size(), 2u);
    std::string why;
    EXPECT_TRUE(sim.ground_truth().is_tree(&why)) << why;
    Agreement total;
    for (int t : {0, 2, 4}) {
        const Agreement f = reproject(sim, t);
        total.checked += f.checked;
        total.agree += f.agree;
    }
    RecordProperty("checked", static_cast<int>(total.checked));
    RecordProperty("agree", static_cast<int>(total.agree));
    ASSERT_GT(total.checked, 30);
    EXPECT_GE(static_cast<double>(total.agree) / total.checked, 0.95)
        << total.agree << " of " << total.checked;
}

TEST_P(GroundTruthScenes, JointsReproduceTheRelativeMotion) {
    ScriptedSimulation sim(builtin(GetParam(), 7, 64), RenderSettings{});
    const auto& truth = sim.ground_truth();
    int checked = 0;
    for (const auto& j : truth.joints) {
        if (j.type != JointType::Revolute && j.type != JointType::Prismatic) continue;
        const auto& parent = truth.body(j.parent)->trajectory.T_camera_body;
        const auto& child = truth.body(j.child)->trajectory.T_camera_body;
        for (size_t t = 0; t < parent.size(); ++t) {
            // Motion of the child relative to the parent, as a map of points in camera frame 0.
            const Pose D = parent[0] * inverse(parent[t]) * child[t] * inverse(child[0]);
            const double dq = j.values[t] - j.values[0];
            Pose expected = Pose::Identity();
            if (j.type == JointType::Revolute) {
                expected.linear() = so3_exp(dq * j.axis);
                expected.translation() = j.origin - expected.linear() * j.origin;
            } else {
                expected.translation() = dq * j.axis;
            }
            EXPECT_LT((D.matrix() - expected.matrix()).norm(), 1e-9)
                << "joint to " << j.child << " t " << t;
        }
        ++checked;
    }
    EXPECT_GE(checked, 1);
}

INSTANTIATE_TEST_SUITE_P(Builtin, GroundTruthScenes,
                         ::testing::Values("drawers", "door", "laptop", "truck", "book",
                                           "box_occluded", "shelf"));

TEST(Scenes, ExpectedStructure) {
    {
        const auto truth = ScriptedSimulation(builtin("laptop", 4, 64), {}).ground_truth();
        ASSERT_EQ(truth.bodies.size(), 3u);  // static, base (pushed), lid
        ASSERT_EQ(truth.joints.size(), 2u);
        EXPECT_EQ(truth.joints[0].type, JointType::Disconnected);
        EXPECT_EQ(truth.joints[1].type, JointType::Revolute);
        EXPECT_EQ(truth.joints[1].parent, truth.joints[0].child);
    }
    {
        const auto truth = ScriptedSimulation(builtin("drawers", 4, 64), {}).ground_truth();
        ASSERT_EQ(truth.joints.size(), 2u);
        for (const auto& j : truth.joints) {
            EXPECT_EQ(j.type, JointType::Prismatic);
            EXPECT_EQ(j.parent, 0);
        }
    }
    {
        // Rolling without slipping: axle angle = distance / radius at every frame.
        ScriptedSimulation sim(builtin("truck", 6, 64), {});
        const auto& truth = sim.ground_truth();
        ASSERT_EQ(truth.bodies.size(), 4u);
        const auto& body = truth.bodies[1].trajectory;
        for (const auto& j : truth.joints) {
            if (j.type != JointType::Revolute) continue;
            for (int t = 0; t < body.num_frames(); ++t) {
                const double dx = translation_distance(body.T_camera_body[0],
                                                       body.T_camera_body[static_cast<size_t>(t)]);
                EXPECT_NEAR(j.values[static_cast<size_t>(t)] - j.values[0], dx / 0.04, 1e-9);
            }
        }
    }
}

TEST(Scenes, OccluderCoversPartOfTheObjectWithLabelZero) {
    ScriptedSimulation with(builtin("box_occluded", 7, 160), {});
    Scene s = builtin("box_occluded", 7, 160);
    s.occluder.reset();
    ScriptedSimulation without(s, {});
    const cv::Mat a = with.render(3).labels, b = without.render(3).labels;
    EXPECT_LT(cv::countNonZero(a), cv::countNonZero(b));
}

TEST(Scenes, MovingCameraMovesTheStaticBody) {
    ScriptedSimulation sim(builtin("shelf", 5, 64), {});
    const auto& T = sim.ground_truth().bodies[0].trajectory.T_camera_body;
    EXPECT_GT(translation_distance(T.front(), T.back()), 0.05);
}

TEST(Scenes, BadScenesAreClearErrors) {
    const auto parse = [](const std::string& text) -> std::string {
        try {
            scene_from_json(nlohmann::json::parse(text), ".", "", "scene.json");
        } catch (const InputError& e) {
            return e.what();
        }
        return "";
    };
    EXPECT_NE(parse(R"({"objects": [{"builtin": "door", "joints": {"hinge": [[0, 1]]}}]})")
                  .find("no movable joint 'hinge'"),
              std::string::npos);
    EXPECT_NE(parse(R"({"objects": [{"builtin": "spaceship"}]})").find("unknown built-in object"),
              std::string::npos);
    EXPECT_NE(parse(R"({"frames": "many"})").find("scene.json"), std::string::npos);
    EXPECT_NE(parse(R"({"objects": [{"urdf": "data:x.urdf"}]})").find("ARTICULATE_DATA"),
              std::string::npos);
    EXPECT_NE(parse(R"({"frames": 0})").find("frames"), std::string::npos);
    SimulateOptions o;
    o.scene = "no-such-scene";
    try {
        resolve_scene(o);
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("drawers"), std::string::npos) << e.what();
    }
}

TEST(Scenes, KeyframesInterpolateLinearly) {
    Keyframes k{{{0, 1.0}, {10, 3.0}, {20, 3.0}}};
    EXPECT_DOUBLE_EQ(k.at(-5), 1.0);
    EXPECT_DOUBLE_EQ(k.at(5), 2.0);
    EXPECT_DOUBLE_EQ(k.at(15), 3.0);
    EXPECT_DOUBLE_EQ(k.at(99), 3.0);
    EXPECT_TRUE(k.moves());
    const Keyframes still{{{0, 2.0}, {5, 2.0}}};
    EXPECT_FALSE(still.moves());
}

}  // namespace
}  // namespace articulate::sim
