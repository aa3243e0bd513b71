// Wavefront OBJ + MTL writer (the de-facto format as documented by Wavefront's
// "Advanced Visualizer" appendix; PBR lines Pr/Pm as in the common extension).
//
// OBJ has no instancing and no node transforms, so each leaf's mesh is written
// out in world space as its own object ("o Rule_index"), with its material.
// Indices in OBJ are global and 1-based, so each leaf's faces are offset by
// the vertices written before it. Text is formatted with std::to_chars into one
// buffer: a city is tens of millions of lines.
//
// A material's texture_file (an image to use, e.g. a baked impostor) becomes
// its map_Kd, as a path relative to the .mtl's folder when one exists, else
// absolute; alpha-tested materials also get it as map_d. Without one, map_Kd
// is the colormap path as written in the rules. The normal, emissive,
// metallic and roughness maps become norm, map_Ke, map_Pm and map_Pr; the
// emissive colour Ke. Texture coordinates are written with OBJ's v up.
#include "proclod/io.hpp"
#include "io/stage.hpp"
#include "core/files.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <new>
#include <unordered_map>

namespace proclod {

namespace {

// Non-finite values never get here (check_model_numbers refuses the model);
// 0 only guards against a bug.
void append_float(std::string& out, float v) {
    if (!std::isfinite(v) || v == 0.0f) v = 0.0f;  // also turns -0 into 0
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, r.ptr);
}

void append_uint(std::string& out, std::uint64_t v) {
    char buf[24];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, r.ptr);
}

void append_vec(std::string& out, const char* tag, const float* v, int n) {
    out += tag;
    for (int k = 0; k < n; ++k) {
        out += ' ';
        append_float(out, v[k]);
    }
    out += '\n';
}

// OBJ statements end at whitespace: names must not contain any.
std::string obj_name(std::string name) {
    for (char& c : name)
        if (c == ' ' || c == '\t' || c == '\n' || c == '\r') c = '_';
    return name.empty() ? std::string("unnamed") : name;
}

std::string material_name(const Model& model, std::uint32_t material) {
    return material < model.materials.size() ? "material_" + std::to_string(material) : std::string("default");
}

// The image file as the .mtl in `mtl_dir` refers to it: relative to that
// folder when there is a relative path (not across Windows drives), else
// absolute. Generic separators ('/'), which every OBJ reader takes.
std::string texture_reference(const std::string& file, const std::filesystem::path& mtl_dir) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path target = fs::absolute(file, ec).lexically_normal();
    if (ec || target.empty()) return file;
    const fs::path dir = fs::absolute(mtl_dir.empty() ? fs::path(".") : mtl_dir, ec).lexically_normal();
    if (ec) return target.generic_string();
    const fs::path relative = target.lexically_relative(dir);
    return (relative.empty() ? target : relative).generic_string();
}

// OBJ statements end at the line: a path must not contain a line break.
std::string one_line(std::string text) {
    for (char& c : text)
        if (c == '\n' || c == '\r') c = '_';
    return text;
}

std::string mtl_text(const Model& model, bool needs_default, const std::filesystem::path& mtl_dir,
                     Diagnostics& diags) {
    std::string out = "# proclod\n";
    // texture_file -> its map_Kd text, empty when the file is not there
    // (reported once per file; the colormap path is used instead).
    std::unordered_map<std::string, std::string> reference_of_file;
    const auto reference = [&](const std::string& file) -> const std::string& {
        const auto [it, inserted] = reference_of_file.try_emplace(file);
        if (!inserted) return it->second;
        std::error_code ec;
        if (std::filesystem::is_regular_file(file, ec)) it->second = one_line(texture_reference(file, mtl_dir));
        else diags.warning({}, "texture file '" + file + "' " +
                                   (std::filesystem::exists(file, ec) ? "is not a regular file" : "does not exist") +
                                   "; material written without it");
        return it->second;
    };
    const auto write = [&](const std::string& name, const Material& m) {
        out += "\nnewmtl " + name + "\n";
        append_vec(out, "Kd", &m.color.x, 3);
        append_vec(out, "d", &m.color.w, 1);
        append_vec(out, "Pm", &m.metallic, 1);
        append_vec(out, "Pr", &m.roughness, 1);
        if (m.emissive != glm::vec3(0.0f)) append_vec(out, "Ke", &m.emissive.x, 3);
        out += "illum 2\n";
        // The other channels, as the PBR extension of MTL names them.
        for (const auto& [statement, file] : {std::pair<const char*, const std::string*>{"norm", &m.normal_file},
                                              {"map_Ke", &m.emissive_file}, {"map_Pm", &m.metallic_file},
                                              {"map_Pr", &m.roughness_file}})
            if (!file->empty() && !reference(*file).empty()) out += std::string(statement) + " " + reference(*file) + "\n";
        // CGA's opacitymap is MTL's map_d (the OBJ format has the slot glTF lacks).
        const bool opacity = !m.opacity_file.empty() && !reference(m.opacity_file).empty();
        if (opacity) out += "map_d " + reference(m.opacity_file) + "\n";
        const std::string& map = !m.texture_file.empty() && !reference(m.texture_file).empty()
                                     ? reference(m.texture_file)
                                     : m.texture;
        if (map.empty()) return;
        if (opacity) {
            out += "map_Kd " + map + "\n";
            return;
        }
        out += "map_Kd " + map + "\n";
        if (m.alpha_mask) out += "map_d " + map + "\n";  // alpha-tested by the map's alpha
    };
    for (std::size_t i = 0; i < model.materials.size(); ++i)
        write(material_name(model, static_cast<std::uint32_t>(i)), model.materials[i]);
    if (needs_default) write("default", Material{});
    return out;
}

