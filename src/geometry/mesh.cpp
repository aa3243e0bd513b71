// Triangle mesh utilities: unit vectors, vertex normals, content hashes.
#include "geometry/mesh.hpp"

#include <cmath>

namespace proclod::geometry {

glm::vec3 unit_or(glm::vec3 v, glm::vec3 fallback) {
    const float len = glm::length(v);
    return len > 0.0f && std::isfinite(len) ? v / len : fallback;
}

void vertex_normals(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices,
                    std::vector<glm::vec3>& out) {
    out.assign(positions.size(), glm::vec3(0.0f));
    for (std::size_t i = 0; i + 2 < indices.size(); i += 3) {
        const std::uint32_t a = indices[i], b = indices[i + 1], c = indices[i + 2];
        const glm::vec3 n = glm::cross(positions[b] - positions[a], positions[c] - positions[a]);
        out[a] += n;
        out[b] += n;
        out[c] += n;
    }
    for (glm::vec3& n : out) n = unit_or(n, glm::vec3(0.0f, 1.0f, 0.0f));
}

void compute_normals(TriMesh& m) { vertex_normals(m.positions, m.indices, m.normals); }

std::uint64_t content_hash(const TriMesh& m, std::uint64_t h) {
    h = fnv1a64_span(m.positions, h);
    h = fnv1a64_span(m.normals, h);
    h = fnv1a64_span(m.uvs, h);
    return fnv1a64_span(m.indices, h);
}

}  // namespace proclod::geometry
