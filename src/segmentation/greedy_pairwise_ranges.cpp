#include "articulate/segmentation/greedy_pairwise_ranges.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

// On x86 the O(k n^2) loop below and the smoothing are compiled for the baseline ISA, for AVX2
// and for AVX-512, and the CPU picks one at run time: 4, 8 or 16 floats per instruction. Without
// FMA (the file is compiled with -ffp-contract=off), so that every version rounds every operation
// alike and gives bit-identical results on any machine.
#if defined(__GNUC__) && defined(__x86_64__)
#define ARTICULATE_RANGES_AVX2 1
#include <immintrin.h>
#endif

namespace articulate::segmentation {

namespace {

/// W floats as one value (GCC's vector extension): each operation is the same IEEE float
/// operation lane by lane as on a float, so the results are those of the scalar expressions.
/// W = 8 in the AVX2 version (one register), 4 in the baseline one (one SSE register).
template <size_t W>
struct Lanes {
    typedef float type __attribute__((vector_size(W * sizeof(float))));
};

/// W consecutive features (a group: the columns of a tile) over the frames: entry (t, l) of
/// coordinate c at c[t * stride + l], in fill_table's copy of the points packed group by group
/// (the last group padded with NaN, missing points, so that a tile never reads past the end).
struct GroupPoints {
    const float *x, *y, *z;
    size_t stride;
};

/// Running minimum and maximum over frames taken in the order `order`, of the squared
/// distance between B rows (lanes r0.. of group `rows`) and the W columns of group `cols`;
/// in lo and hi (B x W, row-major), read and written once. Register-blocked: the running values
/// stay in registers while the frames stream past, instead of a load and a store each per frame;
/// each frame costs 3 column loads and 3 B row broadcasts. 4 rows x 8 columns in the AVX2 version
/// (8 of its 16 registers hold the running values), 4 x 4 in the baseline one (SSE: 8 of 16
/// registers as well), 8 x 16 with AVX-512 (16 of 32). A missing point is NaN and so is every
/// squared distance it enters: the selects below are std::min(lo, d2) and std::max(hi, d2),
/// which keep their first argument when the comparison with NaN fails, so such pairs change
/// neither, and the loop needs no mask or branch. Min and max of the squared distance suffice:
/// sqrt is monotonic, so d_max - d_min follows exactly from them.
///
/// The frames order[from] .. order[to - 1] are taken; lo and hi hold the running values
/// before them (from > 0) and after them. Min and max do not depend on the order of the frames,
/// so they are taken in an order spread over the sequence (compute_pairwise_ranges), and
/// fill_table may stop a tile, or some of its rows, between calls.
template <size_t B, size_t W>
[[gnu::always_inline]] inline void min_max_tile(GroupPoints rows, size_t r0, GroupPoints cols,
                                                const std::uint32_t* __restrict order, size_t from,
                                                size_t to, float* __restrict lo_io,
                                                float* __restrict hi_io) {
    using V = typename Lanes<W>::type;
    V lo[B], hi[B];
    if (from == 0) {
        for (size_t r = 0; r < B; ++r) {
            lo[r] = V{} + std::numeric_limits<float>::infinity();
            hi[r] = V{} - std::numeric_limits<float>::infinity();
        }
    } else {
        std::memcpy(lo, lo_io, sizeof lo);
        std::memcpy(hi, hi_io, sizeof hi);
    }
    const float* __restrict rx = rows.x + r0;
    const float* __restrict ry = rows.y + r0;
    const float* __restrict rz = rows.z + r0;
    const float* __restrict cx = cols.x;
    const float* __restrict cy = cols.y;
    const float* __restrict cz = cols.z;
    for (size_t i = from; i < to; ++i) {
        const size_t t = order[i];
        V x, y, z;
        std::memcpy(&x, cx + t * cols.stride, sizeof x);
        std::memcpy(&y, cy + t * cols.stride, sizeof y);
        std::memcpy(&z, cz + t * cols.stride, sizeof z);
        const size_t at = t * rows.stride;
#pragma GCC unroll 8
        for (size_t r = 0; r < B; ++r) {
            const V dx = x - rx[at + r], dy = y - ry[at + r], dz = z - rz[at + r];
            const V d2 = dx * dx + dy * dy + dz * dz;
            lo[r] = d2 < lo[r] ? d2 : lo[r];  // std::min(lo, d2)
            hi[r] = hi[r] < d2 ? d2 : hi[r];  // std::max(hi, d2)
        }
    }
    std::memcpy(lo_io, lo, sizeof lo);
    std::memcpy(hi_io, hi, sizeof hi);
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

/// Frames in a tile's first block (fill_table).
constexpr size_t kTileCheckFrames = 16;

/// The upper triangle of the table, in tiles of B rows by W columns (a block of rows
/// against its own column group and every later one), for the blocks of rows that hold one of
/// the first `rows` features.
template <size_t B, size_t W>
[[gnu::always_inline]] inline void fill_table(const FramePoints& p, const std::uint32_t* order,
                                              float cap, size_t rows_needed, PairwiseRanges& out) {
    static_assert(W % B == 0, "a block of rows lies within one group");
    const size_t n = static_cast<size_t>(p.n), k = static_cast<size_t>(p.k);
    const size_t words = static_cast<size_t>(p.mask_words);
    // The points repacked group by group, each group's frames one after another (x, y, z of
    // its W features per frame; the last group padded with NaN, missing points): a tile's
    // frames then lie in 3 W floats each of two blocks of 3 k W floats that stay in the L1
    // cache, where in the frame-major arrays each frame of a tile touched six cache lines,
    // brought from L2 again for every tile.
    const size_t groups = (n + W - 1) / W, frame_floats = 3 * W;
    std::vector<float> packed(groups * k * frame_floats, std::numeric_limits<float>::quiet_NaN());
    for (size_t g = 0; g < groups; ++g) {
        const size_t a0 = g * W, width = std::min(W, n - a0);
        float* __restrict to = packed.data() + g * k * frame_floats;
        for (size_t t = 0; t < k; ++t, to += frame_floats) {
            std::memcpy(to, p.x.data() + t * n + a0, width * sizeof(float));
            std::memcpy(to + W, p.y.data() + t * n + a0, width * sizeof(float));
            std::memcpy(to + 2 * W, p.z.data() + t * n + a0, width * sizeof(float));
        }
    }
    const auto group = [&](size_t j0) {
        const float* base = packed.data() + j0 / W * k * frame_floats;
        return GroupPoints{base, base + W, base + 2 * W, frame_floats};
    };
    // Frames with both points: the AND of the masks, unrolled for sequences of up to 256
    // frames (the loop over the words took a seventh of this function's time at k = 150).
    const std::uint64_t* __restrict seen = p.seen.data();
    float* __restrict range_out = out.range.data();
    std::uint16_t* __restrict covisible_out = out.covisible.data();
    const auto covisible = [seen, words](size_t i, size_t j) {
        const std::uint64_t* a = seen + i * words;
        const std::uint64_t* b = seen + j * words;
        const auto both = [a, b](size_t q) { return std::popcount(a[q] & b[q]); };
        switch (words) {
            case 1:
                return both(0);
            case 2:
                return both(0) + both(1);
            case 3:
                return both(0) + both(1) + both(2);
            case 4:
                return both(0) + both(1) + both(2) + both(3);
            default: {
                int count = 0;
                for (size_t q = 0; q < words; ++q) count += both(q);
                return count;
            }
        }
    };
    constexpr float kNoCap = std::numeric_limits<float>::infinity();
    const bool capped = cap < kNoCap;
    float lo[B * W], hi[B * W], range[B * W];
    for (size_t i0 = 0; i0 < std::min(n, rows_needed); i0 += B) {
        const GroupPoints rows = group(i0 / W * W);
        for (size_t j0 = i0 / W * W; j0 < n; j0 += W) {
            // With a finite cap the frames are taken in blocks ending at kTileCheckFrames, 2
            // and 4 times that, then the rest; after each block the rows whose pairs have all
            // reached cap stop (after the first, only the whole tile): a pair of features on
            // two bodies that move apart reaches it within the first frames, and checks after
            // the fourth block cost more than they saved. In a tile that straddles two bodies
            // often a single pair (two features near a hinge, say) stays below cap, and the
            // whole tile ran the sequence for it: in the benchmark's scene 255 of the 508 tiles
            // that ran to the end needed 1 to 3 of their 4 rows; so the rows left go on one by
            // one. The rows stopped have their range over the frames taken so far, at least cap.
            const GroupPoints cols = group(j0);
            int row_on[B];
            std::fill(row_on, row_on + B, 1);
            int rows_on = static_cast<int>(B);
            for (size_t done = 0; done < k && rows_on > 0;) {
                const size_t next = !capped ? k
                                    : done < 4 * kTileCheckFrames
                                        ? std::min(k, std::max<size_t>(2 * done, kTileCheckFrames))
                                        : k;
                if (rows_on == static_cast<int>(B)) {
                    min_max_tile<B, W>(rows, i0 % W, cols, order, done, next, lo, hi);
                } else {
                    for (size_t r = 0; r < B; ++r)
                        if (row_on[r])
                            min_max_tile<1, W>(rows, i0 % W + r, cols, order, done, next,
                                               lo + r * W, hi + r * W);
                }
                // The whole tile at once, so that the square roots are vector instructions:
                // one by one below they took a tenth of this function's time.
                for (size_t c = 0; c < B * W; ++c) range[c] = std::sqrt(hi[c]) - std::sqrt(lo[c]);
                const bool first_block = done == 0;
                done = next;
                if (!capped || done == k) continue;
                // A pair not yet seen together is NaN and keeps its row going.
                int below_in_row[B] = {};
                for (size_t c = 0; c < B * W; ++c) below_in_row[c / W] |= range[c] >= cap ? 0 : 1;
                int rows_below = 0;
                for (size_t r = 0; r < B; ++r) rows_below += below_in_row[r];
                if (rows_below == 0) break;
                if (first_block) continue;
                std::copy(below_in_row, below_in_row + B, row_on);
                rows_on = rows_below;
            }
            for (size_t r = 0; r < B && i0 + r < n; ++r) {
                const size_t i = i0 + r;
                // Columns after the diagonal only (the upper triangle), none past the padding.
                for (size_t j = std::max(j0, i + 1); j < std::min(j0 + W, n); ++j) {
                    const int count = covisible(i, j);
                    const size_t c = r * W + (j - j0);
                    range_out[i * n + j] = count > 0 ? range[c] : 0.0f;
                    covisible_out[i * n + j] = static_cast<std::uint16_t>(std::min(count, 65535));
                }
            }
        }
    }
}

/// The local line fit of smooth_frame_points, vectorised over W features at a time: missing
/// points are replaced by zeros with a zero count, so the window sums are plain additions and
/// every sum equals the per-feature sum over the frames with a point, in frame order. The nine
/// sums of a frame's window stay in registers (W = 16 with AVX-512, 8 with AVX2: 9
/// of its 16 registers; W = 4 with SSE).
template <size_t W>
[[gnu::always_inline]] inline void smooth(FramePoints& p, int h) {
    using V = typename Lanes<W>::type;
    const size_t n = static_cast<size_t>(p.n), k = static_cast<size_t>(p.k);
    const size_t np = (n + W - 1) / W * W;  // a frame's row, padded to whole vectors
    std::vector<float> x0(k * np, 0.0f), y0(k * np, 0.0f), z0(k * np, 0.0f), m0(k * np, 0.0f);
    for (size_t t = 0; t < k; ++t) {
        const float* __restrict x = p.x.data() + t * n;
        const float* __restrict y = p.y.data() + t * n;
        const float* __restrict z = p.z.data() + t * n;
        float* __restrict xt = x0.data() + t * np;
        float* __restrict yt = y0.data() + t * np;
        float* __restrict zt = z0.data() + t * np;
        float* __restrict mt = m0.data() + t * np;
        // Whole vectors by explicit selects (the compiler made the scalar loop branch on NaN),
        // the rest point by point.
        size_t a = 0;
        for (; a + W <= n; a += W) {
            V xv, yv, zv;
            std::memcpy(&xv, x + a, sizeof xv);
            std::memcpy(&yv, y + a, sizeof yv);
            std::memcpy(&zv, z + a, sizeof zv);
            const auto ok = xv == xv;  // not NaN
            const V zero{}, one = zero + 1.0f;
            xv = ok ? xv : zero;
            yv = ok ? yv : zero;
            zv = ok ? zv : zero;
            const V mv = ok ? one : zero;
            std::memcpy(xt + a, &xv, sizeof xv);
            std::memcpy(yt + a, &yv, sizeof yv);
            std::memcpy(zt + a, &zv, sizeof zv);
            std::memcpy(mt + a, &mv, sizeof mv);
        }
        for (; a < n; ++a) {
            const bool ok = x[a] == x[a];
            xt[a] = ok ? x[a] : 0.0f;
            yt[a] = ok ? y[a] : 0.0f;
            zt[a] = ok ? z[a] : 0.0f;
            mt[a] = ok ? 1.0f : 0.0f;
        }
    }
    const int K = static_cast<int>(k);
    for (size_t a0 = 0; a0 < n; a0 += W) {
        // The sums of 1, w and w^2 over the frames with a point (w = u - t, the frame offset)
        // are small integers, exact in float in any order (below 2^24 for half windows up to
        // 200 frames): so they slide from frame to frame (one frame leaves the window, one
        // enters) and equal the direct sums.
        V s0{}, s1{}, s2{};
        for (int u = 0; u <= std::min(K - 1, h); ++u) {
            V mu;
            std::memcpy(&mu, m0.data() + static_cast<size_t>(u) * np + a0, sizeof mu);
            const float w = static_cast<float>(u);
            s0 += mu;
            s1 += w * mu;
            s2 += w * w * mu;
        }
        for (int t = 0; t < K; ++t) {
            // Per feature over the window, the sums of the point and of w times the point.
            V sx{}, sy{}, sz{}, wx{}, wy{}, wz{};
            for (int u = std::max(0, t - h); u <= std::min(K - 1, t + h); ++u) {
                const float w = static_cast<float>(u - t);
                const size_t at = static_cast<size_t>(u) * np + a0;
                V xu, yu, zu;
                std::memcpy(&xu, x0.data() + at, sizeof xu);
                std::memcpy(&yu, y0.data() + at, sizeof yu);
                std::memcpy(&zu, z0.data() + at, sizeof zu);
                sx += xu;
                sy += yu;
                sz += zu;
                wx += w * xu;
                wy += w * yu;
                wz += w * zu;
            }
            // The line x(w) = mean + slope (w - w_mean) through the window's points, at w = 0.
            const V inv = 1.0f / s0, wm = s1 * inv;
            const V sww = s2 - s1 * wm;  // sum of (w - w_mean)^2
            const V g = sww > 0.25f ? -wm / sww : V{};
            const V vx = sx * inv + g * (wx - sx * wm);
            const V vy = sy * inv + g * (wy - sy * wm);
            const V vz = sz * inv + g * (wz - sz * wm);
            // Only points that exist are replaced (a missing one stays NaN).
            const size_t row = static_cast<size_t>(t) * n + a0;
            V m, ox, oy, oz;
            std::memcpy(&m, m0.data() + static_cast<size_t>(t) * np + a0, sizeof m);
            if (a0 + W <= n) {
                std::memcpy(&ox, p.x.data() + row, sizeof ox);
                std::memcpy(&oy, p.y.data() + row, sizeof oy);
                std::memcpy(&oz, p.z.data() + row, sizeof oz);
                ox = m != 0.0f ? vx : ox;
                oy = m != 0.0f ? vy : oy;
                oz = m != 0.0f ? vz : oz;
                std::memcpy(p.x.data() + row, &ox, sizeof ox);
                std::memcpy(p.y.data() + row, &oy, sizeof oy);
                std::memcpy(p.z.data() + row, &oz, sizeof oz);
            } else {
                for (size_t l = 0; l < n - a0; ++l) {  // the last, partial vector
                    if (m[l] == 0.0f) continue;
                    p.x[row + l] = vx[l];
                    p.y[row + l] = vy[l];
                    p.z[row + l] = vz[l];
                }
            }
            // To frame t + 1: frame t - h leaves (offset -h), t + h + 1 enters (offset h + 1);
            // the sums about t then shift by one frame.
            V leaves{}, enters{};
            if (t - h >= 0)
                std::memcpy(&leaves, m0.data() + static_cast<size_t>(t - h) * np + a0,
                            sizeof leaves);
            if (t + h + 1 < K)
                std::memcpy(&enters, m0.data() + static_cast<size_t>(t + h + 1) * np + a0,
                            sizeof enters);
            const float hf = static_cast<float>(h), h1 = static_cast<float>(h + 1);
            const V A = s1 + hf * leaves + h1 * enters;            // sum of (u - t) m_u, new window
            const V B = s2 - hf * hf * leaves + h1 * h1 * enters;  // sum of (u - t)^2 m_u
            s0 = s0 - leaves + enters;
            s1 = A - s0;
            s2 = B - (A + A) + s0;
        }
    }
}

void fill_table_baseline(const FramePoints& p, const std::uint32_t* order, float cap, size_t rows,
                         PairwiseRanges& out) {
    fill_table<4, 4>(p, order, cap, rows, out);
}
void smooth_baseline(FramePoints& p, int h) { smooth<4>(p, h); }

#ifdef ARTICULATE_RANGES_AVX2
// Both end with the upper halves of the vector registers cleared: GCC does not always insert
// that here, and the SSE code that runs next (the rigid fits of the body poses, for one) ran
// twice as slow without it.
[[gnu::target("avx2,popcnt")]] void fill_table_avx2(const FramePoints& p,
                                                    const std::uint32_t* order, float cap,
                                                    size_t rows, PairwiseRanges& out) {
    fill_table<4, 8>(p, order, cap, rows, out);
    _mm256_zeroupper();
}
// Sixteen floats per instruction where the CPU has AVX-512: 8 rows x 16 columns, whose 16
// running values take half of its 32 registers, so that each frame's loads (3 column vectors, 24
// row broadcasts) serve four times the pairs of an AVX2 tile; the loop was bound by them.
[[gnu::target("avx512f,popcnt")]] void fill_table_avx512(const FramePoints& p,
                                                         const std::uint32_t* order, float cap,
                                                         size_t rows, PairwiseRanges& out) {
    fill_table<8, 16>(p, order, cap, rows, out);
    _mm256_zeroupper();
}
[[gnu::target("avx512f,popcnt")]] void smooth_avx512(FramePoints& p, int h) {
    smooth<16>(p, h);
    _mm256_zeroupper();
}
[[gnu::target("avx2,popcnt")]] void smooth_avx2(FramePoints& p, int h) {
    smooth<8>(p, h);
    _mm256_zeroupper();
}

Simd cpu_simd() {
    static const Simd best = [] {
        if (!__builtin_cpu_supports("popcnt")) return Simd::Baseline;
        if (__builtin_cpu_supports("avx512f")) return Simd::Avx512;
        if (__builtin_cpu_supports("avx2")) return Simd::Avx2;
        return Simd::Baseline;
    }();
    return best;
}
#endif

std::atomic<int> simd_limit{static_cast<int>(Simd::Avx512)};

}  // namespace

Simd simd_in_use() {
#ifdef ARTICULATE_RANGES_AVX2
    return static_cast<Simd>(std::min(static_cast<int>(cpu_simd()), simd_limit.load()));
#else
    return Simd::Baseline;
#endif
}

void set_simd_limit(Simd limit) { simd_limit = static_cast<int>(limit); }

FramePoints frame_points(const FeatureTracks& tracks, const std::vector<int>& features) {
    FramePoints p;
    p.n = static_cast<int>(features.size());
    p.k = tracks.num_frames();
    const size_t n = static_cast<size_t>(p.n), k = static_cast<size_t>(p.k);
    p.x.resize(k * n);
    p.y.resize(k * n);
    p.z.resize(k * n);
    p.mask_words = (p.k + 63) / 64;
    const size_t words = static_cast<size_t>(p.mask_words);
    p.seen.assign(n * words, 0);
    // Every entry written once, without a branch on has_point (a missing point is NaN), and
    // through local pointers: with the vectors' members the compiler reloaded them after every
    // store, and the loop took a tenth of the clustering's time.
    constexpr std::uint32_t kQuietNanBits = 0x7fc00000u;
    float* __restrict x = p.x.data();
    float* __restrict y = p.y.data();
    float* __restrict z = p.z.data();
    std::uint64_t* __restrict seen = p.seen.data();
    for (size_t a = 0; a < n; ++a)
        for (size_t q = 0; q < words; ++q) {
            std::uint64_t mask = 0;
            for (size_t t = q * 64; t < std::min(k, q * 64 + 64); ++t) {
                const TrackObservation& o = tracks.at(features[a], static_cast<int>(t));
                const std::uint32_t has = o.has_point ? 1u : 0u;
                // Or-ing the exponent bits and the quiet bit into a value makes it a NaN.
                const std::uint32_t missing = (has - 1u) & kQuietNanBits;
                x[t * n + a] =
                    std::bit_cast<float>(std::bit_cast<std::uint32_t>(o.point.x()) | missing);
                y[t * n + a] =
                    std::bit_cast<float>(std::bit_cast<std::uint32_t>(o.point.y()) | missing);
                z[t * n + a] =
                    std::bit_cast<float>(std::bit_cast<std::uint32_t>(o.point.z()) | missing);
                mask |= static_cast<std::uint64_t>(has) << (t % 64);
            }
            seen[a * words + q] = mask;
        }
    return p;
}

PairwiseRanges compute_pairwise_ranges(const FramePoints& points, float cap, int rows) {
    PairwiseRanges out;
    out.n = points.n;
    const size_t nn = static_cast<size_t>(points.n) * static_cast<size_t>(points.n);
    out.range.assign(nn, 0.0f);
    out.covisible.assign(nn, 0);
    if (points.n == 0 || points.k == 0) return out;
    // The frames in an order spread over the sequence (every stride-th frame, then the ones
    // after those, ...), so that the first frames a tile takes span the whole motion: two
    // features that drift apart late are told apart as early as ones that do so at once.
    const size_t k = static_cast<size_t>(points.k);
    const bool capped = cap < std::numeric_limits<float>::infinity();
    const size_t stride = capped ? std::max<size_t>(1, k / 16) : 1;  // else in order: prefetched
    std::vector<std::uint32_t> order;
    order.reserve(k);
    for (size_t first = 0; first < stride; ++first)
        for (size_t t = first; t < k; t += stride) order.push_back(static_cast<std::uint32_t>(t));
    const size_t needed = rows < 0 ? static_cast<size_t>(points.n) : static_cast<size_t>(rows);
    switch (simd_in_use()) {
#ifdef ARTICULATE_RANGES_AVX2
        case Simd::Avx512:
            fill_table_avx512(points, order.data(), cap, needed, out);
            break;
        case Simd::Avx2:
            fill_table_avx2(points, order.data(), cap, needed, out);
            break;
#endif
        default:
            fill_table_baseline(points, order.data(), cap, needed, out);
    }
    mirror_upper_triangle(out.range, static_cast<size_t>(points.n));
    mirror_upper_triangle(out.covisible, static_cast<size_t>(points.n));
    return out;
}

void smooth_frame_points(FramePoints& points, int half_window) {
    if (half_window <= 0 || points.n == 0) return;
    switch (simd_in_use()) {
#ifdef ARTICULATE_RANGES_AVX2
        case Simd::Avx512:
            smooth_avx512(points, half_window);
            break;
        case Simd::Avx2:
            smooth_avx2(points, half_window);
            break;
#endif
        default:
            smooth_baseline(points, half_window);
    }
}

PairwiseRanges compute_pairwise_ranges(const FeatureTracks& tracks,
                                       const std::vector<int>& features) {
    return compute_pairwise_ranges(frame_points(tracks, features));
}

}  // namespace articulate::segmentation
