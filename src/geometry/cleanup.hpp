// Mesh clean-up and reshaping of polygon soups: convex decomposition, vertex
// merging, collinear and duplicate removal, merging of coplanar neighbours,
// vertex reduction and axis rectification.
//
// Faces keep their texture coordinates where they stay in their plane (a
// piece, a merged face, a face whose corners were dropped: carry_uvs).
#pragma once

#include "proclod/geometry.hpp"

#include <vector>

namespace proclod::geometry {

/// Splits a planar face (holes allowed) into convex pieces without holes:
/// it is triangulated, then neighbouring pieces are merged across their
/// shared diagonal: first every diagonal longer than `max_diagonal` (those
/// cuts are not made, so a piece may stay concave), then, greedily, every
/// diagonal whose removal leaves a convex piece (Hertel and Mehlhorn, 1983:
/// at most four times the fewest pieces). A convex face comes back as it is.
std::vector<Face> convex_pieces(const Face& face, double max_diagonal);

/// Moves vertices closer than `dist` to one another (over all faces) onto one
/// position (the first of the cluster), then drops repeated vertices of a
/// loop; loops of fewer than three vertices are removed (a face whose outer
/// loop goes, goes).
void merge_vertices(PolyMesh& mesh, double dist);

/// Drops vertices where a loop goes straight on (turning by at most
/// `max_angle` radians).
void remove_collinear(PolyMesh& mesh, double max_angle);

/// Removes faces of area at most `max_area` and faces that repeat an earlier
/// face (the same vertices in the same cyclic order, within `dist`).
void remove_duplicate_faces(PolyMesh& mesh, double max_area, double dist);

/// Merges faces that lie in one plane (normals within `max_angle` radians,
/// planes within `dist`) and overlap or share an edge into one face (holes
/// where they enclose them). Faces with texture coordinates merge only with
/// faces whose coordinates follow the same affine map.
void merge_coplanar(PolyMesh& mesh, double max_angle, double dist);

/// Drops the vertices of each loop that change its shape least (the smallest
/// triangle with their neighbours, Visvalingam and Whyatt, 1993), `fraction`
/// (0..1) of them, keeping three per loop.
void reduce_vertices(PolyMesh& mesh, double fraction);

/// Makes edges parallel to the axes of the plane of two coordinate axes most
/// parallel to the mesh (by its area-weighted normal): an edge within
/// `max_angle` radians of an axis, seen in that plane, becomes parallel to it
/// (its ends meet at their mean coordinate across the other axis, vertices
/// at one position moving together); the third coordinate follows each
/// face's plane.
void rectify(PolyMesh& mesh, double max_angle);

}  // namespace proclod::geometry
