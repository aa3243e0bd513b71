// Customizable LoD at run time (Besuievsky & Patow, "Customizable LoD for
// Procedural Architecture"): rules, lots and a LoD configuration become a
// scene, derived once; per camera, the scene gives a draw list that says what
// each InsertLoD product is this frame (the full asset, a reduced level, an
// impostor quad, or nothing) by referencing the scene's own meshes.
//
//   auto rt = LodRuntime::create("house.cga", "lod.toml", {rectangle_lot(20, 14)}, {}, diags);
//   DrawList frame;
//   rt->draw(camera, frame, diags);       // per frame, no mesh copied
//   for (const DrawBatch& b : frame.batches) draw b.mesh at model().leaves[i].transform, i in b.instances
//
// The rules given are the artist's own: the runtime rewrites them for LoD
// (Focus, ConditionalLoD, InsertLoD) itself, so there is no way to derive the
// scene from rules without LoD by mistake.
#pragma once

#include "proclod/camera.hpp"
#include "proclod/derive.hpp"
#include "proclod/diagnostics.hpp"
#include "proclod/lot.hpp"
#include "proclod/model.hpp"

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace proclod {

/// What one frame shows.
struct FrameStats {
    std::uint64_t triangles = 0;      ///< of every leaf shown, LoD or not
    std::uint64_t lod_triangles = 0;  ///< of InsertLoD products only
    std::uint64_t full = 0, reduced = 0, impostor = 0, culled = 0;  ///< InsertLoD products by form
    std::uint64_t groups = 0;         ///< ConditionalLoD groups evaluated
    double seconds = 0.0;             ///< wall time of the frame's evaluation
};

/// The instances of one mesh drawn one way this frame.
struct DrawBatch {
    Leaf::LodKind kind = Leaf::LodKind::Full;  ///< Full, Reduced or Impostor
    std::int32_t level = -1;       ///< the reduced level (of the configuration's `levels`); -1 otherwise
    std::int32_t asset = -1;       ///< Model::assets index of the inserted asset
    /// The mesh, in the asset's frame: a part of the full asset, a cached
    /// reduced level of it, or the asset's impostor quad. Owned by the scene
    /// (or shared with its level cache); never copied per frame.
    std::shared_ptr<const TriMesh> mesh;
    /// The material to draw it with, owned by the scene. An impostor's has the
    /// baked image as texture_file when it exists.
    const Material* material = nullptr;
    /// Model::leaves indices of the instances: instance i is drawn with
    /// model().leaves[i].transform (mesh frame -> world).
    std::vector<std::uint32_t> instances;
};

/// What one camera sees: the geometry without LoD (the same every frame) and
/// one batch per (mesh, level, material) in use.
struct DrawList {
    /// Model::leaves indices of every leaf with geometry that is not an
    /// InsertLoD product (walls, roofs, ...): drawn every frame as they are.
    std::span<const std::uint32_t> static_leaves;
    std::vector<DrawBatch> batches;
    FrameStats stats;
};

struct LodOptions {
    DeriveOptions derive;    ///< start rule, seed, attributes, limits, threads, allowed folders
    /// Folder of reduced asset levels kept between runs; empty: memory only.
    std::string cache_dir;
    /// Folder of impostor images (<16 hex digits of the asset hash>.png);
    /// empty: cache_dir/impostors, or no images when cache_dir is empty too.
    std::string impostor_dir;
};

/// A LoD scene at run time.
///
/// Thread safety: after create(), every const member may be called from any
/// number of threads at once (draw() reduces missing levels through a
/// thread-safe cache).
class LodRuntime {
public:
    /// Loads `rules_path` (with its imports) and the LoD configuration
    /// `config_path` (TOML), rewrites the rules for LoD, and derives `lots`
    /// once. Every problem goes to `diags`; returns null when anything failed.
    /// Warns when impostor images are missing: bake them with
    /// bake_impostors() (render.hpp, needs an OpenGL context) or `proclod bake`,
    /// else impostors are drawn untextured.
    static std::unique_ptr<LodRuntime> create(const std::string& rules_path, const std::string& config_path,
                                              const std::vector<Lot>& lots, const LodOptions& options,
                                              Diagnostics& diags);
    ~LodRuntime();
    LodRuntime(const LodRuntime&) = delete;
    LodRuntime& operator=(const LodRuntime&) = delete;

    /// The derived scene: every leaf, InsertLoD products with their full asset.
    const Model& model() const;
    /// Frames of the configuration's camera path (1 for a single camera).
    int frame_count() const;
    /// The configuration's camera at `frame` (clamped to the path).
    Camera camera(int frame) const;
    /// Where impostor images are looked for (empty: none).
    const std::string& impostor_dir() const;
    /// Assets shown by InsertLoD products that have no impostor image yet.
    int missing_impostors() const;
    /// Looks again for the impostor images (after they were baked), so that
    /// impostor materials get them. Not to be called while a draw() runs.
    void reload_impostors();

    /// The frame seen from `camera`, into `out` (its vectors are reused, so a
    /// caller that keeps one DrawList per view allocates nothing once warm).
    void draw(const Camera& camera, DrawList& out, Diagnostics& diags) const;
    /// The same frame as a self-contained Model for the writers (meshes
    /// copied; culled products left out, Leaf::lod_kind, keep and level set).
    Model build(const Camera& camera, Diagnostics& diags) const;

    struct Impl;  ///< internal (src/lod/runtime.hpp)

private:
    explicit LodRuntime(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
    friend struct LodRuntimeAccess;
};

}  // namespace proclod
