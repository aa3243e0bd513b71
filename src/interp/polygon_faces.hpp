// The planar faces of a shape seen in their own planes, and their edges in
// face-edge order: what setback, shapeL/U/O, offset and
// splitAndSetbackPerimeter work on (defined in ops_polygon.cpp).
#pragma once

#include "interp/interp.hpp"

#include "geometry/boolean2d.hpp"

#include <vector>

namespace proclod::interp {

/// A planar face seen in its own plane: origin, axes (ex along the first
/// edge, ey = n x ex) and the 2D polygon (outer counter-clockwise, holes
/// clockwise, as the face's loops are seen from its normal side).
struct FacePlane {
    vec3 o{0.0}, ex{1, 0, 0}, ey{0, 1, 0}, n{0, 0, 1};
    geometry::Polygon poly;
    std::size_t face = 0;  ///< index in the shape's faces
};

/// An edge of a face, in face-edge order (each face's outer loop, then its
/// holes): the order of setback's distance arrays and of comp(fe).
struct FaceEdge {
    std::size_t plane = 0;  ///< index in the FacePlane list
    vec2 a, b;              ///< in the plane
    vec3 a3, b3;            ///< in the scope frame
    vec3 out_scope;         ///< outward normal in the face plane, scope frame
};

/// The planar faces of the shape (degenerate faces are left out); `faces`
/// receives the shape's faces, which FacePlane::face indexes.
std::vector<FacePlane> face_planes(const Shape& s, PolyMesh& faces);
std::vector<FaceEdge> face_edges(const std::vector<FacePlane>& planes);
/// A 2D polygon of fp's plane as a face, with the texture coordinates of
/// `src` (the face it lies in).
Face lift(const FacePlane& fp, const geometry::Polygon& p, const Face& src);

}  // namespace proclod::interp
