// Model writers staged instead of written (StagedFiles, core/files.hpp), so
// that the files of several outputs (every frame of a run) appear together.
#pragma once

#include "core/files.hpp"
#include "proclod/io.hpp"

namespace proclod {

/// write_gltf and write_obj, staged in `out` instead of written: every file
/// refers to the others by their target names (an OBJ's mtllib names the
/// MTL it is staged with), so they are right once `out` is committed.
bool stage_gltf(const Model& model, const std::string& path, StagedFiles& out, Diagnostics& diags,
                const GltfOptions& options = {});
bool stage_obj(const Model& model, const std::string& path, StagedFiles& out, Diagnostics& diags);
/// write_model, staged in `out` (see stage_obj).
bool stage_model(const Model& model, const std::string& path, StagedFiles& out, Diagnostics& diags,
                 const GltfOptions& gltf = {});

}  // namespace proclod
