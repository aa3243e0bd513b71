// Extrusion of polygon meshes into solids: along each face's normal, along
// averaged vertex normals, or along one direction (optionally to a flat
// plane), and the pyramid over a polygon (taper).
//
// Stateless functions over plain data, safe to call from many threads.
#pragma once

#include "proclod/geometry.hpp"

#include <cstdint>
#include <vector>

namespace proclod::geometry {

/// Where each vertex of the base moves.
enum class ExtrudeAlong : std::uint8_t {
    FaceNormals,    ///< every face along its own unit normal
    VertexNormals,  ///< every vertex along the normalized mean of the unit normals of the faces
                    ///< that share its position (faces stay connected)
    Direction,      ///< every vertex along one direction
};

struct ExtrudeParams {
    ExtrudeAlong along = ExtrudeAlong::FaceNormals;
    vec3 direction{0.0, 1.0, 0.0};  ///< unit; for ExtrudeAlong::Direction
    double distance = 0.0;
    /// With ExtrudeAlong::Direction: every vertex moves to one plane across
    /// `direction` instead: for distance >= 0 at the lowest vertex (along
    /// `direction`) + distance, but at least at the highest vertex; for a
    /// negative distance at the highest vertex + distance, but at most at the
    /// lowest vertex.
    bool flat = false;
};

/// What a face of an extrusion is.
enum class ExtrudedPart : std::uint8_t { Bottom, SideOuter, SideInner, Top };

struct Extruded {
    PolyMesh mesh;
    std::vector<ExtrudedPart> parts;  ///< one per face of mesh
};

/// Extrudes every valid face of `mesh` (>= 3 vertices, finite, non-zero
/// area). Per face, in order: the bottom (the face turned over from its first
/// vertex: v0, vn-1, ..., v1, holes alike), one side quad per edge of the
/// outer loop then of each hole ([a, b, b', a'] for edge a-b, so its first
/// edge lies on the base and its second rises; a triangle where a vertex does
/// not move), and the top (the moved face, same vertex order). A face whose
/// vertices move against its normal makes the solid inside out, so all its
/// faces are turned over (the bottom is then the face itself, the top reversed
/// from its first vertex). Side quads that two faces make back to back on a
/// shared edge (coplanar neighbours along their normals, any neighbours along
/// one direction or vertex normals) are left out: the solid has no internal
/// faces there. Bottom and top keep the base's texture coordinates vertex by
/// vertex; the sides have none.
Extruded extrude_mesh(const PolyMesh& mesh, const ExtrudeParams& params);

/// The unit normal of the position of vertex `vertex` of face `face`'s outer
/// loop, as ExtrudeAlong::VertexNormals moves it (zero if the face is
/// degenerate).
vec3 vertex_normal(const PolyMesh& mesh, std::size_t face, std::size_t vertex);

/// What a face of a taper is.
enum class TaperedPart : std::uint8_t { Bottom, Side };

struct Tapered {
    PolyMesh mesh;
    std::vector<TaperedPart> parts;
};

/// The pyramid over the outer loop of `face`: its apex `height` along the
/// face's normal above the loop's area centroid. The bottom (the loop turned
/// over from its first vertex, uvs kept), then one triangle [a, b, apex] per
/// edge. A negative height points the apex below and turns every face over.
/// Holes are not part of a pyramid and are dropped. Empty for a degenerate face.
Tapered taper_face(const Face& face, double height);

/// The area centroid of a planar loop (its vertex mean for a degenerate one).
vec3 loop_centroid(const std::vector<vec3>& loop);

}  // namespace proclod::geometry
