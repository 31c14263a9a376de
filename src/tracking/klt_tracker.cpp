#include "articulate/tracking/klt_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace articulate::tracking {

namespace {

struct Observation {
    int frame = 0;
    Eigen::Vector2f pixel;
    std::optional<Eigen::Vector3f> point;
};

struct Track {
    Eigen::Vector3f colour_rgb = Eigen::Vector3f::Zero();
    std::vector<Observation> observations;  ///< increasing frame
    bool active = false;
};

/// Mean colour of the 5x5 patch around the pixel, RGB in [0, 1] (the feature's colour is
/// kept with its track, as in Katz 2013's coloured feature display).
Eigen::Vector3f patch_colour(const cv::Mat& bgr, const Eigen::Vector2f& px) {
    const int u = std::clamp(static_cast<int>(std::lround(px.x())), 2, bgr.cols - 3);
    const int v = std::clamp(static_cast<int>(std::lround(px.y())), 2, bgr.rows - 3);
    const cv::Scalar m = cv::mean(bgr(cv::Rect(u - 2, v - 2, 5, 5)));
    return Eigen::Vector3f(static_cast<float>(m[2] / 255.0), static_cast<float>(m[1] / 255.0),
                           static_cast<float>(m[0] / 255.0));
}

}  // namespace

bool KltConfig::is_valid(std::string* why) const {
    auto fail = [why](const char* m) {
        if (why) *why = m;
        return false;
    };
    if (max_features < 1) return fail("max_features must be >= 1");
    if (!(quality_level > 0.0 && quality_level < 1.0)) return fail("quality_level must be in (0, 1)");
    if (!(motion_boost >= 1.0 && motion_boost <= 100.0))
        return fail("motion_boost must be in [1, 100] (1: off)");
    if (!(motion_threshold >= 0.0)) return fail("motion_threshold must be >= 0");
    if (!(motion_max_changed_share >= 0.0 && motion_max_changed_share <= 1.0))
        return fail("motion_max_changed_share must be in [0, 1]");
    if (!(motion_cell_fraction >= 0.0 && motion_cell_fraction <= 1.0))
        return fail("motion_cell_fraction must be in [0, 1]");
    if (!(min_quality_level >= 0.0 && min_quality_level < 1.0))
        return fail("min_quality_level must be in [0, 1)");
    if (!(min_distance >= 0.0)) return fail("min_distance must be >= 0");
    if (block_size < 3) return fail("block_size must be >= 3");
    if (detection_grid < 1) return fail("detection_grid must be >= 1");
    if (window_size < 5) return fail("window_size must be >= 5");
    if (pyramid_levels < 0) return fail("pyramid_levels must be >= 0");
    if (!(max_forward_backward_error > 0.0)) return fail("max_forward_backward_error must be > 0");
    if (!(redetect_fraction >= 0.0 && redetect_fraction <= 1.0))
        return fail("redetect_fraction must be in [0, 1]");
    if (border < 0) return fail("border must be >= 0");
    if (trim_before_loss < 0) return fail("trim_before_loss must be >= 0");
    if (redetect_interval < 0) return fail("redetect_interval must be >= 0");
    if (!(max_point_speed >= 0.0)) return fail("max_point_speed must be >= 0 [m/s] (0: off)");
    return lift.is_valid(why);
}

struct KltTracker::Impl {
    PinholeCamera camera;
    KltConfig config;
    TrackingStats stats;
    std::vector<Track> tracks;
    std::vector<int> active;  ///< ids tracked into the last frame
    cv::Mat prev_grey, cur_grey, cur_bgr, cur_depth;
    size_t alive_after_detection = 0;  ///< features tracked right after the last detection
    int frame = -1;
    std::vector<double> frame_time;  ///< [s] per frame added

    /// [s] between two frames added: their timestamps, or 30 frames a second where those do
    /// not increase (frames made without timestamps).
    double elapsed(int from, int to) const {
        const double dt =
            frame_time[static_cast<size_t>(to)] - frame_time[static_cast<size_t>(from)];
        return dt > 0.0 ? dt : (to - from) / 30.0;
    }

    /// The last 3-D point of a track and its frame, if it has one.
    static const Observation* last_point(const Track& t) {
        for (auto it = t.observations.rbegin(); it != t.observations.rend(); ++it)
            if (it->point) return &*it;
        return nullptr;
    }

    /// A lost track: the frames before the loss are where the window drifted; the first
    /// observation stays, so that the feature keeps a last pixel (SIFT revival).
    void end_track(Track& t) {
        t.active = false;
        for (int k = 0; k < config.trim_before_loss && t.observations.size() > 1; ++k) {
            t.observations.pop_back();
            ++stats.observations_trimmed;
        }
    }

