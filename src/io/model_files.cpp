// Model files by extension: written as glTF or OBJ, read back from glTF
// (the glTF reader itself is the asset room's).
#include "proclod/io.hpp"
#include "io/stage.hpp"

#include "assets/gltf_reader.hpp"
#include "core/paths.hpp"

namespace proclod {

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
