#include "articulate/eval/separation_study.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <sstream>

namespace articulate::eval {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Kinect depth: z = f b / d with the disparity d quantised to 1/8 px (Katz 2013 Sec. IV-B);
// the noise is added to the disparity before quantisation, as in the sensor.
double kinect_depth(double z, double sigma, const SeparationConfig& c, std::mt19937& rng) {
    double d = c.focal_length * c.baseline / z;
    if (sigma > 0.0) d += std::normal_distribution<double>(0.0, sigma)(rng);
    d = std::round(d / c.disparity_step) * c.disparity_step;
    return c.focal_length * c.baseline / d;
}

double median(std::vector<double> xs) {
    if (xs.empty()) return kNaN;
    std::sort(xs.begin(), xs.end());
    const size_t n = xs.size();
    return n % 2 ? xs[n / 2] : 0.5 * (xs[n / 2 - 1] + xs[n / 2]);
}

// The smallest swept amount at which the bodies are separated; NaN if none is.
double smallest_separating(RelativeMotion motion, double step, double max_amount, double sigma,
                           const SeparationConfig& c, uint64_t seed) {
    for (double a = step; a <= max_amount + 1e-12; a += step) {
        const TwoBodyTracks t = make_two_body_tracks(motion, a, sigma, c, seed);
        const segmentation::SegmentationResult s = segmentation::segment_greedy(t.tracks, c.greedy);
        if (bodies_separated(s.labels, t.truth)) return a;
    }
    return kNaN;
}

}  // namespace

bool SeparationConfig::is_valid(std::string* why) const {
    auto fail = [why](const char* m) {
        if (why) *why = m;
        return false;
    };
    if (disparity_sigmas.empty()) return fail("disparity_sigmas is empty");
    for (const double s : disparity_sigmas)
        if (!(s >= 0.0)) return fail("disparity_sigmas must be >= 0");
    if (!(focal_length > 0 && baseline > 0 && disparity_step > 0 && distance > 0))
        return fail("focal_length, baseline, disparity_step and distance must be > 0");
    if (!(body_width > 0 && gap >= 0)) return fail("body_width must be > 0 and gap >= 0");
    if (features_per_body < 3 || frames < 2 || trials < 1)
        return fail("need >= 3 features per body, >= 2 frames and >= 1 trial");
    if (!(translation_step > 0 && max_translation >= translation_step))
        return fail("translation sweep is empty");
    if (!(rotation_step_deg > 0 && max_rotation_deg >= rotation_step_deg))
        return fail("rotation sweep is empty");
    return greedy.is_valid(why);
}

TwoBodyTracks make_two_body_tracks(RelativeMotion motion, double amount, double disparity_sigma,
                                   const SeparationConfig& c, uint64_t seed) {
    std::mt19937 rng(static_cast<std::mt19937::result_type>(seed));
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const int n = c.features_per_body;
    TwoBodyTracks out{FeatureTracks(2 * n, c.frames), {}};
    // Body 0 left of the gap, body 1 right of it; both faces at the working distance, with a
    // little relief so that the points are not coplanar.
    std::vector<Eigen::Vector3d> points;
    for (int b = 0; b < 2; ++b) {
        const double x0 = b == 0 ? -0.5 * c.gap - c.body_width : 0.5 * c.gap;
        for (int k = 0; k < n; ++k) {
            points.emplace_back(x0 + c.body_width * unit(rng), c.body_width * (unit(rng) - 0.5),
                                c.distance + 0.03 * unit(rng));
            out.truth.push_back(b);
        }
    }
    const Eigen::Vector3d centre(0.5 * c.gap + 0.5 * c.body_width, 0.0, c.distance);
    for (int t = 0; t < c.frames; ++t) {
        const double s = amount * t / (c.frames - 1);
        for (int f = 0; f < 2 * n; ++f) {
            Eigen::Vector3d p = points[static_cast<size_t>(f)];
            if (out.truth[static_cast<size_t>(f)] == 1) {
                if (motion == RelativeMotion::Translation) {
                    p.x() += s;
                } else {
                    // A turn in the image plane about the body's centre (an axis along the line
                    // of sight). Turns in depth, or about an edge beside the still body, move
                    // the features nearly perpendicular to the lines joining them to the still
                    // body and barely change those distances.
                    p = centre + Eigen::AngleAxisd(s, Eigen::Vector3d::UnitZ()) * (p - centre);
                }
            }
            const double z = kinect_depth(p.z(), disparity_sigma, c, rng);
            TrackObservation& o = out.tracks.at(f, t);
            o.seen = o.has_point = true;
            o.pixel = Eigen::Vector2f(static_cast<float>(c.focal_length * p.x() / p.z()),
                                      static_cast<float>(c.focal_length * p.y() / p.z()));
            // The pixel is tracked exactly; the depth read there carries the sensor's error.
            o.point = (p * (z / p.z())).cast<float>();
        }
    }
    return out;
}

