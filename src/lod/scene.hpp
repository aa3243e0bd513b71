// A LoD scene: the model derived once from the rewritten rules, with the
// camera-independent data the criteria need (paper §6: "derive once, then
// re-evaluate ConditionalLoD per frame"). Per frame, each ConditionalLoD
// group gets a keep factor from the keep expression and each InsertLoD
// product the matching form of its asset (paper §5.1, InsertLoD):
//
//   keep >= 100            the full asset
//   min_keep <= keep < 100 the asset reduced to the level keep selects
//                          (quantized to `levels` steps, rounded up; levels
//                          = 0: reduced to exactly keep %, bypassing the cache)
//   0 <= keep < min_keep   an impostor: a quad on the asset's front face
//                          textured with the asset's image
//   keep < 0               nothing (culled)
#pragma once

#include "interp/derive.hpp"
#include "proclod/lod.hpp"
#include "proclod/diagnostics.hpp"
#include "lod/keep.hpp"
#include "lod/product.hpp"
#include "grammar/lod_config.hpp"
#include "proclod/model.hpp"
#include "simplify/level_cache.hpp"

#include <cstdint>
#include <memory>
#include <atomic>
#include <string>
#include <vector>

namespace proclod {

struct LodSettings {
    double min_keep = 10.0;
    int levels = 20;
    std::vector<std::string> focus;   ///< focus names; index = focus bit
    /// Folder where impostor images are looked for, as <hex hash>.png (set
    /// by the caller: the cache's impostors/ folder; empty: no images, the
    /// impostors are untextured).
    std::string impostor_dir;
    bool need_level_errors = false;   ///< fill LodProduct::level_error (ScreenError_LoD)
};

/// The settings a LoD configuration asks for: its min_keep, levels and focus
/// names, and level errors when the keep expression uses ScreenError_LoD.
/// The impostor folder is left to the caller.
LodSettings lod_settings(const LodConfig& config);

/// The form a keep factor gives the InsertLoD products of a group (the table
/// above): Full at level `levels` (also when a keep under 100 rounds up to
/// it), Reduced at keep_level(keep, levels), Impostor or Culled at level -1.
/// `levels` as LodSettings::levels (0: continuous, the levels then count
/// hundredths of a percent).
struct LodForm {
    Leaf::LodKind kind = Leaf::LodKind::Full;
    std::int32_t level = -1;
};
LodForm lod_form(double keep, double min_keep, int levels);

/// Per-frame choices, per group: keep, and the form (lod_form) as a kind and
/// a level.
struct FrameChoice {
    std::vector<float> keep;
    std::vector<Leaf::LodKind> kind;
    std::vector<std::int32_t> level;
    FrameStats stats;
};

class LodScene {
public:
    /// Takes the model derived from rewritten rules. `cache` must outlive the scene.
    LodScene(Model model, LodSettings settings, LevelCache& cache, Diagnostics& diags);

    const Model& model() const { return model_; }
    const LodSettings& settings() const { return settings_; }
    const std::vector<LodProduct>& products() const { return products_; }
    const std::vector<FocusIndex>& focus_indices() const { return focus_; }

    /// Keeps and levels for one camera, and what they make (triangles from
    /// the level cache). Thread safe; parallel over groups.
    FrameChoice evaluate(const KeepProgram& keep, const Camera& camera, Diagnostics& diags) const;
    /// Keeps and levels only (stats.groups and seconds set).
    FrameChoice choose(const KeepProgram& keep, const Camera& camera) const;

    /// The frame as a draw list that references the scene's own meshes (see
    /// DrawList): one batch per (mesh, level, material) in use, in the order
    /// the leaves first use them; stats count the meshes drawn. `out`'s
    /// vectors are reused. Thread safe.
    void draw(const FrameChoice& choice, DrawList& out, Diagnostics& diags) const;

    /// Looks again for the impostor images of the scene's assets (after they
    /// were baked); draw() gives impostor materials the images found.
    void reload_impostor_images();
    /// Assets shown by InsertLoD products that have no impostor image.
    int missing_impostor_images() const;

    /// The frame as a model for the writers: InsertLoD products get their
    /// full, reduced or impostor mesh (shared between instances), culled ones
    /// are left out; Leaf::keep, level and lod_kind are set.
    Model build(const FrameChoice& choice, Diagnostics& diags) const;

