#pragma once
#include <filesystem>

#include <nlohmann/json.hpp>

#include "articulate/core/camera.hpp"

namespace articulate::io {

/// camera.json: {"width","height","fx","fy","cx","cy","depth_scale"}; depth_scale defaults to 0.001.
PinholeCamera camera_from_json(const nlohmann::json& j, const std::string& source = "");
nlohmann::json camera_to_json(const PinholeCamera& camera);
PinholeCamera read_camera_json(const std::filesystem::path& path);

}  // namespace articulate::io
