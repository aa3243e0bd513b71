// Texture coordinates on planar faces: the sets a Face carries (Face::uvs),
// and how they follow a face that an operation cuts, insets or reshapes.
//
// Coordinates made by a planar projection are an affine function of the
// position on a face, so a piece of a face (a split, a setback, an inset,
// a component) gets its coordinates from the face it lies in by that
// function: carry_uvs fits it to the source face's vertices (least squares,
// exact for projected coordinates) and evaluates it at the new vertices.
#pragma once

#include "proclod/geometry.hpp"

#include <optional>
#include <vector>

namespace proclod::geometry {

/// Number of vertices of a face: the outer loop's and every hole's.
std::size_t vertex_count(const Face& face);
/// Whether the face has coordinates in set `set` (0 <= set < kUVSets).
bool has_uv_set(const Face& face, int set);
/// Whether the face has coordinates in any set.
bool has_uvs(const Face& face);

/// An affine map from 3D positions to texture coordinates:
/// uv = (dot(u, p) + u0, dot(v, p) + v0).
struct AffineUV {
    vec3 u{0.0};
    double u0 = 0.0;
    vec3 v{0.0};
    double v0 = 0.0;

    vec2 operator()(const vec3& p) const { return {glm::dot(u, p) + u0, glm::dot(v, p) + v0}; }
};

/// The affine map, in the face's plane, that best fits set `set` of the
/// face's coordinates (positions off the plane are projected onto it). For a
/// face whose vertices do not span a plane, the map is constant (the mean
/// coordinate). Empty when the face has no coordinates in that set.
std::optional<AffineUV> fit_affine_uv(const Face& face, int set);

/// Gives `to`, a face lying in the plane of `from` (a piece of it, or a
/// reshaped copy), the texture coordinates of every set `from` has, from
/// the affine fit of that set; sets `from` lacks are removed from `to`.
void carry_uvs(const Face& from, Face& to);
/// The same for each face of `pieces`.
void carry_uvs(const Face& from, std::vector<Face>& pieces);

/// Writes set `set` of `face` from `map` at each of its vertices (the
/// other sets are left alone).
void set_uvs(Face& face, int set, const AffineUV& map);
/// Removes set `set` from the face (uvs shrinks when no set is left).
void delete_uvs(Face& face, int set);

/// The distance on the face that one unit of u and one unit of v of set
/// `set` span (the lengths of dp/du and dp/dv of its affine fit); 0 for a
/// coordinate that does not vary on the face, or when it has no such set.
vec2 length_per_uv(const Face& face, int set);

/// length_per_uv over the faces that have set `set`, their mean weighted by
/// area (0 where no face has the set or its coordinate varies on none).
vec2 mean_length_per_uv(const PolyMesh& mesh, int set);

/// The least and greatest coordinates of set `set` over the faces that have
/// it; false when none has.
bool uv_bounds(const PolyMesh& mesh, int set, vec2& lo, vec2& hi);

/// The parts of the faces whose coordinate `dir` (0: u, 1: v) of set `set`
/// lies in [lo, hi], cut along the lines where it is lo and hi (holes and
/// concave faces as clip_slab cuts them), with every set carried. Faces
/// without the set, or whose coordinates do not span the face, make nothing.
PolyMesh clip_uv_band(const PolyMesh& mesh, int set, int dir, double lo, double hi);

}  // namespace proclod::geometry
