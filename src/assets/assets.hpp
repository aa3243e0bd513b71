// Asset library: loads inserted geometry (OBJ; builtin primitives) once and
// shares it between every instance and thread.
#pragma once

#include "proclod/diagnostics.hpp"
#include "proclod/geometry.hpp"
#include "proclod/model.hpp"

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

namespace proclod {

/// The triangles of an asset that share one material (OBJ usemtl).
struct AssetPart {
    TriMesh mesh;
    Material material;
    bool has_material = false;  ///< false: the inserting shape's material applies
};

struct Asset {
    std::string path;        ///< resolved file path (or "builtin:...")
    TriMesh mesh;            ///< all triangles with normals (computed when missing)
    /// The same triangles split by material, in first-use order; one part
    /// without material when the file names none.
    std::vector<AssetPart> parts;
    Box3 bounds;             ///< of mesh positions
    std::uint64_t hash = 0;  ///< content hash of the file (FNV-1a 64)
};

class AssetLibrary {
public:
    /// `root`: directory relative asset paths are resolved against.
    explicit AssetLibrary(std::string root) : root_(root), allowed_{std::move(root)} {}
    /// Assets are read only from under `allowed` (see path_within).
    AssetLibrary(std::string root, std::vector<std::string> allowed)
        : root_(std::move(root)), allowed_(std::move(allowed)) {}

    /// The asset for `path` as written in the rules, or null when it cannot be
    /// read (reported once, as a warning, at `loc`).
    std::shared_ptr<const Asset> get(const std::string& path, SourceLoc loc, Diagnostics& diags);

    /// Resolves a path as written in the rules to a file path.
    std::string resolve(const std::string& path) const;

private:
    std::string root_;
    std::vector<std::string> allowed_;
    std::mutex mutex_;
    std::unordered_map<std::string, std::shared_ptr<const Asset>> cache_;
};

/// Reads an OBJ file into a triangle mesh (polygons fan-triangulated, normals
/// computed where the file has none). Returns false with `error` set on failure.
bool load_obj(const std::string& path, TriMesh& out, std::string& error);
/// The same, also splitting the triangles by MTL material into `parts`
/// (colours: Kd linear, d opacity, Ns -> roughness, map_Kd texture).
bool load_obj(const std::string& path, TriMesh& out, std::vector<AssetPart>& parts, std::string& error);
/// Reads a glTF 2.0 file (.glb or .gltf) as an asset: the default scene's
/// triangles flattened into the file's frame (node transforms applied), split
/// into one part per material in first-use order; primitives without a
/// material make a part without material. Returns false with `error` set on failure.
bool load_gltf_asset(const std::string& path, TriMesh& out, std::vector<AssetPart>& parts, std::string& error);

std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t h = 1469598103934665603ull);

}  // namespace proclod
