// Triangle mesh utilities: unit vectors, vertex normals, content hashes.
#include "geometry/mesh.hpp"

#include "geometry/polygon.hpp"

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

std::vector<std::vector<vec3>> smooth_corner_normals(const PolyMesh& mesh, double angle_deg) {
    const std::size_t nf = mesh.faces.size();
    std::vector<vec3> face_n(nf, vec3(0.0));
    std::vector<std::size_t> first(nf + 1, 0);  // corners of face i: first[i] .. first[i + 1]
    for (std::size_t i = 0; i < nf; ++i) {
        const Face& f = mesh.faces[i];
        const vec3 n = f.outer.size() >= 3 ? normal(f.outer) : vec3(0.0);
        const double len = glm::length(n);
        if (len > 0.0 && std::isfinite(len)) face_n[i] = n / len;
        std::size_t c = f.outer.size();
        for (const auto& h : f.holes) c += h.size();
        first[i + 1] = first[i] + c;
    }
    const std::size_t nc = first[nf];
    std::vector<int> vert(nc), face_of(nc);
    VertexWelder weld(mesh);
    for (std::size_t i = 0, c = 0; i < nf; ++i) {
        const Face& f = mesh.faces[i];
        for (const vec3& p : f.outer) face_of[c] = int(i), vert[c++] = weld.id(p).first;
        for (const auto& h : f.holes)
            for (const vec3& p : h) face_of[c] = int(i), vert[c++] = weld.id(p).first;
    }
    // Corners joined across soft edges (union-find).
    std::vector<std::size_t> parent(nc);
    for (std::size_t c = 0; c < nc; ++c) parent[c] = c;
    auto root = [&](std::size_t c) {
        while (parent[c] != c) c = parent[c] = parent[parent[c]];
        return c;
    };
    // The edges, by their welded end points: each loop edge's two corners.
    struct Side {
        std::size_t a, b;  ///< corners at the edge's lower and higher vertex id
    };
    std::unordered_map<std::uint64_t, std::vector<Side>> edges;
    auto add_loop = [&](std::size_t start, std::size_t n) {
        for (std::size_t k = 0; k < n; ++k) {
            std::size_t a = start + k, b = start + (k + 1) % n;
            if (vert[a] == vert[b]) continue;
            if (vert[a] > vert[b]) std::swap(a, b);
            edges[(std::uint64_t(std::uint32_t(vert[a])) << 32) | std::uint32_t(vert[b])].push_back({a, b});
        }
    };
    for (std::size_t i = 0; i < nf; ++i) {
        const Face& f = mesh.faces[i];
        std::size_t at = first[i];
        add_loop(at, f.outer.size());
        at += f.outer.size();
        for (const auto& h : f.holes) add_loop(at, h.size()), at += h.size();
    }
    // Soft: the normals differ by less than the angle (cos strictly above).
    const double limit = std::cos(std::clamp(angle_deg, 0.0, 180.0) * 3.14159265358979323846 / 180.0) + 1e-12;
    for (const auto& [key, sides] : edges)
        for (std::size_t p = 0; p < sides.size(); ++p)
            for (std::size_t q = p + 1; q < sides.size(); ++q) {
                const vec3& n0 = face_n[std::size_t(face_of[sides[p].a])];
                const vec3& n1 = face_n[std::size_t(face_of[sides[q].a])];
                if (face_of[sides[p].a] == face_of[sides[q].a] || n0 == vec3(0.0) || n1 == vec3(0.0)) continue;
                if (glm::dot(n0, n1) <= limit) continue;
                parent[root(sides[p].a)] = root(sides[q].a);
                parent[root(sides[p].b)] = root(sides[q].b);
            }
    std::vector<vec3> sum(nc, vec3(0.0));
    for (std::size_t c = 0; c < nc; ++c) sum[root(c)] += face_n[std::size_t(face_of[c])];
    std::vector<std::vector<vec3>> out(nf);
    for (std::size_t i = 0; i < nf; ++i) {
        out[i].reserve(first[i + 1] - first[i]);
        for (std::size_t c = first[i]; c < first[i + 1]; ++c) {
            const vec3 s = sum[root(c)];
            const double len = glm::length(s);
            out[i].push_back(len > 1e-12 ? s / len : face_n[i]);
        }
    }
    return out;
}

}  // namespace proclod::geometry
