// Asset library: loads inserted geometry (OBJ; builtin primitives) once and
// shares it between every instance and thread.
#pragma once

#include "core/hash.hpp"
#include "proclod/diagnostics.hpp"
#include "proclod/geometry.hpp"
#include "proclod/model.hpp"

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

namespace proclod {

/// The triangles of an asset that share one material (OBJ usemtl).
struct AssetPart {
    TriMesh mesh;
    Material material;
    bool has_material = false;  ///< false: the inserting shape's material applies
};

/// The groups of an asset: OBJ `g` and `o` names, glTF node names (else
/// their meshes'), in first-use order (faces before any name are group ""),
/// and the group of every triangle of the asset's mesh.
struct AssetGroups {
    std::vector<std::string> names;
    std::vector<std::uint32_t> of_triangle;
};

struct Asset {
    std::string path;        ///< resolved file path (or "builtin:...")
    TriMesh mesh;            ///< all triangles with normals (computed when missing)
    /// The same triangles split by material, in first-use order; one part
    /// without material when the file names none.
    std::vector<AssetPart> parts;
    AssetGroups groups;      ///< empty for built-in assets (one group)
    Box3 bounds;             ///< of mesh positions
    std::uint64_t hash = 0;  ///< content hash of the file (FNV-1a 64)
    /// Every file read to make the asset: the file itself, then the material
    /// libraries, external buffers and images it names, in reading order.
    std::vector<std::string> files;
};

/// Limits and confinement for reading an asset file.
struct AssetReadOptions {
    std::uint64_t max_bytes = std::uint64_t(1) << 28;     ///< the asset file, and each file it names
    std::uint64_t max_vertices = std::uint64_t(1) << 24;  ///< vertices of the asset
    /// Folders the files an asset names (OBJ mtllib libraries and their map_Kd
    /// textures, glTF external buffers and images) must lie in (see
    /// path_within); empty: the asset file's own folder.
    std::vector<std::string> allowed_roots;
    /// When set, every file the asset names that is read (material libraries,
    /// external buffers and images) is appended here.
    std::vector<std::string>* files_read = nullptr;
    /// When set, the asset's groups (see AssetGroups) are written here.
    AssetGroups* groups = nullptr;
};

/// Why an asset could not be read.
struct AssetError {
    std::string message;
    /// A limit of AssetReadOptions was exceeded, or a file the asset names lies
    /// outside the allowed folders (an error), rather than a malformed file.
    bool refused = false;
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
    /// The asset of get() as i()'s numericalCleanup (its default) inserts
    /// it: triangles with an edge shorter than 1e-6 of the asset's diagonal,
    /// or a corner angle below about 1e-6 radians, are dropped (from its mesh,
    /// its parts and its groups alike). The very object get() returns when
    /// nothing is dropped; cached like it.
    std::shared_ptr<const Asset> get_cleaned(const std::string& path, SourceLoc loc, Diagnostics& diags);

    /// Resolves a path as written in the rules to a file path.
    std::string resolve(const std::string& path) const;

    /// The image file of a texture named in the rules (texture(),
    /// set(material.colormap, ...)), resolved like an asset path: the file
    /// path, or empty when there is none to use (outside the allowed folders:
    /// an error; missing, not a regular file or not PNG or JPEG: a warning;
    /// each reported once, at `loc`). Empty `path`: empty, silently.
    std::string texture_file(const std::string& path, SourceLoc loc, Diagnostics& diags);

    /// Limits on every asset read from now on (the allowed folders are the library's).
    void set_limits(std::uint64_t max_bytes, std::uint64_t max_vertices) {
        max_bytes_ = max_bytes;
        max_vertices_ = max_vertices;
    }

private:
    std::string root_;
    std::vector<std::string> allowed_;
    std::uint64_t max_bytes_ = AssetReadOptions{}.max_bytes;
    std::uint64_t max_vertices_ = AssetReadOptions{}.max_vertices;
    std::mutex mutex_;
    std::unordered_map<std::string, std::shared_ptr<const Asset>> cache_;
    std::unordered_map<std::string, std::shared_ptr<const Asset>> cleaned_;  ///< get_cleaned's, by path
    std::unordered_map<std::string, std::string> texture_files_;  ///< texture_file, by path as written
};

/// Reads an OBJ file into a triangle mesh (polygons fan-triangulated, normals
/// computed where the file has none). Returns false with `error` set on failure.
bool load_obj(const std::string& path, TriMesh& out, std::string& error);
/// The same, also splitting the triangles by MTL material into `parts`
/// (colours: Kd linear, d opacity, Ns -> roughness, map_Kd texture).
bool load_obj(const std::string& path, TriMesh& out, std::vector<AssetPart>& parts, std::string& error);
/// The same within `options`: a coordinate that is not a finite number (which
/// tinyobjloader would read as 0) is an error naming FILE:LINE:COLUMN; a
/// material library or texture outside the allowed folders is refused.
bool load_obj(const std::string& path, TriMesh& out, std::vector<AssetPart>& parts, AssetError& error,
              const AssetReadOptions& options);
/// load_obj on the file's contents `text` (already read from `path`).
bool load_obj_text(const std::string& path, const std::string& text, TriMesh& out, std::vector<AssetPart>& parts,
                   AssetError& error, const AssetReadOptions& options);
/// Reads a glTF 2.0 file (.glb or .gltf) as an asset: the default scene's
/// triangles flattened into the file's frame (node transforms applied), split
/// into one part per material in first-use order; primitives without a
/// material make a part without material. Returns false with `error` set on failure.
bool load_gltf_asset(const std::string& path, TriMesh& out, std::vector<AssetPart>& parts, std::string& error);
/// The same within `options` (external buffers and images outside the allowed
/// folders are refused).
bool load_gltf_asset(const std::string& path, TriMesh& out, std::vector<AssetPart>& parts, AssetError& error,
                     const AssetReadOptions& options);

/// Checks an OBJ text's vertex lines before tinyobjloader reads it: v, vn and
/// vt coordinates must be finite decimal numbers, vw values must fit an int,
/// and there may be at most `max_vertices` positions. The error names
/// PATH:LINE:COLUMN.
bool check_obj_vertices(const std::string& path, std::string_view text, std::uint64_t max_vertices,
                        AssetError& error);

}  // namespace proclod
