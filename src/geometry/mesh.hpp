// Triangle mesh utilities shared by the asset readers, the writers and the
// simplifier: unit vectors, vertex normals, content hashes.
#pragma once

#include "core/hash.hpp"
#include "proclod/geometry.hpp"

#include <array>
#include <cstdint>
#include <span>
#include <unordered_map>
#include <utility>
#include <vector>

namespace proclod::geometry {

/// `v` scaled to unit length, or `fallback` when it has no direction (zero,
/// NaN or infinite length).
glm::vec3 unit_or(glm::vec3 v, glm::vec3 fallback);

/// Area-weighted vertex normals: each triangle of `indices` (three per
/// triangle; a trailing partial triangle is ignored) adds its unnormalized
/// cross product, whose length is twice its area, to its three vertices; the
/// sums are then made unit length, +y for a vertex with no direction. `out`
/// gets one normal per position. Precondition: every index < positions.size().
void vertex_normals(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices,
                    std::vector<glm::vec3>& out);
/// Sets `m.normals` to the vertex normals of its triangles.
void compute_normals(TriMesh& m);

/// FNV-1a over the mesh's positions, normals, uvs and indices (as bytes, one
/// after the other), continuing from `h`: the content key of an asset mesh.
std::uint64_t content_hash(const TriMesh& m, std::uint64_t h = kFnv1a64Basis);

/// Welds the vertices of a polygon mesh: positions closer than a tolerance
/// (1e-7 of the extent of the mesh's outer loops, at least 1e-7) get one id,
/// numbered from 0 in the order they are first seen. Used where faces must
/// know which edges and vertices they share.
class VertexWelder {
public:
    explicit VertexWelder(const PolyMesh& mesh);
    /// The id of `p`, and whether this call saw it first.
    std::pair<int, bool> id(const vec3& p);

private:
    struct KeyHash {
        std::size_t operator()(const std::array<long long, 3>& k) const;
    };
    double eps_ = 1e-7;
    std::unordered_map<std::array<long long, 3>, int, KeyHash> ids_;
};

/// Normals for smooth shading, per face corner (each face's outer loop
/// first, then its holes, in order; the result has one list per face of
/// `mesh`). Corners of faces that meet at a (welded, VertexWelder) vertex
/// share a normal when the faces are joined around it across edges at
/// which their normals differ by less than `angle_deg` degrees: the
/// normalized sum of those faces' unit normals. At an edge where they meet
/// at `angle_deg` or more the shading is hard; 0 gives every corner its
/// face's normal (flat), 180 averages across every edge but a fold back.
/// A degenerate face's corners get (0, 0, 0).
std::vector<std::vector<vec3>> smooth_corner_normals(const PolyMesh& mesh, double angle_deg);

}  // namespace proclod::geometry