bool bodies_separated(const std::vector<int>& labels, const std::vector<int>& truth) {
    std::map<int, int> votes[2];
    for (size_t k = 0; k < labels.size() && k < truth.size(); ++k) ++votes[truth[k]][labels[k]];
    int majority[2];
    for (int b = 0; b < 2; ++b) {
        if (votes[b].empty()) return false;
        majority[b] = std::max_element(votes[b].begin(), votes[b].end(), [](auto& x, auto& y) {
                          return x.second < y.second;
                      })->first;
    }
    return majority[0] >= 0 && majority[1] >= 0 && majority[0] != majority[1];
}

SeparationResult run_separation_study(const SeparationConfig& c, const ProgressCallback& progress) {
    SeparationResult out;
    std::string why;
    if (!c.is_valid(&why)) {
        out.message = "invalid config: " + why;
        return out;
    }
    const int total = static_cast<int>(c.disparity_sigmas.size()) * c.trials;
    int done = 0;
    for (const double sigma : c.disparity_sigmas) {
        SeparationRow row;
        row.disparity_sigma = sigma;
        row.depth_sigma_mm = c.distance * c.distance / (c.focal_length * c.baseline) * sigma * 1e3;
        row.trials = c.trials;
        std::vector<double> translations, rotations;
        for (int k = 0; k < c.trials; ++k) {
            const uint64_t seed = c.seed + static_cast<uint64_t>(k) * 7919u;
            const double t = smallest_separating(RelativeMotion::Translation, c.translation_step,
                                                 c.max_translation, sigma, c, seed);
            const double r =
                smallest_separating(RelativeMotion::Rotation, c.rotation_step_deg * M_PI / 180.0,
                                    c.max_rotation_deg * M_PI / 180.0, sigma, c, seed);
            if (std::isfinite(t)) translations.push_back(t * 100.0);
            if (std::isfinite(r)) rotations.push_back(r * 180.0 / M_PI);
            if (progress) progress("separation study", ++done, total);
        }
        row.translation_trials_separated = static_cast<int>(translations.size());
        row.rotation_trials_separated = static_cast<int>(rotations.size());
        row.translation_cm = median(translations);
        row.rotation_deg = median(rotations);
        out.rows.push_back(row);
    }
    out.ok = true;
    return out;
}

std::string to_markdown(const SeparationResult& r) {
    std::ostringstream os;
    os.setf(std::ios::fixed);
    os << "| disparity noise [px] | depth noise at the bodies [mm] | translation to separate [cm] "
          "| rotation to separate [deg] | trials separated (t / r) |\n|---|---|---|---|---|\n";
    for (const SeparationRow& row : r.rows) {
        os.precision(4);
        os << "| " << row.disparity_sigma << " | ";
        os.precision(1);
        os << row.depth_sigma_mm << " | ";
        if (std::isfinite(row.translation_cm))
            os << row.translation_cm;
        else
            os << "never";
        os << " | ";
        if (std::isfinite(row.rotation_deg))
            os << row.rotation_deg;
        else
            os << "never";
        os << " | " << row.translation_trials_separated << " / " << row.rotation_trials_separated
           << " of " << row.trials << " |\n";
    }
    return os.str();
}

}  // namespace articulate::eval
