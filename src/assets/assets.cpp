// Asset loading (OBJ through tinyobjloader) and the shared asset cache.
#include "assets.hpp"

#include "proclod/paths.hpp"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace proclod {

namespace fs = std::filesystem;

std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t h) {
    for (unsigned char c : bytes) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return h;
}

static void compute_normals(TriMesh& m) {
    m.normals.assign(m.positions.size(), glm::vec3(0.0f));
    for (std::size_t i = 0; i + 2 < m.indices.size(); i += 3) {
        glm::vec3 a = m.positions[m.indices[i]], b = m.positions[m.indices[i + 1]], c = m.positions[m.indices[i + 2]];
        glm::vec3 n = glm::cross(b - a, c - a);
        for (int k = 0; k < 3; ++k) m.normals[m.indices[i + k]] += n;
    }
    for (glm::vec3& n : m.normals) {
        float l = glm::length(n);
        n = l > 0 ? n / l : glm::vec3(0, 1, 0);
    }
}

bool load_obj(const std::string& path, TriMesh& out, std::string& error) {
    std::vector<AssetPart> parts;
    return load_obj(path, out, parts, error);
}

namespace {

Material from_mtl(const tinyobj::material_t& m, const std::string& folder) {
    Material out;
    auto unit = [](float v) { return std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : 1.0f; };
    out.color = glm::vec4(unit(m.diffuse[0]), unit(m.diffuse[1]), unit(m.diffuse[2]), unit(m.dissolve));
    // Blinn-Phong exponent to roughness (the usual sqrt(2 / (Ns + 2)) mapping).
    const float ns = std::isfinite(m.shininess) && m.shininess > 0 ? m.shininess : 0.0f;
    out.roughness = std::sqrt(2.0f / (ns + 2.0f));
    out.metallic = 0.0f;
    if (!m.diffuse_texname.empty()) {
        out.texture = m.diffuse_texname;
        out.texture_file = (fs::path(folder) / m.diffuse_texname).lexically_normal().string();
    }
    return out;
}

/// Splits `all` by the material of each triangle.
std::vector<AssetPart> split_by_material(const TriMesh& all, const std::vector<int>& face_material,
                                         const std::vector<tinyobj::material_t>& materials, const std::string& folder) {
    std::vector<AssetPart> parts;
    std::map<int, std::size_t> part_of;
    std::vector<std::vector<std::int64_t>> remap;
    for (std::size_t f = 0; f < face_material.size(); ++f) {
        int mid = face_material[f];
        if (mid < 0 || std::size_t(mid) >= materials.size()) mid = -1;
        auto [it, fresh] = part_of.emplace(mid, parts.size());
        if (fresh) {
            AssetPart p;
            if (mid >= 0) {
                p.material = from_mtl(materials[std::size_t(mid)], folder);
                p.has_material = true;
            }
            parts.push_back(std::move(p));
            remap.emplace_back(all.positions.size(), -1);
        }
        AssetPart& part = parts[it->second];
        std::vector<std::int64_t>& map = remap[it->second];
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t v = all.indices[3 * f + std::size_t(k)];
            if (map[v] < 0) {
                map[v] = std::int64_t(part.mesh.positions.size());
                part.mesh.positions.push_back(all.positions[v]);
                if (!all.normals.empty()) part.mesh.normals.push_back(all.normals[v]);
                if (!all.uvs.empty()) part.mesh.uvs.push_back(all.uvs[v]);
            }
            part.mesh.indices.push_back(std::uint32_t(map[v]));
        }
    }
    return parts;
}

}  // namespace

