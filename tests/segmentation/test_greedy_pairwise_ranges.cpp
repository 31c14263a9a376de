#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

#include <gtest/gtest.h>

#include "articulate/segmentation/greedy_pairwise_ranges.hpp"
#include "rigid_scene.hpp"

using namespace articulate;
using namespace articulate::test;

// Over 30, 150 and 330 frames: frame masks of one, three and six 64-bit words (the count of
// frames seen together is unrolled for up to four).
TEST(PairwiseRanges, MatchBruteForceWithMissingPoints) {
    for (const int frames : {30, 150, 330}) {
        const std::vector<SceneBody> bodies{
            {20, {0, 0, 1.5}, 0.5, [](int) { return Eigen::Isometry3d::Identity(); }},
            {15, {0.3, 0, 1.2}, 0.2, [](int t) { return translation({0.004 * t, 0, 0}); }}};
        const RigidScene s = make_rigid_scene(bodies, frames, 0.003, 0.3, 7);
        std::vector<int> all;
        for (int f = 0; f < s.tracks.num_features(); ++f) all.push_back(f);
        const segmentation::PairwiseRanges R = segmentation::compute_pairwise_ranges(s.tracks, all);
        ASSERT_EQ(R.n, 35);
        // Oracle: the direct definition, in double precision, per pair.
        for (int i = 0; i < R.n; ++i)
            for (int j = 0; j < R.n; ++j) {
                double lo = std::numeric_limits<double>::max(), hi = 0;
                int count = 0;
                for (int t = 0; t < s.tracks.num_frames(); ++t) {
                    const auto& a = s.tracks.at(i, t);
                    const auto& b = s.tracks.at(j, t);
                    if (!a.has_point || !b.has_point) continue;
                    const double d = (a.point.cast<double>() - b.point.cast<double>()).norm();
                    lo = std::min(lo, d);
                    hi = std::max(hi, d);
                    ++count;
                }
                if (i == j) continue;
                ASSERT_EQ(R.covisible_at(i, j), count) << frames << " frames, " << i << "," << j;
                EXPECT_NEAR(R.range_at(i, j), count ? hi - lo : 0.0, 2e-6)
                    << frames << " frames, " << i << "," << j;
            }
    }
}

TEST(PairwiseRanges, RigidPairsHaveZeroRangeWithoutNoise) {
    const std::vector<SceneBody> bodies{
        {10, {0, 0, 1.5}, 0.4,
         [](int t) { return rotation_about({0.1, 0, 1.5}, {0, 1, 0}, 0.02 * t); }}};
    const RigidScene s = make_rigid_scene(bodies, 20, 0.0, 0.0, 3);
    std::vector<int> sub{1, 3, 5, 7};
    const auto R = segmentation::compute_pairwise_ranges(s.tracks, sub);
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) EXPECT_LT(R.range_at(i, j), 1e-5);
}

TEST(PairwiseRanges, EmptyInputs) {
    EXPECT_EQ(segmentation::compute_pairwise_ranges(FeatureTracks(), {}).n, 0);
}

