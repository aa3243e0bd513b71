// Euler rotations and the smallest rectangle of the geometry kernel (geometry/rotation.hpp).
#include "geometry/rotation.hpp"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

using namespace proclod;

namespace {

void expect_near(const mat3& a, const mat3& b, double eps = 1e-12) {
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) EXPECT_NEAR(a[c][r], b[c][r], eps) << "column " << c << " row " << r;
}

// CGA's Euler angles (the reference's "CGA Euler Angles" page): R = Rz * Ry *
// Rx, i.e. about the fixed x axis first, and R(row 2, col 0) = -sin(beta).
TEST(EulerRotation, IsRzRyRxAboutTheFixedAxes) {
    const mat3 r = geometry::euler_rotation(vec3(90, 0, 0));
    EXPECT_NEAR((r * vec3(0, 1, 0)).z, 1.0, 1e-12);  // x by 90: y goes to z
    const vec3 a(30, -45, 120);
    const mat4 expected = glm::rotate(mat4(1.0), glm::radians(a.z), vec3(0, 0, 1)) *
                          glm::rotate(mat4(1.0), glm::radians(a.y), vec3(0, 1, 0)) *
                          glm::rotate(mat4(1.0), glm::radians(a.x), vec3(1, 0, 0));
    expect_near(geometry::euler_rotation(a), mat3(expected));
    EXPECT_NEAR(geometry::euler_rotation(a)[0][2], -std::sin(glm::radians(a.y)), 1e-12);
    EXPECT_EQ(geometry::euler_rotation(vec3(0.0)), mat3(1.0));
    // x then y about the fixed axes: the x axis turned by y = 90 goes to -z,
    // whatever x turned before.
    const mat3 xy = geometry::euler_rotation(vec3(90, 90, 0));
    EXPECT_NEAR((xy * vec3(1, 0, 0)).z, -1.0, 1e-12);
    EXPECT_NEAR((xy * vec3(0, 1, 0)).x, 1.0, 1e-12);  // y -> z by x, z -> x by y
}

TEST(EulerRotation, AnglesRoundTrip) {
    for (const vec3& a : {vec3(10, 20, 30), vec3(-10, 70, 0), vec3(0, -89, 170), vec3(179, 5, -179), vec3(0, 0, 0)}) {
        const vec3 back = geometry::euler_angles(geometry::euler_rotation(a));
        EXPECT_NEAR(back.x, a.x, 1e-9);
        EXPECT_NEAR(back.y, a.y, 1e-9);
        EXPECT_NEAR(back.z, a.z, 1e-9);
    }
    // Outside the canonical range the rotation is the same, the angles differ.
    const vec3 big = geometry::euler_angles(geometry::euler_rotation(vec3(0, 200, 0)));
    EXPECT_NEAR(big.x, 180.0, 1e-9);
    EXPECT_NEAR(big.y, -20.0, 1e-9);
    EXPECT_NEAR(big.z, 180.0, 1e-9);
    // Gimbal lock: beta = +-90, gamma 0, the rotation kept.
    for (const vec3& a : {vec3(30, 90, 0), vec3(10, 90, 40), vec3(-20, -90, 15)}) {
        const mat3 r = geometry::euler_rotation(a);
        const vec3 back = geometry::euler_angles(r);
        EXPECT_NEAR(std::fabs(back.y), 90.0, 1e-6);
        EXPECT_EQ(back.z, 0.0);
        expect_near(geometry::euler_rotation(back), r, 1e-9);
    }
}

TEST(MinAreaRectangle, FindsTheTurnedRectangleAlongItsLongerSide) {
    // A 4 x 2 rectangle turned by 30 degrees, with a point inside.
    const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
    auto turn = [&](double x, double y) { return vec2(c * x - s * y + 5, s * x + c * y - 1); };
    const std::vector<vec2> pts = {turn(0, 0), turn(4, 0), turn(4, 2), turn(0, 2), turn(1, 1)};
    const geometry::OrientedRect r = geometry::min_area_rectangle(pts);
    EXPECT_NEAR(std::fabs(r.axis.x), c, 1e-9);
    EXPECT_NEAR(std::fabs(r.axis.y), s, 1e-9);
    EXPECT_NEAR(r.max.x - r.min.x, 4.0, 1e-9);
    EXPECT_NEAR(r.max.y - r.min.y, 2.0, 1e-9);
    // Tall rectangle: the axis is along its longer side (y).
    const geometry::OrientedRect t = geometry::min_area_rectangle({{0, 0}, {1, 0}, {1, 3}, {0, 3}});
    EXPECT_NEAR(std::fabs(t.axis.y), 1.0, 1e-12);
    EXPECT_NEAR(t.max.x - t.min.x, 3.0, 1e-12);
    EXPECT_NEAR(t.max.y - t.min.y, 1.0, 1e-12);
    // Every point lies in the rectangle.
    for (const vec2& p : std::vector<vec2>{{0, 0}, {1, 0}, {1, 3}, {0, 3}}) {
        const vec2 q(glm::dot(p, t.axis), glm::dot(p, vec2(-t.axis.y, t.axis.x)));
        EXPECT_GE(q.x, t.min.x - 1e-12);
        EXPECT_LE(q.x, t.max.x + 1e-12);
        EXPECT_GE(q.y, t.min.y - 1e-12);
        EXPECT_LE(q.y, t.max.y + 1e-12);
    }
    EXPECT_EQ(geometry::convex_hull({{0, 0}, {2, 0}, {1, 1}, {2, 2}, {0, 2}, {1, 0}}).size(), 4u);
}

}  // namespace
