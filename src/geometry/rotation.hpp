// Rotations of shape frames, and the smallest rectangle around points.
#pragma once

#include "proclod/geometry.hpp"

#include <vector>

namespace proclod::geometry {

/// The rotation by Euler angles in degrees, turning about the fixed x axis by
/// degrees.x first, then about the fixed y axis by degrees.y, then about the
/// fixed z axis by degrees.z: R = Rz * Ry * Rx (column vectors), so that
/// R[col 0][row 2] = -sin(degrees.y). These are the angles of CGA's r(),
/// rotate(), scope.r, pivot.o and initialShape.origin.o.
mat3 euler_rotation(const vec3& degrees);

/// The Euler angles (degrees) of a rotation as euler_rotation takes them:
/// euler_rotation(euler_angles(r)) == r for every rotation r. The y angle is
/// in [-90, 90] and x and z in (-180, 180]; at y = +-90 (gimbal lock) z is 0.
/// Angles within 1e-9 degrees of zero are zero.
vec3 euler_angles(const mat3& r);

/// The smallest-area rectangle around 2D points: its edges are along `axis`
/// (unit) and its perpendicular (-axis.y, axis.x), and it spans [min, max] in
/// those coordinates (`min.x` along axis). `axis` is along the rectangle's
/// longer side (the first of equal ones). Fewer than two distinct points give
/// axis (1, 0) and the points' bounds.
struct OrientedRect {
    vec2 axis{1.0, 0.0};
    vec2 min{0.0}, max{0.0};
};
OrientedRect min_area_rectangle(const std::vector<vec2>& points);

/// The convex hull of 2D points, counter-clockwise, without collinear points.
std::vector<vec2> convex_hull(std::vector<vec2> points);

}  // namespace proclod::geometry
