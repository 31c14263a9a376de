#include "articulate/eval/tracks_csv.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "articulate/core/error.hpp"

namespace articulate::eval {

namespace {

struct Row {
    int feature = 0, frame = 0, label = 0;
    float u = 0, v = 0;
    bool has_point = false;
    Eigen::Vector3f point = Eigen::Vector3f::Zero();
};

std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream is(line);
    while (std::getline(is, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    return cells;
}

double to_number(const std::string& s, const std::string& where) {
    size_t used = 0;
    double x = 0;
    try {
        x = std::stod(s, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != s.size() || s.empty() || !std::isfinite(x))
        throw InputError(where, "'" + s + "' is not a number");
    return x;
}

int to_int(const std::string& s, const std::string& where) {
    const double x = to_number(s, where);
    if (x != std::floor(x)) throw InputError(where, "'" + s + "' is not an integer");
    return static_cast<int>(x);
}

Row parse_row(const std::string& line, const std::string& where) {
    const std::vector<std::string> c = split(line);
    if (c.size() != 8)
        throw InputError(where, "expected 8 columns, found " + std::to_string(c.size()));
    Row r;
    r.feature = to_int(c[0], where);
    r.frame = to_int(c[1], where);
    if (r.feature < 0 || r.frame < 0) throw InputError(where, "negative feature or frame index");
    r.u = static_cast<float>(to_number(c[2], where));
    r.v = static_cast<float>(to_number(c[3], where));
    const bool any = !c[4].empty() || !c[5].empty() || !c[6].empty();
    if (any) {
        r.point = Eigen::Vector3f(static_cast<float>(to_number(c[4], where)),
                                  static_cast<float>(to_number(c[5], where)),
                                  static_cast<float>(to_number(c[6], where)));
        r.has_point = true;
    }
    r.label = to_int(c[7], where);
    if (r.label < -1) throw InputError(where, "label must be >= -1");
    return r;
}

}  // namespace

void write_tracks_csv(const std::filesystem::path& path, const FeatureTracks& tracks,
                      const std::vector<int>& labels) {
    std::ofstream os(path);
    if (!os) throw InputError(path.string(), "cannot write");
    os << "feature,frame,u,v,x,y,z,label\n";
    os.precision(7);
    for (int f = 0; f < tracks.num_features(); ++f) {
        const int label = static_cast<size_t>(f) < labels.size() ? labels[f] : -1;
        for (int t = 0; t < tracks.num_frames(); ++t) {
            const TrackObservation& o = tracks.at(f, t);
            if (!o.seen) continue;
            os << f << ',' << t << ',' << o.pixel.x() << ',' << o.pixel.y() << ',';
            if (o.has_point) {
                os << o.point.x() << ',' << o.point.y() << ',' << o.point.z();
            } else {
                os << ",,";
            }
            os << ',' << label << '\n';
        }
    }
    if (!os) throw InputError(path.string(), "write failed");
}

LabelledTracks read_tracks_csv(const std::filesystem::path& path, int num_frames) {
    std::ifstream is(path);
    if (!is) throw InputError(path.string(), "cannot open");
    std::string line;
    if (!std::getline(is, line) || line.rfind("feature,frame,u,v,x,y,z,label", 0) != 0)
        throw InputError(path.string(), "missing header 'feature,frame,u,v,x,y,z,label'");
    std::vector<Row> rows;
    int max_feature = -1, max_frame = -1;
    for (int n = 2; std::getline(is, line); ++n) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty()) continue;
        rows.push_back(parse_row(line, path.string() + ":" + std::to_string(n)));
        max_feature = std::max(max_feature, rows.back().feature);
        max_frame = std::max(max_frame, rows.back().frame);
    }
    const int frames = std::max(num_frames, max_frame + 1);
    LabelledTracks out{FeatureTracks(max_feature + 1, frames),
                       std::vector<int>(static_cast<size_t>(max_feature + 1), -1)};
    std::vector<bool> labelled(static_cast<size_t>(max_feature + 1), false);
    for (const Row& r : rows) {
        if (labelled[r.feature] && out.labels[r.feature] != r.label)
            throw InputError(path.string(),
                             "feature " + std::to_string(r.feature) + " has more than one label");
        labelled[r.feature] = true;
        out.labels[r.feature] = r.label;
        TrackObservation& o = out.tracks.at(r.feature, r.frame);
        o.seen = true;
        o.pixel = Eigen::Vector2f(r.u, r.v);
        o.has_point = r.has_point;
        o.point = r.point;
    }
    return out;
}

}  // namespace articulate::eval
