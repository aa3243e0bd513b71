// The derived model: leaf products with their geometry, material and tags,
// ready for the writers.
#pragma once

#include "proclod/geometry.hpp"

#include <array>
#include <compare>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace proclod {

/// An sRGB-encoded component (0..1, as colours are written in rules and
/// images) as linear light: the piecewise IEC 61966-2-1 curve. The one
/// conversion of the project: Material::color, the renderer's overrides and
/// markers all use it (the render shader encodes its output with the inverse).
float srgb_to_linear(float c);

/// A texture map's placement: CGA's material.<map>.su, .sv (scale), .tu,
/// .tv (translation) and .rw (rotation about w = u x v, degrees), applied to
/// the map's texture coordinates (CGA's: v up) as uv' = R(rw) S(su, sv) uv +
/// (tu, tv), the order KHR_texture_transform uses (the reference does not
/// give one). The glTF writer writes it as KHR_texture_transform.
struct TextureTransform {
    float su = 1.0f, sv = 1.0f, tu = 0.0f, tv = 0.0f, rw = 0.0f;
    bool identity() const { return su == 1.0f && sv == 1.0f && tu == 0.0f && tv == 0.0f && rw == 0.0f; }
    bool operator==(const TextureTransform&) const = default;
    auto operator<=>(const TextureTransform&) const = default;
};

/// The texture maps that glTF has a place for, indexing Material::transforms.
enum TextureMap : int { kColorMap, kOpacityMap, kNormalMap, kEmissiveMap, kOcclusionMap, kMetallicMap, kRoughnessMap, kTextureMaps };

struct Material {
    /// Name from the asset's material library (MTL `newmtl`, glTF material
    /// name); empty for the materials the rules make. The glTF writer names
    /// materials after it.
    std::string name;
    glm::vec4 color{1.0f, 1.0f, 1.0f, 1.0f};  ///< linear RGBA, alpha = opacity
    float metallic = 0.0f;
    float roughness = 0.8f;
    std::string texture;  ///< colormap path as written in the rules, may be empty
    /// Image file to embed as the base colour texture (writers embed it when
    /// it exists; empty: none). Impostors set it to the baked image.
    std::string texture_file;
    /// The encoded (PNG or JPEG) base colour image when it is no file of its
    /// own: an image embedded in a glTF file that was read back. Null
    /// otherwise. Writers embed it and the renderer draws it when
    /// texture_file is empty.
    std::shared_ptr<const std::string> texture_image;
    /// The image files of the other texture channels that glTF has a slot
    /// for (CGA's material.normalmap, emissivemap, occlusionmap, metallicmap
    /// and roughnessmap), resolved like texture_file; empty: none. The glTF
    /// writer embeds them as normalTexture, emissiveTexture,
    /// occlusionTexture and metallicRoughnessTexture.
    std::string normal_file, emissive_file, occlusion_file, metallic_file, roughness_file;
    glm::vec3 emissive{0.0f, 0.0f, 0.0f};  ///< linear emissive colour (glTF emissiveFactor)
    bool alpha_mask = false;  ///< alpha-tested (glTF alphaMode MASK at alpha_cutoff)
    float alpha_cutoff = 0.5f;  ///< CGA's material.opacitymap.cutoff (glTF alphaCutoff)
    /// CGA's material.opacitymap, resolved like texture_file (empty: none).
    /// glTF has no opacity slot; as the CGA reference maps it, it is the base
    /// colour texture's alpha: the glTF writer embeds the colour map with its
    /// alpha multiplied by this map's (its alpha channel, else its luminance).
    std::string opacity_file;
    /// Each map's placement (material.<map>.su ... .rw), by TextureMap.
    std::array<TextureTransform, kTextureMaps> transforms{};

    bool operator==(const Material&) const = default;
};

