// Rotations of shape frames.
#pragma once

#include "proclod/geometry.hpp"

namespace proclod::geometry {

/// The rotation by Euler angles in degrees as CGA's r() and rotate() take
/// them: about x by degrees.x, then about the rotated y by degrees.y, then
/// about the twice rotated z by degrees.z (Rx * Ry * Rz).
mat3 euler_rotation(const vec3& degrees);

}  // namespace proclod::geometry
