// Rotations of shape frames.
#include "geometry/rotation.hpp"

#include <glm/gtc/matrix_transform.hpp>

namespace proclod::geometry {

mat3 euler_rotation(const vec3& degrees) {
    mat4 r = glm::rotate(mat4(1.0), glm::radians(degrees.x), vec3(1, 0, 0));
    r = r * glm::rotate(mat4(1.0), glm::radians(degrees.y), vec3(0, 1, 0));
    r = r * glm::rotate(mat4(1.0), glm::radians(degrees.z), vec3(0, 0, 1));
    return mat3(r);
}

}  // namespace proclod::geometry
