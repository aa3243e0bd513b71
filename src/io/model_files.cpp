// Model files by extension: written as glTF or OBJ, read back from glTF
// (the glTF reader itself is the asset room's).
#include "proclod/io.hpp"
#include "io/stage.hpp"

#include "assets/gltf_reader.hpp"
#include "core/paths.hpp"

#include <cmath>
#include <filesystem>
#include <limits>

namespace proclod {

namespace {

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool finite(const glm::vec2& v) { return std::isfinite(v.x) && std::isfinite(v.y); }

// What a mesh holds that is not finite, or nullptr.
const char* nonfinite_part(const TriMesh& mesh) {
    for (const glm::vec3& p : mesh.positions)
        if (!finite(p)) return "a vertex position";
    for (const glm::vec3& n : mesh.normals)
        if (!finite(n)) return "a normal";
    for (const glm::vec2& t : mesh.uvs)
        if (!finite(t)) return "a texture coordinate";
    return nullptr;
}

}  // namespace

bool check_model_numbers(const Model& model, const std::string& path, Diagnostics& diags) {
    // Per mesh once: its own numbers and its box (the world check below
    // transforms the box's corners: an affine map keeps every vertex inside
    // the corners' hull, so finite corners mean finite vertices).
    std::vector<signed char> state(model.meshes.size(), -1);  // -1 unknown, 0 bad, 1 good
    std::vector<glm::dvec3> lo(model.meshes.size()), hi(model.meshes.size());
    constexpr double kFloatMax = std::numeric_limits<float>::max();
    const auto fail = [&](std::size_t leaf_index, const Leaf& leaf, const std::string& what) {
        const std::string rule = leaf.rule < model.names.size() ? " (rule " + model.names[leaf.rule] + ")" : "";
        diags.error({}, "cannot write '" + path + "': leaf " + std::to_string(leaf_index) + rule + " has " + what +
                            " that is infinite or NaN (non-finite geometry); nothing written");
        return false;
    };
    for (std::size_t i = 0; i < model.leaves.size(); ++i) {
        const Leaf& leaf = model.leaves[i];
        if (leaf.mesh < 0 || std::size_t(leaf.mesh) >= model.meshes.size()) continue;
        const auto m = std::size_t(leaf.mesh);
        const TriMesh& mesh = model.meshes[m];
        if (state[m] < 0) {
            const char* bad = nonfinite_part(mesh);
            state[m] = bad ? 0 : 1;
            if (bad) return fail(i, leaf, bad);
            glm::dvec3 a(std::numeric_limits<double>::max()), b(-std::numeric_limits<double>::max());
            for (const glm::vec3& p : mesh.positions) {
                a = glm::min(a, glm::dvec3(p));
                b = glm::max(b, glm::dvec3(p));
            }
            lo[m] = a;
            hi[m] = b;
        }
        const glm::mat4& t = leaf.transform;
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r)
                if (!std::isfinite(t[c][r])) return fail(i, leaf, "a transform");
        if (mesh.positions.empty()) continue;
        const glm::dmat4 dt(t);
        for (int corner = 0; corner < 8; ++corner) {
            const glm::dvec3 p((corner & 1) ? hi[m].x : lo[m].x, (corner & 2) ? hi[m].y : lo[m].y,
                               (corner & 4) ? hi[m].z : lo[m].z);
            const glm::dvec4 w = dt * glm::dvec4(p, 1.0);
            if (!(std::abs(w.x) <= kFloatMax && std::abs(w.y) <= kFloatMax && std::abs(w.z) <= kFloatMax))
                return fail(i, leaf, "a vertex, placed in the world,");
        }
    }
    return true;
}

std::vector<std::string> model_side_files(const std::string& path) {
    if (lower_extension(path) != ".obj") return {};
    return {std::filesystem::path(path).replace_extension(".mtl").string()};
}

bool read_gltf(const std::string& path, Model& out, Diagnostics& diags) {
    int default_material = -1;
    bool refused = false;
    AssetReadOptions options;  // external files from the file's own folder
    options.max_bytes = kMaxGltfFileBytes;
    options.max_vertices = kMaxGltfVertices;
    return read_gltf_model(path, out, default_material, diags, options, refused);
}

bool stage_model(const Model& model, const std::string& path, StagedFiles& out, Diagnostics& diags,
                 const GltfOptions& gltf) {
    const std::string ext = lower_extension(path);
    if (ext == ".glb" || ext == ".gltf") return stage_gltf(model, path, out, diags, gltf);
    if (ext == ".obj") return stage_obj(model, path, out, diags);
    if (ext.empty())
        diags.error({}, "output file '" + path + "' has no extension (use .glb, .gltf or .obj)");
    else
        diags.error({}, "unknown output format '" + ext + "' (use .glb, .gltf or .obj)");
    return false;
}

bool write_model(const Model& model, const std::string& path, Diagnostics& diags, const GltfOptions& gltf) {
    StagedFiles staged;
    return stage_model(model, path, staged, diags, gltf) && staged.commit(diags);
}

}  // namespace proclod