    bool inside(const cv::Point2f& p) const {
        const float b = static_cast<float>(config.border);
        return p.x >= b && p.y >= b && p.x <= static_cast<float>(cur_grey.cols - 1) - b &&
               p.y <= static_cast<float>(cur_grey.rows - 1) - b;
    }

    Observation lifted(const Eigen::Vector2f& px) const {
        Observation o{frame, px, std::nullopt};
        if (!cur_depth.empty()) o.point = lift_pixel(cur_depth, camera, px, config.lift);
        return o;
    }

    void observe(int id, const Observation& o) {
        if (!o.point) ++stats.observations_without_depth;
        tracks[static_cast<size_t>(id)].observations.push_back(o);
        tracks[static_cast<size_t>(id)].active = true;
    }
    void observe(int id, const Eigen::Vector2f& px) { observe(id, lifted(px)); }

    /// The new point lies farther from the track's last one than max_point_speed allows.
    bool jumped(const Track& t, const Observation& o) const {
        if (!(config.max_point_speed > 0.0) || !o.point) return false;
        const Observation* last = last_point(t);
        if (!last) return false;
        const double reach =
            config.max_point_speed * elapsed(last->frame, o.frame) + config.lift.max_depth_step;
        return static_cast<double>((*o.point - *last->point).norm()) > reach;
    }

    int start(const Eigen::Vector2f& px) {
        Track t;
        t.colour_rgb = patch_colour(cur_bgr, px);
        tracks.push_back(std::move(t));
        const int id = static_cast<int>(tracks.size()) - 1;
        ++stats.features_created;
        observe(id, px);
        active.push_back(id);
        return id;
    }

    // Pyramidal Lucas-Kanade forward and backward; a feature survives when both succeed, the
    // backward track returns to its start and it stays inside the image.
    void track_active() {
        if (active.empty() || prev_grey.empty()) return;
        std::vector<cv::Point2f> p0, p1, p0_back;
        for (int id : active) {
            const Eigen::Vector2f& px = tracks[static_cast<size_t>(id)].observations.back().pixel;
            p0.emplace_back(px.x(), px.y());
        }
        std::vector<uchar> st_fwd, st_bwd;
        std::vector<float> err;
        const cv::Size win(config.window_size, config.window_size);
        const cv::TermCriteria crit(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01);
        cv::calcOpticalFlowPyrLK(prev_grey, cur_grey, p0, p1, st_fwd, err, win,
                                 config.pyramid_levels, crit);
        cv::calcOpticalFlowPyrLK(cur_grey, prev_grey, p1, p0_back, st_bwd, err, win,
                                 config.pyramid_levels, crit);
        std::vector<int> still_active;
        for (size_t i = 0; i < active.size(); ++i) {
            const int id = active[i];
            const double fb = cv::norm(p0[i] - p0_back[i]);
            if (!st_fwd[i] || !st_bwd[i] || !(fb <= config.max_forward_backward_error)) {
                ++stats.lost_forward_backward;
                end_track(tracks[static_cast<size_t>(id)]);
                continue;
            }
            if (!inside(p1[i])) {
                ++stats.lost_out_of_image;
                tracks[static_cast<size_t>(id)].active = false;
                continue;
            }
            const Observation o = lifted(Eigen::Vector2f(p1[i].x, p1[i].y));
            if (jumped(tracks[static_cast<size_t>(id)], o)) {
                ++stats.lost_depth_jump;
                end_track(tracks[static_cast<size_t>(id)]);
                continue;
            }
            observe(id, o);
            still_active.push_back(id);
        }
        active = std::move(still_active);
    }

    // Shi-Tomasi corners away from the features already tracked (Katz 2013: lost features are
    // replaced so that every body keeps enough of them). The budget is split over the cells of
    // a grid and each cell is topped up to its own share with its own quality threshold: the
    // features lost where a lid rises or a drawer comes out are replaced there, on the surface
    // that appeared, instead of wherever the image has the strongest corners.
    cv::Rect cell_rect(int gx, int gy) const {
        const int g = config.detection_grid, w = cur_grey.cols, h = cur_grey.rows;
        return {gx * w / g, gy * h / g, (gx + 1) * w / g - gx * w / g,
                (gy + 1) * h / g - gy * h / g};
    }

