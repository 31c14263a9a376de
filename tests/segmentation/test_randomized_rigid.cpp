// Bersch 2012 Algorithm 1 on synthetic trajectories with known clusters: each cluster moves by
// its own sequence of 2-D similarity transforms; the recovered labels must equal the truth up to
// a renaming of the clusters.
#include <cmath>
#include <map>
#include <random>
#include <set>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "articulate/segmentation/randomized_rigid.hpp"

namespace {

using articulate::segmentation::RandomizedRigidConfig;
using articulate::segmentation::segment_randomized_rigid;
using Trajs = std::vector<std::vector<Eigen::Vector2f>>;

struct Scene {
    Trajs trajectories;
    std::vector<int> truth;
};

/// Clusters of points in discs around given centres; cluster c rotates by rot[c] rad, scales by
/// scale[c] and translates by shift[c] px per frame about its centre. Cluster 0 is static.
Scene make_scene(int per_cluster, int frames, double noise, uint64_t seed) {
    const std::vector<Eigen::Vector2d> centres{{320, 240}, {150, 150}, {480, 160}, {200, 380}, {470, 370}};
    const std::vector<double> rot{0.0, 0.02, -0.015, 0.0, 0.01};
    const std::vector<double> scale{1.0, 1.0, 1.002, 0.998, 1.0};
    const std::vector<Eigen::Vector2d> shift{{0, 0}, {2.0, 0.5}, {-1.0, 1.5}, {0.0, -2.0}, {1.5, 1.5}};
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n01(0.0, 1.0);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Scene s;
    for (size_t c = 0; c < centres.size(); ++c) {
        const double radius = c == 0 ? 300.0 : 60.0;
        for (int k = 0; k < per_cluster; ++k) {
            Eigen::Vector2d p;
            do {
                p = centres[c] + radius * Eigen::Vector2d(u(rng), u(rng));
                // The static background surrounds the moving clusters but does not overlap them.
                bool inside_other = false;
                for (size_t o = 1; o < centres.size() && c == 0; ++o)
                    inside_other |= (p - centres[o]).norm() < 90.0;
                if (c == 0 && inside_other) continue;
                break;
            } while (true);
            Eigen::Vector2d centre = centres[c];
            std::vector<Eigen::Vector2f> t;
            for (int f = 0; f < frames; ++f) {
                t.push_back((p + noise * Eigen::Vector2d(n01(rng), n01(rng))).cast<float>());
                const Eigen::Rotation2Dd R(rot[c]);
                p = centre + shift[c] + scale[c] * (R * (p - centre));
                centre += shift[c];
            }
            s.trajectories.push_back(t);
            s.truth.push_back(static_cast<int>(c));
        }
    }
    return s;
}

/// Labels equal the truth up to a one-to-one renaming.
bool same_partition(const std::vector<int>& a, const std::vector<int>& b) {
    std::map<int, int> ab, ba;
    for (size_t i = 0; i < a.size(); ++i) {
        if (ab.emplace(a[i], b[i]).first->second != b[i]) return false;
        if (ba.emplace(b[i], a[i]).first->second != a[i]) return false;
    }
    return true;
}

TEST(RandomizedRigid, RecoversExactClusters) {
    const Scene s = make_scene(60, 30, 0.0, 3);
    RandomizedRigidConfig config;
    const auto r = segment_randomized_rigid(s.trajectories, config);
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_EQ(r.num_clusters, 5);
    EXPECT_TRUE(same_partition(r.labels, s.truth));
    EXPECT_DOUBLE_EQ(r.score, 1.0);
    EXPECT_LT(r.mean_residual, 1e-3);
}

TEST(RandomizedRigid, RecoversClustersWithTrackerNoise) {
    // 0.1 px tracker noise; 500 trajectories of 30 steps as in the timing target.
    const Scene s = make_scene(100, 30, 0.1, 11);
    RandomizedRigidConfig config;
    for (uint64_t seed : {1u, 2u, 3u}) {
        config.seed = seed;
        const auto r = segment_randomized_rigid(s.trajectories, config);
        ASSERT_TRUE(r.ok) << r.message;
        std::map<std::pair<int, int>, int> confusion;
        for (size_t i = 0; i < r.labels.size(); ++i) ++confusion[{s.truth[i], r.labels[i]}];
        std::string table;
        for (const auto& [k, v] : confusion)
            table += std::to_string(k.first) + "->" + std::to_string(k.second) + ":" + std::to_string(v) + " ";
        EXPECT_EQ(r.num_clusters, 5) << "seed " << seed << " " << table << r.message;
        EXPECT_TRUE(same_partition(r.labels, s.truth)) << "seed " << seed;
    }
}

TEST(RandomizedRigid, DeterministicForASeed) {
    const Scene s = make_scene(40, 20, 0.1, 5);
    const auto a = segment_randomized_rigid(s.trajectories, {});
    const auto b = segment_randomized_rigid(s.trajectories, {});
    EXPECT_EQ(a.labels, b.labels);
}

TEST(RandomizedRigid, FeatureTracksSkipsPartialTracks) {
    const Scene s = make_scene(30, 10, 0.0, 7);
    articulate::FeatureTracks tracks(static_cast<int>(s.trajectories.size()) + 1, 10);
    for (size_t i = 0; i < s.trajectories.size(); ++i)
        for (int f = 0; f < 10; ++f) {
            tracks.at(static_cast<int>(i), f).pixel = s.trajectories[i][f];
            tracks.at(static_cast<int>(i), f).seen = true;
        }
    tracks.at(static_cast<int>(s.trajectories.size()), 0).seen = true;  // lost after frame 0
    const auto r = segment_randomized_rigid(tracks, {});
    ASSERT_TRUE(r.ok) << r.message;
    ASSERT_EQ(r.labels.size(), s.trajectories.size() + 1);
    EXPECT_EQ(r.labels.back(), -1);
    std::vector<int> first(r.labels.begin(), r.labels.end() - 1);
    EXPECT_TRUE(same_partition(first, s.truth));
}

TEST(RandomizedRigid, ReportsBadInput) {
    RandomizedRigidConfig bad;
    bad.pair_sigma = 0.0;
    std::string why;
    EXPECT_FALSE(bad.is_valid(&why));
    EXPECT_FALSE(segment_randomized_rigid(make_scene(10, 5, 0.0, 1).trajectories, bad).ok);
    Trajs ragged(10, std::vector<Eigen::Vector2f>(5, Eigen::Vector2f::Zero()));
    ragged[3].pop_back();
    const auto r = segment_randomized_rigid(ragged, {});
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.message.find("length"), std::string::npos);
}

}  // namespace
