// Model queries used by the writers and the stats: triangle, face and vertex
// counts, report merging and the world-space bounding box of all leaves.
#include "proclod/model.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace proclod {

float srgb_to_linear(float c) {
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

namespace {

Box3 local_bounds(const TriMesh& mesh) {
    Box3 box;
    for (const glm::vec3& p : mesh.positions) box.extend(vec3(p));
    return box;
}

// A linear part with only diagonal entries maps an axis-aligned box onto an
// axis-aligned box, so its 8 transformed corners give the exact world box.
bool is_axis_aligned(const glm::mat4& m) {
    return m[0][1] == 0 && m[0][2] == 0 && m[1][0] == 0 && m[1][2] == 0 && m[2][0] == 0 &&
           m[2][1] == 0 && m[0][3] == 0 && m[1][3] == 0 && m[2][3] == 0 && m[3][3] == 1;
}

bool is_affine(const glm::mat4& m) { return m[0][3] == 0 && m[1][3] == 0 && m[2][3] == 0 && m[3][3] == 1; }

vec3 transform_point(const glm::dmat4& m, const vec3& p) {
    const glm::dvec4 q = m * glm::dvec4(p, 1.0);
    return q.w != 0.0 && q.w != 1.0 ? vec3(q) / q.w : vec3(q);
}

void extend_transformed_box(Box3& world, const Box3& local, const glm::dmat4& m) {
    for (int corner = 0; corner < 8; ++corner) {
        const vec3 p((corner & 1) ? local.max.x : local.min.x,
                     (corner & 2) ? local.max.y : local.min.y,
                     (corner & 4) ? local.max.z : local.min.z);
        world.extend(transform_point(m, p));
    }
}

}  // namespace

int Model::find_name_id(const std::string& name) const {
    for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i] == name) return int(i);
    return -1;
}

std::uint64_t Model::triangle_count() const {
    std::uint64_t count = 0;
    for (const Leaf& leaf : leaves) {
        if (leaf.mesh >= 0 && static_cast<std::size_t>(leaf.mesh) < meshes.size())
            count += meshes[static_cast<std::size_t>(leaf.mesh)].triangle_count();
    }
    return count;
}

std::uint64_t Model::face_count() const {
    std::uint64_t count = 0;
    for (const Leaf& leaf : leaves) {
        if (leaf.mesh < 0 || static_cast<std::size_t>(leaf.mesh) >= meshes.size()) continue;
        const TriMesh& m = meshes[static_cast<std::size_t>(leaf.mesh)];
        count += m.polygons ? m.polygons : m.triangle_count();
    }
    return count;
}

std::uint64_t Model::vertex_count() const {
    // Distinct positions per mesh, counted once per mesh and then per leaf
    // (an instanced asset counts once per instance).
    std::vector<std::int64_t> per_mesh(meshes.size(), -1);
    std::vector<glm::vec3> sorted;
    std::uint64_t count = 0;
    for (const Leaf& leaf : leaves) {
        if (leaf.mesh < 0 || static_cast<std::size_t>(leaf.mesh) >= meshes.size()) continue;
        const auto index = static_cast<std::size_t>(leaf.mesh);
        if (per_mesh[index] < 0) {
            sorted = meshes[index].positions;
            const auto less = [](const glm::vec3& a, const glm::vec3& b) {
                return a.x != b.x ? a.x < b.x : a.y != b.y ? a.y < b.y : a.z < b.z;
            };
            std::sort(sorted.begin(), sorted.end(), less);
            per_mesh[index] = std::int64_t(std::unique(sorted.begin(), sorted.end()) - sorted.begin());
        }
        count += std::uint64_t(per_mesh[index]);
    }
    return count;
}

void ReportStats::merge(const ReportStats& other) {
    if (other.n) {
        min = n == 0 || other.min < min ? other.min : min;
        max = n == 0 || other.max > max ? other.max : max;
        sum += other.sum;
        n += other.n;
    }
    for (const auto& [text, k] : other.strings) strings[text] += k;
}

Box3 Model::bounds() const {
    // Local boxes are computed once per mesh: instanced assets are shared by
    // many leaves, and most transforms are axis aligned (translate + scale).
    std::vector<Box3> local(meshes.size());
    std::vector<bool> have_local(meshes.size(), false);
    struct Rotated {
        glm::mat3 lin;
        /// The vertices lowest and highest along x, y and z once turned by lin.
        std::array<std::uint32_t, 6> extreme{};
        bool any = false;
    };
    constexpr std::size_t kRotationsPerMesh = 8;
    std::vector<std::vector<Rotated>> rotated(meshes.size());
    Box3 world;
    for (const Leaf& leaf : leaves) {
        if (leaf.mesh < 0 || static_cast<std::size_t>(leaf.mesh) >= meshes.size()) continue;
        const auto index = static_cast<std::size_t>(leaf.mesh);
        const TriMesh& mesh = meshes[index];
        const glm::dmat4 m(leaf.transform);
        if (is_axis_aligned(leaf.transform)) {
            if (!have_local[index]) {
                local[index] = local_bounds(mesh);
                have_local[index] = true;
            }
            if (!local[index].empty()) extend_transformed_box(world, local[index], m);
        } else if (is_affine(leaf.transform)) {
            // A rotated box would overestimate, so the mesh's vertices are
            // turned; the instances of a mesh on one facade share their
            // rotation, so each mesh remembers the bounds of its last few
            // rotated copies and an instance adds only its translation.
            std::vector<Rotated>& seen = rotated[index];
            const glm::mat3 lin(leaf.transform);
            const Rotated* hit = nullptr;
            for (const Rotated& r : seen)
                if (r.lin == lin) {
                    hit = &r;
                    break;
                }
            if (!hit) {
                Rotated r{lin, {}};
                const glm::dmat3 dl(lin);
                vec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
                for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
                    const vec3 q = dl * vec3(mesh.positions[v]);
                    for (int k = 0; k < 3; ++k) {
                        if (q[k] < lo[k]) lo[k] = q[k], r.extreme[std::size_t(k)] = std::uint32_t(v);
                        if (q[k] > hi[k]) hi[k] = q[k], r.extreme[std::size_t(3 + k)] = std::uint32_t(v);
                    }
                }
                r.any = !mesh.positions.empty();
                if (seen.size() >= kRotationsPerMesh) seen.erase(seen.begin());
                seen.push_back(r);
                hit = &seen.back();
            }
            // Only the extreme vertices are transformed, exactly as every vertex would be.
            if (hit->any)
                for (std::uint32_t v : hit->extreme) world.extend(transform_point(m, vec3(mesh.positions[v])));
        } else {
            for (const glm::vec3& p : mesh.positions) world.extend(transform_point(m, vec3(p)));
        }
    }
    return world;
}

}  // namespace proclod