    void redetect() {
        // Katz 2013: lost features are replaced. Here: once a (1 - redetect_fraction) share of
        // the features alive after the last detection is lost, and every redetect_interval
        // frames. (Cells that cannot fill up, blank wall, must not trigger it every frame.)
        const bool periodic = config.redetect_interval > 0 && frame % config.redetect_interval == 0;
        const bool lost_enough = static_cast<double>(active.size()) <
                                 config.redetect_fraction * static_cast<double>(alive_after_detection);
        if (frame > 0 && !periodic && !lost_enough) return;
        const int g = config.detection_grid;
        // Where corners may go: inside the border and, with depth, where it was measured.
        cv::Mat mask(cur_grey.size(), CV_8UC1, cv::Scalar(0));
        const int b = config.border;
        if (mask.cols > 2 * b && mask.rows > 2 * b)
            mask(cv::Rect(b, b, mask.cols - 2 * b, mask.rows - 2 * b)).setTo(255);
        // A feature without depth gives the RGB-D pipeline nothing: no corners where the
        // sensor measured none (beyond range, black or shiny surfaces, shadows).
        if (config.require_depth && !cur_depth.empty()) {
            cv::Mat measured = (cur_depth > 0.0f) & (cur_depth < static_cast<float>(config.lift.max_depth));
            mask &= measured;
        }
        // Each cell's share of max_features is proportional to its usable area, so the budget
        // of the cells that cannot take corners goes to the others.
        std::vector<double> quota(static_cast<size_t>(g * g), 0.0);
        const double usable = static_cast<double>(cv::countNonZero(mask));
        if (usable <= 0.0) return;
        for (int gy = 0; gy < g; ++gy)
            for (int gx = 0; gx < g; ++gx)
                quota[static_cast<size_t>(gy * g + gx)] =
                    config.max_features * cv::countNonZero(mask(cell_rect(gx, gy))) / usable;
        const auto cell_of = [&](const Eigen::Vector2f& px) {
            const int gx = std::clamp(static_cast<int>(px.x()) * g / cur_grey.cols, 0, g - 1);
            const int gy = std::clamp(static_cast<int>(px.y()) * g / cur_grey.rows, 0, g - 1);
            return gy * g + gx;
        };
        // Cells where the image changed since the last frame (a body moving, a surface coming
        // into view) get motion_boost times the share: the bodies that move are what the
        // clustering and the joints need features on, the still background needs only enough.
        // When most cells changed, the camera moved (or the light changed): the change says
        // nothing about which parts move, and boosting every cell would only multiply the
        // features, and the clustering's cost with their square.
        std::vector<double> share(static_cast<size_t>(g * g), 1.0);
        if (config.motion_boost > 1.0 && !prev_grey.empty() && g > 1) {
            cv::Mat changed;
            cv::absdiff(cur_grey, prev_grey, changed);
            cv::threshold(changed, changed, config.motion_threshold, 255, cv::THRESH_BINARY);
            int usable_cells = 0, changed_cells = 0;
            for (int gy = 0; gy < g; ++gy)
                for (int gx = 0; gx < g; ++gx) {
                    const size_t c = static_cast<size_t>(gy * g + gx);
                    if (quota[c] <= 0.0) continue;
                    ++usable_cells;
                    const cv::Rect cell = cell_rect(gx, gy);
                    if (cv::countNonZero(changed(cell)) >
                        config.motion_cell_fraction * static_cast<double>(cell.area())) {
                        share[c] = config.motion_boost;
                        ++changed_cells;
                    }
                }
            if (changed_cells > config.motion_max_changed_share * usable_cells)
                std::fill(share.begin(), share.end(), 1.0);
        }
        std::vector<int> alive(static_cast<size_t>(g * g), 0);
        for (int id : active)
            ++alive[static_cast<size_t>(cell_of(tracks[static_cast<size_t>(id)].observations.back().pixel))];
        const int radius = std::max(1, static_cast<int>(std::lround(config.min_distance)));
        for (int id : active) {
            const Eigen::Vector2f& px = tracks[static_cast<size_t>(id)].observations.back().pixel;
            cv::circle(mask, cv::Point(static_cast<int>(std::lround(px.x())),
                                       static_cast<int>(std::lround(px.y()))),
                       radius, cv::Scalar(0), -1);
        }
        // Each cell's threshold is relative to its own best corner, but never below
        // min_quality_level of the image's best: a cell of blank wall or dark background has
        // only noise "corners", which the forward-backward check drops a frame later.
        cv::Mat eigen;
        double image_best = 0.0;
        if (g > 1) {
            cv::cornerMinEigenVal(cur_grey, eigen, config.block_size, 3);
            cv::minMaxLoc(eigen, nullptr, &image_best, nullptr, nullptr, mask);
        }
        std::vector<cv::Point2f> corners;
        for (int gy = 0; gy < g; ++gy)
            for (int gx = 0; gx < g; ++gx) {
                const size_t c = static_cast<size_t>(gy * g + gx);
                const int wanted =
                    static_cast<int>(std::lround(quota[c] * share[c])) - alive[c];
                if (wanted <= 0) continue;
                const cv::Rect cell = cell_rect(gx, gy);
                if (cv::countNonZero(mask(cell)) == 0) continue;
                double quality = config.quality_level;
                if (g > 1) {
                    double cell_best = 0.0;
                    cv::minMaxLoc(eigen(cell), nullptr, &cell_best, nullptr, nullptr, mask(cell));
                    const double floor = config.min_quality_level * image_best;
                    if (!(cell_best > floor)) continue;
                    quality = std::max(quality, floor / cell_best);
                }
                std::vector<cv::Point2f> found;
                cv::goodFeaturesToTrack(cur_grey(cell), found, wanted, quality,
                                        config.min_distance, mask(cell), config.block_size);
                for (const auto& corner : found)
                    corners.emplace_back(corner.x + static_cast<float>(cell.x),
                                         corner.y + static_cast<float>(cell.y));
            }
        alive_after_detection = active.size();
        if (corners.empty()) return;
        cv::cornerSubPix(cur_grey, corners, cv::Size(3, 3), cv::Size(-1, -1),
                         cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 0.03));
        ++stats.redetections;
        for (const auto& c : corners)
            if (inside(c)) start(Eigen::Vector2f(c.x, c.y));
        alive_after_detection = active.size();
    }
};

