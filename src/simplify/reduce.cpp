// Boundary-preserving reduction of inserted assets (paper §5.1, InsertLoD).
//
// Implements: M. Garland, P. Heckbert, "Surface Simplification Using Quadric
// Error Metrics", SIGGRAPH 1997, through meshoptimizer's meshopt_simplify with
// meshopt_SimplifyLockBorder. Our part is what surrounds it: the weld that
// lets hard edges collapse, the compaction, and normals with hard edges.
#include "simplify/reduce.hpp"
#include "geometry/mesh.hpp"

#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <unordered_set>

namespace proclod {

namespace {

static_assert(sizeof(glm::vec3) == 3 * sizeof(float), "meshopt reads positions as packed float3");
static_assert(sizeof(glm::vec2) == 2 * sizeof(float));

// What the simplifier runs on, shared by reduce_mesh and level_errors.
// The weld is a real compaction, not just a shadow index buffer: meshopt finds
// seams by looking for vertices that share a position, unreferenced ones too,
// so leftover copies of welded vertices would turn into locked "seams".
struct Prepared {
    std::vector<glm::vec3> positions;   ///< distinct (position, uv) pairs used by the input
    std::vector<glm::vec2> uvs;         ///< beside positions, or empty
    std::vector<std::uint32_t> welded;  ///< the input's triangles over those
    float scale = 0.0f;                 ///< meshopt_simplifyScale: relative -> asset units
};

// Welding compares bytes; -0 and +0 are the same place but not the same bytes.
glm::vec3 canonical(glm::vec3 p) { return p + glm::vec3(0.0f); }
glm::vec2 canonical(glm::vec2 p) { return p + glm::vec2(0.0f); }

bool all_finite(const std::vector<glm::vec3>& ps) {
    return std::all_of(ps.begin(), ps.end(), [](const glm::vec3& p) {
        return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
    });
}

ReduceStatus validate(const TriMesh& m) {
    const std::size_t n = m.positions.size();
    if (m.indices.size() % 3 != 0 || n > std::numeric_limits<std::uint32_t>::max())
        return ReduceStatus::InvalidInput;
    if ((!m.normals.empty() && m.normals.size() != n) || (!m.uvs.empty() && m.uvs.size() != n))
        return ReduceStatus::InvalidInput;
    if (!all_finite(m.positions)) return ReduceStatus::InvalidInput;
    for (std::uint32_t i : m.indices)
        if (i >= n) return ReduceStatus::InvalidInput;
    return m.indices.empty() ? ReduceStatus::EmptyInput : ReduceStatus::Ok;
}

// NaN means "no decision": the safe answer is the full asset.
float clamp_keep(float keep) {
    if (std::isnan(keep)) return 100.0f;
    return std::clamp(keep, 0.0f, 100.0f);
}

std::size_t target_index_count(std::size_t index_count, float keep) {
    const double triangles = static_cast<double>(index_count / 3);
    return static_cast<std::size_t>(std::llround(triangles * keep / 100.0)) * 3;
}

// Drops triangles that repeat one already kept (the same corners in the same
// turning order, from any starting corner) and triangles with a repeated
// corner, keeping the order of the rest. They add nothing to the surface, but
// meshopt_simplify's collapse search is quadratic in the triangles that share
// an edge: an asset of 1,000,000 copies of one triangle took minutes.
void drop_repeated_triangles(std::vector<std::uint32_t>& idx) {
    struct Tri {
        std::uint32_t a, b, c;
        bool operator==(const Tri&) const = default;
    };
    struct TriHash {
        std::size_t operator()(const Tri& t) const {
            std::uint64_t h = t.a * 0x9E3779B97F4A7C15ull;
            h = (h ^ t.b) * 0xBF58476D1CE4E5B9ull;
            h = (h ^ t.c) * 0x94D049BB133111EBull;
            return static_cast<std::size_t>(h ^ (h >> 31));
        }
    };
    std::unordered_set<Tri, TriHash> seen;
    seen.reserve(idx.size() / 3);
    std::size_t out = 0;
    for (std::size_t i = 0; i + 2 < idx.size(); i += 3) {
        std::uint32_t a = idx[i], b = idx[i + 1], c = idx[i + 2];
        if (a == b || b == c || a == c) continue;
        // Rotate the smallest corner first: one key per triangle and winding.
        Tri t = a < b && a < c ? Tri{a, b, c} : b < c ? Tri{b, c, a} : Tri{c, a, b};
        if (!seen.insert(t).second) continue;
        idx[out++] = a;
        idx[out++] = b;
        idx[out++] = c;
    }
    idx.resize(out);
}

// Uv seams stay split (meshopt keeps them as seams); normal-only splits are
// welded, since normals are recomputed afterwards.
Prepared prepare(const TriMesh& m) {
    struct Key { glm::vec3 p; glm::vec2 uv; };
    static_assert(sizeof(Key) == 5 * sizeof(float));
    std::vector<Key> keys(m.positions.size());
    for (std::size_t i = 0; i < keys.size(); ++i)
        keys[i] = {canonical(m.positions[i]), m.uvs.empty() ? glm::vec2(0.0f) : canonical(m.uvs[i])};
    std::vector<std::uint32_t> remap(keys.size());
    const std::size_t count = meshopt_generateVertexRemap(remap.data(), m.indices.data(), m.indices.size(),
                                                          keys.data(), keys.size(), sizeof(Key));
    std::vector<Key> unique(count);
    meshopt_remapVertexBuffer(unique.data(), keys.data(), keys.size(), sizeof(Key), remap.data());

    Prepared p;
    p.welded.resize(m.indices.size());
    meshopt_remapIndexBuffer(p.welded.data(), m.indices.data(), m.indices.size(), remap.data());
    drop_repeated_triangles(p.welded);
    for (const Key& k : unique) {
        p.positions.push_back(k.p);
        if (!m.uvs.empty()) p.uvs.push_back(k.uv);
    }
    p.scale = meshopt_simplifyScale(&p.positions[0].x, p.positions.size(), sizeof(glm::vec3));
    return p;
}

std::vector<std::uint32_t> simplify(const Prepared& p, std::size_t target, const ReduceOptions& options,
                                    float& relative_error) {
    // Repeated triangles are gone: the target may be above what is left.
    if (target >= p.welded.size()) {
        relative_error = 0.0f;
        return p.welded;
    }
    std::vector<std::uint32_t> out(p.welded.size());  // meshopt's worst case: the input size
    const std::size_t n =
        meshopt_simplify(out.data(), p.welded.data(), p.welded.size(), &p.positions[0].x, p.positions.size(),
                         sizeof(glm::vec3), target, options.max_relative_error, meshopt_SimplifyLockBorder,
                         &relative_error);
    out.resize(n);
    return out;
}

// Triangles around each distinct position, as offsets into one array (CSR),
// so that smoothing crosses uv seams, which are not geometric edges.
struct Incidence {
    std::vector<std::uint32_t> position_id;  ///< per welded vertex
    std::vector<std::uint32_t> offsets;      ///< per position id, into triangles
    std::vector<std::uint32_t> triangles;
};

Incidence incidence(const std::vector<glm::vec3>& positions, const std::vector<std::uint32_t>& indices) {
    Incidence inc;
    inc.position_id.resize(positions.size());
    const std::size_t unique = meshopt_generateVertexRemap(inc.position_id.data(), nullptr, positions.size(),
                                                           positions.data(), positions.size(), sizeof(glm::vec3));
    inc.offsets.assign(unique + 1, 0);
    for (std::uint32_t v : indices) ++inc.offsets[inc.position_id[v] + 1];
    for (std::size_t i = 1; i < inc.offsets.size(); ++i) inc.offsets[i] += inc.offsets[i - 1];
    inc.triangles.resize(indices.size());
    std::vector<std::uint32_t> fill(inc.offsets.begin(), inc.offsets.end() - 1);
    for (std::size_t c = 0; c < indices.size(); ++c)
        inc.triangles[fill[inc.position_id[indices[c]]]++] = static_cast<std::uint32_t>(c / 3);
    return inc;
}

// Per triangle: the cross product, whose length is twice the area (which
// gives the area weighting for free), and its direction, or 0 for a sliver.
//
// Slivers, triangles with their three corners on one line, are made by meshopt
// 0.18 where a vertex that may not move off a line (a locked border vertex, a
// seam vertex) is left between two corners of a larger triangle: the sliver
// fills what would otherwise be a T-junction, so the mesh stays watertight and
// the border keeps every edge. It covers nothing, though,
// and has no normal of its own. "On one line": the cross product is below
// 1e-6 of the longest edge squared, far under float noise for a real triangle.
struct Faces {
    std::vector<glm::vec3> weighted;
    std::vector<glm::vec3> unit;
};

Faces face_normals(const std::vector<glm::vec3>& ps, const std::vector<std::uint32_t>& idx) {
    Faces f;
    f.weighted.resize(idx.size() / 3);
    f.unit.resize(idx.size() / 3);
    for (std::size_t t = 0; t < f.unit.size(); ++t) {
        const glm::vec3 a = ps[idx[3 * t]], b = ps[idx[3 * t + 1]], c = ps[idx[3 * t + 2]];
        const glm::vec3 n = glm::cross(b - a, c - a);
        const float longest = std::max({glm::dot(b - a, b - a), glm::dot(c - b, c - b), glm::dot(a - c, a - c)});
        const float len = glm::length(n);
        const bool sliver = !(len > 1e-6f * longest && std::isfinite(len));
        f.weighted[t] = sliver ? glm::vec3(0.0f) : n;
        f.unit[t] = sliver ? glm::vec3(0.0f) : glm::normalize(n);
    }
    return f;
}

bool uses_any(const std::vector<std::uint32_t>& idx, std::size_t o, const std::uint32_t* vs) {
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k)
            if (idx[3 * o + i] == vs[k]) return true;
    return false;
}

// The face whose smoothing group the corners of triangle t join: t itself,
// or for a sliver the largest real face around its corners, preferring faces
// that share one of its vertices (so its uv chart), so that the sliver's
// corners merge into existing vertices instead of adding made-up ones.
std::size_t reference_face(const Incidence& inc, const std::vector<std::uint32_t>& idx, std::size_t t,
                           const Faces& faces) {
    if (faces.unit[t] != glm::vec3(0.0f)) return t;
    std::size_t best = t;
    float best_area = 0.0f;
    bool best_shares = false;
    for (int c = 0; c < 3; ++c) {
        const std::uint32_t pos = inc.position_id[idx[3 * t + c]];
        for (std::uint32_t k = inc.offsets[pos]; k < inc.offsets[pos + 1]; ++k) {
            const std::uint32_t o = inc.triangles[k];
            const bool shares = uses_any(idx, o, &idx[3 * t]);
            const float area = glm::length(faces.weighted[o]);
            if (area > 0.0f && (shares > best_shares || (shares == best_shares && area > best_area))) {
                best = o;
                best_area = area;
                best_shares = shares;
            }
        }
    }
    return best;
}

// The normal at one corner: the area-weighted sum of the faces around the
// corner's position within the hard angle of its reference face. Corners of
// one smoothing group sum the same faces in the same order, so their normals
// are bit-identical and weld back into one vertex.
glm::vec3 corner_normal(const Incidence& inc, std::uint32_t pos_id, std::size_t ref, const Faces& faces,
                        float cos_hard) {
    glm::vec3 sum(0.0f);
    for (std::uint32_t k = inc.offsets[pos_id]; k < inc.offsets[pos_id + 1]; ++k) {
        const std::uint32_t other = inc.triangles[k];
        if (glm::dot(faces.unit[ref], faces.unit[other]) >= cos_hard) sum += faces.weighted[other];
    }
    // No real face at this position (a vertex only slivers use): the reference
    // face's own normal; +y when the mesh has no real face at all.
    return geometry::unit_or(sum, geometry::unit_or(faces.unit[ref], glm::vec3(0.0f, 1.0f, 0.0f)));
}

struct Corner {
    glm::vec3 position;
    glm::vec3 normal;
    glm::vec2 uv;
};
static_assert(sizeof(Corner) == 8 * sizeof(float), "no padding: corners are compared as bytes");

// Compacts the simplified triangles into a fresh mesh: one corner per index,
// then identical corners merged (meshopt_generateVertexRemap), which both drops
// the vertices no triangle uses any more and splits vertices at hard edges.
TriMesh build_output(const Prepared& p, const std::vector<std::uint32_t>& idx,
                     const ReduceOptions& options) {
    const Incidence inc = incidence(p.positions, idx);
    const Faces faces = face_normals(p.positions, idx);
    const float cos_hard = std::cos(glm::radians(options.hard_angle_degrees));

    std::vector<Corner> corners(idx.size());
    for (std::size_t t = 0; t < faces.unit.size(); ++t) {
        const std::size_t ref = reference_face(inc, idx, t, faces);
        for (std::size_t c = 3 * t; c < 3 * t + 3; ++c) {
            const std::uint32_t v = idx[c];
            const glm::vec2 uv = p.uvs.empty() ? glm::vec2(0.0f) : p.uvs[v];
            corners[c] = {p.positions[v], corner_normal(inc, inc.position_id[v], ref, faces, cos_hard), uv};
        }
    }
    std::vector<std::uint32_t> remap(corners.size());
    const std::size_t count = meshopt_generateVertexRemap(remap.data(), nullptr, corners.size(), corners.data(),
                                                          corners.size(), sizeof(Corner));
    std::vector<Corner> unique(count);
    meshopt_remapVertexBuffer(unique.data(), corners.data(), corners.size(), sizeof(Corner), remap.data());

    TriMesh out;
    out.indices = std::move(remap);  // corner c -> its vertex: exactly the new index buffer
    for (const Corner& k : unique) {
        out.positions.push_back(k.position);
        out.normals.push_back(k.normal);
        if (!p.uvs.empty()) out.uvs.push_back(k.uv);
    }
    return out;
}

}  // namespace

