#pragma once
// Articulated objects from URDF files (e.g. the PartNet-Mobility models): links, joints and
// their OBJ / box / cylinder visuals. Axes that are not unit length are normalised and
// `continuous` joints become revolute joints without limits.
#include <filesystem>

#include "articulate/sim/articulated_object.hpp"

namespace articulate::sim {

/// Throws InputError naming the file and the problem: unreadable or malformed XML, a missing
/// mesh file, an unknown or unsupported joint type (floating, planar), a zero axis.
/// `scale` multiplies every length (mesh vertices, joint origins, prismatic limits).
ArticulatedObject load_urdf(const std::filesystem::path& file, double scale = 1.0);

}  // namespace articulate::sim
