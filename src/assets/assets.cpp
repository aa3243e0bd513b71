// Asset loading (OBJ through tinyobjloader) and the shared asset cache.
#include "assets/assets.hpp"
#include "assets/gltf_reader.hpp"

#include "core/files.hpp"
#include "core/paths.hpp"
#include "core/text.hpp"
#include "geometry/mesh.hpp"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <cctype>
#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <string_view>

namespace proclod {

namespace fs = std::filesystem;

bool load_obj(const std::string& path, TriMesh& out, std::string& error) {
    std::vector<AssetPart> parts;
    return load_obj(path, out, parts, error);
}

bool load_obj(const std::string& path, TriMesh& out, std::vector<AssetPart>& parts, std::string& error) {
    AssetError e;
    if (load_obj(path, out, parts, e, AssetReadOptions{})) return true;
    error = e.message;
    return false;
}

bool load_gltf_asset(const std::string& path, TriMesh& out, std::vector<AssetPart>& parts, std::string& error) {
    AssetError e;
    if (load_gltf_asset(path, out, parts, e, AssetReadOptions{})) return true;
    error = e.message;
    return false;
}

namespace {

std::string folder_of(const std::string& path) {
    const std::string folder = fs::path(path).parent_path().string();
    return folder.empty() ? std::string(".") : folder;
}

// The folders files named by the asset at `path` may come from.
std::vector<std::string> side_file_roots(const AssetReadOptions& options, const std::string& path) {
    if (!options.allowed_roots.empty()) return options.allowed_roots;
    return {folder_of(path)};
}

// Reads the whole regular file `path` of at most `max_bytes` bytes; `what`
// names it in the error (a size over the limit is a refusal).
bool read_limited(const std::string& path, std::uint64_t max_bytes, const std::string& what, std::string& text,
                  AssetError& error) {
    InputReadOptions read;
    read.max_bytes = max_bytes;
    read.limit_name = "asset size limit";
    read.raise_with = "--max-asset-bytes";
    std::string why;
    switch (read_input_file(path, text, why, read)) {
    case InputStatus::Ok: return true;
    case InputStatus::Missing: error = {what + " not found (looked for " + path + ")", false}; break;
    case InputStatus::TooLarge: error = {what + " " + why, true}; break;
    default: error = {what + " " + why, false}; break;
    }
    return false;
}

// A decimal number as tinyobjloader reads one: [+-] digits [. digits] [e [+-] digits].
bool decimal_number(std::string_view t) { return is_decimal_number(t); }

std::string quoted_token(std::string_view t) {
    return "'" + std::string(t.substr(0, 40)) + (t.size() > 40 ? "...'" : "'");
}

}  // namespace

// tinyobjloader reads a coordinate that is not a number ('one', 'nan') as 0
// and one that overflows a float as infinity, without a word; and it keeps
// every vertex line. So the vertex lines (v, vn, vt) are checked first: their
// coordinates must be finite decimal numbers (errors name FILE:LINE:COLUMN),
// and there may be at most `max_vertices` positions.
bool check_obj_vertices(const std::string& path, std::string_view text, std::uint64_t max_vertices,
                        AssetError& error) {
    std::uint64_t vertices = 0;
    std::size_t line_no = 0;
    for (std::size_t at = 0; at < text.size();) {
        std::size_t end = text.find_first_of("\r\n", at);
        if (end == std::string_view::npos) end = text.size();
        const std::string_view line = text.substr(at, end - at);
        ++line_no;
        at = end + (end + 1 < text.size() && text[end] == '\r' && text[end + 1] == '\n' ? 2 : 1);

        std::size_t i = 0;
        const auto next_token = [&](std::size_t& column) {
            while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
            const std::size_t start = i;
            while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
            column = start + 1;
            return line.substr(start, i - start);
        };
        std::size_t column = 0;
        const std::string_view key = next_token(column);
        if (key == "vw") {
            // Skin weights (unused here): tinyobjloader converts joint ids to
            // int without a range check, so every number must fit one. It
            // reads on past a '#' (no comment there: '#x' is read as 0 and the
            // numbers after it still count), so every token is checked.
            for (std::string_view t = next_token(column); !t.empty(); t = next_token(column)) {
                const double d = decimal_number(t) ? std::strtod(std::string(t).c_str(), nullptr) : HUGE_VAL;
                if (!(std::fabs(d) < 2147483647.0)) {
                    error = {"vertex weight value " + quoted_token(t) + " is not a number within int range (at " + path +
                                 ":" + std::to_string(line_no) + ":" + std::to_string(column) + ")",
                             false};
                    return false;
                }
            }
            continue;
        }
        const int required = key == "v" || key == "vn" ? 3 : key == "vt" ? 1 : 0;
        const int optional = key == "vt" ? 1 : 0;
        if (required == 0) continue;
        const std::string where = path + ":" + std::to_string(line_no);
        if (key == "v" && ++vertices > max_vertices) {
            error = {"more than " + std::to_string(max_vertices) + " vertices (at " + where +
                         "; the asset vertex limit, raise it with --max-asset-vertices)",
                     true};
            return false;
        }
        for (int k = 0; k < required + optional; ++k) {
            const std::string_view t = next_token(column);
            if (t.empty() || (k >= required && t[0] == '#')) {
                if (k < required) {
                    error = {"vertex has " + std::to_string(k) + " of its " + std::to_string(required) +
                                 " coordinates (at " + where + ")",
                             false};
                    return false;
                }
                break;
            }
            const std::string at_text = where + ":" + std::to_string(column);
            if (!decimal_number(t)) {
                std::string lower(t.substr(0, 3));
                for (char& c : lower) c = char(std::tolower(static_cast<unsigned char>(c)));
                if (lower == "nan" || lower == "inf" || ((t[0] == '+' || t[0] == '-') && t.size() > 1 &&
                                                         (t[1] == 'i' || t[1] == 'I' || t[1] == 'n' || t[1] == 'N')))
                    error = {"vertex coordinates are not finite numbers (" + quoted_token(t) + " at " + at_text + ")",
                             false};
                else
                    error = {"vertex coordinate " + quoted_token(t) + " is not a number (at " + at_text + ")", false};
                return false;
            }
            const double d = std::strtod(std::string(t).c_str(), nullptr);
            if (!(std::fabs(d) <= double(FLT_MAX))) {
                error = {"vertex coordinates are not finite numbers (" + quoted_token(t) +
                             " is beyond the range of a float, at " + at_text + ")",
                         false};
                return false;
            }
        }
    }
    return true;
}

namespace {

// Material libraries named by `mtllib`, read only from under the allowed
// folders (tinyobjloader's own reader opens any path it is given).
class ConfinedMaterialReader : public tinyobj::MaterialReader {
public:
    ConfinedMaterialReader(std::string folder, const std::vector<std::string>& roots, std::uint64_t max_bytes,
                           std::vector<std::string>* files_read)
        : folder_(std::move(folder)), roots_(roots), max_bytes_(max_bytes), files_read_(files_read) {}