ReducedMesh reduce_mesh(const TriMesh& full, float keep_percent, const ReduceOptions& options) {
    ReducedMesh r;
    r.keep_percent = clamp_keep(keep_percent);
    r.source_triangles = static_cast<std::uint32_t>(full.triangle_count());
    r.status = validate(full);
    if (r.status == ReduceStatus::InvalidInput) return r;
    const std::size_t target = target_index_count(full.indices.size(), r.keep_percent);
    if (r.status == ReduceStatus::EmptyInput || target >= full.indices.size()) {
        r.mesh = full;
        return r;
    }
    const Prepared p = prepare(full);
    const std::vector<std::uint32_t> idx = simplify(p, target, options, r.relative_error);
    r.error = r.relative_error * p.scale;
    r.mesh = build_output(p, idx, options);
    return r;
}

std::vector<float> level_errors(const TriMesh& full, int levels, const ReduceOptions& options) {
    const ReduceStatus status = validate(full);
    if (levels < 1 || status == ReduceStatus::InvalidInput) return {};
    std::vector<float> errors(static_cast<std::size_t>(levels) + 1, 0.0f);
    if (status == ReduceStatus::EmptyInput) return errors;
    const Prepared p = prepare(full);
    for (int l = levels - 1; l >= 0; --l) {
        // Same float keep as LevelCache computes for this level, hence the same target.
        const float keep = static_cast<float>(100.0 * l / levels);
        const std::size_t target = target_index_count(full.indices.size(), keep);
        float relative = 0.0f;
        if (target < full.indices.size()) simplify(p, target, options, relative);
        const std::size_t i = static_cast<std::size_t>(l);
        errors[i] = std::max(relative * p.scale, errors[i + 1]);
    }
    return errors;
}

}  // namespace proclod
