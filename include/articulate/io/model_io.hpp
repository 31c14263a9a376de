#pragma once
// model.json / ground_truth.json (one schema), model.urdf and joint_states.csv (docs/formats.md).
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "articulate/core/kinematic_model.hpp"

namespace articulate::io {

nlohmann::json model_to_json(const KinematicModel& model);
/// Throws InputError(source, problem) on missing keys, wrong types or non-rigid poses.
KinematicModel model_from_json(const nlohmann::json& j, const std::string& source = "");

void write_model_json(const std::filesystem::path& path, const KinematicModel& model);
KinematicModel read_model_json(const std::filesystem::path& path);

/// A URDF with one link per body and one joint per model joint, in the model's frame 0
/// (the root link is the body with no parent; disconnected joints become "floating").
std::string model_to_urdf(const KinematicModel& model, const std::string& robot_name = "articulated_object");
void write_model_urdf(const std::filesystem::path& path, const KinematicModel& model,
                      const std::string& robot_name = "articulated_object");

/// frame,timestamp_s,joint_<parent>_<child>... one row per frame, values as in model.json
/// ([rad] or [m]); empty where a value is unknown. Joint names match the URDF.
void write_joint_states_csv(const std::filesystem::path& path, const KinematicModel& model,
                            const std::vector<double>& timestamps = {});

/// Parses and validates a JSON file; InputError names the file and the parse position.
nlohmann::json read_json_file(const std::filesystem::path& path);
/// Writes through a temporary file and a rename, so readers never see half a file.
void write_text_file_atomic(const std::filesystem::path& path, const std::string& text);

}  // namespace articulate::io
