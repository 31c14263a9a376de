// The push-to-segment loop in simulation (Bersch et al. 2012, Sec. V and Fig. 6): corner-based
// against random pushing on the simulator's cluttered table scenes, 3 runs each, at most 10
// pushes. The perception (proposals, KLT tracking, Algorithm 1, the "segmented" declaration)
// sees only the rendered RGB-D frames; the ground-truth labels are used only to judge each
// declared object (at least 80 % of its features on one object) and to take that object away,
// as the robot's grasp would. Prints a markdown table.
//
//   bench_push_loop [--scenes N] [--runs R] [--max-pushes P]
//                   [--keyframes K] [--pusher-radius M] [--pusher-clearance M]
//                   [--rigid-tolerance M] [--spatial-gap M] [--merge-share S]
//                   (ablations of the loop's steps; lengths in metres)
// PUSH_LOOP_DEBUG=1 prints per push the pushed object, the true motions, and every cluster's
// true composition with the loop's verdict on stderr.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <set>
#include <string>

#include "articulate/interaction/push_loop.hpp"
#include "articulate/sim/tabletop.hpp"

namespace {

using namespace articulate;
using namespace articulate::interaction;

/// The simulator behind the loop's interface; keeps the labels of the last push for scoring.
class SimWorld : public PushWorld {
public:
    SimWorld(const sim::TabletopScene& scene, uint64_t seed) : world_(scene, seed) {
        for (int id : world_.object_ids()) remaining_.insert(id);
    }
    const PinholeCamera& camera() const override { return world_.camera(); }
    RgbdFrame observe() override { return world_.render(&observed_labels_); }
    std::vector<RgbdFrame> push(const Eigen::Vector3d& start, const Eigen::Vector3d& direction,
                                double distance, int num_frames) override {
        PushTruth truth;
        truth.labels_before = observed_labels_.clone();
        std::map<int, Pose> before;
        for (int id : world_.object_ids()) before[id] = world_.T_table_object(id);
        auto frames = world_.push(start, direction, distance, num_frames, &labels_);
        for (auto [id, T] : before) {
            const Pose T1 = world_.T_table_object(id);
            truth.moved[id] = {1000.0 * (T1.translation() - T.translation()).norm(),
                               rotation_distance(T, T1) * 180.0 / M_PI};
        }
        truth.labels_after = labels_.back().clone();
        truths_.push_back(std::move(truth));
        return frames;
    }
    /// Ground truth judges the declaration: the object under most of its features, if they
    /// are at least 80 % of them, is segmented and taken away; otherwise the declaration is wrong.
    bool take_away(const SegmentedObject& object) override {
        std::map<int, int> votes;
        const cv::Mat& labels = labels_.back();
        for (const auto& p : object.pixels) {
            const int u = static_cast<int>(std::lround(p.x())),
                      v = static_cast<int>(std::lround(p.y()));
            if (u < 0 || v < 0 || u >= labels.cols || v >= labels.rows) continue;
            ++votes[labels.at<uint16_t>(v, u)];
        }
        int best = 0, best_votes = 0;
        for (auto [id, n] : votes)
            if (n > best_votes) {
                best = id;
                best_votes = n;
            }
        const bool pure = best > 0 && best_votes >= 0.8 * static_cast<double>(object.pixels.size());
        if (!pure || !remaining_.count(best)) {
            ++wrong_;
            return false;
        }
        world_.remove_object(best);
        remaining_.erase(best);
        ++segmented_;
        return true;
    }
    int segmented() const { return segmented_; }
    /// Ground truth of each push, for the diagnostics only (never seen by the loop).
    struct PushTruth {
        cv::Mat labels_before, labels_after;
        std::map<int, std::pair<double, double>> moved;  ///< id: [mm], [deg]
    };
    const std::vector<PushTruth>& truths() const { return truths_; }
    int wrong() const { return wrong_; }

private:
    sim::TabletopWorld world_;
    std::vector<cv::Mat> labels_;
    cv::Mat observed_labels_;
    std::vector<PushTruth> truths_;
    std::set<int> remaining_;
    int segmented_ = 0, wrong_ = 0;
};

std::map<int, int> composition(const cv::Mat& labels, const std::vector<Eigen::Vector2f>& pixels) {
    std::map<int, int> votes;
    for (const auto& p : pixels) {
        const int u = static_cast<int>(std::lround(p.x())),
                  v = static_cast<int>(std::lround(p.y()));
        if (u < 0 || v < 0 || u >= labels.cols || v >= labels.rows) continue;
        ++votes[labels.at<uint16_t>(v, u)];
    }
    return votes;
}

/// With PUSH_LOOP_DEBUG set: per push, the pushed object, how every object really moved, and
/// each cluster's true composition and the loop's verdict on it.
void print_diagnostics(const PushLoopResult& res, const SimWorld& world) {
    for (size_t k = 0; k < res.pushes.size() && k < world.truths().size(); ++k) {
        const PushRecord& r = res.pushes[k];
        const auto& t = world.truths()[k];
        const int u = static_cast<int>(std::lround(r.proposal.pixel.x()));
        const int v = static_cast<int>(std::lround(r.proposal.pixel.y()));
        int target = -1;
        if (u >= 0 && v >= 0 && u < t.labels_before.cols && v < t.labels_before.rows)
            target = t.labels_before.at<uint16_t>(v, u);
        std::fprintf(stderr, "  push %zu at object %d (%s): moved", k, target,
                     r.proposal.concave ? "concave" : "other");
        for (auto [id, m] : t.moved)
            std::fprintf(stderr, " %d:%.0fmm/%.0fdeg", id, m.first, m.second);
        std::fprintf(stderr, "; features %d detected, %d tracked, %d lifted; %d clusters\n",
                     r.num_detected, r.num_tracked, r.num_features, r.num_clusters);
        for (const ClusterReport& c : r.clusters) {
            std::fprintf(stderr, "    %3zu features %5.1f px:", c.pixels.size(), c.motion);
            for (auto [id, n] : composition(t.labels_after, c.pixels))
                std::fprintf(stderr, " %d:%d", id, n);
            std::fprintf(stderr, " -> %s%s\n", c.declared ? "DECLARED " : "", c.verdict.c_str());
        }
    }
}

struct Tally {
    int objects = 0, segmented = 0, pushes = 0, wrong = 0, runs = 0;
};

}  // namespace

