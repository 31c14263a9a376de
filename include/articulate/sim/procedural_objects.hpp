#pragma once
// Built-in articulated objects made of cuboids and cylinders, with joints whose axes and
// ranges are known exactly. World convention: z up, the object stands on z = 0 and its front
// faces -y (towards the default camera).
#include <string>
#include <vector>

#include "articulate/sim/articulated_object.hpp"

namespace articulate::sim {

/// box (lid), drawer_cabinet (two drawers), door (panel in a frame), laptop (base + lid),
/// book (two panels folding like a book), truck (body + two wheel axles), shelf (on four wheels).
std::vector<std::string> procedural_object_names();

/// Throws InputError when `kind` is not one of procedural_object_names().
ArticulatedObject make_procedural_object(const std::string& kind);

}  // namespace articulate::sim
