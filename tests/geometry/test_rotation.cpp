// Euler rotations of the geometry kernel (geometry/rotation.hpp).
#include "geometry/rotation.hpp"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

using namespace proclod;

namespace {

TEST(EulerRotation, RotatesAboutXThenTheTurnedYThenZ) {
    const mat3 r = geometry::euler_rotation(vec3(90, 0, 0));
    const vec3 y = r * vec3(0, 1, 0);  // x by 90: y goes to z
    EXPECT_NEAR(y.z, 1.0, 1e-12);
    const vec3 a(30, -45, 120);
    mat4 expected = glm::rotate(mat4(1.0), glm::radians(a.x), vec3(1, 0, 0)) *
                    glm::rotate(mat4(1.0), glm::radians(a.y), vec3(0, 1, 0)) *
                    glm::rotate(mat4(1.0), glm::radians(a.z), vec3(0, 0, 1));
    EXPECT_EQ(geometry::euler_rotation(a), mat3(expected));
    EXPECT_EQ(geometry::euler_rotation(vec3(0.0)), mat3(1.0));
}

}  // namespace
