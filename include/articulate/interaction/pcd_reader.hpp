#pragma once
// Organized PCD files such as the mOSD tabletop scenes (fields "label x y z rgba",
// binary_compressed, NaN = no depth). PCL does the decoding; the checks that give a clear
// error (truncation, missing fields, no valid point) are done here first.
#include <filesystem>

#include "articulate/interaction/organized_cloud.hpp"

namespace articulate::interaction {

/// Reads a PCD with float x, y, z and optional "label" (unsigned) and "rgb"/"rgba" fields.
/// Organized clouds keep their image layout; an unorganized one (height 1) becomes a 1-row
/// cloud, whose pixels are then found by projecting with the camera's intrinsics. Throws
/// InputError naming the file when it is missing, not a PCD, truncated, lacks x/y/z, or has
/// no valid point.
OrganizedCloud read_organized_pcd(const std::filesystem::path& path);

}  // namespace articulate::interaction