/// One leaf product of the derivation (a node in the glTF output).
struct Leaf {
    std::uint32_t rule = 0;     ///< index into Model::names: the rule (shape symbol) that made it
    std::uint32_t tags = 0;     ///< index into Model::tag_sets
    std::int32_t mesh = -1;     ///< index into Model::meshes; -1 = no geometry
    std::uint32_t material = 0; ///< index into Model::materials
    std::int32_t asset = -1;    ///< index into Model::assets when the mesh is an inserted asset
    glm::mat4 transform{1.0f};  ///< mesh frame -> world (identity for geometry stored in world space)
    float keep = -1.0f;         ///< LoD keep factor, -1 when no LoD was applied
    /// LoD level (of the configuration's levels) of a Full or Reduced form,
    /// -1 for an impostor and when no LoD was applied.
    std::int32_t level = -1;
    /// Model::lod_groups index for a product of InsertLoD (its mesh is the
    /// full asset; a frame picks the level), -1 for everything else.
    std::int32_t lod_group = -1;
    /// An asset with several materials is one leaf per material part, all
    /// with the same transform: this is part `part` of `parts`.
    std::uint16_t part = 0;
    std::uint16_t parts = 1;
    /// What a LoD frame made of an InsertLoD product: the one encoding of a
    /// LoD form, for leaves, draw batches and a frame's choice per group
    /// (with a level for Full and Reduced). None: no LoD applied. Culled: the
    /// frame shows nothing of it, so no leaf or draw batch ever has it.
    enum class LodKind : std::uint8_t { None, Full, Reduced, Impostor, Culled };
    LodKind lod_kind = LodKind::None;
    /// Index of the lot (in the order the lots were given) whose derivation
    /// made this leaf; the glTF writer merges a lot's geometry by it.
    std::uint32_t lot = 0;
};

/// The shape a ConditionalLoD ran on (paper §5.1): the products of the
/// InsertLoD commands below it share its keep factor. Camera independent.
struct LodGroup {
    vec3 center{0.0};   ///< world-space centre of the scope box
    vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};  ///< unit world directions of scope x, y, z
    vec3 half_size{0.0};
    std::uint32_t tags = 0;  ///< tag set of the shape (Model::tag_sets index)
    std::uint32_t rule = 0;  ///< Model::names id of the rule it ran in
};

/// A shape that a Focus labelled: its tag and world bounding box (the
/// "focused products" SemanticDist_LoD measures distance to).
struct FocusHit {
    std::uint32_t tag = 0;  ///< Model::names id of the focus label
    Box3 box;
};

/// The values report(key, value) collected under one key over the whole run.
struct ReportStats {
    std::uint64_t n = 0;  ///< numeric values (floats, and bools as 0 or 1)
    double sum = 0.0;     ///< their sum, per lot in derivation order, lots in lot order
    double min = 0.0;     ///< (when n > 0)
    double max = 0.0;
    /// String values: how often each was reported.
    std::map<std::string, std::uint64_t> strings;

    /// Adds a numeric value.
    void add(double v) {
        min = n == 0 || v < min ? v : min;
        max = n == 0 || v > max ? v : max;
        sum += v;
        ++n;
    }
    /// Adds what `other` collected after this (the merge of two lots).
    void merge(const ReportStats& other);
};

/// One print(value): where it ran ("file:line:col") and str(value).
struct PrintRecord {
    std::string at;
    std::string text;
};

/// Counters reported in the stats JSON.
struct ModelStats {
    std::uint64_t shapes = 0;        ///< every shape the derivation created
    double seconds = 0.0;            ///< wall time of the derivation
    std::map<std::string, ReportStats> reports;  ///< report(key, value), by key
    std::vector<PrintRecord> prints;             ///< print(value), in derivation order (lots in lot order)
};

struct Model {
    std::vector<std::string> names;                    ///< rule and tag names
    std::vector<std::vector<std::uint32_t>> tag_sets;  ///< sorted indices into names
    std::vector<TriMesh> meshes;        ///< asset meshes appear once, shared by instances
    std::vector<Material> materials;    ///< deduplicated
    std::vector<std::string> assets;    ///< asset paths as written in the rules
    std::vector<std::uint64_t> asset_hashes;  ///< content hash per Model::assets entry
    /// Every file read to make the inserted assets (asset files, their
    /// material libraries, external buffers and images), each once.
    std::vector<std::string> asset_files;
    /// Per mesh: a content key for asset meshes (asset hash and part), 0 for
    /// geometry made by the rules. Names the mesh's reduced levels.
    std::vector<std::uint64_t> mesh_keys;
    std::vector<LodGroup> lod_groups;
    std::vector<FocusHit> focus_hits;
    std::vector<Leaf> leaves;
    ModelStats stats;

    /// The Model::names id of `name`, or -1.
    int find_name_id(const std::string& name) const;
    /// Triangles of all leaves (an instanced mesh counts once per instance).
    std::uint64_t triangle_count() const;
    /// Faces of all leaves as generated, before triangulation (TriMesh::polygons;
    /// a mesh without a count counts its triangles), per instance.
    std::uint64_t face_count() const;
    /// Vertices of all leaves: each leaf's mesh shares its vertices (distinct
    /// positions), nothing is merged across leaves; per instance.
    std::uint64_t vertex_count() const;
    /// World-space bounding box of all leaves.
    Box3 bounds() const;
};

}  // namespace proclod
