#include "articulate/segmentation/greedy_pairwise_ranges.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

// On x86 the O(k n^2) loop below (and the smoothing) is compiled twice, for the baseline ISA and
// for AVX2, and the CPU picks one at run time: eight floats per instruction instead of four.
// AVX2 without FMA, so that both versions round every operation alike and give bit-identical
// results on any machine.
#if defined(__GNUC__) && defined(__x86_64__)
#define ARTICULATE_RANGES_AVX2 1
#endif

namespace articulate::segmentation {

namespace {

/// Table rows handled per pass: each column point loaded from memory serves this many pairs.
constexpr size_t kRows = 4;
/// Columns per pass: the running minima and maxima of kRows x kColumns pairs (16 KB) stay in
/// the L1 cache while all k frames stream past.
constexpr size_t kColumns = 512;

/// Running minimum and maximum over all frames of the squared distance between rows
/// i0..i0+B-1 and columns [j0, j0 + w); lo and hi hold B strips of kColumns. A missing point is
/// NaN and so is every squared distance it enters: std::min and std::max keep their first
/// argument when the comparison with NaN fails, so such pairs change neither, and the loop
/// needs no mask or branch (it vectorises over the columns). Min and max of the squared
/// distance suffice: sqrt is monotonic, so d_max - d_min follows exactly from them.
template <size_t B>
[[gnu::always_inline]] inline void min_max_tile(const FramePoints& p, size_t i0, size_t j0,
                                                size_t w, float* __restrict lo,
                                                float* __restrict hi) {
    const size_t n = static_cast<size_t>(p.n);
    for (size_t t = 0; t < static_cast<size_t>(p.k); ++t) {
        const size_t row = t * n;
        float xi[B], yi[B], zi[B];
        for (size_t r = 0; r < B; ++r) {
            xi[r] = p.x[row + i0 + r];
            yi[r] = p.y[row + i0 + r];
            zi[r] = p.z[row + i0 + r];
        }
        const float* __restrict xs = p.x.data() + row + j0;
        const float* __restrict ys = p.y.data() + row + j0;
        const float* __restrict zs = p.z.data() + row + j0;
        for (size_t c = 0; c < w; ++c) {
            const float x = xs[c], y = ys[c], z = zs[c];
            for (size_t r = 0; r < B; ++r) {
                const float dx = x - xi[r], dy = y - yi[r], dz = z - zi[r];
                const float d2 = dx * dx + dy * dy + dz * dz;
                lo[r * kColumns + c] = std::min(lo[r * kColumns + c], d2);
                hi[r * kColumns + c] = std::max(hi[r * kColumns + c], d2);
            }
        }
    }
}

/// Rows i0..i0+B-1 of the table against the columns after i0 (the upper triangle).
template <size_t B>
[[gnu::always_inline]] inline void table_rows(const FramePoints& p, size_t i0, PairwiseRanges& out,
                                              float* lo, float* hi) {
    const size_t n = static_cast<size_t>(p.n), words = static_cast<size_t>(p.mask_words);
    for (size_t j0 = i0 + 1; j0 < n; j0 += kColumns) {
        const size_t w = std::min(kColumns, n - j0);
        for (size_t r = 0; r < B; ++r) {
            std::fill_n(lo + r * kColumns, w, std::numeric_limits<float>::infinity());
            std::fill_n(hi + r * kColumns, w, -std::numeric_limits<float>::infinity());
        }
        min_max_tile<B>(p, i0, j0, w, lo, hi);
        for (size_t j = j0; j < j0 + w; ++j)
            for (size_t r = 0; r < B; ++r) {
                const size_t i = i0 + r;
                if (j <= i) continue;  // diagonal and lower triangle of the block
                int count = 0;         // frames with both points: AND of the masks
                for (size_t q = 0; q < words; ++q)
                    count += std::popcount(p.seen[i * words + q] & p.seen[j * words + q]);
                const size_t cj = r * kColumns + (j - j0);
                const float range = count > 0 ? std::sqrt(hi[cj]) - std::sqrt(lo[cj]) : 0.0f;
                const auto covisible = static_cast<std::uint16_t>(std::min(count, 65535));
                out.range[i * n + j] = range;
                out.covisible[i * n + j] = covisible;
            }
    }
}

/// Copies the upper triangle of the n x n table a into the lower one, in square tiles that stay
/// in the L1 cache: entry by entry, the column-wise writes would touch one cache line each.
template <class T>
void mirror_upper_triangle(std::vector<T>& a, size_t n) {
    constexpr size_t kTile = 64;
    for (size_t i0 = 0; i0 < n; i0 += kTile)
        for (size_t j0 = i0; j0 < n; j0 += kTile)
            for (size_t i = i0; i < std::min(i0 + kTile, n); ++i)
                for (size_t j = std::max(j0, i + 1); j < std::min(j0 + kTile, n); ++j)
                    a[j * n + i] = a[i * n + j];
}

/// The whole table: blocks of kRows rows, then the remaining rows one by one; then its lower
/// triangle.
[[gnu::always_inline]] inline void fill_table(const FramePoints& p, PairwiseRanges& out) {
    std::vector<float> lo(kRows * kColumns), hi(kRows * kColumns);
    const size_t n = static_cast<size_t>(p.n);
    size_t i0 = 0;
    for (; i0 + kRows <= n; i0 += kRows) table_rows<kRows>(p, i0, out, lo.data(), hi.data());
    for (; i0 < n; ++i0) table_rows<1>(p, i0, out, lo.data(), hi.data());
    mirror_upper_triangle(out.range, n);
    mirror_upper_triangle(out.covisible, n);
}

/// The local line fit of smooth_frame_points, vectorised over the features of a frame: missing
/// points are replaced by zeros with a zero count, so the window sums are plain additions and
/// every sum equals the per-feature sum over the frames with a point, in frame order.
[[gnu::always_inline]] inline void smooth(FramePoints& p, int h) {
    const size_t n = static_cast<size_t>(p.n);
    const int k = p.k;
    std::vector<float> x0(p.x.size()), y0(p.y.size()), z0(p.z.size()), m0(p.x.size());
    for (size_t i = 0; i < p.x.size(); ++i) {
        const bool ok = !std::isnan(p.x[i]);
        x0[i] = ok ? p.x[i] : 0.0f;
        y0[i] = ok ? p.y[i] : 0.0f;
        z0[i] = ok ? p.z[i] : 0.0f;
        m0[i] = ok ? 1.0f : 0.0f;
    }
    // Per feature over the window, with w = u - t the frame offset: the sums of 1, w, w^2 over
    // the frames with a point, and of the point and w times the point.
    std::vector<float> sx(n), sy(n), sz(n), s0(n), s1(n), s2(n), wx(n), wy(n), wz(n);
    for (int t = 0; t < k; ++t) {
        for (auto* v : {&sx, &sy, &sz, &s0, &s1, &s2, &wx, &wy, &wz})
            std::fill(v->begin(), v->end(), 0.0f);
        for (int u = std::max(0, t - h); u <= std::min(k - 1, t + h); ++u) {
            const float w = static_cast<float>(u - t), ww = w * w;
            const size_t row = static_cast<size_t>(u) * n;
            const float* __restrict xu = x0.data() + row;
            const float* __restrict yu = y0.data() + row;
            const float* __restrict zu = z0.data() + row;
            const float* __restrict mu = m0.data() + row;
            float* __restrict cx = sx.data();
            float* __restrict cy = sy.data();
            float* __restrict cz = sz.data();
            float* __restrict c0 = s0.data();
            float* __restrict c1 = s1.data();
            float* __restrict c2 = s2.data();
            float* __restrict dx = wx.data();
            float* __restrict dy = wy.data();
            float* __restrict dz = wz.data();
            for (size_t a = 0; a < n; ++a) {
                cx[a] += xu[a];
                cy[a] += yu[a];
                cz[a] += zu[a];
                c0[a] += mu[a];
                c1[a] += w * mu[a];
                c2[a] += ww * mu[a];
                dx[a] += w * xu[a];
                dy[a] += w * yu[a];
                dz[a] += w * zu[a];
            }
        }
        const size_t row = static_cast<size_t>(t) * n;
        for (size_t a = 0; a < n; ++a) {
            if (m0[row + a] == 0.0f) continue;
            // The line x(w) = mean + slope (w - w_mean) through the window's points, at w = 0.
            const float inv = 1.0f / s0[a], wm = s1[a] * inv;
            const float sww = s2[a] - s1[a] * wm;  // sum of (w - w_mean)^2
            const float g = sww > 0.25f ? -wm / sww : 0.0f;
            p.x[row + a] = sx[a] * inv + g * (wx[a] - sx[a] * wm);
            p.y[row + a] = sy[a] * inv + g * (wy[a] - sy[a] * wm);
            p.z[row + a] = sz[a] * inv + g * (wz[a] - sz[a] * wm);
        }
    }
}

void fill_table_baseline(const FramePoints& p, PairwiseRanges& out) { fill_table(p, out); }
void smooth_baseline(FramePoints& p, int h) { smooth(p, h); }

#ifdef ARTICULATE_RANGES_AVX2
[[gnu::target("avx2,popcnt")]] void fill_table_avx2(const FramePoints& p, PairwiseRanges& out) {
    fill_table(p, out);
}
[[gnu::target("avx2,popcnt")]] void smooth_avx2(FramePoints& p, int h) { smooth(p, h); }

bool has_avx2() {
    static const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("popcnt");
    return avx2;
}
#endif

}  // namespace

FramePoints frame_points(const FeatureTracks& tracks, const std::vector<int>& features) {
    FramePoints p;
    p.n = static_cast<int>(features.size());
    p.k = tracks.num_frames();
    const size_t n = static_cast<size_t>(p.n), k = static_cast<size_t>(p.k);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    p.x.assign(k * n, nan);
    p.y.assign(k * n, nan);
    p.z.assign(k * n, nan);
    p.mask_words = (p.k + 63) / 64;
    p.seen.assign(n * static_cast<size_t>(p.mask_words), 0);
    for (size_t a = 0; a < n; ++a)
        for (size_t t = 0; t < k; ++t) {
            const TrackObservation& o = tracks.at(features[a], static_cast<int>(t));
            if (!o.has_point) continue;
            p.x[t * n + a] = o.point.x();
            p.y[t * n + a] = o.point.y();
            p.z[t * n + a] = o.point.z();
            p.seen[a * static_cast<size_t>(p.mask_words) + t / 64] |= std::uint64_t{1} << (t % 64);
        }
    return p;
}

PairwiseRanges compute_pairwise_ranges(const FramePoints& points) {
    PairwiseRanges out;
    out.n = points.n;
    const size_t nn = static_cast<size_t>(points.n) * static_cast<size_t>(points.n);
    out.range.assign(nn, 0.0f);
    out.covisible.assign(nn, 0);
    if (points.n == 0 || points.k == 0) return out;
#ifdef ARTICULATE_RANGES_AVX2
    if (has_avx2()) {
        fill_table_avx2(points, out);
        return out;
    }
#endif
    fill_table_baseline(points, out);
    return out;
}

void smooth_frame_points(FramePoints& points, int half_window) {
    if (half_window <= 0 || points.n == 0) return;
#ifdef ARTICULATE_RANGES_AVX2
    if (has_avx2()) {
        smooth_avx2(points, half_window);
        return;
    }
#endif
    smooth_baseline(points, half_window);
}

PairwiseRanges compute_pairwise_ranges(const FeatureTracks& tracks,
                                       const std::vector<int>& features) {
    return compute_pairwise_ranges(frame_points(tracks, features));
}

}  // namespace articulate::segmentation