int main(int argc, char** argv) {
    int scenes = sim::num_clutter_scenes(), runs = 3, max_pushes = 10;
    PushLoopConfig base;
    for (int i = 1; i + 1 < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--scenes")
            scenes = std::atoi(argv[++i]);
        else if (a == "--runs")
            runs = std::atoi(argv[++i]);
        else if (a == "--max-pushes")
            max_pushes = std::atoi(argv[++i]);
        // Ablations of the loop's steps.
        else if (a == "--keyframes")
            base.cluster_keyframes = std::atoi(argv[++i]);
        else if (a == "--pusher-clearance")
            base.pusher_clearance = std::atof(argv[++i]);
        else if (a == "--pusher-radius")
            base.pusher_radius = std::atof(argv[++i]);
        else if (a == "--rigid-tolerance")
            base.rigid_tolerance = std::atof(argv[++i]);
        else if (a == "--spatial-gap")
            base.spatial_gap = std::atof(argv[++i]);
        else if (a == "--merge-share")
            base.merge_share = std::atof(argv[++i]);
        else {
            std::cerr << "bench_push_loop: unknown option " << a << "\n";
            return 2;
        }
    }
    std::printf(
        "| scene | objects | corners: segmented | corners: pushes/object | corners: wrong | "
        "random: segmented | random: pushes/object | random: wrong |\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
    Tally total[2];
    const auto t0 = std::chrono::steady_clock::now();
    for (int s = 0; s < scenes; ++s) {
        Tally scene_tally[2];
        for (int r = 0; r < runs; ++r) {
            for (int m = 0; m < 2; ++m) {
                const uint64_t seed = 100 + static_cast<uint64_t>(r);
                const sim::TabletopScene scene = sim::make_clutter_scene(s, seed);
                SimWorld world(scene, seed);
                PushLoopConfig config = base;
                config.strategy = m == 0 ? PushStrategy::Corners : PushStrategy::Random;
                config.max_pushes = max_pushes;
                config.seed = seed;
                const PushLoopResult res = run_push_loop(world, config);
                if (!res.ok)
                    std::cerr << "scene " << s << " run " << r << ": " << res.message << "\n";
                if (std::getenv("PUSH_LOOP_DEBUG")) print_diagnostics(res, world);
                Tally& t = scene_tally[m];
                t.objects += static_cast<int>(scene.objects.size());
                t.segmented += world.segmented();
                t.wrong += world.wrong();
                t.pushes += static_cast<int>(res.pushes.size());
                ++t.runs;
                std::cerr << "scene " << s << " run " << r << (m == 0 ? " corners" : " random")
                          << ": " << world.segmented() << "/" << scene.objects.size()
                          << " segmented, " << res.pushes.size() << " pushes, " << world.wrong()
                          << " wrong; " << res.message << "\n";
            }
        }
        auto cell = [](const Tally& t) {
            char buf[128];
            std::snprintf(buf, sizeof(buf), "%d/%d (%.0f %%) | %s | %d", t.segmented, t.objects,
                          100.0 * t.segmented / t.objects,
                          t.segmented ? std::to_string(static_cast<double>(t.pushes) / t.segmented)
                                            .substr(0, 4)
                                            .c_str()
                                      : "-",
                          t.wrong);
            return std::string(buf);
        };
        std::printf("| %d | %d | %s | %s |\n", s, scene_tally[0].objects / runs,
                    cell(scene_tally[0]).c_str(), cell(scene_tally[1]).c_str());
        std::fflush(stdout);
        for (int m = 0; m < 2; ++m) {
            total[m].objects += scene_tally[m].objects;
            total[m].segmented += scene_tally[m].segmented;
            total[m].pushes += scene_tally[m].pushes;
            total[m].wrong += scene_tally[m].wrong;
        }
    }
    auto cell = [](const Tally& t) {
        char buf[128];
        std::snprintf(buf, sizeof(buf), "%d/%d (%.1f %%) | %.2f | %d", t.segmented, t.objects,
                      100.0 * t.segmented / std::max(1, t.objects),
                      t.segmented ? static_cast<double>(t.pushes) / t.segmented : 0.0, t.wrong);
        return std::string(buf);
    };
    std::printf("| **all** | | %s | %s |\n", cell(total[0]).c_str(), cell(total[1]).c_str());
    std::cerr << "total time "
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
              << " s\n";
    return 0;
}