KltTracker::KltTracker(const PinholeCamera& camera, const KltConfig& config)
    : impl_(std::make_unique<Impl>()) {
    std::string why;
    if (!config.is_valid(&why)) throw std::invalid_argument("KltConfig: " + why);
    impl_->camera = camera;
    impl_->config = config;
}

KltTracker::~KltTracker() = default;

void KltTracker::add_frame(const RgbdFrame& frame) {
    if (frame.rgb.empty() || frame.rgb.type() != CV_8UC3)
        throw std::invalid_argument("KltTracker: frame rgb must be CV_8UC3");
    Impl& s = *impl_;
    ++s.frame;
    ++s.stats.frames;
    s.frame_time.push_back(frame.timestamp);
    cv::Mat grey;  // a new buffer: cvtColor into cur_grey would overwrite prev_grey's data
    cv::cvtColor(frame.rgb, grey, cv::COLOR_BGR2GRAY);
    s.prev_grey = s.cur_grey;
    s.cur_grey = grey;
    s.cur_bgr = frame.rgb;
    s.cur_depth = frame.depth.empty() || frame.depth.type() != CV_32FC1 ? cv::Mat() : frame.depth;
    s.track_active();
    if (s.config.redetect) s.redetect();
}

FeatureTracks KltTracker::tracks() const {
    const Impl& s = *impl_;
    FeatureTracks out(static_cast<int>(s.tracks.size()), std::max(0, s.frame + 1));
    for (size_t f = 0; f < s.tracks.size(); ++f) {
        const int id = static_cast<int>(f);
        out.colour(id) = s.tracks[f].colour_rgb;
        for (const Observation& o : s.tracks[f].observations) {
            TrackObservation& to = out.at(id, o.frame);
            to.pixel = o.pixel;
            to.seen = true;
            to.has_point = o.point.has_value();
            if (o.point) to.point = *o.point;
        }
    }
    return out;
}

const TrackingStats& KltTracker::stats() const { return impl_->stats; }

std::vector<int> KltTracker::active_features() const { return impl_->active; }

Eigen::Vector2f KltTracker::last_pixel(int feature) const {
    return impl_->tracks.at(static_cast<size_t>(feature)).observations.back().pixel;
}

bool KltTracker::is_active(int feature) const {
    return impl_->tracks.at(static_cast<size_t>(feature)).active;
}

int KltTracker::start_feature(const Eigen::Vector2f& pixel) {
    if (impl_->frame < 0) throw std::logic_error("KltTracker::start_feature before add_frame");
    return impl_->start(pixel);
}

void KltTracker::revive_feature(int feature, const Eigen::Vector2f& pixel) {
    Impl& s = *impl_;
    Track& t = s.tracks.at(static_cast<size_t>(feature));
    if (t.active) return;
    ++s.stats.revived;
    s.observe(feature, pixel);
    s.active.push_back(feature);
}

}  // namespace articulate::tracking