// Whether every index refers to a vertex; reports the mesh when not.
bool indices_valid(const TriMesh& mesh, std::size_t mesh_index, Diagnostics& diags) {
    for (std::uint32_t i : mesh.indices) {
        if (i >= mesh.positions.size()) {
            diags.error({}, "internal: mesh " + std::to_string(mesh_index) + " has vertex index " +
                                std::to_string(i) + " but " + std::to_string(mesh.positions.size()) +
                                " vertices");
            return false;
        }
    }
    return true;
}

void append_corner(std::string& out, std::uint64_t base, std::uint32_t i, bool uv, bool normal) {
    const std::uint64_t n = base + i + 1;
    append_uint(out, n);
    if (!uv && !normal) return;
    out += '/';
    if (uv) append_uint(out, n);
    if (!normal) return;
    out += '/';
    append_uint(out, n);
}

// One leaf in world space. `base` is the number of vertices written so far.
void append_leaf(std::string& out, const Model& model, std::size_t index, const Leaf& leaf, std::uint64_t& base) {
    const TriMesh& mesh = model.meshes[static_cast<std::size_t>(leaf.mesh)];
    const std::string rule = leaf.rule < model.names.size() ? model.names[leaf.rule] : "leaf";
    out += "o " + obj_name(rule) + "_" + std::to_string(index) + "\n";
    out += "usemtl " + material_name(model, leaf.material) + "\n";

    const glm::mat4& m = leaf.transform;
    for (const glm::vec3& p : mesh.positions) {
        const glm::vec3 w(m * glm::vec4(p, 1.0f));
        append_vec(out, "v", &w.x, 3);
    }
    const bool uv = mesh.uvs.size() == mesh.positions.size();
    if (uv)
        for (const glm::vec2& t : mesh.uvs) {
            // Meshes hold glTF's v (down); OBJ's grows upwards.
            const glm::vec2 obj(t.x, 1.0f - t.y);
            append_vec(out, "vt", &obj.x, 2);
        }
    const glm::mat3 linear(m);
    const float det = glm::determinant(linear);
    const bool normal = mesh.normals.size() == mesh.positions.size() && det != 0.0f && std::isfinite(det);
    if (normal) {
        // Normals transform by the inverse transpose, which keeps them
        // perpendicular to the surface under non-uniform scale.
        const glm::mat3 normal_matrix = glm::transpose(glm::inverse(linear));
        for (const glm::vec3& n : mesh.normals) {
            glm::vec3 w = normal_matrix * n;
            const float len = glm::length(w);
            if (len > 0.0f) w /= len;
            append_vec(out, "vn", &w.x, 3);
        }
    }
    // A mirroring transform turns counter-clockwise faces clockwise: swap
    // two corners so front faces stay front faces once baked to world space.
    const bool mirrored = det < 0.0f;
    for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
        const std::uint32_t a = mesh.indices[i];
        const std::uint32_t b = mesh.indices[i + (mirrored ? 2 : 1)];
        const std::uint32_t c = mesh.indices[i + (mirrored ? 1 : 2)];
        out += "f ";
        append_corner(out, base, a, uv, normal);
        out += ' ';
        append_corner(out, base, b, uv, normal);
        out += ' ';
        append_corner(out, base, c, uv, normal);
        out += '\n';
    }
    base += mesh.positions.size();
}

std::string obj_text(const Model& model, const std::string& mtl_file, Diagnostics& diags) {
    std::string out = "# proclod\nmtllib " + mtl_file + "\n";
    std::vector<int> valid(model.meshes.size(), -1);  // -1 unknown, 0 no, 1 yes
    std::uint64_t base = 0;
    for (std::size_t i = 0; i < model.leaves.size(); ++i) {
        const Leaf& leaf = model.leaves[i];
        if (leaf.mesh < 0) continue;  // nothing to draw
        const auto mesh = static_cast<std::size_t>(leaf.mesh);
        if (mesh >= model.meshes.size()) {
            diags.error({}, "internal: leaf " + std::to_string(i) + " refers to mesh " + std::to_string(mesh) +
                                " of " + std::to_string(model.meshes.size()));
            continue;
        }
        if (valid[mesh] < 0) valid[mesh] = indices_valid(model.meshes[mesh], mesh, diags) ? 1 : 0;
        if (valid[mesh] == 1 && !model.meshes[mesh].indices.empty()) append_leaf(out, model, i, leaf, base);
    }
    return out;
}

}  // namespace

bool stage_obj(const Model& model, const std::string& path, StagedFiles& out, Diagnostics& diags) {
    try {
        if (!check_model_numbers(model, path, diags)) return false;
        const int errors = diags.error_count();
        // Named after the OBJ's own target, whatever temporary name the OBJ
        // is written under first.
        const std::filesystem::path mtl_path = std::filesystem::path(path).replace_extension(".mtl");
        bool needs_default = false;
        for (const Leaf& leaf : model.leaves) needs_default = needs_default || leaf.material >= model.materials.size();
        const std::string obj = obj_text(model, mtl_path.filename().string(), diags);
        const std::string mtl = mtl_text(model, needs_default, mtl_path.parent_path(), diags);
        if (diags.error_count() > errors) {
            diags.error({}, "cannot write '" + path + "': the model has errors (above); nothing written");
            return false;
        }
        // The MTL first: it is renamed into place before the OBJ that names it.
        return out.add(mtl_path.string(), {mtl}, diags) && out.add(path, {obj}, diags);
    } catch (const std::bad_alloc&) {
        diags.error({}, "cannot write '" + path + "': out of memory");
        return false;
    }
}

bool write_obj(const Model& model, const std::string& path, Diagnostics& diags) {
    StagedFiles staged;
    return stage_obj(model, path, staged, diags) && staged.commit(diags);
}

}  // namespace proclod
