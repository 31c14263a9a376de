// `articulate push-points`: push-point proposals for a cluttered table (Bersch et al. 2012)
// on a PCD point cloud or the first frame of an RGB-D recording.
#include <filesystem>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "articulate/core/error.hpp"
#include "articulate/interaction/pcd_reader.hpp"
#include "articulate/interaction/push_proposals.hpp"
#include "articulate/io/camera_io.hpp"
#include "articulate/io/frame_source.hpp"
#include "articulate/io/model_io.hpp"
#include "commands/commands.hpp"

namespace articulate::cli {

namespace {

namespace fs = std::filesystem;
using namespace articulate::interaction;

struct Input {
    OrganizedCloud cloud;
    PinholeCamera camera;
    cv::Mat image;  ///< colour image the pixels refer to (may be empty)
};

Input load_input(const PushPointsOptions& o) {
    Input in;
    const fs::path path = o.input;
    if (path.extension() == ".pcd") {
        in.cloud = read_organized_pcd(path);
        // mOSD / Kinect defaults unless a camera.json is given.
        if (!o.camera.empty()) in.camera = io::read_camera_json(o.camera);
        if (in.cloud.height > 1 &&
            (in.cloud.width != in.camera.width || in.cloud.height != in.camera.height))
            throw InputError(o.input, "cloud is " + std::to_string(in.cloud.width) + "x" +
                                          std::to_string(in.cloud.height) +
                                          " but the camera is " + std::to_string(in.camera.width) +
                                          "x" + std::to_string(in.camera.height) +
                                          " (give --camera)");
        if (in.cloud.height > 1) in.image = in.cloud.rgb;
        return in;
    }
    auto source = io::open_frame_source(path);
    if (!source->has_depth()) throw InputError(o.input, "no depth: push proposals need RGB-D");
    in.camera = o.camera.empty() ? source->camera() : io::read_camera_json(o.camera);
    std::optional<RgbdFrame> frame = source->next();
    if (!frame) throw InputError(o.input, "no frame");
    if (frame->depth.cols != in.camera.width || frame->depth.rows != in.camera.height)
        throw InputError(o.input, "depth image size does not match the camera");
    in.cloud = cloud_from_depth(frame->depth, in.camera, frame->rgb);
    if (in.cloud.num_valid_points() == 0) throw InputError(o.input, "no valid depth in the first frame");
    in.image = frame->rgb;
    return in;
}

nlohmann::json to_json(const PushProposalResult& r) {
    nlohmann::json j;
    const TablePlane& plane = r.top_view.plane;
    j["table"] = {{"normal", {plane.normal.x(), plane.normal.y(), plane.normal.z()}}, {"d", plane.d}};
    j["proposals"] = nlohmann::json::array();
    for (const PushProposal& p : r.proposals)
        j["proposals"].push_back({{"pixel", {p.pixel.x(), p.pixel.y()}},
                                  {"point", {p.point.x(), p.point.y(), p.point.z()}},
                                  {"direction", {p.direction.x(), p.direction.y(), p.direction.z()}},
                                  {"score", p.score},
                                  {"concave", p.concave}});
    return j;
}

/// The input image (or the projected cloud) with each proposal as an arrow along its push,
/// numbered by rank.
cv::Mat draw(const Input& in, const PushProposalResult& r) {
    cv::Mat img;
    if (!in.image.empty()) {
        img = in.image.clone();
    } else {
        img = cv::Mat::zeros(in.camera.height, in.camera.width, CV_8UC3);
        for (int i = 0; i < static_cast<int>(in.cloud.points.size()); ++i) {
            if (!in.cloud.is_valid_point(i)) continue;
            const auto px = in.camera.project(in.cloud.points[static_cast<size_t>(i)].cast<double>());
            if (!px || !in.camera.in_image(*px)) continue;
            const cv::Vec3b c = in.cloud.rgb.empty() ? cv::Vec3b(160, 160, 160)
                                                     : in.cloud.rgb.at<cv::Vec3b>(0, i);
            img.at<cv::Vec3b>(static_cast<int>(std::lround(px->y())), static_cast<int>(std::lround(px->x()))) = c;
        }
    }
    for (size_t k = 0; k < r.proposals.size(); ++k) {
        const PushProposal& p = r.proposals[k];
        const auto tip = in.camera.project(p.point + 0.05 * p.direction);
        const auto tail = in.camera.project(p.point - 0.03 * p.direction);
        if (!tip || !tail) continue;
        const cv::Scalar colour = p.concave ? cv::Scalar(0, 0, 255) : cv::Scalar(255, 128, 0);
        cv::arrowedLine(img, cv::Point2d(tail->x(), tail->y()), cv::Point2d(tip->x(), tip->y()),
                        colour, 2, cv::LINE_AA, 0, 0.3);
        cv::circle(img, cv::Point2d(p.pixel.x(), p.pixel.y()), 4, colour, -1, cv::LINE_AA);
        cv::putText(img, std::to_string(k + 1), cv::Point2d(p.pixel.x() + 6, p.pixel.y() - 6),
                    cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    }
    return img;
}

/// The virtual top view: object groups in grey, contours in green, proposals as arrows.
cv::Mat draw_top_view(const PushProposalResult& r) {
    const TopView& v = r.top_view;
    cv::Mat img;
    cv::Mat grey;
    v.mask.convertTo(grey, CV_8U, 0.5);
    cv::cvtColor(grey, img, cv::COLOR_GRAY2BGR);
    for (const ObjectGroup& g : v.groups)
        cv::polylines(img, g.contour, true, cv::Scalar(0, 200, 0), 1);
    for (const PushProposal& p : r.proposals) {
        const Eigen::Vector2d a = p.top_view_pixel;
        const Eigen::Vector2d b = v.to_top_view(p.point + 0.04 * p.direction) -
                                  v.to_top_view(p.point) + a;
        cv::arrowedLine(img, cv::Point2d(a.x(), a.y()), cv::Point2d(b.x(), b.y()),
                        p.concave ? cv::Scalar(0, 0, 255) : cv::Scalar(255, 128, 0), 1,
                        cv::LINE_AA, 0, 0.3);
    }
    return img;
}

void write_image(const std::string& path, const cv::Mat& img) {
    if (!cv::imwrite(path, img)) throw std::runtime_error(path + ": could not write the image");
}

}  // namespace

int run_push_points(const PushPointsOptions& o) {
    if (o.method != "corners" && o.method != "random")
        throw InputError("", "--method must be corners or random, not '" + o.method + "'");
    PushProposalConfig config;
    config.max_proposals = o.max_proposals;
    std::string why;
    if (!config.is_valid(&why)) throw InputError("", why);

    const Input in = load_input(o);
    const TablePlane plane = fit_table_plane(in.cloud, config.plane);
    if (!plane.ok) throw InputError(o.input, "no table plane found: " + plane.message);
    const TopView view = make_top_view(in.cloud, plane, config.top_view);
    const PushProposalResult r =
        o.method == "corners"
            ? propose_pushes(view, in.camera, config)
            : propose_random_pushes(view, in.camera, config, o.max_proposals, o.seed);
    if (!r.ok) throw std::runtime_error(r.message);

    const std::string text = to_json(r).dump(2) + "\n";
    if (o.json_out.empty()) std::cout << text;
    else io::write_text_file_atomic(o.json_out, text);
    if (!o.image_out.empty()) write_image(o.image_out, draw(in, r));
    if (!o.top_view_out.empty()) write_image(o.top_view_out, draw_top_view(r));
    std::cerr << "push-points: " << r.message << "; table normal (" << plane.normal.transpose()
              << "), d = " << plane.d << " m\n";
    return 0;
}

}  // namespace articulate::cli
