// Table plane, top view and push proposals on exact synthetic depth with known geometry.
#include <gtest/gtest.h>

#include "articulate/interaction/proposal_evaluation.hpp"
#include "articulate/interaction/push_proposals.hpp"
#include "interaction/synthetic_table.hpp"

namespace {

using namespace articulate;
using namespace articulate::interaction;
using articulate::test::Box;

// An L of two touching boxes: A = [-0.10, 0] x [-0.05, 0.05] (8 cm high), B = [0, 0.08] x
// [-0.05, 0.15] (6 cm high). Their union has exactly one concave corner, at (0, 0.05).
const std::vector<Box> kL{{{-0.10, -0.05, 0.0}, {0.0, 0.05, 0.08}}, {{0.0, -0.05, 0.0}, {0.08, 0.15, 0.06}}};
const Eigen::Vector2d kConcaveCorner(0.0, 0.05);

TEST(TablePlane, RecoversTheTable) {
    const auto s = articulate::test::render_table(kL);
    const TablePlane plane = fit_table_plane(s.cloud, {});
    ASSERT_TRUE(plane.ok) << plane.message;
    EXPECT_NEAR(plane.normal.dot(s.normal_camera()), 1.0, 1e-6);  // within 0.1 degree
    EXPECT_NEAR(plane.d, s.d_camera(), 1e-3);
    EXPECT_GT(plane.d, 0.0);
}

TEST(TablePlane, ReportsACloudWithoutPoints) {
    OrganizedCloud empty;
    empty.width = 4;
    empty.height = 1;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    empty.points.assign(4, Eigen::Vector3f(nan, nan, nan));
    const TablePlane plane = fit_table_plane(empty, {});
    EXPECT_FALSE(plane.ok);
    EXPECT_FALSE(plane.message.empty());
}

TEST(TopView, OneGroupForTouchingBoxesTwoForSeparated) {
    const auto touching = articulate::test::render_table(kL);
    const TablePlane p1 = fit_table_plane(touching.cloud, {});
    const TopView v1 = make_top_view(touching.cloud, p1, {});
    ASSERT_TRUE(v1.ok) << v1.message;
    EXPECT_EQ(v1.groups.size(), 1u);
    // Area of the footprint: 0.1 x 0.1 + 0.08 x 0.2 = 0.026 m^2 (within the cell size).
    EXPECT_NEAR(v1.groups[0].area, 0.026, 0.003);

    const std::vector<Box> apart{{{-0.15, -0.05, 0.0}, {-0.07, 0.05, 0.08}}, {{0.05, -0.05, 0.0}, {0.13, 0.05, 0.06}}};
    const auto separated = articulate::test::render_table(apart);
    const TopView v2 = make_top_view(separated.cloud, fit_table_plane(separated.cloud, {}), {});
    EXPECT_EQ(v2.groups.size(), 2u);
}

TEST(PushProposals, ConcaveCornerOfTheL) {
    const auto s = articulate::test::render_table(kL);
    const PushProposalResult r = propose_pushes(s.cloud, s.camera, {});
    ASSERT_TRUE(r.ok) << r.message;
    ASSERT_EQ(r.proposals.size(), 1u) << r.message;
    const PushProposal& p = r.proposals[0];
    EXPECT_TRUE(p.concave);
    const Eigen::Vector3d contact = s.to_table(p.point);
    EXPECT_LT((contact.head<2>() - kConcaveCorner).norm(), 0.012) << contact.transpose();
    // Parallel to the (estimated) table, within 0.05 degree of the true one, into the group:
    // 2 cm ahead lies inside one of the boxes.
    const TablePlane& plane = r.top_view.plane;
    EXPECT_NEAR(plane.normal.dot(p.direction), 0.0, 1e-9);
    const Eigen::Vector3d dir = s.T_table_camera.linear() * p.direction;
    EXPECT_NEAR(dir.z(), 0.0, 1e-3);
    const Eigen::Vector3d ahead = contact + 0.02 * dir;
    bool inside = false;
    for (const Box& b : kL)
        inside |= ahead.x() > b.min.x() && ahead.x() < b.max.x() && ahead.y() > b.min.y() && ahead.y() < b.max.y();
    EXPECT_TRUE(inside) << ahead.transpose();
    // Below the centre of gravity (half the height) of either box, above the table.
    EXPECT_LT(contact.z(), 0.5 * 0.06);
    EXPECT_GT(contact.z(), 0.005);
    // The pixel is the projection of the contact point.
    EXPECT_LT((p.pixel - *s.camera.project(p.point)).norm(), 1e-9);
}

TEST(PushProposals, NoConcaveCornerOnASingleBox) {
    const auto s = articulate::test::render_table({{{-0.05, -0.05, 0.0}, {0.05, 0.05, 0.08}}});
    PushProposalConfig config;
    const PushProposalResult r = propose_pushes(s.cloud, s.camera, config);
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_GE(r.num_corners, 3);  // the visible corners of the square outline
    EXPECT_TRUE(r.proposals.empty());
    // With the fallback: one push into the box, horizontal.
    config.fallback_to_convex = true;
    const PushProposalResult f = propose_pushes(s.cloud, s.camera, config);
    ASSERT_EQ(f.proposals.size(), 1u);
    EXPECT_FALSE(f.proposals[0].concave);
    const Eigen::Vector3d c = s.to_table(f.proposals[0].point);
    const Eigen::Vector3d ahead = s.to_table(f.proposals[0].point + 0.03 * f.proposals[0].direction);
    EXPECT_LT(std::max(std::abs(ahead.x()), std::abs(ahead.y())), 0.05) << "pushes into the box";
    EXPECT_LT(std::abs(std::max(std::abs(c.x()), std::abs(c.y())) - 0.05), 0.01) << "on the outline";
}

// The fallback pushes an elongated isolated box across its major axis toward the camera, so
// that the finger stands behind the box instead of hiding its front from the camera.
TEST(PushProposals, FallbackPushesAcrossTheMajorAxisTowardTheCamera) {
    const auto s = articulate::test::render_table({{{-0.07, -0.03, 0.0}, {0.07, 0.03, 0.06}}});
    PushProposalConfig config;
    config.fallback_to_convex = true;
    const PushProposalResult f = propose_pushes(s.cloud, s.camera, config);
    ASSERT_EQ(f.proposals.size(), 1u) << f.message;
    // The camera looks along +y of the table: toward it is -y.
    const Eigen::Vector3d dir = s.T_table_camera.linear() * f.proposals[0].direction;
    EXPECT_LT(dir.y(), -0.95);
    const Eigen::Vector3d c = s.to_table(f.proposals[0].point);
    EXPECT_NEAR(c.y(), 0.03, 0.01) << "on the far side of the box";
    EXPECT_GT(std::abs(c.x()), 0.02) << "near one end";
}

TEST(PushProposals, RandomBaselinePushesTowardTheEnclosingCircle) {
    const auto s = articulate::test::render_table({{{-0.05, -0.05, 0.0}, {0.05, 0.05, 0.08}}});
    const PushProposalConfig config;
    const TopView view = make_top_view(s.cloud, fit_table_plane(s.cloud, config.plane), config.top_view);
    const PushProposalResult r = propose_random_pushes(view, s.camera, config, 20, 5);
    ASSERT_EQ(r.proposals.size(), 20u);
    for (const PushProposal& p : r.proposals) {
        const Eigen::Vector3d c = s.to_table(p.point);
        const Eigen::Vector3d dir = s.T_table_camera.linear() * p.direction;
        EXPECT_NEAR(view.plane.normal.dot(p.direction), 0.0, 1e-9);
        EXPECT_NEAR(dir.z(), 0.0, 1e-3);
        // Toward the box centre (the minimum enclosing circle's centre of a square): the
        // direction and the vector to the centre agree.
        const Eigen::Vector2d to_centre = -c.head<2>().normalized();
        EXPECT_GT(dir.head<2>().normalized().dot(to_centre), 0.95);
        EXPECT_LT(std::abs(std::max(std::abs(c.x()), std::abs(c.y())) - 0.05), 0.01);
    }
    // Same seed, same proposals.
    const PushProposalResult again = propose_random_pushes(view, s.camera, config, 20, 5);
    EXPECT_EQ((again.proposals[3].point - r.proposals[3].point).norm(), 0.0);
}

TEST(ProposalEvaluation, LabelsJudgeTheLCornerGoodAndAConvexCornerBad) {
    const auto s = articulate::test::render_table(kL);
    const PushProposalResult r = propose_pushes(s.cloud, s.camera, {});
    ASSERT_EQ(r.proposals.size(), 1u);
    std::vector<PushProposal> props = r.proposals;
    // A second, hand-made proposal at A's far convex corner (-0.10, -0.05).
    PushProposal convex = props[0];
    convex.point = s.to_camera(Eigen::Vector3d(-0.10, -0.05, 0.03));
    props.push_back(convex);
    const auto verdicts = evaluate_proposals(s.cloud, r.top_view, props, {});
    ASSERT_EQ(verdicts.size(), 2u);
    EXPECT_TRUE(verdicts[0].good);
    EXPECT_TRUE(verdicts[0].two_objects);
    EXPECT_EQ(verdicts[0].num_objects_near, 2);
    EXPECT_FALSE(verdicts[1].good);
    EXPECT_EQ(verdicts[1].num_objects_near, 1);
}

TEST(PushProposals, ReportsInvalidConfig) {
    PushProposalConfig config;
    config.concavity_threshold = 0.4;
    std::string why;
    EXPECT_FALSE(config.is_valid(&why));
    const auto s = articulate::test::render_table(kL);
    EXPECT_FALSE(propose_pushes(s.cloud, s.camera, config).ok);
}

}  // namespace
