#include "proclod/camera.hpp"

#include <cmath>

namespace proclod {

vec3 Camera::forward() const {
    const vec3 d = look_at - position;
    const double len = glm::length(d);
    return len > 0.0 ? d / len : vec3(0.0, 0.0, -1.0);
}

double Camera::focal_px() const {
    const double half = std::tan(glm::radians(fov_y) * 0.5);
    return half > 0.0 ? static_cast<double>(height) / (2.0 * half) : 0.0;
}

}  // namespace proclod
