// Model writers staged instead of written (StagedFiles, core/files.hpp), so
// that the files of several outputs (every frame of a run) appear together.
#pragma once

#include "core/files.hpp"
#include "proclod/io.hpp"

namespace proclod {

/// Whether every number a writer would write for `model` is finite: the
/// vertex positions, normals and texture coordinates of every mesh a leaf
/// uses, every leaf's transform, and the leaf's geometry placed in the world
/// (as float). The first problem is reported as an error ("cannot write
/// 'PATH': ..."); the writers write nothing then, never a 0 in place of an
/// infinity.
bool check_model_numbers(const Model& model, const std::string& path, Diagnostics& diags);

/// write_gltf and write_obj, staged in `out` instead of written: every file
/// refers to the others by their target names (an OBJ's mtllib names the
/// MTL it is staged with), so they are right once `out` is committed.
/// Nothing is staged when the model cannot be written whole (an error
/// reported while building the file: non-finite numbers, bad indices).
bool stage_gltf(const Model& model, const std::string& path, StagedFiles& out, Diagnostics& diags,
                const GltfOptions& options = {});
bool stage_obj(const Model& model, const std::string& path, StagedFiles& out, Diagnostics& diags);
/// write_model, staged in `out` (see stage_obj).
bool stage_model(const Model& model, const std::string& path, StagedFiles& out, Diagnostics& diags,
                 const GltfOptions& gltf = {});
/// The side files write_model writes besides `path` (an OBJ's MTL), for the
/// callers that check outputs against each other before writing.
std::vector<std::string> model_side_files(const std::string& path);

}  // namespace proclod
