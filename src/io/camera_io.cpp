#include "articulate/io/camera_io.hpp"

#include "articulate/core/error.hpp"
#include "articulate/io/model_io.hpp"

namespace articulate::io {

namespace {
double number(const nlohmann::json& j, const char* key, const std::string& source,
              std::optional<double> fallback = std::nullopt) {
    if (!j.contains(key)) {
        if (fallback) return *fallback;
        throw InputError(source, std::string("missing key \"") + key + "\"");
    }
    if (!j[key].is_number()) throw InputError(source, std::string("\"") + key + "\" must be a number");
    return j[key].get<double>();
}
}  // namespace

PinholeCamera camera_from_json(const nlohmann::json& j, const std::string& source) {
    if (!j.is_object()) throw InputError(source, "camera must be a JSON object");
    PinholeCamera c;
    const double w = number(j, "width", source), h = number(j, "height", source);
    if (w != static_cast<int>(w) || h != static_cast<int>(h))
        throw InputError(source, "width and height must be integers");
    c.width = static_cast<int>(w);
    c.height = static_cast<int>(h);
    c.fx = number(j, "fx", source);
    c.fy = number(j, "fy", source);
    c.cx = number(j, "cx", source);
    c.cy = number(j, "cy", source);
    c.depth_scale = number(j, "depth_scale", source, 0.001);
    std::string why;
    if (!c.is_valid(&why)) throw InputError(source, why);
    return c;
}

nlohmann::json camera_to_json(const PinholeCamera& c) {
    return {{"width", c.width}, {"height", c.height}, {"fx", c.fx}, {"fy", c.fy},
            {"cx", c.cx},       {"cy", c.cy},         {"depth_scale", c.depth_scale}};
}

PinholeCamera read_camera_json(const std::filesystem::path& path) {
    return camera_from_json(read_json_file(path), path.string());
}

}  // namespace articulate::io