bool load_obj(const std::string& path, TriMesh& out, std::vector<AssetPart>& parts, std::string& error) {
    tinyobj::ObjReaderConfig cfg;
    cfg.triangulate = true;
    cfg.vertex_color = false;
    cfg.mtl_search_path = fs::path(path).parent_path().string();
    tinyobj::ObjReader reader;
    if (!reader.ParseFromFile(path, cfg)) {
        error = reader.Error().empty() ? "cannot read OBJ file" : reader.Error();
        while (!error.empty() && (error.back() == '\n' || error.back() == '\r')) error.pop_back();
        return false;
    }
    const tinyobj::attrib_t& at = reader.GetAttrib();
    bool has_normals = !at.normals.empty();
    bool has_uvs = !at.texcoords.empty();
    // Deduplicate (position, normal, uv) index triples into vertices.
    std::map<std::tuple<int, int, int>, std::uint32_t> remap;
    out = TriMesh{};
    std::vector<int> face_material;
    for (const tinyobj::shape_t& sh : reader.GetShapes()) {
        for (std::size_t f = 0; f < sh.mesh.indices.size() / 3; ++f)
            face_material.push_back(f < sh.mesh.material_ids.size() ? sh.mesh.material_ids[f] : -1);
        for (const tinyobj::index_t& ix : sh.mesh.indices) {
            if (ix.vertex_index < 0 || 3 * std::size_t(ix.vertex_index) + 2 >= at.vertices.size()) {
                error = "face refers to a vertex that does not exist";
                return false;
            }
            auto key = std::make_tuple(ix.vertex_index, has_normals ? ix.normal_index : -1,
                                       has_uvs ? ix.texcoord_index : -1);
            auto [it, inserted] = remap.emplace(key, std::uint32_t(out.positions.size()));
            if (inserted) {
                const float* v = &at.vertices[3 * std::size_t(ix.vertex_index)];
                out.positions.emplace_back(v[0], v[1], v[2]);
                if (has_normals) {
                    if (ix.normal_index >= 0 && 3 * std::size_t(ix.normal_index) + 2 < at.normals.size()) {
                        const float* n = &at.normals[3 * std::size_t(ix.normal_index)];
                        out.normals.emplace_back(n[0], n[1], n[2]);
                    } else {
                        out.normals.emplace_back(0.0f, 0.0f, 0.0f);
                    }
                }
                if (has_uvs) {
                    if (ix.texcoord_index >= 0 && 2 * std::size_t(ix.texcoord_index) + 1 < at.texcoords.size()) {
                        const float* t = &at.texcoords[2 * std::size_t(ix.texcoord_index)];
                        out.uvs.emplace_back(t[0], t[1]);
                    } else {
                        out.uvs.emplace_back(0.0f, 0.0f);
                    }
                }
            }
            out.indices.push_back(it->second);
        }
    }
    for (const glm::vec3& p : out.positions)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
            error = "vertex coordinates are not finite numbers";
            return false;
        }
    if (!has_normals) compute_normals(out);
    for (glm::vec3& n : out.normals) {
        float l = glm::length(n);
        n = l > 0 ? n / l : glm::vec3(0, 1, 0);
    }
    parts = split_by_material(out, face_material, reader.GetMaterials(), cfg.mtl_search_path);
    return true;
}

// Defined in io/gltf_reader.cpp: read_gltf, also giving the Model material
// that stands for glTF's default material (-1: none used).
bool read_gltf_model(const std::string& path, Model& out, int& default_material, Diagnostics& diags);

bool load_gltf_asset(const std::string& path, TriMesh& out, std::vector<AssetPart>& parts, std::string& error) {
    Model model;
    int default_material = -1;
    Diagnostics diags;
    out = TriMesh{};
    parts.clear();
    if (!read_gltf_model(path, model, default_material, diags)) {
        for (const Diagnostic& d : diags.all())
            if (d.severity == Severity::Error) error += (error.empty() ? "" : "; ") + d.message;
        if (error.empty()) error = "cannot read glTF file";
        return false;
    }
    bool any_uvs = false;
    std::size_t vertices = 0;
    for (const Leaf& leaf : model.leaves) {
        if (leaf.mesh < 0) continue;
        const TriMesh& m = model.meshes[std::size_t(leaf.mesh)];
        any_uvs = any_uvs || !m.uvs.empty();
        vertices += m.positions.size();
    }
    if (vertices == 0) {
        error = "the default scene has no triangles";
        return false;
    }
    if (vertices > (std::size_t{1} << 28)) {
        error = "the flattened scene has more than 2^28 vertices";
        return false;
    }
    // Appends `m` (already in the asset frame) to `dst`.
    const auto append = [any_uvs](TriMesh& dst, const TriMesh& m) {
        const std::uint32_t base = std::uint32_t(dst.positions.size());
        dst.positions.insert(dst.positions.end(), m.positions.begin(), m.positions.end());
        dst.normals.insert(dst.normals.end(), m.normals.begin(), m.normals.end());
        if (any_uvs) {
            if (m.uvs.size() == m.positions.size()) dst.uvs.insert(dst.uvs.end(), m.uvs.begin(), m.uvs.end());
            else dst.uvs.resize(dst.positions.size(), glm::vec2(0.0f));
        }
        for (std::uint32_t i : m.indices) dst.indices.push_back(base + i);
    };
    std::map<int, std::size_t> part_of;  // Model material (-1: none) -> part
    for (const Leaf& leaf : model.leaves) {
        if (leaf.mesh < 0) continue;
        const TriMesh& src = model.meshes[std::size_t(leaf.mesh)];
        const glm::dmat4 xf(leaf.transform);
        const glm::dmat3 linear(xf);
        const double det = glm::determinant(linear);
        TriMesh m;
        m.positions.reserve(src.positions.size());
        for (const glm::vec3& p : src.positions) {
            const glm::vec3 q(xf * glm::dvec4(glm::dvec3(p), 1.0));
            if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) {
                error = "a node transform takes a vertex to a non-finite position";
                out = TriMesh{};
                parts.clear();
                return false;
            }
            m.positions.push_back(q);
        }
        m.uvs = src.uvs;
        m.indices = src.indices;
        // A mirroring transform flips the winding (glTF 3.7.4): flip it back.
        if (det < 0)
            for (std::size_t i = 0; i + 2 < m.indices.size(); i += 3) std::swap(m.indices[i + 1], m.indices[i + 2]);
        if (det != 0 && std::isfinite(det) && src.normals.size() == src.positions.size()) {
            const glm::dmat3 normal_matrix = glm::transpose(glm::inverse(linear));
            for (const glm::vec3& n : src.normals) {
                const glm::dvec3 t = normal_matrix * glm::dvec3(n);
                const double l = glm::length(t);
                m.normals.push_back(l > 0 && std::isfinite(l) ? glm::vec3(t / l) : glm::vec3(0, 1, 0));
            }
        } else {
            compute_normals(m);
        }
        append(out, m);
        const int key = int(leaf.material) == default_material ? -1 : int(leaf.material);
        auto [it, fresh] = part_of.emplace(key, parts.size());
        if (fresh) {
            AssetPart part;
            if (key >= 0 && std::size_t(key) < model.materials.size()) {
                part.material = model.materials[std::size_t(key)];
                part.has_material = true;
            }
            parts.push_back(std::move(part));
        }
        append(parts[it->second].mesh, m);
    }
    return true;
}

