#include "articulate/interaction/push_proposals.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Eigenvalues>
#include <opencv2/imgproc.hpp>

namespace articulate::interaction {

namespace {

struct Corner {
    cv::Point p;
    int group = -1;
    double lambda_min = 0.0;
    Eigen::Vector2d dominant;  ///< eigenvector of the larger eigenvalue (top-view px axes)
};

/// Shi-Tomasi on the group mask (Sec. IV-A): structure tensor eigenvalues at each contour cell;
/// a corner where the smaller one is large and the two are about equal.
std::vector<Corner> contour_corners(const TopView& view, const PushProposalConfig& c,
                                    double* max_lambda) {
    cv::Mat maskf;
    view.mask.convertTo(maskf, CV_32F, 1.0 / 255.0);
    int block = std::max(3, static_cast<int>(std::lround(c.corner_window / view.cell_size)));
    if (block % 2 == 0) ++block;
    cv::Mat ev;  // per pixel: lambda1, lambda2 (unsorted), eigenvector 1, eigenvector 2
    cv::cornerEigenValsAndVecs(maskf, ev, block, 3);
    double max_min = 0.0;
    std::vector<Corner> all;
    for (size_t g = 0; g < view.groups.size(); ++g)
        for (const cv::Point& p : view.groups[g].contour) {
            const cv::Vec6f e = ev.at<cv::Vec6f>(p);
            const bool first_larger = e[0] >= e[1];
            const double lmax = first_larger ? e[0] : e[1], lmin = first_larger ? e[1] : e[0];
            max_min = std::max(max_min, lmin);
            if (lmax <= 0.0 || lmin / lmax < c.min_eigen_ratio) continue;
            Corner k;
            k.p = p;
            k.group = static_cast<int>(g);
            k.lambda_min = lmin;
            k.dominant = first_larger ? Eigen::Vector2d(e[2], e[3]) : Eigen::Vector2d(e[4], e[5]);
            all.push_back(k);
        }
    *max_lambda = max_min;
    std::vector<Corner> strong;
    for (const Corner& k : all)
        if (k.lambda_min >= c.corner_quality * max_min && k.dominant.norm() > 0.0) strong.push_back(k);
    // Non-maximum suppression: strongest first, none closer than suppression_radius.
    std::sort(strong.begin(), strong.end(),
              [](const Corner& a, const Corner& b) { return a.lambda_min > b.lambda_min; });
    const double r = c.suppression_radius / view.cell_size;
    std::vector<Corner> kept;
    for (const Corner& k : strong) {
        bool near = false;
        for (const Corner& q : kept) near |= std::hypot(k.p.x - q.p.x, k.p.y - q.p.y) < r;
        if (!near) kept.push_back(k);
    }
    return kept;
}

/// Of the two signs of `dir`, the one pointing into the group (more of the group ahead).
Eigen::Vector2d into_group(const cv::Mat& mask, const Eigen::Vector2d& p, Eigen::Vector2d dir,
                           double radius) {
    dir.normalize();
    const double ahead = inside_fraction(mask, p + dir * radius, radius * 0.5);
    const double behind = inside_fraction(mask, p - dir * radius, radius * 0.5);
    return ahead >= behind ? dir : -dir;
}

/// The contact height: below the centre of gravity (half the height) of every object the
/// pusher may touch first, i.e. of the lowest object seen within concavity_radius ahead.
double contact_height(const TopView& view, const Eigen::Vector2d& p, const Eigen::Vector2d& dir,
                      const PushProposalConfig& c) {
    double h = std::numeric_limits<double>::infinity();
    const int steps = static_cast<int>(std::ceil(c.concavity_radius / view.cell_size));
    for (int k = 0; k <= steps; ++k) {
        const Eigen::Vector2d q = p + dir * k;
        const int u = static_cast<int>(std::lround(q.x())), v = static_cast<int>(std::lround(q.y()));
        if (u < 0 || v < 0 || u >= view.height.cols || v >= view.height.rows) break;
        const double cell = view.height.at<float>(v, u);
        if (cell > 0.0) h = std::min(h, cell);
    }
    if (!std::isfinite(h)) h = 0.0;
    return std::max(c.min_contact_height, c.contact_height_fraction * h);
}

bool make_proposal(const TopView& view, const PinholeCamera& camera, const PushProposalConfig& c,
                   const Eigen::Vector2d& p, const Eigen::Vector2d& dir, int group, double score,
                   bool concave, PushProposal* out, double height = -1.0) {
    PushProposal prop;
    prop.top_view_pixel = p;
    prop.point = view.to_camera(p, height >= 0.0 ? height : contact_height(view, p, dir, c));
    prop.direction = (view.axis_u * dir.x() + view.axis_v * dir.y()).normalized();
    const auto px = camera.project(prop.point);
    if (!px) return false;
    prop.pixel = *px;
    prop.score = score;
    prop.group = group;
    prop.concave = concave;
    *out = prop;
    return true;
}

Eigen::Vector2d to_eigen(const cv::Point& p) { return {p.x, p.y}; }

/// A push across the region's major axis near one end, from the side away from the camera
/// (larger top-view row): returns false for an empty region.
bool across_major_axis(const cv::Mat& mask, const std::vector<cv::Point>& contour,
                       Eigen::Vector2d* point, Eigen::Vector2d* dir) {
    const cv::Moments mo = cv::moments(mask, true);
    if (mo.m00 <= 0.0 || contour.empty()) return false;
    const Eigen::Vector2d centre(mo.m10 / mo.m00, mo.m01 / mo.m00);
    Eigen::Matrix2d cov;
    cov << mo.mu20, mo.mu11, mo.mu11, mo.mu02;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
    const Eigen::Vector2d major = es.eigenvectors().col(1);
    Eigen::Vector2d minor = es.eigenvectors().col(0);
    // Push toward the camera (-v): the finger then stands behind the object, which hides it.
    // Pushed from the camera's side, the finger would hide the object's front, and the tracker
    // would follow the finger instead of the object's features.
    if (minor.y() > 0.0) minor = -minor;
    double max_along = 0.0;
    for (const cv::Point& q : contour) max_along = std::max(max_along, (to_eigen(q) - centre).dot(major));
    const cv::Point* best = nullptr;
    double best_side = 0.0;
    for (const cv::Point& q : contour) {
        const Eigen::Vector2d d = to_eigen(q) - centre;
        if (d.dot(major) < 0.5 * max_along) continue;
        if (!best || d.dot(minor) < best_side) {
            best = &q;
            best_side = d.dot(minor);
        }
    }
    if (!best) return false;
    *point = to_eigen(*best);
    *dir = minor;
    return true;
}

/// A stacked object (not in the paper): the group's upper level, when it covers only part of
/// the group and stands at least stack_step above the level around it. Pushed across its major
/// axis at a height below its own centre of gravity but above the object it stands on.
bool stacked_push(const TopView& view, const ObjectGroup& group, const PushProposalConfig& c,
                  Eigen::Vector2d* point, Eigen::Vector2d* dir, double* height) {
    std::vector<float> h;
    for (int v = 0; v < group.mask.rows; ++v)
        for (int u = 0; u < group.mask.cols; ++u)
            if (group.mask.at<uint8_t>(v, u) && view.height.at<float>(v, u) > 0.0f)
                h.push_back(view.height.at<float>(v, u));
    if (h.size() < 10) return false;
    std::sort(h.begin(), h.end());
    const double top = h[h.size() * 9 / 10];
    cv::Mat upper = (view.height >= top - c.stack_step) & group.mask;
    const double cell_area = view.cell_size * view.cell_size;
    const double upper_area = cv::countNonZero(upper) * cell_area;
    if (upper_area > 0.85 * group.area || upper_area < c.top_view.min_group_area) return false;
    cv::Mat ring;
    cv::dilate(upper, ring, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(9, 9)));
    ring = ring & ~upper;
    // Standing on another object, the upper level is surrounded by the group; beside a lower
    // object (two touching boxes of different heights) most of its border is free table.
    const int ring_cells = cv::countNonZero(ring);
    ring = ring & group.mask;
    if (cv::countNonZero(ring) < 0.5 * ring_cells) return false;
    std::vector<float> low;
    for (int v = 0; v < ring.rows; ++v)
        for (int u = 0; u < ring.cols; ++u)
            if (ring.at<uint8_t>(v, u)) low.push_back(view.height.at<float>(v, u));
    if (low.empty()) return false;
    std::nth_element(low.begin(), low.begin() + low.size() / 2, low.end());
    const double below = low[low.size() / 2];
    if (top - below < c.stack_step) return false;
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(upper.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    if (contours.empty()) return false;
    const auto largest = std::max_element(contours.begin(), contours.end(),
                                          [](const auto& a, const auto& b) { return a.size() < b.size(); });
    cv::Mat region = cv::Mat::zeros(upper.size(), CV_8UC1);
    cv::drawContours(region, contours, static_cast<int>(largest - contours.begin()), cv::Scalar(255), cv::FILLED);
    if (!across_major_axis(region, *largest, point, dir)) return false;
    *height = below + std::max(c.min_contact_height, c.contact_height_fraction * (top - below));
    return true;
}

}  // namespace

bool PushProposalConfig::is_valid(std::string* why) const {
    if (!plane.is_valid(why) || !top_view.is_valid(why)) return false;
    auto fail = [&](const char* m) {
        if (why) *why = m;
        return false;
    };
    if (!(corner_window > 0.0)) return fail("corner_window must be positive");
    if (!(corner_quality >= 0.0 && corner_quality <= 1.0)) return fail("corner_quality must be in [0, 1]");
    if (!(min_eigen_ratio >= 0.0 && min_eigen_ratio <= 1.0)) return fail("min_eigen_ratio must be in [0, 1]");
    if (!(concavity_radius > 0.0)) return fail("concavity_radius must be positive");
    if (!(concavity_threshold > 0.5 && concavity_threshold < 1.0))
        return fail("concavity_threshold must be in (0.5, 1)");
    if (!(suppression_radius >= 0.0)) return fail("suppression_radius must be >= 0");
    if (!(contact_height_fraction > 0.0 && contact_height_fraction <= 1.0))
        return fail("contact_height_fraction must be in (0, 1]");
    if (!(min_contact_height >= 0.0)) return fail("min_contact_height must be >= 0");
    if (max_proposals < 1) return fail("max_proposals must be at least 1");
    return true;
}

double inside_fraction(const cv::Mat& mask, const Eigen::Vector2d& centre, double radius) {
    const int r = static_cast<int>(std::ceil(radius));
    const int cu = static_cast<int>(std::lround(centre.x())), cv_ = static_cast<int>(std::lround(centre.y()));
    int inside = 0, total = 0;
    for (int dv = -r; dv <= r; ++dv)
        for (int du = -r; du <= r; ++du) {
            if (du * du + dv * dv > radius * radius) continue;
            ++total;
            const int u = cu + du, v = cv_ + dv;
            if (u >= 0 && v >= 0 && u < mask.cols && v < mask.rows && mask.at<uint8_t>(v, u)) ++inside;
        }
    return total > 0 ? static_cast<double>(inside) / total : 0.0;
}

PushProposalResult propose_pushes(const OrganizedCloud& cloud, const PinholeCamera& camera,
                                  const PushProposalConfig& config) {
    PushProposalResult result;
    std::string why;
    if (!config.is_valid(&why)) {
        result.message = "invalid config: " + why;
        return result;
    }
    const TablePlane plane = fit_table_plane(cloud, config.plane);
    if (!plane.ok) {
        result.message = plane.message;
        return result;
    }
    return propose_pushes(make_top_view(cloud, plane, config.top_view), camera, config);
}

PushProposalResult propose_pushes(const TopView& view, const PinholeCamera& camera,
                                  const PushProposalConfig& config) {
    PushProposalResult result;
    result.top_view = view;
    std::string why;
    if (!config.is_valid(&why)) {
        result.message = "invalid config: " + why;
        return result;
    }
    if (!view.ok) {
        result.message = view.message;
        return result;
    }
    double max_lambda = 0.0;
    const std::vector<Corner> corners = contour_corners(view, config, &max_lambda);
    result.num_corners = static_cast<int>(corners.size());
    const double radius = config.concavity_radius / view.cell_size;

    // Concave corners: more of the disc inside the group than outside (Sec. IV-A).
    std::vector<bool> group_has(view.groups.size(), false);
    for (const Corner& k : corners) {
        const cv::Mat& mask = view.groups[static_cast<size_t>(k.group)].mask;
        const Eigen::Vector2d p = to_eigen(k.p);
        const double inside = inside_fraction(mask, p, radius);
        if (inside <= config.concavity_threshold) continue;
        const Eigen::Vector2d dir = into_group(mask, p, k.dominant, radius);
        const double score = (k.lambda_min / max_lambda) * (2.0 * inside - 1.0);
        PushProposal prop;
        if (make_proposal(view, camera, config, p, dir, k.group, score, true, &prop)) {
            result.proposals.push_back(prop);
            group_has[static_cast<size_t>(k.group)] = true;
        }
    }
    std::sort(result.proposals.begin(), result.proposals.end(),
              [](const PushProposal& a, const PushProposal& b) { return a.score > b.score; });
    if (static_cast<int>(result.proposals.size()) > config.max_proposals)
        result.proposals.resize(static_cast<size_t>(config.max_proposals));

    // Fallback for groups without a concave corner (not in the paper): a push across the
    // group's major axis near one end, from the side away from the camera. A single object moves;
    // a row of touching objects (an outline without concavity) is sheared apart at its end
    // rather than pushed as a whole. Stacked objects get a push at their own level. Scored
    // below every concave proposal.
    if (config.fallback_to_convex) {
        for (size_t g = 0; g < view.groups.size(); ++g) {
            const ObjectGroup& group = view.groups[g];
            Eigen::Vector2d p, dir;
            double height = 0.0;
            PushProposal prop;
            if (stacked_push(view, group, config, &p, &dir, &height) &&
                make_proposal(view, camera, config, p, dir, static_cast<int>(g), -0.5 + group.area,
                              false, &prop, height))
                result.proposals.push_back(prop);
            if (group_has[g] || !across_major_axis(group.mask, group.contour, &p, &dir)) continue;
            if (make_proposal(view, camera, config, p, dir, static_cast<int>(g), -1.0 + group.area,
                              false, &prop))
                result.proposals.push_back(prop);
        }
        std::stable_sort(result.proposals.begin(), result.proposals.end(),
                         [](const PushProposal& a, const PushProposal& b) { return a.score > b.score; });
    }
    result.ok = true;
    result.message = std::to_string(result.proposals.size()) + " proposals from " +
                     std::to_string(result.num_corners) + " corners in " +
                     std::to_string(view.groups.size()) + " object groups";
    return result;
}

PushProposalResult propose_random_pushes(const TopView& view, const PinholeCamera& camera,
                                         const PushProposalConfig& config, int count,
                                         uint64_t seed) {
    PushProposalResult result;
    result.top_view = view;
    std::string why;
    if (!config.is_valid(&why)) {
        result.message = "invalid config: " + why;
        return result;
    }
    if (!view.ok || view.groups.empty()) {
        result.message = view.ok ? "no object group" : view.message;
        return result;
    }
    std::vector<double> lengths;
    std::vector<cv::Point2f> centres;
    for (const ObjectGroup& g : view.groups) {
        lengths.push_back(static_cast<double>(g.contour.size()));
        cv::Point2f c;
        float r = 0.0f;
        cv::minEnclosingCircle(g.contour, c, r);
        centres.push_back(c);
    }
    std::mt19937_64 rng(seed);
    std::discrete_distribution<int> pick_group(lengths.begin(), lengths.end());
    for (int attempt = 0; attempt < 10 * count && static_cast<int>(result.proposals.size()) < count;
         ++attempt) {
        const int g = pick_group(rng);
        const auto& contour = view.groups[static_cast<size_t>(g)].contour;
        const cv::Point p = contour[std::uniform_int_distribution<size_t>(0, contour.size() - 1)(rng)];
        const Eigen::Vector2d to_centre =
            Eigen::Vector2d(centres[static_cast<size_t>(g)].x, centres[static_cast<size_t>(g)].y) - to_eigen(p);
        if (to_centre.norm() < 1e-9) continue;
        PushProposal prop;
        if (make_proposal(view, camera, config, to_eigen(p), to_centre.normalized(), g, 1.0, false, &prop))
            result.proposals.push_back(prop);
    }
    result.ok = true;
    result.message = std::to_string(result.proposals.size()) + " random proposals";
    return result;
}

}  // namespace articulate::interaction
