#include "articulate/segmentation/greedy_pairwise_ranges.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace articulate::segmentation {

PairwiseRanges compute_pairwise_ranges(const FeatureTracks& tracks, const std::vector<int>& features) {
    const int n = static_cast<int>(features.size());
    const int k = tracks.num_frames();
    PairwiseRanges out;
    out.n = n;
    out.range.assign(static_cast<size_t>(n) * static_cast<size_t>(n), 0.0f);
    out.covisible.assign(static_cast<size_t>(n) * static_cast<size_t>(n), 0);
    if (n == 0 || k == 0) return out;

    // Frame-major structure of arrays with a 0/1 mask for "has a point"; missing points are 0
    // so that the arithmetic stays finite and the inner loop is branch-free and vectorises.
    const size_t nn = static_cast<size_t>(n);
    std::vector<float> X(static_cast<size_t>(k) * nn, 0.0f), Y(X), Z(X), M(X);
    for (int a = 0; a < n; ++a)
        for (int t = 0; t < k; ++t) {
            const TrackObservation& o = tracks.at(features[static_cast<size_t>(a)], t);
            if (!o.has_point) continue;
            const size_t at = static_cast<size_t>(t) * nn + static_cast<size_t>(a);
            X[at] = o.point.x();
            Y[at] = o.point.y();
            Z[at] = o.point.z();
            M[at] = 1.0f;
        }

    // Min and max of the squared distance: sqrt is monotonic, so d_max - d_min follows
    // exactly from them, and the loop needs no square root. A missing partner adds `big` to
    // the minimum candidate and zeroes the maximum candidate, so it changes neither.
    constexpr float big = 1e30f;
    std::vector<float> lo(nn), hi(nn), cnt(nn);
    for (int i = 0; i < n; ++i) {
        const size_t b = static_cast<size_t>(i) + 1;
        std::fill(lo.begin() + static_cast<long>(b), lo.end(), big);
        std::fill(hi.begin() + static_cast<long>(b), hi.end(), 0.0f);
        std::fill(cnt.begin() + static_cast<long>(b), cnt.end(), 0.0f);
        for (int t = 0; t < k; ++t) {
            const size_t row = static_cast<size_t>(t) * nn;
            if (M[row + static_cast<size_t>(i)] == 0.0f) continue;
            const float xi = X[row + static_cast<size_t>(i)], yi = Y[row + static_cast<size_t>(i)],
                        zi = Z[row + static_cast<size_t>(i)];
            const float* __restrict xs = X.data() + row;
            const float* __restrict ys = Y.data() + row;
            const float* __restrict zs = Z.data() + row;
            const float* __restrict ms = M.data() + row;
            float* __restrict l = lo.data();
            float* __restrict h = hi.data();
            float* __restrict c = cnt.data();
            for (size_t j = b; j < nn; ++j) {
                const float dx = xs[j] - xi, dy = ys[j] - yi, dz = zs[j] - zi;
                const float d2 = dx * dx + dy * dy + dz * dz;
                const float m = ms[j];
                l[j] = std::min(l[j], d2 + (1.0f - m) * big);
                h[j] = std::max(h[j], d2 * m);
                c[j] += m;
            }
        }
        for (size_t j = b; j < nn; ++j) {
            const auto count = static_cast<std::uint16_t>(std::min(cnt[j], 65535.0f));
            const float r = count > 0 ? std::sqrt(hi[j]) - std::sqrt(lo[j]) : 0.0f;
            const size_t ij = static_cast<size_t>(i) * nn + j, ji = j * nn + static_cast<size_t>(i);
            out.range[ij] = out.range[ji] = r;
            out.covisible[ij] = out.covisible[ji] = count;
        }
    }
    return out;
}

}  // namespace articulate::segmentation
