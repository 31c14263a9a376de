// Push-point proposals on the real mOSD tabletop scenes (Bersch et al. 2012, Sec. IV-A),
// judged by the per-point object labels: a proposal is good when the labels within 3 cm of its
// contact point (in the table plane) include two objects, or it sits in a concavity of one
// object's outline. Prints a markdown table: corner-based proposals against the paper's
// random baseline (random contour point pushed toward the minimum enclosing circle's centre).
//
//   bench_push_points_mosd [MOSD_DIR] [--random-per-scene N] [--seeds K]
// MOSD_DIR defaults to $ARTICULATE_DATA/mosd.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "articulate/core/error.hpp"
#include "articulate/interaction/pcd_reader.hpp"
#include "articulate/interaction/proposal_evaluation.hpp"
#include "articulate/interaction/push_proposals.hpp"

namespace fs = std::filesystem;
using namespace articulate::interaction;

int main(int argc, char** argv) {
    fs::path dir;
    int random_per_scene = 10, seeds = 3;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--random-per-scene" && i + 1 < argc) random_per_scene = std::atoi(argv[++i]);
        else if (a == "--seeds" && i + 1 < argc) seeds = std::atoi(argv[++i]);
        else dir = a;
    }
    if (dir.empty()) {
        const char* env = std::getenv("ARTICULATE_DATA");
        dir = fs::path(env ? env : "../shared/data") / "mosd";
    }
    if (!fs::is_directory(dir)) {
        std::cerr << "bench_push_points_mosd: no mOSD folder at " << dir << "\n";
        return 2;
    }
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.path().extension() == ".pcd") files.push_back(e.path());
    std::sort(files.begin(), files.end());

    const articulate::PinholeCamera camera;  // mOSD: fx = fy = 525, cx = 319.5, cy = 239.5
    const PushProposalConfig config;
    const ProposalEvaluationConfig eval;
    std::printf("| scene | objects | groups | corner proposals | good | share | random proposals | good | share |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|\n");
    int total_c = 0, good_c = 0, total_r = 0, good_r = 0;
    for (const fs::path& f : files) {
        try {
            const OrganizedCloud cloud = read_organized_pcd(f);
            std::vector<bool> present(64, false);
            for (size_t i = 0; i < cloud.labels.size(); ++i) {
                const int id = mosd_object_id(cloud.labels[i]);
                if (id > 0 && id < 64) present[static_cast<size_t>(id)] = true;
            }
            const int objects = static_cast<int>(std::count(present.begin(), present.end(), true));
            const PushProposalResult corners = propose_pushes(cloud, camera, config);
            if (!corners.ok) {
                std::printf("| %s | %d | - | %s | | | | | |\n", f.stem().c_str(), objects, corners.message.c_str());
                continue;
            }
            int gc = 0;
            for (const auto& v : evaluate_proposals(cloud, corners.top_view, corners.proposals, eval)) gc += v.good;
            int nr = 0, gr = 0;
            for (int s = 0; s < seeds; ++s) {
                const PushProposalResult random =
                    propose_random_pushes(corners.top_view, camera, config, random_per_scene, 1000 + s);
                nr += static_cast<int>(random.proposals.size());
                for (const auto& v : evaluate_proposals(cloud, random.top_view, random.proposals, eval)) gr += v.good;
            }
            const int nc = static_cast<int>(corners.proposals.size());
            total_c += nc;
            good_c += gc;
            total_r += nr;
            good_r += gr;
            auto share = [](int g, int n) { return n ? 100.0 * g / n : 0.0; };
            std::printf("| %s | %d | %zu | %d | %d | %s | %d | %d | %.0f %% |\n", f.stem().c_str(), objects,
                        corners.top_view.groups.size(), nc, gc,
                        nc ? (std::to_string(static_cast<int>(std::lround(share(gc, nc)))) + " %").c_str() : "-",
                        nr, gr, share(gr, nr));
            std::fflush(stdout);
        } catch (const articulate::InputError& e) {
            std::printf("| %s | error: %s | | | | | | | |\n", f.stem().c_str(), e.what());
        }
    }
    std::printf("| **all** | | | %d | %d | %.1f %% | %d | %d | %.1f %% |\n", total_c, good_c,
                total_c ? 100.0 * good_c / total_c : 0.0, total_r, good_r,
                total_r ? 100.0 * good_r / total_r : 0.0);
    return 0;
}