    bool operator()(const std::string& name, std::vector<tinyobj::material_t>* materials,
                    std::map<std::string, int>* material_map, std::string* warn, std::string* err) override {
        if (!refusal.message.empty()) return false;
        const fs::path p(name);
        const std::string file = (p.is_absolute() ? p : fs::path(folder_) / p).lexically_normal().string();
        if (!path_within(file, roots_)) {
            refusal = {"its material library '" + name + "' is outside the folders assets may be read from (" +
                           roots_text(roots_) + "); refused",
                       true};
            return false;
        }
        std::string text;
        AssetError e;
        if (!read_limited(file, max_bytes_, "material library '" + name + "'", text, e)) {
            if (e.refused) refusal = e;
            else if (warn) *warn += e.message + "\n";
            return false;
        }
        if (files_read_) files_read_->push_back(file);
        std::istringstream in(text);
        tinyobj::LoadMtl(material_map, materials, &in, warn, err);
        return true;
    }

    AssetError refusal;

private:
    std::string folder_;
    const std::vector<std::string>& roots_;
    std::uint64_t max_bytes_;
    std::vector<std::string>* files_read_;
};

Material from_mtl(const tinyobj::material_t& m, const std::string& folder) {
    Material out;
    out.name = m.name;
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

/// The polygons (f lines of at least three corners) of an OBJ text, by the
/// material of the usemtl line before them ("" before any usemtl): the
/// faces the file was written with, before triangulation, for the stats.
std::map<std::string, std::uint32_t> obj_polygons(std::string_view text) {
    std::map<std::string, std::uint32_t> out;
    std::string material;
    for (std::size_t at = 0; at < text.size();) {
        std::size_t end = text.find('\n', at);
        if (end == std::string_view::npos) end = text.size();
        std::string_view line = text.substr(at, end - at);
        at = end + 1;
        while (!line.empty() && (line.front() == ' ' || line.front() == '\t')) line.remove_prefix(1);
        while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.remove_suffix(1);
        if (line.size() > 7 && line.substr(0, 7) == "usemtl " ) {
            std::string_view name = line.substr(7);
            while (!name.empty() && (name.front() == ' ' || name.front() == '\t')) name.remove_prefix(1);
            material = std::string(name);
        } else if (line.size() > 2 && line[0] == 'f' && (line[1] == ' ' || line[1] == '\t')) {
            int corners = 0;
            bool in_token = false;
            for (char c : line.substr(1)) {
                const bool space = c == ' ' || c == '\t';
                if (!space && !in_token) ++corners;
                in_token = !space;
            }
            if (corners >= 3) ++out[material];
        }
    }
    return out;
}

/// Sets TriMesh::polygons of the parts (and of `all`) from the file's f lines:
/// a part's polygons are those written under its material; where the count
/// cannot be right (more polygons than triangles), it is left unknown (0).
void set_obj_polygons(std::string_view text, TriMesh& all, std::vector<AssetPart>& parts,
                      const std::vector<tinyobj::material_t>& materials, const std::vector<int>& face_material) {
    const std::map<std::string, std::uint32_t> by_material = obj_polygons(text);
    std::map<std::string, bool> known;  // usemtl names the library defines
    for (const tinyobj::material_t& m : materials) known[m.name] = true;
    std::uint32_t unmatched = 0, total = 0;
    for (const auto& [name, n] : by_material) {
        total += n;
        if (!known.count(name)) unmatched += n;
    }
    // Parts in first-use order of their material index (split_by_material).
    std::vector<int> part_material;
    std::map<int, bool> seen;
    for (int mid : face_material) {
        if (mid < 0 || std::size_t(mid) >= materials.size()) mid = -1;
        if (seen.emplace(mid, true).second) part_material.push_back(mid);
    }
    for (std::size_t k = 0; k < parts.size() && k < part_material.size(); ++k) {
        const int mid = part_material[k];
        std::uint32_t n = unmatched;
        if (mid >= 0) {
            auto it = by_material.find(materials[std::size_t(mid)].name);
            n = it == by_material.end() ? 0 : it->second;
        }
        TriMesh& m = parts[k].mesh;
        m.polygons = n > 0 && n <= m.triangle_count() ? n : 0;
    }
    all.polygons = total > 0 && total <= all.triangle_count() ? total : 0;
}

}  // namespace

bool load_obj(const std::string& path, TriMesh& out, std::vector<AssetPart>& parts, AssetError& error,
              const AssetReadOptions& options) {
    std::string text;
    if (!read_limited(path, options.max_bytes, "OBJ file", text, error)) return false;
    return load_obj_text(path, text, out, parts, error, options);
}

bool load_obj_text(const std::string& path, const std::string& text, TriMesh& out, std::vector<AssetPart>& parts,
                   AssetError& error, const AssetReadOptions& options) {
    error = {};
    out = TriMesh{};
    parts.clear();
    if (!check_obj_vertices(path, text, options.max_vertices, error)) return false;
    const std::string folder = folder_of(path);
    const std::vector<std::string> roots = side_file_roots(options, path);
    ConfinedMaterialReader material_reader(folder, roots, options.max_bytes, options.files_read);
    tinyobj::attrib_t at;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> materials;
    std::string warn, err;
    std::istringstream in(text);
    const bool parsed = tinyobj::LoadObj(&at, &shapes, &materials, &warn, &err, &in, &material_reader,
                                         /*triangulate=*/true, /*default_vcols_fallback=*/false);
    if (!material_reader.refusal.message.empty()) {
        error = material_reader.refusal;
        return false;
    }
    if (!parsed) {
        error.message = err.empty() ? "cannot read OBJ file" : err;
        while (!error.message.empty() && (error.message.back() == '\n' || error.message.back() == '\r'))
            error.message.pop_back();
        return false;
    }
    bool has_normals = !at.normals.empty();
    bool has_uvs = !at.texcoords.empty();
    // Deduplicate (position, normal, uv) index triples into vertices.
    std::map<std::tuple<int, int, int>, std::uint32_t> remap;
    out = TriMesh{};
    std::vector<int> face_material;
    std::map<std::string, std::uint32_t> group_of;  // tinyobjloader starts a shape at every g and o line
    if (options.groups) *options.groups = {};
    for (const tinyobj::shape_t& sh : shapes) {
        for (std::size_t f = 0; f < sh.mesh.indices.size() / 3; ++f)
            face_material.push_back(f < sh.mesh.material_ids.size() ? sh.mesh.material_ids[f] : -1);
        if (options.groups && !sh.mesh.indices.empty()) {
            const auto [g, fresh] = group_of.emplace(sh.name, std::uint32_t(options.groups->names.size()));
            if (fresh) options.groups->names.push_back(sh.name);
            options.groups->of_triangle.insert(options.groups->of_triangle.end(), sh.mesh.indices.size() / 3, g->second);
        }
        for (const tinyobj::index_t& ix : sh.mesh.indices) {
            // Every index a face gives must name an element of the file
            // (tinyobjloader only warns, with the line: that is the message).
            const char* missing =
                ix.vertex_index < 0 || 3 * std::size_t(ix.vertex_index) + 2 >= at.vertices.size() ? "a vertex"
                : ix.normal_index < -1 || (ix.normal_index >= 0 && 3 * std::size_t(ix.normal_index) + 2 >= at.normals.size())
                    ? "a normal"
                : ix.texcoord_index < -1 ||
                        (ix.texcoord_index >= 0 && 2 * std::size_t(ix.texcoord_index) + 1 >= at.texcoords.size())
                    ? "a texture coordinate"
                    : nullptr;
            if (missing) {
                error.message = std::string("face refers to ") + missing + " that does not exist";
                const std::size_t at_line = warn.find("out of bounds (line ");
                if (at_line != std::string::npos) {
                    const std::size_t end = warn.find(')', at_line);
                    std::string line = warn.substr(at_line + 15, end == std::string::npos ? 0 : end - at_line - 15);
                    while (!line.empty() && line.back() == '.') line.pop_back();
                    error.message += " (" + line + ")";
                }
                out = TriMesh{};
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
                        // OBJ's v grows upwards; meshes hold glTF's (v down).
                        const float* t = &at.texcoords[2 * std::size_t(ix.texcoord_index)];
                        out.uvs.emplace_back(t[0], 1.0f - t[1]);
                    } else {
                        out.uvs.emplace_back(0.0f, 0.0f);
                    }
                }
            }
            out.indices.push_back(it->second);
        }
    }
    if (out.positions.size() > options.max_vertices) {  // (position, normal, uv) triples
        error = {"more than " + std::to_string(options.max_vertices) +
                     " distinct vertices (the asset vertex limit, raise it with --max-asset-vertices)",
                 true};
        out = TriMesh{};
        return false;
    }
    for (const glm::vec3& p : out.positions)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
            error.message = "vertex coordinates are not finite numbers";
            out = TriMesh{};
            return false;
        }
    if (!has_normals) geometry::compute_normals(out);
    for (glm::vec3& n : out.normals) n = geometry::unit_or(n, glm::vec3(0, 1, 0));
    parts = split_by_material(out, face_material, materials, folder);
    set_obj_polygons(text, out, parts, materials, face_material);
    for (std::size_t k = 0; k < parts.size(); ++k) {
        const Material& m = parts[k].material;
        if (!m.texture_file.empty() && !path_within(m.texture_file, roots)) {
            error = {"its texture '" + m.texture + "' is outside the folders assets may be read from (" +
                         roots_text(roots) + "); refused",
                     true};
            out = TriMesh{};
            parts.clear();
            return false;
        }
    }
    return true;
}

