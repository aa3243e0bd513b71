// Triangle mesh utilities: unit vectors, vertex normals, content hashes.
#include "geometry/mesh.hpp"

#include <algorithm>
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

VertexWelder::VertexWelder(const PolyMesh& mesh) {
    Box3 box;
    for (const Face& f : mesh.faces)
        for (const vec3& p : f.outer) box.extend(p);
    eps_ = 1e-7 * (box.empty() ? 1.0 : std::max(1.0, glm::length(box.size())));
}

std::size_t VertexWelder::KeyHash::operator()(const std::array<long long, 3>& k) const {
    std::uint64_t h = kFnv1a64Basis;
    for (long long v : k) h = (h ^ std::uint64_t(v)) * 1099511628211ull;
    return std::size_t(h);
}

std::pair<int, bool> VertexWelder::id(const vec3& p) {
    const std::array<long long, 3> key{std::llround(p.x / eps_), std::llround(p.y / eps_), std::llround(p.z / eps_)};
    auto [it, fresh] = ids_.emplace(key, int(ids_.size()));
    return {it->second, fresh};
}

}  // namespace proclod::geometry
