// The camera a LoD frame is seen from (and the renderer draws with).
#pragma once

#include "proclod/geometry.hpp"

namespace proclod {

/// A pinhole camera. y is up, units are metres, fov_y in degrees.
struct Camera {
    vec3 position{0.0, 1.7, 10.0};
    vec3 look_at{0.0, 0.0, 0.0};
    vec3 up{0.0, 1.0, 0.0};
    double fov_y = 60.0;
    int width = 1920;
    int height = 1080;
    double near_plane = 0.1;
    double far_plane = 100000.0;

    /// Unit viewing direction (look_at - position).
    vec3 forward() const;
    /// Pixels per unit of tan(angle) vertically: height / (2 tan(fov_y / 2)).
    double focal_px() const;
};

}  // namespace proclod