bool load_gltf_asset(const std::string& path, TriMesh& out, std::vector<AssetPart>& parts, AssetError& error,
                     const AssetReadOptions& options) {
    Model model;
    int default_material = -1;
    Diagnostics diags;
    out = TriMesh{};
    parts.clear();
    error = {};
    AssetReadOptions confined = options;
    confined.allowed_roots = side_file_roots(options, path);
    if (!read_gltf_model(path, model, default_material, diags, confined, error.refused)) {
        for (const Diagnostic& d : diags.all())
            if (d.severity == Severity::Error) error.message += (error.message.empty() ? "" : "; ") + d.message;
        if (error.message.empty()) error.message = "cannot read glTF file";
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
        error.message = "the default scene has no triangles";
        return false;
    }
    if (vertices > options.max_vertices) {
        error = {"the flattened scene has " + std::to_string(vertices) + " vertices, more than " +
                     std::to_string(options.max_vertices) +
                     " (the asset vertex limit, raise it with --max-asset-vertices)",
                 true};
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
    std::map<std::string, std::uint32_t> group_of;  // a node's name (else its mesh's) -> group
    if (options.groups) *options.groups = {};
    for (const Leaf& leaf : model.leaves) {
        if (leaf.mesh < 0) continue;
        const TriMesh& src = model.meshes[std::size_t(leaf.mesh)];
        if (options.groups) {
            const std::string& name = leaf.rule < model.names.size() ? model.names[leaf.rule] : std::string();
            const auto [g, fresh] = group_of.emplace(name, std::uint32_t(options.groups->names.size()));
            if (fresh) options.groups->names.push_back(name);
            options.groups->of_triangle.insert(options.groups->of_triangle.end(), src.indices.size() / 3, g->second);
        }
        const glm::dmat4 xf(leaf.transform);
        const glm::dmat3 linear(xf);
        const double det = glm::determinant(linear);
        TriMesh m;
        m.positions.reserve(src.positions.size());
        for (const glm::vec3& p : src.positions) {
            const glm::vec3 q(xf * glm::dvec4(glm::dvec3(p), 1.0));
            if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) {
                error.message = "a node transform takes a vertex to a non-finite position";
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
            geometry::compute_normals(m);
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
            // Each face's image upright: v = 0 (glTF: the image's top) at the top edge.
            m.uvs.emplace_back(0.5f * (k[0] + 1), 0.5f * (1 - k[1]));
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

namespace {

/// Is triangle t of `m` numerically degenerate: an edge shorter than `tol`,
/// or twice its area below 1e-6 of its longest edge squared (a corner angle
/// of about 1e-6 radians or less)?
bool degenerate_triangle(const TriMesh& m, std::size_t t, double tol) {
    const glm::dvec3 a(m.positions[m.indices[3 * t]]), b(m.positions[m.indices[3 * t + 1]]),
        c(m.positions[m.indices[3 * t + 2]]);
    const double ab = glm::length(b - a), bc = glm::length(c - b), ca = glm::length(a - c);
    if (std::min({ab, bc, ca}) < tol) return true;
    const double longest = std::max({ab, bc, ca});
    return glm::length(glm::cross(b - a, c - a)) < 1e-6 * longest * longest;
}

/// The triangles of `m` kept by numericalCleanup, as a flag per triangle;
/// false when every one is kept.
bool cleanup_drops(const TriMesh& m, double tol, std::vector<char>& keep) {
    const std::size_t n = m.indices.size() / 3;
    keep.assign(n, 1);
    bool any = false;
    for (std::size_t t = 0; t < n; ++t)
        if (degenerate_triangle(m, t, tol)) keep[t] = 0, any = true;
    return any;
}

void keep_triangles(TriMesh& m, const std::vector<char>& keep) {
    std::vector<std::uint32_t> idx;
    idx.reserve(m.indices.size());
    for (std::size_t t = 0; t < keep.size(); ++t)
        if (keep[t]) idx.insert(idx.end(), m.indices.begin() + std::ptrdiff_t(3 * t), m.indices.begin() + std::ptrdiff_t(3 * t + 3));
    m.indices = std::move(idx);
}

}  // namespace

std::shared_ptr<const Asset> AssetLibrary::get_cleaned(const std::string& path, SourceLoc loc, Diagnostics& diags) {
    {
        std::lock_guard lock(mutex_);
        auto it = cleaned_.find(path);
        if (it != cleaned_.end()) return it->second;
    }
    std::shared_ptr<const Asset> raw = get(path, loc, diags);
    std::shared_ptr<const Asset> out = raw;
    if (raw && !raw->bounds.empty()) {
        const double tol = 1e-6 * glm::length(glm::dvec3(raw->bounds.size()));
        std::vector<char> keep;
        if (cleanup_drops(raw->mesh, tol, keep)) {
            auto a = std::make_shared<Asset>(*raw);
            keep_triangles(a->mesh, keep);
            if (a->groups.of_triangle.size() == keep.size()) {
                std::vector<std::uint32_t> g;
                for (std::size_t t = 0; t < keep.size(); ++t)
                    if (keep[t]) g.push_back(a->groups.of_triangle[t]);
                a->groups.of_triangle = std::move(g);
            }
            for (AssetPart& part : a->parts) {
                std::vector<char> pk;
                if (cleanup_drops(part.mesh, tol, pk)) keep_triangles(part.mesh, pk);
            }
            // A cleaned asset is other geometry: its levels are cached apart.
            a->hash = fnv1a64(std::to_string(a->hash) + ":numericalCleanup");
            out = std::move(a);
        }
    }
    std::lock_guard lock(mutex_);
    return cleaned_.emplace(path, out).first->second;
}

std::shared_ptr<const Asset> AssetLibrary::get(const std::string& path, SourceLoc loc, Diagnostics& diags) {
    {
        std::lock_guard lock(mutex_);
        auto it = cache_.find(path);
        if (it != cache_.end()) return it->second;
    }
    auto asset = std::make_shared<Asset>();
    std::string error;
    bool refused = false;  // a limit or confinement: an error, not a warning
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
        const std::string ext = lower_extension(asset->path);
        AssetReadOptions options;
        options.max_bytes = max_bytes_;
        options.max_vertices = max_vertices_;
        options.allowed_roots = allowed_;
        options.files_read = &asset->files;
        options.groups = &asset->groups;
        std::string text;
        AssetError why;
        std::uint64_t size = 0;
        std::string kind;
        if (probe_input_file(asset->path, size, kind) == InputStatus::Missing) {
            error = "asset '" + path + "' not found (looked for " + asset->path + "); nothing inserted";
        } else if (ext != ".obj" && ext != ".gltf" && ext != ".glb") {
            error = "asset '" + path + "': unsupported format '" + ext + "' (use .obj, .gltf or .glb); nothing inserted";
        } else if (!read_limited(asset->path, max_bytes_, "asset '" + path + "'", text, why)) {
            error = why.message + "; nothing inserted";
            refused = why.refused;
        } else {
            asset->files.insert(asset->files.begin(), asset->path);
            asset->hash = fnv1a64(text);
            if (ext == ".obj") {
                if (!load_obj_text(asset->path, text, asset->mesh, asset->parts, why, options)) {
                    error = "asset '" + path + "' cannot be read: " + why.message + "; nothing inserted";
                    refused = why.refused;
                }
            } else if (text = {}; !load_gltf_asset(asset->path, asset->mesh, asset->parts, why, options)) {
                error = "asset '" + path + "' cannot be read: " + why.message + "; nothing inserted";
                refused = why.refused;
            } else {
                // A .gltf may keep its buffers in other files: hash what was read too.
                asset->hash = geometry::content_hash(asset->mesh, asset->hash);
            }
        }
    }
    std::shared_ptr<const Asset> result;
    if (error.empty()) {
        for (const glm::vec3& p : asset->mesh.positions) asset->bounds.extend(vec3(p));
        result = asset;
    } else if (refused) {
        diags.error(loc, error);
    } else {
        diags.warning(loc, error);
    }
    std::lock_guard lock(mutex_);
    return cache_.emplace(path, result).first->second;
}

std::string AssetLibrary::texture_file(const std::string& path, SourceLoc loc, Diagnostics& diags) {
    if (path.empty()) return {};
    {
        std::lock_guard lock(mutex_);
        auto it = texture_files_.find(path);
        if (it != texture_files_.end()) return it->second;
    }
    std::string file = resolve(path);
    if (path.rfind("builtin:", 0) == 0) {
        diags.warning(loc, "texture '" + path + "' is a CityEngine built-in image, which proclod does not have; "
                           "the material keeps only its name");
        file.clear();
    } else if (!path_within(file, allowed_)) {
        diags.error(loc, "texture '" + path + "' is outside the folders assets may be read from (" +
                             roots_text(allowed_) + "); refused");
        file.clear();
    } else {
        std::uint64_t size = 0;
        std::string why;
        const std::string ext = lower_extension(file);
        const InputStatus status = probe_input_file(file, size, why);
        if (status == InputStatus::Missing) {
            diags.warning(loc, "texture '" + path + "' not found (looked for " + file +
                                   "); the material keeps only its name");
            file.clear();
        } else if (status != InputStatus::Ok) {
            diags.warning(loc, "texture '" + path + "' (" + file + ") " + why + "; the material keeps only its name");
            file.clear();
        } else if (ext != ".png" && ext != ".jpg" && ext != ".jpeg") {
            diags.warning(loc, "texture '" + path + "': unsupported image format '" + ext +
                                   "' (use .png or .jpg); the material keeps only its name");
            file.clear();
        }
    }
    std::lock_guard lock(mutex_);
    return texture_files_.emplace(path, std::move(file)).first->second;
}

}  // namespace proclod