    /// The reduced mesh of model mesh `mesh` at `level` (of settings().levels).
    std::shared_ptr<const ReducedMesh> reduced(std::int32_t mesh, std::int32_t level, Diagnostics& diags) const;
    /// The impostor quad of Model::assets entry `asset`, in the asset's frame.
    const TriMesh& impostor_quad(std::int32_t asset) const;
    /// The impostor image path of Model::assets entry `asset`:
    /// impostor_dir/<16 hex digits of its content hash>.png.
    std::string impostor_image(std::int32_t asset) const;

private:
    Model model_;
    LodSettings settings_;
    LevelCache& cache_;
    std::vector<LodProduct> products_;
    std::vector<std::vector<std::uint32_t>> product_tags_;
    std::vector<float> level_error_;          ///< products_.size() x (levels + 1)
    std::vector<FocusIndex> focus_;
    std::vector<std::vector<std::int32_t>> group_leaves_;  ///< leaf indices per group
    /// What a frame walks: the InsertLoD leaves only; the rest is a constant.
    struct LodLeaf {
        std::int32_t mesh, group;
        std::uint32_t full_tris;
        std::uint32_t leaf;   ///< Model::leaves index
        std::uint32_t pair;   ///< pairs_ index of its (mesh, material)
        std::int32_t asset;   ///< Model::assets index
        bool first_part;
    };
    std::vector<LodLeaf> lod_leaves_;
    /// Model::leaves indices of the leaves with geometry and no LoD group.
    std::vector<std::uint32_t> static_leaves_;
    /// The (mesh, material) pairs of the LoD leaves, numbered densely: draw()
    /// finds a batch by (pair, level) without hashing.
    std::vector<std::pair<std::int32_t, std::uint32_t>> pairs_;
    std::vector<Material> impostor_materials_;    ///< per Model::assets entry
    std::vector<char> shows_asset_;               ///< per Model::assets entry: an InsertLoD product shows it
    std::uint64_t static_tris_ = 0;
    std::vector<std::uint64_t> mesh_hash_;    ///< content key per model mesh (0: not an InsertLoD asset)
    std::vector<TriMesh> impostor_quads_;     ///< per Model::assets entry
    /// Triangles per (mesh, level) once known, -1 before (lock-free reads:
    /// evaluate() consults it for every leaf of every frame).
    mutable std::unique_ptr<std::atomic<std::int64_t>[]> level_tris_;
    /// The reduced mesh per (mesh, level) once fetched (draw() asks for it
    /// on every frame; the cache would lock for each).
    mutable std::unique_ptr<std::atomic<std::shared_ptr<const ReducedMesh>>[]> level_mesh_;

    void build_products();
    void build_level_errors(Diagnostics& diags);
    std::int64_t level_triangles(std::int32_t mesh, std::int32_t level, Diagnostics& diags) const;
    std::shared_ptr<const ReducedMesh> level_mesh(std::int32_t mesh, std::int32_t level, Diagnostics& diags) const;
};

/// Where the impostor image of the asset with content hash `asset_hash` lives
/// in `dir`: dir/<16 hex digits>.png (LodScene reads it, the baker writes it).
std::string impostor_file(const std::string& dir, std::uint64_t asset_hash);

/// One spatial index per focus name (the shapes its Focus labelled, as boxes),
/// for SemanticDist_LoD.
std::vector<FocusIndex> focus_indices(const Model& model, const std::vector<std::string>& focus);

/// Quantizes keep (0..100) to a level of `levels`, rounding up.
std::int32_t keep_level(double keep, int levels);

/// The keep percentage a level stands for (100 level / levels; levels = 0:
/// continuous, level in hundredths of a percent).
float level_keep(std::int32_t level, int levels);

/// The paper's "standard LoD" baseline for one frame: derive the whole model
/// from the rules, take the same keep decisions as LodScene, and reduce every
/// inserted instance from scratch (no cache). Same triangles as
/// LodScene::evaluate for the same frame. With `model_out`, also returns the
/// frame's model.
FrameStats standard_lod_frame(const Program& rewritten, const std::vector<Lot>& lots, const DeriveOptions& options,
                              const KeepProgram& keep, const Camera& camera, const LodSettings& settings,
                              Diagnostics& diags, Model* model_out = nullptr);

}  // namespace proclod