// Oracle: points moving at constant velocity, with a third of the frames missing at random. The
// local line through any window of them is the motion itself, so smoothing must return every
// point unchanged (the window's mean would not: it sits at the mean frame of the points it
// has), leave missing points missing, and on a still noisy point reduce the spread.
TEST(PairwiseRanges, SmoothingIsExactOnUniformMotionWithGaps) {
    const std::vector<SceneBody> bodies{{12, {0, 0, 1.5}, 0.5, [](int t) {
                                             return translation({0.006 * t, -0.002 * t, 0.01 * t});
                                         }}};
    const RigidScene s = make_rigid_scene(bodies, 40, 0.0, 0.33, 3);
    std::vector<int> all;
    for (int f = 0; f < s.tracks.num_features(); ++f) all.push_back(f);
    const segmentation::FramePoints raw = segmentation::frame_points(s.tracks, all);
    for (int h : {1, 2, 4}) {
        segmentation::FramePoints p = raw;
        segmentation::smooth_frame_points(p, h);
        for (size_t e = 0; e < raw.x.size(); ++e) {
            if (std::isnan(raw.x[e])) {
                EXPECT_TRUE(std::isnan(p.x[e]) && std::isnan(p.y[e]) && std::isnan(p.z[e]));
                continue;
            }
            EXPECT_NEAR(p.x[e], raw.x[e], 1e-5) << "entry " << e << ", h " << h;
            EXPECT_NEAR(p.y[e], raw.y[e], 1e-5) << "entry " << e << ", h " << h;
            EXPECT_NEAR(p.z[e], raw.z[e], 1e-5) << "entry " << e << ", h " << h;
        }
    }
    // A still feature with 5 mm noise: the smoothed points spread about a third as much
    // (fit of up to 9 points; more at the ends, where the line is extrapolated).
    const RigidScene still =
        make_rigid_scene({{1, {0, 0, 1.5}, 0.1, [](int) { return Eigen::Isometry3d::Identity(); }}},
                         400, 0.005, 0.0, 5);
    segmentation::FramePoints p = segmentation::frame_points(still.tracks, {0});
    const auto spread = [](const std::vector<float>& v) {
        double m = 0, q = 0;
        for (size_t t = 10; t + 10 < v.size(); ++t) m += v[t];
        m /= static_cast<double>(v.size() - 20);
        for (size_t t = 10; t + 10 < v.size(); ++t) q += (v[t] - m) * (v[t] - m);
        return std::sqrt(q / static_cast<double>(v.size() - 20));
    };
    const double before = spread(p.x);
    segmentation::smooth_frame_points(p, 4);
    EXPECT_GT(before, 0.004);
    EXPECT_LT(spread(p.x), 0.45 * before);
}

// Oracle: the baseline version. Every vector version the CPU has (capped one by one) must give
// the same smoothed points and the same table, bit for bit, at sizes that leave partial tiles
// and vectors; the versions the CPU lacks are skipped.
TEST(PairwiseRanges, EveryVectorVersionGivesIdenticalResults) {
    const std::vector<SceneBody> bodies{
        {23, {0, 0, 1.8}, 0.6, [](int) { return Eigen::Isometry3d::Identity(); }},
        {14, {0.3, 0, 1.2}, 0.2, [](int t) { return translation({0.003 * t, 0, -0.002 * t}); }},
        {10, {-0.3, 0.1, 1.4}, 0.3,
         [](int t) { return rotation_about({-0.2, 0, 1.4}, {0, 1, 0}, 0.015 * t); }}};
    const RigidScene s = make_rigid_scene(bodies, 70, 0.004, 0.2, 9);
    std::vector<int> all;
    for (int f = 0; f < s.tracks.num_features(); ++f) all.push_back(f);
    const auto run = [&](segmentation::Simd limit) {
        segmentation::set_simd_limit(limit);
        segmentation::FramePoints p = segmentation::frame_points(s.tracks, all);
        segmentation::smooth_frame_points(p, 4);
        return std::pair{p, segmentation::compute_pairwise_ranges(p)};
    };
    const auto [p0, r0] = run(segmentation::Simd::Baseline);
    ASSERT_EQ(segmentation::simd_in_use(), segmentation::Simd::Baseline);
    int compared = 0;
    for (const auto limit : {segmentation::Simd::Avx2, segmentation::Simd::Avx512}) {
        const auto [p, r] = run(limit);
        if (segmentation::simd_in_use() != limit) continue;  // the CPU lacks it
        ++compared;
        const auto same_bits = [](const std::vector<float>& a, const std::vector<float>& b) {
            return a.size() == b.size() &&
                   std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
        };
        EXPECT_TRUE(same_bits(p.x, p0.x) && same_bits(p.y, p0.y) && same_bits(p.z, p0.z))
            << "smoothing, version " << static_cast<int>(limit);
        EXPECT_TRUE(same_bits(r.range, r0.range)) << "ranges, version " << static_cast<int>(limit);
        EXPECT_EQ(r.covisible, r0.covisible) << "version " << static_cast<int>(limit);
    }
    segmentation::set_simd_limit(segmentation::Simd::Avx512);  // no cap for the other tests
    RecordProperty("vector_versions_compared", compared);
}

