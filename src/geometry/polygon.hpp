// The geometry kernel: planar polygon utilities used by the operations.
//
// Stateless functions over plain data, safe to call from many threads.
#pragma once

#include "proclod/geometry.hpp"

#include <vector>

namespace proclod::geometry {

/// Twice the vector area of a loop (Newell's method, summed about the first
/// vertex, so far-from-origin loops keep their precision): it points along
/// the loop's normal and its length is twice the loop's area.
vec3 twice_area_vector(const std::vector<vec3>& loop);
/// Newell normal of a loop (unit length; zero vector for degenerate loops).
vec3 normal(const std::vector<vec3>& loop);
/// Area of a face (outer minus holes), >= 0.
double area(const Face& face);
/// Signed area of a 2D loop (> 0 when counter-clockwise), summed about the
/// first vertex like twice_area_vector.
double signed_area(const std::vector<vec2>& loop);

/// The loop run the other way round: (vn-1, ..., v1, v0).
std::vector<vec3> reversed(const std::vector<vec3>& loop);
/// Turns a face over: its normal flips. The outer loop and every hole are
/// reversed alike, in the order of `reversed`, so the outer stays
/// counter-clockwise and the holes clockwise seen from the new normal side.
/// Every operation that turns faces over (reverseNormals, mirror, the caps
/// of clip_slab) uses it: the first vertex is observable in CGA (comp(f)
/// takes a face's scope x from its first edge). extrude's bottom is the one
/// exception, documented there: it keeps the base's first vertex.
void flip(Face& face);
/// Turns every face of the mesh over (a closed mesh turns inside out).
void flip(PolyMesh& mesh);

/// Removes consecutive duplicate vertices (within eps) and collinear
/// vertices; returns false if fewer than 3 vertices remain.
bool clean_loop(std::vector<vec3>& loop, double eps = 1e-9);

/// Triangulates a planar face with holes (ear clipping with hole bridging).
/// Appends to `out` indices into `verts_out` (which receives the face's
/// vertices). Output triangles are counter-clockwise seen from the face's
/// normal side. Degenerate faces produce no triangles.
void triangulate(const Face& face, std::vector<vec3>& verts_out, std::vector<std::uint32_t>& out);

/// Clips a polyhedral mesh to the slab lo <= p[axis] <= hi (axis 0,1,2).
/// Faces are cut; when `cap` is true, the openings the cut leaves in a closed
/// mesh are closed with planar faces on the cutting planes (with holes where
/// the section has them). Faces lying in a cutting plane are kept on one side
/// only (the side of lower coordinate gets faces at hi, the upper gets faces at lo).
PolyMesh clip_slab(const PolyMesh& mesh, int axis, double lo, double hi, bool cap);

/// Extrudes each face by `dir * distance` (dir unit): returns the closed
/// prism: bottom (the original reversed from its first vertex: v0, vn-1,
/// ..., v1, holes alike), side quads (one per edge, in loop order,
/// first edge first, x along the edge and up along dir), then the top.
PolyMesh extrude(const PolyMesh& mesh, const vec3& dir, double distance);
/// Vertices of every face's outer loop and holes.
std::uint64_t vertex_count(const PolyMesh& mesh);

/// Insets a 2D polygon (with holes) by `d` (> 0 shrinks, < 0 grows) using
/// mitred joins. Returns the resulting polygons (may be several or none).
std::vector<std::vector<std::vector<vec2>>> offset(const std::vector<std::vector<vec2>>& loops, double d);

}  // namespace proclod::geometry
