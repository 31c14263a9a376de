#pragma once
// A pinhole camera for tests: width x height pixels, focal length f [px] in both axes, the
// principal point at the image centre (pixel centres at integers, so (w - 1) / 2).
#include "articulate/core/camera.hpp"

namespace articulate::test {

inline PinholeCamera centred_camera(int width, int height, double f) {
    PinholeCamera c;
    c.width = width;
    c.height = height;
    c.fx = c.fy = f;
    c.cx = (width - 1) / 2.0;
    c.cy = (height - 1) / 2.0;
    return c;
}

}  // namespace articulate::test
