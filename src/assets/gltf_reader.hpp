// glTF 2.0 reading (tinygltf underneath): a .glb or .gltf file into a Model,
// for inserted assets (load_gltf_asset) and for models read back (read_gltf).
#pragma once

#include "assets/assets.hpp"
#include "proclod/diagnostics.hpp"
#include "proclod/model.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

namespace proclod {

/// Hard caps of the reader, whatever the caller's limits.
inline constexpr std::uintmax_t kMaxGltfFileBytes = std::uintmax_t{1} << 30;  // 1 GiB
inline constexpr std::size_t kMaxGltfVertices = std::size_t{1} << 28;

/// Reads a glTF file into `out`: one leaf per mesh primitive of every node
/// (node transforms composed), materials from baseColorFactor/alphaMode,
/// extras {rule, tags, asset, keep, level} where present (as proclod writes
/// them). `default_material` is the Model material that stands for glTF's
/// default material (primitives without one), or -1: the asset loader gives
/// such primitives the inserting shape's material. Within `options`: file
/// sizes, and external buffers and images only from under the allowed
/// folders (a refusal sets `refused`). Problems go to `diags`.
bool read_gltf_model(const std::string& path, Model& out, int& default_material, Diagnostics& diags,
                     const AssetReadOptions& options, bool& refused);

}  // namespace proclod
