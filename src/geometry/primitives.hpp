// Closed and flat primitive meshes with texture coordinates in UV set 0:
// box, cylinder, cone, UV sphere, disk and quad, each in the unit box
// [0,1]^3 (flat ones in the y = 0 plane, facing +y).
//
// Texture layout (every face seen from outside, u to the right, v up):
//  - a box face takes the whole [0,1]^2; on the sides "up" is +y, on the top
//    -z (the back), on the bottom +z;
//  - round sides wrap u once around, starting at +z (the front) and
//    turning counter-clockwise seen from above (towards +x), v = 0 at the
//    bottom and 1 at the top; a pole or apex takes the middle u of its
//    sector;
//  - caps, disks and the quad are mapped flat, as the box's top and bottom.
#pragma once

#include "proclod/geometry.hpp"

namespace proclod::geometry {

/// Six quads: front (+z), back (-z), right (+x), left (-x), top (+y),
/// bottom (-y), each outer loop starting at the face's lower left corner.
PolyMesh box_mesh();
/// `sides` quads around (at least 3), the bottom cap first, then the top
/// cap, then the sides in order of u.
PolyMesh cylinder_mesh(int sides);
/// The bottom cap, then `sides` triangles meeting at the apex (0.5, 1, 0.5).
PolyMesh cone_mesh(int sides);
/// A UV sphere of `sides` sectors around (at least 3) and `rings` bands from
/// the bottom pole to the top (at least 2): triangles at the poles, quads
/// between, band by band from the bottom, each band in order of u.
PolyMesh sphere_mesh(int sides, int rings);
/// One `sides`-gon in y = 0 facing +y, its first vertex at +z.
PolyMesh disk_mesh(int sides);
/// One quad in y = 0 facing +y: (0,0,1), (1,0,1), (1,0,0), (0,0,0).
PolyMesh quad_mesh();

}  // namespace proclod::geometry