static TriMesh unit_cube() {
    TriMesh m;
    const glm::vec3 n[6] = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
    for (const glm::vec3& z : n) {
        glm::vec3 x = std::abs(z.y) > 0.5f ? glm::vec3(1, 0, 0) * (z.y > 0 ? 1.0f : 1.0f) : glm::cross(glm::vec3(0, 1, 0), z);
        glm::vec3 y = glm::cross(z, x);
        glm::vec3 c = glm::vec3(0.5f) + 0.5f * z;
        std::uint32_t base = std::uint32_t(m.positions.size());
        const float corner[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
        for (auto& k : corner) {
            m.positions.push_back(c + 0.5f * (k[0] * x + k[1] * y));
            m.normals.push_back(z);
            m.uvs.emplace_back(0.5f * (k[0] + 1), 0.5f * (k[1] + 1));
        }
        for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(base + i);
    }
    return m;
}

std::string AssetLibrary::resolve(const std::string& path) const {
    fs::path p(path);
    if (p.is_absolute()) return path;
    return (fs::path(root_) / p).lexically_normal().string();
}

std::shared_ptr<const Asset> AssetLibrary::get(const std::string& path, SourceLoc loc, Diagnostics& diags) {
    {
        std::lock_guard lock(mutex_);
        auto it = cache_.find(path);
        if (it != cache_.end()) return it->second;
    }
    auto asset = std::make_shared<Asset>();
    std::string error;
    if (path.rfind("builtin:cube", 0) == 0) {
        asset->path = path;
        asset->mesh = unit_cube();
        asset->parts.push_back({asset->mesh, {}, false});
        asset->hash = fnv1a64(path);
    } else if (asset->path = resolve(path); !path_within(asset->path, allowed_)) {
        diags.error(loc, "asset '" + path + "' is outside the folders assets may be read from (" +
                             roots_text(allowed_) + "); refused");
        std::lock_guard lock(mutex_);
        return cache_.emplace(path, nullptr).first->second;
    } else {
        std::ifstream in(asset->path, std::ios::binary);
        std::string ext = fs::path(asset->path).extension().string();
        for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
        if (!in) {
            error = "asset '" + path + "' not found (looked for " + asset->path + "); nothing inserted";
        } else if (ext != ".obj" && ext != ".gltf" && ext != ".glb") {
            error = "asset '" + path + "': unsupported format '" + ext + "' (use .obj, .gltf or .glb); nothing inserted";
        } else {
            std::ostringstream ss;
            ss << in.rdbuf();
            asset->hash = fnv1a64(ss.str());
            std::string why;
            if (ext == ".obj") {
                if (!load_obj(asset->path, asset->mesh, asset->parts, why))
                    error = "asset '" + path + "' cannot be read: " + why + "; nothing inserted";
            } else if (!load_gltf_asset(asset->path, asset->mesh, asset->parts, why)) {
                error = "asset '" + path + "' cannot be read: " + why + "; nothing inserted";
            } else {
                // A .gltf may keep its buffers in other files: hash what was read too.
                const auto bytes = [](const auto& v) {
                    return std::string_view(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(v[0]));
                };
                asset->hash = fnv1a64(bytes(asset->mesh.positions), asset->hash);
                asset->hash = fnv1a64(bytes(asset->mesh.normals), asset->hash);
                asset->hash = fnv1a64(bytes(asset->mesh.uvs), asset->hash);
                asset->hash = fnv1a64(bytes(asset->mesh.indices), asset->hash);
            }
        }
    }
    std::shared_ptr<const Asset> result;
    if (error.empty()) {
        for (const glm::vec3& p : asset->mesh.positions) asset->bounds.extend(vec3(p));
        result = asset;
    } else {
        diags.warning(loc, error);
    }
    std::lock_guard lock(mutex_);
    return cache_.emplace(path, result).first->second;
}

}  // namespace proclod