// Oracle: the exact table (no cap). With a cap, in every vector version, ranges below the cap
// are bit for bit the exact ones and the others lie between the cap and the exact range; the
// scene's pairs across bodies that move apart must actually have stopped early somewhere (a
// reported value below the exact one), so that the test can tell a cap that does nothing.
TEST(PairwiseRanges, CappedRangesAreExactBelowTheCapAndBoundedAbove) {
    const std::vector<SceneBody> bodies{
        {40, {0, 0, 1.8}, 0.6, [](int) { return Eigen::Isometry3d::Identity(); }},
        {40, {0.3, 0, 1.2}, 0.2, [](int t) { return translation({0.003 * t, 0, -0.004 * t}); }},
        {21, {-0.3, 0.1, 1.4}, 0.3,
         [](int t) { return rotation_about({-0.2, 0, 1.4}, {0, 1, 0}, 0.012 * t); }}};
    const RigidScene s = make_rigid_scene(bodies, 90, 0.003, 0.1, 5);
    std::vector<int> all;
    for (int f = 0; f < s.tracks.num_features(); ++f) all.push_back(f);
    const segmentation::FramePoints p = segmentation::frame_points(s.tracks, all);
    const float cap = 0.03f;
    for (const auto limit :
         {segmentation::Simd::Baseline, segmentation::Simd::Avx2, segmentation::Simd::Avx512}) {
        segmentation::set_simd_limit(limit);
        if (segmentation::simd_in_use() != limit) continue;  // the CPU lacks it
        const auto exact = segmentation::compute_pairwise_ranges(p);
        const auto capped = segmentation::compute_pairwise_ranges(p, cap);
        EXPECT_EQ(capped.covisible, exact.covisible);
        int below = 0, stopped = 0;
        for (size_t e = 0; e < exact.range.size(); ++e) {
            const float x = exact.range[e], c = capped.range[e];
            if (x < cap) {
                ++below;
                ASSERT_EQ(std::memcmp(&x, &c, sizeof x), 0) << "entry " << e;
            } else {
                ASSERT_GE(c, cap) << "entry " << e;
                ASSERT_LE(c, x) << "entry " << e;
                stopped += c < x ? 1 : 0;
            }
        }
        EXPECT_GT(below, 1000) << "version " << static_cast<int>(limit);
        EXPECT_GT(stopped, 100) << "version " << static_cast<int>(limit);
    }
    segmentation::set_simd_limit(segmentation::Simd::Avx512);
}

// Oracle: the whole table. With rows, in every vector version, each pair with one of the first
// rows features is bit for bit the whole table's; the pairs of two features well past them (a
// block of rows beyond) are not computed, which the test sees as covisible 0 where the whole
// table has frames, so that a limit that is ignored fails.
TEST(PairwiseRanges, RowsLimitTheTableToPairsWithALeadingFeature) {
    const std::vector<SceneBody> bodies{
        {30,
         {0.3, 0, 1.2},
         0.2,
         [](int t) {
             return translation({0.003 * t, 0, -0.004 * t});
         }},
        {45, {0, 0, 1.8}, 0.6, [](int) { return Eigen::Isometry3d::Identity(); }}};
    const RigidScene s = make_rigid_scene(bodies, 60, 0.003, 0.1, 3);
    std::vector<int> all;
    for (int f = 0; f < s.tracks.num_features(); ++f) all.push_back(f);
    const segmentation::FramePoints p = segmentation::frame_points(s.tracks, all);
    const int n = p.n, rows = 29;  // not a multiple of any block
    for (const auto limit :
         {segmentation::Simd::Baseline, segmentation::Simd::Avx2, segmentation::Simd::Avx512}) {
        segmentation::set_simd_limit(limit);
        if (segmentation::simd_in_use() != limit) continue;  // the CPU lacks it
        const auto whole = segmentation::compute_pairwise_ranges(p, 0.03f);
        const auto some = segmentation::compute_pairwise_ranges(p, 0.03f, rows);
        int skipped = 0;
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                if (std::min(i, j) < rows) {
                    const float a = whole.range_at(i, j), b = some.range_at(i, j);
                    ASSERT_EQ(std::memcmp(&a, &b, sizeof a), 0) << i << ", " << j;
                    ASSERT_EQ(whole.covisible_at(i, j), some.covisible_at(i, j)) << i << ", " << j;
                } else if (i != j && std::min(i, j) >= rows + 16) {
                    ASSERT_GT(whole.covisible_at(i, j), 0);
                    skipped += some.covisible_at(i, j) == 0 ? 1 : 0;
                }
            }
        EXPECT_EQ(skipped, (n - rows - 16) * (n - rows - 17))
            << "version " << static_cast<int>(limit);
    }
    segmentation::set_simd_limit(segmentation::Simd::Avx512);
}
